//! The two places where the editor reaches into the simulator to run a scene: building the
//! runnable simulation (`voltwake_sim::vehicle::build`, the CLI's builder) and making the Rerun
//! recorder (`voltwake_sim::recorder::rerun_rec`, feature `rerun`).

use crate::run_panel::RunOptions;
use voltwake_sim::recorder::Recorder;
use voltwake_sim::runner::Simulation;
use voltwake_sim::scenario::LoadedScene;
use voltwake_sim::vehicle::BuildError;

/// Build a runnable simulation from a scene (the CLI's builder), refused as `voltwake run`
/// refuses it when its work is over the default budget.
pub fn build(scene: &LoadedScene) -> Result<Box<dyn Simulation>, String> {
    let sim = voltwake_sim::vehicle::build(scene).map_err(|e| e.to_string())?;
    let estimate = voltwake_sim::work_budget::estimate(sim.as_ref());
    voltwake_sim::work_budget::WorkBudget::default()
        .check(&estimate, false, true)
        .map_err(|e| e.to_string())?;
    Ok(sim)
}

/// What the simulator's builder says about a segment of the scene: `(segment index, reason)`
/// when a segment cannot be trimmed or is otherwise rejected by name.
pub fn segment_problem(scene: &LoadedScene) -> Option<(usize, String)> {
    match voltwake_sim::vehicle::build(scene) {
        Ok(_) => None,
        Err(BuildError::Trim { segment, error, .. }) => {
            Some((segment, format!("cannot be trimmed: {error}")))
        }
        Err(BuildError::Scene { field, message, .. }) => {
            crate::app::segment_index_of_field(&field).map(|i| (i, message))
        }
        Err(_) => None,
    }
}

/// Fan-out to the Rerun sinks of one run (viewer and/or file).
#[cfg(feature = "rerun")]
struct RerunSinks(Vec<voltwake_sim::recorder::rerun_rec::RerunRecorder>);

#[cfg(feature = "rerun")]
impl Recorder for RerunSinks {
    fn wants_geometry(&self) -> bool {
        self.0.iter().any(|r| r.wants_geometry())
    }
    fn set_time(&mut self, t_s: f64) {
        self.0.iter_mut().for_each(|r| r.set_time(t_s));
    }
    fn scalar(&mut self, path: &str, value: f64) {
        self.0.iter_mut().for_each(|r| r.scalar(path, value));
    }
    fn pose(&mut self, path: &str, pos: [f64; 3], q: [f64; 4]) {
        self.0.iter_mut().for_each(|r| r.pose(path, pos, q));
    }
    fn trail_point(&mut self, path: &str, pos: [f64; 3]) {
        self.0.iter_mut().for_each(|r| r.trail_point(path, pos));
    }
    fn event(&mut self, path: &str, level: voltwake_sim::events::Level, text: &str) {
        self.0.iter_mut().for_each(|r| r.event(path, level, text));
    }
    fn static_mesh(&mut self, path: &str, mesh: &voltwake_sim::recorder::Mesh) {
        self.0.iter_mut().for_each(|r| r.static_mesh(path, mesh));
    }
    fn static_line_strip(&mut self, path: &str, pts: &[[f64; 3]], c: [u8; 4]) {
        self.0
            .iter_mut()
            .for_each(|r| r.static_line_strip(path, pts, c));
    }
    fn static_points(&mut self, path: &str, pts: &[[f64; 3]], labels: &[String], c: [u8; 4]) {
        self.0
            .iter_mut()
            .for_each(|r| r.static_points(path, pts, labels, c));
    }
    fn static_boxes(&mut self, path: &str, boxes: &[voltwake_sim::recorder::BoxShape]) {
        self.0.iter_mut().for_each(|r| r.static_boxes(path, boxes));
    }
    fn static_image_rgba(&mut self, path: &str, w: u32, h: u32, rgba: &[u8]) {
        self.0
            .iter_mut()
            .for_each(|r| r.static_image_rgba(path, w, h, rgba));
    }
    fn finish(&mut self) -> Result<(), voltwake_sim::recorder::RecorderError> {
        // Finish every sink (the saved file is pushed last: finish it first), reporting the
        // first error: a viewer that went away must not cost the user the saved recording.
        let mut first_err = None;
        for r in self.0.iter_mut().rev() {
            if let Err(e) = r.finish() {
                first_err.get_or_insert(e);
            }
        }
        first_err.map_or(Ok(()), Err)
    }
}

/// Where a run's recording goes, as set up before the run starts.
#[derive(Default)]
pub struct RecorderSetup {
    pub recorder: Option<Box<dyn Recorder + Send>>,
    /// What the run panel says about it ("streaming live to the Rerun viewer…").
    pub destinations: Vec<String>,
    /// The `.rrd` files written when the run ends.
    pub files: Vec<std::path::PathBuf>,
    /// Things that did not work (the viewer could not be started…).
    pub notes: Vec<String>,
}

/// The `rerun` viewer executable: on `PATH`, else `.venv/bin/rerun` (what `scripts/setup.sh`
/// installs) in the working directory or above it, or above the editor's own executable.
pub fn find_viewer() -> Option<std::path::PathBuf> {
    let name = format!("rerun{}", std::env::consts::EXE_SUFFIX);
    if let Some(path) = std::env::var_os("PATH")
        && let Some(p) = std::env::split_paths(&path)
            .map(|d| d.join(&name))
            .find(|p| p.is_file())
    {
        return Some(p);
    }
    let mut roots: Vec<std::path::PathBuf> = Vec::new();
    if let Ok(d) = std::env::current_dir() {
        roots.extend(d.ancestors().map(|a| a.to_path_buf()));
    }
    if let Ok(exe) = std::env::current_exe() {
        roots.extend(exe.ancestors().skip(1).map(|a| a.to_path_buf()));
    }
    roots
        .into_iter()
        .map(|r| r.join(".venv").join("bin").join(&name))
        .find(|p| p.is_file())
}

/// Why a viewer window cannot be opened here, if it cannot (`exe`: a given executable).
pub fn viewer_unavailable_reason(exe: Option<&std::path::Path>) -> Option<String> {
    let display =
        std::env::var_os("DISPLAY").is_some() || std::env::var_os("WAYLAND_DISPLAY").is_some();
    if !display {
        return Some("there is no display (DISPLAY and WAYLAND_DISPLAY are unset)".into());
    }
    if let Some(e) = exe {
        return (!e.is_file()).then(|| format!("the viewer {} does not exist", e.display()));
    }
    if find_viewer().is_none() {
        return Some(
            "the `rerun` viewer is not on PATH nor in .venv/bin (install it with \
             `scripts/setup.sh`, or `pip install rerun-sdk==0.36.3`)"
                .into(),
        );
    }
    None
}

/// Start (or reuse) the Rerun viewer; returns the gRPC URL to stream to.
#[cfg(feature = "rerun")]
fn spawn_viewer(exe: Option<&std::path::Path>) -> Result<String, String> {
    if let Some(why) = viewer_unavailable_reason(exe) {
        return Err(why);
    }
    let exe = exe
        .map(|e| e.to_path_buf())
        .or_else(find_viewer)
        .ok_or("the `rerun` viewer was not found")?;
    let opts = rerun::SpawnOptions {
        executable_path: Some(exe.display().to_string()),
        ..Default::default()
    };
    let info = rerun::spawn(&opts).map_err(|e| format!("{} did not start: {e}", exe.display()))?;
    Ok(format!("rerun+http://127.0.0.1:{}/proxy", info.port))
}

/// Where a run's recording is saved when the viewer cannot be started:
/// `<fallback_dir>/<scene file stem>.rrd` (as the CLI's `out/<stem>.rrd`).
pub fn fallback_rrd(scene: &LoadedScene, opts: &RunOptions) -> std::path::PathBuf {
    let stem = scene
        .path
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .filter(|s| !s.is_empty())
        .unwrap_or_else(|| "run".into());
    opts.fallback_dir.join(format!("{stem}.rrd"))
}

/// Set up the recording of a run per the options: stream live to a spawned Rerun viewer and/or
/// save an `.rrd`. When the viewer cannot be started, the recording is saved to
/// [`fallback_rrd`] instead and a note says why and where.
pub fn recorder_for(
    scene: &LoadedScene,
    opts: &RunOptions,
    layout: Option<&voltwake_sim::recorder::layout::Layout>,
) -> RecorderSetup {
    let mut setup = RecorderSetup::default();
    if !opts.spawn_viewer && opts.save_rrd.is_none() {
        return setup;
    }
    #[cfg(feature = "rerun")]
    {
        use voltwake_sim::recorder::rerun_rec::{RerunRecorder, RerunSink};
        // the same id as `voltwake run` gives the same scene
        let id = voltwake_sim::recorder::scene_recording_id(&scene.scene);
        let mut sinks = Vec::new();
        let mut files = Vec::new();
        if let Some(p) = &opts.save_rrd {
            files.push(p.clone());
        }
        if opts.spawn_viewer {
            let connected = spawn_viewer(opts.viewer_exe.as_deref()).and_then(|url| {
                RerunRecorder::new(&RerunSink::Connect(Some(url.clone())), &id)
                    .map_err(|e| format!("cannot stream to the viewer at {url}: {e}"))
            });
            match connected {
                Ok(r) => {
                    sinks.push(r);
                    setup
                        .destinations
                        .push("streaming live to the Rerun viewer".into());
                }
                Err(why) => {
                    let fallback = fallback_rrd(scene, opts);
                    setup.notes.push(format!(
                        "The Rerun viewer could not be started: {why}. The recording is saved \
                         to {} instead (open it with `rerun {}`).",
                        fallback.display(),
                        fallback.display()
                    ));
                    if !files.contains(&fallback) {
                        files.push(fallback);
                    }
                }
            }
        }
        for p in files {
            if let Some(dir) = p.parent().filter(|d| !d.as_os_str().is_empty())
                && let Err(e) = std::fs::create_dir_all(dir)
            {
                setup
                    .notes
                    .push(format!("cannot create {}: {e}", dir.display()));
                continue;
            }
            match RerunRecorder::new(&RerunSink::Save(p.clone()), &id) {
                Ok(r) => {
                    sinks.push(r);
                    setup
                        .destinations
                        .push(format!("saving to {} when the run ends", p.display()));
                    setup.files.push(p);
                }
                Err(e) => setup
                    .notes
                    .push(format!("cannot save {}: {e}", p.display())),
            }
        }
        for r in &sinks {
            // the whole scene name once, as the recording's name (the id carries a short form),
            // and what the run is
            if let Err(e) = r.describe_run(scene, &[]) {
                setup
                    .notes
                    .push(format!("cannot write the recording's properties: {e}"));
            }
            if let Some(l) = layout
                && let Err(e) = r.send_layout(l)
            {
                setup
                    .notes
                    .push(format!("cannot write the recording's blueprint: {e}"));
            }
        }
        if !sinks.is_empty() {
            setup.recorder = Some(Box::new(RerunSinks(sinks)));
        }
    }
    #[cfg(not(feature = "rerun"))]
    {
        let _ = (scene, layout);
        setup
            .notes
            .push("this build has no Rerun support (feature `rerun`): nothing is recorded".into());
    }
    setup
}
