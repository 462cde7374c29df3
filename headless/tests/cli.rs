//! The `voltwake` binary as a user calls it: exit codes, bad input, atomic outputs.

mod common;
use common::{repo, text, voltwake};
use std::path::{Path, PathBuf};
use std::process::Command;
use voltwake_sim::scenario::fixtures::route_scene_toml;

fn write(dir: &Path, name: &str, body: &str) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, body).unwrap();
    p
}

/// A short valid scene (no terrain) in `dir`, with extra TOML appended to `[route]`'s segments.
fn hop_scene(dir: &Path, extra_segment: &str) -> PathBuf {
    let segments = format!(
        r#"[[route.segments]]
type = "cruise"
airspeed_kias = 90.0
heading_deg = 0.0
duration_s = 30.0
{extra_segment}"#
    );
    let body = route_scene_toml(
        "cli hop",
        &repo().join("assets/aircraft/velis_electro.toml"),
        2000.0,
        &segments,
    );
    write(dir, "hop.toml", &body)
}

#[test]
fn malformed_scene_names_file_line_column_and_field() {
    let dir = tempfile::tempdir().unwrap();
    let scene = hop_scene(dir.path(), "");
    let body = std::fs::read_to_string(&scene)
        .unwrap()
        .replace("airspeed_kias = 90.0", "airspeed_kias = \"fast\"");
    std::fs::write(&scene, body).unwrap();
    let out = voltwake(&["run", scene.to_str().unwrap(), "--no-record"], dir.path());
    let t = text(&out);
    assert_eq!(out.status.code(), Some(1), "{t}");
    assert!(t.contains("hop.toml"), "names the file: {t}");
    assert!(t.contains("route.segments[0]"), "names the field: {t}");
    assert!(t.contains("expected f64"), "says what is wrong: {t}");
    assert!(t.contains("hop.toml:1"), "gives line and column: {t}");
    assert!(!t.contains("panicked"), "{t}");
}

#[test]
fn unknown_field_and_bad_override_are_rejected() {
    let dir = tempfile::tempdir().unwrap();
    let scene = hop_scene(dir.path(), "");
    let out = voltwake(
        &[
            "run",
            scene.to_str().unwrap(),
            "--no-record",
            "--set",
            "atmosphere.isa_delta_cc=5",
        ],
        dir.path(),
    );
    let t = text(&out);
    assert_eq!(out.status.code(), Some(1), "{t}");
    assert!(t.contains("isa_delta_cc"), "{t}");
    let out = voltwake(
        &[
            "run",
            scene.to_str().unwrap(),
            "--no-record",
            "--set",
            "aircraft.battery.soh=high",
        ],
        dir.path(),
    );
    let t = text(&out);
    assert_eq!(out.status.code(), Some(1), "{t}");
    assert!(t.contains("soh"), "{t}");
}

#[test]
fn missing_asset_is_named() {
    let dir = tempfile::tempdir().unwrap();
    let scene = hop_scene(dir.path(), "");
    let body = std::fs::read_to_string(&scene)
        .unwrap()
        .replace("velis_electro.toml", "no_such_aircraft.toml");
    std::fs::write(&scene, body).unwrap();
    let out = voltwake(&["validate", scene.to_str().unwrap()], dir.path());
    let t = text(&out);
    assert_ne!(out.status.code(), Some(0), "{t}");
    assert!(t.contains("no_such_aircraft.toml"), "{t}");
}

/// A user error prints its message only, even with `RUST_BACKTRACE=1` (issue 14, item 5).
#[test]
fn user_errors_print_no_backtrace() {
    let dir = tempfile::tempdir().unwrap();
    let missing = dir.path().join("no_such_scene.toml");
    for bt in ["1", "full"] {
        let out = Command::new(env!("CARGO_BIN_EXE_voltwake"))
            .args(["run", missing.to_str().unwrap()])
            .current_dir(dir.path())
            .env("RUST_BACKTRACE", bt)
            .env_remove("DISPLAY")
            .env_remove("WAYLAND_DISPLAY")
            .output()
            .expect("voltwake runs");
        let t = text(&out);
        assert_eq!(out.status.code(), Some(1), "{t}");
        assert!(t.contains("no_such_scene.toml"), "{t}");
        // Each cause once (the message already quotes the I/O error).
        assert_eq!(t.matches("No such file or directory").count(), 1, "{t}");
        assert!(
            !t.contains("stack backtrace") && !t.contains("Stack backtrace") && !t.contains("0: "),
            "RUST_BACKTRACE={bt}: {t}"
        );
    }
}

/// `validate` on a folder without scenes is an error, not a silent success.
#[test]
fn validate_on_an_empty_folder_fails() {
    let dir = tempfile::tempdir().unwrap();
    let empty = dir.path().join("empty");
    std::fs::create_dir(&empty).unwrap();
    let out = voltwake(&["validate", empty.to_str().unwrap()], dir.path());
    let t = text(&out);
    assert_eq!(out.status.code(), Some(1), "{t}");
    assert!(t.contains("empty") && t.contains("no scene files"), "{t}");
}

#[test]
fn untrimmable_segment_fails_without_a_recording() {
    // A climb at 3,000 ft/min is far beyond the Velis's power (≈ 550 ft/min at maximum
    // continuous power, SPEC §2 data): validation and the run must say which segment and why.
    let dir = tempfile::tempdir().unwrap();
    let scene = hop_scene(
        dir.path(),
        r#"[[route.segments]]
type = "climb"
airspeed_kias = 75.0
climb_rate_fpm = 3000.0
to_alt_ft = 6000.0
heading_deg = 0.0
"#,
    );
    let out = voltwake(&["validate", scene.to_str().unwrap()], dir.path());
    let t = text(&out);
    assert_ne!(out.status.code(), Some(0), "{t}");
    assert!(t.contains("segments[1]"), "{t}");
    let rrd = dir.path().join("out.rrd");
    let out = voltwake(
        &[
            "run",
            scene.to_str().unwrap(),
            "--save",
            rrd.to_str().unwrap(),
        ],
        dir.path(),
    );
    let t = text(&out);
    assert_eq!(out.status.code(), Some(1), "{t}");
    assert!(t.contains("segments[1]"), "{t}");
    assert!(
        !rrd.exists(),
        "no .rrd under the requested name after a failed run"
    );
    let leftovers: Vec<_> = std::fs::read_dir(dir.path())
        .unwrap()
        .filter_map(|e| e.ok())
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|n| n.contains("rrd"))
        .collect();
    assert!(leftovers.is_empty(), "temporary files left: {leftovers:?}");
}

#[test]
fn hostile_tiff_is_a_clear_error() {
    // A TIFF header that declares a 2^31 × 2^31 image in a 100-byte file: refused before any
    // allocation, with the file named.
    let dir = tempfile::tempdir().unwrap();
    let mut tif = vec![b'I', b'I', 42, 0, 8, 0, 0, 0];
    let entries: [(u16, u16, u32, u32); 4] = [
        (256, 4, 1, 0x8000_0000), // ImageWidth
        (257, 4, 1, 0x8000_0000), // ImageLength
        (258, 3, 1, 16),          // BitsPerSample
        (273, 4, 1, 0),           // StripOffsets
    ];
    tif.extend_from_slice(&(entries.len() as u16).to_le_bytes());
    for (tag, ty, n, v) in entries {
        tif.extend_from_slice(&tag.to_le_bytes());
        tif.extend_from_slice(&ty.to_le_bytes());
        tif.extend_from_slice(&n.to_le_bytes());
        tif.extend_from_slice(&v.to_le_bytes());
    }
    tif.extend_from_slice(&[0; 4]);
    tif.resize(100, 0);
    std::fs::write(dir.path().join("hostile.tif"), &tif).unwrap();
    let scene = hop_scene(dir.path(), "");
    let body = std::fs::read_to_string(&scene).unwrap().replace(
        "[aircraft]",
        "[terrain]\nsources = [\"hostile.tif\"]\n[aircraft]",
    );
    std::fs::write(&scene, body).unwrap();
    let out = voltwake(&["run", scene.to_str().unwrap(), "--no-record"], dir.path());
    let t = text(&out);
    assert_eq!(out.status.code(), Some(1), "{t}");
    assert!(t.contains("hostile.tif"), "{t}");
    assert!(!t.contains("panicked"), "{t}");
}

#[test]
fn every_reference_scene_validates() {
    let out = voltwake(&["validate", "scenes"], &repo());
    let t = text(&out);
    assert_eq!(out.status.code(), Some(0), "{t}");
}

#[test]
fn incomplete_mission_exits_2_with_the_outcome_and_keeps_its_outputs() {
    // 30 % SOC and a 40-minute cruise: the battery runs out (the Velis flies ≈ 35 kW at
    // 90 KCAS from ≈ 22 kWh usable: 30 % would last ≈ 11 min even without the voltage sag that
    // reaches the cut-off sooner).
    let dir = tempfile::tempdir().unwrap();
    let scene = hop_scene(
        dir.path(),
        r#"[[route.segments]]
type = "cruise"
airspeed_kias = 90.0
heading_deg = 0.0
duration_s = 2400.0
"#,
    );
    let metrics = dir.path().join("m.json");
    let out = voltwake(
        &[
            "run",
            scene.to_str().unwrap(),
            "--no-record",
            "--set",
            "aircraft.battery.initial_soc=0.3",
            "--metrics",
            metrics.to_str().unwrap(),
        ],
        dir.path(),
    );
    let t = text(&out);
    assert_eq!(out.status.code(), Some(2), "{t}");
    assert!(t.contains("battery"), "{t}");
    let m: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&metrics).unwrap()).unwrap();
    assert_eq!(m["outcome"]["kind"], "energy_exhausted", "{m}");
    let t_end = m["outcome"]["t_s"].as_f64().unwrap();
    assert!(
        t_end > 30.0 && t_end < 0.3 * 22.0 / 35.0 * 3600.0 + 30.0,
        "{t_end}"
    );
}

/// Issue 14: streaming to an address where no viewer listens ends with an error naming the
/// address within the live flush timeout (5 s), instead of hanging.
#[test]
fn connect_to_a_closed_port_fails_within_seconds() {
    // a port that was free a moment ago and is closed now
    let port = std::net::TcpListener::bind("127.0.0.1:0")
        .unwrap()
        .local_addr()
        .unwrap()
        .port();
    let url = format!("rerun+http://127.0.0.1:{port}/proxy");
    let t0 = std::time::Instant::now();
    let o = voltwake(
        &["run", "scenes/kvny_ktoa.toml", "-q", "--connect", &url],
        &repo(),
    );
    let secs = t0.elapsed().as_secs_f64();
    let t = text(&o);
    assert!(!o.status.success(), "{t}");
    assert!(
        t.contains(&url) && t.contains("did not take the recording"),
        "{t}"
    );
    assert!(secs < 30.0, "took {secs} s");
}

/// Issue 14: a recording that grows past its disk budget stops the run there, exit 2, and the
/// file it leaves is a complete recording of the run up to that moment (the viewer's own
/// `rrd verify` reads it when the viewer is installed); a folder the user named is created only
/// with `--mkdir`.
#[test]
fn recording_over_its_disk_budget_stops_the_run_with_a_complete_file() {
    let dir = tempfile::tempdir().unwrap();
    let rrd = dir.path().join("new/folder/run.rrd");
    let args = |extra: &[&str]| {
        let mut a = vec![
            "run".to_owned(),
            "scenes/local_training.toml".to_owned(),
            "-q".to_owned(),
            // 60 s of flight: the series are estimated well under 1 MiB before the run, the
            // terrain mesh and the flight then pass it
            "--set".to_owned(),
            "sim.max_time_s=60".to_owned(),
            "--save".to_owned(),
            rrd.display().to_string(),
            "--max-rrd-mb".to_owned(),
            "1".to_owned(),
        ];
        a.extend(extra.iter().map(|s| s.to_string()));
        a
    };
    let run = |a: Vec<String>| voltwake(&a.iter().map(String::as_str).collect::<Vec<_>>(), &repo());
    let o = run(args(&[]));
    let t = text(&o);
    assert_eq!(o.status.code(), Some(1), "{t}");
    assert!(t.contains("does not exist") && t.contains("--mkdir"), "{t}");
    assert!(
        !dir.path().join("new").exists(),
        "no folder made without --mkdir"
    );

    let o = run(args(&["--mkdir"]));
    let t = text(&o);
    assert_eq!(o.status.code(), Some(2), "{t}");
    assert!(t.contains("disk budget of 1.0 MiB"), "{t}");
    let size = std::fs::metadata(&rrd).unwrap().len();
    // stopped at the first flush past 1 MiB
    assert!(size > 1 << 20, "{size} bytes");
    let partials: Vec<_> = std::fs::read_dir(rrd.parent().unwrap())
        .unwrap()
        .flatten()
        .filter(|e| e.file_name().to_string_lossy().contains(".partial-"))
        .collect();
    assert!(partials.is_empty());
    if let Ok(v) = std::process::Command::new("rerun")
        .args(["rrd", "verify"])
        .arg(&rrd)
        .output()
    {
        assert!(v.status.success(), "{}", text(&v));
    }
}
