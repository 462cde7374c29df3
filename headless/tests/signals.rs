//! `voltwake run --save` stopped by a signal (issue 14): SIGTERM cancels the run and discards the
//! recording, leaving neither the `.rrd` nor its `.partial-PID`; after a SIGKILL (which no
//! handler sees) the partial file stays, and the next run that writes the same output removes it
//! and says so. Linux only (signals sent with `kill`, dead processes found through `/proc`).

mod common;
use std::path::Path;
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

/// A recording run long enough to be signalled (kvny_ktoa at a 0.5 ms step: ≈ 6 s).
fn start(out: &Path) -> Child {
    Command::new(env!("CARGO_BIN_EXE_voltwake"))
        .args([
            "run",
            "scenes/kvny_ktoa.toml",
            "--set",
            "sim.dt_s=0.0005",
            // 86 M steps to the 12 h time limit (the mission ends at 2.2 M): over the default
            // work budget, which this run raises on purpose
            "--max-ticks",
            "100000000",
            "-q",
            "--save",
        ])
        .arg(out)
        .current_dir(common::repo())
        .env_remove("DISPLAY")
        .env_remove("WAYLAND_DISPLAY")
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("voltwake starts")
}

fn partials(dir: &Path) -> Vec<String> {
    std::fs::read_dir(dir)
        .unwrap()
        .flatten()
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|n| n.contains(".partial-"))
        .collect()
}

/// Wait until the run has opened its partial recording (it is then recording).
fn wait_for_partial(dir: &Path, child: &mut Child) {
    let t0 = Instant::now();
    while partials(dir).is_empty() {
        assert!(child.try_wait().unwrap().is_none(), "the run ended early");
        assert!(t0.elapsed() < Duration::from_secs(60), "no partial file");
        std::thread::sleep(Duration::from_millis(20));
    }
    std::thread::sleep(Duration::from_millis(300));
}

fn kill(child: &Child, signal: &str) {
    let ok = Command::new("kill")
        .args([signal, &child.id().to_string()])
        .status()
        .unwrap()
        .success();
    assert!(ok, "kill {signal}");
}

#[test]
fn sigterm_discards_the_recording_and_sigkill_leftovers_are_removed_next_time() {
    if !Path::new("/proc/self").exists() {
        eprintln!("skipped: needs /proc (Linux)");
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("run.rrd");

    // SIGTERM: cancelled, error exit, nothing left
    let mut child = start(&out);
    wait_for_partial(dir.path(), &mut child);
    kill(&child, "-TERM");
    let o = child.wait_with_output().unwrap();
    let text = common::text(&o);
    assert!(!o.status.success(), "{text}");
    assert!(text.contains("cancelled at t ="), "{text}");
    assert!(
        partials(dir.path()).is_empty(),
        "{:?}",
        partials(dir.path())
    );
    assert!(!out.exists());

    // SIGKILL: the partial file stays ...
    let mut child = start(&out);
    wait_for_partial(dir.path(), &mut child);
    kill(&child, "-KILL");
    let _ = child.wait();
    let left = partials(dir.path());
    assert_eq!(left.len(), 1, "{left:?}");
    // ... until the next run writing the same output, which removes it and says so
    let o = common::voltwake(
        &[
            "run",
            "scenes/kvny_ktoa.toml",
            "-q",
            "--save",
            out.to_str().unwrap(),
        ],
        &common::repo(),
    );
    let text = common::text(&o);
    assert!(o.status.success(), "{text}");
    assert!(
        text.contains(&left[0]) && text.contains("did not finish"),
        "{text}"
    );
    assert!(partials(dir.path()).is_empty());
    assert!(out.is_file());
}
