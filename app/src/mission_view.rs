//! Missions that are not a fixed-wing `[route]`: the lift+cruise `[evtol]` approach or design
//! mission, the quadrotor `[multirotor]` trip and the hybrid `[hybrid]` segments. The map shows
//! their points and the legs between them; the scene panel lists them. Display geometry only
//! (straight legs or great circles, no wind); the flown path comes from a run.

use crate::plan::named_point_en;
use egui::{Color32, RichText, Ui};
use voltwake_sim::frames::LocalFrame;
use voltwake_sim::frames::sphere;
use voltwake_sim::scenario::Scene;

/// A labelled point of the mission.
#[derive(Debug, Clone, PartialEq)]
pub struct MissionPoint {
    pub east_m: f64,
    pub north_m: f64,
    pub label: String,
}

/// What the map and the scene panel show of a non-route mission.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct MissionOverlay {
    /// "Lift+cruise approach and hover hold", "Quadrotor trip"…; empty without such a section.
    pub title: String,
    pub points: Vec<MissionPoint>,
    /// Polylines (east, north) of the legs.
    pub legs: Vec<Vec<[f64; 2]>>,
    /// One line per fact of the mission (for the scene panel).
    pub summary: Vec<String>,
    /// What could not be drawn (unknown names, legs ending on fuel…).
    pub notes: Vec<String>,
}

impl MissionOverlay {
    pub fn is_empty(&self) -> bool {
        self.title.is_empty()
    }
}

pub const MISSION_COLOR: Color32 = Color32::from_rgb(255, 150, 40);

/// The overlay of the scene's `[evtol]`, `[multirotor]` and `[hybrid]` sections.
pub fn mission_overlay(scene: &Scene) -> MissionOverlay {
    let frame = LocalFrame::new(scene.origin.lat_deg, scene.origin.lon_deg);
    let mut o = MissionOverlay::default();
    let named = |o: &mut MissionOverlay, name: &str| -> Option<[f64; 2]> {
        match named_point_en(scene, &frame, name) {
            Some((e, n)) => Some([e, n]),
            None => {
                o.notes.push(format!(
                    "`{name}` is not an airport or waypoint of the scene"
                ));
                None
            }
        }
    };
    let push_point = |o: &mut MissionOverlay, p: [f64; 2], label: &str| {
        if !o.points.iter().any(|q| q.label == label) {
            o.points.push(MissionPoint {
                east_m: p[0],
                north_m: p[1],
                label: label.to_owned(),
            });
        }
    };
    if let Some(ev) = &scene.evtol {
        o.title = "Lift+cruise eVTOL".into();
        let start = ev.start.as_ref().map(|s| [s.east_m, s.north_m]);
        let hover = ev.hover.as_ref().map(|h| [h.east_m, h.north_m]);
        if let Some(s) = &ev.start {
            push_point(&mut o, [s.east_m, s.north_m], "start");
            o.summary.push(format!(
                "Start {:.0} m E, {:.0} m N, {:.0} m AGL, {:.1} kt, {:.0} ft/min",
                s.east_m, s.north_m, s.height_agl_m, s.ground_speed_kt, s.climb_rate_fpm
            ));
        }
        if let Some(h) = &ev.hover {
            push_point(&mut o, [h.east_m, h.north_m], "hover");
            o.summary.push(format!(
                "Hover station {:.0} m E, {:.0} m N at {:.0} m radar altitude{}",
                h.east_m,
                h.north_m,
                h.radar_alt_m,
                if h.start_in_hover {
                    " (starts in hover)"
                } else {
                    ""
                }
            ));
        }
        if let (Some(a), Some(b)) = (start, hover) {
            o.legs.push(vec![a, b]);
        }
        if let Some(d) = ev.duration_s {
            o.summary.push(format!("Coupled run of {d:.0} s"));
        }
        if !ev.strategies.is_empty() {
            let s: Vec<&str> = ev.strategies.iter().map(|s| s.name()).collect();
            o.summary
                .push(format!("Fault strategies side by side: {}", s.join(", ")));
        }
        if let Some(dm) = &ev.design_mission {
            o.title = "Lift+cruise design mission".into();
            o.summary.push(format!(
                "{} legs at {:.0} kt, {:.0}–{:.0} ft AGL, {:.0} s hover at each end",
                dm.legs.len(),
                dm.cruise_speed_kt,
                dm.cruise_min_agl_ft,
                dm.cruise_max_agl_ft,
                dm.hover_s
            ));
            for leg in &dm.legs {
                let (a, b) = (named(&mut o, &leg.from), named(&mut o, &leg.to));
                if let (Some(a), Some(b)) = (a, b) {
                    push_point(&mut o, a, &leg.from);
                    push_point(&mut o, b, &leg.to);
                    o.legs.push(vec![a, b]);
                }
                o.summary.push(format!("Leg {} -> {}", leg.from, leg.to));
            }
        }
    }
    if let Some(m) = &scene.multirotor {
        o.title = "Quadrotor trip".into();
        let (a, b) = (named(&mut o, &m.from), named(&mut o, &m.to));
        if let (Some(a), Some(b)) = (a, b) {
            push_point(&mut o, a, &m.from);
            push_point(&mut o, b, &m.to);
            o.legs.push(vec![a, b]);
        }
        o.summary.push(format!(
            "{} -> {} at {:.0} m MSL, battery model {}",
            m.from,
            m.to,
            m.cruise_alt_msl_m,
            m.battery.model.name()
        ));
    }
    if let Some(h) = &scene.hybrid {
        o.title = "Hybrid-electric mission".into();
        hybrid_legs(scene, &frame, h, &mut o);
    }
    o
}

/// Dead-reckon the hybrid segments (great circles in still air) from the start point.
fn hybrid_legs(
    scene: &Scene,
    frame: &LocalFrame,
    h: &voltwake_sim::scenario::hybrid::HybridMission,
    o: &mut MissionOverlay,
) {
    let latlon = |name: &str| {
        scene
            .airports
            .iter()
            .find(|a| a.ident == name)
            .map(|a| (a.lat_deg, a.lon_deg))
            .or_else(|| {
                scene
                    .waypoints
                    .iter()
                    .find(|w| w.name == name)
                    .map(|w| (w.lat_deg, w.lon_deg))
            })
    };
    let en = |(la, lo): (f64, f64)| {
        let (e, n) = frame.en_from_latlon(la, lo);
        [e, n]
    };
    o.summary.push(format!(
        "Start at {}, {} segments",
        h.start.at,
        h.segments.len()
    ));
    let Some(mut cur) = latlon(&h.start.at) else {
        o.notes
            .push(format!("start `{}` is not in the scene", h.start.at));
        return;
    };
    o.points.push(MissionPoint {
        east_m: en(cur)[0],
        north_m: en(cur)[1],
        label: h.start.at.clone(),
    });
    let mut courses: Vec<(String, f64)> = Vec::new();
    let mut line = vec![en(cur)];
    let mut stopped = false;
    for s in &h.segments {
        let mut what = format!("{}: {}", s.name, s.kind.name());
        if let Some(t) = s.tas_mps() {
            what.push_str(&format!(", {:.0} km/h TAS", t * 3.6));
        }
        if let Some(a) = s.to_alt_m {
            what.push_str(&format!(", to {a:.0} m"));
        }
        if let Some(t) = &s.to {
            what.push_str(&format!(", to {t}"));
        }
        if s.until_fuel {
            what.push_str(", until the fuel is used");
        }
        o.summary.push(what);
        if stopped {
            continue;
        }
        let (la, lo) = (cur.0.to_radians(), cur.1.to_radians());
        let target = s.to.as_deref().and_then(latlon);
        let course = s
            .course_deg
            .map(f64::to_radians)
            .or_else(|| {
                s.reciprocal_of.as_ref().and_then(|r| {
                    courses
                        .iter()
                        .find(|(n, _)| n == r)
                        .map(|(_, c)| c + std::f64::consts::PI)
                })
            })
            .or_else(|| {
                target.map(|t| sphere::bearing_rad(la, lo, t.0.to_radians(), t.1.to_radians()))
            });
        if let Some(c) = course {
            courses.push((s.name.clone(), c));
        }
        let dist_m = s.distance_km.map(|d| d * 1e3).or_else(|| {
            s.duration_s
                .zip(s.tas_mps())
                .map(|(d, v)| d * v)
                .filter(|_| !s.kind.is_rotor_borne())
        });
        let next = match (dist_m, course, target) {
            (Some(d), Some(c), _) => {
                let (a, b) = sphere::destination(la, lo, c, d);
                Some((a.to_degrees(), b.to_degrees()))
            }
            (None, _, Some(t)) => Some(t),
            _ => None,
        };
        match next {
            Some(p) => {
                // A great circle, drawn as short chords.
                let (a0, b0) = (la, lo);
                let (a1, b1) = (p.0.to_radians(), p.1.to_radians());
                let total = sphere::distance_m(a0, b0, a1, b1);
                let c = sphere::bearing_rad(a0, b0, a1, b1);
                let n = ((total / 20_000.0).ceil() as usize).clamp(1, 200);
                for k in 1..=n {
                    let (x, y) = sphere::destination(a0, b0, c, total * k as f64 / n as f64);
                    line.push(en((x.to_degrees(), y.to_degrees())));
                }
                if let Some(t) = &s.to
                    && !o.points.iter().any(|q| &q.label == t)
                {
                    let e = en(p);
                    o.points.push(MissionPoint {
                        east_m: e[0],
                        north_m: e[1],
                        label: t.clone(),
                    });
                }
                cur = p;
            }
            None if s.until_fuel => {
                o.notes.push(format!(
                    "segment `{}` flies until the fuel is used: its end comes from a run",
                    s.name
                ));
                stopped = true;
            }
            // Vertical segments, hover, or an end the map cannot know: stay where it is.
            None => {}
        }
    }
    if line.len() >= 2 {
        o.legs.push(line);
    }
}

/// The scene panel's section for a non-route mission.
pub fn mission_ui(ui: &mut Ui, o: &MissionOverlay) {
    ui.strong(&o.title);
    for s in &o.summary {
        ui.label(s);
    }
    for n in &o.notes {
        ui.label(RichText::new(format!("Note: {n}")).color(Color32::from_rgb(230, 170, 40)));
    }
    ui.small("Edit this mission in the scene file; the map shows its points and legs.");
}

#[cfg(test)]
mod tests {
    use super::*;
    use voltwake_sim::scenario::multirotor::MultirotorMission;

    #[test]
    fn a_quadrotor_trip_is_one_leg_between_its_vertiports() {
        let mut s = crate::default_scene::empty_scene();
        s.multirotor = Some(MultirotorMission {
            from: "KVNY".into(),
            to: "KTOA".into(),
            cruise_alt_msl_m: 1000.0,
            ..Default::default()
        });
        let o = mission_overlay(&s);
        assert_eq!(o.title, "Quadrotor trip");
        assert_eq!(o.legs.len(), 1);
        let frame = LocalFrame::new(s.origin.lat_deg, s.origin.lon_deg);
        let (e, n) = frame.en_from_latlon(33.80339, -118.33962);
        let end = o.legs[0][1];
        assert!((end[0] - e).abs() < 1e-6 && (end[1] - n).abs() < 1e-6);
        assert!(o.notes.is_empty(), "{:?}", o.notes);
    }

    #[test]
    fn an_unknown_vertiport_is_a_note_not_a_leg() {
        let mut s = crate::default_scene::empty_scene();
        s.multirotor = Some(MultirotorMission {
            from: "KVNY".into(),
            to: "NOPE".into(),
            cruise_alt_msl_m: 1000.0,
            ..Default::default()
        });
        let o = mission_overlay(&s);
        assert!(o.legs.is_empty());
        assert!(o.notes[0].contains("NOPE"), "{:?}", o.notes);
    }

    #[test]
    fn a_scene_without_a_mission_section_has_no_overlay() {
        assert!(mission_overlay(&crate::default_scene::empty_scene()).is_empty());
    }
}
