//! Wind fields: a steady wind (direction it blows from, speed) with an optional height profile
//! above ground (power law or logarithmic), as NED vectors.

use crate::scenario::{WindConfig, WindProfile};
use crate::units::kt_to_mps;
use nalgebra::Vector3;

/// Steady wind with a height profile.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SteadyWind {
    /// Unit vector the air moves towards (NED, horizontal).
    to_unit_ned: Vector3<f64>,
    ref_speed_mps: f64,
    profile: WindProfile,
}

impl SteadyWind {
    pub fn calm() -> Self {
        Self::new(0.0, 0.0, WindProfile::Uniform)
    }
    /// `from_deg`: direction the wind blows from, degrees true.
    pub fn new(speed_mps: f64, from_deg: f64, profile: WindProfile) -> Self {
        let to = (from_deg + 180.0).to_radians();
        Self {
            to_unit_ned: Vector3::new(to.cos(), to.sin(), 0.0),
            ref_speed_mps: speed_mps,
            profile,
        }
    }
    pub fn from_config(c: &WindConfig) -> Self {
        Self::new(kt_to_mps(c.speed_kt), c.from_deg, c.profile)
    }
    /// Speed at a height above ground, m/s (the reference speed for a uniform profile).
    pub fn speed_at_mps(&self, height_agl_m: f64) -> f64 {
        match self.profile {
            WindProfile::Uniform => self.ref_speed_mps,
            WindProfile::PowerLaw {
                exponent,
                ref_height_agl_m,
            } => self.ref_speed_mps * (height_agl_m.max(0.0) / ref_height_agl_m).powf(exponent),
            WindProfile::Log {
                roughness_m,
                ref_height_agl_m,
            } => {
                let z = height_agl_m.max(roughness_m);
                self.ref_speed_mps * (z / roughness_m).ln() / (ref_height_agl_m / roughness_m).ln()
            }
        }
    }
    /// Wind velocity (air motion over the ground), NED, m/s.
    pub fn ned_mps(&self, height_agl_m: f64) -> Vector3<f64> {
        self.to_unit_ned * self.speed_at_mps(height_agl_m)
    }
    pub fn is_calm(&self) -> bool {
        self.ref_speed_mps == 0.0
    }
}

/// Wind triangle (SPEC §1): for a desired true course and true airspeed in a wind, returns
/// (true heading, ground speed, wind-correction angle), radians and m/s; `None` when the wind is
/// too strong for the course (|WS·sin WA| > TAS).
pub fn wind_triangle(
    course_rad: f64,
    tas_mps: f64,
    wind_ned_mps: &Vector3<f64>,
) -> Option<(f64, f64, f64)> {
    let ws = wind_ned_mps.xy().norm();
    if ws < 1e-9 {
        return Some((course_rad, tas_mps, 0.0));
    }
    // Direction the wind comes FROM, and the wind angle relative to the course.
    let from = (-wind_ned_mps.y).atan2(-wind_ned_mps.x);
    let wa = from - course_rad;
    let s = ws * wa.sin() / tas_mps;
    if s.abs() > 1.0 {
        return None;
    }
    let wca = s.asin();
    let heading = course_rad + wca;
    let gs = tas_mps * wca.cos() - ws * wa.cos();
    Some((heading, gs, wca))
}

/// [`wind_triangle`] in navigation units: ground speed (m/s) and wind-correction angle (deg,
/// positive to the right) for a true course (deg) in a wind blowing from `wind_from_deg` at
/// `wind_speed_mps`; `None` when the wind is too strong for the course or leaves no progress
/// along it.
pub fn wind_triangle_deg(
    tas_mps: f64,
    course_deg: f64,
    wind_from_deg: f64,
    wind_speed_mps: f64,
) -> Option<(f64, f64)> {
    let from = wind_from_deg.to_radians();
    // the wind blows towards `from + 180°`
    let wind_ned = Vector3::new(
        -wind_speed_mps * from.cos(),
        -wind_speed_mps * from.sin(),
        0.0,
    );
    let (_, gs, wca) = wind_triangle(course_deg.to_radians(), tas_mps, &wind_ned)?;
    (gs > 0.0).then_some((gs, wca.to_degrees()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wind_triangle_in_degrees_closed_forms() {
        // pure headwind: GS = TAS − W
        let (gs, wca) = wind_triangle_deg(50.0, 90.0, 90.0, 10.0).unwrap();
        assert!((gs - 40.0).abs() < 1e-9 && wca.abs() < 1e-9);
        // pure crosswind from the right (course 0, wind from 90): WCA = asin(W/TAS) to the right,
        // GS = sqrt(TAS² − W²)
        let (gs, wca) = wind_triangle_deg(50.0, 0.0, 90.0, 30.0).unwrap();
        assert!((gs - 40.0).abs() < 1e-9);
        assert!((wca - (30.0f64 / 50.0).asin().to_degrees()).abs() < 1e-9);
        // too strong a crosswind, and a headwind stronger than the airspeed
        assert!(wind_triangle_deg(20.0, 0.0, 90.0, 25.0).is_none());
        assert!(wind_triangle_deg(20.0, 0.0, 0.0, 25.0).is_none());
    }

    #[test]
    fn wind_from_north_blows_south() {
        let w = SteadyWind::new(10.0, 0.0, WindProfile::Uniform);
        let v = w.ned_mps(100.0);
        assert!((v.x + 10.0).abs() < 1e-12 && v.y.abs() < 1e-12);
    }

    #[test]
    fn profiles() {
        let p = SteadyWind::new(
            10.0,
            270.0,
            WindProfile::PowerLaw {
                exponent: 1.0 / 7.0,
                ref_height_agl_m: 10.0,
            },
        );
        assert!((p.speed_at_mps(10.0) - 10.0).abs() < 1e-12);
        assert!((p.speed_at_mps(1280.0) - 20.0).abs() < 1e-9); // 128^(1/7) = 2
        let l = SteadyWind::new(
            10.0,
            270.0,
            WindProfile::Log {
                roughness_m: 0.1,
                ref_height_agl_m: 10.0,
            },
        );
        assert!((l.speed_at_mps(100.0) - 15.0).abs() < 1e-9); // ln(1000)/ln(100) = 1.5
    }

    /// Textbook E6B case: course 090°, TAS 100 kt, wind from 180° at 20 kt:
    /// WCA = asin(20·sin(90°)/100) = 11.54° to the right (heading 101.5°), GS = 100·cos(11.54°) = 98.0 kt.
    #[test]
    fn wind_triangle_textbook() {
        let wind = SteadyWind::new(20.0, 180.0, WindProfile::Uniform).ned_mps(0.0);
        let (hdg, gs, wca) = wind_triangle(90f64.to_radians(), 100.0, &wind).unwrap();
        assert!(
            (wca.to_degrees() - 11.537).abs() < 0.01,
            "{}",
            wca.to_degrees()
        );
        assert!((hdg.to_degrees() - 101.537).abs() < 0.01);
        assert!((gs - 97.98).abs() < 0.01);
        // headwind: no correction, GS = TAS − WS
        let head = SteadyWind::new(20.0, 90.0, WindProfile::Uniform).ned_mps(0.0);
        let (_, gs, wca) = wind_triangle(90f64.to_radians(), 100.0, &head).unwrap();
        assert!(wca.abs() < 1e-12 && (gs - 80.0).abs() < 1e-9);
        // too strong a crosswind
        let strong = SteadyWind::new(120.0, 180.0, WindProfile::Uniform).ned_mps(0.0);
        assert!(wind_triangle(90f64.to_radians(), 100.0, &strong).is_none());
    }
}
