//! Every change the editor can make to a scene, as data. Panels return commands; the app applies
//! them in one place ([`crate::state::Document::apply`]), which also feeds undo.

use voltwake_sim::scenario::{
    AircraftConfig, AtmosphereConfig, Building, EventConfig, Route, RouteMode, RouteStart, Scene,
    Segment, SimConfig, Transition, Waypoint, WindConfig,
};

/// Commands with the same merge key, applied one after the other, are one undo step (a drag,
/// typing in one field).
pub type MergeKey = String;

/// Default indicated airspeed of a new leg when the route has no segment yet, KIAS (the Velis
/// Electro's cruise speed, SPEC §2: "cruise 90 KCAS").
pub const DEFAULT_LEG_KIAS: f64 = 90.0;

#[derive(Debug, Clone, PartialEq)]
pub enum Command {
    SetName(String),
    SetDescription(String),
    /// Add a waypoint at the end of the route, with a cruise leg to it.
    AddWaypoint {
        lat_deg: f64,
        lon_deg: f64,
    },
    /// Add a waypoint and a cruise leg to it just before segment `before_segment`.
    InsertWaypoint {
        before_segment: usize,
        lat_deg: f64,
        lon_deg: f64,
    },
    /// Move a waypoint (`gesture` distinguishes one drag from the next).
    MoveWaypoint {
        name: String,
        lat_deg: f64,
        lon_deg: f64,
        gesture: u64,
    },
    /// Delete a waypoint; legs to it are removed, climbs/descents aimed at it re-aim at the next
    /// target.
    DeleteWaypoint {
        name: String,
    },
    /// Replace a segment (`field` names what was edited, for undo grouping).
    SetSegment {
        index: usize,
        segment: Segment,
        field: &'static str,
    },
    InsertSegment {
        index: usize,
        segment: Segment,
    },
    DeleteSegment {
        index: usize,
    },
    SetRouteStart(RouteStart),
    SetRouteMode(RouteMode),
    /// Take a route from the planner: it replaces the route, its waypoints are added.
    UsePlannedRoute {
        route: Route,
        waypoints: Vec<Waypoint>,
    },
    SetTransition(Transition),
    AddBuilding(Building),
    SetBuilding {
        index: usize,
        building: Building,
        field: &'static str,
    },
    DeleteBuilding {
        index: usize,
    },
    SetAircraft(AircraftConfig, &'static str),
    SetAtmosphere(AtmosphereConfig),
    SetWind(WindConfig, &'static str),
    SetSim(SimConfig, &'static str),
    AddEvent(EventConfig),
    SetEvent {
        index: usize,
        event: EventConfig,
        field: &'static str,
    },
    DeleteEvent {
        index: usize,
    },
}

impl Command {
    /// What the command does, for the Undo/Redo menu items.
    pub fn label(&self) -> String {
        match self {
            Command::SetName(_) => "rename scene".into(),
            Command::SetDescription(_) => "edit description".into(),
            Command::AddWaypoint { .. } => "add waypoint".into(),
            Command::InsertWaypoint { .. } => "insert waypoint".into(),
            Command::MoveWaypoint { name, .. } => format!("move {name}"),
            Command::DeleteWaypoint { name } => format!("delete {name}"),
            Command::SetSegment { index, field, .. } => {
                format!("edit segment {} {field}", index + 1)
            }
            Command::InsertSegment { index, .. } => format!("insert segment {}", index + 1),
            Command::DeleteSegment { index } => format!("delete segment {}", index + 1),
            Command::SetRouteStart(_) => "edit route start".into(),
            Command::SetRouteMode(_) => "change route mode".into(),
            Command::UsePlannedRoute { .. } => "use planned route".into(),
            Command::SetTransition(_) => "change segment transition".into(),
            Command::AddBuilding(b) => format!("add building {}", b.name),
            Command::SetBuilding {
                building, field, ..
            } => {
                format!("edit {} {field}", building.name)
            }
            Command::DeleteBuilding { .. } => "delete building".into(),
            Command::SetAircraft(_, f) => format!("edit aircraft {f}"),
            Command::SetAtmosphere(_) => "edit atmosphere".into(),
            Command::SetWind(_, f) => format!("edit wind {f}"),
            Command::SetSim(_, f) => format!("edit sim {f}"),
            Command::AddEvent(_) => "add event".into(),
            Command::SetEvent { index, field, .. } => format!("edit event {} {field}", index + 1),
            Command::DeleteEvent { index } => format!("delete event {}", index + 1),
        }
    }

    /// Commands that repeat while the user drags or types share a key.
    pub fn merge_key(&self) -> Option<MergeKey> {
        Some(match self {
            Command::SetName(_) => "name".into(),
            Command::SetDescription(_) => "description".into(),
            Command::MoveWaypoint { name, gesture, .. } => format!("move:{name}:{gesture}"),
            Command::SetSegment { index, field, .. } => format!("segment:{index}:{field}"),
            Command::SetBuilding { index, field, .. } => format!("building:{index}:{field}"),
            Command::SetAircraft(_, f) => format!("aircraft:{f}"),
            Command::SetAtmosphere(_) => "atmosphere".into(),
            Command::SetWind(_, f) => format!("wind:{f}"),
            Command::SetSim(_, f) => format!("sim:{f}"),
            Command::SetEvent { index, field, .. } => format!("event:{index}:{field}"),
            _ => return None,
        })
    }

    /// Apply to a scene. An error leaves `scene` in an unspecified state: callers apply to a copy.
    pub fn apply(&self, scene: &mut Scene) -> Result<(), String> {
        match self {
            Command::SetName(n) => scene.name = n.clone(),
            Command::SetDescription(d) => scene.description = d.clone(),
            Command::AddWaypoint { lat_deg, lon_deg } => {
                check_latlon(*lat_deg, *lon_deg)?;
                let name = next_waypoint_name(scene);
                scene.waypoints.push(Waypoint {
                    name: name.clone(),
                    lat_deg: *lat_deg,
                    lon_deg: *lon_deg,
                });
                match &mut scene.route {
                    None => {
                        let at = scene
                            .airports
                            .first()
                            .map(|a| a.ident.clone())
                            .unwrap_or_else(|| name.clone());
                        let mut segments = Vec::new();
                        if at != name {
                            segments.push(cruise_to(&name, DEFAULT_LEG_KIAS));
                        }
                        scene.route = Some(Route {
                            mode: RouteMode::default(),
                            transition: Transition::default(),
                            start: RouteStart {
                                at,
                                alt_ft: None,
                                heading_deg: None,
                            },
                            segments,
                        });
                    }
                    Some(route) => {
                        let kias = route
                            .segments
                            .last()
                            .map(|s| s.airspeed_kias())
                            .unwrap_or(DEFAULT_LEG_KIAS);
                        route.segments.push(cruise_to(&name, kias));
                    }
                }
            }
            Command::InsertWaypoint {
                before_segment,
                lat_deg,
                lon_deg,
            } => {
                check_latlon(*lat_deg, *lon_deg)?;
                let name = next_waypoint_name(scene);
                let route = scene.route.as_mut().ok_or("the scene has no route")?;
                if *before_segment > route.segments.len() {
                    return Err(format!("no segment {}", before_segment + 1));
                }
                let kias = route
                    .segments
                    .get(*before_segment)
                    .or(route.segments.last())
                    .map(|s| s.airspeed_kias())
                    .unwrap_or(DEFAULT_LEG_KIAS);
                route
                    .segments
                    .insert(*before_segment, cruise_to(&name, kias));
                scene.waypoints.push(Waypoint {
                    name,
                    lat_deg: *lat_deg,
                    lon_deg: *lon_deg,
                });
            }
            Command::MoveWaypoint {
                name,
                lat_deg,
                lon_deg,
                ..
            } => {
                check_latlon(*lat_deg, *lon_deg)?;
                let w = scene
                    .waypoints
                    .iter_mut()
                    .find(|w| &w.name == name)
                    .ok_or_else(|| format!("no waypoint named {name}"))?;
                w.lat_deg = *lat_deg;
                w.lon_deg = *lon_deg;
            }
            Command::DeleteWaypoint { name } => delete_waypoint(scene, name)?,
            Command::SetSegment { index, segment, .. } => {
                let route = scene.route.as_mut().ok_or("the scene has no route")?;
                let s = route
                    .segments
                    .get_mut(*index)
                    .ok_or_else(|| format!("no segment {}", index + 1))?;
                *s = segment.clone();
            }
            Command::InsertSegment { index, segment } => {
                let route = scene.route.as_mut().ok_or("the scene has no route")?;
                if *index > route.segments.len() {
                    return Err(format!("no segment {}", index + 1));
                }
                route.segments.insert(*index, segment.clone());
            }
            Command::DeleteSegment { index } => {
                let route = scene.route.as_mut().ok_or("the scene has no route")?;
                if *index >= route.segments.len() {
                    return Err(format!("no segment {}", index + 1));
                }
                route.segments.remove(*index);
            }
            Command::SetRouteStart(start) => {
                scene.route.as_mut().ok_or("the scene has no route")?.start = start.clone();
            }
            Command::SetRouteMode(m) => {
                scene.route.as_mut().ok_or("the scene has no route")?.mode = *m;
            }
            Command::UsePlannedRoute { route, waypoints } => {
                for w in waypoints {
                    check_latlon(w.lat_deg, w.lon_deg)?;
                    if scene.waypoints.iter().any(|o| o.name == w.name)
                        || scene.airports.iter().any(|a| a.ident == w.name)
                    {
                        return Err(format!("a point named {} exists already", w.name));
                    }
                }
                scene.waypoints.extend(waypoints.iter().cloned());
                scene.route = Some(route.clone());
            }
            Command::SetTransition(t) => {
                scene
                    .route
                    .as_mut()
                    .ok_or("the scene has no route")?
                    .transition = *t;
            }
            Command::AddBuilding(b) => {
                if scene.buildings.iter().any(|o| o.name == b.name) {
                    return Err(format!("a building is already named {}", b.name));
                }
                scene.buildings.push(b.clone());
            }
            Command::SetBuilding {
                index, building, ..
            } => {
                if scene
                    .buildings
                    .iter()
                    .enumerate()
                    .any(|(i, o)| i != *index && o.name == building.name)
                {
                    return Err(format!("a building is already named {}", building.name));
                }
                *scene
                    .buildings
                    .get_mut(*index)
                    .ok_or_else(|| format!("no building {}", index + 1))? = building.clone();
            }
            Command::DeleteBuilding { index } => {
                if *index >= scene.buildings.len() {
                    return Err(format!("no building {}", index + 1));
                }
                scene.buildings.remove(*index);
            }
            Command::SetAircraft(a, _) => scene.aircraft = a.clone(),
            Command::SetAtmosphere(a) => scene.atmosphere = *a,
            Command::SetWind(w, _) => scene.wind = *w,
            Command::SetSim(s, _) => scene.sim = *s,
            Command::AddEvent(e) => scene.events.push(e.clone()),
            Command::SetEvent { index, event, .. } => {
                *scene
                    .events
                    .get_mut(*index)
                    .ok_or_else(|| format!("no event {}", index + 1))? = event.clone();
            }
            Command::DeleteEvent { index } => {
                if *index >= scene.events.len() {
                    return Err(format!("no event {}", index + 1));
                }
                scene.events.remove(*index);
            }
        }
        Ok(())
    }
}

fn check_latlon(lat: f64, lon: f64) -> Result<(), String> {
    if lat.is_finite() && lon.is_finite() && lat.abs() <= 90.0 && lon.abs() <= 180.0 {
        Ok(())
    } else {
        Err(format!("{lat}, {lon} is not a latitude/longitude"))
    }
}

fn cruise_to(name: &str, kias: f64) -> Segment {
    Segment::Cruise {
        airspeed_kias: kias,
        to: Some(name.to_owned()),
        heading_deg: None,
        distance_nm: None,
        duration_s: None,
    }
}

/// The smallest `WPn` not used by a waypoint or an airport.
pub fn next_waypoint_name(scene: &Scene) -> String {
    (1..)
        .map(|n| format!("WP{n}"))
        .find(|n| {
            !scene.waypoints.iter().any(|w| &w.name == n)
                && !scene.airports.iter().any(|a| &a.ident == n)
        })
        .expect("unbounded")
}

/// The `to` target of a segment, if any.
pub fn segment_target(s: &Segment) -> Option<&str> {
    match s {
        Segment::Climb { to, .. } | Segment::Cruise { to, .. } | Segment::Descend { to, .. } => {
            to.as_deref()
        }
        Segment::Turn { .. } => None,
    }
}

fn set_segment_target(s: &mut Segment, target: Option<String>) {
    match s {
        Segment::Climb { to, .. } | Segment::Cruise { to, .. } | Segment::Descend { to, .. } => {
            *to = target
        }
        Segment::Turn { .. } => {}
    }
}

fn delete_waypoint(scene: &mut Scene, name: &str) -> Result<(), String> {
    let idx = scene
        .waypoints
        .iter()
        .position(|w| w.name == name)
        .ok_or_else(|| format!("no waypoint named {name}"))?;
    if let Some(route) = &mut scene.route {
        // The next target after the last segment aimed at this waypoint.
        let last_ref = route
            .segments
            .iter()
            .rposition(|s| segment_target(s) == Some(name));
        let successor = route
            .segments
            .iter()
            .skip(last_ref.map(|i| i + 1).unwrap_or(0))
            .find_map(|s| segment_target(s).filter(|t| *t != name))
            .map(str::to_owned);
        if route.start.at == name {
            let Some(next) = successor.clone() else {
                return Err(format!(
                    "the route starts at {name} and has no other point to start from"
                ));
            };
            route.start.at = next.clone();
            // Legs flown before the new start are gone with the old start.
            if let Some(first_to_next) = route
                .segments
                .iter()
                .position(|s| segment_target(s) == Some(next.as_str()))
            {
                route.segments.drain(..=first_to_next);
            }
        }
        let mut kept = Vec::with_capacity(route.segments.len());
        for mut s in route.segments.drain(..) {
            if segment_target(&s) == Some(name) {
                match s {
                    Segment::Cruise { .. } => continue,
                    _ => set_segment_target(&mut s, successor.clone()),
                }
            }
            kept.push(s);
        }
        route.segments = kept;
    }
    scene.waypoints.remove(idx);
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::default_scene::empty_scene;

    #[test]
    fn add_insert_delete_waypoints_keep_route_consistent() {
        let mut s = empty_scene();
        Command::AddWaypoint {
            lat_deg: 34.1,
            lon_deg: -118.4,
        }
        .apply(&mut s)
        .unwrap();
        Command::AddWaypoint {
            lat_deg: 34.0,
            lon_deg: -118.3,
        }
        .apply(&mut s)
        .unwrap();
        let r = s.route.as_ref().unwrap();
        assert_eq!(r.start.at, "KVNY");
        assert_eq!(r.segments.len(), 2);
        assert_eq!(segment_target(&r.segments[1]), Some("WP2"));
        Command::InsertWaypoint {
            before_segment: 1,
            lat_deg: 34.05,
            lon_deg: -118.35,
        }
        .apply(&mut s)
        .unwrap();
        let targets: Vec<_> = s
            .route
            .as_ref()
            .unwrap()
            .segments
            .iter()
            .map(|s| segment_target(s).unwrap().to_owned())
            .collect();
        assert_eq!(targets, ["WP1", "WP3", "WP2"]);
        Command::DeleteWaypoint { name: "WP3".into() }
            .apply(&mut s)
            .unwrap();
        assert_eq!(s.route.as_ref().unwrap().segments.len(), 2);
        assert!(s.waypoints.iter().all(|w| w.name != "WP3"));
    }

    #[test]
    fn deleting_a_climb_target_re_aims_the_climb() {
        let mut s = empty_scene();
        for (la, lo) in [(34.1, -118.4), (34.0, -118.3)] {
            Command::AddWaypoint {
                lat_deg: la,
                lon_deg: lo,
            }
            .apply(&mut s)
            .unwrap();
        }
        let route = s.route.as_mut().unwrap();
        route.segments[0] = Segment::Climb {
            airspeed_kias: 70.0,
            to_alt_ft: 3000.0,
            climb_rate_fpm: Some(500.0),
            flight_path_deg: None,
            power: None,
            power_kw: None,
            to: Some("WP1".into()),
            heading_deg: None,
        };
        Command::DeleteWaypoint { name: "WP1".into() }
            .apply(&mut s)
            .unwrap();
        let segs = &s.route.as_ref().unwrap().segments;
        assert_eq!(segs.len(), 2);
        assert_eq!(segment_target(&segs[0]), Some("WP2"));
    }

    #[test]
    fn bad_coordinates_are_rejected() {
        let mut s = empty_scene();
        assert!(
            Command::AddWaypoint {
                lat_deg: f64::NAN,
                lon_deg: 0.0
            }
            .apply(&mut s)
            .is_err()
        );
    }
}
