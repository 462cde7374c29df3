//! The map: shaded relief, airports, route, waypoints and buildings in the scene's local
//! East-North frame; pan (drag), zoom (scroll), coordinates under the cursor; tools to add
//! waypoints and buildings; drag to move; right-click to delete or insert.

use crate::commands::Command;
use crate::map_labels::{LabelPlacer, text_with_halo};
use crate::markers::DiscAtlas;
use crate::plan::Plan;
use crate::state::Selection;
use crate::terrain_layer::{TerrainLayer, TerrainState};
use egui::{
    Color32, CursorIcon, Pos2, Rect, Sense, Shape, Stroke, StrokeKind, Ui, Vec2, WidgetInfo,
    WidgetType, pos2, vec2,
};
use voltwake_sim::frames::LocalFrame;
use voltwake_sim::scenario::{Building, Scene};

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Tool {
    Select,
    AddWaypoint,
    AddBuilding,
}

#[derive(Debug, Clone, PartialEq)]
enum MapDrag {
    Pan,
    Waypoint { name: String, gesture: u64 },
    Building { index: usize, de: f64, dn: f64 },
}

/// What the map asks the app to do.
#[derive(Debug, Clone, PartialEq)]
#[allow(clippy::large_enum_variant)] // one per frame at most; boxing buys nothing here
pub enum MapAction {
    Command(Command),
    Select(Selection),
    EndGesture,
}

/// What is under the cursor.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Hover {
    pub east_m: f64,
    pub north_m: f64,
    pub lat_deg: f64,
    pub lon_deg: f64,
    pub terrain_msl_m: Option<f64>,
}

/// View state of the map (persisted with the UI state, not in the document).
#[derive(Debug, Clone)]
pub struct MapView {
    pub center_e_m: f64,
    pub center_n_m: f64,
    /// Metres per screen point.
    pub m_per_pt: f64,
    pub tool: Tool,
    drag: Option<MapDrag>,
    gesture: u64,
    pub hover: Option<Hover>,
    /// Fit the view to the scene on the next frame.
    pub fit_pending: bool,
    /// Where a context menu was opened, in local metres.
    context_at: Option<(f64, f64)>,
    pub last_rect: Rect,
    /// Marker sprites (made on the first frame, again when the scale changes).
    discs: Option<DiscAtlas>,
}

impl Default for MapView {
    fn default() -> Self {
        Self {
            center_e_m: 0.0,
            center_n_m: 0.0,
            m_per_pt: 50.0,
            tool: Tool::Select,
            drag: None,
            gesture: 0,
            hover: None,
            fit_pending: true,
            context_at: None,
            last_rect: Rect::NOTHING,
            discs: None,
        }
    }
}

/// Inputs of one frame of the map.
pub struct MapInput<'a> {
    pub scene: &'a Scene,
    pub plan: &'a Plan,
    pub terrain: &'a TerrainLayer,
    pub selection: &'a Selection,
    /// Segments the simulator rejects (drawn red).
    pub bad_segments: &'a [usize],
    /// Flown paths of the last run (east, north); several when a run flies variants side by
    /// side.
    pub flown: &'a [Vec<[f64; 2]>],
    /// Where the aircraft was at the time picked in the results (an exceedance).
    pub cursor: &'a [[f64; 2]],
    /// The points and legs of an `[evtol]`, `[multirotor]` or `[hybrid]` mission.
    pub mission: &'a crate::mission_view::MissionOverlay,
    /// Candidate routes of the planner (east, north), departure first.
    pub candidates: &'a [Vec<[f64; 2]>],
    /// Reach footprints (closed outlines, east/north) and their colours.
    pub reach: &'a [(Vec<[f64; 2]>, Color32)],
}

const WAYPOINT_R: f32 = 6.0;
const ROUTE_COLOR: Color32 = Color32::from_rgb(255, 80, 200);
const SELECT_COLOR: Color32 = Color32::from_rgb(255, 220, 40);
const BAD_COLOR: Color32 = Color32::from_rgb(255, 40, 40);
/// Outline of a no-go area.
const NO_GO_COLOR: Color32 = Color32::from_rgb(230, 60, 30);

impl MapView {
    pub fn to_screen(&self, rect: Rect, e: f64, n: f64) -> Pos2 {
        let c = rect.center();
        pos2(
            c.x + ((e - self.center_e_m) / self.m_per_pt) as f32,
            c.y - ((n - self.center_n_m) / self.m_per_pt) as f32,
        )
    }

    pub fn to_en(&self, rect: Rect, p: Pos2) -> (f64, f64) {
        let c = rect.center();
        (
            self.center_e_m + (p.x - c.x) as f64 * self.m_per_pt,
            self.center_n_m - (p.y - c.y) as f64 * self.m_per_pt,
        )
    }

    /// Pan by a screen-space delta.
    pub fn pan_by(&mut self, delta: Vec2) {
        self.center_e_m -= delta.x as f64 * self.m_per_pt;
        self.center_n_m += delta.y as f64 * self.m_per_pt;
    }

    /// Zoom by `factor` (> 1 zooms in) keeping the point under `anchor` fixed.
    pub fn zoom_about(&mut self, rect: Rect, anchor: Pos2, factor: f64) {
        let before = self.to_en(rect, anchor);
        self.m_per_pt = (self.m_per_pt / factor).clamp(0.05, 20_000.0);
        let after = self.to_en(rect, anchor);
        self.center_e_m += before.0 - after.0;
        self.center_n_m += before.1 - after.1;
    }

    /// Fit the view around everything the scene places.
    pub fn fit(
        &mut self,
        rect: Rect,
        scene: &Scene,
        plan: &Plan,
        mission: &crate::mission_view::MissionOverlay,
    ) {
        let frame = frame_of(scene);
        // The route when there is one, else the mission (and its buildings), else everything
        // the scene places: what the user works on fills the view.
        let mut pts: Vec<(f64, f64)> = plan.points.iter().map(|p| (p.east_m, p.north_m)).collect();
        if pts.is_empty() {
            pts.extend(mission.points.iter().map(|p| (p.east_m, p.north_m)));
            pts.extend(mission.legs.iter().flatten().map(|p| (p[0], p[1])));
            if !pts.is_empty() {
                pts.extend(scene.buildings.iter().flat_map(building_corners));
            }
        }
        if pts.is_empty() {
            pts.extend(
                scene
                    .airports
                    .iter()
                    .map(|a| frame.en_from_latlon(a.lat_deg, a.lon_deg)),
            );
            pts.extend(
                scene
                    .waypoints
                    .iter()
                    .map(|w| frame.en_from_latlon(w.lat_deg, w.lon_deg)),
            );
            pts.extend(scene.buildings.iter().flat_map(building_corners));
        }
        if pts.is_empty() {
            pts.push((0.0, 0.0));
        }
        let (mut e0, mut e1, mut n0, mut n1) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
        for (e, n) in pts {
            e0 = e0.min(e);
            e1 = e1.max(e);
            n0 = n0.min(n);
            n1 = n1.max(n);
        }
        self.center_e_m = 0.5 * (e0 + e1);
        self.center_n_m = 0.5 * (n0 + n1);
        let w = (rect.width() as f64 - 80.0).max(50.0);
        let h = (rect.height() as f64 - 80.0).max(50.0);
        self.m_per_pt = ((e1 - e0) / w).max((n1 - n0) / h).max(0.5);
    }

    /// Draw the map and handle input. Returns what the app should do.
    pub fn ui(&mut self, ui: &mut Ui, input: &MapInput) -> Vec<MapAction> {
        let mut out = Vec::new();
        let rect = ui.available_rect_before_wrap();
        self.last_rect = rect;
        if self.fit_pending && rect.width() > 10.0 {
            self.fit(rect, input.scene, input.plan, input.mission);
            self.fit_pending = false;
        }
        let frame = frame_of(input.scene);
        let bg = ui.allocate_rect(rect, Sense::click_and_drag());
        bg.widget_info(|| WidgetInfo::labeled(WidgetType::Other, true, "Map"));
        let painter = ui.painter_at(rect);
        // No background fill: the window is cleared to the panels' colour, and on a software
        // renderer every pixel drawn twice costs frame time. The terrain goes straight on it.
        for (tex, r) in self.terrain_images(rect, input.terrain) {
            painter.image(
                tex,
                r,
                Rect::from_min_max(pos2(0.0, 0.0), pos2(1.0, 1.0)),
                Color32::WHITE,
            );
        }
        self.draw_grid(&painter, rect);
        // Labels do not overlap: the first placed wins (mission points, airports, then
        // waypoints; the selected or dragged waypoint's label is always shown).
        let mut labels = LabelPlacer::default();

        // Buildings (interactive, below the route).
        for (i, b) in input.scene.buildings.iter().enumerate() {
            let corners = building_corners(b).map(|(e, n)| self.to_screen(rect, e, n));
            let selected = *input.selection == Selection::Building(i);
            painter.add(Shape::convex_polygon(
                corners.to_vec(),
                if selected {
                    Color32::from_rgba_unmultiplied(255, 220, 40, 150)
                } else {
                    Color32::from_rgba_unmultiplied(200, 200, 210, 170)
                },
                Stroke::new(1.5, Color32::BLACK),
            ));
            let bb = Rect::from_points(&corners).expand(3.0);
            let hit = bb.intersect(rect);
            if hit.is_positive() {
                let r = ui.interact(hit, ui.id().with(("building", i)), Sense::click_and_drag());
                let label = format!("Map building {}", b.name);
                r.widget_info(|| WidgetInfo::labeled(WidgetType::Button, true, &label));
                self.object_interaction(&r, rect, &mut out, Selection::Building(i), || {
                    MapDrag::Building {
                        index: i,
                        de: 0.0,
                        dn: 0.0,
                    }
                });
                if r.drag_started() {
                    // Offset from where the button went down (a drag starts a few points later).
                    let origin = ui.input(|i| i.pointer.press_origin());
                    if let Some(p) = origin.or(r.interact_pointer_pos()) {
                        let (e, n) = self.to_en(rect, p);
                        if let Some(MapDrag::Building { de, dn, .. }) = &mut self.drag {
                            *de = b.east_m - e;
                            *dn = b.north_m - n;
                        }
                    }
                }
                if r.dragged()
                    && let (Some(MapDrag::Building { de, dn, .. }), Some(p)) =
                        (&self.drag, r.interact_pointer_pos())
                {
                    let (e, n) = self.to_en(rect, p);
                    let mut nb = b.clone();
                    nb.east_m = e + de;
                    nb.north_m = n + dn;
                    out.push(MapAction::Command(Command::SetBuilding {
                        index: i,
                        building: nb,
                        field: "position",
                    }));
                }
                r.context_menu(|ui| {
                    if ui.button("Delete building").clicked() {
                        out.push(MapAction::Command(Command::DeleteBuilding { index: i }));
                        ui.close();
                    }
                });
            }
        }

        // No-go areas (the planner keeps out of them): outline and name.
        for z in &input.scene.no_go {
            let pts: Vec<Pos2> = z
                .points
                .iter()
                .map(|[lat, lon]| {
                    let (e, n) = frame.en_from_latlon(*lat, *lon);
                    self.to_screen(rect, e, n)
                })
                .collect();
            if pts.len() < 3 {
                continue;
            }
            let bb = Rect::from_points(&pts);
            if !bb.intersects(rect.expand(50.0)) {
                continue;
            }
            painter.add(Shape::closed_line(
                pts.clone(),
                Stroke::new(2.0, NO_GO_COLOR),
            ));
            let band = match (z.floor_ft, z.ceiling_ft) {
                (None, None) => String::new(),
                (f, c) => format!(
                    " ({}–{} ft)",
                    f.map_or("SFC".into(), |v| format!("{v:.0}")),
                    c.map_or("UNL".into(), |v| format!("{v:.0}"))
                ),
            };
            painter.text(
                bb.center(),
                egui::Align2::CENTER_CENTER,
                format!("{}{band}", z.name),
                egui::FontId::proportional(12.0),
                NO_GO_COLOR,
            );
        }

        // Planned route, per segment.
        for (si, (a, b)) in input.plan.segment_points.iter().enumerate() {
            let en = input.plan.points[*a..=*b]
                .iter()
                .map(|p| (p.east_m, p.north_m));
            let color = if input.bad_segments.contains(&si) {
                BAD_COLOR
            } else if *input.selection == Selection::Segment(si) {
                SELECT_COLOR
            } else {
                ROUTE_COLOR
            };
            let width = if *input.selection == Selection::Segment(si) {
                4.0
            } else {
                2.5
            };
            for pts in self.polylines_in_view(rect, en) {
                painter.add(Shape::line(pts, Stroke::new(width, color)));
            }
        }
        self.draw_mission(&painter, rect, input.mission, &mut labels);
        for p in input.cursor {
            let c = self.to_screen(rect, p[0], p[1]);
            painter.circle_stroke(c, 9.0, Stroke::new(3.0, Color32::from_rgb(255, 90, 70)));
            painter.circle_filled(c, 3.0, Color32::from_rgb(255, 90, 70));
        }
        for (k, c) in input.candidates.iter().enumerate() {
            let color = crate::plan_panel::candidate_color(k);
            for pts in self.polylines_in_view(rect, c.iter().map(|p| (p[0], p[1]))) {
                painter.add(Shape::dashed_line(&pts, Stroke::new(2.5, color), 10.0, 6.0));
            }
        }
        for (outline, color) in input.reach {
            let mut closed = outline.clone();
            closed.extend(outline.first().copied());
            for pts in self.polylines_in_view(rect, closed.iter().map(|p| (p[0], p[1]))) {
                painter.add(Shape::line(pts, Stroke::new(2.0, *color)));
            }
        }
        for flown in input.flown {
            let en = flown.iter().map(|p| (p[0], p[1]));
            for pts in self.polylines_in_view(rect, en) {
                painter.add(Shape::line(
                    pts,
                    Stroke::new(2.0, Color32::from_rgb(60, 200, 255)),
                ));
            }
        }

        // Airports.
        for a in &input.scene.airports {
            let (e, n) = frame.en_from_latlon(a.lat_deg, a.lon_deg);
            let p = self.to_screen(rect, e, n);
            if !rect.expand(50.0).contains(p) {
                continue;
            }
            let s = 8.0;
            painter.add(Shape::convex_polygon(
                vec![
                    p + vec2(0.0, -s),
                    p + vec2(s * 0.87, s * 0.5),
                    p + vec2(-s * 0.87, s * 0.5),
                ],
                Color32::from_rgb(80, 160, 255),
                Stroke::new(1.5, Color32::WHITE),
            ));
            labels.place(
                &painter,
                p + vec2(10.0, -10.0),
                &a.ident,
                Color32::WHITE,
                false,
            );
            let r = ui.interact(
                Rect::from_center_size(p, Vec2::splat(2.0 * s)).intersect(rect),
                ui.id().with(("airport", &a.ident)),
                Sense::click(),
            );
            let label = format!("Map airport {}", a.ident);
            r.widget_info(|| WidgetInfo::labeled(WidgetType::Button, true, &label));
            if r.clicked() {
                out.push(MapAction::Select(Selection::Airport(a.ident.clone())));
            }
            let _ = r.on_hover_text(format!("{} {} ({:.0} ft)", a.ident, a.name, a.elevation_ft));
        }

        // Waypoints (on top): all markers in one mesh, in a slot below their labels.
        let atlas = DiscAtlas::ensure(&mut self.discs, ui.ctx()).clone();
        let mut markers = atlas.mesh();
        let marker_slot = painter.add(Shape::Noop);
        for w in &input.scene.waypoints {
            let (e, n) = frame.en_from_latlon(w.lat_deg, w.lon_deg);
            let p = self.to_screen(rect, e, n);
            let selected = *input.selection == Selection::Waypoint(w.name.clone());
            let dragging =
                matches!(&self.drag, Some(MapDrag::Waypoint { name, .. }) if *name == w.name);
            if !rect.expand(50.0).contains(p) && !dragging {
                continue;
            }
            atlas.add_marker(
                &mut markers,
                p,
                if selected {
                    SELECT_COLOR
                } else {
                    Color32::from_rgb(250, 250, 250)
                },
                ROUTE_COLOR,
            );
            labels.place(
                &painter,
                p + vec2(9.0, -9.0),
                &w.name,
                Color32::WHITE,
                selected || dragging,
            );
            let hit =
                Rect::from_center_size(p, Vec2::splat(2.0 * WAYPOINT_R + 6.0)).intersect(rect);
            if !hit.is_positive() {
                continue;
            }
            let r = ui.interact(hit, ui.id().with(("wp", &w.name)), Sense::click_and_drag());
            let label = format!("Map waypoint {}", w.name);
            r.widget_info(|| WidgetInfo::labeled(WidgetType::Button, true, &label));
            let name = w.name.clone();
            let gesture = self.gesture + 1;
            self.object_interaction(
                &r,
                rect,
                &mut out,
                Selection::Waypoint(name.clone()),
                || MapDrag::Waypoint {
                    name: name.clone(),
                    gesture,
                },
            );
            if r.drag_started() {
                self.gesture += 1;
            }
            if r.dragged()
                && let (Some(MapDrag::Waypoint { name, gesture }), Some(p)) =
                    (&self.drag, r.interact_pointer_pos())
            {
                let (e, n) = self.to_en(rect, p);
                let (lat, lon) = frame.latlon_from_en(e, n);
                out.push(MapAction::Command(Command::MoveWaypoint {
                    name: name.clone(),
                    lat_deg: lat,
                    lon_deg: lon,
                    gesture: *gesture,
                }));
            }
            r.on_hover_cursor(CursorIcon::Grab).context_menu(|ui| {
                if ui.button("Delete waypoint").clicked() {
                    out.push(MapAction::Command(Command::DeleteWaypoint {
                        name: w.name.clone(),
                    }));
                    ui.close();
                }
            });
        }

        painter.set(marker_slot, Shape::mesh(markers));

        // Background: pan, zoom, tools, selecting legs, context menu.
        if let Some(p) = bg
            .hover_pos()
            .or(ui.ctx().pointer_hover_pos().filter(|p| rect.contains(*p)))
        {
            let (e, n) = self.to_en(rect, p);
            let (lat, lon) = frame.latlon_from_en(e, n);
            self.hover = Some(Hover {
                east_m: e,
                north_m: n,
                lat_deg: lat,
                lon_deg: lon,
                terrain_msl_m: input.terrain.height_msl_m(lat, lon),
            });
        } else {
            self.hover = None;
        }
        if bg.hovered() {
            let (scroll, zoom) = ui.input(|i| (i.smooth_scroll_delta.y, i.zoom_delta()));
            let factor = (scroll as f64 * 0.0025).exp() * zoom as f64;
            if (factor - 1.0).abs() > 1e-6
                && let Some(p) = bg.hover_pos()
            {
                self.zoom_about(rect, p, factor);
            }
        }
        if bg.drag_started() {
            self.drag = Some(MapDrag::Pan);
        }
        if bg.dragged() && self.drag == Some(MapDrag::Pan) {
            self.pan_by(bg.drag_delta());
        }
        if bg.drag_stopped() {
            self.drag = None;
        }
        if bg.clicked()
            && let Some(p) = bg.interact_pointer_pos()
        {
            let (e, n) = self.to_en(rect, p);
            match self.tool {
                Tool::AddWaypoint => {
                    let (lat, lon) = frame.latlon_from_en(e, n);
                    out.push(MapAction::Command(Command::AddWaypoint {
                        lat_deg: lat,
                        lon_deg: lon,
                    }));
                }
                Tool::AddBuilding => {
                    out.push(MapAction::Command(Command::AddBuilding(new_building(
                        input.scene,
                        e,
                        n,
                    ))));
                }
                Tool::Select => {
                    let sel = self
                        .segment_at(rect, input.plan, p)
                        .map(Selection::Segment)
                        .unwrap_or(Selection::None);
                    out.push(MapAction::Select(sel));
                }
            }
        }
        if bg.secondary_clicked() {
            self.context_at = bg.interact_pointer_pos().map(|p| self.to_en(rect, p));
        }
        let context_seg = self
            .context_at
            .and_then(|(e, n)| self.segment_at(rect, input.plan, self.to_screen(rect, e, n)));
        bg.context_menu(|ui| {
            let Some((e, n)) = self.context_at else {
                ui.close();
                return;
            };
            if let Some(si) = context_seg
                && ui
                    .button(format!("Insert waypoint in segment {}", si + 1))
                    .clicked()
            {
                let (lat, lon) = frame.latlon_from_en(e, n);
                out.push(MapAction::Command(Command::InsertWaypoint {
                    before_segment: si,
                    lat_deg: lat,
                    lon_deg: lon,
                }));
                ui.close();
            }
            if ui.button("Add waypoint here").clicked() {
                let (lat, lon) = frame.latlon_from_en(e, n);
                out.push(MapAction::Command(Command::AddWaypoint {
                    lat_deg: lat,
                    lon_deg: lon,
                }));
                ui.close();
            }
            if ui.button("Add building here").clicked() {
                out.push(MapAction::Command(Command::AddBuilding(new_building(
                    input.scene,
                    e,
                    n,
                ))));
                ui.close();
            }
        });

        self.draw_scale_bar(&painter, rect);
        self.draw_readout(&painter, rect);
        if let TerrainState::Loading(_) = input.terrain.state {
            text_with_halo(
                &painter,
                rect.left_top() + vec2(10.0, 10.0),
                "Loading terrain…",
                Color32::LIGHT_GRAY,
            );
        }
        out
    }

    /// Screen polylines of a path (east, north) in metres: only the parts near the view, with
    /// points closer than a point to the last one kept dropped (long flown paths, long routes).
    pub fn polylines_in_view(
        &self,
        rect: Rect,
        en: impl Iterator<Item = (f64, f64)>,
    ) -> Vec<Vec<Pos2>> {
        let view = rect.expand(20.0);
        let mut out: Vec<Vec<Pos2>> = Vec::new();
        let mut cur: Vec<Pos2> = Vec::new();
        let mut prev: Option<Pos2> = None;
        for (e, n) in en {
            let p = self.to_screen(rect, e, n);
            if let Some(q) = prev {
                let visible = Rect::from_two_pos(q, p).intersects(view);
                if visible {
                    if cur.is_empty() {
                        cur.push(q);
                    }
                    let last = *cur.last().unwrap_or(&q);
                    if (p - last).length_sq() >= 1.0 {
                        cur.push(p);
                    }
                } else if cur.len() >= 2 {
                    out.push(std::mem::take(&mut cur));
                } else {
                    cur.clear();
                }
            }
            prev = Some(p);
        }
        if cur.len() >= 2 {
            out.push(cur);
        }
        out
    }

    /// The legs and points of a non-route mission.
    fn draw_mission(
        &self,
        painter: &egui::Painter,
        rect: Rect,
        m: &crate::mission_view::MissionOverlay,
        labels: &mut LabelPlacer,
    ) {
        use crate::mission_view::MISSION_COLOR;
        for leg in &m.legs {
            for pts in self.polylines_in_view(rect, leg.iter().map(|p| (p[0], p[1]))) {
                painter.add(Shape::dashed_line(
                    &pts,
                    Stroke::new(2.5, MISSION_COLOR),
                    10.0,
                    6.0,
                ));
            }
        }
        for p in &m.points {
            let c = self.to_screen(rect, p.east_m, p.north_m);
            if !rect.expand(50.0).contains(c) {
                continue;
            }
            let s = 6.0;
            painter.add(Shape::convex_polygon(
                vec![
                    c + vec2(0.0, -s),
                    c + vec2(s, 0.0),
                    c + vec2(0.0, s),
                    c + vec2(-s, 0.0),
                ],
                MISSION_COLOR,
                Stroke::new(1.5, Color32::BLACK),
            ));
            labels.place(painter, c + vec2(9.0, 14.0), &p.label, MISSION_COLOR, false);
        }
    }

    /// Shared click/drag handling of a map object.
    fn object_interaction(
        &mut self,
        r: &egui::Response,
        _rect: Rect,
        out: &mut Vec<MapAction>,
        sel: Selection,
        drag: impl FnOnce() -> MapDrag,
    ) {
        if r.clicked() || r.drag_started() {
            out.push(MapAction::Select(sel));
        }
        if r.drag_started() && self.tool == Tool::Select {
            self.drag = Some(drag());
        }
        if r.drag_stopped() {
            self.drag = None;
            out.push(MapAction::EndGesture);
        }
    }

    /// The segment whose drawn path passes within a few points of `p`.
    fn segment_at(&self, rect: Rect, plan: &Plan, p: Pos2) -> Option<usize> {
        let mut best: Option<(usize, f32)> = None;
        for (si, (a, b)) in plan.segment_points.iter().enumerate() {
            for w in plan.points[*a..=*b].windows(2) {
                let p0 = self.to_screen(rect, w[0].east_m, w[0].north_m);
                let p1 = self.to_screen(rect, w[1].east_m, w[1].north_m);
                let d = dist_to_segment(p, p0, p1);
                if d < 6.0 && best.is_none_or(|(_, bd)| d < bd) {
                    best = Some((si, d));
                }
            }
        }
        best.map(|(i, _)| i)
    }

    /// The terrain textures and where they lie on the screen (those that meet the map).
    fn terrain_images(&self, rect: Rect, t: &TerrainLayer) -> Vec<(egui::TextureId, Rect)> {
        let TerrainState::Ready { textures, .. } = &t.state else {
            return Vec::new();
        };
        textures
            .iter()
            .map(|(tex, g)| {
                let a = self.to_screen(rect, g.east_min_m, g.north_max_m);
                let b = self.to_screen(rect, g.east_max_m, g.north_min_m);
                (tex.id(), Rect::from_two_pos(a, b))
            })
            .filter(|(_, r)| r.intersects(rect))
            .collect()
    }

    /// Grid lines every "round" distance (1, 2, 5 × 10^k m) so ~100 points apart.
    fn draw_grid(&self, painter: &egui::Painter, rect: Rect) {
        let step = nice_step(self.m_per_pt * 100.0);
        let (e0, n1) = self.to_en(rect, rect.left_top());
        let (e1, n0) = self.to_en(rect, rect.right_bottom());
        let stroke = Stroke::new(0.5, Color32::from_rgba_unmultiplied(255, 255, 255, 28));
        let mut e = (e0 / step).floor() * step;
        while e <= e1 {
            let x = self.to_screen(rect, e, 0.0).x;
            painter.line_segment([pos2(x, rect.top()), pos2(x, rect.bottom())], stroke);
            e += step;
        }
        let mut n = (n0 / step).floor() * step;
        while n <= n1 {
            let y = self.to_screen(rect, 0.0, n).y;
            painter.line_segment([pos2(rect.left(), y), pos2(rect.right(), y)], stroke);
            n += step;
        }
    }

    fn draw_scale_bar(&self, painter: &egui::Painter, rect: Rect) {
        let len_m = nice_step(self.m_per_pt * 120.0);
        let len_px = (len_m / self.m_per_pt) as f32;
        let a = rect.right_bottom() + vec2(-20.0 - len_px, -40.0);
        let b = a + vec2(len_px, 0.0);
        painter.line_segment([a, b], Stroke::new(3.0, Color32::WHITE));
        let label = if len_m >= 1000.0 {
            format!("{} km", len_m / 1000.0)
        } else {
            format!("{len_m} m")
        };
        text_with_halo(painter, a + vec2(0.0, -16.0), &label, Color32::WHITE);
    }

    fn draw_readout(&self, painter: &egui::Painter, rect: Rect) {
        if let Some(h) = self.hover {
            let t = format_hover(&h);
            let pos = rect.left_bottom() + vec2(10.0, -24.0);
            let galley = painter.layout_no_wrap(t, egui::FontId::monospace(12.0), Color32::WHITE);
            let bg = Rect::from_min_size(pos - vec2(4.0, 2.0), galley.size() + vec2(8.0, 4.0));
            painter.rect_filled(bg, 3.0, Color32::from_black_alpha(170));
            painter.rect_stroke(bg, 3.0, Stroke::NONE, StrokeKind::Inside);
            painter.galley(pos, galley, Color32::WHITE);
        }
    }
}

/// The cursor readout: latitude/longitude, local metres, terrain height.
pub fn format_hover(h: &Hover) -> String {
    let ns = if h.lat_deg >= 0.0 { 'N' } else { 'S' };
    let ew = if h.lon_deg >= 0.0 { 'E' } else { 'W' };
    let terrain = h
        .terrain_msl_m
        .map(|t| format!("terrain {t:.0} m MSL"))
        .unwrap_or_else(|| "no terrain data".into());
    format!(
        "{:.5}° {ns} {:.5}° {ew}   E {:.0} m  N {:.0} m   {terrain}",
        h.lat_deg.abs(),
        h.lon_deg.abs(),
        h.east_m,
        h.north_m
    )
}

pub fn frame_of(scene: &Scene) -> LocalFrame {
    LocalFrame::new(scene.origin.lat_deg, scene.origin.lon_deg)
}

/// A new building placed at (e, n), named uniquely. Sizes: a 30 × 20 m, 15 m tall block (a
/// typical low-rise roof vertiport footprint; edit to taste).
pub fn new_building(scene: &Scene, e: f64, n: f64) -> Building {
    let name = (1..)
        .map(|i| format!("B{i}"))
        .find(|n| !scene.buildings.iter().any(|b| &b.name == n))
        .expect("unbounded");
    Building {
        name,
        east_m: e,
        north_m: n,
        base_alt_msl_m: None,
        length_m: 30.0,
        width_m: 20.0,
        height_m: 15.0,
        heading_deg: 0.0,
        airwake: None,
    }
}

/// Footprint corners (east, north) of a building.
pub fn building_corners(b: &Building) -> [(f64, f64); 4] {
    let h = b.heading_deg.to_radians();
    // Long axis along the heading (clockwise from north), short axis across.
    let (ax, ay) = (h.sin(), h.cos());
    let (cx, cy) = (ay, -ax);
    let (l, w) = (0.5 * b.length_m, 0.5 * b.width_m);
    [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)].map(|(sl, sw)| {
        (
            b.east_m + sl * l * ax + sw * w * cx,
            b.north_m + sl * l * ay + sw * w * cy,
        )
    })
}

/// The smallest 1, 2 or 5 × 10^k at least `target` (grid and scale-bar steps).
pub fn nice_step(target: f64) -> f64 {
    let k = 10f64.powf(target.max(1e-3).log10().floor());
    for m in [1.0, 2.0, 5.0, 10.0] {
        if m * k >= target {
            return m * k;
        }
    }
    10.0 * k
}

fn dist_to_segment(p: Pos2, a: Pos2, b: Pos2) -> f32 {
    let ab = b - a;
    let t = if ab.length_sq() > 0.0 {
        ((p - a).dot(ab) / ab.length_sq()).clamp(0.0, 1.0)
    } else {
        0.0
    };
    (a + t * ab - p).length()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn screen_and_local_metres_round_trip() {
        let v = MapView {
            center_e_m: 1000.0,
            center_n_m: -500.0,
            m_per_pt: 12.5,
            ..Default::default()
        };
        let rect = Rect::from_min_size(pos2(10.0, 20.0), vec2(800.0, 600.0));
        let p = v.to_screen(rect, 2250.0, -1750.0);
        assert_eq!(p, pos2(410.0 + 100.0, 320.0 + 100.0));
        let (e, n) = v.to_en(rect, p);
        assert!((e - 2250.0).abs() < 1e-3 && (n + 1750.0).abs() < 1e-3);
    }

    #[test]
    fn building_footprint_follows_heading() {
        let mut b = new_building(&crate::default_scene::empty_scene(), 0.0, 0.0);
        b.heading_deg = 90.0; // long axis east-west
        let c = building_corners(&b);
        let max_e = c.iter().map(|p| p.0).fold(f64::MIN, f64::max);
        let max_n = c.iter().map(|p| p.1).fold(f64::MIN, f64::max);
        assert!((max_e - 15.0).abs() < 1e-9 && (max_n - 10.0).abs() < 1e-9);
    }
}
