//! Mean flow along the roof centreline and in the wake of the reference building for a bake
//! configuration like the one of the roof test:
//! `cargo run -p voltwake-sim --no-default-features --example lbm_roof_probe -- [SPACING_M] [TOP_H] [C_S] [DOWNSTREAM_H] [TRANSIENT_FLOW_THROUGHS]`,
//! `… -- shipped` (the shipped base table) or `… -- DX 0 cli` (the single-lattice bake command
//! of the table shipped until 2026-12-21, on a DX lattice).

use std::sync::atomic::AtomicBool;
use voltwake_sim::lbm::BakeProgress;
use voltwake_sim::lbm::bake::{BakeConfig, plan_bake, run_bake};

fn profile(t: &voltwake_sim::airwake::AirwakeTable, dx: f64) {
    let u = voltwake_sim::units::kt_to_mps(10.0);
    for dz in [0.1, 0.5 * dx, dx, 2.0 * dx] {
        let row: Vec<String> = (0..=16)
            .map(|k| {
                let y = 20.0 - 2.5 * k as f64;
                let v = t.sample_mean_b([0.0, y, 30.0 + dz]).unwrap();
                format!("{:+.2}", -v[1] / u)
            })
            .collect();
        println!(
            "roof +{dz:.2} m, u/U from the windward edge every 2.5 m: {}",
            row.join(" ")
        );
    }
    for x in [-25.0, -30.0, -40.0, -60.0, -80.0] {
        if let Some(v) = t.sample_mean_b([0.0, x, 15.0]) {
            println!("wake y_b = {x}: u/U = {:+.2}", -v[1] / u);
        }
    }
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    if args.get(1).map(String::as_str) == Some("shipped") {
        let t = voltwake_sim::airwake::AirwakeTable::load(std::path::Path::new(
            "assets/airwake/vertiport_10kt_n.npz",
        ))
        .expect("table");
        profile(&t, 2.5);
        return;
    }
    let dx: f64 = args.get(1).and_then(|s| s.parse().ok()).unwrap_or(2.5);
    let top_h: f64 = args.get(2).and_then(|s| s.parse().ok()).unwrap_or(2.5);
    let cs: f64 = args.get(3).and_then(|s| s.parse().ok()).unwrap_or(0.14);
    let downstream_h: f64 = args.get(4).and_then(|s| s.parse().ok()).unwrap_or(3.0);
    let flow_throughs: f64 = args.get(5).and_then(|s| s.parse().ok()).unwrap_or(1.5);
    let text = std::fs::read_to_string("scenes/vertiport_building.toml").expect("scene");
    let scene = voltwake_sim::scenario::load_scene_str(
        &text,
        std::path::Path::new("scenes/vertiport_building.toml"),
    )
    .expect("scene parses")
    .scene;
    let mut c = BakeConfig::new("vertiport", dx);
    if args.get(3).map(String::as_str) == Some("cli") {
        // the single-lattice command of the table shipped until 2026-12-21 (CLI defaults) on a
        // `dx` lattice, 2.5 m table
        c = BakeConfig::new("vertiport", 2.5);
        c.lattice_spacing_m = Some(dx);
        c.u_lattice = 0.1;
        c.table_margin_h = 2.0;
        let plan = plan_bake(&scene, &c).expect("plan");
        eprintln!(
            "plan: lattice {:?} = {:.2} M cells, {} steps, {:.2e} cell updates, table {:?}",
            plan.dims,
            plan.cells() as f64 / 1e6,
            plan.total_steps(),
            plan.cells() as f64 * plan.total_steps() as f64,
            plan.table_dims
        );
        let cancel = AtomicBool::new(false);
        let mut cb = |_s: u64, _t: u64| {};
        let t0 = std::time::Instant::now();
        let rep = run_bake(
            &plan,
            BakeProgress {
                on_step: &mut cb,
                cancel: &cancel,
            },
        )
        .expect("bake");
        eprintln!("{:.1} s", t0.elapsed().as_secs_f64());
        profile(&rep.table, 2.5);
        return;
    }
    c.upstream_h = 1.5;
    c.downstream_h = downstream_h;
    c.smagorinsky_c = cs;
    c.lateral_h = 1.5;
    c.top_h = top_h;
    c.table_margin_h = 1.0;
    c.table_top_h = 1.5;
    c.transient_flow_throughs = flow_throughs;
    c.sample_flow_throughs = 1.0;
    c.u_lattice = 0.1;
    let plan = plan_bake(&scene, &c).expect("plan");
    eprintln!("dims {:?}, steps {}", plan.dims, plan.total_steps());
    let cancel = AtomicBool::new(false);
    let mut cb = |_s: u64, _t: u64| {};
    let t0 = std::time::Instant::now();
    let rep = run_bake(
        &plan,
        BakeProgress {
            on_step: &mut cb,
            cancel: &cancel,
        },
    )
    .expect("bake");
    let cells = plan.cells() as f64 * plan.total_steps() as f64;
    eprintln!(
        "{:.1} s, {:.1} MLUPS",
        t0.elapsed().as_secs_f64(),
        cells / t0.elapsed().as_secs_f64() / 1e6
    );
    profile(&rep.table, dx);
}
