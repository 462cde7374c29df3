//! Fixed-wing coefficient aerodynamics from stability and control derivatives.
//!
//! `CL = CL0 + CLα·α + CLδe·δe + (CLq + CLα̇)·q̂`, `CD = CD0 + K·CL²` (+ |β| and |δe| drag),
//! `CY = CYβ·β + CYp·p̂ + CYr·r̂ + CYδa·δa + CYδr·δr`,
//! `Cl = Clβ·β + Clp·p̂ + Clr·r̂ + Clδa·δa + Clδr·δr`,
//! `Cm = Cm0 + Cmα·α + (Cmq + Cmα̇)·q̂ + Cmδe·δe`,
//! `Cn = Cnβ·β + Cnp·p̂ + Cnr·r̂ + Cnδa·δa + Cnδr·δr`,
//! with `p̂ = p·b/2V`, `q̂ = q·c̄/2V`, `r̂ = r·b/2V`. The α̇ terms are folded into the pitch-rate
//! terms (α̇ ≈ q in the short-period approximation), which keeps the force model explicit.
//! Forces are computed in wind axes and rotated to body axes; moments are about the CG in body axes.
//! Sign conventions: δe > 0 trailing edge down (nose down, Cmδe < 0); δa > 0 rolls right
//! (Clδa > 0); δr > 0 yaws nose left (Cnδr < 0), as in Etkin & Reid with the aileron sign flipped.
//! The propeller thrust acts along body x through the CG; its reaction torque rolls the aircraft.

use crate::rigid_body::Wrench;
use nalgebra::Vector3;
use serde::Deserialize;

/// Airframe data file (`assets/aircraft/<name>/airframe.toml`).
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AirframeParams {
    pub mass: MassParams,
    pub geometry: GeometryParams,
    pub aero: AeroCoefficients,
    pub limits: ControlLimits,
}

#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MassParams {
    pub mass_kg: f64,
    pub empty_mass_kg: f64,
    pub ixx_kg_m2: f64,
    pub iyy_kg_m2: f64,
    pub izz_kg_m2: f64,
    pub ixz_kg_m2: f64,
}

#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GeometryParams {
    pub wing_area_m2: f64,
    pub span_m: f64,
    pub mean_chord_m: f64,
}

/// Stability and control derivatives, per radian.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AeroCoefficients {
    pub cd0: f64,
    pub k_induced: f64,
    pub cd_beta: f64,
    pub cd_de: f64,
    pub cl0: f64,
    pub cl_alpha: f64,
    pub cl_q: f64,
    pub cl_alphadot: f64,
    pub cl_de: f64,
    pub cl_max: f64,
    pub cy_beta: f64,
    pub cy_p: f64,
    pub cy_r: f64,
    pub cy_da: f64,
    pub cy_dr: f64,
    pub croll_beta: f64,
    pub croll_p: f64,
    pub croll_r: f64,
    pub croll_da: f64,
    pub croll_dr: f64,
    pub cm0: f64,
    pub cm_alpha: f64,
    pub cm_q: f64,
    pub cm_alphadot: f64,
    pub cm_de: f64,
    pub cn_beta: f64,
    pub cn_p: f64,
    pub cn_r: f64,
    pub cn_da: f64,
    pub cn_dr: f64,
}

/// Largest magnitude accepted for an aerodynamic coefficient.
pub const AERO_COEFFICIENT_LIMIT: f64 = 200.0;

/// Control surface deflection limits, degrees (negative, positive).
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ControlLimits {
    pub elevator_deg: [f64; 2],
    pub aileron_deg: [f64; 2],
    pub rudder_deg: [f64; 2],
    /// Angle of attack beyond which the linear model is not trusted (stall), degrees.
    pub alpha_max_deg: f64,
}

/// Surface deflections, rad, and throttle (0–1).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Controls {
    pub elevator_rad: f64,
    pub aileron_rad: f64,
    pub rudder_rad: f64,
    pub throttle: f64,
}

/// Aerodynamic state seen by the airframe.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AeroInput {
    /// Velocity relative to the air, body axes, m/s.
    pub vel_air_body_mps: Vector3<f64>,
    /// Body rates, rad/s.
    pub omega_body_rad_s: Vector3<f64>,
    pub rho_kg_m3: f64,
}

/// Coefficients and forces at one evaluation (for recording and tests).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct AeroOutput {
    pub alpha_rad: f64,
    pub beta_rad: f64,
    pub cl: f64,
    pub cd: f64,
    pub lift_n: f64,
    pub drag_n: f64,
    pub wrench: Wrench,
}

impl AirframeParams {
    /// Aerodynamic forces and moments (body axes, about the CG); thrust is added separately.
    pub fn aero(&self, input: &AeroInput, c: &Controls) -> AeroOutput {
        let g = &self.geometry;
        let a = &self.aero;
        let v = input.vel_air_body_mps;
        let vt = v.norm().max(1e-3);
        let alpha = v.z.atan2(v.x);
        let beta = (v.y / vt).clamp(-1.0, 1.0).asin();
        let qbar = 0.5 * input.rho_kg_m3 * vt * vt;
        let (p, q, r) = (
            input.omega_body_rad_s.x,
            input.omega_body_rad_s.y,
            input.omega_body_rad_s.z,
        );
        let ph = p * g.span_m / (2.0 * vt);
        let qh = q * g.mean_chord_m / (2.0 * vt);
        let rh = r * g.span_m / (2.0 * vt);
        let cl =
            a.cl0 + a.cl_alpha * alpha + a.cl_de * c.elevator_rad + (a.cl_q + a.cl_alphadot) * qh;
        let cd =
            a.cd0 + a.k_induced * cl * cl + a.cd_beta * beta.abs() + a.cd_de * c.elevator_rad.abs();
        let cy = a.cy_beta * beta
            + a.cy_p * ph
            + a.cy_r * rh
            + a.cy_da * c.aileron_rad
            + a.cy_dr * c.rudder_rad;
        let croll = a.croll_beta * beta
            + a.croll_p * ph
            + a.croll_r * rh
            + a.croll_da * c.aileron_rad
            + a.croll_dr * c.rudder_rad;
        let cm =
            a.cm0 + a.cm_alpha * alpha + (a.cm_q + a.cm_alphadot) * qh + a.cm_de * c.elevator_rad;
        let cn = a.cn_beta * beta
            + a.cn_p * ph
            + a.cn_r * rh
            + a.cn_da * c.aileron_rad
            + a.cn_dr * c.rudder_rad;
        let s = g.wing_area_m2;
        let (lift, drag, side) = (qbar * s * cl, qbar * s * cd, qbar * s * cy);
        // wind → body: F_body = R(α, β)·[−D, Y, −L]
        let (sa, ca) = alpha.sin_cos();
        let (sb, cb) = beta.sin_cos();
        let fx = ca * cb * (-drag) - ca * sb * side + sa * lift;
        let fy = sb * (-drag) + cb * side;
        let fz = sa * cb * (-drag) - sa * sb * side - ca * lift;
        let moment = Vector3::new(
            qbar * s * g.span_m * croll,
            qbar * s * g.mean_chord_m * cm,
            qbar * s * g.span_m * cn,
        );
        AeroOutput {
            alpha_rad: alpha,
            beta_rad: beta,
            cl,
            cd,
            lift_n: lift,
            drag_n: drag,
            wrench: Wrench {
                force_body_n: Vector3::new(fx, fy, fz),
                moment_body_nm: moment,
            },
        }
    }

    /// Surface limits in radians as (min, max) for elevator, aileron, rudder.
    pub fn surface_limits_rad(&self) -> [(f64, f64); 3] {
        let l = &self.limits;
        let r = |x: [f64; 2]| (x[0].to_radians(), x[1].to_radians());
        [r(l.elevator_deg), r(l.aileron_deg), r(l.rudder_deg)]
    }

    /// Check parameters are physically sensible; the first problem names the field.
    pub fn validate(&self) -> Result<(), (String, String)> {
        let pos = |name: &str, v: f64| {
            if v.is_finite() && v > 0.0 {
                Ok(())
            } else {
                Err((name.to_owned(), format!("must be > 0, got {v}")))
            }
        };
        pos("mass.mass_kg", self.mass.mass_kg)?;
        pos("mass.ixx_kg_m2", self.mass.ixx_kg_m2)?;
        pos("mass.iyy_kg_m2", self.mass.iyy_kg_m2)?;
        pos("mass.izz_kg_m2", self.mass.izz_kg_m2)?;
        pos("geometry.wing_area_m2", self.geometry.wing_area_m2)?;
        pos("geometry.span_m", self.geometry.span_m)?;
        pos("geometry.mean_chord_m", self.geometry.mean_chord_m)?;
        let a = &self.aero;
        // Stability and control derivatives of aircraft are of order 0.001–50 (per rad, or
        // nondimensional); beyond ±AERO_COEFFICIENT_LIMIT the linear model means nothing and
        // trim and integration only overflow (issue 14: cl_alpha = 2³² diverged in 0.05 s).
        for (name, v) in [
            ("cd0", a.cd0),
            ("k_induced", a.k_induced),
            ("cd_beta", a.cd_beta),
            ("cd_de", a.cd_de),
            ("cl0", a.cl0),
            ("cl_alpha", a.cl_alpha),
            ("cl_q", a.cl_q),
            ("cl_alphadot", a.cl_alphadot),
            ("cl_de", a.cl_de),
            ("cl_max", a.cl_max),
            ("cy_beta", a.cy_beta),
            ("cy_p", a.cy_p),
            ("cy_r", a.cy_r),
            ("cy_da", a.cy_da),
            ("cy_dr", a.cy_dr),
            ("croll_beta", a.croll_beta),
            ("croll_p", a.croll_p),
            ("croll_r", a.croll_r),
            ("croll_da", a.croll_da),
            ("croll_dr", a.croll_dr),
            ("cm0", a.cm0),
            ("cm_alpha", a.cm_alpha),
            ("cm_q", a.cm_q),
            ("cm_alphadot", a.cm_alphadot),
            ("cm_de", a.cm_de),
            ("cn_beta", a.cn_beta),
            ("cn_p", a.cn_p),
            ("cn_r", a.cn_r),
            ("cn_da", a.cn_da),
            ("cn_dr", a.cn_dr),
        ] {
            if !(v.is_finite() && v.abs() <= AERO_COEFFICIENT_LIMIT) {
                return Err((
                    format!("aero.{name}"),
                    format!(
                        "{} is outside ±{AERO_COEFFICIENT_LIMIT} (a stability or control \
                         derivative, per rad or nondimensional)",
                        crate::units::number_text(v)
                    ),
                ));
            }
        }
        pos("aero.cl_alpha", self.aero.cl_alpha)?;
        pos("aero.cd0", self.aero.cd0)?;
        pos("aero.k_induced", self.aero.k_induced)?;
        if self.aero.cm_alpha >= 0.0 {
            return Err((
                "aero.cm_alpha".into(),
                "must be negative (statically stable airframe)".into(),
            ));
        }
        if self.aero.cm_de >= 0.0 {
            return Err((
                "aero.cm_de".into(),
                "must be negative (δe > 0 is trailing edge down)".into(),
            ));
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    #[test]
    fn absurd_aerodynamic_coefficients_are_refused_by_name() {
        let af = crate::test_support::velis_airframe();
        assert_eq!(af.validate(), Ok(()));
        let mut bad = af.clone();
        bad.aero.cl_alpha = 4_294_967_296.0;
        let (field, msg) = bad.validate().unwrap_err();
        assert_eq!(field, "aero.cl_alpha");
        assert!(msg.contains("4.294967296e9 is outside ±200"), "{msg}");
        let mut bad = af;
        bad.aero.cn_r = f64::NAN;
        assert_eq!(bad.validate().unwrap_err().0, "aero.cn_r");
    }
}
