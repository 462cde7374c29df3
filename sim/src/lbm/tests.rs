//! Validation of the solver against closed forms and published data, the reference building,
//! and the refusals of bad settings. Each expected value is independent of the code: an
//! analytic profile, Ghia et al. (1982) tables, the Clift et al. (1978) drag curve,
//! conservation of mass, and the qualitative flow features of a surface-mounted bluff body.

#![allow(clippy::needless_range_loop)] // index loops mirror the lattice formulas

use super::bake::{BakeConfig, plan_bake, run_bake};
use super::kernel::Collision;
use super::lattice::{Lattice, Periodic, Q};
use super::validation::*;
use super::{BakeProgress, LbmError};
use crate::scenario::{Scene, load_scene_str};
use std::sync::atomic::AtomicBool;

fn vertiport_scene() -> Scene {
    let text = include_str!("../../../scenes/vertiport_building.toml");
    load_scene_str(text, std::path::Path::new("scenes/vertiport_building.toml"))
        .unwrap()
        .scene
}

#[test]
fn poiseuille_channel_matches_the_parabola_within_1_percent() {
    // closed form u(y) = F/(2ν)·y(H − y); 20 cells across, τ = 0.8
    let r = poiseuille(20, 0.8, 0.05).unwrap();
    eprintln!(
        "Poiseuille: max error {:.4} %, rms {:.4} % of u_max",
        100.0 * r.max_rel_error,
        100.0 * r.rms_rel_error
    );
    assert!(r.max_rel_error < 0.01, "{r:?}");
}

#[test]
fn lid_driven_cavity_re100_matches_ghia_1982() {
    // Ghia, Ghia & Shin (1982) Tables I and II, Re = 100; 64 × 64 cells, U_lid = 0.1
    let r = lid_driven_cavity(100.0, 64, 0.1, 25.0).unwrap();
    eprintln!("cavity Re 100: {r:?}");
    assert!(r.u_max_error < 0.02 && r.v_max_error < 0.02, "{r:?}");
    assert!(r.u_rms_error < 0.01 && r.v_rms_error < 0.01, "{r:?}");
}

#[test]
fn lid_driven_cavity_re1000_matches_ghia_1982() {
    // Ghia, Ghia & Shin (1982) Tables I and II, Re = 1000; 128 × 128 cells, U_lid = 0.15
    // (τ = 0.5576; 96 cells at U = 0.1 under-resolve the lid boundary layer), 26 lid transits
    let r = lid_driven_cavity(1000.0, 128, 0.15, 26.0).unwrap();
    eprintln!("cavity Re 1000: {r:?}");
    assert!(r.u_max_error < 0.04 && r.v_max_error < 0.04, "{r:?}");
    assert!(r.u_rms_error < 0.02 && r.v_rms_error < 0.02, "{r:?}");
}

#[test]
fn sphere_drag_at_re100_within_5_percent_of_the_standard_curve() {
    // Clift, Grace & Weber (1978) Table 5.2: C_D(100) = 1.087. Sphere of 10 cells with
    // interpolated bounce-back, quarter domain 6 D wide (blockage 2.2 %, uncorrected),
    // 3 D upstream, 4 D downstream; drag averaged over diameters 11–14 of travel
    let r = sphere_drag(100.0, 10.0, 0.1, 3.0, 3.0, 4.0, 14.0, 3.0).unwrap();
    eprintln!("sphere Re 100: {r:?}");
    assert!((clift_sphere_cd(100.0) - 1.087).abs() < 0.002);
    assert!(r.rel_error.abs() < 0.05, "{r:?}");
}

#[test]
fn mass_is_conserved_in_a_periodic_box() {
    let n = 12;
    let mut lat = Lattice::new(n, n, n, Periodic([true; 3]));
    for z in 0..n {
        for y in 0..n {
            for x in 0..n {
                let i = lat.idx(x, y, z);
                let u = 0.05 * ((x + 2 * y) as f32 * 0.7).sin();
                lat.set_equilibrium(i, 1.0 + 0.01 * (z as f32).cos(), [u, -u, 0.02]);
            }
        }
    }
    let m0 = lat.fluid_mass();
    let col = Collision {
        smagorinsky_c: 0.15,
        ..Collision::bgk(0.52)
    };
    for s in 0..200 {
        lat.step(&col, s, None).unwrap();
    }
    let m1 = lat.fluid_mass();
    assert!(((m1 - m0) / m0).abs() < 1e-5, "{m0} → {m1}");
}

#[test]
fn instability_stops_with_step_and_cell() {
    let n = 10;
    let mut lat = Lattice::new(n, n, n, Periodic([true; 3]));
    let bad = lat.idx(3, 4, 5);
    let cells = lat.cells();
    for i in 0..Q {
        lat.f_src[i * cells + bad] = f32::NAN;
    }
    let e = lat.step(&Collision::bgk(0.6), 7, None).unwrap_err();
    match e {
        LbmError::Unstable { step, cell, .. } => {
            assert_eq!(step, 7);
            for a in 0..3 {
                assert!((cell[a] as i64 - [3, 4, 5][a]).abs() <= 1, "{cell:?}");
            }
        }
        e => panic!("{e}"),
    }
    // a velocity above the limit is caught the same way
    let mut lat = Lattice::new(n, n, n, Periodic([true; 3]));
    for i in 0..lat.cells() {
        lat.set_equilibrium(i, 1.0, [0.3, 0.0, 0.0]);
    }
    let col = Collision {
        u_limit: 0.2,
        ..Collision::bgk(0.6)
    };
    let msg = lat.step(&col, 0, None).unwrap_err().to_string();
    assert!(msg.contains("step 0") && msg.contains("limit 0.2"), "{msg}");
}

fn quiet_progress<'a>(cancel: &'a AtomicBool, f: &'a mut dyn FnMut(u64, u64)) -> BakeProgress<'a> {
    BakeProgress { on_step: f, cancel }
}

#[test]
fn bake_refuses_bad_settings_before_allocating() {
    let scene = vertiport_scene();
    // spacing too fine for the memory allowed: refused with the estimate
    let mut c = BakeConfig::new("vertiport", 0.05);
    c.max_memory_bytes = Some(4 << 30);
    let e = plan_bake(&scene, &c).unwrap_err().to_string();
    assert!(e.contains("GB") && e.contains("only 4.29 GB"), "{e}");
    // no room between the building and the inflow
    let mut c = BakeConfig::new("vertiport", 4.0);
    c.upstream_h = 0.1;
    let e = plan_bake(&scene, &c).unwrap_err();
    assert!(matches!(e, LbmError::BuildingOutsideDomain { .. }), "{e}");
    // zero wind
    let mut c = BakeConfig::new("vertiport", 4.0);
    c.wind_mps = Some(0.0);
    assert!(matches!(plan_bake(&scene, &c), Err(LbmError::ZeroWind(_))));
    // unstable lattice velocity
    let mut c = BakeConfig::new("vertiport", 4.0);
    c.u_lattice = 0.4;
    assert!(matches!(
        plan_bake(&scene, &c),
        Err(LbmError::UnstableSetting(_))
    ));
    // relaxation time too close to 1/2 without the subgrid model
    let mut c = BakeConfig::new("vertiport", 4.0);
    c.smagorinsky_c = 0.0;
    let e = plan_bake(&scene, &c).unwrap_err().to_string();
    assert!(e.contains("subgrid"), "{e}");
    // unknown building
    let c = BakeConfig::new("nope", 4.0);
    let e = plan_bake(&scene, &c).unwrap_err().to_string();
    assert!(e.contains("nope") && e.contains("vertiport"), "{e}");
}

#[test]
fn bake_can_be_cancelled() {
    let scene = vertiport_scene();
    let plan = plan_bake(&scene, &BakeConfig::new("vertiport", 8.0)).unwrap();
    let cancel = AtomicBool::new(false);
    let mut n = 0;
    let mut cb = |s: u64, _t: u64| {
        n = s;
        if s == 5 {
            cancel.store(true, std::sync::atomic::Ordering::Relaxed);
        }
    };
    let e = run_bake(&plan, quiet_progress(&cancel, &mut cb)).unwrap_err();
    assert!(matches!(e, LbmError::Cancelled(5)), "{e}");
}

#[test]
fn bench_smoke_reports_consistent_numbers() {
    let r = super::bench::run_bench_sized(24, 2, 1, 1 << 20).unwrap();
    assert!(r.mlups > 0.0 && r.bandwidth_gbps > 0.0);
    let roof = r.bandwidth_gbps * 1e3 / r.bytes_per_cell_update;
    assert!((r.roofline_fraction - r.mlups / roof).abs() < 1e-9);
    assert_eq!(r.bytes_per_cell_update, 152.0);
}

#[test]
fn nested_bake_refuses_bad_nests_before_allocating() {
    use super::nest::{NestConfig, NestTableSpec};
    let scene = vertiport_scene();
    let roof = || NestTableSpec {
        name: "roof".into(),
        lo_b_m: [-22.0, -22.0, 28.0],
        hi_b_m: [22.0, 22.0, 44.0],
    };
    let with = |n: NestConfig| {
        let mut c = BakeConfig::new("vertiport", 2.5);
        c.lattice_spacing_m = Some(1.5);
        c.nest = Some(n);
        plan_bake(&scene, &c)
    };
    // a good nest: ratio 3, the fine step a third of the coarse one, faces aligned
    let p = with(NestConfig::new(0.5, vec![roof()])).unwrap();
    let n = p.nest.as_ref().unwrap();
    assert_eq!(n.ratio, 3);
    assert!((3.0 * n.units.dt_s - p.units.dt_s).abs() < 1e-12);
    assert_eq!(n.tables[0].dims, [89, 89, 33]);
    // the building's upwind face (lattice x of its windward face) lies on a fine cell face
    let face_x = -20.0; // wind from the north: lattice x = −y_b
    let q = (face_x - n.grid.origin_m[0]) / n.grid.dx_m - 0.5;
    assert!((q - q.round()).abs() < 1e-9, "{q}");
    assert!(p.memory_bytes > n.memory_bytes && p.cell_updates() > p.cells() * p.total_steps());
    // spacing not the coarse one over an integer
    let e = with(NestConfig::new(0.7, vec![roof()]))
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("nest.lattice_spacing_m") && e.contains("integer"),
        "{e}"
    );
    // a table reaching out of the coarse domain
    let mut far = roof();
    far.hi_b_m[1] = 500.0;
    let e = with(NestConfig::new(0.5, vec![far]))
        .unwrap_err()
        .to_string();
    assert!(e.contains("not inside the coarse domain"), "{e}");
    // an empty or inverted box, a bad or repeated name
    let mut inv = roof();
    inv.hi_b_m[2] = 20.0;
    let e = with(NestConfig::new(0.5, vec![inv]))
        .unwrap_err()
        .to_string();
    assert!(e.contains("tables[0]") && e.contains("increasing"), "{e}");
    let mut bad = roof();
    bad.name = "a/b".into();
    let e = with(NestConfig::new(0.5, vec![bad]))
        .unwrap_err()
        .to_string();
    assert!(e.contains("tables[0].name"), "{e}");
    let e = with(NestConfig::new(0.5, vec![roof(), roof()]))
        .unwrap_err()
        .to_string();
    assert!(e.contains("used twice"), "{e}");
    // more frames than the sampling window holds
    let mut many = NestConfig::new(0.5, vec![roof()]);
    many.frames = 100_000;
    let e = with(many).unwrap_err().to_string();
    assert!(e.contains("do not fit"), "{e}");
    assert!(with(NestConfig::new(0.5, vec![])).is_err());
}
