//! Shared by the building-airwake bake tests: the reference rooftop scene, the small test domain
//! and a bake run to its end.

use std::sync::atomic::AtomicBool;
use voltwake_sim::lbm::BakeProgress;
use voltwake_sim::lbm::bake::{BakeConfig, BakePlan, BakeReport, run_bake};

/// `scenes/vertiport_building.toml`: the 40 m × 40 m × 30 m building in a 10 kt north wind.
pub fn scene() -> voltwake_sim::scenario::Scene {
    let text = include_str!("../../../scenes/vertiport_building.toml");
    voltwake_sim::scenario::load_scene_str(
        text,
        std::path::Path::new("scenes/vertiport_building.toml"),
    )
    .unwrap()
    .scene
}

/// The small test domain around the building (1.5 H upstream, `downstream_h` H downstream,
/// 1.25 H each side, 2.2 H high; table 1 H beyond the building, 1.5 H high), lattice spacing
/// `dx`, table spacing `table_spacing_m`, 1.2 flow-throughs of transient and 1 of sampling.
pub fn small_domain(dx: f64, table_spacing_m: f64, downstream_h: f64) -> BakeConfig {
    let mut c = BakeConfig::new("vertiport", table_spacing_m);
    c.lattice_spacing_m = Some(dx);
    c.upstream_h = 1.5;
    c.downstream_h = downstream_h;
    c.lateral_h = 1.25;
    c.top_h = 2.2;
    c.table_margin_h = 1.0;
    c.table_top_h = 1.5;
    c.transient_flow_throughs = 1.2;
    c.sample_flow_throughs = 1.0;
    c.u_lattice = 0.1;
    c
}

/// Run a planned bake to its end (no progress output, never cancelled).
pub fn run(plan: &BakePlan) -> BakeReport {
    let cancel = AtomicBool::new(false);
    let mut cb = |_s: u64, _t: u64| {};
    run_bake(
        plan,
        BakeProgress {
            on_step: &mut cb,
            cancel: &cancel,
        },
    )
    .unwrap()
}
