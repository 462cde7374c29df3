//! One metrics schema for every vehicle class (`docs/metrics.md`): the common keys have the same
//! JSON types in a fixed-wing, quadrotor, lift+cruise, hybrid and design-mission run, and the
//! accumulated metrics do not depend on the output rate (they are taken at the simulation step).

use serde_json::Value;
use voltwake_sim::metrics::METRICS_SCHEMA_VERSION;
use voltwake_sim::metrics::lookup;
use voltwake_tests::{metric, run_scene};

/// The common keys and the JSON types each may take.
const COMMON: &[(&str, &[&str])] = &[
    ("metrics_schema", &["number"]),
    ("flight_time_s", &["number"]),
    ("distance_m", &["number"]),
    ("final_soc", &["number"]),
    ("final_available_energy_kwh", &["number"]),
    ("energy_used_kwh", &["number"]),
    ("min_agl_m", &["number", "null"]),
    ("min_agl_resolution", &["string", "null"]),
    ("min_agl_warning", &["string", "null"]),
    ("terrain_coverage", &["number"]),
    ("terrain_coverage_by_resolution", &["array"]),
    ("terrain_unchecked_fraction", &["number"]),
    ("terrain_checked_length_m", &["number"]),
    ("terrain_note", &["string"]),
    ("max_temp_c", &["object"]),
    ("temp_limits_c", &["object"]),
    ("limit_exceedances", &["array"]),
];

fn type_of(v: &Value) -> &'static str {
    match v {
        Value::Null => "null",
        Value::Bool(_) => "bool",
        Value::Number(_) => "number",
        Value::String(_) => "string",
        Value::Array(_) => "array",
        Value::Object(_) => "object",
    }
}

fn check_common(scene: &str, m: &Value) {
    for (key, types) in COMMON {
        let v = m
            .get(key)
            .unwrap_or_else(|| panic!("{scene}: no `{key}` in {m}"));
        assert!(
            types.contains(&type_of(v)),
            "{scene}: `{key}` is a {} ({v}), expected {types:?}",
            type_of(v)
        );
    }
    assert_eq!(
        m["metrics_schema"].as_u64(),
        Some(METRICS_SCHEMA_VERSION as u64)
    );
    for (c, t) in m["max_temp_c"].as_object().unwrap() {
        assert!(t.as_f64().is_some_and(f64::is_finite), "{scene}: {c} {t}");
    }
    let d = m["distance_m"].as_f64().unwrap();
    assert!(d > 0.0, "{scene}: distance {d}");
    let cov = m["terrain_coverage"].as_f64().unwrap();
    let unchecked = m["terrain_unchecked_fraction"].as_f64().unwrap();
    assert!((cov + unchecked - 1.0).abs() < 1e-9, "{scene}");
}

#[test]
fn every_vehicle_class_reports_the_same_common_keys_with_the_same_types() {
    // fixed-wing, quadrotor, lift+cruise (each strategy too), hybrid, design-mission calculator
    let scenes = [
        "kvny_ktoa",
        "quadrotor_30nm_1000m",
        "rooftop_approach_rotor1_fault",
        "egenius_record_2000km",
        "sf_sj_design_mission",
    ];
    for scene in scenes {
        let r = run_scene(scene, &[]);
        let m = Value::Object(r.metrics.clone());
        check_common(scene, &m);
        if let Some(Value::Object(per)) = m.get("strategies") {
            assert!(per.len() >= 2, "{scene}: {per:?}");
            for (name, sm) in per {
                check_common(&format!("{scene} strategy {name}"), sm);
            }
        }
    }
}

#[test]
fn temperatures_are_keyed_by_component_for_each_class() {
    let fw = run_scene("kvny_ktoa", &[]);
    let keys = |r: &voltwake_sim::runner::RunReport| -> Vec<String> {
        r.metrics["max_temp_c"]
            .as_object()
            .unwrap()
            .keys()
            .cloned()
            .collect()
    };
    assert_eq!(keys(&fw), ["battery", "inverter", "motor"]);
    // the Velis chain declares its limits (assets/aircraft/velis_electro/powertrain.toml)
    assert_eq!(metric(&fw, "temp_limits_c.battery"), 60.0);
    let lc = run_scene("vertiport_building", &[]);
    assert_eq!(
        keys(&lc),
        ["battery", "inverter", "motor_magnet", "motor_winding"]
    );
    // the hottest winding of the nine drives is the peak over the rotors' own peaks
    let rotors = lc.metrics["rotors"].as_array().unwrap();
    let peak = rotors
        .iter()
        .map(|r| r["peak_winding_temp_c"].as_f64().unwrap())
        .fold(f64::NEG_INFINITY, f64::max);
    assert!((metric(&lc, "max_temp_c.motor_winding") - peak).abs() < 1e-9);
    let q = run_scene("quadrotor_30nm_1000m", &[]);
    assert_eq!(keys(&q), ["battery"]);
}

#[test]
fn accumulated_metrics_do_not_change_with_the_output_rate() {
    let runs: Vec<_> = ["1", "10", "50"]
        .iter()
        .map(|hz| run_scene("kvny_ktoa", &[&format!("sim.output_hz={hz}")]))
        .collect();
    let keys = [
        "energy_used_kwh",
        "distance_m",
        "flight_time_s",
        "final_soc",
        "min_agl_m",
        "max_temp_c.battery",
        "max_temp_c.motor",
        "max_temp_c.inverter",
    ];
    // the recordings themselves do differ (50 Hz asked, every 0.05 s step given: 20×)
    let n = |i: usize| runs[i].series.get("battery/power_kw").unwrap().t_s.len() as f64;
    assert!((n(2) / n(0) - 20.0).abs() < 0.5, "{} vs {}", n(2), n(0));
    for k in keys {
        let v: Vec<f64> = runs.iter().map(|r| metric(r, k)).collect();
        assert!(
            v.iter().all(|x| *x == v[0]),
            "{k} changes with the output rate: {v:?} at 1, 10, 50 Hz"
        );
    }
    assert_eq!(
        lookup(&Value::Object(runs[0].metrics.clone()), "limit_exceedances"),
        lookup(&Value::Object(runs[2].metrics.clone()), "limit_exceedances")
    );
    // Independent of the accumulator: the trapezoid of the 50 Hz recorded battery power agrees
    // with the step integral to well within the recording's sampling error.
    let p = runs[2].series.get("battery/power_kw").unwrap();
    let e_rec_kwh: f64 = p
        .t_s
        .windows(2)
        .zip(p.values.windows(2))
        .map(|(t, v)| 0.5 * (v[0] + v[1]) * (t[1] - t[0]))
        .sum::<f64>()
        / 3600.0;
    let e = metric(&runs[2], "energy_used_kwh");
    assert!(
        (e_rec_kwh - e).abs() < 2e-3 * e,
        "recorded {e_rec_kwh} kWh vs {e} kWh"
    );
}
