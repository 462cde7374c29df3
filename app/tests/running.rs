//! Running from the editor: background run with progress and cancel, results panel.
//!
//! These tests drive the run panel with a scripted stand-in for a vehicle (a `Simulation` whose
//! "state" is a counter and whose series are fixed ramps) so they exercise the worker thread,
//! the runner's progress/cancel, and the results panel without depending on any vehicle model.

mod common;

use common::*;
use egui_kittest::kittest::Queryable;
use std::sync::Arc;
use voltwake_sim::recorder::{MemoryRecorder, Recorder};
use voltwake_sim::runner::{Outcome, Simulation, Step};
use voltwake_sim::time::Clock;

/// Scripted stand-in: runs `ticks` ticks of 0.1 s, records a SOC ramp from 1 down by 0.001 per
/// tick, logs one limit exceedance at t = 1 s, reports the final SOC as a metric.
struct Scripted {
    ticks: u64,
    n: u64,
    delay: std::time::Duration,
}

impl Simulation for Scripted {
    fn dt_s(&self) -> f64 {
        0.1
    }
    fn step(&mut self, _clock: &Clock) -> Step {
        if !self.delay.is_zero() {
            std::thread::sleep(self.delay);
        }
        self.n += 1;
        if self.n >= self.ticks {
            Step::End(Outcome::Completed {
                t_s: self.n as f64 * 0.1,
            })
        } else {
            Step::Continue
        }
    }
    fn record(&self, rec: &mut dyn Recorder) {
        rec.scalar("battery/soc", 1.0 - 0.001 * self.n as f64);
        rec.scalar("motor/winding_temp_c", 20.0 + 0.1 * self.n as f64);
        if self.n == 10 {
            rec.event(
                "limits/motor_temp",
                voltwake_sim::events::Level::Warn,
                "exceeded 120 °C",
            );
        }
    }
    fn record_static(&self, _rec: &mut dyn Recorder) {}
    fn metrics(
        &self,
        series: &MemoryRecorder,
        _outcome: &Outcome,
    ) -> serde_json::Map<String, serde_json::Value> {
        let mut m = serde_json::Map::new();
        let soc = series
            .get("battery/soc")
            .and_then(|s| s.last())
            .unwrap_or(f64::NAN);
        m.insert("final_soc".into(), serde_json::json!(soc));
        m
    }
    fn max_time_s(&self) -> f64 {
        self.ticks as f64 * 0.1 + 1.0
    }
    fn output_every_ticks(&self) -> u64 {
        1
    }
}

fn opts_with(dir: &std::path::Path, ticks: u64, delay_ms: u64) -> voltwake_studio::StartOptions {
    let scene = write_scene(dir);
    let mut o = options(dir);
    o.scene = Some(scene);
    o.builder = Some(Arc::new(move |_scene| {
        Ok(Box::new(Scripted {
            ticks,
            n: 0,
            delay: std::time::Duration::from_millis(delay_ms),
        }) as Box<dyn Simulation>)
    }));
    o
}

fn wait_until(
    h: &mut egui_kittest::Harness<'_, voltwake_studio::StudioApp>,
    what: impl Fn(&voltwake_studio::StudioApp) -> bool,
) {
    for _ in 0..500 {
        h.step();
        if what(h.state()) {
            return;
        }
        std::thread::sleep(std::time::Duration::from_millis(10));
    }
    panic!("timed out");
}

#[test]
fn run_a_short_scene_and_read_a_metric_in_the_results_panel() {
    let dir = tempfile::tempdir().unwrap();
    let mut h = harness(opts_with(dir.path(), 200, 0));
    h.state_mut().run.options.spawn_viewer = false;
    h.get_by_label("Run & record").click();
    settle(&mut h);
    h.get_by_label_contains("▶ Run").click();
    wait_until(&mut h, |a| a.results.is_some());
    settle(&mut h);
    // 200 ticks: the last recorded SOC is 1 − 0.001·200 = 0.8.
    assert!(h.query_by_label("final_soc").is_some());
    assert!(h.query_by_label("0.8000").is_some());
    assert!(
        h.query_by_label_contains("completed at t = 20.0 s")
            .is_some()
    );
    // The exceedance is listed, at its time.
    assert!(
        h.query_by_label_contains("t = 1.0 s  limits/motor_temp")
            .is_some()
    );
    let ev = &h.state().results.as_ref().unwrap().events;
    assert!(ev.iter().any(|e| e.is_exceedance && e.t_s == 1.0), "{ev:?}");
}

#[test]
fn a_running_scene_shows_progress_and_can_be_cancelled() {
    let dir = tempfile::tempdir().unwrap();
    let mut h = harness(opts_with(dir.path(), 1_000_000, 1));
    h.state_mut().run.options.spawn_viewer = false;
    let ctx = h.ctx.clone();
    h.state_mut().start_run(&ctx);
    wait_until(&mut h, |a| a.run.progress().is_some_and(|(_, t)| t > 0.2));
    settle(&mut h);
    let (frac, _) = h.state().run.progress().unwrap();
    assert!(frac > 0.0 && frac < 1.0, "{frac}");
    h.get_by_label("Cancel run").click();
    wait_until(&mut h, |a| a.results.is_some());
    let r = h.state().results.as_ref().unwrap();
    assert!(
        matches!(r.report.outcome, Outcome::Cancelled { .. }),
        "{:?}",
        r.report.outcome
    );
}

#[test]
fn an_invalid_scene_is_not_run_and_says_why() {
    let dir = tempfile::tempdir().unwrap();
    let mut h = harness(opts_with(dir.path(), 10, 0));
    h.state_mut()
        .apply(voltwake_studio::commands::Command::SetAtmosphere(
            voltwake_sim::scenario::AtmosphereConfig { isa_delta_c: 99.0 },
        ));
    let ctx = h.ctx.clone();
    h.state_mut().start_run(&ctx);
    settle(&mut h);
    assert!(!h.state().run.is_running());
    assert!(
        h.query_all_by_label_contains("atmosphere.isa_delta_c")
            .next()
            .is_some()
    );
}

/// The real thing: the simulator's builder and runner on a short Velis cruise, through the UI.
#[test]
fn run_a_real_short_scene_and_read_final_soc_in_the_results_panel() {
    let dir = tempfile::tempdir().unwrap();
    let p = write_short_cruise(dir.path());
    let mut o = options(dir.path());
    o.scene = Some(p);
    let mut h = harness(o);
    h.state_mut().run.options.spawn_viewer = false;
    h.get_by_label("Run & record").click();
    settle(&mut h);
    h.get_by_label_contains("▶ Run").click();
    wait_until(&mut h, |a| a.results.is_some() || a.run.error.is_some());
    settle(&mut h);
    assert_eq!(h.state().run.error, None);
    let r = h.state().results.as_ref().unwrap();
    assert!(
        matches!(r.report.outcome, Outcome::Completed { .. }),
        "{:?}",
        r.report.outcome
    );
    let soc = r.report.metrics["final_soc"].as_f64().unwrap();
    // Cruising draws energy from a full battery: the final SOC is below 1 (and 20 s of a
    // 22 kWh pack at ~35 kW is well under 2 %).
    assert!(soc < 1.0 && soc > 0.98, "{soc}");
    assert!(h.query_by_label("final_soc").is_some());
    assert!(
        h.query_by_label(&format!("{soc:.4}")).is_some(),
        "the panel shows {soc:.4}"
    );
}

#[test]
fn clicking_a_limit_exceedance_jumps_to_its_time() {
    let dir = tempfile::tempdir().unwrap();
    let mut h = harness(opts_with(dir.path(), 200, 0));
    h.state_mut().run.options.spawn_viewer = false;
    let ctx = h.ctx.clone();
    h.state_mut().start_run(&ctx);
    wait_until(&mut h, |a| a.results.is_some());
    settle(&mut h);
    assert_eq!(
        h.state().bottom_tab,
        voltwake_studio::app::BottomTab::Results
    );
    assert_eq!(h.state().results.as_ref().unwrap().selected_t_s, None);
    assert!(h.query_by_label_contains("Cursor at t =").is_none());
    h.get_by_label_contains("t = 1.0 s  limits/motor_temp")
        .click();
    settle(&mut h);
    let r = h.state().results.as_ref().unwrap();
    // The exceedance was logged at tick 10 of 0.1 s: t = 1.0 s.
    assert_eq!(r.selected_t_s, Some(1.0));
    assert!(h.query_by_label("Cursor at t = 1.0 s").is_some());
}

/// `--run`: the opened scene starts running on the first frame, without a click.
#[test]
fn run_at_start_runs_the_opened_scene() {
    let dir = tempfile::tempdir().unwrap();
    let mut o = opts_with(dir.path(), 50, 0);
    o.run_at_start = true;
    o.run_options = Some(voltwake_studio::run_panel::RunOptions {
        spawn_viewer: false,
        ..Default::default()
    });
    let mut h = harness(o);
    wait_until(&mut h, |a| a.results.is_some());
    let r = h.state().results.as_ref().unwrap();
    assert!(
        matches!(r.report.outcome, Outcome::Completed { .. }),
        "{:?}",
        r.report.outcome
    );
    assert_eq!(
        r.report.metrics["final_soc"].as_f64(),
        Some(1.0 - 0.001 * 50.0)
    );
}

/// When the viewer cannot be started, the recording is saved to `out/SCENE.rrd` instead and
/// the run panel says so and where.
#[cfg(feature = "rerun")]
#[test]
fn without_a_viewer_the_recording_is_saved_and_the_panel_says_where() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    let mut o = opts_with(dir.path(), 30, 0);
    o.run_at_start = true;
    o.run_options = Some(voltwake_studio::run_panel::RunOptions {
        spawn_viewer: true,
        save_rrd: None,
        fallback_dir: out.clone(),
        viewer_exe: Some(dir.path().join("no-such-viewer")),
    });
    let mut h = harness(o);
    wait_until(&mut h, |a| a.results.is_some());
    h.get_by_label("Run & record").click();
    settle(&mut h);
    let rrd = out.join("scene.rrd");
    assert!(rrd.is_file(), "{} written", rrd.display());
    assert!(std::fs::metadata(&rrd).unwrap().len() > 0);
    let notes = h.state().run.notes.join("\n");
    assert!(notes.contains("could not be started"), "{notes}");
    assert!(notes.contains(&rrd.display().to_string()), "{notes}");
    assert!(
        h.query_by_label_contains(&format!("Recording saved to {}", rrd.display()))
            .is_some()
    );
}
