//! The planned route as drawn on the map and in the vertical profile: where each segment starts
//! and ends, and the altitude it commands. This is route *geometry* for display only (no forces,
//! no energy, no wind); the flown path comes from the simulator's run.
//!
//! Geometry rules: a segment with `to` flies the straight line to that point; `heading_deg`
//! (or the current heading) otherwise. Climbs and descents reach their target altitude after
//! the horizontal distance implied by the commanded rate or flight-path angle at the true
//! airspeed (IAS → TAS with the simulator's ISA+ΔT atmosphere); when the rate follows from the
//! aircraft's performance (a power setting, an idle descent) a nominal 500 ft/min climb or 3°
//! descent is drawn and marked as such. Turns draw an arc at the commanded rate of turn (or
//! the rate `g·tan(bank)/TAS` of a coordinated turn at the commanded bank).

use voltwake_sim::atmosphere::Atmosphere;
use voltwake_sim::frames::LocalFrame;
use voltwake_sim::scenario::{Scene, Segment};
use voltwake_sim::units::{G0_MPS2, fpm_to_mps, ft_to_m, kt_to_mps, nmi_to_m};

/// Nominal climb rate drawn for power-setting climbs, ft/min.
const NOMINAL_CLIMB_FPM: f64 = 500.0;
/// Nominal flight-path angle drawn for idle descents, degrees.
const NOMINAL_DESCENT_DEG: f64 = 3.0;
/// Height above the airfield at the start when the route does not give one, ft (SPEC default:
/// "field elevation + 50 ft, just after lift-off").
const START_ABOVE_FIELD_FT: f64 = 50.0;

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlanPoint {
    pub east_m: f64,
    pub north_m: f64,
    pub alt_msl_m: f64,
    /// Distance flown along the route from the start, m.
    pub dist_m: f64,
}

/// The planned path, one polyline with per-segment index ranges.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Plan {
    pub points: Vec<PlanPoint>,
    /// For each segment, the index range `[first, last]` of its points in `points`.
    pub segment_points: Vec<(usize, usize)>,
    /// Segments drawn with nominal rates or unknown targets.
    pub notes: Vec<(usize, String)>,
}

impl Plan {
    pub fn total_dist_m(&self) -> f64 {
        self.points.last().map(|p| p.dist_m).unwrap_or(0.0)
    }
}

/// Position (east, north) of a named airport or waypoint.
pub fn named_point_en(scene: &Scene, frame: &LocalFrame, name: &str) -> Option<(f64, f64)> {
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
        .map(|(la, lo)| frame.en_from_latlon(la, lo))
}

/// Compute the planned path of the scene's route (empty when there is none).
pub fn plan_route(scene: &Scene) -> Plan {
    let mut plan = Plan::default();
    let Some(route) = &scene.route else {
        return plan;
    };
    let frame = LocalFrame::new(scene.origin.lat_deg, scene.origin.lon_deg);
    let atm = Atmosphere::with_delta(scene.atmosphere.isa_delta_c);
    let Some((e0, n0)) = named_point_en(scene, &frame, &route.start.at) else {
        return plan;
    };
    let field_ft = scene
        .airports
        .iter()
        .find(|a| a.ident == route.start.at)
        .map(|a| a.elevation_ft);
    let alt0 = route
        .start
        .alt_ft
        .or(field_ft.map(|f| f + START_ABOVE_FIELD_FT))
        .map(ft_to_m)
        .unwrap_or(0.0);
    let mut cur = PlanPoint {
        east_m: e0,
        north_m: n0,
        alt_msl_m: alt0,
        dist_m: 0.0,
    };
    plan.points.push(cur);
    // Heading, radians clockwise from north.
    let first_target = route
        .segments
        .iter()
        .find_map(crate::commands::segment_target)
        .and_then(|t| named_point_en(scene, &frame, t));
    let mut hdg = route
        .start
        .heading_deg
        .map(f64::to_radians)
        .or_else(|| first_target.map(|(e, n)| (e - e0).atan2(n - n0)))
        .unwrap_or(0.0);

    for (i, seg) in route.segments.iter().enumerate() {
        let first = plan.points.len() - 1;
        let tas = |alt: f64| {
            atm.tas_from_cas(kt_to_mps(seg.airspeed_kias()), alt)
                .max(1.0)
        };
        let target =
            crate::commands::segment_target(seg).and_then(|t| named_point_en(scene, &frame, t));
        if let (Some(t), None) = (crate::commands::segment_target(seg), target) {
            plan.notes
                .push((i, format!("target `{t}` is not in the scene")));
        }
        let aim = |cur: &PlanPoint, hdg: f64, heading_deg: &Option<f64>| -> f64 {
            match (target, heading_deg) {
                (Some((e, n)), _) => (e - cur.east_m).atan2(n - cur.north_m),
                (None, Some(h)) => h.to_radians(),
                _ => hdg,
            }
        };
        match seg {
            Segment::Climb {
                to_alt_ft,
                climb_rate_fpm,
                flight_path_deg,
                heading_deg,
                ..
            }
            | Segment::Descend {
                to_alt_ft,
                descent_rate_fpm: climb_rate_fpm,
                flight_path_deg,
                heading_deg,
                ..
            } => {
                let climbing = matches!(seg, Segment::Climb { .. });
                let dh = ft_to_m(*to_alt_ft) - cur.alt_msl_m;
                let v = tas(cur.alt_msl_m + 0.5 * dh);
                let gamma = match (climb_rate_fpm, flight_path_deg) {
                    (Some(r), _) => (fpm_to_mps(*r) / v).clamp(-1.0, 1.0).asin(),
                    (None, Some(g)) => g.to_radians(),
                    (None, None) => {
                        plan.notes.push((
                            i,
                            if climbing {
                                format!("drawn at a nominal {NOMINAL_CLIMB_FPM} ft/min")
                            } else {
                                format!("drawn at a nominal {NOMINAL_DESCENT_DEG}° descent")
                            },
                        ));
                        if climbing {
                            (fpm_to_mps(NOMINAL_CLIMB_FPM) / v).asin()
                        } else {
                            NOMINAL_DESCENT_DEG.to_radians()
                        }
                    }
                };
                let horiz = if gamma.abs() > 1e-6 {
                    dh.abs() / gamma.abs().tan()
                } else {
                    0.0
                };
                hdg = aim(&cur, hdg, heading_deg);
                cur = advance(cur, hdg, horiz, dh);
                plan.points.push(cur);
            }
            Segment::Cruise {
                heading_deg,
                distance_nm,
                duration_s,
                ..
            } => {
                hdg = aim(&cur, hdg, heading_deg);
                let d = if let Some((e, n)) = target {
                    (e - cur.east_m).hypot(n - cur.north_m)
                } else if let Some(nm) = distance_nm {
                    nmi_to_m(*nm)
                } else if let Some(t) = duration_s {
                    tas(cur.alt_msl_m) * t
                } else {
                    0.0
                };
                cur = advance(cur, hdg, d, 0.0);
                plan.points.push(cur);
            }
            Segment::Turn {
                turn_rate_dps,
                bank_deg,
                heading_change_deg,
                to_heading_deg,
                ..
            } => {
                let v = tas(cur.alt_msl_m);
                let rate = match (turn_rate_dps, bank_deg) {
                    (Some(r), _) => r.to_radians(),
                    (None, Some(b)) => G0_MPS2 * b.to_radians().tan() / v,
                    _ => 0.0,
                };
                let change = match (heading_change_deg, to_heading_deg) {
                    (Some(c), _) => c.to_radians() * rate.signum(),
                    (None, Some(h)) => {
                        let raw = voltwake_sim::frames::wrap_pi(h.to_radians() - hdg);
                        // A commanded turn direction follows the sign of the rate/bank.
                        if rate < 0.0 && raw > 0.0 {
                            raw - std::f64::consts::TAU
                        } else if rate > 0.0 && raw < 0.0 {
                            raw + std::f64::consts::TAU
                        } else {
                            raw
                        }
                    }
                    _ => 0.0,
                };
                if rate.abs() > 1e-9 && change.abs() > 1e-9 {
                    let duration = (change / rate).abs();
                    let steps = ((change.abs().to_degrees() / 10.0).ceil() as usize).clamp(1, 72);
                    let step_d = v * duration / steps as f64;
                    for _ in 0..steps {
                        hdg += change / steps as f64;
                        cur = advance(cur, hdg, step_d, 0.0);
                        plan.points.push(cur);
                    }
                } else {
                    plan.points.push(cur);
                }
            }
        }
        plan.segment_points.push((first, plan.points.len() - 1));
    }
    plan
}

fn advance(p: PlanPoint, hdg: f64, horiz_m: f64, dh_m: f64) -> PlanPoint {
    PlanPoint {
        east_m: p.east_m + horiz_m * hdg.sin(),
        north_m: p.north_m + horiz_m * hdg.cos(),
        alt_msl_m: p.alt_msl_m + dh_m,
        dist_m: p.dist_m + horiz_m,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::commands::Command;

    #[test]
    fn climb_at_a_rate_reaches_altitude_after_the_implied_distance() {
        let mut s = crate::default_scene::empty_scene();
        Command::AddWaypoint {
            lat_deg: 34.0,
            lon_deg: -118.49,
        }
        .apply(&mut s)
        .unwrap();
        let r = s.route.as_mut().unwrap();
        r.start.alt_ft = Some(1000.0);
        r.segments.insert(
            0,
            Segment::Climb {
                airspeed_kias: 60.0,
                to_alt_ft: 2000.0,
                climb_rate_fpm: Some(600.0),
                flight_path_deg: None,
                power: None,
                power_kw: None,
                to: Some("WP1".into()),
                heading_deg: None,
            },
        );
        let p = plan_route(&s);
        assert_eq!(p.segment_points.len(), 2);
        let climb_end = p.points[p.segment_points[0].1];
        // 1000 ft at 600 ft/min = 100 s; at ≈ 31–32 m/s TAS that is ≈ 3.1–3.2 km.
        assert!((climb_end.alt_msl_m - 609.6).abs() < 1e-6);
        assert!(
            climb_end.dist_m > 3000.0 && climb_end.dist_m < 3300.0,
            "{climb_end:?}"
        );
        // The cruise ends on the waypoint.
        let end = p.points.last().unwrap();
        let frame = LocalFrame::new(s.origin.lat_deg, s.origin.lon_deg);
        let (e, n) = frame.en_from_latlon(34.0, -118.49);
        assert!((end.east_m - e).abs() < 1e-6 && (end.north_m - n).abs() < 1e-6);
    }
}
