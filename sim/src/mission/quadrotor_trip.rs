//! Quadrotor trip between two vertiports (SPEC §4): great-circle navigation on a spherical
//! Earth, the six-phase vertical profile and the guidance that flies it, and the reference
//! study's pack normalisation (see [`study`]).
//!
//! Profile (defaults of [`MissionProfile`]): vertical take-off to 15 m AGL at 0.2 g
//! (accelerate, then decelerate to a hover), climb on a 10° path at the maximum-endurance
//! airspeed to the cruise altitude, cruise at the best-range airspeed, descent on a 45° path,
//! approach on an 8° path from the approach gate (150 m AGL) to a hover 15 m above the pad,
//! vertical landing at 0.2 g. The path is fixed in the vertical plane of the great circle as a
//! function of the distance flown `s`; speeds change at ±`speed_change_accel_g` and reductions
//! are anticipated so that the approach ends in a hover over the pad.

pub mod plot;
pub mod study;

use crate::frames::sphere;
use crate::scenario::multirotor::MissionProfile;
use crate::units::G0_MPS2;

/// The six mission phases.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Phase {
    VerticalTakeoff,
    Climb,
    Cruise,
    Descent,
    Approach,
    VerticalLanding,
}

impl Phase {
    pub const ALL: [Phase; 6] = [
        Phase::VerticalTakeoff,
        Phase::Climb,
        Phase::Cruise,
        Phase::Descent,
        Phase::Approach,
        Phase::VerticalLanding,
    ];
    /// The metric / event name.
    pub fn name(&self) -> &'static str {
        match self {
            Phase::VerticalTakeoff => "vertical_takeoff",
            Phase::Climb => "climb",
            Phase::Cruise => "cruise",
            Phase::Descent => "descent",
            Phase::Approach => "approach",
            Phase::VerticalLanding => "vertical_landing",
        }
    }
    /// 0…5, the value of the `mission/phase` series.
    pub fn index(&self) -> usize {
        *self as usize
    }
}

/// A vertiport: position and pad elevation.
#[derive(Debug, Clone, PartialEq)]
pub struct Vertiport {
    pub ident: String,
    pub lat_rad: f64,
    pub lon_rad: f64,
    pub elevation_msl_m: f64,
}

/// Airspeeds of the path phases, m/s.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PhaseAirspeeds {
    pub climb_mps: f64,
    pub cruise_mps: f64,
    pub descent_mps: f64,
    pub approach_mps: f64,
}

impl PhaseAirspeeds {
    fn of(&self, p: Phase) -> f64 {
        match p {
            Phase::Climb => self.climb_mps,
            Phase::Cruise => self.cruise_mps,
            Phase::Descent => self.descent_mps,
            Phase::Approach => self.approach_mps,
            Phase::VerticalTakeoff | Phase::VerticalLanding => 0.0,
        }
    }
}

/// The trip cannot be flown as asked (the field of the scene is named).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("multirotor.{field}: {message}")]
pub struct PlanError {
    pub field: String,
    pub message: String,
}

/// The planned trip: route, vertical path and speeds.
#[derive(Debug, Clone, PartialEq)]
pub struct TripPlan {
    pub from: Vertiport,
    pub to: Vertiport,
    /// Great-circle distance between the pads, m.
    pub distance_m: f64,
    pub cruise_alt_msl_m: f64,
    pub profile: MissionProfile,
    pub speeds: PhaseAirspeeds,
    /// Distance flown at the end of the climb, the top of descent and the approach gate, m.
    pub s_climb_end_m: f64,
    pub s_descent_m: f64,
    pub s_approach_m: f64,
}

impl TripPlan {
    pub fn new(
        from: Vertiport,
        to: Vertiport,
        cruise_alt_msl_m: f64,
        profile: MissionProfile,
        speeds: PhaseAirspeeds,
    ) -> Result<Self, PlanError> {
        let bad = |f: &str, m: String| {
            Err(PlanError {
                field: f.into(),
                message: m,
            })
        };
        let p = &profile;
        let distance_m = sphere::distance_m(from.lat_rad, from.lon_rad, to.lat_rad, to.lon_rad);
        let h_top0 = from.elevation_msl_m + p.vertical_height_agl_m;
        let h_gate = to.elevation_msl_m + p.approach_start_agl_m;
        if cruise_alt_msl_m < h_top0 || cruise_alt_msl_m < h_gate {
            return bad(
                "cruise_alt_msl_m",
                format!(
                    "{cruise_alt_msl_m} m is below the end of the vertical take-off ({h_top0:.1} m) or the approach gate ({h_gate:.1} m MSL)"
                ),
            );
        }
        let s_climb_end_m = (cruise_alt_msl_m - h_top0) / p.climb_path_deg.to_radians().tan();
        let approach_len = (p.approach_start_agl_m - p.vertical_height_agl_m)
            / p.approach_path_deg.to_radians().tan();
        let s_approach_m = distance_m - approach_len;
        let s_descent_m =
            s_approach_m - (cruise_alt_msl_m - h_gate) / p.descent_path_deg.to_radians().tan();
        if s_descent_m < s_climb_end_m {
            return bad(
                "cruise_alt_msl_m",
                format!(
                    "the trip ({:.1} km) is too short to climb to {cruise_alt_msl_m} m and descend again: climb ends at {:.1} km, descent would start at {:.1} km",
                    distance_m / 1e3,
                    s_climb_end_m / 1e3,
                    s_descent_m / 1e3
                ),
            );
        }
        Ok(Self {
            from,
            to,
            distance_m,
            cruise_alt_msl_m,
            profile,
            speeds,
            s_climb_end_m,
            s_descent_m,
            s_approach_m,
        })
    }

    /// Reference altitude (m MSL), path angle (rad, + up) and path phase at distance flown `s`.
    pub fn path_at(&self, s_m: f64) -> (f64, f64, Phase) {
        let p = &self.profile;
        let h0 = self.from.elevation_msl_m + p.vertical_height_agl_m;
        let h_gate = self.to.elevation_msl_m + p.approach_start_agl_m;
        if s_m < self.s_climb_end_m {
            let g = p.climb_path_deg.to_radians();
            (h0 + s_m.max(0.0) * g.tan(), g, Phase::Climb)
        } else if s_m < self.s_descent_m {
            (self.cruise_alt_msl_m, 0.0, Phase::Cruise)
        } else if s_m < self.s_approach_m {
            let g = p.descent_path_deg.to_radians();
            (
                self.cruise_alt_msl_m - (s_m - self.s_descent_m) * g.tan(),
                -g,
                Phase::Descent,
            )
        } else {
            let g = p.approach_path_deg.to_radians();
            let h = h_gate - (s_m - self.s_approach_m) * g.tan();
            (
                h.max(self.to.elevation_msl_m + p.vertical_height_agl_m),
                -g,
                Phase::Approach,
            )
        }
    }

    fn phase_start_s(&self, phase: Phase) -> f64 {
        match phase {
            Phase::VerticalTakeoff | Phase::Climb => 0.0,
            Phase::Cruise => self.s_climb_end_m,
            Phase::Descent => self.s_descent_m,
            Phase::Approach => self.s_approach_m,
            Phase::VerticalLanding => self.distance_m,
        }
    }

    /// Planned path as (lat, lon, alt MSL) points, for display.
    pub fn planned_points(&self, n: usize) -> Vec<(f64, f64, f64)> {
        let brg = sphere::bearing_rad(
            self.from.lat_rad,
            self.from.lon_rad,
            self.to.lat_rad,
            self.to.lon_rad,
        );
        let mut out = vec![(
            self.from.lat_rad,
            self.from.lon_rad,
            self.from.elevation_msl_m,
        )];
        for k in 0..=n {
            let s = self.distance_m * k as f64 / n as f64;
            let (lat, lon) = sphere::destination(self.from.lat_rad, self.from.lon_rad, brg, s);
            out.push((lat, lon, self.path_at(s).0));
        }
        out.push((self.to.lat_rad, self.to.lon_rad, self.to.elevation_msl_m));
        out
    }
}

/// Kinematic state the guidance reads.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Kinematics {
    pub lat_rad: f64,
    pub lon_rad: f64,
    pub alt_msl_m: f64,
    /// Ground velocity, East-North-Up, m/s.
    pub vel_enu_mps: [f64; 3],
}

/// What the guidance asks for this tick.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GuidanceCommand {
    /// Desired acceleration relative to the ground, ENU, m/s².
    pub accel_enu_mps2: [f64; 3],
    /// Heading to fly (the course to the destination), rad from north.
    pub heading_rad: f64,
    pub phase: Phase,
    /// Set on the tick a new phase begins.
    pub entered: Option<Phase>,
    /// The vehicle is on the pad at the destination.
    pub finished: bool,
    /// Distance flown along the route `s` and still to go, m.
    pub s_m: f64,
    pub to_go_m: f64,
}

/// Position, velocity and acceleration of a rest-to-rest move over `d` at ±`a` (accelerate for
/// half the distance, decelerate for the other half).
pub fn bang_bang(t_s: f64, d_m: f64, a_mps2: f64) -> (f64, f64, f64) {
    let t1 = (d_m / a_mps2).sqrt();
    if t_s <= 0.0 {
        (0.0, 0.0, a_mps2)
    } else if t_s < t1 {
        (0.5 * a_mps2 * t_s * t_s, a_mps2 * t_s, a_mps2)
    } else if t_s < 2.0 * t1 {
        let r = 2.0 * t1 - t_s;
        (d_m - 0.5 * a_mps2 * r * r, a_mps2 * r, -a_mps2)
    } else {
        (d_m, 0.0, 0.0)
    }
}

/// Guidance: phase machine plus path and speed tracking. Gains are fixed (the quasi-steady
/// point mass follows them exactly, so they only shape transients).
#[derive(Debug, Clone, PartialEq)]
pub struct TripGuidance {
    pub plan: TripPlan,
    phase: Phase,
    phase_t0_s: f64,
    v_cmd_mps: f64,
    heading_rad: f64,
    landing_start_alt_m: f64,
}

const VERT_KP: f64 = 1.0; // 1/s²
const VERT_KD: f64 = 2.0; // 1/s
const HOLD_KP: f64 = 0.25; // 1/s²
const HOLD_KD: f64 = 1.0; // 1/s
const PATH_KH: f64 = 0.05; // 1/s, direct altitude error → vertical speed (on top of the pursuit)
const HOVER_KH: f64 = 0.5; // 1/s, altitude hold near the pad
const VEL_TAU_S: f64 = 1.0;
const LOOKAHEAD_S: f64 = 6.0;
const LOOKAHEAD_MIN_M: f64 = 20.0;
const HOLD_RADIUS_M: f64 = 30.0;
const MAX_ACCEL_G: f64 = 0.5;

impl TripGuidance {
    pub fn new(plan: TripPlan) -> Self {
        let heading_rad = sphere::bearing_rad(
            plan.from.lat_rad,
            plan.from.lon_rad,
            plan.to.lat_rad,
            plan.to.lon_rad,
        );
        Self {
            plan,
            phase: Phase::VerticalTakeoff,
            phase_t0_s: 0.0,
            v_cmd_mps: 0.0,
            heading_rad,
            landing_start_alt_m: 0.0,
        }
    }

    pub fn phase(&self) -> Phase {
        self.phase
    }

    fn vertical_accel(&self) -> f64 {
        self.plan.profile.vertical_accel_g * G0_MPS2
    }

    /// Ground speed along unit direction `t` that gives airspeed `va` in wind `w` (ENU).
    fn ground_speed(va: f64, t: [f64; 3], w: [f64; 3]) -> f64 {
        let tw = t[0] * w[0] + t[1] * w[1] + t[2] * w[2];
        let ww = w[0] * w[0] + w[1] * w[1] + w[2] * w[2];
        let disc = tw * tw - ww + va * va;
        if disc <= 0.0 {
            0.0
        } else {
            (tw + disc.sqrt()).max(0.0)
        }
    }

    /// Horizontal position-hold acceleration over a pad (east, north), m/s².
    fn hold(k: &Kinematics, pad: &Vertiport) -> (f64, f64) {
        let de = (k.lon_rad - pad.lon_rad) * sphere::EARTH_MEAN_RADIUS_M * k.lat_rad.cos();
        let dn = (k.lat_rad - pad.lat_rad) * sphere::EARTH_MEAN_RADIUS_M;
        (
            -HOLD_KP * de - HOLD_KD * k.vel_enu_mps[0],
            -HOLD_KP * dn - HOLD_KD * k.vel_enu_mps[1],
        )
    }

    /// Command for the tick starting at `t_s` (step `dt_s`) from state `k` in wind `wind_enu`.
    pub fn update(
        &mut self,
        t_s: f64,
        dt_s: f64,
        k: &Kinematics,
        wind_enu_mps: [f64; 3],
    ) -> GuidanceCommand {
        let plan = &self.plan;
        let to_go_m = sphere::distance_m(k.lat_rad, k.lon_rad, plan.to.lat_rad, plan.to.lon_rad);
        let s_m = plan.distance_m - to_go_m;
        let mut entered = None;
        let a_v = self.vertical_accel();
        let d_v = plan.profile.vertical_height_agl_m;
        let t1 = (d_v / a_v).sqrt();
        // phase transitions (evaluated at the start of the tick)
        match self.phase {
            Phase::VerticalTakeoff if t_s - self.phase_t0_s >= 2.0 * t1 - 1e-9 => {
                let v = k.vel_enu_mps;
                self.v_cmd_mps = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
                entered = Some(Phase::Climb);
            }
            Phase::Climb | Phase::Cruise | Phase::Descent | Phase::Approach => {
                let vh = k.vel_enu_mps[0].hypot(k.vel_enu_mps[1]);
                if self.phase == Phase::Approach && to_go_m < 1.0 && vh < 0.5 {
                    self.landing_start_alt_m = k.alt_msl_m;
                    entered = Some(Phase::VerticalLanding);
                } else {
                    let path_phase = plan.path_at(s_m).2;
                    if path_phase > self.phase {
                        entered = Some(path_phase);
                    }
                }
            }
            _ => {}
        }
        if let Some(p) = entered {
            self.phase = p;
            self.phase_t0_s = t_s;
        }
        let tp = t_s - self.phase_t0_s;
        let plan = &self.plan;
        let (accel, finished) = match self.phase {
            Phase::VerticalTakeoff => {
                let (x, v, a) = bang_bang(tp, d_v, a_v);
                let h_ref = plan.from.elevation_msl_m + x;
                let au = a + VERT_KP * (h_ref - k.alt_msl_m) + VERT_KD * (v - k.vel_enu_mps[2]);
                let (ae, an) = Self::hold(k, &plan.from);
                ([ae, an, au], false)
            }
            Phase::VerticalLanding => {
                let d = (self.landing_start_alt_m - plan.to.elevation_msl_m).max(0.0);
                let (x, v, a) = bang_bang(tp, d, a_v);
                let h_ref = self.landing_start_alt_m - x;
                let au = -a + VERT_KP * (h_ref - k.alt_msl_m) + VERT_KD * (-v - k.vel_enu_mps[2]);
                let (ae, an) = Self::hold(k, &plan.to);
                let t1l = (d / a_v).sqrt();
                ([ae, an, au], tp + dt_s >= 2.0 * t1l - 1e-9)
            }
            phase => {
                if to_go_m > 1.0 {
                    self.heading_rad =
                        sphere::bearing_rad(k.lat_rad, k.lon_rad, plan.to.lat_rad, plan.to.lon_rad);
                }
                let (h_ref, gamma, _) = plan.path_at(s_m);
                let (sp, cp) = self.heading_rad.sin_cos();
                let t = [gamma.cos() * sp, gamma.cos() * cp, gamma.sin()];
                let a_lim = plan.profile.speed_change_accel_g * G0_MPS2;
                // target ground speed, then the envelope that anticipates slower phases and
                // the stop over the pad
                let mut v_env = (2.0 * a_lim * to_go_m.max(0.0)).sqrt();
                for later in Phase::ALL.iter().filter(|p| **p > phase) {
                    if *later == Phase::VerticalLanding {
                        break;
                    }
                    let vk = Self::ground_speed(plan.speeds.of(*later), t, wind_enu_mps);
                    let ds = (plan.phase_start_s(*later) - s_m).max(0.0);
                    v_env = v_env.min((vk * vk + 2.0 * a_lim * ds).sqrt());
                }
                let v_tgt = Self::ground_speed(plan.speeds.of(phase), t, wind_enu_mps);
                let v_prev = self.v_cmd_mps;
                let v_cmd = (v_prev + a_lim * dt_s).min(v_tgt).min(v_env).max(0.0);
                self.v_cmd_mps = v_cmd;
                let mut a = [0.0; 3];
                if phase == Phase::Approach && to_go_m < HOLD_RADIUS_M {
                    // last metres: position hold over the pad, altitude on the path
                    let (ae, an) = Self::hold(k, &plan.to);
                    let vu_des = HOVER_KH * (h_ref - k.alt_msl_m);
                    a = [ae, an, (vu_des - k.vel_enu_mps[2]) / VEL_TAU_S];
                } else {
                    // horizontal: speed along the course; vertical: pursuit of the path a
                    // look-ahead distance ahead (rounds the corners between path angles)
                    let vh_cmd = v_cmd * gamma.cos();
                    let la = (vh_cmd * LOOKAHEAD_S).max(LOOKAHEAD_MIN_M);
                    let h_ahead = plan.path_at(s_m + la).0;
                    let vu_des =
                        vh_cmd * (h_ahead - k.alt_msl_m) / la + PATH_KH * (h_ref - k.alt_msl_m);
                    let ff = (v_cmd - v_prev) / dt_s * gamma.cos();
                    let v_des = [vh_cmd * sp, vh_cmd * cp, vu_des];
                    for i in 0..3 {
                        a[i] = (v_des[i] - k.vel_enu_mps[i]) / VEL_TAU_S;
                    }
                    a[0] += ff * sp;
                    a[1] += ff * cp;
                }
                // keep the demanded acceleration (hence thrust) within ±MAX_ACCEL_G
                let norm = (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt();
                let a_max = MAX_ACCEL_G * G0_MPS2;
                if norm > a_max {
                    for v in a.iter_mut() {
                        *v *= a_max / norm;
                    }
                }
                (a, false)
            }
        };
        GuidanceCommand {
            accel_enu_mps2: accel,
            heading_rad: self.heading_rad,
            phase: self.phase,
            entered,
            finished,
            s_m,
            to_go_m,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Haversine against the WGS-84 geodesic (Karney, geographiclib-rs) for a 30 nmi route:
    /// the sphere of mean radius differs from the ellipsoid by well under 0.5 %.
    #[test]
    fn great_circle_vs_geodesic() {
        let (a, b) = ((37.51194f64, -122.24944f64), (37.98972f64, -122.05694f64));
        let d = sphere::distance_m(
            a.0.to_radians(),
            a.1.to_radians(),
            b.0.to_radians(),
            b.1.to_radians(),
        );
        let (g, brg) = crate::frames::geodesic_inverse(a.0, a.1, b.0, b.1);
        assert!((d - g).abs() < 0.005 * g, "{d} {g}");
        let gb = sphere::bearing_rad(
            a.0.to_radians(),
            a.1.to_radians(),
            b.0.to_radians(),
            b.1.to_radians(),
        )
        .to_degrees();
        assert!((gb.rem_euclid(360.0) - brg).abs() < 0.5, "{gb} {brg}");
        // destination point round trip
        let (lat, lon) =
            sphere::destination(a.0.to_radians(), a.1.to_radians(), gb.to_radians(), d);
        assert!((lat.to_degrees() - b.0).abs() < 1e-9 && (lon.to_degrees() - b.1).abs() < 1e-9);
    }

    #[test]
    fn bang_bang_reaches_rest_at_distance() {
        let (d, a) = (15.0, 0.2 * G0_MPS2);
        let t1 = (d / a).sqrt();
        let (x, v, _) = bang_bang(2.0 * t1, d, a);
        assert!((x - d).abs() < 1e-12 && v.abs() < 1e-12);
        let (x, v, _) = bang_bang(t1, d, a);
        assert!((x - d / 2.0).abs() < 1e-12 && (v - a * t1).abs() < 1e-12);
    }

    fn plan(alt: f64) -> Result<TripPlan, PlanError> {
        let vp = |id: &str, lat: f64, lon: f64, e: f64| Vertiport {
            ident: id.into(),
            lat_rad: f64::to_radians(lat),
            lon_rad: f64::to_radians(lon),
            elevation_msl_m: e,
        };
        TripPlan::new(
            vp("A", 37.51194, -122.24944, 1.5),
            vp("B", 37.98972, -122.05694, 7.9),
            alt,
            MissionProfile::default(),
            PhaseAirspeeds {
                climb_mps: 30.0,
                cruise_mps: 50.0,
                descent_mps: 30.0,
                approach_mps: 30.0,
            },
        )
    }

    /// Path geometry: climb at 10°, descent at 45°, approach at 8° ending 15 m above the pad.
    #[test]
    fn path_geometry() {
        let p = plan(1000.0).unwrap();
        let (h, g, ph) = p.path_at(1000.0);
        assert_eq!(ph, Phase::Climb);
        assert!((h - (16.5 + 1000.0 * 10f64.to_radians().tan())).abs() < 1e-9);
        assert!((g - 10f64.to_radians()).abs() < 1e-12);
        assert!((p.s_climb_end_m - (1000.0 - 16.5) / 10f64.to_radians().tan()).abs() < 1e-6);
        let (h_end, _, ph) = p.path_at(p.distance_m);
        assert_eq!(ph, Phase::Approach);
        assert!((h_end - 22.9).abs() < 1e-6);
        let (h_gate, _, _) = p.path_at(p.s_approach_m);
        assert!((h_gate - 157.9).abs() < 1e-6);
        assert!((p.s_approach_m - p.s_descent_m - (1000.0 - 157.9)).abs() < 1e-6);
        // a cruise altitude the trip is too short for is refused, naming the field
        let e = plan(9000.0).unwrap_err();
        assert_eq!(e.field, "cruise_alt_msl_m");
        assert!(plan(100.0).is_err());
    }
}
