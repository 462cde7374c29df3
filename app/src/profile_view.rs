//! Vertical profile: planned altitude along the route over the terrain beneath it, with the
//! stretches where the clearance falls below the minimum marked, and how much of the route the
//! terrain data could check.

use crate::plan::Plan;
use crate::terrain_layer::TerrainLayer;
use egui::{Color32, RichText, Ui};
use egui_plot::{Legend, Line, Plot, PlotPoints, Span};
use voltwake_sim::frames::LocalFrame;
use voltwake_sim::terrain::Resolution;
use voltwake_sim::units::m_to_ft;

/// A terrain resolution as the editor shows it: the default egui fonts have no double prime
/// (U+2033), so arc-seconds are written with the ASCII `"` (1", 30").
fn ui_label(r: &Resolution) -> String {
    r.label().replace('\u{2033}', "\"")
}

/// Default minimum clearance, ft: 14 CFR 91.119(c), 500 ft above the surface outside congested
/// areas (1000 ft over congested areas, 91.119(b), can be set in the panel).
pub const DEFAULT_MIN_CLEARANCE_FT: f64 = 500.0;

/// A stretch of the route below the minimum clearance.
#[derive(Debug, Clone, PartialEq)]
pub struct ClearanceWarning {
    pub from_m: f64,
    pub to_m: f64,
    pub min_clearance_m: f64,
    pub segment: usize,
    /// Resolution of the terrain under the lowest clearance (e.g. `30″`), if known.
    pub resolution: Option<Resolution>,
}

/// Spacing of the clearance check along the route, m: the posting of the 1-arc-second
/// elevation models (≈ 30 m), so no ridge between two samples goes unseen.
pub const CHECK_STEP_M: f64 = 30.0;
/// Samples drawn along the route (≈ 5 pixels apart across the panel; each keeps its
/// stretch's lowest clearance, so peaks survive).
pub const DISPLAY_POINTS: usize = 300;
/// Within this distance of an airport a clearance below the minimum (but above the ground) is
/// take-off or landing, which the minimum does not apply to (14 CFR 91.119: "except when
/// necessary for takeoff or landing"), m: 2 NM, where a 3° approach is ≈ 640 ft up and a
/// 700 ft/min climb at 75 kt has passed 500 ft.
pub const TERMINAL_RADIUS_M: f64 = 3_704.0;
/// Clearance warnings listed in the panel's row; the rest are in a menu.
pub const INLINE_WARNINGS: usize = 3;
/// Most samples one check takes (the spacing grows beyond 3,000 km of route).
pub const MAX_CHECK_SAMPLES: usize = 100_000;

#[derive(Debug, Clone, Default, PartialEq)]
pub struct Profile {
    /// What is drawn: at most `display_points` samples, each the lowest-clearance sample of
    /// its stretch of the check (so the drawn terrain keeps its peaks).
    pub dist_m: Vec<f64>,
    pub planned_msl_m: Vec<f64>,
    pub terrain_msl_m: Vec<Option<f64>>,
    /// Segment index of each drawn sample.
    pub segment: Vec<usize>,
    /// Stretches below the minimum, from the full-resolution check, one per segment at most
    /// per stretch (a stretch that runs on into the next segment is reported for each).
    pub warnings: Vec<ClearanceWarning>,
    /// Fraction of the check's samples with terrain data (0–1).
    pub checked_fraction: f64,
    /// That fraction split by the resolution of the source answering at each sample, finest
    /// first (samples whose resolution is unknown are left out).
    pub checked_by_resolution: Vec<(Resolution, f64)>,
    /// Spacing of the check, m.
    pub check_step_m: f64,
}

/// Check the plan's clearance every `CHECK_STEP_M` against `min_clearance_m` (not within
/// `TERMINAL_RADIUS_M` of the `airports`, east/north m, unless below the ground) and keep at
/// most `display_points` samples for drawing. `resolution` says which source resolution
/// answers at a latitude/longitude (for the coverage split and the warnings).
#[allow(clippy::too_many_arguments)]
pub fn compute_profile(
    plan: &Plan,
    frame: &LocalFrame,
    height: &dyn Fn(f64, f64) -> Option<f64>,
    resolution: &dyn Fn(f64, f64) -> Option<Resolution>,
    min_clearance_m: f64,
    airports: &[(f64, f64)],
    display_points: usize,
) -> Profile {
    let mut p = Profile::default();
    let total = plan.total_dist_m();
    if plan.points.len() < 2 || total <= 0.0 {
        return p;
    }
    let step = CHECK_STEP_M.max(total / MAX_CHECK_SAMPLES as f64);
    p.check_step_m = step;
    let mut seg_of_point = vec![0usize; plan.points.len()];
    for (si, (a, b)) in plan.segment_points.iter().enumerate() {
        for s in seg_of_point.iter_mut().take(*b + 1).skip(*a + 1) {
            *s = si;
        }
    }
    // The check, at full resolution.
    let n = (total / step).ceil() as usize + 1;
    let per_bin = n.div_ceil(display_points.max(2));
    let mut bin: Option<(f64, f64, Option<f64>, usize, f64)> = None;
    let mut with_terrain = 0usize;
    let mut by_res: Vec<(Resolution, usize)> = Vec::new();
    let mut open: Option<ClearanceWarning> = None;
    let mut k = 1;
    for i in 0..n {
        let d = (i as f64 * step).min(total);
        while k < plan.points.len() - 1 && plan.points[k].dist_m < d {
            k += 1;
        }
        let (a, b) = (plan.points[k - 1], plan.points[k]);
        let span = b.dist_m - a.dist_m;
        let t = if span > 0.0 {
            ((d - a.dist_m) / span).clamp(0.0, 1.0)
        } else {
            1.0
        };
        let e = a.east_m + t * (b.east_m - a.east_m);
        let north = a.north_m + t * (b.north_m - a.north_m);
        let alt = a.alt_msl_m + t * (b.alt_msl_m - a.alt_msl_m);
        let (lat, lon) = frame.latlon_from_en(e, north);
        let terrain = height(lat, lon);
        let seg = seg_of_point[k];
        with_terrain += usize::from(terrain.is_some());
        let res = terrain.and_then(|_| resolution(lat, lon));
        if let Some(r) = res {
            match by_res.iter_mut().find(|(q, _)| q.label() == r.label()) {
                Some((_, c)) => *c += 1,
                None => by_res.push((r, 1)),
            }
        }
        let clear = terrain.map(|h| alt - h);
        let terminal = || {
            airports
                .iter()
                .any(|(ae, an)| (e - ae).hypot(north - an) <= TERMINAL_RADIUS_M)
        };
        let low = clear.filter(|c| *c < min_clearance_m && (*c < 0.0 || !terminal()));

        // Warnings: a stretch below the minimum, closed where it ends or the segment changes.
        if let Some(w) = &open
            && (w.segment != seg || low.is_none())
        {
            p.warnings.push(open.take().expect("open"));
        }
        if let Some(c) = low {
            match &mut open {
                Some(w) => {
                    w.to_m = d;
                    if c < w.min_clearance_m {
                        w.min_clearance_m = c;
                        w.resolution = res;
                    }
                }
                None => {
                    open = Some(ClearanceWarning {
                        from_m: d,
                        to_m: d,
                        min_clearance_m: c,
                        segment: seg,
                        resolution: res,
                    })
                }
            }
        }

        // Display: the lowest clearance (or the first sample, without terrain) of each bin.
        let worse = match (&bin, clear) {
            (None, _) => true,
            (Some((.., c)), Some(cl)) => cl < *c,
            _ => false,
        };
        if worse {
            bin = Some((d, alt, terrain, seg, clear.unwrap_or(f64::INFINITY)));
        }
        if (i + 1) % per_bin == 0 || i + 1 == n {
            let (bd, ba, bt, bs, _) = bin.take().expect("set above");
            p.dist_m.push(bd);
            p.planned_msl_m.push(ba);
            p.terrain_msl_m.push(bt);
            p.segment.push(bs);
        }
    }
    if let Some(w) = open {
        p.warnings.push(w);
    }
    p.checked_fraction = with_terrain as f64 / n as f64;
    by_res.sort_by(|a, b| a.0.cell_m.total_cmp(&b.0.cell_m));
    p.checked_by_resolution = by_res
        .into_iter()
        .map(|(r, c)| (r, c as f64 / n as f64))
        .collect();
    p
}

/// The stretches of `warnings` (in route order) with those less than `gap_m` apart joined:
/// what the plot shades (one band where a low stretch runs over several segments).
pub fn merged_stretches(warnings: &[ClearanceWarning], gap_m: f64) -> Vec<(f64, f64)> {
    let mut out: Vec<(f64, f64)> = Vec::new();
    for w in warnings {
        match out.last_mut() {
            Some(last) if w.from_m - last.1 <= gap_m => last.1 = last.1.max(w.to_m),
            _ => out.push((w.from_m, w.to_m)),
        }
    }
    out
}

/// The points of a polyline where its direction changes (the first and last always): a
/// straight stretch drawn as one segment instead of hundreds.
pub fn corners(pts: &[[f64; 2]]) -> Vec<[f64; 2]> {
    let mut out: Vec<[f64; 2]> = Vec::new();
    for (i, p) in pts.iter().enumerate() {
        if i + 1 < pts.len()
            && let Some(a) = out.last()
        {
            let b = pts[i + 1];
            // Collinear when the cross product is negligible against the segments' lengths.
            let (ux, uy) = (p[0] - a[0], p[1] - a[1]);
            let (vx, vy) = (b[0] - p[0], b[1] - p[1]);
            let cross = ux * vy - uy * vx;
            let scale = (ux.hypot(uy) * vx.hypot(vy)).max(f64::MIN_POSITIVE);
            if cross.abs() <= 1e-9 * scale && ux * vx + uy * vy >= 0.0 {
                continue;
            }
        }
        out.push(*p);
    }
    out
}

/// Profile panel state.
#[derive(Debug, Clone)]
pub struct ProfileView {
    pub min_clearance_ft: f64,
    cache_key: Option<(u64, bool, u64)>,
    pub profile: Profile,
}

impl Default for ProfileView {
    fn default() -> Self {
        Self {
            min_clearance_ft: DEFAULT_MIN_CLEARANCE_FT,
            cache_key: None,
            profile: Profile::default(),
        }
    }
}

impl ProfileView {
    /// Recompute when the document, the terrain or the minimum changed.
    pub fn update(
        &mut self,
        version: u64,
        plan: &Plan,
        frame: &LocalFrame,
        terrain: &TerrainLayer,
        airports: &[(f64, f64)],
    ) {
        let key = (
            version,
            terrain.heights().is_some(),
            self.min_clearance_ft.to_bits(),
        );
        if self.cache_key == Some(key) {
            return;
        }
        self.cache_key = Some(key);
        let h = |lat: f64, lon: f64| terrain.height_msl_m(lat, lon);
        let res = |lat: f64, lon: f64| terrain.resolution_at(lat, lon);
        self.profile = compute_profile(
            plan,
            frame,
            &h,
            &res,
            voltwake_sim::units::ft_to_m(self.min_clearance_ft),
            airports,
            DISPLAY_POINTS,
        );
    }

    /// Returns the segment the user clicked a warning of.
    pub fn ui(&mut self, ui: &mut Ui, flown: Option<&[[f64; 2]]>) -> Option<usize> {
        let mut clicked = None;
        let p = &self.profile;
        ui.horizontal(|ui| {
            ui.label("Minimum clearance");
            ui.add(
                egui::DragValue::new(&mut self.min_clearance_ft)
                    .range(0.0..=5000.0)
                    .speed(10.0)
                    .suffix(" ft"),
            );
            if p.dist_m.is_empty() {
                ui.label("No route to profile.");
            } else {
                let pct = p.checked_fraction * 100.0;
                let mut txt = format!(
                    "Terrain checked every {:.0} m along {pct:.0} % of the route",
                    p.check_step_m
                );
                if !p.checked_by_resolution.is_empty() {
                    let parts: Vec<String> = p
                        .checked_by_resolution
                        .iter()
                        .map(|(r, f)| format!("{} {:.0} %", ui_label(r), 100.0 * f))
                        .collect();
                    txt += &format!(" ({})", parts.join(", "));
                }
                if p.checked_by_resolution.iter().any(|(r, _)| r.is_coarse()) {
                    txt += "; a 30\" grid reads ridges low";
                }
                if pct < 99.95 {
                    ui.label(
                        RichText::new(txt + " (no terrain data for the rest)")
                            .color(Color32::from_rgb(230, 170, 40)),
                    );
                } else {
                    ui.label(txt);
                }
            }
            // A few warnings inline, the rest behind a menu (a long survey route can have
            // hundreds; the row must not push the plot out of the panel).
            let warning_link = |ui: &mut Ui, w: &ClearanceWarning| {
                let t = format!(
                    "⚠ segment {}: {:.0} ft clearance at {:.1}–{:.1} km{}",
                    w.segment + 1,
                    m_to_ft(w.min_clearance_m),
                    w.from_m / 1000.0,
                    w.to_m / 1000.0,
                    match w.resolution {
                        Some(r) if r.is_coarse() =>
                            format!(" ({} terrain: reads ridges low, may be less)", ui_label(&r)),
                        Some(r) => format!(" ({} terrain)", ui_label(&r)),
                        None => String::new(),
                    }
                );
                ui.link(RichText::new(t).color(Color32::from_rgb(255, 90, 70)))
                    .clicked()
                    .then_some(w.segment)
            };
            for w in p.warnings.iter().take(INLINE_WARNINGS) {
                clicked = clicked.or(warning_link(ui, w));
            }
            if p.warnings.len() > INLINE_WARNINGS {
                let more = p.warnings.len() - INLINE_WARNINGS;
                ui.menu_button(format!("{more} more ⏷"), |ui| {
                    egui::ScrollArea::vertical()
                        .max_height(300.0)
                        .show(ui, |ui| {
                            for w in &p.warnings[INLINE_WARNINGS..] {
                                if let Some(s) = warning_link(ui, w) {
                                    clicked = Some(s);
                                    ui.close();
                                }
                            }
                        });
                });
            }
        });
        // The planned altitude is piecewise linear: only its corners are drawn.
        let planned: PlotPoints = corners(
            &p.dist_m
                .iter()
                .zip(&p.planned_msl_m)
                .map(|(d, a)| [d / 1000.0, m_to_ft(*a)])
                .collect::<Vec<_>>(),
        )
        .into();
        let mut terrain_chunks: Vec<Vec<[f64; 2]>> = vec![Vec::new()];
        for (d, h) in p.dist_m.iter().zip(&p.terrain_msl_m) {
            match h {
                Some(h) => terrain_chunks
                    .last_mut()
                    .expect("one")
                    .push([d / 1000.0, m_to_ft(*h)]),
                None => {
                    if !terrain_chunks.last().expect("one").is_empty() {
                        terrain_chunks.push(Vec::new());
                    }
                }
            }
        }
        let warnings = merged_stretches(&p.warnings, 1.5 * p.check_step_m);
        let _ = flown;
        // No plot background of its own (the panel's shows through): one layer of pixels less.
        Plot::new("profile-plot")
            .show_background(false)
            .y_axis_min_width(36.0)
            // 1-2-5 steps: egui_plot's default (powers of ten) leaves only "0" labelled when
            // 0–10,000 ft spans a 160-point plot.
            .y_grid_spacer(egui_plot::uniform_grid_spacer(|input| {
                let small = crate::map_view::nice_step(input.base_step_size);
                let medium = crate::map_view::nice_step(small * 2.0001);
                [small, medium, crate::map_view::nice_step(medium * 2.0001)]
            }))
            .legend(Legend::default())
            .x_axis_label("distance along route (km)")
            .y_axis_label("altitude (ft MSL)")
            .include_y(0.0)
            .show(ui, |pu| {
                for (i, c) in terrain_chunks.into_iter().enumerate() {
                    if c.len() >= 2 {
                        pu.line(
                            Line::new(
                                if i == 0 { "terrain" } else { "terrain " },
                                PlotPoints::from(c),
                            )
                            .color(Color32::from_rgb(140, 110, 70)),
                        );
                    }
                }
                for (from_m, to_m) in &warnings {
                    pu.span(
                        Span::new(
                            "below minimum clearance",
                            from_m / 1000.0..=to_m.max(from_m + 1.0) / 1000.0,
                        )
                        .fill(Color32::from_rgba_unmultiplied(255, 40, 40, 60)),
                    );
                }
                pu.line(
                    Line::new("planned", planned)
                        .color(Color32::from_rgb(255, 80, 200))
                        .width(2.0),
                );
            });
        clicked
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::plan::PlanPoint;

    fn pt(d: f64, alt: f64) -> PlanPoint {
        PlanPoint {
            east_m: d,
            north_m: 0.0,
            alt_msl_m: alt,
            dist_m: d,
        }
    }

    #[test]
    fn clearance_warning_covers_the_ridge_only() {
        // Level at 500 m over flat 0 m terrain with a 400 m high ridge between 4 and 6 km.
        let plan = Plan {
            points: vec![pt(0.0, 500.0), pt(10_000.0, 500.0)],
            segment_points: vec![(0, 1)],
            notes: vec![],
        };
        let frame = LocalFrame::new(0.0, 0.0);
        let h = |_lat: f64, lon: f64| {
            // East metres at the equator ≈ lon·111 320 m/deg.
            let e = lon * 111_320.0;
            Some(if (4000.0..=6000.0).contains(&e) {
                400.0
            } else {
                0.0
            })
        };
        let p = compute_profile(&plan, &frame, &h, &|_, _| None, 152.4, &[], 100);
        assert_eq!(p.warnings.len(), 1);
        let w = &p.warnings[0];
        assert!(
            (w.from_m - 4000.0).abs() <= 200.0 && (w.to_m - 6000.0).abs() <= 200.0,
            "{w:?}"
        );
        assert!((w.min_clearance_m - 100.0).abs() < 1e-6);
        assert_eq!(p.checked_fraction, 1.0);
    }

    #[test]
    fn a_narrow_peak_between_display_samples_is_still_caught() {
        // 100 km level at 500 m; a 60 m wide, 450 m high peak at 33.3 km. Ten display points
        // are 11 km apart: the check must not depend on them.
        let plan = Plan {
            points: vec![pt(0.0, 500.0), pt(100_000.0, 500.0)],
            segment_points: vec![(0, 1)],
            notes: vec![],
        };
        let frame = LocalFrame::new(0.0, 0.0);
        let h = |_lat: f64, lon: f64| {
            let e = lon * 111_320.0;
            Some(if (e - 33_300.0).abs() <= 30.0 {
                450.0
            } else {
                0.0
            })
        };
        let p = compute_profile(&plan, &frame, &h, &|_, _| None, 152.4, &[], 10);
        assert_eq!(p.warnings.len(), 1, "{:?}", p.warnings);
        let w = &p.warnings[0];
        assert!((w.from_m - 33_300.0).abs() <= 60.0, "{w:?}");
        assert!((w.min_clearance_m - 50.0).abs() < 1e-6);
        // The drawn profile keeps the peak (its bin shows the lowest clearance).
        assert!(p.dist_m.len() <= 11);
        let top = p
            .terrain_msl_m
            .iter()
            .flatten()
            .fold(0.0_f64, |a, b| a.max(*b));
        assert_eq!(top, 450.0);
        assert_eq!(p.check_step_m, CHECK_STEP_M);
    }

    #[test]
    fn a_stretch_over_two_segments_is_reported_for_each() {
        // Two 5 km legs at 100 m over 0 m terrain, minimum 152.4 m: one warning per leg.
        let plan = Plan {
            points: vec![pt(0.0, 100.0), pt(5_000.0, 100.0), pt(10_000.0, 100.0)],
            segment_points: vec![(0, 1), (1, 2)],
            notes: vec![],
        };
        let frame = LocalFrame::new(0.0, 0.0);
        let p = compute_profile(
            &plan,
            &frame,
            &|_, _| Some(0.0),
            &|_, _| None,
            152.4,
            &[],
            50,
        );
        assert_eq!(p.warnings.len(), 2, "{:?}", p.warnings);
        assert_eq!((p.warnings[0].segment, p.warnings[1].segment), (0, 1));
        assert!(p.warnings[0].to_m <= 5_000.0 && p.warnings[1].from_m >= 5_000.0);
        assert!((p.warnings[1].to_m - 10_000.0).abs() < 1e-6);
        // The plot shades them as one band.
        assert_eq!(
            merged_stretches(&p.warnings, 1.5 * p.check_step_m),
            vec![(0.0, 10_000.0)]
        );
    }

    #[test]
    fn straight_stretches_are_drawn_by_their_corners() {
        // Climb 0→10 km, level to 30 km, descend to 40 km: four corners from 41 points.
        let pts: Vec<[f64; 2]> = (0..=40)
            .map(|i| {
                let x = i as f64;
                let y = if x <= 10.0 {
                    100.0 * x
                } else if x <= 30.0 {
                    1000.0
                } else {
                    1000.0 - 100.0 * (x - 30.0)
                };
                [x, y]
            })
            .collect();
        assert_eq!(
            corners(&pts),
            vec![[0.0, 0.0], [10.0, 1000.0], [30.0, 1000.0], [40.0, 0.0]]
        );
        // A reversal is a corner even when collinear.
        let back = vec![[0.0, 0.0], [2.0, 0.0], [1.0, 0.0]];
        assert_eq!(corners(&back), back);
        assert!(corners(&[]).is_empty());
    }

    #[test]
    fn take_off_and_landing_are_not_clearance_warnings() {
        // From an airport at 0 km climbing to 300 m by 6 km, level to 20 km, over 0 m terrain;
        // minimum 152.4 m (500 ft). Without airports the climb-out is below the minimum for
        // its first 3,048 m; within 2 NM of the airport that is take-off.
        let plan = Plan {
            points: vec![pt(0.0, 0.0), pt(6_000.0, 300.0), pt(20_000.0, 300.0)],
            segment_points: vec![(0, 1), (1, 2)],
            notes: vec![],
        };
        let frame = LocalFrame::new(0.0, 0.0);
        let flat = |_: f64, _: f64| Some(0.0);
        let p = compute_profile(&plan, &frame, &flat, &|_, _| None, 152.4, &[], 50);
        assert_eq!(p.warnings.len(), 1, "{:?}", p.warnings);
        assert!(
            (p.warnings[0].to_m - 3_048.0).abs() <= CHECK_STEP_M,
            "{:?}",
            p.warnings
        );
        let p = compute_profile(&plan, &frame, &flat, &|_, _| None, 152.4, &[(0.0, 0.0)], 50);
        assert!(p.warnings.is_empty(), "{:?}", p.warnings);
        // An airport far away exempts nothing.
        let p = compute_profile(
            &plan,
            &frame,
            &flat,
            &|_, _| None,
            152.4,
            &[(50_000.0, 0.0)],
            50,
        );
        assert_eq!(p.warnings.len(), 1);
        // Below the ground is always reported, airport or not: a 40 m hill under the first
        // kilometre of the climb.
        let hill = |_: f64, lon: f64| Some(if lon * 111_320.0 < 1_000.0 { 40.0 } else { 0.0 });
        let p = compute_profile(&plan, &frame, &hill, &|_, _| None, 152.4, &[(0.0, 0.0)], 50);
        assert_eq!(p.warnings.len(), 1, "{:?}", p.warnings);
        assert!(p.warnings[0].min_clearance_m < 0.0);
    }

    #[test]
    fn missing_terrain_is_reported_not_invented() {
        let plan = Plan {
            points: vec![pt(0.0, 500.0), pt(1000.0, 500.0)],
            segment_points: vec![(0, 1)],
            notes: vec![],
        };
        let frame = LocalFrame::new(0.0, 0.0);
        let p = compute_profile(&plan, &frame, &|_, _| None, &|_, _| None, 152.4, &[], 10);
        assert!(p.warnings.is_empty());
        assert_eq!(p.checked_fraction, 0.0);
    }

    #[test]
    fn coverage_is_split_by_resolution_and_a_coarse_minimum_is_flagged() {
        // 100 km at 500 m over 0 m terrain; the west half answered by a 1″ source, the east
        // half by a 30″ one; a 450 m ridge at 75 km (over the 30″ part).
        let plan = Plan {
            points: vec![pt(0.0, 500.0), pt(100_000.0, 500.0)],
            segment_points: vec![(0, 1)],
            notes: vec![],
        };
        let frame = LocalFrame::new(0.0, 0.0);
        let fine = Resolution {
            cell_m: 30.9,
            arcsec: Some(1.0),
        };
        let coarse = Resolution {
            cell_m: 926.6,
            arcsec: Some(30.0),
        };
        let h = |_: f64, lon: f64| {
            let e = lon * 111_320.0;
            Some(if (e - 75_000.0).abs() <= 100.0 {
                450.0
            } else {
                0.0
            })
        };
        let res = |_: f64, lon: f64| {
            Some(if lon * 111_320.0 < 50_000.0 {
                fine
            } else {
                coarse
            })
        };
        let p = compute_profile(&plan, &frame, &h, &res, 152.4, &[], 50);
        assert_eq!(
            p.checked_by_resolution.len(),
            2,
            "{:?}",
            p.checked_by_resolution
        );
        let (r0, f0) = p.checked_by_resolution[0];
        let (r1, f1) = p.checked_by_resolution[1];
        assert_eq!((r0.label().as_str(), r1.label().as_str()), ("1″", "30″"));
        // Half the samples each, within one 30 m sample of 3,335.
        assert!(
            (f0 - 0.5).abs() < 1e-3 && (f1 - 0.5).abs() < 1e-3,
            "{f0} {f1}"
        );
        assert_eq!(p.warnings.len(), 1);
        assert!(p.warnings[0].resolution.is_some_and(|r| r.is_coarse()));
    }
}
