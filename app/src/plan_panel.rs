//! Route planning from the editor (the *Plan* tab): pick two airports of the scene and an
//! objective, press *Plan*; the simulator's planner (`voltwake_sim::planner::plan`, the same call
//! as `voltwake plan-route`) runs on a worker thread on the document as it is (unsaved edits
//! included), and its candidate routes are drawn on the map with their estimated landing charge,
//! time and clearance. *Use route N* replaces the document's route and adds its waypoints (one
//! undo step); *Run* then flies it with the full simulation.

use egui::{Color32, RichText, Ui};
use std::sync::mpsc::{Receiver, TryRecvError, channel};
use voltwake_sim::planner::{Objective, PlanInputs, PlanOptions, PlanResult, plan};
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
        }
    }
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
        let (tx, rx) = channel();
        let ctx = ctx.clone();
        std::thread::spawn(move || {
            let out = (|| -> Result<PlanView, String> {
                let inputs =
                    PlanInputs::from_scene(&loaded, None, &from, &to).map_err(|e| e.to_string())?;
                let climb = inputs.env.climb;
                let opts = PlanOptions {
                    objective,
                    climb,
                    ..PlanOptions::default()
                };
                let result = plan(&inputs, &opts).map_err(|e| e.to_string())?;
                let start = inputs
                    .env
                    .frame
                    .en_from_latlon(inputs.from.lat_deg, inputs.from.lon_deg);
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
            })();
            let _ = tx.send(out);
            ctx.request_repaint();
        });
        self.job = Some(rx);
    }

    pub fn poll(&mut self) {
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
