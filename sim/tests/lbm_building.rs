//! The reference rooftop building (40 m × 40 m × 30 m, 10 kt uniform wind from the north) baked
//! on a moderately coarse lattice: the qualitative features that published measurements of
//! surface-mounted cubes show must be there.
//!
//! - Castro & Robins (1977), "The flow around a surface-mounted cube in uniform and turbulent
//!   streams", J. Fluid Mech. 79(2), 307–335: the shear layer separates at the windward roof
//!   edge; in a uniform (non-turbulent) approach flow it does not reattach on the roof, so the
//!   flow next to the roof is reversed from just behind the windward edge; the wake
//!   recirculation behind the leeward face is longer than in a turbulent boundary layer.
//! - Martinuzzi & Tropea (1993), "The flow around surface-mounted, prismatic obstacles placed
//!   in a fully developed channel flow", J. Fluids Eng. 115, 85–92: cube at Re_H = 4·10⁴,
//!   separation at the windward roof edge with a recirculation over the roof, wake
//!   reattachment X_R ≈ 1.6 H behind the leeward face.
//!
//! So: mean reversed flow (towards the windward edge) just above the roof within the first
//! quarter of the roof length, and reversed mean flow (the recirculation) 0.5 H and 1 H
//! behind the leeward face.
//!
//! Resolution: the reversed layer under the shear layer that separates at the windward edge
//! is thin there; at 12 cells per building height (2.5 m, the table shipped until 2026-12-21) the first cell
//! above the roof still moves forward over the first 12 m and reverses only further back;
//! at 18 cells per height in this test's domain (1.25 H each side, 2.2 H high: 16 % blockage,
//! which strengthens the separation) it is reversed from ≈ 7.5 m (19 % of the roof length)
//! behind the edge and over the rest of the roof. In the bake's standard domain (2.5 H each
//! side, 3 H high) the same resolution gives a stalled layer from 5 m and reversal from
//! 17.5 m (`assets/airwake/README.md`): the near-edge reversal is weak at these resolutions.
//! At 24 cells per height (1.25 m, 1.5 H each side, 2.5 H high; 186 s, too slow for a test)
//! it is reversed from 5 m behind the edge on, −0.02 … −0.06 U at the first cells. The solver is deterministic and gives the
//! same bits with AVX-512, AVX2 or scalar collision (lane-wise, same operation order), so
//! the weak near-edge signal is not a flaky one. About 17 s of CPU (2 threads).

mod lbm_support;

use lbm_support::{scene, small_domain};
use voltwake_sim::lbm::bake::plan_bake;

#[test]
fn reference_building_roof_reversal_near_the_windward_edge_and_wake_deficit() {
    let scene = scene();
    let b = &scene.buildings[0];
    assert_eq!((b.length_m, b.width_m, b.height_m), (40.0, 40.0, 30.0));
    let dx = LATTICE_SPACING_M;
    let c = small_domain(dx, dx, 3.0);
    let plan = plan_bake(&scene, &c).unwrap();
    let t0 = std::time::Instant::now();
    let rep = lbm_support::run(&plan);
    eprintln!(
        "lattice {:?}, {} steps, {:.1} s",
        plan.dims,
        plan.total_steps(),
        t0.elapsed().as_secs_f64()
    );
    let t = &rep.table;
    let u = voltwake_sim::units::kt_to_mps(10.0);
    // the air moves −y_b (south); streamwise speed = −v_y. Windward roof edge at y_b = +20 m,
    // leeward face at y_b = −20 m, roof at z_b = 30 m.
    let along = |p: [f64; 3]| -t.sample_mean_b(p).unwrap()[1];
    // far upstream, above the roof height: close to the free stream
    let up = along([0.0, 45.0, 40.0]);
    eprintln!("upstream u/U = {:.2}", up / u);
    assert!(up > 0.8 * u && up < 1.3 * u, "{up}");
    // roof: the table node on the roof (half the first fluid cell's velocity), spanwise mean
    // over x_b = −10 … 10 m (the middle half of the roof width), every 2.5 m over the first quarter of the 40 m roof behind the
    // windward edge (y_b = +20 m)
    let roof: Vec<(f64, f64)> = (1..=4)
        .map(|k| {
            let d = 2.5 * k as f64;
            let v = (-4..=4)
                .map(|j| along([2.5 * j as f64, 20.0 - d, 30.0 + ROOF_PROBE_M]))
                .sum::<f64>()
                / 9.0;
            (d, v / u)
        })
        .collect();
    let rest: Vec<(f64, f64)> = (5..=15)
        .map(|k| {
            let d = 2.5 * k as f64;
            (d, along([0.0, 20.0 - d, 30.0 + ROOF_PROBE_M]) / u)
        })
        .collect();
    eprintln!("roof, first quarter (m behind the windward edge, u/U): {roof:?}; rest {rest:?}");
    let (d_min, u_min) = roof
        .iter()
        .copied()
        .fold((0.0, f64::INFINITY), |a, r| if r.1 < a.1 { r } else { a });
    assert!(
        u_min < -0.01 && d_min <= 10.0,
        "no reversed mean flow over the first quarter of the roof: {roof:?}"
    );
    // wake at mid height, 0.5 H and 1 H behind the leeward face: both inside the mean
    // recirculation of both references (X_R ≈ 1.6 H in a boundary layer, longer in a
    // uniform stream), so the mean flow there is reversed
    let w1 = along([0.0, -20.0 - 15.0, 15.0]);
    let w2 = along([0.0, -20.0 - 30.0, 15.0]);
    eprintln!(
        "wake u/U: 0.5 H behind {:.2}, 1 H behind {:.2}",
        w1 / u,
        w2 / u
    );
    assert!(w1 < -0.05 * u, "{w1}");
    assert!(w2 < 0.0, "{w2}");
    // fluctuations in the wake shear layer, not in the free stream upstream
    let rms_shear = t.sample_rms_b([20.0, -35.0, 20.0]).unwrap();
    let rms_up = t.sample_rms_b([0.0, 45.0, 40.0]).unwrap();
    assert!(
        rms_shear[0] > 2.0 * rms_up[0],
        "{rms_shear:?} vs {rms_up:?}"
    );
}

/// 18 cells per building height (30 m).
const LATTICE_SPACING_M: f64 = 30.0 / 18.0;
/// Just above the roof: between the roof table node and the next.
const ROOF_PROBE_M: f64 = 0.1;
