//! The application: the document and UI state, the runtime resources (terrain loader, run
//! worker, autosave), and the frame loop that lays out the panels and applies what they return.

mod chrome;
mod modals;

use crate::airwake_view::AirwakePreview;
use crate::autosave::{Autosave, Recovery, default_state_dir, find_recoverable};
use crate::bench::Bench;
use crate::commands::Command;
use crate::file_dialog::{DialogKind, DialogResult, FileDialog};
use crate::map_view::{MapAction, MapInput, MapView, Tool, frame_of};
use crate::plan::{Plan, plan_route};
use crate::profile_view::ProfileView;
use crate::results::ResultsView;
use crate::run_panel::{RunPanel, SimBuilder, default_builder};
use crate::screenshot::{ScreenshotJob, ScreenshotStep};
use crate::shortcuts as sc;
use crate::state::{Document, Selection, validate_scene};
use crate::terrain_layer::TerrainLayer;
use egui::{Color32, RichText, Ui};
use std::path::{Path, PathBuf};
use std::time::Instant;
use voltwake_sim::scenario::{SceneError, load_scene};

/// How the app was started.
pub struct StartOptions {
    pub scene: Option<PathBuf>,
    pub screenshot: Option<PathBuf>,
    pub bench_frames: Option<u32>,
    /// Replace the route by one of this many segments (benchmark).
    pub bench_segments: Option<usize>,
    /// Use these terrain files instead of the scene's (benchmark with the full-resolution tile).
    pub terrain_override: Vec<PathBuf>,
    /// Per-user state folder (recovery files); default [`default_state_dir`].
    pub state_dir: Option<PathBuf>,
    /// Offer recovery files found at start.
    pub offer_recovery: bool,
    /// Start a run of the opened scene on the first frame (`--run`).
    pub run_at_start: bool,
    /// Plan a route between these two airports of the opened scene on the first frame, in the
    /// Plan tab (`--plan FROM:TO`).
    pub plan_at_start: Option<(String, String)>,
    /// Where runs record to (default: stream to a spawned viewer, else `out/SCENE.rrd`).
    pub run_options: Option<crate::run_panel::RunOptions>,
    pub builder: Option<SimBuilder>,
    pub process_start: Instant,
}

impl Default for StartOptions {
    fn default() -> Self {
        Self {
            scene: None,
            screenshot: None,
            bench_frames: None,
            bench_segments: None,
            terrain_override: Vec::new(),
            state_dir: None,
            offer_recovery: true,
            run_at_start: false,
            plan_at_start: None,
            run_options: None,
            builder: None,
            process_start: Instant::now(),
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BottomTab {
    Profile,
    Run,
    Results,
    Sweep,
    RoutePlanner,
}

/// Something that would discard unsaved work, waiting for the user's answer.
#[derive(Debug, Clone, PartialEq)]
enum Pending {
    New,
    OpenDialog,
    Quit,
}

/// Where the simulator's validation puts the current document.
#[derive(Debug, Clone, Default)]
struct Validation {
    version: Option<u64>,
    problem: Option<String>,
    field: Option<String>,
    bad_segments: Vec<usize>,
    missing_files: Vec<String>,
}

/// Result of one background trim check: the first segment that cannot be trimmed, with why.
type TrimCheckResult = Option<(usize, String)>;

/// The simulator's trim check of the route (its builder), run in the background after edits.
#[derive(Default)]
struct TrimCheck {
    /// Version the result belongs to.
    version: Option<u64>,
    running: Option<(u64, std::sync::mpsc::Receiver<TrimCheckResult>)>,
    /// Last version seen, and the UI time it was first seen (debounce).
    seen_version: Option<u64>,
    changed_at: f64,
    result: Option<(usize, String)>,
}

/// Seconds after the last edit before the trim check runs.
const TRIM_CHECK_DELAY_S: f64 = 0.8;

pub struct StudioApp {
    pub doc: Document,
    pub selection: Selection,
    pub map: MapView,
    pub profile: ProfileView,
    pub bottom_tab: BottomTab,
    pub terrain: TerrainLayer,
    pub run: RunPanel,
    pub results: Option<ResultsView>,
    /// Parameter sweeps of the scene file (the simulator's sweep library).
    pub sweep: crate::sweep_panel::SweepPanel,
    /// Route planning between two airports of the scene (the simulator's planner).
    pub planner: crate::plan_panel::PlanPanel,
    pub status: String,
    /// An error to show in a modal (opening a malformed scene...).
    pub error_modal: Option<String>,
    plan: Plan,
    mission: crate::mission_view::MissionOverlay,
    plan_version: Option<u64>,
    validation: Validation,
    trim_check: TrimCheck,
    /// Check trims with the simulator's builder after edits.
    pub check_trims: bool,
    autosave: Autosave,
    recoveries: Vec<Recovery>,
    dialog: Option<FileDialog>,
    pending: Option<Pending>,
    /// Action to perform once a Save As (asked for by the unsaved-changes prompt) is done.
    after_save: Option<Pending>,
    screenshot: Option<ScreenshotJob>,
    bench: Option<Bench>,
    terrain_override: Vec<PathBuf>,
    pub airwake_preview: AirwakePreview,
    aircraft_choices: (Option<u64>, Vec<String>),
    allow_close: bool,
    /// Start a run on the next frame (`--run`).
    run_pending: bool,
    plan_pending: Option<(String, String)>,
    /// Set when the window should close (the app asked for it).
    pub quit_requested: bool,
}

impl StudioApp {
    pub fn new(opts: StartOptions) -> Self {
        let state_dir = opts.state_dir.clone().unwrap_or_else(default_state_dir);
        let mut app = Self {
            doc: Document::new(crate::default_scene::empty_scene(), None),
            selection: Selection::None,
            map: MapView::default(),
            profile: ProfileView::default(),
            bottom_tab: BottomTab::Profile,
            terrain: TerrainLayer::new(),
            run: RunPanel::new(opts.builder.clone().unwrap_or_else(default_builder)),
            results: None,
            sweep: Default::default(),
            planner: Default::default(),
            status: String::new(),
            error_modal: None,
            plan: Plan::default(),
            mission: Default::default(),
            plan_version: None,
            validation: Validation::default(),
            trim_check: TrimCheck::default(),
            check_trims: opts.builder.is_none(),
            autosave: Autosave::new(state_dir.clone()),
            recoveries: Vec::new(),
            dialog: None,
            pending: None,
            after_save: None,
            screenshot: opts.screenshot.clone().map(ScreenshotJob::new),
            bench: opts.bench_frames.map(|n| Bench::new(n, opts.process_start)),
            terrain_override: opts.terrain_override.clone(),
            airwake_preview: AirwakePreview::new(10.0),
            aircraft_choices: (None, Vec::new()),
            allow_close: false,
            run_pending: opts.run_at_start,
            plan_pending: opts.plan_at_start.clone(),
            quit_requested: false,
        };
        if let Some(o) = &opts.run_options {
            app.run.options = o.clone();
        }
        if let Some(p) = &opts.scene {
            app.open_path(p);
        }
        if let Some(n) = opts.bench_segments {
            app.make_bench_route(n);
        }
        if opts.offer_recovery && opts.screenshot.is_none() && opts.bench_frames.is_none() {
            app.recoveries = find_recoverable(&state_dir);
        }
        app
    }

    // ----- document operations -------------------------------------------------------------

    /// Open a scene file. On error the current document is kept and the error (with line and
    /// column) is shown.
    pub fn open_path(&mut self, path: &Path) {
        match load_scene(path) {
            Ok(loaded) => self.replace_document(Document::from_loaded(loaded)),
            Err(e @ SceneError::Invalid { .. }) => {
                // Parses but fails a range/consistency check: open it so it can be fixed; the
                // problem is shown (and marked) by the live validation.
                match voltwake_sim::input_file::read_text(path)
                    .map_err(|e| e.to_string())
                    .and_then(|t| toml::from_str(&t).map_err(|e| e.to_string()))
                {
                    Ok(scene) => {
                        self.replace_document(Document::new(scene, Some(path.to_path_buf())));
                        self.status = format!("Opened with a problem: {e}");
                    }
                    Err(_) => self.error_modal = Some(format!("Cannot open the scene:\n{e}")),
                }
            }
            Err(e) => self.error_modal = Some(format!("Cannot open the scene:\n{e}")),
        }
    }

    fn replace_document(&mut self, doc: Document) {
        self.autosave.clear();
        self.doc = doc;
        self.selection = Selection::None;
        self.results = None;
        self.map.fit_pending = true;
        self.plan_version = None;
        self.validation = Validation::default();
        self.status = match &self.doc.path {
            Some(p) => format!("Opened {}", p.display()),
            None => "New scene".into(),
        };
    }

    /// Save to `path` atomically.
    pub fn save_to(&mut self, path: &Path) -> Result<(), String> {
        let text = self.doc.to_toml()?;
        voltwake_sim::assets::write_atomic(path, text.as_bytes())
            .map_err(|e| format!("cannot save {}: {e}", path.display()))?;
        self.doc.mark_saved(path.to_path_buf());
        self.autosave.clear();
        self.status = format!("Saved {}", path.display());
        Ok(())
    }

    fn save(&mut self) -> bool {
        match self.doc.path.clone() {
            Some(p) => match self.save_to(&p) {
                Ok(()) => true,
                Err(e) => {
                    self.error_modal = Some(e);
                    false
                }
            },
            None => {
                self.dialog = Some(FileDialog::new(DialogKind::SaveAs, None));
                false
            }
        }
    }

    /// Apply one command (the only way the document changes).
    pub fn apply(&mut self, cmd: Command) {
        let is_add_wp = matches!(
            cmd,
            Command::AddWaypoint { .. } | Command::InsertWaypoint { .. }
        );
        let is_add_b = matches!(cmd, Command::AddBuilding(_));
        match self.doc.apply(cmd) {
            Ok(()) => {
                if is_add_wp && let Some(w) = self.doc.scene.waypoints.last() {
                    self.selection = Selection::Waypoint(w.name.clone());
                }
                if is_add_b {
                    self.selection = Selection::Building(self.doc.scene.buildings.len() - 1);
                }
                self.fix_selection();
            }
            Err(e) => self.status = e,
        }
    }

    pub fn undo(&mut self) {
        if self.doc.undo() {
            self.fix_selection();
        }
    }

    pub fn redo(&mut self) {
        if self.doc.redo() {
            self.fix_selection();
        }
    }

    fn fix_selection(&mut self) {
        let s = &self.doc.scene;
        let ok = match &self.selection {
            Selection::None => true,
            Selection::Segment(i) => s.route.as_ref().is_some_and(|r| *i < r.segments.len()),
            Selection::Waypoint(n) => s.waypoints.iter().any(|w| &w.name == n),
            Selection::Airport(n) => s.airports.iter().any(|a| &a.ident == n),
            Selection::Building(i) => *i < s.buildings.len(),
        };
        if !ok {
            self.selection = Selection::None;
        }
    }

    fn delete_selection(&mut self) {
        let cmd = match &self.selection {
            Selection::Segment(i) => Command::DeleteSegment { index: *i },
            Selection::Waypoint(n) => Command::DeleteWaypoint { name: n.clone() },
            Selection::Building(i) => Command::DeleteBuilding { index: *i },
            _ => return,
        };
        self.apply(cmd);
    }

    /// Ask before an action that would lose unsaved work.
    fn request(&mut self, action: Pending) {
        if self.doc.is_dirty() {
            self.pending = Some(action);
        } else {
            self.perform(action);
        }
    }

    fn perform(&mut self, action: Pending) {
        match action {
            Pending::New => {
                self.replace_document(Document::new(crate::default_scene::empty_scene(), None))
            }
            Pending::OpenDialog => {
                self.dialog = Some(FileDialog::new(DialogKind::Open, self.doc.path.as_deref()))
            }
            Pending::Quit => {
                self.autosave.clear();
                self.allow_close = true;
                self.quit_requested = true;
            }
        }
    }

    /// Validate and start a background run of the current document.
    pub fn start_run(&mut self, ctx: &egui::Context) {
        if self.run.is_running() {
            return;
        }
        match validate_scene(&self.doc.scene, &self.doc.anchor_path()) {
            Ok(loaded) => {
                self.run.start(loaded, ctx);
                self.bottom_tab = BottomTab::Run;
            }
            Err(e) => {
                self.run.error = Some(format!("the scene is not valid: {e}"));
                self.bottom_tab = BottomTab::Run;
            }
        }
    }

    /// Replace the route by the benchmark's `n`-segment survey flight.
    fn make_bench_route(&mut self, n: usize) {
        let scene = crate::bench::survey_route(&self.doc.scene, n);
        self.doc = Document::new(scene, self.doc.path.clone());
        self.map.fit_pending = true;
    }

    // ----- per-frame bookkeeping -------------------------------------------------------------

    /// Recompute caches that depend on the document (plan, validation, terrain request).
    fn refresh(&mut self, ctx: &egui::Context) {
        let v = self.doc.version();
        if self.plan_version != Some(v) {
            self.plan = plan_route(&self.doc.scene);
            self.mission = crate::mission_view::mission_overlay(&self.doc.scene);
            self.plan_version = Some(v);
        }
        if self.validation.version != Some(v) {
            let anchor = self.doc.anchor_path();
            let mut val = Validation {
                version: Some(v),
                ..Default::default()
            };
            if let Err(e) = validate_scene(&self.doc.scene, &anchor) {
                let (field, msg) = match &e {
                    SceneError::Invalid { field, message, .. } => (field.clone(), message.clone()),
                    SceneError::Parse { field, message, .. } => (field.clone(), message.clone()),
                    SceneError::Io { .. } => (String::new(), e.to_string()),
                };
                if let Some(i) = segment_index_of_field(&field) {
                    val.bad_segments.push(i);
                }
                val.problem = Some(if field.is_empty() {
                    msg
                } else {
                    format!("{field}: {msg}")
                });
                val.field = Some(field);
            }
            let asset =
                voltwake_sim::assets::resolve_relative(&anchor, &self.doc.scene.aircraft.asset);
            if !asset.is_file() {
                val.missing_files
                    .push(format!("aircraft asset not found: {}", asset.display()));
            }
            for b in &self.doc.scene.buildings {
                if let Some(a) = &b.airwake {
                    let p = voltwake_sim::assets::resolve_relative(&anchor, &a.table);
                    if !p.is_file() {
                        val.missing_files.push(format!(
                            "airwake table of {} not found: {}",
                            b.name,
                            p.display()
                        ));
                    }
                    for n in &a.nested {
                        let p = voltwake_sim::assets::resolve_relative(&anchor, n);
                        if !p.is_file() {
                            val.missing_files.push(format!(
                                "nested airwake table of {} not found: {}",
                                b.name,
                                p.display()
                            ));
                        }
                    }
                }
            }
            self.validation = val;
        }
        self.update_trim_check(ctx);
        let sources: Vec<PathBuf> = if self.terrain_override.is_empty() {
            let anchor = self.doc.anchor_path();
            self.doc
                .scene
                .terrain
                .sources
                .iter()
                .map(|p| voltwake_sim::assets::resolve_relative(&anchor, p))
                .collect()
        } else {
            self.terrain_override.clone()
        };
        let origin = (self.doc.scene.origin.lat_deg, self.doc.scene.origin.lon_deg);
        self.terrain.request(sources, origin, ctx);
        self.terrain.poll(ctx);
    }

    fn update_trim_check(&mut self, ctx: &egui::Context) {
        let v = self.doc.version();
        let now = ctx.input(|i| i.time);
        let tc = &mut self.trim_check;
        if let Some((rv, rx)) = &tc.running {
            match rx.try_recv() {
                Ok(r) => {
                    if *rv == v {
                        tc.result = r;
                        tc.version = Some(v);
                    }
                    tc.running = None;
                }
                Err(std::sync::mpsc::TryRecvError::Empty) => {
                    ctx.request_repaint_after(std::time::Duration::from_millis(200));
                }
                Err(_) => tc.running = None,
            }
        }
        if tc.version == Some(v) || !self.check_trims {
            return;
        }
        if tc.seen_version != Some(v) {
            tc.seen_version = Some(v);
            tc.changed_at = now;
        }
        if self.validation.problem.is_some() || self.doc.scene.route.is_none() {
            tc.version = Some(v);
            tc.result = None;
            return;
        }
        if tc.running.is_some() {
            return;
        }
        if now - tc.changed_at < TRIM_CHECK_DELAY_S {
            ctx.request_repaint_after(std::time::Duration::from_millis(300));
            return;
        }
        let Ok(loaded) = validate_scene(&self.doc.scene, &self.doc.anchor_path()) else {
            return;
        };
        let (tx, rx) = std::sync::mpsc::channel();
        let c = ctx.clone();
        if std::thread::Builder::new()
            .name("trim-check".into())
            .spawn(move || {
                let _ = tx.send(crate::sim_bridge::segment_problem(&loaded));
                c.request_repaint();
            })
            .is_ok()
        {
            tc.running = Some((v, rx));
        }
    }

    /// The simulator's trim verdict on a segment, if it rejects one.
    pub fn trim_problem(&self) -> Option<&(usize, String)> {
        self.trim_check.result.as_ref()
    }

    /// Segments to mark as rejected (validation or trim).
    fn bad_segments(&self) -> Vec<usize> {
        let mut v = self.validation.bad_segments.clone();
        if let Some((i, _)) = &self.trim_check.result {
            v.push(*i);
        }
        v
    }

    /// The problem of segment `i` (validation first, then trim).
    fn segment_problem_text(&self, i: usize) -> Option<String> {
        if self.validation.bad_segments.contains(&i) {
            return self.validation.problem.clone();
        }
        match &self.trim_check.result {
            Some((s, msg)) if *s == i => Some(format!("route.segments[{i}] {msg}")),
            _ => None,
        }
    }

    /// The problem the simulator's validation reports, if any.
    pub fn validation_problem(&self) -> Option<&str> {
        self.validation.problem.as_deref()
    }

    /// Files the scene names that are missing (aircraft, airwake tables, terrain).
    pub fn missing_files(&self) -> Vec<String> {
        let mut v = self.validation.missing_files.clone();
        v.extend(self.terrain.problems());
        v
    }

    pub fn plan(&self) -> &Plan {
        &self.plan
    }

    /// The points and legs of a non-route mission (`[evtol]`, `[multirotor]`, `[hybrid]`).
    pub fn mission(&self) -> &crate::mission_view::MissionOverlay {
        &self.mission
    }

    // ----- UI --------------------------------------------------------------------------------

    fn scene_panel(&mut self, ui: &mut Ui) -> Vec<Command> {
        let mut cmds = Vec::new();
        egui::ScrollArea::vertical().show(ui, |ui| {
            ui.horizontal(|ui| {
                let l = ui.label("Scene name");
                let mut name = self.doc.scene.name.clone();
                if ui
                    .text_edit_singleline(&mut name)
                    .labelled_by(l.id)
                    .changed()
                {
                    cmds.push(Command::SetName(name));
                }
            });
            let route_title = if self.doc.scene.route.is_none() && !self.mission.is_empty() {
                "Mission"
            } else {
                "Route"
            };
            egui::CollapsingHeader::new(route_title)
                .id_salt("route-section")
                .default_open(true)
                .show(ui, |ui| match &self.doc.scene.route {
                    None if !self.mission.is_empty() => {
                        crate::mission_view::mission_ui(ui, &self.mission);
                    }
                    None => {
                        ui.label("No route: pick \"Add waypoint\" and click the map.");
                    }
                    Some(r) => {
                        ui.label(format!("Start at {}", r.start.at));
                        for (i, s) in r.segments.iter().enumerate() {
                            let bad = self.validation.bad_segments.contains(&i)
                                || self
                                    .trim_check
                                    .result
                                    .as_ref()
                                    .is_some_and(|(s, _)| *s == i);
                            let mut t = RichText::new(crate::inspector::segment_summary(i, s));
                            if bad {
                                t = t.color(Color32::from_rgb(255, 80, 60));
                            }
                            if ui
                                .selectable_label(self.selection == Selection::Segment(i), t)
                                .clicked()
                            {
                                self.selection = Selection::Segment(i);
                            }
                        }
                    }
                });
            egui::CollapsingHeader::new("Waypoints").show(ui, |ui| {
                for w in &self.doc.scene.waypoints {
                    let sel = Selection::Waypoint(w.name.clone());
                    if ui
                        .selectable_label(
                            self.selection == sel,
                            format!("{} ({:.4}, {:.4})", w.name, w.lat_deg, w.lon_deg),
                        )
                        .clicked()
                    {
                        self.selection = sel;
                    }
                }
            });
            egui::CollapsingHeader::new("Buildings").show(ui, |ui| {
                for (i, b) in self.doc.scene.buildings.iter().enumerate() {
                    let wake = if b.airwake.is_some() {
                        " (airwake)"
                    } else {
                        ""
                    };
                    if ui
                        .selectable_label(
                            self.selection == Selection::Building(i),
                            format!("{}{wake}", b.name),
                        )
                        .clicked()
                    {
                        self.selection = Selection::Building(i);
                    }
                }
            });
            egui::CollapsingHeader::new("Aircraft and initial conditions")
                .default_open(true)
                .show(ui, |ui| {
                    let v = self.doc.version();
                    if self.aircraft_choices.0 != Some(v) {
                        let anchor = self.doc.anchor_path();
                        let dir = anchor.parent().unwrap_or(Path::new(".")).to_path_buf();
                        self.aircraft_choices = (
                            Some(v),
                            crate::scene_panel::known_aircraft(&self.doc.scene, &dir),
                        );
                    }
                    cmds.extend(crate::scene_panel::aircraft_ui(
                        ui,
                        &self.doc.scene,
                        &self.aircraft_choices.1,
                    ));
                });
            egui::CollapsingHeader::new("Atmosphere and wind")
                .default_open(true)
                .show(ui, |ui| {
                    cmds.extend(crate::scene_panel::environment_ui(ui, &self.doc.scene))
                });
            egui::CollapsingHeader::new("Events (faults)").show(ui, |ui| {
                cmds.extend(crate::scene_panel::events_ui(ui, &self.doc.scene))
            });
            egui::CollapsingHeader::new("Simulation settings").show(ui, |ui| {
                cmds.extend(crate::scene_panel::sim_ui(ui, &self.doc.scene))
            });
        });
        cmds
    }

    fn inspector(&mut self, ui: &mut Ui) -> Vec<Command> {
        let mut cmds = Vec::new();
        egui::ScrollArea::vertical().show(ui, |ui| match self.selection.clone() {
            Selection::None => {
                ui.heading("Inspector");
                ui.label("Select a segment, waypoint or building on the map or in the lists.");
                if let Some(p) = &self.validation.problem {
                    ui.label(RichText::new(format!("⚠ {p}")).color(Color32::from_rgb(230, 80, 60)));
                }
            }
            Selection::Segment(i) => {
                if let Some(seg) = self
                    .doc
                    .scene
                    .route
                    .as_ref()
                    .and_then(|r| r.segments.get(i))
                {
                    let problem = self.segment_problem_text(i);
                    let alt_ft = self
                        .plan
                        .segment_points
                        .get(i)
                        .and_then(|(a, _)| self.plan.points.get(*a))
                        .map(|p| voltwake_sim::units::m_to_ft(p.alt_msl_m))
                        .unwrap_or(1000.0);
                    cmds.extend(crate::inspector::segment_ui(
                        ui,
                        &self.doc.scene,
                        i,
                        &seg.clone(),
                        problem.as_deref(),
                        alt_ft,
                    ));
                    for (si, note) in &self.plan.notes {
                        if *si == i {
                            ui.small(format!("Map/profile: {note}"));
                        }
                    }
                }
            }
            Selection::Waypoint(n) => {
                cmds.extend(crate::inspector::waypoint_ui(ui, &self.doc.scene, &n))
            }
            Selection::Airport(id) => {
                if let Some(a) = self.doc.scene.airports.iter().find(|a| a.ident == id) {
                    ui.heading(format!("Airport {}", a.ident));
                    ui.label(&a.name);
                    ui.label(format!("{:.5}, {:.5}", a.lat_deg, a.lon_deg));
                    ui.label(format!("Field elevation {:.0} ft", a.elevation_ft));
                }
            }
            Selection::Building(i) => {
                let anchor = self.doc.anchor_path();
                cmds.extend(crate::buildings::building_ui(
                    ui,
                    &self.doc.scene,
                    i,
                    &anchor,
                    &mut self.airwake_preview,
                ));
            }
        });
        cmds
    }

    fn bottom_panel(&mut self, ui: &mut Ui) {
        ui.horizontal(|ui| {
            ui.selectable_value(&mut self.bottom_tab, BottomTab::Profile, "Profile");
            ui.selectable_value(&mut self.bottom_tab, BottomTab::Run, "Run & record");
            ui.selectable_value(&mut self.bottom_tab, BottomTab::Results, "Results");
            ui.selectable_value(&mut self.bottom_tab, BottomTab::Sweep, "Sweep");
            ui.selectable_value(&mut self.bottom_tab, BottomTab::RoutePlanner, "Plan");
        });
        ui.separator();
        match self.bottom_tab {
            BottomTab::Profile => {
                let frame = frame_of(&self.doc.scene);
                let airports: Vec<(f64, f64)> = self
                    .doc
                    .scene
                    .airports
                    .iter()
                    .map(|a| frame.en_from_latlon(a.lat_deg, a.lon_deg))
                    .collect();
                self.profile.update(
                    self.doc.version(),
                    &self.plan,
                    &frame,
                    &self.terrain,
                    &airports,
                );
                if let Some(seg) = self.profile.ui(ui, None) {
                    self.selection = Selection::Segment(seg);
                }
            }
            BottomTab::Run => {
                let s = ui.ctx().format_shortcut(&sc::RUN);
                if self.run.ui(ui, &s) {
                    let c = ui.ctx().clone();
                    self.start_run(&c);
                }
            }
            BottomTab::Sweep => {
                let path = self.doc.path.clone();
                let dirty = self.doc.is_dirty();
                self.sweep.ui(ui, path.as_deref(), dirty);
            }
            BottomTab::RoutePlanner => {
                let version = self.doc.version();
                let (start, take) = self.planner.ui(ui, &self.doc.scene, version);
                let run = self.results.as_ref().map(|r| &r.report);
                if let Some(state) = self.planner.reach_ui(ui, run) {
                    let (scene, anchor) = (self.doc.scene.clone(), self.doc.anchor_path());
                    let c = ui.ctx().clone();
                    self.planner.start_reach(&scene, &anchor, state, &c);
                }
                if start {
                    let anchor = self.doc.anchor_path();
                    let scene = self.doc.scene.clone();
                    let c = ui.ctx().clone();
                    self.planner.start(&scene, &anchor, version, &c);
                }
                if let Some(u) = take {
                    self.apply(crate::commands::Command::UsePlannedRoute {
                        route: u.route,
                        waypoints: u.waypoints,
                    });
                }
            }
            BottomTab::Results => match &mut self.results {
                Some(r) => r.ui(ui),
                None => {
                    ui.label("No results yet: run the scene.");
                }
            },
        }
    }

    /// One frame of the whole UI (called by eframe and by the tests' harness).
    pub fn frame(&mut self, ui: &mut Ui) {
        let t0 = Instant::now();
        let ctx = ui.ctx().clone();
        // After the document's caches and the terrain request are up to date: "ready" means
        // the terrain (if any) has been loaded, not merely not requested yet.
        self.refresh(&ctx);
        let ready = !self.terrain.is_loading();
        if let Some(b) = &mut self.bench {
            if let Some(d) = b.begin_frame(ready) {
                self.map.pan_by(d);
                ctx.request_repaint();
            } else if !b.done {
                ctx.request_repaint();
            }
        }
        if let Some(f) = self.run.poll(&ctx) {
            let frame = frame_of(&self.doc.scene);
            self.results = Some(ResultsView::new(f.report, f.notes, &frame));
            self.bottom_tab = BottomTab::Results;
        }
        self.sweep.poll(&ctx);
        self.planner.poll();
        self.shortcuts(&ctx);

        // Close requests from the window manager: ask first if there is unsaved work.
        if ctx.input(|i| i.viewport().close_requested()) && !self.allow_close {
            if self.doc.is_dirty() {
                ctx.send_viewport_cmd(egui::ViewportCommand::CancelClose);
                self.pending = Some(Pending::Quit);
            } else {
                self.autosave.clear();
            }
        }

        // The panels are not filled: the window is cleared to their colour (`clear_color`), so
        // each pixel is drawn once less (what decides frame time on a software renderer).
        let panel = egui::Frame::side_top_panel(ui.style()).fill(Color32::TRANSPARENT);
        egui::Panel::top("menu")
            .frame(panel)
            .show(ui, |ui| self.menu_bar(ui));
        egui::Panel::top("toolbar")
            .frame(panel)
            .show(ui, |ui| self.toolbar(ui));
        egui::Panel::bottom("status")
            .frame(panel)
            .show(ui, |ui| self.status_bar(ui));
        egui::Panel::bottom("bottom")
            .frame(panel)
            .resizable(true)
            .default_size(250.0)
            .show(ui, |ui| self.bottom_panel(ui));
        let mut cmds = Vec::new();
        egui::Panel::left("scene")
            .frame(panel)
            .resizable(true)
            .default_size(330.0)
            .show(ui, |ui| cmds.extend(self.scene_panel(ui)));
        egui::Panel::right("inspector")
            .frame(panel)
            .resizable(true)
            .default_size(340.0)
            .show(ui, |ui| cmds.extend(self.inspector(ui)));
        let mut actions = Vec::new();
        egui::CentralPanel::no_frame().show(ui, |ui| {
            let flown = self
                .results
                .as_ref()
                .map(|r| r.flown.as_slice())
                .unwrap_or(&[]);
            let bad = self.bad_segments();
            let cursor = self
                .results
                .as_ref()
                .map(|r| r.positions_at_selected())
                .unwrap_or_default();
            let reach = self.planner.reach_layers();
            let input = MapInput {
                scene: &self.doc.scene,
                plan: &self.plan,
                terrain: &self.terrain,
                selection: &self.selection,
                bad_segments: &bad,
                flown,
                cursor: &cursor,
                mission: &self.mission,
                candidates: self
                    .planner
                    .view
                    .as_ref()
                    .map(|v| v.lines.as_slice())
                    .unwrap_or(&[]),
                reach: &reach,
            };
            actions = self.map.ui(ui, &input);
        });
        for c in cmds {
            self.apply(c);
        }
        for a in actions {
            match a {
                MapAction::Command(c) => self.apply(c),
                MapAction::Select(s) => self.selection = s,
                MapAction::EndGesture => self.doc.end_gesture(),
            }
        }
        if !ctx.egui_is_using_pointer() && ctx.memory(|m| m.focused().is_none()) {
            self.doc.end_gesture();
        }
        self.modals(&ctx);
        if self.run_pending {
            // `--run`: the scene opened (or failed to, shown in its modal); run what is open.
            self.run_pending = false;
            if self.error_modal.is_none() {
                self.start_run(&ctx);
            }
        }
        if let Some((from, to)) = self.plan_pending.take()
            && self.error_modal.is_none()
        {
            // `--plan FROM:TO`: the Plan tab, planning the opened scene
            self.bottom_tab = BottomTab::RoutePlanner;
            self.planner.from = from;
            self.planner.to = to;
            let (scene, anchor) = (self.doc.scene.clone(), self.doc.anchor_path());
            self.planner
                .start(&scene, &anchor, self.doc.version(), &ctx);
        }
        self.autosave.tick(ctx.input(|i| i.time), &self.doc);

        if let Some(job) = &mut self.screenshot {
            match job.frame(
                &ctx,
                ready && !self.run.is_running() && !self.planner.is_running(),
            ) {
                ScreenshotStep::Wait => {}
                ScreenshotStep::Done(r) => {
                    match r {
                        Ok(()) => println!("screenshot written to {}", job.out.display()),
                        Err(e) => eprintln!("screenshot failed: {e}"),
                    }
                    self.screenshot = None;
                    self.allow_close = true;
                    self.quit_requested = true;
                }
            }
        }
        if let Some(b) = &mut self.bench
            && b.end_frame(t0.elapsed().as_secs_f64(), &ctx)
        {
            self.allow_close = true;
            self.quit_requested = true;
        }
        if self.quit_requested && self.allow_close {
            ctx.send_viewport_cmd(egui::ViewportCommand::Close);
        }
    }
}

/// `route.segments[3].airspeed_kias` → 3.
pub fn segment_index_of_field(field: &str) -> Option<usize> {
    let rest = field.strip_prefix("route.segments[")?;
    rest.split(']').next()?.parse().ok()
}

impl eframe::App for StudioApp {
    fn ui(&mut self, ui: &mut Ui, frame: &mut eframe::Frame) {
        if let Some(b) = &mut self.bench {
            b.note_cpu(frame.info().cpu_usage);
        }
        self.frame(ui);
    }

    /// The panels' colour: panels draw no fill of their own (see `frame`).
    fn clear_color(&self, visuals: &egui::Visuals) -> [f32; 4] {
        visuals.panel_fill.to_normalized_gamma_f32()
    }

    fn on_exit(&mut self, _gl: Option<&eframe::glow::Context>) {
        if !self.doc.is_dirty() {
            self.autosave.clear();
        } else {
            // Leave the latest state for recovery.
            self.autosave.write(&self.doc);
        }
    }
}

#[cfg(test)]
mod tests {
    #[test]
    fn field_to_segment_index() {
        assert_eq!(
            super::segment_index_of_field("route.segments[12].to"),
            Some(12)
        );
        assert_eq!(super::segment_index_of_field("route.start.at"), None);
    }
}
