//! Quasi-steady flight mechanics of a segment: required thrust and propulsor shaft power for
//! wing-borne flight (drag polar), rotor-borne flight (propeller map at the axial inflow) and
//! transitions, and the wind triangle.

use crate::powertrain::hybrid::PropellerModel;
use crate::units::G0_MPS2;

/// What the airframe needs this tick.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct FlightPower {
    /// Useful (thrust × airspeed along the flight path, or rotor thrust × climb rate) power, W.
    pub thrust_power_w: f64,
    /// Total propulsor shaft power, W.
    pub shaft_w: f64,
    /// Propulsor shaft speed, rad/s.
    pub shaft_omega_rad_s: f64,
    pub thrust_n: f64,
    pub cl: f64,
    pub drag_n: f64,
    /// Propulsors sharing the shaft power.
    pub propulsors: u32,
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Airframe {
    pub wing_area_m2: f64,
    pub cd0: f64,
    pub k: f64,
    pub cl_max: f64,
}

impl Airframe {
    /// Lift-to-drag ratio at a lift coefficient.
    pub fn l_over_d(&self, cl: f64) -> f64 {
        cl / (self.cd0 + self.k * cl * cl)
    }
    /// Maximum L/D = 1/(2·sqrt(cd0·k)).
    pub fn max_l_over_d(&self) -> f64 {
        0.5 / (self.cd0 * self.k).sqrt()
    }
}

/// Shaft power for a thrust shared by `n` propulsors at axial speed `v_axial`.
fn propulsor_power(
    prop: &PropellerModel,
    prop_eff_override: Option<f64>,
    thrust_n: f64,
    n: u32,
    v_axial_mps: f64,
    rho: f64,
) -> Result<(f64, f64), String> {
    if thrust_n <= 0.0 {
        return Ok((0.0, 0.0));
    }
    match prop {
        PropellerModel::Constant { efficiency, rpm } => {
            if v_axial_mps <= 0.0 {
                return Err(
                    "rotor-borne flight needs a propeller map (CT/CP vs J), not a constant efficiency"
                        .into(),
                );
            }
            let eta = prop_eff_override.unwrap_or(*efficiency);
            Ok((
                thrust_n * v_axial_mps / eta,
                crate::units::rpm_to_rad_s(*rpm),
            ))
        }
        PropellerModel::Map { map } => {
            let per = thrust_n / n.max(1) as f64;
            let op = map
                .solve_for_thrust(per, v_axial_mps, rho)
                .ok_or_else(|| format!("the propeller map cannot give {per:.1} N"))?;
            Ok((op.shaft_w * n as f64, op.omega_rad_s))
        }
    }
}

/// Inputs of one tick's flight condition.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Condition {
    pub mass_kg: f64,
    pub rho_kg_m3: f64,
    pub tas_mps: f64,
    /// Rate of climb, m/s (negative descending).
    pub climb_rate_mps: f64,
    /// Along-path acceleration (transitions), m/s².
    pub accel_mps2: f64,
    pub rotor_borne: bool,
    pub transition: bool,
}

/// Required power for a condition.
pub fn required_power(
    af: &Airframe,
    prop: &PropellerModel,
    prop_eff_override: Option<f64>,
    cruise_propulsors: u32,
    lift_rotors: u32,
    c: &Condition,
) -> Result<FlightPower, String> {
    let w = c.mass_kg * G0_MPS2;
    let q = 0.5 * c.rho_kg_m3 * c.tas_mps * c.tas_mps;
    if c.rotor_borne || c.transition {
        if lift_rotors == 0 {
            return Err("this aircraft has no lift rotors for rotor-borne flight".into());
        }
        let (lift_wing, drag) = if c.tas_mps > 0.0 {
            let cl = (w / (q * af.wing_area_m2)).min(af.cl_max);
            let l = q * af.wing_area_m2 * cl;
            (l, q * af.wing_area_m2 * (af.cd0 + af.k * cl * cl))
        } else {
            (0.0, 0.0)
        };
        let t_vert = (w - lift_wing).max(0.0);
        let t_horiz = drag + c.mass_kg * c.accel_mps2;
        let thrust = (t_vert * t_vert + t_horiz * t_horiz).sqrt();
        // Axial inflow: the climb rate in vertical flight (descents treated as hover, a
        // conservative choice: no windmilling credit); edgewise flight treated as static.
        let v_axial = if c.rotor_borne {
            c.climb_rate_mps.max(0.0)
        } else {
            0.0
        };
        let (shaft, omega) =
            propulsor_power(prop, None, thrust, lift_rotors, v_axial, c.rho_kg_m3)?;
        let useful = (t_vert * c.climb_rate_mps).max(0.0) + (t_horiz * c.tas_mps).max(0.0);
        return Ok(FlightPower {
            thrust_power_w: useful.min(shaft),
            shaft_w: shaft,
            shaft_omega_rad_s: omega,
            thrust_n: thrust,
            cl: if q > 0.0 {
                lift_wing / (q * af.wing_area_m2)
            } else {
                0.0
            },
            drag_n: drag,
            propulsors: lift_rotors,
        });
    }
    if c.tas_mps <= 0.0 {
        return Err("wing-borne flight needs a positive airspeed".into());
    }
    let sin_g = (c.climb_rate_mps / c.tas_mps).clamp(-1.0, 1.0);
    let cos_g = (1.0 - sin_g * sin_g).sqrt();
    let cl = w * cos_g / (q * af.wing_area_m2);
    if cl > af.cl_max {
        return Err(format!(
            "CL {cl:.2} exceeds CL_max {:.2} at {:.1} m/s TAS (below stall speed)",
            af.cl_max, c.tas_mps
        ));
    }
    let drag = q * af.wing_area_m2 * (af.cd0 + af.k * cl * cl);
    let thrust = drag + w * sin_g + c.mass_kg * c.accel_mps2;
    let thrust_power = (thrust * c.tas_mps).max(0.0);
    let (shaft, omega) = propulsor_power(
        prop,
        prop_eff_override,
        thrust,
        cruise_propulsors,
        c.tas_mps,
        c.rho_kg_m3,
    )?;
    Ok(FlightPower {
        thrust_power_w: thrust_power,
        shaft_w: shaft,
        shaft_omega_rad_s: omega,
        thrust_n: thrust.max(0.0),
        cl,
        drag_n: drag,
        propulsors: cruise_propulsors,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn level_flight_at_best_lift_to_drag() {
        let af = Airframe {
            wing_area_m2: 14.1,
            cd0: 0.0127,
            k: 0.0248,
            cl_max: 1.4,
        };
        let cl_star = (af.cd0 / af.k).sqrt();
        let (m, rho) = (950.0, 1.225);
        let v = (2.0 * m * G0_MPS2 / (rho * af.wing_area_m2 * cl_star)).sqrt();
        let prop = PropellerModel::Constant {
            efficiency: 0.9,
            rpm: 2000.0,
        };
        let c = Condition {
            mass_kg: m,
            rho_kg_m3: rho,
            tas_mps: v,
            climb_rate_mps: 0.0,
            accel_mps2: 0.0,
            rotor_borne: false,
            transition: false,
        };
        let fp = required_power(&af, &prop, None, 1, 0, &c).unwrap();
        // D = W / (L/D)max
        let d = m * G0_MPS2 / af.max_l_over_d();
        assert!((fp.drag_n - d).abs() < 1e-9 * d);
        assert!((fp.shaft_w - d * v / 0.9).abs() < 1e-6 * fp.shaft_w);
    }
}
