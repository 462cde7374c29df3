//! Point-mass dynamics over a spherical, non-rotating Earth, in the local East-North-Up frame
//! that moves with the vehicle (latitude φ, longitude λ, altitude h, ground velocity v_ENU):
//!
//! ```text
//! φ̇ = v_n/(R+h),   λ̇ = v_e/((R+h)·cos φ),   ḣ = v_u
//! v̇_e = a_e + (v_e·v_n·tan φ − v_e·v_u)/(R+h)
//! v̇_n = a_n − (v_e²·tan φ + v_n·v_u)/(R+h)
//! v̇_u = a_u + (v_e² + v_n²)/(R+h) − g0·(R/(R+h))²
//! ```
//! with `a = (T + D)/m` the specific thrust and drag (D = −½ρ·f·|V_air|·V_air, V_air = v − wind).
//! The transport terms make inertial motion exact: with no thrust or drag the specific energy
//! ½|v|² − g0·R²/(R+h) is conserved (a test checks it).

use crate::frames::sphere::EARTH_MEAN_RADIUS_M as EARTH_RADIUS_M;
use crate::integrate::rk4_array;
use crate::units::G0_MPS2;

/// The six states.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PointMass {
    pub lat_rad: f64,
    pub lon_rad: f64,
    pub alt_msl_m: f64,
    pub vel_enu_mps: [f64; 3],
}

impl PointMass {
    fn to_array(self) -> [f64; 6] {
        let v = self.vel_enu_mps;
        [self.lat_rad, self.lon_rad, self.alt_msl_m, v[0], v[1], v[2]]
    }
    fn from_array(a: &[f64; 6]) -> Self {
        Self {
            lat_rad: a[0],
            lon_rad: a[1],
            alt_msl_m: a[2],
            vel_enu_mps: [a[3], a[4], a[5]],
        }
    }
    pub fn is_finite(&self) -> bool {
        self.to_array().iter().all(|v| v.is_finite())
    }
}

/// Gravity at altitude (inverse square from the mean-radius sphere), m/s².
pub fn gravity_mps2(alt_msl_m: f64) -> f64 {
    let r = EARTH_RADIUS_M / (EARTH_RADIUS_M + alt_msl_m);
    G0_MPS2 * r * r
}

/// Transport (frame-rotation) accelerations of the moving ENU frame, m/s².
pub fn transport_mps2(x: &PointMass) -> [f64; 3] {
    let [ve, vn, vu] = x.vel_enu_mps;
    let rh = EARTH_RADIUS_M + x.alt_msl_m;
    let t = x.lat_rad.tan();
    [
        (ve * vn * t - ve * vu) / rh,
        -(ve * ve * t + vn * vu) / rh,
        (ve * ve + vn * vn) / rh,
    ]
}

/// The environment the derivative needs: air density by altitude and the wind (ENU).
pub trait Air {
    fn density_kg_m3(&self, alt_msl_m: f64) -> f64;
    fn wind_enu_mps(&self, alt_msl_m: f64) -> [f64; 3];
}

/// Parasite drag force D = −½ρ·f·|V_air|·V_air, N (ENU).
pub fn drag_enu_n(x: &PointMass, air: &dyn Air, flat_plate_m2: f64) -> [f64; 3] {
    let w = air.wind_enu_mps(x.alt_msl_m);
    let va = [
        x.vel_enu_mps[0] - w[0],
        x.vel_enu_mps[1] - w[1],
        x.vel_enu_mps[2] - w[2],
    ];
    let speed = (va[0] * va[0] + va[1] * va[1] + va[2] * va[2]).sqrt();
    let k = -0.5 * air.density_kg_m3(x.alt_msl_m) * flat_plate_m2 * speed;
    [k * va[0], k * va[1], k * va[2]]
}

fn derivative(
    x: &PointMass,
    thrust_enu_n: [f64; 3],
    mass_kg: f64,
    air: &dyn Air,
    flat_plate_m2: f64,
) -> [f64; 6] {
    let rh = EARTH_RADIUS_M + x.alt_msl_m;
    let [ve, vn, vu] = x.vel_enu_mps;
    let d = drag_enu_n(x, air, flat_plate_m2);
    let c = transport_mps2(x);
    let g = gravity_mps2(x.alt_msl_m);
    [
        vn / rh,
        ve / (rh * x.lat_rad.cos()),
        vu,
        (thrust_enu_n[0] + d[0]) / mass_kg + c[0],
        (thrust_enu_n[1] + d[1]) / mass_kg + c[1],
        (thrust_enu_n[2] + d[2]) / mass_kg + c[2] - g,
    ]
}

/// One RK4 step with the thrust held constant over the step.
pub fn step(
    x: &PointMass,
    dt_s: f64,
    thrust_enu_n: [f64; 3],
    mass_kg: f64,
    air: &dyn Air,
    flat_plate_m2: f64,
) -> PointMass {
    let y = rk4_array(&x.to_array(), dt_s, |a| {
        derivative(
            &PointMass::from_array(a),
            thrust_enu_n,
            mass_kg,
            air,
            flat_plate_m2,
        )
    });
    PointMass::from_array(&y)
}

/// The thrust that gives ground acceleration `accel_enu` now: T = m·(a − g − c) − D, N (ENU).
pub fn thrust_for_accel(
    x: &PointMass,
    accel_enu_mps2: [f64; 3],
    mass_kg: f64,
    air: &dyn Air,
    flat_plate_m2: f64,
) -> [f64; 3] {
    let d = drag_enu_n(x, air, flat_plate_m2);
    let c = transport_mps2(x);
    let g = gravity_mps2(x.alt_msl_m);
    [
        mass_kg * (accel_enu_mps2[0] - c[0]) - d[0],
        mass_kg * (accel_enu_mps2[1] - c[1]) - d[1],
        mass_kg * (accel_enu_mps2[2] - c[2] + g) - d[2],
    ]
}

/// Thrust magnitude, tip-path-plane pitch (nose down +) and bank (right down +) of a thrust
/// vector for a vehicle heading `heading_rad` (from north). Returns (T, pitch, bank).
pub fn tpp_controls(thrust_enu_n: [f64; 3], heading_rad: f64) -> (f64, f64, f64) {
    let (s, c) = heading_rad.sin_cos();
    let fwd = thrust_enu_n[0] * s + thrust_enu_n[1] * c;
    let right = thrust_enu_n[0] * c - thrust_enu_n[1] * s;
    let up = thrust_enu_n[2];
    let t = (fwd * fwd + right * right + up * up).sqrt();
    let pitch = fwd.atan2(up);
    let bank = right.atan2((fwd * fwd + up * up).sqrt());
    (t, pitch, bank)
}

/// The thrust vector of (T, pitch, bank) at `heading_rad` (inverse of [`tpp_controls`]).
pub fn thrust_from_controls(t_n: f64, pitch_rad: f64, bank_rad: f64, heading_rad: f64) -> [f64; 3] {
    let (s, c) = heading_rad.sin_cos();
    let right = t_n * bank_rad.sin();
    let fu = t_n * bank_rad.cos();
    let fwd = fu * pitch_rad.sin();
    let up = fu * pitch_rad.cos();
    [fwd * s + right * c, fwd * c - right * s, up]
}

#[cfg(test)]
mod tests {
    use super::*;

    struct Vacuum;
    impl Air for Vacuum {
        fn density_kg_m3(&self, _: f64) -> f64 {
            0.0
        }
        fn wind_enu_mps(&self, _: f64) -> [f64; 3] {
            [0.0; 3]
        }
    }

    /// Ballistic flight in vacuum over the non-rotating sphere conserves the specific energy
    /// ½v² − g0·R²/(R+h) (a check of the transport terms and the gravity law).
    #[test]
    fn ballistic_energy_is_conserved() {
        let mut x = PointMass {
            lat_rad: 0.6,
            lon_rad: -2.1,
            alt_msl_m: 1000.0,
            vel_enu_mps: [250.0, -180.0, 60.0],
        };
        let e = |x: &PointMass| {
            let v = x.vel_enu_mps;
            0.5 * (v[0] * v[0] + v[1] * v[1] + v[2] * v[2])
                - G0_MPS2 * EARTH_RADIUS_M * EARTH_RADIUS_M / (EARTH_RADIUS_M + x.alt_msl_m)
        };
        let e0 = e(&x);
        for _ in 0..600 {
            x = step(&x, 0.05, [0.0; 3], 1.0, &Vacuum, 0.0);
        }
        assert!((e(&x) - e0).abs() < 1e-6 * e0.abs(), "{} {}", e(&x), e0);
        // and the horizontal motion is on a great circle through the start: the along-track
        // angular momentum direction r × v stays fixed (checked via the heading change of a
        // level eastward shot at the equator: it stays eastward)
        let mut y = PointMass {
            lat_rad: 0.0,
            lon_rad: 0.0,
            alt_msl_m: 0.0,
            vel_enu_mps: [100.0, 0.0, 0.0],
        };
        let hold = |y: &PointMass| {
            let g = gravity_mps2(y.alt_msl_m);
            let c = transport_mps2(y);
            [0.0, -c[1], g - c[2]]
        };
        for _ in 0..1000 {
            let t = hold(&y);
            y = step(&y, 0.1, t, 1.0, &Vacuum, 0.0);
        }
        assert!(y.lat_rad.abs() < 1e-9 && y.vel_enu_mps[1].abs() < 1e-6);
        assert!((y.lon_rad - 10_000.0 / EARTH_RADIUS_M).abs() < 1e-6);
    }

    #[test]
    fn controls_round_trip() {
        let t = [1200.0, -800.0, 28_000.0];
        for h in [0.0, 0.7, -2.5] {
            let (m, p, b) = tpp_controls(t, h);
            let back = thrust_from_controls(m, p, b, h);
            for i in 0..3 {
                assert!((back[i] - t[i]).abs() < 1e-8);
            }
        }
        // thrust tilted towards the heading is a nose-down pitch, no bank
        let (_, p, b) = tpp_controls([0.0, 1000.0, 10_000.0], 0.0);
        assert!((p - 0.1f64.atan()).abs() < 1e-12 && b.abs() < 1e-12);
    }
}
