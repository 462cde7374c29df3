//! The `sweep`, `sweep-merge`, `synth-logs` and `fit` commands, called as the CLI calls them.

use clap::Parser;
use std::path::{Path, PathBuf};
use voltwake_cli::{cmd_fit, cmd_sweep, cmd_synth_logs};
use voltwake_sim::scenario::fixtures::route_scene_toml;

#[derive(Parser, Debug)]
enum Cmd {
    Sweep(cmd_sweep::SweepArgs),
    SweepMerge(cmd_sweep::SweepMergeArgs),
    SynthLogs(cmd_synth_logs::SynthLogsArgs),
    Fit(cmd_fit::FitArgs),
}

fn parse(args: &[&str]) -> Cmd {
    Cmd::try_parse_from(std::iter::once("voltwake").chain(args.iter().copied())).unwrap()
}

fn repo() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("..")
}

fn hop(dir: &Path) -> PathBuf {
    let text = route_scene_toml(
        "cli hop",
        &repo().join("assets/aircraft/velis_electro.toml"),
        2000.0,
        r#"[[route.segments]]
type = "climb"
airspeed_kias = 75.0
power = "max_continuous"
to_alt_ft = 3000.0
heading_deg = 0.0
[[route.segments]]
type = "cruise"
airspeed_kias = 90.0
heading_deg = 0.0
duration_s = 60.0
[[route.segments]]
type = "descend"
airspeed_kias = 80.0
to_alt_ft = 2500.0
heading_deg = 0.0
"#,
    );
    let p = dir.join("hop.toml");
    std::fs::write(&p, text).unwrap();
    p
}

#[test]
fn sweep_shards_and_merge_from_the_command_line() {
    let tmp = tempfile::tempdir().unwrap();
    let scene = hop(tmp.path());
    let s = scene.to_str().unwrap();
    let full = tmp.path().join("full");
    let vary = [
        "--vary",
        "atmosphere.isa_delta_c=-10:20:3",
        "--vary",
        "aircraft.battery.initial_temp_c=15:35:2",
    ];
    let run = |extra: &[&str], out: &Path| {
        let mut a = vec!["sweep", s];
        a.extend_from_slice(&vary);
        a.extend_from_slice(extra);
        a.extend_from_slice(&["--out", out.to_str().unwrap(), "--quiet"]);
        match parse(&a) {
            Cmd::Sweep(x) => cmd_sweep::run(&x).unwrap(),
            _ => unreachable!(),
        }
    };
    run(&["--threads", "2"], &full);
    let mut shard_dirs = Vec::new();
    for k in 0..2 {
        let d = tmp.path().join(format!("s{k}"));
        run(&["--shard", &format!("{k}/2"), "--threads", "1"], &d);
        shard_dirs.push(d);
    }
    let merged = tmp.path().join("merged");
    let mut a = vec!["sweep-merge"];
    a.extend(shard_dirs.iter().map(|d| d.to_str().unwrap()));
    a.extend_from_slice(&["--out", merged.to_str().unwrap(), "--quiet"]);
    match parse(&a) {
        Cmd::SweepMerge(x) => cmd_sweep::run_merge(&x).unwrap(),
        _ => unreachable!(),
    }
    let read = |d: &Path| std::fs::read_to_string(d.join("runs.csv")).unwrap();
    assert_eq!(read(&full), read(&merged));
    assert_eq!(read(&full).lines().count(), 7);
    assert!(
        full.join("final_soc_vs_atmosphere.isa_delta_c.png")
            .exists()
    );
    // A bad variable is an error naming the field, before anything runs.
    let mut a = vec![
        "sweep",
        s,
        "--vary",
        "aircraft.battery.temp_c=1:2:2",
        "--quiet",
        "--out",
    ];
    let bad = tmp.path().join("bad");
    a.push(bad.to_str().unwrap());
    let Cmd::Sweep(x) = parse(&a) else {
        unreachable!()
    };
    let e = cmd_sweep::run(&x).unwrap_err().to_string();
    assert!(e.contains("unknown field `temp_c`"), "{e}");
    assert!(!bad.join("runs.jsonl").exists());
}

#[test]
fn synth_logs_then_fit_from_the_command_line() {
    let tmp = tempfile::tempdir().unwrap();
    let scene = hop(tmp.path());
    let logs = tmp.path().join("logs.csv");
    let a = [
        "synth-logs",
        scene.to_str().unwrap(),
        "--set",
        "atmosphere.isa_delta_c=5",
        "--rate-hz",
        "5",
        "--noise",
        "0.001",
        "--noise-seed",
        "3",
        "--out",
        logs.to_str().unwrap(),
        "--quiet",
    ];
    let Cmd::SynthLogs(x) = parse(&a) else {
        unreachable!()
    };
    cmd_synth_logs::run(&x).unwrap();
    let text = std::fs::read_to_string(&logs).unwrap();
    assert!(
        text.starts_with("# SYNTHETIC flight log"),
        "{}",
        &text[..80]
    );
    let model = tmp.path().join("rpm.json");
    let a = [
        "fit",
        logs.to_str().unwrap(),
        "--inputs",
        "ias_kt,alt_m,oat_c,torque_nm",
        "--output",
        "rpm",
        "--degree",
        "2",
        "--seed",
        "4",
        "--out",
        model.to_str().unwrap(),
        "--quiet",
    ];
    let Cmd::Fit(x) = parse(&a) else {
        unreachable!()
    };
    let m = cmd_fit::run(&x).unwrap();
    assert!(m.synthetic && m.r2_validation > 0.95, "{}", m.summary());
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&model).unwrap()).unwrap();
    assert_eq!(json["synthetic"], true);
    assert_eq!(json["data"]["file"], "logs.csv");
    // A column that is not in the log is named.
    let a = [
        "fit",
        logs.to_str().unwrap(),
        "--inputs",
        "ias_kt,propwash",
        "--output",
        "rpm",
        "--out",
        model.to_str().unwrap(),
    ];
    let Cmd::Fit(x) = parse(&a) else {
        unreachable!()
    };
    let e = cmd_fit::run(&x).unwrap_err().to_string();
    assert!(e.contains("no column `propwash`"), "{e}");
}
