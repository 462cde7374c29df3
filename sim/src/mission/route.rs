//! Fixed-wing route plan: the scene's route resolved into legs with steering, end conditions and
//! longitudinal profiles, in the local frame. Guidance only — no physics.

use crate::frames::{LocalFrame, wrap_pi};
use crate::scenario::{PowerSetting, Route, RouteMode, Scene, Segment, Transition};
use crate::units::{fpm_to_mps, ft_to_m, kt_to_mps, nmi_to_m};

/// A named point of the route (airport or waypoint) in the local frame.
#[derive(Debug, Clone, PartialEq)]
pub struct Fix {
    pub name: String,
    pub lat_deg: f64,
    pub lon_deg: f64,
    pub east_m: f64,
    pub north_m: f64,
    /// Published field elevation for airports, m MSL.
    pub elevation_msl_m: Option<f64>,
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Steer {
    /// Towards a fix (index into `RoutePlan::fixes`).
    Fix(usize),
    /// A fixed true heading, rad.
    Heading(f64),
    /// Keep the heading the aircraft has when the leg starts.
    Hold,
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub enum EndCondition {
    AltitudeAbove { alt_msl_m: f64 },
    AltitudeBelow { alt_msl_m: f64 },
    AtFix { fix: usize },
    Distance { m: f64 },
    Duration { s: f64 },
    HeadingChange { rad: f64 },
    ToHeading { rad: f64 },
}

/// Longitudinal profile of a leg.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Profile {
    /// Rate of climb (> 0) or descent (< 0) relative to the air mass, m/s.
    VerticalSpeed { mps: f64 },
    /// Flight-path angle, rad (negative descending).
    FlightPath { rad: f64 },
    /// Fixed power setting (max continuous, take-off, idle).
    Power { setting: PowerSetting },
    /// Battery-side (indicated) power, W, within the maximum-continuous envelope.
    BatteryPower { w: f64 },
    /// Level flight at the altitude the leg starts at.
    Level,
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Turn {
    None,
    Rate { rad_s: f64 },
    Bank { rad: f64 },
}

#[derive(Debug, Clone, PartialEq)]
pub struct Leg {
    /// Index of the scene segment (for messages: `route.segments[i]`).
    pub segment: usize,
    pub kind: &'static str,
    pub cas_mps: f64,
    pub steer: Steer,
    pub end: EndCondition,
    pub profile: Profile,
    pub turn: Turn,
}

#[derive(Debug, Clone, PartialEq)]
pub struct RoutePlan {
    pub fixes: Vec<Fix>,
    pub start_fix: usize,
    pub start_alt_msl_m: f64,
    pub start_heading_rad: f64,
    pub legs: Vec<Leg>,
    pub mode: RouteMode,
    pub transition: Transition,
}

#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("field `{field}`: {message}")]
pub struct RouteError {
    pub field: String,
    pub message: String,
}

/// Distance within which a fix counts as reached, m.
pub const FIX_CAPTURE_M: f64 = 150.0;

impl RoutePlan {
    pub fn build(
        scene: &Scene,
        route: &Route,
        frame: &LocalFrame,
    ) -> Result<RoutePlan, RouteError> {
        let mut fixes = Vec::new();
        for a in &scene.airports {
            let (e, n) = frame.en_from_latlon(a.lat_deg, a.lon_deg);
            fixes.push(Fix {
                name: a.ident.clone(),
                lat_deg: a.lat_deg,
                lon_deg: a.lon_deg,
                east_m: e,
                north_m: n,
                elevation_msl_m: Some(ft_to_m(a.elevation_ft)),
            });
        }
        for w in &scene.waypoints {
            let (e, n) = frame.en_from_latlon(w.lat_deg, w.lon_deg);
            fixes.push(Fix {
                name: w.name.clone(),
                lat_deg: w.lat_deg,
                lon_deg: w.lon_deg,
                east_m: e,
                north_m: n,
                elevation_msl_m: None,
            });
        }
        let find = |name: &str, field: String| {
            fixes
                .iter()
                .position(|f| f.name == name)
                .ok_or_else(|| RouteError {
                    field,
                    message: format!(
                        "`{name}` is neither an airport ident nor a waypoint name of this scene"
                    ),
                })
        };
        let start_fix = find(&route.start.at, "route.start.at".into())?;
        let start_alt_msl_m = match route.start.alt_ft {
            Some(ft) => ft_to_m(ft),
            None => fixes[start_fix].elevation_msl_m.unwrap_or(0.0) + ft_to_m(50.0),
        };
        let mut legs = Vec::new();
        for (i, seg) in route.segments.iter().enumerate() {
            let f = |name: &str| format!("route.segments[{i}].{name}");
            let steer_of =
                |to: &Option<String>, heading: &Option<f64>| -> Result<Steer, RouteError> {
                    Ok(match (to, heading) {
                        (Some(n), _) => Steer::Fix(find(n, f("to"))?),
                        (None, Some(h)) => Steer::Heading(h.to_radians()),
                        (None, None) => Steer::Hold,
                    })
                };
            let leg = match seg {
                Segment::Climb {
                    airspeed_kias,
                    to_alt_ft,
                    climb_rate_fpm,
                    flight_path_deg,
                    power,
                    power_kw,
                    to,
                    heading_deg,
                } => Leg {
                    segment: i,
                    kind: "climb",
                    cas_mps: kt_to_mps(*airspeed_kias),
                    steer: steer_of(to, heading_deg)?,
                    end: EndCondition::AltitudeAbove {
                        alt_msl_m: ft_to_m(*to_alt_ft),
                    },
                    profile: match (climb_rate_fpm, flight_path_deg, power, power_kw) {
                        (Some(r), _, _, _) => Profile::VerticalSpeed {
                            mps: fpm_to_mps(*r),
                        },
                        (_, Some(g), _, _) => Profile::FlightPath {
                            rad: g.to_radians(),
                        },
                        (_, _, Some(p), _) => Profile::Power { setting: *p },
                        (_, _, _, Some(kw)) => Profile::BatteryPower { w: kw * 1000.0 },
                        _ => {
                            return Err(RouteError {
                                field: f("climb_rate_fpm"),
                                message: "missing climb profile".into(),
                            });
                        }
                    },
                    turn: Turn::None,
                },
                Segment::Cruise {
                    airspeed_kias,
                    to,
                    heading_deg,
                    distance_nm,
                    duration_s,
                } => {
                    let steer = steer_of(to, heading_deg)?;
                    let end = match (steer, distance_nm, duration_s) {
                        (Steer::Fix(fix), None, None) => EndCondition::AtFix { fix },
                        (_, Some(d), _) => EndCondition::Distance { m: nmi_to_m(*d) },
                        (_, _, Some(s)) => EndCondition::Duration { s: *s },
                        _ => {
                            return Err(RouteError {
                                field: f("to"),
                                message: "a cruise needs an end: to, distance_nm or duration_s"
                                    .into(),
                            });
                        }
                    };
                    Leg {
                        segment: i,
                        kind: "cruise",
                        cas_mps: kt_to_mps(*airspeed_kias),
                        steer,
                        end,
                        profile: Profile::Level,
                        turn: Turn::None,
                    }
                }
                Segment::Descend {
                    airspeed_kias,
                    to_alt_ft,
                    descent_rate_fpm,
                    flight_path_deg,
                    to,
                    heading_deg,
                } => Leg {
                    segment: i,
                    kind: "descend",
                    cas_mps: kt_to_mps(*airspeed_kias),
                    steer: steer_of(to, heading_deg)?,
                    end: EndCondition::AltitudeBelow {
                        alt_msl_m: ft_to_m(*to_alt_ft),
                    },
                    profile: match (descent_rate_fpm, flight_path_deg) {
                        (Some(r), _) => Profile::VerticalSpeed {
                            mps: -fpm_to_mps(*r),
                        },
                        (_, Some(g)) => Profile::FlightPath {
                            rad: -g.to_radians(),
                        },
                        _ => Profile::Power {
                            setting: PowerSetting::Idle,
                        },
                    },
                    turn: Turn::None,
                },
                Segment::Turn {
                    airspeed_kias,
                    turn_rate_dps,
                    bank_deg,
                    heading_change_deg,
                    to_heading_deg,
                } => Leg {
                    segment: i,
                    kind: "turn",
                    cas_mps: kt_to_mps(*airspeed_kias),
                    steer: Steer::Hold,
                    end: match (heading_change_deg, to_heading_deg) {
                        (Some(h), _) => EndCondition::HeadingChange {
                            rad: h.to_radians(),
                        },
                        (_, Some(h)) => EndCondition::ToHeading {
                            rad: h.to_radians(),
                        },
                        _ => {
                            return Err(RouteError {
                                field: f("heading_change_deg"),
                                message: "missing turn end".into(),
                            });
                        }
                    },
                    profile: Profile::Level,
                    turn: match (turn_rate_dps, bank_deg, heading_change_deg, to_heading_deg) {
                        (Some(r), _, _, _) => Turn::Rate {
                            rad_s: r.to_radians(),
                        },
                        (_, Some(b), _, _) => Turn::Bank {
                            rad: b.to_radians(),
                        },
                        _ => Turn::None,
                    },
                },
            };
            legs.push(leg);
        }
        // Initial heading: given, else towards the first fix steered to.
        let start_heading_rad = match route.start.heading_deg {
            Some(h) => h.to_radians(),
            None => legs
                .iter()
                .find_map(|l| match l.steer {
                    Steer::Fix(i) => Some(i),
                    _ => None,
                })
                .map(|i| {
                    let (s, t) = (&fixes[start_fix], &fixes[i]);
                    (t.east_m - s.east_m).atan2(t.north_m - s.north_m)
                })
                .unwrap_or(0.0),
        };
        Ok(RoutePlan {
            fixes,
            start_fix,
            start_alt_msl_m,
            start_heading_rad,
            legs,
            mode: route.mode,
            transition: route.transition,
        })
    }

    /// Bearing (rad, from north, clockwise) from a local point to a fix, and the distance, m.
    pub fn bearing_distance_to(&self, fix: usize, east_m: f64, north_m: f64) -> (f64, f64) {
        let f = &self.fixes[fix];
        let (de, dn) = (f.east_m - east_m, f.north_m - north_m);
        (de.atan2(dn), de.hypot(dn))
    }

    /// Polyline of the planned route for display: (east, north, alt MSL) through the start point
    /// and every fix the legs steer to, at the altitude each leg aims for.
    pub fn planned_polyline_enu(&self) -> Vec<[f64; 3]> {
        let s = &self.fixes[self.start_fix];
        let mut alt = self.start_alt_msl_m;
        let mut pts = vec![[s.east_m, s.north_m, alt]];
        for l in &self.legs {
            match l.end {
                EndCondition::AltitudeAbove { alt_msl_m }
                | EndCondition::AltitudeBelow { alt_msl_m } => alt = alt_msl_m,
                _ => {}
            }
            if let Steer::Fix(i) = l.steer {
                let f = &self.fixes[i];
                if pts
                    .last()
                    .is_some_and(|p| p[0] != f.east_m || p[1] != f.north_m)
                {
                    pts.push([f.east_m, f.north_m, alt]);
                }
            }
        }
        pts
    }
}

/// Progress of the aircraft along a leg, for its end condition.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LegProgress {
    pub start_t_s: f64,
    pub start_heading_rad: f64,
    pub start_alt_msl_m: f64,
    /// Ground distance flown since the leg started, m.
    pub distance_m: f64,
    /// Heading turned through since the start (unwrapped, signed), rad.
    pub turned_rad: f64,
    pub last_heading_rad: f64,
    /// Closest distance to the steered fix so far, m (to detect passing it).
    pub closest_to_fix_m: f64,
}

impl LegProgress {
    pub fn new(t_s: f64, heading_rad: f64, alt_msl_m: f64) -> Self {
        Self {
            start_t_s: t_s,
            start_heading_rad: heading_rad,
            start_alt_msl_m: alt_msl_m,
            distance_m: 0.0,
            turned_rad: 0.0,
            last_heading_rad: heading_rad,
            closest_to_fix_m: f64::INFINITY,
        }
    }
    pub fn advance(&mut self, ground_step_m: f64, heading_rad: f64) {
        self.distance_m += ground_step_m;
        self.turned_rad += wrap_pi(heading_rad - self.last_heading_rad);
        self.last_heading_rad = heading_rad;
    }
}

/// Where the aircraft is, for the end conditions.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Position {
    pub east_m: f64,
    pub north_m: f64,
    pub alt_msl_m: f64,
    pub heading_rad: f64,
}

impl Leg {
    /// Whether the leg is complete.
    pub fn is_done(&self, plan: &RoutePlan, p: &mut LegProgress, t_s: f64, at: &Position) -> bool {
        let Position {
            east_m,
            north_m,
            alt_msl_m,
            heading_rad,
        } = *at;
        match self.end {
            EndCondition::AltitudeAbove { alt_msl_m: a } => alt_msl_m >= a,
            EndCondition::AltitudeBelow { alt_msl_m: a } => alt_msl_m <= a,
            EndCondition::AtFix { fix } => {
                let (_, d) = plan.bearing_distance_to(fix, east_m, north_m);
                // reached, or passed it (distance growing again after a close approach)
                let passed =
                    d > p.closest_to_fix_m + 1.0 && p.closest_to_fix_m < 3.0 * FIX_CAPTURE_M;
                p.closest_to_fix_m = p.closest_to_fix_m.min(d);
                d < FIX_CAPTURE_M || passed
            }
            EndCondition::Distance { m } => p.distance_m >= m,
            EndCondition::Duration { s } => t_s - p.start_t_s >= s,
            EndCondition::HeadingChange { rad } => p.turned_rad.abs() >= rad.abs(),
            EndCondition::ToHeading { rad } => {
                let sign = match self.turn {
                    Turn::Rate { rad_s } => rad_s.signum(),
                    Turn::Bank { rad } => rad.signum(),
                    Turn::None => 1.0,
                };
                let remaining = wrap_pi(rad - heading_rad) * sign;
                remaining <= 0.0 && remaining > -0.5
            }
        }
    }

    /// Desired heading for the steering rule (before the wind correction), rad.
    pub fn desired_course(
        &self,
        plan: &RoutePlan,
        start_heading_rad: f64,
        east_m: f64,
        north_m: f64,
        current_heading_rad: f64,
    ) -> f64 {
        match self.steer {
            Steer::Fix(i) => {
                let (b, d) = plan.bearing_distance_to(i, east_m, north_m);
                if d < FIX_CAPTURE_M {
                    current_heading_rad
                } else {
                    b
                }
            }
            Steer::Heading(h) => h,
            Steer::Hold => start_heading_rad,
        }
    }
}
