//! The reference lift+cruise scenes on the baked airwake table
//! (`assets/airwake/vertiport_10kt_n.npz`, the project's lattice-Boltzmann bake) with the real
//! models (`vehicle::build`: blade-element rotors, drives with their thermal networks, NCM811
//! pack, FCS, contact). The analytic-wake tests in `lift_cruise_vehicle.rs` keep the unit checks.

use voltwake_sim::runner::{Outcome, run};
use voltwake_sim::scenario::{LoadedScene, load_scene, load_scene_str};

fn root() -> std::path::PathBuf {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

fn scene(name: &str) -> LoadedScene {
    load_scene(&root().join("scenes").join(name)).unwrap_or_else(|e| panic!("{e}"))
}

fn scene_text(name: &str, edit: impl Fn(String) -> String) -> LoadedScene {
    let path = root().join("scenes").join(name);
    let text = edit(std::fs::read_to_string(&path).unwrap());
    load_scene_str(&text, &path).unwrap_or_else(|e| panic!("{e}"))
}

/// Lift motor rating, N·m: `assets/aircraft/lift_cruise/drives.toml`, 1.2 × 104 kW / 94.98 rad/s
/// (SPEC §3: 20 % sizing margin on the 104 kW NASA L+C design power per lift motor).
const LIFT_RATING_NM: f64 = 1313.9;
/// 907 rpm (SPEC §3), rad/s.
const OMEGA_LIFT: f64 = 907.0 * std::f64::consts::PI / 30.0;

/// The rotor-1 fault scene on the baked table, both strategies:
/// - the timeline of the issue: roof line (north −20 m) crossed at 13 ± 1 s, the aircraft
///   nearly stopped near the hover station when the fault comes at 19 s (≤ 1 m/s, ≤ 3.5 m:
///   in the roof-resolving wake the deceleration ends ≈ 3 m past the station, in the roof's
///   reversed flow, so the 2 m / 1 m/s capture may come just after the fault), and the hover
///   captured by the end;
/// - rotor 1 after the fault: its torque ceiling is 50 % of the torque it delivered (50 %
///   power at constant rpm, SPEC §3) and its motor power never exceeds ceiling × speed
///   (P = τ·ω, speed ≤ 907 rpm + 1 %);
/// - mirror: rotor 8 limited to 50 % of its own torque, its power falls to ≲ 55 % of before;
///   FTCA: rotor 8 keeps its full rating;
/// - the healthy rotors pick up the lost lift: the lift rotors' total thrust is conserved
///   within 3 % and the healthy ones gain ≥ 70 % of the thrust the limited ones lost (same
///   weight to carry), and the lift rotors' total mean power stays within 15 % of before;
/// - the pack discharges: SOC never rises and ends below its start;
/// - the aircraft holds the station: drift ≤ 5 m, pitch/roll excursions ≤ 5°, heading ≤ 5°;
/// - winding temperatures rise above the initial 25 °C (ISA 15 °C + 10 °C) but stay far below
///   the 180 °C class-H limit in 25 s.
#[test]
fn evtol_fault_scene_on_the_baked_table() {
    let loaded = scene("rooftop_approach_rotor1_fault.toml");
    let mut sim = voltwake_sim::vehicle::build(&loaded).unwrap_or_else(|e| panic!("{e}"));
    let report = run(sim.as_mut(), None, None);
    assert!(
        matches!(report.outcome, Outcome::Completed { .. }),
        "{:?}",
        report.outcome
    );
    let m = &report.metrics;
    assert!((m["fault_time_s"].as_f64().unwrap() - 19.0).abs() < 0.01);
    let s = &report.series;
    for strat in ["mirror", "ftca"] {
        let sm = m["strategies"][strat].as_object().unwrap();
        let ser = |k: &str| {
            s.get(&format!("strategy/{strat}/{k}"))
                .unwrap_or_else(|| panic!("{strat}: no series {k}"))
        };
        // timeline
        let north = ser("aircraft/north_m");
        let t_cross = north
            .t_s
            .iter()
            .zip(&north.values)
            .find(|(_, n)| **n > -20.0)
            .map(|(t, _)| *t)
            .unwrap();
        assert!(
            (t_cross - 13.0).abs() < 1.0,
            "{strat}: roof line at {t_cross} s"
        );
        let capture = sm["hover_capture_s"].as_f64().unwrap();
        assert!(capture < 25.0, "{strat}: hover captured at {capture} s");
        let at = |k: &str, t: f64| {
            let x = ser(k);
            let i = x.t_s.iter().position(|&ti| ti >= t).unwrap();
            x.values[i]
        };
        let (n19, e19) = (at("aircraft/north_m", 19.0), at("aircraft/east_m", 19.0));
        let d19 = ((n19 + 12.0).powi(2) + e19.powi(2)).sqrt();
        let gs19 = at("aircraft/ground_speed_mps", 19.0);
        assert!(
            d19 < 3.5 && gs19 < 1.0,
            "{strat}: at the fault {d19} m from the station at {gs19} m/s"
        );
        assert!(
            s.events.iter().any(|e| e.path.contains(strat)
                && e.text.contains("rotor 1 torque limited")
                && e.level == voltwake_sim::events::Level::Warn
                && (e.t_s - 19.0).abs() < 0.1),
            "{strat}: fault event"
        );
        let rotors = sm["rotors"].as_array().unwrap();
        assert_eq!(rotors.len(), 9);
        let p = |i: usize, k: &str| rotors[i][k].as_f64().unwrap();
        // rotor 1: ceiling = 50 % of the torque it delivered; power bounded by ceiling × speed
        let lim1 = ser("motor/1/torque_limit_nm").last().unwrap();
        let q_before = p(0, "mean_power_before_fault_kw") * 1000.0 / OMEGA_LIFT;
        assert!(
            (lim1 - 0.5 * q_before).abs() < 0.1 * 0.5 * q_before,
            "{strat}: rotor 1 ceiling {lim1} N·m vs 0.5 × {q_before} N·m"
        );
        let bound_kw = lim1 * OMEGA_LIFT * 1.01 / 1000.0;
        assert!(
            p(0, "peak_power_after_fault_kw") <= bound_kw,
            "{strat}: rotor 1 {:?} > {bound_kw} kW",
            rotors[0]
        );
        assert!(p(0, "mean_power_after_fault_kw") <= bound_kw);
        let rpm_max = ser("rotor/1/rpm")
            .values
            .iter()
            .cloned()
            .fold(0.0, f64::max);
        assert!(rpm_max <= 907.0 * 1.01, "{strat}: rotor 1 at {rpm_max} rpm");
        // the recording carries the control margins and the actuator flags; where the margin is
        // recorded, it is the distance from the demand to the nearer end of the available range
        let (dem, lo, hi, mar) = (
            ser("control/yaw/demand_nm"),
            ser("control/yaw/available_min_nm"),
            ser("control/yaw/available_max_nm"),
            ser("control/yaw/margin_nm"),
        );
        assert!(!mar.values.is_empty());
        for k in 0..mar.values.len() {
            let want = (hi.values[k] - dem.values[k]).min(dem.values[k] - lo.values[k]);
            assert!(
                (mar.values[k] - want).abs() < 1e-6,
                "{strat}: margin sample {k}"
            );
            assert!(lo.values[k] <= hi.values[k]);
        }
        // a rotor at its motor torque ceiling is flagged so in the recording after the fault
        let flagged = ser("motor/1/torque_limited");
        assert!(
            flagged.max_between(19.5, 25.0).unwrap_or(0.0) == 1.0,
            "{strat}: rotor 1 never flagged at its torque limit"
        );
        assert!(
            ser("actuator/1/collective_stop")
                .values
                .iter()
                .all(|v| *v == 0.0 || *v == 1.0)
        );
        // mirror rotor 8
        let lim8 = ser("motor/8/torque_limit_nm").last().unwrap();
        let healthy: Vec<usize> = if strat == "mirror" {
            let q8 = p(7, "mean_power_before_fault_kw") * 1000.0 / OMEGA_LIFT;
            assert!(
                (lim8 - 0.5 * q8).abs() < 0.1 * 0.5 * q8,
                "mirror: rotor 8 ceiling {lim8} vs 0.5 × {q8}"
            );
            assert!(
                p(7, "mean_power_after_fault_kw") < 0.55 * p(7, "mean_power_before_fault_kw"),
                "mirror: rotor 8 {:?}",
                rotors[7]
            );
            (1..7).collect()
        } else {
            assert!((lim8 - LIFT_RATING_NM).abs() < 0.5, "ftca: rotor 8 {lim8}");
            (1..8).collect()
        };
        // healthy rotors pick up the lost lift (momentum: the weight is unchanged and the
        // aircraft neither climbs nor sinks by more than a few cm/s in either window): the lift
        // rotors' total thrust is conserved within 3 %, and the healthy ones gain at least 70 %
        // of the thrust the limited ones lost (the rest: attitude and pusher changes). Power is
        // no such conserved quantity: a torque-limited rotor slows and sheds profile power
        // (∝ Ω³) faster than thrust, so its power falls by more than its thrust.
        let limited: Vec<usize> = (0..8).filter(|i| !healthy.contains(i)).collect();
        let fault_t = m["fault_time_s"].as_f64().unwrap();
        let mean_thrust = |i: usize, t0: f64, t1: f64| {
            let th = ser(&format!("rotor/{}/thrust_n", i + 1));
            let v: Vec<f64> = th
                .t_s
                .iter()
                .zip(&th.values)
                .filter(|(t, _)| **t > t0 && **t <= t1)
                .map(|(_, v)| *v)
                .collect();
            v.iter().sum::<f64>() / v.len() as f64
        };
        let before = |i: usize| mean_thrust(i, fault_t - 5.0, fault_t);
        let after = |i: usize| mean_thrust(i, fault_t, fault_t + 5.0);
        let sum_t =
            |idx: &[usize], f: &dyn Fn(usize) -> f64| idx.iter().map(|&i| f(i)).sum::<f64>();
        let all: Vec<usize> = (0..8).collect();
        let (tb, ta) = (sum_t(&all, &before), sum_t(&all, &after));
        assert!(
            (ta - tb).abs() < 0.03 * tb,
            "{strat}: lift thrust {tb} → {ta} N"
        );
        let lost_n = sum_t(&limited, &before) - sum_t(&limited, &after);
        let gained_n = sum_t(&healthy, &after) - sum_t(&healthy, &before);
        assert!(
            lost_n > 0.0 && gained_n >= 0.7 * lost_n,
            "{strat}: healthy rotors gained {gained_n} N, limited lost {lost_n} N"
        );
        let tot = |k: &str| (0..8).map(|i| p(i, k)).sum::<f64>();
        let (tb, ta) = (
            tot("mean_power_before_fault_kw"),
            tot("mean_power_after_fault_kw"),
        );
        assert!(
            (ta - tb).abs() < 0.15 * tb,
            "{strat}: lift power {tb} → {ta} kW"
        );
        // pack discharges
        let soc = ser("battery/soc");
        assert!(soc.values.windows(2).all(|w| w[1] <= w[0] + 1e-12));
        assert!(sm["final_soc"].as_f64().unwrap() < soc.values[0]);
        // station keeping
        let drift = sm["max_hover_drift_m"].as_f64().unwrap();
        assert!(drift < 5.0, "{strat}: drift {drift} m");
        for k in [
            "peak_pitch_excursion_deg",
            "peak_roll_excursion_deg",
            "peak_heading_change_deg",
        ] {
            let v = sm[k].as_f64().unwrap();
            assert!(v < 5.0, "{strat}: {k} = {v}");
        }
        for r in rotors.iter().take(8) {
            let t = r["peak_winding_temp_c"].as_f64().unwrap();
            assert!(t > 25.0 && t < 180.0, "{strat}: {r:?}");
        }
    }
}

/// The baseline hover hold on the baked table: the wind field is the table (not the steady wind),
/// the aircraft holds the station within 1 m and its attitude within 2° for 25 s, and the eight
/// lift rotors carry the weight: their mean total power lies within momentum theory's ideal
/// hover power (T^1.5/√(2ρA) per rotor, T = W/8) divided by a figure of merit between 0.6 and
/// 0.9 (Leishman 2006, "Principles of Helicopter Aerodynamics", §2.6: FM 0.7–0.8 for good rotors;
/// the rotor calibrated to the reference study's Table 1 hover rows has FM ≈ 0.83 in still air,
/// and the scene's 10-kt wind adds translational lift, so the apparent FM here is ≈ 0.85).
#[test]
fn evtol_hover_hold_on_the_baked_table() {
    let loaded = scene("hover_hold_wake.toml");
    let env = voltwake_sim::vehicle::lift_cruise::scene_environment(&loaded).unwrap();
    assert!(
        env.wind
            .describe()
            .contains("airwake table of building `vertiport`"),
        "{}",
        env.wind.describe()
    );
    let mut sim = voltwake_sim::vehicle::build(&loaded).unwrap_or_else(|e| panic!("{e}"));
    let report = run(sim.as_mut(), None, None);
    assert!(
        matches!(report.outcome, Outcome::Completed { .. }),
        "{:?}",
        report.outcome
    );
    let m = &report.metrics;
    let drift = m["max_hover_drift_m"].as_f64().unwrap();
    assert!(drift < 1.0, "drift {drift} m");
    assert!(m["peak_pitch_excursion_deg"].as_f64().unwrap() < 2.0);
    assert!(m["peak_roll_excursion_deg"].as_f64().unwrap() < 2.0);
    // momentum theory: 5,800 lb (SPEC §3) on eight 5 ft rotors at sea level, 40 m MSL
    let w_n: f64 = 5800.0 * 0.453_592_37 * 9.806_65;
    let t = w_n / 8.0;
    let area = std::f64::consts::PI * (5.0 * 0.3048f64).powi(2);
    let rho = 1.225 * (1.0 - 2.2558e-5 * 40.0f64).powf(4.2559);
    let p_ideal = t.powf(1.5) / (2.0 * rho * area).sqrt();
    let rotors = m["rotors"].as_array().unwrap();
    let total: f64 = (0..8)
        .map(|i| rotors[i]["mean_power_after_fault_kw"].as_f64().unwrap() * 1000.0)
        .sum();
    assert!(
        total > 8.0 * p_ideal / 0.9 && total < 8.0 * p_ideal / 0.6,
        "lift power {total} W vs ideal {}",
        8.0 * p_ideal
    );
}

/// Flying out of the baked table's volume (±80 m around the building) ends the run with
/// `LeftDomain`, the time and where; a building that does not match the table's is a clear
/// error naming the field.
#[test]
fn evtol_leaving_the_baked_table_and_mismatched_building() {
    // hover station 100 m south of the building: the approach flies out of the table at −80 m
    let loaded = scene_text("rooftop_approach_no_fault.toml", |t| {
        t.replace(
            "hover = { east_m = 0.0, north_m = -12.0,",
            "hover = { east_m = 0.0, north_m = -100.0,",
        )
    });
    let mut sim = voltwake_sim::vehicle::build(&loaded).unwrap_or_else(|e| panic!("{e}"));
    let report = run(sim.as_mut(), None, None);
    match report.outcome {
        Outcome::LeftDomain { t_s, what } => {
            // 60.5 → ≈ 76 m (the hubs reach ≈ 4 m ahead of the CG) at up to 3.2 m/s
            assert!(t_s > 3.0 && t_s < 12.0, "{t_s}");
            assert!(
                what.contains("airwake table of building `vertiport`"),
                "{what}"
            );
        }
        o => panic!("expected LeftDomain, got {o:?}"),
    }
    let loaded = scene_text("hover_hold_wake.toml", |t| {
        t.replace("height_m = 30.0", "height_m = 24.0")
    });
    let e = voltwake_sim::vehicle::build(&loaded)
        .err()
        .expect("building mismatch")
        .to_string();
    assert!(
        e.contains("buildings[0].airwake") && e.contains("height_m"),
        "{e}"
    );
}

/// Strategies are selectable by `--set` (the CLI's overrides): the fault scene with
/// `evtol.strategies=["ftca"]` flies FTCA alone, recorded under `strategy/ftca/` only, and with
/// `evtol.fault_basis=rating` the 50 % fault is of the 1,313.9 N·m rating (656.95 N·m), which is
/// above the ≈ 560 N·m rotor 1 needs in hover: the ceiling (almost) never binds (≤ 1 % of samples).
#[test]
fn evtol_strategy_and_fault_basis_by_set_override() {
    use voltwake_sim::scenario::{apply_overrides, parse_set};
    let path = root().join("scenes/rooftop_approach_rotor1_fault.toml");
    let sets = [
        parse_set(r#"evtol.strategies=["ftca"]"#).unwrap(),
        parse_set("evtol.fault_basis=rating").unwrap(),
    ];
    let loaded = apply_overrides(&path, &sets).unwrap_or_else(|e| panic!("{e}"));
    let mut sim = voltwake_sim::vehicle::build(&loaded).unwrap_or_else(|e| panic!("{e}"));
    let report = run(sim.as_mut(), None, None);
    let m = &report.metrics;
    assert_eq!(m["strategy"].as_str(), Some("ftca"));
    assert_eq!(m["strategies"].as_object().unwrap().len(), 1);
    assert!(report.series.get("strategy/mirror/battery/soc").is_none());
    let lim1 = report
        .series
        .get("strategy/ftca/motor/1/torque_limit_nm")
        .unwrap()
        .last()
        .unwrap();
    assert!((lim1 - 0.5 * LIFT_RATING_NM).abs() < 0.5, "{lim1}");
    let limited = report
        .series
        .get("strategy/ftca/motor/1/torque_limited")
        .unwrap();
    let n_lim = limited.values.iter().filter(|v| **v > 0.5).count();
    assert!(
        n_lim * 100 <= limited.values.len(),
        "{n_lim} of {} samples limited",
        limited.values.len()
    );
}
