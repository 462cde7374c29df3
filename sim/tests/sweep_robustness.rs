//! Sweeps with bad input (clear errors naming the field), runs that fail (recorded with their
//! reason while the sweep goes on), interruption and resume, and the plots and summary that
//! single out runs over a temperature limit.

use std::path::{Path, PathBuf};
use std::sync::atomic::Ordering;
use voltwake_sim::mission::sweep::{
    self, Design, JOURNAL, RUNS_CSV, RunStatus, SweepOptions, SweepSpec, parse_vary, read_journal,
};
use voltwake_sim::runner::RunControl;
use voltwake_sim::scenario::fixtures::route_scene_toml;

fn repo() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("..")
}

/// 40 s of level cruise with no terrain.
fn scene(dir: &Path) -> PathBuf {
    let text = route_scene_toml(
        "sweep test cruise",
        &repo().join("assets/aircraft/velis_electro.toml"),
        3000.0,
        r#"[[route.segments]]
type = "cruise"
airspeed_kias = 90.0
heading_deg = 0.0
duration_s = 40.0
"#,
    );
    let p = dir.join("cruise.toml");
    std::fs::write(&p, text).unwrap();
    p
}

fn spec(scene: &Path, vary: &[&str]) -> SweepSpec {
    SweepSpec {
        scene: scene.to_path_buf(),
        variables: vary.iter().map(|v| parse_vary(v).unwrap()).collect(),
        design: Design::Grid,
        metric: "final_soc".into(),
    }
}

fn opts(out: &Path) -> SweepOptions {
    SweepOptions {
        out_dir: out.to_path_buf(),
        threads: Some(2),
        shard: None,
        plots: true,
    }
}

#[test]
fn bad_input_is_a_clear_error() {
    // Empty or malformed ranges.
    for (expr, needle) in [
        (
            "aircraft.battery.soh=1.0:0.7:4",
            "empty range: hi 0.7 < lo 1",
        ),
        ("aircraft.battery.soh=0.7:1.0:0", "empty range: n = 0"),
        ("aircraft.battery.soh=0.9:0.9:3", "empty range: lo = hi"),
        (
            "aircraft.battery.soh=0.7:x:3",
            "hi `x` is not a finite number",
        ),
        ("aircraft.battery.soh", "expected path=lo:hi:n"),
        ("=1:2:3", "empty field path"),
    ] {
        let e = parse_vary(expr).unwrap_err().to_string();
        assert!(e.contains(needle), "{expr}: {e}");
    }
    let tmp = tempfile::tempdir().unwrap();
    let scene = scene(tmp.path());
    let check = |vary: &[&str]| {
        sweep::check_spec(&spec(&scene, vary))
            .unwrap_err()
            .to_string()
    };
    // Unknown field path: named, with the known fields listed by the schema.
    let e = check(&["aircraft.battery.sohh=0.7:1.0:2"]);
    assert!(
        e.contains("aircraft.battery.sohh") && e.contains("unknown field `sohh`"),
        "{e}"
    );
    let e = check(&["atmosphere.isa_delta=0:10:2"]);
    assert!(e.contains("unknown field `isa_delta`"), "{e}");
    // A value of the wrong type: the start airport is a string.
    let e = check(&["route.start.at=1:2:2"]);
    assert!(
        e.contains("route.start.at") && e.contains("invalid type"),
        "{e}"
    );
    // An end of the range outside the field's valid range.
    let e = check(&["aircraft.battery.soh=0.5:1.2:3"]);
    assert!(
        e.contains("aircraft.battery.soh") && e.contains("outside"),
        "{e}"
    );
    // A list index beyond the list.
    let e = check(&["route.segments[3].airspeed_kias=80:90:2"]);
    assert!(e.contains("out of range"), "{e}");
    // No variable, twice the same variable, a grid without point counts.
    assert!(check(&[]).contains("at least one --vary"));
    let e = check(&[
        "aircraft.battery.soh=0.7:1:2",
        "aircraft.battery.soh=0.8:1:2",
    ]);
    assert!(e.contains("given twice"), "{e}");
    let e = check(&["aircraft.battery.soh=0.7:1"]);
    assert!(e.contains("needs the number of points"), "{e}");
    // Shards.
    for (s, needle) in [
        ("3/3", "K must be 0…N−1"),
        ("1/0", "N must be at least 1"),
        ("a", "K/N"),
    ] {
        let e = sweep::Shard::parse(s).unwrap_err().to_string();
        assert!(e.contains(needle), "{s}: {e}");
    }
}

/// A take-off mass far beyond what the aircraft can fly: that run cannot be trimmed and is
/// recorded as failed with the reason; the other runs complete.
#[test]
fn a_failing_run_is_recorded_and_the_sweep_goes_on() {
    let tmp = tempfile::tempdir().unwrap();
    let scene = scene(tmp.path());
    let out = tmp.path().join("out");
    let s = spec(&scene, &["aircraft.mass_kg=600:5000:2"]);
    let r = sweep::run_sweep(&s, &opts(&out), &RunControl::default(), &|_| {}).unwrap();
    assert_eq!(r.summary.runs_done, 2);
    assert_eq!(r.summary.failed, 1, "{:?}", r.summary.failures);
    let f = &r.summary.failures[0];
    assert_eq!(f.run, 1);
    let reason = f.detail.as_deref().unwrap();
    assert!(reason.contains("cannot be trimmed"), "{reason}");
    let recs = read_journal(&out).unwrap();
    assert_eq!(recs[0].status, RunStatus::Completed);
    assert_eq!(recs[1].status, RunStatus::Failed);
    let csv = std::fs::read_to_string(out.join(RUNS_CSV)).unwrap();
    let last = csv.lines().nth(2).unwrap();
    assert!(
        last.starts_with("1,failed,build_error,5000,") && last.contains("cannot be trimmed"),
        "{last}"
    );
}

/// Stop after two runs, then resume: the journal keeps the finished runs, the second call runs
/// only the rest, and the result is the same as a sweep run in one go. A journal line cut short
/// by a hard kill is ignored (that run is redone).
#[test]
fn interrupted_sweeps_resume() {
    let tmp = tempfile::tempdir().unwrap();
    let scene = scene(tmp.path());
    // enough runs that some are still queued when the cancel arrives (runs take milliseconds)
    let s = spec(&scene, &["aircraft.battery.initial_soc=0.6:1.0:41"]);
    let full = tmp.path().join("full");
    sweep::run_sweep(&s, &opts(&full), &RunControl::default(), &|_| {}).unwrap();

    let part = tmp.path().join("part");
    let control = RunControl::default();
    let stop = |p: sweep::Progress| {
        if p.done >= 2 {
            control.cancel.store(true, Ordering::Relaxed);
        }
    };
    let r = sweep::run_sweep(&s, &opts(&part), &control, &stop).unwrap();
    assert!(r.interrupted);
    let kept = read_journal(&part).unwrap().len();
    assert!((2..41).contains(&kept), "{kept}");
    // Simulate a hard kill in the middle of writing one more line.
    let mut j = std::fs::read_to_string(part.join(JOURNAL)).unwrap();
    j.push_str("{\"run\": 40, \"values\": [1.0], \"sta");
    std::fs::write(part.join(JOURNAL), j).unwrap();

    let r = sweep::run_sweep(&s, &opts(&part), &RunControl::default(), &|_| {}).unwrap();
    assert!(!r.interrupted);
    assert_eq!(r.ran, 41 - kept);
    assert_eq!(
        std::fs::read_to_string(full.join(RUNS_CSV)).unwrap(),
        std::fs::read_to_string(part.join(RUNS_CSV)).unwrap()
    );
    // A different sweep into the same folder is refused.
    let other = spec(&scene, &["aircraft.battery.initial_soc=0.5:1.0:5"]);
    let e = sweep::run_sweep(&other, &opts(&part), &RunControl::default(), &|_| {})
        .unwrap_err()
        .to_string();
    assert!(e.contains("already holds a different sweep"), "{e}");
}

/// A battery that starts above its 60 °C limit exceeds it: the summary lists that run with
/// the component, the CSV says so, and the plot draws it in red (the other runs in blue).
#[test]
fn runs_over_a_temperature_limit_are_singled_out() {
    let tmp = tempfile::tempdir().unwrap();
    let scene = scene(tmp.path());
    let out = tmp.path().join("out");
    let s = spec(&scene, &["aircraft.battery.initial_temp_c=20:70:3"]);
    let r = sweep::run_sweep(&s, &opts(&out), &RunControl::default(), &|_| {}).unwrap();
    let hot: Vec<usize> = r.summary.limit_exceeded.iter().map(|x| x.run).collect();
    assert_eq!(hot, [2], "{:?}", r.summary.limit_exceeded);
    assert_eq!(
        r.summary.limit_exceeded[0].detail.as_deref(),
        Some("battery")
    );
    let csv = std::fs::read_to_string(out.join(RUNS_CSV)).unwrap();
    let mut rdr = csv::Reader::from_reader(csv.as_bytes());
    let h = rdr.headers().unwrap().clone();
    let c = h.iter().position(|x| x == "limits_exceeded").unwrap();
    let col: Vec<String> = rdr.records().map(|r| r.unwrap()[c].to_owned()).collect();
    assert_eq!(col, ["", "", "battery"]);

    let png =
        std::fs::File::open(out.join("final_soc_vs_aircraft.battery.initial_temp_c.png")).unwrap();
    let mut dec = png::Decoder::new(std::io::BufReader::new(png))
        .read_info()
        .unwrap();
    let mut buf = vec![0u8; dec.output_buffer_size().unwrap()];
    let info = dec.next_frame(&mut buf).unwrap();
    assert_eq!((info.width, info.height), (1000, 680));
    let count = |rgb: [u8; 3]| buf.chunks(3).filter(|p| p == &rgb).count();
    // The marker colours of the plot: red triangles (limit exceeded) and blue circles.
    assert!(
        count([215, 40, 40]) > 50,
        "red pixels {}",
        count([215, 40, 40])
    );
    assert!(
        count([31, 100, 200]) > 50,
        "blue pixels {}",
        count([31, 100, 200])
    );
}
