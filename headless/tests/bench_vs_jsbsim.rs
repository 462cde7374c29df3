//! `voltwake bench --vs-jsbsim` and its JSBSim driver (`scripts/bench/jsbsim_c172_cruise.py`):
//! behaviour only, never speed (the speed target lives in the benchmark and BENCHMARKS.md).
//!
//! The driver's c172 trims and holds its cruise; a cruise it cannot trim is reported as a
//! failure; the bench prints and writes a positive ratio; a Python without jsbsim gets a clear
//! error that says how to install it. Skipped (printing "skipped: …", passing) when the Python
//! of `VOLTWAKE_PYTHON` / `.venv/bin/python` has no jsbsim, unless `VOLTWAKE_REQUIRE_PEERS=1`
//! (CI), where that is a failure.

use std::path::Path;
use std::process::{Command, Output};
use voltwake_cli::cmd_bench::vs_jsbsim::{driver_script, python};

fn require_peers() -> bool {
    std::env::var("VOLTWAKE_REQUIRE_PEERS").is_ok_and(|v| v == "1")
}

/// `true` (after printing why) when the test must be skipped; panics under
/// `VOLTWAKE_REQUIRE_PEERS=1`.
fn skip(why: &str) -> bool {
    if require_peers() {
        panic!("VOLTWAKE_REQUIRE_PEERS=1 but the JSBSim comparison cannot run: {why}");
    }
    println!("skipped: {why}");
    true
}

fn driver(args: &[&str]) -> Option<Output> {
    match Command::new(python())
        .arg(driver_script())
        .args(args)
        .output()
    {
        Ok(o) if o.status.code() == Some(3) => {
            skip(&format!(
                "jsbsim not installed for {} (pip install -r tests/python/requirements.txt): {}",
                python().display(),
                String::from_utf8_lossy(&o.stderr).trim()
            ));
            None
        }
        Ok(o) => Some(o),
        Err(e) => {
            skip(&format!("{} not runnable: {e}", python().display()));
            None
        }
    }
}

fn json(bytes: &[u8]) -> serde_json::Value {
    serde_json::from_slice(bytes)
        .unwrap_or_else(|e| panic!("not JSON ({e}): {}", String::from_utf8_lossy(bytes)))
}

#[test]
fn jsbsim_c172_trims_and_holds_level_cruise_at_120_hz() {
    let Some(o) = driver(&["--seconds", "60", "--repeat", "1"]) else {
        return;
    };
    assert!(
        o.status.success(),
        "driver failed: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    let v = json(&o.stdout);
    assert_eq!(v["cruise_ok"], true);
    assert!(
        (v["dt_s"].as_f64().unwrap() - 1.0 / 120.0).abs() < 1e-12,
        "{}",
        v["dt_s"]
    );
    assert_eq!(v["steps"], 7200);
    assert!((v["sim_seconds"].as_f64().unwrap() - 60.0).abs() < 1e-6);
    let run = &v["runs"][0];
    let trim = &run["trim"];
    assert_eq!(trim["converged"], true, "{trim}");
    assert!(
        (trim["alt_ft"].as_f64().unwrap() - 4000.0).abs() < 1.0,
        "{trim}"
    );
    assert!(
        (trim["ktas"].as_f64().unwrap() - 100.0).abs() < 0.5,
        "{trim}"
    );
    let th = trim["throttle"].as_f64().unwrap();
    assert!(th > 0.3 && th < 1.0, "cruise throttle {th}");
    // Controls held at their trimmed values: a minute later it is still in level cruise.
    let d = &run["drift"];
    assert!(d["max_alt_drift_ft"].as_f64().unwrap() < 10.0, "{d}");
    assert!(d["max_speed_drift_kt"].as_f64().unwrap() < 1.0, "{d}");
    assert!(d["max_bank_deg"].as_f64().unwrap() < 2.0, "{d}");
    assert!(run["wall_s"].as_f64().unwrap() > 0.0);
}

#[test]
fn jsbsim_driver_reports_a_cruise_it_cannot_trim() {
    // 30 KTAS is far below the c172's stall speed.
    let Some(o) = driver(&["--seconds", "10", "--repeat", "1", "--ktas", "30"]) else {
        return;
    };
    assert_eq!(
        o.status.code(),
        Some(4),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    let v = json(&o.stdout);
    assert_eq!(v["cruise_ok"], false);
    assert_eq!(v["runs"][0]["trim"]["converged"], false, "{v}");
}

fn voltwake_bench(extra_env: &[(&str, &Path)], out: &Path) -> Output {
    let mut c = Command::new(env!("CARGO_BIN_EXE_voltwake"));
    c.args(["bench", "--vs-jsbsim", "--rounds", "1", "--repeat", "1"])
        .args(["--jsbsim-seconds", "30", "--json"])
        .arg(out);
    for (k, v) in extra_env {
        c.env(k, v);
    }
    c.output().expect("voltwake runs")
}

#[test]
fn bench_vs_jsbsim_prints_and_writes_a_positive_ratio() {
    if driver(&["--seconds", "1", "--repeat", "1"]).is_none() {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("vs.json");
    let o = voltwake_bench(&[], &out);
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(
        o.status.success(),
        "{text}{}",
        String::from_utf8_lossy(&o.stderr)
    );
    assert!(text.contains("µs per simulated second"), "{text}");
    assert!(text.contains("target ≥ 13×"), "{text}");
    let v = json(&std::fs::read(&out).unwrap());
    let ratio = v["ratio_per_sim_second"].as_f64().unwrap();
    assert!(ratio.is_finite() && ratio > 0.0, "{v}");
    assert!(v["ratio_per_step"].as_f64().unwrap() > 0.0, "{v}");
    assert!(v["meets_target"].is_boolean());
    assert_eq!(v["target_ratio"], 13.0);
    assert!(v["voltwake"]["us_per_sim_s"].as_f64().unwrap() > 0.0);
    assert!(
        (v["voltwake"]["mean_step_s"].as_f64().unwrap() - 0.05).abs() < 1e-3,
        "{v}"
    );
    assert!(v["jsbsim"]["us_per_sim_s"].as_f64().unwrap() > 0.0);
    assert!((v["jsbsim"]["dt_s"].as_f64().unwrap() - 1.0 / 120.0).abs() < 1e-12);
    if Path::new("/proc/loadavg").exists() {
        assert!(v["load_1min_start"].as_f64().unwrap() >= 0.0, "{v}");
        assert!(v["load_1min_end"].as_f64().unwrap() >= 0.0, "{v}");
    }
}

#[cfg(unix)]
#[test]
fn bench_vs_jsbsim_without_jsbsim_says_how_to_install_it() {
    use std::os::unix::fs::PermissionsExt;
    // The same Python, isolated from its site-packages: jsbsim cannot be imported.
    let py = python();
    if Command::new(&py)
        .args(["-I", "-S", "-c", "pass"])
        .output()
        .is_err()
    {
        skip(&format!("{} not runnable", py.display()));
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let wrapper = dir.path().join("python-without-site");
    std::fs::write(
        &wrapper,
        format!("#!/bin/sh\nexec '{}' -I -S \"$@\"\n", py.display()),
    )
    .unwrap();
    std::fs::set_permissions(&wrapper, std::fs::Permissions::from_mode(0o755)).unwrap();
    let out = dir.path().join("vs.json");
    let o = voltwake_bench(&[("VOLTWAKE_PYTHON", &wrapper)], &out);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(1), "{err}");
    assert!(err.contains("JSBSim is not installed"), "{err}");
    assert!(
        err.contains("pip install -r tests/python/requirements.txt"),
        "{err}"
    );
    assert!(!out.exists(), "no JSON on failure");
}
