//! The hostile-input corpus (issue 14) replayed: every case of `tests/data/hostile/cases.toml`
//! (written by `scripts/hostile_inputs.py`) runs the built `voltwake` in that folder under an
//! address-space limit and a time limit, and must exit with its expected status (never 101 = a
//! panic, never a signal = an abort), print its expected message, and print no stack trace. The
//! large cases (a zip bomb) are generated into a temporary folder by the same script when
//! `python3` is present; without it they are skipped, and the test says so.

mod common;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

#[derive(serde::Deserialize)]
struct Corpus {
    case: Vec<Case>,
}

#[derive(serde::Deserialize)]
struct Case {
    name: String,
    what: String,
    args: Vec<String>,
    exit: i32,
    expect: Vec<String>,
    #[serde(default)]
    env: std::collections::BTreeMap<String, String>,
    #[serde(default)]
    large: bool,
}

/// Address space a case may take (virtual memory: the viewer SDK's threads reserve stacks).
const ADDRESS_SPACE_KIB: u64 = 8 << 20;
/// Wall-clock limit of one case (a debug build on a loaded 2-core machine; the release figures
/// are in the closing note of issue 14).
const CASE_LIMIT: Duration = Duration::from_secs(90);

fn hostile_dir() -> PathBuf {
    common::repo().join("tests/data/hostile")
}

fn make_large(dir: &Path) -> bool {
    Command::new("python3")
        .arg(common::repo().join("scripts/hostile_inputs.py"))
        .arg("--large")
        .arg(dir)
        .status()
        .is_ok_and(|s| s.success())
}

fn substitute(arg: &str, tmp: &Path, fifo: &Path, large: &Path) -> String {
    arg.replace("{tmp}", &tmp.display().to_string())
        .replace("{fifo}", &fifo.display().to_string())
        .replace("{large}", &large.display().to_string())
}

#[test]
fn every_hostile_case_gives_its_error_without_panic_abort_or_hang() {
    let text = std::fs::read_to_string(hostile_dir().join("cases.toml")).unwrap();
    let corpus: Corpus = toml::from_str(&text).unwrap();
    assert!(corpus.case.len() >= 25, "{} cases", corpus.case.len());
    let large = tempfile::tempdir().unwrap();
    let have_large = make_large(large.path());
    if !have_large {
        eprintln!("python3 absent: the large cases are skipped");
    }
    let mut failures = Vec::new();
    let mut slowest = (String::new(), 0.0f64);
    for c in &corpus.case {
        if c.large && !have_large {
            continue;
        }
        let tmp = tempfile::tempdir().unwrap();
        let fifo = tmp.path().join("scene.toml");
        assert!(
            Command::new("mkfifo")
                .arg(&fifo)
                .status()
                .unwrap()
                .success()
        );
        let empty = tmp.path().join("empty");
        std::fs::create_dir(&empty).unwrap();
        let args: Vec<String> = c
            .args
            .iter()
            .map(|a| substitute(a, &empty, &fifo, large.path()))
            .map(|a| {
                // `{tmp}/…` outputs go beside the empty folder, so that folder stays empty
                a.replace(
                    &format!("{}/", empty.display()),
                    &format!("{}/", tmp.path().display()),
                )
            })
            .collect();
        let mut cmd = Command::new("sh");
        cmd.arg("-c")
            .arg(format!("ulimit -v {ADDRESS_SPACE_KIB}; exec \"$0\" \"$@\""))
            .arg(env!("CARGO_BIN_EXE_voltwake"))
            .args(&args)
            .current_dir(hostile_dir())
            .env_remove("DISPLAY")
            .env_remove("WAYLAND_DISPLAY")
            .env_remove("RUST_BACKTRACE")
            .envs(&c.env)
            .stdin(Stdio::null())
            .stdout(Stdio::piped())
            .stderr(Stdio::piped());
        let t0 = Instant::now();
        let mut child = cmd.spawn().unwrap();
        let status = loop {
            if let Some(s) = child.try_wait().unwrap() {
                break Some(s);
            }
            if t0.elapsed() > CASE_LIMIT {
                let _ = child.kill();
                let _ = child.wait();
                break None;
            }
            std::thread::sleep(Duration::from_millis(20));
        };
        let secs = t0.elapsed().as_secs_f64();
        if secs > slowest.1 {
            slowest = (c.name.clone(), secs);
        }
        let out = child.wait_with_output().unwrap();
        let text = common::text(&out);
        let problem = match status {
            None => Some(format!("still running after {CASE_LIMIT:?}")),
            Some(s) if s.code().is_none() => Some(format!("killed by a signal: {s:?}")),
            Some(s) if s.code() == Some(101) => Some("panicked".to_owned()),
            Some(s) if s.code() != Some(c.exit) => {
                Some(format!("exit {:?}, expected {}", s.code(), c.exit))
            }
            _ => c
                .expect
                .iter()
                .find(|e| !text.contains(e.as_str()))
                .map(|e| format!("output lacks `{e}`"))
                .or_else(|| {
                    (text.contains("stack backtrace") || text.contains("panicked at"))
                        .then(|| "printed a backtrace or a panic".to_owned())
                }),
        };
        let said = text
            .lines()
            .find(|l| l.starts_with("INVALID") || l.starts_with("error"))
            .unwrap_or_else(|| text.lines().last().unwrap_or(""));
        println!("{secs:>6.2} s  {:<26} {said}", c.name);
        if let Some(p) = problem {
            failures.push(format!(
                "{} ({}): {p}\n  voltwake {}\n  {}",
                c.name,
                c.what,
                args.join(" "),
                text.trim().replace('\n', "\n  ")
            ));
        }
    }
    println!("slowest case: {} in {:.2} s", slowest.0, slowest.1);
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}
