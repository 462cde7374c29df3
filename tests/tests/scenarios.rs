//! Scene regression tests: the reference scenes run end to end, checked against independent
//! expectations (geometry, conservation, closed-form scaling), with golden values (stated
//! tolerances) in addition; determinism; the recording and CSV outputs as other tools read them.

use std::path::Path;
use voltwake_sim::frames::geodesic_inverse;
use voltwake_sim::runner::Outcome;
use voltwake_tests::{metric, missing_peer, repo_root, rerun_cli, run_scene, scene_path};

const KVNY: (f64, f64) = (34.20981, -118.48998);
const KTOA: (f64, f64) = (33.80339, -118.33962);
const KWJF: (f64, f64) = (34.73902, -118.21814);

fn completed(r: &voltwake_sim::runner::RunReport) -> f64 {
    match r.outcome {
        Outcome::Completed { t_s } => t_s,
        ref o => panic!("not completed: {}", o.describe()),
    }
}

#[test]
fn kvny_ktoa_commute() {
    let r = run_scene("kvny_ktoa", &[]);
    let t = completed(&r);
    // Independent: the flown path is at least the great-circle distance between the airports
    // (KVNY → KTOA ≈ 48.3 km), and the route's departure/arrival legs add at most ~25 %.
    let (gc_m, _) = geodesic_inverse(KVNY.0, KVNY.1, KTOA.0, KTOA.1);
    let d = metric(&r, "distance_m");
    assert!(
        d > 0.98 * gc_m && d < 1.25 * gc_m,
        "{d} m vs great circle {gc_m} m"
    );
    // SPEC §2: "a ~20-minute commute".
    assert!((15.0 * 60.0..25.0 * 60.0).contains(&t), "{t} s");
    // Mean speed over ground is between 75 and 100 KTAS-ish (the trim speeds flown).
    let v = d / t;
    assert!((34.0..52.0).contains(&v), "{v} m/s");
    // Energy, from the handbook (reference_performance.toml): the climb from ≈ 800 ft to
    // 4,500 ft at its 48 kW and ≈ 650 fpm takes ≈ 5.7 min (4.6 kWh); ≈ 10 min of 90 KIAS cruise
    // at 33–35 kW (the level-flight table) adds 5.5–6 kWh, the idle descents take ≈ 2 min at
    // almost nothing: 7–13 kWh allows for the route's exact lengths.
    let e = metric(&r, "energy_used_kwh");
    assert!((7.0..13.0).contains(&e), "{e} kWh");
    // SOC drop × usable capacity (22.0 kWh, SPEC: 2 × 11.0 kWh) matches the energy drawn
    // within 10 % (the usable capacity is at the pack's mean voltage, not its present one).
    let soc = metric(&r, "final_soc");
    assert!(
        ((1.0 - soc) * 22.0 - e).abs() < 0.1 * e,
        "SOC {soc}, {e} kWh"
    );
    // The mosaic (1″ N34 + 1″ N33 + the 30″ grid under their voids) covers the whole route.
    let cov = metric(&r, "terrain_coverage");
    assert!(cov > 0.9999, "{cov}");
    assert!(metric(&r, "min_agl_m") > 0.0);
    // Golden values (regression, in addition to the above; the calibrated Velis of 2026-12-19):
    // 1095.8 s, SOC 0.588, 8.86 kWh.
    assert!((t - 1095.8).abs() < 20.0, "golden flight time {t}");
    assert!((soc - 0.588).abs() < 0.01, "golden final SOC {soc}");
}

#[test]
fn state_of_health_scales_the_soc_drop() {
    // SOC is relative to the capacity at the present state of health (SPEC §2): the same mission
    // drawing the same energy from 80 % of the capacity drops the SOC by at least 1/0.8 as much.
    // The older pack's higher resistance (the NASA ProgPy end-of-life growth in the asset) adds
    // internal losses on top, a few per cent of the energy: at most 10 % more here.
    let new = run_scene("kvny_ktoa", &[]);
    let old = run_scene("kvny_ktoa", &["aircraft.battery.soh=0.8"]);
    completed(&new);
    completed(&old);
    // the aircraft flies the same mission: the terminal energy is the same within 2 %
    let (e_new, e_old) = (
        metric(&new, "energy_used_kwh"),
        metric(&old, "energy_used_kwh"),
    );
    assert!((e_old / e_new - 1.0).abs() < 0.02, "{e_new} vs {e_old} kWh");
    let drop_new = 1.0 - metric(&new, "final_soc");
    let drop_old = 1.0 - metric(&old, "final_soc");
    let ratio = drop_old / drop_new;
    assert!(
        ratio > 1.25 && ratio < 1.25 * 1.10,
        "SOC drop ratio {ratio}"
    );
}

#[test]
fn hot_day_starts_the_pack_hotter() {
    // ISA + 25: the battery starts at ambient (SPEC §2 defaults), 25 K warmer, and the outside
    // air temperature is ISA + ΔT. A warmer cell has a lower resistance, so it heats itself less:
    // its peak stays above the standard day's but by less than the 25 K head start.
    let std = run_scene("kvny_ktoa", &[]);
    let hot = run_scene("kvny_ktoa", &["atmosphere.isa_delta_c=25"]);
    let first = |r: &voltwake_sim::runner::RunReport, p: &str| r.series.get(p).unwrap().values[0];
    let d0 = first(&hot, "thermal/battery_temp_c") - first(&std, "thermal/battery_temp_c");
    assert!(
        (d0 - 25.0).abs() < 0.05,
        "initial battery temperature difference {d0} K"
    );
    let oat0 = first(&hot, "flight/oat_c") - first(&std, "flight/oat_c");
    assert!((oat0 - 25.0).abs() < 1e-6, "{oat0}");
    let d = metric(&hot, "max_temp_c.battery") - metric(&std, "max_temp_c.battery");
    assert!(
        d > 0.0 && d < 25.0,
        "peak battery temperature difference {d} K"
    );
}

#[test]
fn local_training_climbs_to_10000_ft_and_returns() {
    let r = run_scene("local_training", &[]);
    completed(&r);
    let alt = r.series.get("flight/alt_msl_m").unwrap();
    let top_ft = alt.max().unwrap() / 0.3048;
    assert!(
        (9950.0..10150.0).contains(&top_ft),
        "top of climb {top_ft} ft"
    );
    // A → A: ends within 1 km of Fox Field.
    let lat = r.series.get("flight/lat_deg").unwrap().last().unwrap();
    let lon = r.series.get("flight/lon_deg").unwrap().last().unwrap();
    let (d, _) = geodesic_inverse(lat, lon, KWJF.0, KWJF.1);
    assert!(d < 1000.0, "{d} m from KWJF");
    // Climbing 7,650 ft at maximum continuous power (≈ 49 kW shaft, ≈ 55 kW from the battery for
    // ≈ 15 min) takes most of an 87 %-SOH pack: the SOC drops by more than half.
    assert!(
        metric(&r, "final_soc") < 0.45,
        "{}",
        metric(&r, "final_soc")
    );
}

#[test]
fn infeasible_direct_route_reports_where_the_energy_ran_out() {
    // KPOC → KWJF straight over the San Gabriel mountains at high cruise altitude is beyond the
    // Velis's energy: the run ends with the time and segment where the battery gave out.
    let r = run_scene("kpoc_kwjf_direct", &[]);
    match &r.outcome {
        Outcome::EnergyExhausted { t_s, what } => {
            assert!(*t_s > 20.0 * 60.0, "{t_s}");
            assert!(what.contains("route.segments["), "{what}");
        }
        o => panic!("expected the energy to run out, got {}", o.describe()),
    }
    assert!(metric(&r, "final_soc") < 0.15);
}

#[test]
fn step_size_is_converged() {
    // The default step (assets/aircraft/velis_electro.toml, 0.05 s) against 2.5× finer: the
    // mission's energy and time agree to well below the model's own accuracy.
    let coarse = run_scene("kvny_ktoa", &[]);
    let fine = run_scene("kvny_ktoa", &["sim.dt_s=0.02"]);
    let d_soc = (metric(&coarse, "final_soc") - metric(&fine, "final_soc")).abs();
    assert!(d_soc < 1e-4, "{d_soc}");
    let d_t = (metric(&coarse, "flight_time_s") - metric(&fine, "flight_time_s")).abs();
    assert!(d_t < 1.0, "{d_t} s");
    assert!(coarse.ticks * 2 < fine.ticks);
}

#[test]
fn same_scene_twice_is_identical() {
    let a = run_scene("kvny_ktoa", &[]);
    let b = run_scene("kvny_ktoa", &[]);
    assert_eq!(
        serde_json::to_string(&a.metrics).unwrap(),
        serde_json::to_string(&b.metrics).unwrap()
    );
    assert_eq!(a.ticks, b.ticks);
    for p in a.series.paths() {
        assert_eq!(a.series.get(p), b.series.get(p), "{p}");
    }
}

#[test]
fn quadrotor_phase_energies_add_up() {
    // Conservation: the six phases partition the trip; their energies sum to the total.
    let r = run_scene("quadrotor_30nm_1000m", &[]);
    completed(&r);
    let phases = r.metrics["phases"].as_array().unwrap();
    let names: Vec<&str> = phases.iter().map(|p| p["name"].as_str().unwrap()).collect();
    assert_eq!(
        names,
        [
            "vertical_takeoff",
            "climb",
            "cruise",
            "descent",
            "approach",
            "vertical_landing"
        ]
    );
    let sum: f64 = phases
        .iter()
        .map(|p| p["energy_kwh"].as_f64().unwrap())
        .sum();
    let total = metric(&r, "energy_used_kwh");
    assert!((sum - total).abs() < 0.01 * total, "{sum} vs {total}");
    for p in phases {
        let e = p["energy_kwh"].as_f64().unwrap();
        let kw = p["avg_power_kw"].as_f64().unwrap();
        let s = p["duration_s"].as_f64().unwrap();
        assert!((kw * s / 3600.0 - e).abs() < 1e-3 * e.max(1.0), "{p}");
    }
}

fn save_rrd(out: &Path, csv: Option<&Path>) -> voltwake_sim::runner::RunReport {
    voltwake_cli::cmd_run::run_scene(&voltwake_cli::cmd_run::RunArgs {
        scene: Some(scene_path("kvny_ktoa")),
        save: Some(out.to_path_buf()),
        csv: csv.map(Path::to_path_buf),
        quiet: true,
        ..Default::default()
    })
    .unwrap()
}

#[test]
fn recording_and_csv_as_other_tools_read_them() {
    let dir = tempfile::tempdir().unwrap();
    let (a, b, csv, csv2) = (
        dir.path().join("a.rrd"),
        dir.path().join("b.rrd"),
        dir.path().join("a.csv"),
        dir.path().join("b.csv"),
    );
    save_rrd(&a, Some(&csv));
    // the same run again: the CSV export is byte-identical
    save_rrd(&b, Some(&csv2));
    assert_eq!(
        std::fs::read(&csv).unwrap(),
        std::fs::read(&csv2).unwrap(),
        "CSV of two runs of one scene"
    );
    // CSV: `t_s` first, then one column per scalar series named by its entity path.
    let text = std::fs::read_to_string(&csv).unwrap();
    let header: Vec<&str> = text.lines().next().unwrap().split(',').collect();
    assert_eq!(header[0], "t_s");
    for p in [
        "powertrain/throttle",
        "powertrain/rpm",
        "powertrain/shaft_power_kw",
        "flight/oat_c",
        "flight/kias",
        "flight/alt_msl_m",
        "battery/soc",
        "flight/rate_of_climb_mps",
        "thermal/motor_temp_c",
        "thermal/inverter_temp_c",
        "thermal/battery_temp_c",
        "battery/current_a",
        "battery/voltage_v",
        "battery/available_energy_kwh",
    ] {
        assert!(header.contains(&p), "CSV lacks {p}");
    }
    let rows = text.lines().count() - 1;
    assert!(rows > 10_000, "{rows} rows at 10 Hz for ~1100 s");
    // Every recorded series is documented.
    let doc = std::fs::read_to_string(repo_root().join("docs/entity-paths.md")).unwrap();
    for p in &header[1..] {
        assert!(
            doc.contains(&format!("`{p}`")),
            "{p} is not in docs/entity-paths.md"
        );
    }
    // The recording: Rerun's own CLI (PyPI rerun-sdk, same version) verifies it. (Two recordings
    // of one scene hold the same values, see `same_scene_twice_is_identical`, but not the same
    // bytes: Rerun stamps row and chunk ids with the wall clock, and its batcher splits pose
    // chunks differently from run to run.)
    let Some(rerun) = rerun_cli() else {
        missing_peer("the Rerun CLI 0.36.3 (PyPI rerun-sdk)");
        return;
    };
    let verify = std::process::Command::new(&rerun)
        .args(["rrd", "verify"])
        .arg(&a)
        .output()
        .unwrap();
    assert!(
        verify.status.success(),
        "rerun rrd verify: {}",
        String::from_utf8_lossy(&verify.stderr)
    );
    // No wall-clock column: the only timeline is `sim_time`.
    let print = std::process::Command::new(&rerun)
        .args(["rrd", "print", "-vv"])
        .arg(&a)
        .output()
        .unwrap();
    let listing = String::from_utf8_lossy(&print.stdout);
    assert!(
        listing.contains("sim_time"),
        "{}",
        &listing[..listing.len().min(2000)]
    );
    assert!(
        !listing.contains("log_time"),
        "wall-clock log_time column present"
    );
}

/// Share of the route checked at `label` (`1″`, `30″`) in a run's metrics.
fn share(r: &voltwake_sim::runner::RunReport, label: &str) -> f64 {
    r.metrics["terrain_coverage_by_resolution"]
        .as_array()
        .expect("terrain_coverage_by_resolution")
        .iter()
        .filter(|c| c["resolution"] == label)
        .map(|c| c["fraction"].as_f64().unwrap())
        .sum()
}

#[test]
fn la_scenes_are_fully_covered_by_the_terrain_mosaic() {
    // The five LA scenes use the 1″ tiles (34–35° N and 33–34° N, 119–118° W) and the 30″
    // GMTED2010 grid (all of the area): every route is checked in full, and the per-resolution
    // shares add up to the total.
    for name in [
        "kvny_ktoa",
        "kpoc_kwjf_direct",
        "kpoc_kwjf_west",
        "kemt_kwjf_direct",
        "local_training",
    ] {
        let r = run_scene(name, &[]);
        let cov = metric(&r, "terrain_coverage");
        let (fine, coarse) = (share(&r, "1″"), share(&r, "30″"));
        println!(
            "{name}: coverage {cov:.4} (1″ {fine:.3}, 30″ {coarse:.3}), min AGL {:.0} m over {}",
            metric(&r, "min_agl_m"),
            r.metrics["min_agl_resolution"]
        );
        assert!(cov > 0.9999, "{name}: {cov}");
        assert!((fine + coarse - cov).abs() < 1e-9, "{name}");
        assert!(metric(&r, "terrain_unchecked_fraction") < 1e-4, "{name}");
        // A minimum read on the 30″ grid carries the warning, and only then.
        let on_coarse = r.metrics["min_agl_resolution"] == "30″";
        assert_eq!(
            r.metrics["min_agl_warning"].is_string(),
            on_coarse,
            "{name}"
        );
        match name {
            // KVNY (34.21 N 118.49 W) to KTOA (33.80 N 118.34 W) lies west of 118° W, inside the
            // two 1″ tiles; only their water voids could fall through to 30″.
            "kvny_ktoa" => assert!(fine > 0.95 && !on_coarse, "{fine}"),
            // Brackett (117.78 W) is east of 118° W, where only the 30″ grid has data.
            "kpoc_kwjf_direct" | "kpoc_kwjf_west" => assert!(coarse > 0.05, "{name}: {coarse}"),
            _ => {}
        }
    }
}
