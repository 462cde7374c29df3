//! Route planning from the editor (the *Plan* tab): pick two airports of the scene and an
//! objective, press *Plan*; the simulator's planner (`voltwake_sim::planner::plan`, the same call
//! as `voltwake plan-route`) runs on a worker thread on the document as it is (unsaved edits
//! included), and its candidate routes are drawn on the map with their estimated landing charge,
//! time and clearance. *Use route N* replaces the document's route and adds its waypoints (one
//! undo step); *Run* then flies it with the full simulation.
//!
//! Below it, *Reach*: from the state of the last run at a chosen time, which airports can still
//! be reached by glide and with power (reserve kept), and both footprints drawn on the map
//! (`voltwake_sim::planner::reach`, the same as `voltwake reach`).

use egui::{Color32, RichText, Ui};
use std::sync::mpsc::{Receiver, TryRecvError, channel};
use voltwake_sim::planner::reach::{
    Reach, ReachOptions, ReachResult, ReachState, reach_table, scene_fields,
};
use voltwake_sim::planner::{
    Objective, PlanInputs, PlanOptions, PlanResult, SceneEnvironment, plan,
};
use voltwake_sim::runner::RunReport;
use voltwake_sim::scenario::{Scene, Waypoint};
use voltwake_sim::units::m_to_ft;

/// A finished plan: the planner's result and each route as a scene.
#[derive(Debug, Clone)]
pub struct PlanView {
    pub result: PlanResult,
    pub scenes: Vec<Scene>,
    /// (east, north) polylines of the candidates, departure first.
    pub lines: Vec<Vec<[f64; 2]>>,
    /// Document version the plan was made for.
    pub version: u64,
}

pub struct PlanPanel {
    pub from: String,
    pub to: String,
    pub objective: Objective,
    pub view: Option<PlanView>,
    pub error: Option<String>,
    job: Option<Receiver<Result<PlanView, String>>>,
    /// Time of the last run to take the reach from, s.
    pub reach_t_s: f64,
    pub reach: Option<ReachResult>,
    pub reach_error: Option<String>,
    reach_job: Option<Receiver<Result<ReachResult, String>>>,
}

impl Default for PlanPanel {
    fn default() -> Self {
        Self {
            from: String::new(),
            to: String::new(),
            objective: Objective::MaxLandingSoc,
            view: None,
            error: None,
            job: None,
            reach_t_s: 0.0,
            reach: None,
            reach_error: None,
            reach_job: None,
        }
    }
}

/// The state of a fixed-wing run at the recorded sample nearest `t_s`, if the run has one.
pub fn run_state_at(report: &RunReport, t_s: f64) -> Option<ReachState> {
    let s = &report.series;
    let (e, n, a, soc) = (
        s.get("flight/east_m")?,
        s.get("flight/north_m")?,
        s.get("flight/alt_msl_m")?,
        s.get("battery/soc")?,
    );
    let len = e
        .values
        .len()
        .min(n.values.len())
        .min(a.values.len())
        .min(soc.values.len());
    let i = (0..len).min_by(|&i, &j| (e.t_s[i] - t_s).abs().total_cmp(&(e.t_s[j] - t_s).abs()))?;
    Some(ReachState {
        t_s: e.t_s[i],
        east_m: e.values[i],
        north_m: n.values[i],
        alt_msl_m: a.values[i],
        soc: soc.values[i],
    })
}

/// What the document should do with a candidate: its route and the waypoints it adds.
#[derive(Debug, Clone, PartialEq)]
pub struct UseRoute {
    pub route: voltwake_sim::scenario::Route,
    pub waypoints: Vec<Waypoint>,
}

impl PlanPanel {
    pub fn is_running(&self) -> bool {
        self.job.is_some()
    }

    /// Start planning `scene` (resolved as if saved at `anchor`).
    pub fn start(
        &mut self,
        scene: &Scene,
        anchor: &std::path::Path,
        version: u64,
        ctx: &egui::Context,
    ) {
        self.error = None;
        let loaded = match crate::state::validate_scene(scene, anchor) {
            Ok(l) => l,
            Err(e) => {
                self.error = Some(e.to_string());
                return;
            }
        };
        let (from, to, objective) = (self.from.clone(), self.to.clone(), self.objective);
        self.job = Some(spawn_job(ctx, move || -> Result<PlanView, String> {
            let inputs =
                PlanInputs::from_scene(&loaded, None, &from, &to).map_err(|e| e.to_string())?;
            let climb = inputs.env.climb;
            let opts = PlanOptions {
                objective,
                climb,
                ..PlanOptions::default()
            };
            let result = plan(&inputs, &opts).map_err(|e| e.to_string())?;
            let start = inputs.start_m();
            let scenes = result
                .routes
                .iter()
                .map(|r| {
                    voltwake_sim::planner::scene_out::route_scene(
                        &loaded.scene,
                        &loaded.path,
                        &loaded.path,
                        &result,
                        r,
                    )
                })
                .collect();
            let lines = result
                .routes
                .iter()
                .map(|r| {
                    std::iter::once([start.0, start.1])
                        .chain(r.legs.iter().map(|l| [l.to_m.0, l.to_m.1]))
                        .collect()
                })
                .collect();
            Ok(PlanView {
                result,
                scenes,
                lines,
                version,
            })
        }));
    }

    pub fn reach_running(&self) -> bool {
        self.reach_job.is_some()
    }

    /// Start computing the reach from `state` in `scene` (resolved as if saved at `anchor`).
    pub fn start_reach(
        &mut self,
        scene: &Scene,
        anchor: &std::path::Path,
        state: ReachState,
        ctx: &egui::Context,
    ) {
        self.reach_error = None;
        let loaded = match crate::state::validate_scene(scene, anchor) {
            Ok(l) => l,
            Err(e) => {
                self.reach_error = Some(e.to_string());
                return;
            }
        };
        self.reach_job = Some(spawn_job(ctx, move || -> Result<ReachResult, String> {
            let env = SceneEnvironment::from_scene(&loaded, None).map_err(|e| e.to_string())?;
            let table = reach_table(&env);
            let fields = scene_fields(&loaded.scene, &env.frame);
            Ok(
                Reach::in_environment(&env, &table, &fields, ReachOptions::default())
                    .from_state(&state),
            )
        }));
    }

    /// The footprints to draw: (closed polyline east/north, colour).
    pub fn reach_layers(&self) -> Vec<(Vec<[f64; 2]>, Color32)> {
        let Some(r) = &self.reach else {
            return Vec::new();
        };
        [
            (&r.glide_footprint_m, GLIDE_COLOR),
            (&r.powered_footprint_m, POWERED_COLOR),
        ]
        .into_iter()
        .map(|(fp, c)| (fp.iter().map(|p| [p.0, p.1]).collect(), c))
        .collect()
    }

    /// The Reach section; returns the state to compute the reach from when *Reach* is pressed.
    pub fn reach_ui(&mut self, ui: &mut Ui, run: Option<&RunReport>) -> Option<ReachState> {
        let mut want = None;
        ui.separator();
        let end = run
            .and_then(|r| r.series.get("flight/east_m"))
            .and_then(|s| s.t_s.last().copied());
        let Some(end) = end else {
            ui.label("Reach: run a fixed-wing scene first, then pick a time of the run.");
            return None;
        };
        ui.horizontal(|ui| {
            ui.label("Reach from the last run at t =");
            ui.add(
                egui::DragValue::new(&mut self.reach_t_s)
                    .range(0.0..=end)
                    .speed(5.0)
                    .suffix(" s"),
            );
            let label = if self.reach_running() {
                "Computing…"
            } else {
                "▶ Reach"
            };
            if ui
                .add_enabled(!self.reach_running(), egui::Button::new(label))
                .clicked()
            {
                want = run.and_then(|r| run_state_at(r, self.reach_t_s));
            }
        });
        if let Some(e) = &self.reach_error {
            ui.colored_label(Color32::from_rgb(230, 80, 60), e);
        }
        if let Some(r) = &self.reach {
            let s = &r.state;
            ui.horizontal(|ui| {
                ui.colored_label(GLIDE_COLOR, "■ glide");
                ui.colored_label(POWERED_COLOR, "■ powered");
                ui.label(format!(
                    "at {:.0} s, {:.0} ft, SOC {:.1} %: best glide {:.0} KCAS at {:.1}:1, {:.2} kWh above the reserve",
                    s.t_s,
                    m_to_ft(s.alt_msl_m),
                    100.0 * s.soc,
                    r.best_glide_kcas,
                    r.glide_ratio,
                    r.energy_to_reserve_kwh
                ));
            });
            for a in &r.airports {
                ui.label(format!(
                    "{}: {:.1} km at {:.0}° — by glide {}, with power {} ({:.1} % on arrival)",
                    a.ident,
                    a.distance_m / 1000.0,
                    a.bearing_deg,
                    if a.by_glide { "yes" } else { "no" },
                    if a.by_power { "yes" } else { "no" },
                    100.0 * a.powered_arrival_soc
                ));
            }
        }
        want
    }

    pub fn poll(&mut self) {
        if let Some(rx) = &self.reach_job {
            match rx.try_recv() {
                Ok(r) => {
                    match r {
                        Ok(v) => self.reach = Some(v),
                        Err(e) => self.reach_error = Some(e),
                    }
                    self.reach_job = None;
                }
                Err(TryRecvError::Empty) => {}
                Err(TryRecvError::Disconnected) => {
                    self.reach_error =
                        Some("the reach computation stopped without a result".into());
                    self.reach_job = None;
                }
            }
        }
        let Some(rx) = &self.job else { return };
        match rx.try_recv() {
            Ok(Ok(v)) => {
                self.view = Some(v);
                self.job = None;
            }
            Ok(Err(e)) => {
                self.error = Some(e);
                self.view = None;
                self.job = None;
            }
            Err(TryRecvError::Empty) => {}
            Err(TryRecvError::Disconnected) => {
                self.error = Some("the planner stopped without a result".into());
                self.job = None;
            }
        }
    }

    /// The tab. Returns `(true, None)` when *Plan* was pressed, `(false, Some(use))` when a
    /// candidate was taken.
    pub fn ui(&mut self, ui: &mut Ui, scene: &Scene, version: u64) -> (bool, Option<UseRoute>) {
        let mut start = false;
        let mut take = None;
        let idents: Vec<String> = scene.airports.iter().map(|a| a.ident.clone()).collect();
        if idents.len() < 2 {
            ui.label("Planning needs two airports in the scene ([[airports]]).");
            return (false, None);
        }
        if !idents.contains(&self.from) {
            self.from = scene
                .route
                .as_ref()
                .map(|r| r.start.at.clone())
                .filter(|s| idents.contains(s))
                .unwrap_or_else(|| idents[0].clone());
        }
        if !idents.contains(&self.to) || self.to == self.from {
            self.to = idents
                .iter()
                .find(|i| **i != self.from)
                .cloned()
                .unwrap_or_default();
        }
        ui.horizontal(|ui| {
            ui.label("From");
            egui::ComboBox::from_id_salt("plan_from")
                .selected_text(self.from.clone())
                .show_ui(ui, |ui| {
                    for i in &idents {
                        ui.selectable_value(&mut self.from, i.clone(), i);
                    }
                });
            ui.label("to");
            egui::ComboBox::from_id_salt("plan_to")
                .selected_text(self.to.clone())
                .show_ui(ui, |ui| {
                    for i in &idents {
                        ui.selectable_value(&mut self.to, i.clone(), i);
                    }
                });
            ui.label("objective");
            egui::ComboBox::from_id_salt("plan_objective")
                .selected_text(self.objective.name())
                .show_ui(ui, |ui| {
                    for o in [
                        Objective::MaxLandingSoc,
                        Objective::MinTime,
                        Objective::MinEnergy,
                    ] {
                        ui.selectable_value(&mut self.objective, o, o.name());
                    }
                });
            let label = if self.is_running() {
                "Planning…"
            } else {
                "▶ Plan"
            };
            if ui
                .add_enabled(
                    !self.is_running() && self.from != self.to,
                    egui::Button::new(label),
                )
                .clicked()
            {
                start = true;
            }
        });
        ui.label(
            RichText::new(
                "1,000 ft over the terrain, 12,000 ft ceiling, 30 % landing reserve, the scene's \
                 no-go areas; figures are the planner's estimate — Run the route for the full \
                 simulation (voltwake plan-route re-flies and compares).",
            )
            .small(),
        );
        if let Some(e) = &self.error {
            ui.colored_label(Color32::from_rgb(230, 80, 60), e);
        }
        if let Some(v) = &self.view {
            if v.version != version {
                ui.label(RichText::new("The scene changed since this plan.").italics());
            }
            let s = &v.result.stats;
            ui.label(format!(
                "{} → {}: {} route(s); {} segment costs in {:.2} s",
                v.result.from.ident,
                v.result.to.ident,
                v.result.routes.len(),
                s.evaluations,
                s.total_s
            ));
            for (k, r) in v.result.routes.iter().enumerate() {
                let e = &r.estimate;
                ui.horizontal(|ui| {
                    ui.colored_label(candidate_color(k), "■");
                    ui.label(format!(
                        "Route {}: landing SOC {:.1} %, {:.1} min, {:.2} kWh, {:.1} km, up to {:.0} ft, \
                         margin over terrain + clearance {:.0} ft",
                        r.index,
                        100.0 * e.landing_soc,
                        e.flight_time_s / 60.0,
                        e.energy_kwh,
                        e.distance_m / 1000.0,
                        m_to_ft(e.max_alt_msl_m),
                        m_to_ft(e.min_clearance_margin_m)
                    ));
                    if ui.button(format!("Use route {}", r.index)).clicked()
                        && let Some(sc) = v.scenes.get(k)
                        && let Some(route) = &sc.route
                    {
                        let added = sc
                            .waypoints
                            .iter()
                            .filter(|w| !scene.waypoints.iter().any(|o| o.name == w.name))
                            .cloned()
                            .collect();
                        take = Some(UseRoute {
                            route: route.clone(),
                            waypoints: added,
                        });
                    }
                });
            }
        }
        (start, take)
    }
}

/// Run `work` on a worker thread; its result arrives on the returned channel and the UI is
/// woken to take it.
fn spawn_job<T: Send + 'static>(
    ctx: &egui::Context,
    work: impl FnOnce() -> Result<T, String> + Send + 'static,
) -> Receiver<Result<T, String>> {
    let (tx, rx) = channel();
    let ctx = ctx.clone();
    std::thread::spawn(move || {
        let _ = tx.send(work());
        ctx.request_repaint();
    });
    rx
}

/// Glide footprint on the map.
pub const GLIDE_COLOR: Color32 = Color32::from_rgb(80, 230, 120);
/// Powered footprint on the map.
pub const POWERED_COLOR: Color32 = Color32::from_rgb(255, 150, 40);

/// Colour of candidate `k` on the map and in the list.
pub fn candidate_color(k: usize) -> Color32 {
    const C: [Color32; 4] = [
        Color32::from_rgb(40, 220, 120),
        Color32::from_rgb(255, 170, 30),
        Color32::from_rgb(120, 160, 255),
        Color32::from_rgb(230, 230, 230),
    ];
    C[k % C.len()]
}
