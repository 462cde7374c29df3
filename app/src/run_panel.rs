//! Running the scene: the simulator's builder and runner on a worker thread, with progress and
//! cancel (the runner's `RunControl`), streaming to a spawned Rerun viewer and/or an `.rrd`.
//! The editor computes nothing here: it hands the saved-or-edited scene to the same functions
//! the CLI calls.

use std::path::PathBuf;
use std::sync::Arc;
use std::sync::atomic::Ordering;
use std::sync::mpsc::{Receiver, channel};
use voltwake_sim::recorder::Recorder;
use voltwake_sim::runner::{RunControl, RunReport, Simulation};
use voltwake_sim::scenario::LoadedScene;

/// Builds a runnable simulation from a scene (the simulator's `vehicle::build` by default;
/// tests may supply their own).
pub type SimBuilder =
    Arc<dyn Fn(&LoadedScene) -> Result<Box<dyn Simulation>, String> + Send + Sync>;

/// The simulator's builder.
pub fn default_builder() -> SimBuilder {
    Arc::new(crate::sim_bridge::build)
}

/// Where the run's recording goes besides memory.
#[derive(Debug, Clone, PartialEq)]
pub struct RunOptions {
    /// Spawn the Rerun viewer (`rerun` on PATH or in `.venv/bin`) and stream to it live.
    pub spawn_viewer: bool,
    /// Also save the recording to this `.rrd` file.
    pub save_rrd: Option<PathBuf>,
    /// Where the recording is saved (`<dir>/<scene stem>.rrd`) when the viewer cannot be
    /// started. Default: `out/` in the working directory (as the CLI).
    pub fallback_dir: PathBuf,
    /// The viewer executable (default: [`crate::sim_bridge::find_viewer`]).
    pub viewer_exe: Option<PathBuf>,
}

impl Default for RunOptions {
    fn default() -> Self {
        Self {
            spawn_viewer: false,
            save_rrd: None,
            fallback_dir: std::env::current_dir().unwrap_or_default().join("out"),
            viewer_exe: None,
        }
    }
}

enum Msg {
    Started {
        max_time_s: f64,
    },
    /// Where the recording goes.
    Recording(Vec<String>),
    /// `.rrd` files written.
    Saved(Vec<PathBuf>),
    Note(String),
    Done(Result<RunReport, String>),
}

struct Job {
    control: Arc<RunControl>,
    rx: Receiver<Msg>,
    max_time_s: f64,
}

/// What a finished run hands to the results panel.
pub struct Finished {
    pub report: RunReport,
    pub notes: Vec<String>,
}

pub struct RunPanel {
    pub builder: SimBuilder,
    pub options: RunOptions,
    rrd_text: String,
    job: Option<Job>,
    pub notes: Vec<String>,
    /// Where the present (or last) run's recording goes.
    pub recording: Vec<String>,
    /// `.rrd` files the last run wrote.
    pub saved_files: Vec<PathBuf>,
    pub error: Option<String>,
    pub last_outcome: Option<String>,
}

impl RunPanel {
    pub fn new(builder: SimBuilder) -> Self {
        Self {
            builder,
            options: RunOptions {
                spawn_viewer: cfg!(feature = "rerun"),
                ..Default::default()
            },
            rrd_text: String::new(),
            job: None,
            notes: Vec::new(),
            recording: Vec::new(),
            saved_files: Vec::new(),
            error: None,
            last_outcome: None,
        }
    }

    pub fn is_running(&self) -> bool {
        self.job.is_some()
    }

    /// Progress 0–1 (by simulated time against the run's time limit) and simulated seconds.
    pub fn progress(&self) -> Option<(f32, f64)> {
        let j = self.job.as_ref()?;
        let t = j.control.sim_time_ms.load(Ordering::Relaxed) as f64 / 1000.0;
        let f = if j.max_time_s > 0.0 {
            (t / j.max_time_s).clamp(0.0, 1.0) as f32
        } else {
            0.0
        };
        Some((f, t))
    }

    /// Start a run of `scene` on a worker thread.
    pub fn start(&mut self, scene: LoadedScene, ctx: &egui::Context) {
        if self.job.is_some() {
            return;
        }
        self.error = None;
        self.notes.clear();
        self.recording.clear();
        self.saved_files.clear();
        self.last_outcome = None;
        let control = Arc::new(RunControl::default());
        let (tx, rx) = channel();
        let builder = self.builder.clone();
        let opts = self.options.clone();
        let c2 = control.clone();
        let ctx2 = ctx.clone();
        let spawned = std::thread::Builder::new()
            .name("voltwake-run".into())
            .spawn(move || {
                let result = (|| -> Result<RunReport, String> {
                    let mut sim = builder(&scene)?;
                    let _ = tx.send(Msg::Started {
                        max_time_s: sim.max_time_s(),
                    });
                    let setup =
                        crate::sim_bridge::recorder_for(&scene, &opts, sim.layout().as_ref());
                    let _ = tx.send(Msg::Recording(setup.destinations.clone()));
                    for n in setup.notes {
                        let _ = tx.send(Msg::Note(n));
                    }
                    ctx2.request_repaint();
                    let mut sink = setup.recorder;
                    let report = voltwake_sim::runner::run(
                        sim.as_mut(),
                        sink.as_mut().map(|s| s.as_mut() as &mut dyn Recorder),
                        Some(&*c2),
                    );
                    if let Some(mut s) = sink {
                        if report.outcome.is_failure() {
                            // No partial .rrd under the requested name (as the CLI).
                            drop(s);
                        } else {
                            match s.finish() {
                                Ok(()) => {
                                    for p in &setup.files {
                                        let _ = tx.send(Msg::Note(format!(
                                            "Recording saved to {} (open it with `rerun {}`)",
                                            p.display(),
                                            p.display()
                                        )));
                                    }
                                    let _ = tx.send(Msg::Saved(setup.files.clone()));
                                }
                                Err(e) => {
                                    let _ = tx.send(Msg::Note(format!("recording: {e}")));
                                }
                            }
                        }
                    }
                    Ok(report)
                })();
                let _ = tx.send(Msg::Done(result));
                ctx2.request_repaint();
            });
        match spawned {
            Ok(_) => {
                self.job = Some(Job {
                    control,
                    rx,
                    max_time_s: 0.0,
                })
            }
            Err(e) => self.error = Some(format!("cannot start the run thread: {e}")),
        }
    }

    pub fn cancel(&self) {
        if let Some(j) = &self.job {
            j.control.cancel.store(true, Ordering::Relaxed);
        }
    }

    /// Pick up messages; returns a finished run.
    pub fn poll(&mut self, ctx: &egui::Context) -> Option<Finished> {
        let job = self.job.as_mut()?;
        ctx.request_repaint_after(std::time::Duration::from_millis(100));
        let mut done = None;
        loop {
            match job.rx.try_recv() {
                Ok(Msg::Started { max_time_s }) => job.max_time_s = max_time_s,
                Ok(Msg::Note(n)) => self.notes.push(n),
                Ok(Msg::Recording(r)) => self.recording = r,
                Ok(Msg::Saved(f)) => self.saved_files = f,
                Ok(Msg::Done(r)) => done = Some(r),
                Err(std::sync::mpsc::TryRecvError::Empty) => break,
                Err(std::sync::mpsc::TryRecvError::Disconnected) => {
                    if done.is_none() {
                        done = Some(Err("the run thread stopped unexpectedly".into()));
                    }
                    break;
                }
            }
        }
        let r = done?;
        self.job = None;
        match r {
            Ok(report) => {
                self.last_outcome = Some(report.outcome.describe());
                Some(Finished {
                    report,
                    notes: self.notes.clone(),
                })
            }
            Err(e) => {
                self.error = Some(e);
                None
            }
        }
    }

    /// The run controls. Returns true when the user asked to start a run.
    pub fn ui(&mut self, ui: &mut egui::Ui, run_shortcut: &str) -> bool {
        let mut start = false;
        ui.horizontal(|ui| {
            if self.is_running() {
                if ui.button("Cancel run").clicked() {
                    self.cancel();
                }
                if let Some((f, t)) = self.progress() {
                    ui.add(
                        egui::ProgressBar::new(f)
                            .desired_width(260.0)
                            .text(format!("t = {t:.1} s ({:.0} %)", f * 100.0)),
                    );
                }
            } else if ui
                .add(egui::Button::new("▶ Run").shortcut_text(run_shortcut))
                .clicked()
            {
                start = true;
            }
            ui.separator();
            ui.add_enabled_ui(!self.is_running(), |ui| {
                ui.checkbox(&mut self.options.spawn_viewer, "Stream to Rerun viewer");
                ui.label("Save .rrd");
                let r = ui.add(
                    egui::TextEdit::singleline(&mut self.rrd_text)
                        .hint_text("(none)")
                        .desired_width(200.0),
                );
                if r.changed() {
                    let t = self.rrd_text.trim();
                    self.options.save_rrd = (!t.is_empty()).then(|| PathBuf::from(t));
                }
            });
        });
        if self.is_running() || self.last_outcome.is_some() {
            for r in &self.recording {
                ui.label(format!("Recording: {r}"));
            }
            if self.recording.is_empty() {
                ui.label("Recording: in memory only (results panel)");
            }
        }
        if let Some(o) = &self.last_outcome {
            ui.label(format!("Last run: {o}"));
        }
        if let Some(e) = &self.error {
            ui.label(
                egui::RichText::new(format!("Run failed: {e}"))
                    .color(egui::Color32::from_rgb(230, 80, 60)),
            );
        }
        for n in &self.notes {
            ui.label(egui::RichText::new(n).color(egui::Color32::from_rgb(230, 170, 40)));
        }
        start
    }
}
