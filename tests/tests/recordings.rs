//! Recordings as a reviewer opens them (issue 13): a blueprint inside every recording, spatial
//! entities under `world/` with each trail beside its posed entity and one per strategy, no
//! sample the simulation did not produce, few chunks, and the run's properties. Checked with the
//! viewer's own CLI (`rerun rrd stats` / `print`, PyPI rerun-sdk 0.36.3) where it is installed.

use std::path::Path;
use voltwake_tests::{missing_peer, rerun_cli, scene_path};

fn save(scene: &str, out: &Path, set: &[&str]) -> voltwake_sim::runner::RunReport {
    voltwake_cli::cmd_run::run_scene(&voltwake_cli::cmd_run::RunArgs {
        scene: Some(scene_path(scene)),
        save: Some(out.to_path_buf()),
        set: set.iter().map(|s| s.to_string()).collect(),
        quiet: true,
        ..Default::default()
    })
    .unwrap()
}

fn rrd(rerun: &Path, args: &[&str], file: &Path) -> String {
    let o = std::process::Command::new(rerun)
        .arg("rrd")
        .args(args)
        .arg(file)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    String::from_utf8_lossy(&o.stdout).into_owned()
}

/// `num_chunks = 3 536` → 3536.
fn stat(stats: &str, key: &str) -> u64 {
    let line = stats
        .lines()
        .find(|l| l.trim_start().starts_with(key))
        .unwrap_or_else(|| panic!("no {key} in\n{stats}"));
    line.split('=')
        .nth(1)
        .unwrap()
        .replace([' ', '\u{a0}', '\u{202f}'], "")
        .trim()
        .parse()
        .unwrap()
}

#[test]
fn fault_recording_frames_trails_and_first_samples() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("fault.rrd");
    let r = save("rooftop_approach_rotor1_fault", &out, &[]);
    // no rotor, motor or inverter sample before the first tick (the zeros the state was built
    // with): every rotor series starts after t = 0 and with what the step computed
    for s in ["mirror", "ftca"] {
        for leaf in [
            "rotor/1/power_kw",
            "motor/1/winding_temp_c",
            "inverter/1/temp_c",
        ] {
            let series = r.series.get(&format!("strategy/{s}/{leaf}")).unwrap();
            assert!(
                series.t_s[0] > 0.0,
                "{s} {leaf} starts at {}",
                series.t_s[0]
            );
        }
        let p = r
            .series
            .get(&format!("strategy/{s}/rotor/1/power_kw"))
            .unwrap();
        assert!(
            p.values[0] > 10.0,
            "{s}: rotor 1 at {} kW in hover",
            p.values[0]
        );
    }
    let Some(rerun) = rerun_cli() else {
        missing_peer("the Rerun CLI 0.36.3 (PyPI rerun-sdk)");
        return;
    };
    let stats = rrd(&rerun, &["stats"], &out);
    for s in ["mirror", "ftca"] {
        // the pose and its trail side by side under world/, the trail in appended segments
        assert!(
            stats.contains(&format!("/world/strategy/{s}/aircraft:")),
            "{stats}"
        );
        assert!(
            stats.contains(&format!("/world/strategy/{s}/aircraft_trail/000000:")),
            "{s} trail\n{stats}"
        );
        assert!(!stats.contains(&format!("/strategy/{s}/aircraft/path")));
    }
    let print = rrd(&rerun, &["print"], &out);
    assert!(print.contains("Blueprint"), "no blueprint store");
}

#[test]
fn commute_recording_is_lean_named_and_opens_on_its_blueprint() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("commute.rrd");
    save("kvny_ktoa", &out, &[]);
    let Some(rerun) = rerun_cli() else {
        missing_peer("the Rerun CLI 0.36.3 (PyPI rerun-sdk)");
        return;
    };
    let stats = rrd(&rerun, &["stats"], &out);
    // 32 series × 11,000 samples in chunks of 4,096 rows, poses, trail segments, statics:
    // a few hundred chunks (3,536 when series were flushed every 10 s of flight)
    let chunks = stat(&stats, "num_chunks");
    assert!(chunks < 400, "{chunks} chunks");
    assert!(
        stats.contains("/world/aircraft_trail/000017:"),
        "18 one-minute trail segments"
    );
    // -vvv prints the values: the blueprint's view classes, the name and the properties
    let print = rrd(&rerun, &["print", "-vvv"], &out);
    for needle in [
        "Blueprint",
        "KVNY to KTOA commute",
        "Velis Electro class trainer",
        "completed at t = ",
        "TimeSeries",
        "TextLog",
    ] {
        assert!(print.contains(needle), "recording lacks `{needle}`");
    }
}

/// Every series a vehicle's blueprint plots is one the vehicle records (a misspelt path would
/// open as an empty plot), and every vehicle class of the reference scenes has a blueprint.
#[test]
fn every_plotted_series_is_recorded() {
    for (scene, set) in [
        ("kvny_ktoa", "sim.max_time_s=30"),
        ("quadrotor_30nm_1000m", "sim.max_time_s=30"),
        ("rooftop_approach_rotor1_fault", "sim.max_time_s=2"),
        ("egenius_record_2000km", "sim.max_time_s=600"),
        ("uav_tilt_trirotor_isr", "sim.max_time_s=600"),
    ] {
        let loaded =
            voltwake_cli::cmd_run::load_with_overrides(&scene_path(scene), &[set.to_owned()])
                .unwrap();
        let mut sim = voltwake_sim::vehicle::build(&loaded).unwrap();
        let layout = sim.layout().unwrap_or_else(|| panic!("{scene}: no layout"));
        let r = voltwake_sim::runner::run(sim.as_mut(), None, None);
        let plotted = layout.plotted_series();
        assert!(
            plotted.len() >= 10,
            "{scene}: {} series plotted",
            plotted.len()
        );
        for p in plotted {
            assert!(
                r.series.get(p).is_some(),
                "{scene}: the layout plots `{p}`, never recorded"
            );
        }
    }
}
