//! A nested bake of the reference rooftop building (40 m × 40 m × 30 m, 10 kt uniform wind from
//! the north): a coarse lattice at 12 cells per building height (2.5 m) with a fine lattice at
//! 24 cells per height (1.25 m) over the roof, driven on its faces by the coarse one, checked
//! against the same bake with 1.25 m cells everywhere (the reference the nesting approximates)
//! and against published measurements.
//!
//! Facts checked:
//! - Over the roof, measurements of surface-mounted cubes in a uniform approach flow (Castro &
//!   Robins 1977, J. Fluid Mech. 79(2), 307–335) show the shear layer separating at the windward
//!   roof edge without reattaching, so the flow next to the roof is reversed (towards the
//!   windward edge) from just behind the edge. At 12 cells per height the first cell above the
//!   roof still moves forward over the first ≈ 12 m (`assets/airwake/README.md`); the fine level
//!   must show the reversal that the coarse one misses, from within 5 m of the edge.
//! - Near the roof the nested fine level is much closer to the fine-everywhere reference than
//!   the coarse level is (the point of nesting), and within a stated bound of it.
//! - The fine tables have the frames asked for, at the interval asked for, and fluctuate.
//!
//! About 40 s of CPU (2 threads): the reference bake is most of it.

mod lbm_support;

use lbm_support::{scene, small_domain};
use voltwake_sim::airwake::AirwakeTable;
use voltwake_sim::lbm::bake::{BakeConfig, BakeReport, plan_bake};
use voltwake_sim::lbm::nest::{NestConfig, NestTableSpec};

/// The small domain of `lbm_building.rs` with 2.5 H downstream, lattice spacing `dx`, table at
/// `table_spacing_m` (2.5 m, or `dx` for the reference).
fn config(dx: f64, table_spacing_m: f64) -> BakeConfig {
    small_domain(dx, table_spacing_m, 2.5)
}

fn bake(c: &BakeConfig) -> BakeReport {
    lbm_support::run(&plan_bake(&scene(), c).unwrap())
}

/// Root-mean-square difference of the mean along-wind velocity of two tables over the roof's
/// centre line (1.25 … 30 m behind the windward edge) in the first three fine cell rows above
/// the roof, m/s.
fn roof_rms_diff(a: &AirwakeTable, za: &[f64], b: &AirwakeTable, zb: &[f64]) -> f64 {
    let mut s = 0.0;
    let mut n = 0.0;
    for k in 1..=24 {
        let d = 1.25 * k as f64;
        for (&z1, &z2) in za.iter().zip(zb) {
            let va = a.sample_mean_b([0.0, 20.0 - d, z1]).unwrap()[1];
            let vb = b.sample_mean_b([0.0, 20.0 - d, z2]).unwrap()[1];
            s += (va - vb).powi(2);
            n += 1.0;
        }
    }
    (s / n).sqrt()
}

#[test]
fn nested_fine_lattice_resolves_the_roof_like_a_fine_lattice_everywhere() {
    let mut c = config(2.5, 2.5);
    let mut n = NestConfig::new(
        1.25,
        vec![NestTableSpec {
            // first node row at the centre of the first fine cell above the roof (30.625 m)
            name: "roof".into(),
            lo_b_m: [-21.25, -21.25, 29.375],
            hi_b_m: [21.25, 21.25, 40.0],
        }],
    );
    // faces 10 m beyond the building's sides, upstream face and leeward face
    n.box_b_m = Some(([-30.0, -30.0, 20.0], [30.0, 30.0, 42.5]));
    n.frames = 4;
    n.frame_interval_s = Some(0.5);
    c.nest = Some(n);
    let rep = bake(&c);
    let np = rep.plan.nest.as_ref().unwrap();
    assert_eq!(np.ratio, 2);
    assert!((np.units.dt_s * 2.0 - rep.plan.units.dt_s).abs() < 1e-12);
    assert_eq!(rep.fine.len(), 1);
    let coarse = &rep.table;
    let (_, roof) = &rep.fine[0];
    assert_eq!(roof.spacing_m, [1.25; 3]);
    let u = rep.plan.wind_mps;

    // Castro & Robins: reversed (v_y > 0, towards the windward edge) from within 5 m (12.5 % of
    // the roof) behind the edge and over the next 5 m, on the fine level
    let v_fine = |d: f64| roof.sample_mean_b([0.0, 20.0 - d, 30.625]).unwrap()[1] / u;
    let v_coarse = |d: f64| coarse.sample_mean_b([0.0, 20.0 - d, 31.25]).unwrap()[1] / u;
    let fine_row: Vec<String> = (1..=16)
        .map(|k| format!("{:.3}", v_fine(1.25 * k as f64)))
        .collect();
    let coarse_row: Vec<String> = (1..=6)
        .map(|k| format!("{:.3}", v_coarse(2.5 * k as f64)))
        .collect();
    eprintln!("v_y/U fine, 1.25 m steps behind the windward edge: {fine_row:?}");
    eprintln!("v_y/U coarse, 2.5 m steps: {coarse_row:?}");
    let onset = (1..=13)
        .map(|k| 1.25 * k as f64)
        .find(|&d| (0..=4).all(|j| v_fine(d + 1.25 * j as f64) > 0.0));
    assert!(
        onset.is_some_and(|d| d <= 5.0),
        "no reversal within 5 m: {fine_row:?}"
    );
    // the coarse level moves forward there (its known under-resolution)
    assert!(
        v_coarse(onset.unwrap().max(2.5)) < 0.0,
        "coarse: {coarse_row:?}"
    );

    // against the fine-everywhere reference
    let reference = bake(&config(1.25, 1.25)).table;
    let rows_fine = [30.625, 31.875, 33.125];
    let nested_err = roof_rms_diff(roof, &rows_fine, &reference, &rows_fine);
    // the coarse table's first rows above the roof are at 31.25 and 33.75 m: compare it at the
    // same heights as the fine rows (trilinear between its nodes and the roof's zero)
    let coarse_err = roof_rms_diff(coarse, &rows_fine, &reference, &rows_fine);
    eprintln!(
        "near-roof RMS difference from the reference: nested {:.3} U, coarse {:.3} U",
        nested_err / u,
        coarse_err / u
    );
    // measured 2026-12-25: nested 0.109 U, coarse 0.200 U (the reference's own sampling noise
    // over one flow-through is part of both)
    assert!(
        nested_err < 0.65 * coarse_err,
        "nested {nested_err} vs coarse {coarse_err} m/s"
    );
    assert!(nested_err < 0.15 * u, "nested {nested_err} m/s");

    // frames
    let f = roof.frames.as_ref().unwrap();
    assert_eq!(f.count, 4);
    assert!((f.interval_s - 0.5).abs() <= np.units.dt_s);
    assert!(f.uvw.iter().all(|x| x.is_finite()));
    // the flow over the roof fluctuates (turbulence, not a copy of the mean)
    let rms_max = roof.rms_uvw.iter().fold(0f32, |a, &b| a.max(b)) as f64;
    assert!(rms_max > 0.05 * u, "roof RMS max {rms_max}");
}
