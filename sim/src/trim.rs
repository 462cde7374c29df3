//! Trim of the fixed-wing aircraft for a segment: find the attitude and controls that zero the
//! body-axis accelerations (u̇ v̇ ẇ ṗ q̇ ṙ) at a requested airspeed, flight-path angle and turn.
//!
//! Formulation (Stevens & Lewis, *Aircraft Control and Simulation*, §3.6): unknowns
//! `x = [α, δe, δT | γ, β | φ | ψ̇, δa, δr]`; θ follows from the flight-path constraint
//! `sin γ = a·sin θ − b·cos θ` (a = cos α cos β, b = sin φ sin β + cos φ sin α cos β), body rates
//! from the turn kinematics `p = −ψ̇·sin θ, q = ψ̇·sin φ·cos θ, r = ψ̇·cos φ·cos θ`.
//! Straight flight holds the wings level (φ = 0) and solves sideslip β (the propeller's torque
//! reaction needs a little aileron and sideslip); turns are coordinated (β = 0) and solve the bank
//! angle, or the turn rate when the bank is given.
//! The scaled residuals are minimised with argmin's BFGS (More–Thuente line search, central
//! finite-difference gradients), falling back to Nelder–Mead from the BFGS point if needed.
//! After convergence the solution is checked against the throttle range, the surface limits and
//! the stall angle; a segment that cannot be trimmed gets an error that says why.

use crate::airframe::fixed_wing::{AeroInput, AirframeParams, Controls};
use crate::rigid_body::{MassProperties, RigidBodyDerivative, RigidBodyState, Wrench};
use argmin::core::{CostFunction, Error as ArgminError, Executor, Gradient, State};
use argmin::solver::linesearch::MoreThuenteLineSearch;
use argmin::solver::neldermead::NelderMead;
use argmin::solver::quasinewton::BFGS;
use nalgebra::Vector3;

/// Thrust and shaft torque of the propulsion for a throttle at a flight condition.
pub trait Propulsion {
    /// (thrust along body x, N; shaft torque, N·m) at `throttle` (0–1), true airspeed and density.
    fn thrust_torque(&self, throttle: f64, tas_mps: f64, rho_kg_m3: f64) -> (f64, f64);
}

/// The aircraft as the trim and the simulation see it.
pub struct FixedWingPlant<'a> {
    pub airframe: &'a AirframeParams,
    pub mass: &'a MassProperties,
    pub propulsion: &'a dyn Propulsion,
    pub gravity_mps2: f64,
}

impl FixedWingPlant<'_> {
    /// Total external wrench (aero + thrust + propeller torque reaction), body axes.
    pub fn wrench(&self, state: &RigidBodyState, controls: &Controls, rho_kg_m3: f64) -> Wrench {
        let aero = self.airframe.aero(
            &AeroInput {
                vel_air_body_mps: state.vel_body_mps,
                omega_body_rad_s: state.omega_body_rad_s,
                rho_kg_m3,
            },
            controls,
        );
        let (thrust, torque) =
            self.propulsion
                .thrust_torque(controls.throttle, state.tas_mps(), rho_kg_m3);
        // The propeller turns clockwise seen from behind (positive about body x); its reaction on
        // the airframe is −torque about x.
        aero.wrench
            + Wrench {
                force_body_n: Vector3::new(thrust, 0.0, 0.0),
                moment_body_nm: Vector3::new(-torque, 0.0, 0.0),
            }
    }

    pub fn derivative(
        &self,
        state: &RigidBodyState,
        controls: &Controls,
        rho_kg_m3: f64,
        wind_ned_mps: &Vector3<f64>,
    ) -> RigidBodyDerivative {
        let w = self.wrench(state, controls, rho_kg_m3);
        state.derivative(self.mass, &w, self.gravity_mps2, wind_ned_mps)
    }
}

/// Longitudinal requirement.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Longitudinal {
    /// Flight-path angle (air-relative), rad; throttle is solved.
    FlightPath { gamma_rad: f64 },
    /// Throttle fixed (power setting or idle); flight-path angle is solved.
    Throttle { throttle: f64 },
}

/// Lateral requirement.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Lateral {
    Straight,
    /// Coordinated turn at a rate of turn, rad/s (positive to the right).
    TurnRate {
        rate_rad_s: f64,
    },
    /// Coordinated turn at a bank angle, rad (positive right).
    Bank {
        phi_rad: f64,
    },
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrimRequest {
    pub tas_mps: f64,
    pub rho_kg_m3: f64,
    pub heading_rad: f64,
    pub longitudinal: Longitudinal,
    pub lateral: Lateral,
    /// Maximum throttle the segment may use (max continuous or take-off).
    pub throttle_max: f64,
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrimPoint {
    /// Trimmed state (position zero: the caller places it).
    pub state: RigidBodyState,
    pub controls: Controls,
    pub gamma_rad: f64,
    pub turn_rate_rad_s: f64,
    /// Largest remaining scaled acceleration residual.
    pub residual: f64,
}

impl TrimPoint {
    pub fn alpha_rad(&self) -> f64 {
        self.state.alpha_rad()
    }
    pub fn theta_rad(&self) -> f64 {
        self.state.euler_rad.y
    }
    pub fn phi_rad(&self) -> f64 {
        self.state.euler_rad.x
    }
}

#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum TrimError {
    #[error(
        "needs {needed:.2} throttle but at most {max:.2} is available: the requested climb is beyond the power available"
    )]
    ThrottleAbove { needed: f64, max: f64 },
    #[error(
        "needs negative throttle ({needed:.2}): descend more steeply, or fly this segment at idle"
    )]
    ThrottleBelow { needed: f64 },
    #[error(
        "needs angle of attack {alpha_deg:.1}° beyond the stall angle {max_deg:.1}°: fly faster"
    )]
    Stall { alpha_deg: f64, max_deg: f64 },
    #[error(
        "needs {surface} deflection {needed_deg:.1}° outside its {min_deg:.0}…{max_deg:.0}° range"
    )]
    SurfaceLimit {
        surface: &'static str,
        needed_deg: f64,
        min_deg: f64,
        max_deg: f64,
    },
    #[error("needs a flight-path angle of {gamma_deg:.1}°, too steep to be a trim")]
    Steep { gamma_deg: f64 },
    #[error(
        "the trim did not converge (residual {residual:.2e}); the condition is probably not flyable"
    )]
    NotConverged { residual: f64 },
}

struct Problem<'a, 'b> {
    plant: &'a FixedWingPlant<'b>,
    req: TrimRequest,
}

impl Problem<'_, '_> {
    /// Unknowns → state and controls.
    fn build(&self, x: &[f64]) -> (RigidBodyState, Controls, f64, f64) {
        let r = &self.req;
        let (alpha, de, lon, lat, da, dr) = (x[0], x[1], x[2], x[3], x[4], x[5]);
        let (throttle, gamma) = match r.longitudinal {
            Longitudinal::FlightPath { gamma_rad } => (lon, gamma_rad),
            Longitudinal::Throttle { throttle } => (throttle, lon),
        };
        let (beta, phi, psidot) = match r.lateral {
            Lateral::Straight => (lat, 0.0, 0.0),
            Lateral::TurnRate { rate_rad_s } => (0.0, lat, rate_rad_s),
            Lateral::Bank { phi_rad } => (0.0, phi_rad, lat),
        };
        let (sa, ca) = alpha.sin_cos();
        let (sb, cb) = beta.sin_cos();
        let (sp, cp) = phi.sin_cos();
        let a = ca * cb;
        let b = sp * sb + cp * sa * cb;
        let sg = gamma.sin();
        let disc = (a * a - sg * sg + b * b).max(0.0);
        let theta = ((a * b + sg * disc.sqrt()) / (a * a - sg * sg)).atan();
        let (st, ct) = theta.sin_cos();
        let v = r.tas_mps;
        let state = RigidBodyState {
            vel_body_mps: Vector3::new(v * ca * cb, v * sb, v * sa * cb),
            pos_ned_m: Vector3::zeros(),
            omega_body_rad_s: Vector3::new(-psidot * st, psidot * sp * ct, psidot * cp * ct),
            euler_rad: Vector3::new(phi, theta, r.heading_rad),
        };
        let controls = Controls {
            elevator_rad: de,
            aileron_rad: da,
            rudder_rad: dr,
            throttle,
        };
        (state, controls, gamma, psidot)
    }

    fn residuals(&self, x: &[f64]) -> [f64; 6] {
        let (state, controls, _, _) = self.build(x);
        let d = self
            .plant
            .derivative(&state, &controls, self.req.rho_kg_m3, &Vector3::zeros());
        let g = self.plant.gravity_mps2;
        [
            d.vel_body_dot.x / g,
            d.vel_body_dot.y / g,
            d.vel_body_dot.z / g,
            d.omega_body_dot.x,
            d.omega_body_dot.y,
            d.omega_body_dot.z,
        ]
    }
}

impl CostFunction for Problem<'_, '_> {
    type Param = Vec<f64>;
    type Output = f64;
    fn cost(&self, x: &Vec<f64>) -> Result<f64, ArgminError> {
        // A non-finite point (a line-search step into NaN, an overflow in the aerodynamics)
        // costs a large finite value, so the line search backs off instead of looping on NaN
        // (seen at 8,000 ft in level flight at 60 KCAS: More–Thuente never left its loop).
        let c: f64 = self.residuals(x).iter().map(|r| r * r).sum();
        Ok(if c.is_finite() && x.iter().all(|v| v.is_finite()) {
            c
        } else {
            NON_FINITE_COST
        })
    }
}

impl Gradient for Problem<'_, '_> {
    type Param = Vec<f64>;
    type Gradient = Vec<f64>;
    fn gradient(&self, x: &Vec<f64>) -> Result<Vec<f64>, ArgminError> {
        let h = 1e-7;
        let mut g = vec![0.0; x.len()];
        let mut xp = x.clone();
        for i in 0..x.len() {
            xp[i] = x[i] + h;
            let fp = self.cost(&xp)?;
            xp[i] = x[i] - h;
            let fm = self.cost(&xp)?;
            xp[i] = x[i];
            g[i] = (fp - fm) / (2.0 * h);
        }
        Ok(g)
    }
}

/// The cost of a trim point whose residuals are not finite.
const NON_FINITE_COST: f64 = 1e30;

/// Residual below which a trim is accepted (scaled: g-units and rad/s²).
pub const TRIM_TOLERANCE: f64 = 1e-6;

/// Solve a trim request.
pub fn trim(plant: &FixedWingPlant<'_>, req: &TrimRequest) -> Result<TrimPoint, TrimError> {
    let p = Problem { plant, req: *req };
    let af = plant.airframe;
    // Initial guess from lift = weight and Cm = 0.
    let qbar = 0.5 * req.rho_kg_m3 * req.tas_mps * req.tas_mps;
    let w = plant.mass.mass_kg * plant.gravity_mps2;
    let cl_req = w / (qbar * af.geometry.wing_area_m2);
    let alpha0 = ((cl_req - af.aero.cl0) / af.aero.cl_alpha).clamp(-0.1, 0.3);
    let de0 = -(af.aero.cm0 + af.aero.cm_alpha * alpha0) / af.aero.cm_de;
    let lon0 = match req.longitudinal {
        Longitudinal::FlightPath { .. } => 0.5,
        Longitudinal::Throttle { .. } => 0.0,
    };
    let lat0 = match req.lateral {
        Lateral::Straight => 0.0,
        Lateral::TurnRate { rate_rad_s } => (rate_rad_s * req.tas_mps / plant.gravity_mps2).atan(),
        Lateral::Bank { phi_rad } => plant.gravity_mps2 * phi_rad.tan() / req.tas_mps,
    };
    let x0 = vec![alpha0, de0, lon0, lat0, 0.0, 0.0];
    let mut best = x0.clone();
    let bfgs = BFGS::new(MoreThuenteLineSearch::new())
        .with_tolerance_grad(1e-14)
        .and_then(|s| s.with_tolerance_cost(1e-20));
    if let Ok(solver) = bfgs {
        let eye: Vec<Vec<f64>> = (0..6)
            .map(|i| (0..6).map(|j| if i == j { 1.0 } else { 0.0 }).collect())
            .collect();
        let res = Executor::new(Problem { plant, req: *req }, solver)
            .configure(|s| s.param(x0.clone()).inv_hessian(eye).max_iters(200))
            .run();
        if let Ok(r) = res
            && let Some(bp) = r.state().get_best_param()
        {
            best = bp.clone();
        }
    }
    let worst = |x: &[f64]| p.residuals(x).iter().fold(0.0f64, |m, r| m.max(r.abs()));
    if worst(&best) > TRIM_TOLERANCE || !best.iter().all(|v| v.is_finite()) {
        // Nelder–Mead from the best point so far (robust to a poor start).
        let start = if best.iter().all(|v| v.is_finite()) {
            best.clone()
        } else {
            x0.clone()
        };
        let mut simplex = vec![start.clone()];
        for i in 0..6 {
            let mut v = start.clone();
            v[i] += 0.05;
            simplex.push(v);
        }
        if let Ok(nm) = NelderMead::new(simplex).with_sd_tolerance(1e-18)
            && let Ok(r) = Executor::new(Problem { plant, req: *req }, nm)
                .configure(|s| s.max_iters(5000))
                .run()
            && let Some(bp) = r.state().get_best_param()
            && (worst(bp) < worst(&best) || !best.iter().all(|v| v.is_finite()))
        {
            best = bp.clone();
        }
    }
    let residual = worst(&best);
    let (state, controls, gamma, psidot) = p.build(&best);
    // Physical checks first: they explain an unreachable trim better than a residual does.
    if gamma.abs() > 40f64.to_radians() {
        return Err(TrimError::Steep {
            gamma_deg: gamma.to_degrees(),
        });
    }
    if let Longitudinal::FlightPath { .. } = req.longitudinal {
        if controls.throttle > req.throttle_max + 1e-9 {
            return Err(TrimError::ThrottleAbove {
                needed: controls.throttle,
                max: req.throttle_max,
            });
        }
        if controls.throttle < -1e-9 {
            return Err(TrimError::ThrottleBelow {
                needed: controls.throttle,
            });
        }
    }
    let alpha = state.alpha_rad();
    if alpha > af.limits.alpha_max_deg.to_radians() {
        return Err(TrimError::Stall {
            alpha_deg: alpha.to_degrees(),
            max_deg: af.limits.alpha_max_deg,
        });
    }
    let lim = af.surface_limits_rad();
    for (name, v, (lo, hi)) in [
        ("elevator", controls.elevator_rad, lim[0]),
        ("aileron", controls.aileron_rad, lim[1]),
        ("rudder", controls.rudder_rad, lim[2]),
    ] {
        if v < lo || v > hi {
            return Err(TrimError::SurfaceLimit {
                surface: name,
                needed_deg: v.to_degrees(),
                min_deg: lo.to_degrees(),
                max_deg: hi.to_degrees(),
            });
        }
    }
    if residual > TRIM_TOLERANCE || !residual.is_finite() {
        return Err(TrimError::NotConverged { residual });
    }
    Ok(TrimPoint {
        state,
        controls,
        gamma_rad: gamma,
        turn_rate_rad_s: psidot,
        residual,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::integrate::{Integrator, step_rigid_body};

    use crate::test_support::{IdealThrust, mass_of as mass, velis_airframe};

    fn plant<'a>(af: &'a AirframeParams, mass: &'a MassProperties) -> FixedWingPlant<'a> {
        FixedWingPlant {
            airframe: af,
            mass,
            propulsion: &IdealThrust,
            gravity_mps2: crate::units::G0_MPS2,
        }
    }

    /// Steady level flight by hand: with thrust along the body axis and θ = α,
    /// L + T·sin α = W and T·cos α = D, CL = CL0 + CLα·α + CLδe·δe, Cm0 + Cmα·α + Cmδe·δe = 0,
    /// CD = CD0 + K·CL². Solved here by fixed-point iteration on α, independent of the trim code.
    #[test]
    fn level_trim_matches_hand_calculation() {
        let af = velis_airframe();
        let m = mass(&af);
        let p = plant(&af, &m);
        let rho = 1.225;
        let v = crate::units::kt_to_mps(90.0);
        let t = trim(
            &p,
            &TrimRequest {
                tas_mps: v,
                rho_kg_m3: rho,
                heading_rad: 0.3,
                longitudinal: Longitudinal::FlightPath { gamma_rad: 0.0 },
                lateral: Lateral::Straight,
                throttle_max: 1.0,
            },
        )
        .unwrap();
        // hand calculation
        let a = &af.aero;
        let s = af.geometry.wing_area_m2;
        let q = 0.5 * rho * v * v;
        let w = m.mass_kg * crate::units::G0_MPS2;
        let (mut alpha, mut thrust) = (0.0f64, 0.0f64);
        let (mut de, mut cl) = (0.0, 0.0);
        for _ in 0..100 {
            cl = (w - thrust * alpha.sin()) / (q * s);
            // CL and Cm equations linear in (α, δe)
            let det = a.cl_alpha * a.cm_de - a.cl_de * a.cm_alpha;
            alpha = ((cl - a.cl0) * a.cm_de + a.cl_de * a.cm0) / det;
            de = (-a.cm0 - a.cm_alpha * alpha) / a.cm_de;
            let cd = a.cd0 + a.k_induced * cl * cl + a.cd_de * de.abs();
            thrust = q * s * cd / alpha.cos();
        }
        assert!(t.residual < TRIM_TOLERANCE);
        assert!(
            (t.alpha_rad() - alpha).abs() < 1e-5,
            "α {} vs {}",
            t.alpha_rad(),
            alpha
        );
        assert!((t.controls.elevator_rad - de).abs() < 1e-5);
        assert!(
            (t.controls.throttle * 2000.0 - thrust).abs() < 0.05,
            "T {} vs {}",
            t.controls.throttle * 2000.0,
            thrust
        );
        assert!(
            (t.theta_rad() - t.alpha_rad()).abs() < 1e-9,
            "θ = α in level flight"
        );
        // Lift = weight (less the thrust's vertical part), drag = thrust·cos α.
        assert!((q * s * cl + thrust * alpha.sin() - w).abs() < 1e-6 * w);
        // The bare polar at CL = W/(q·S) gives D = q·S·(CD0 + K·CL²); trim adds the elevator drag
        // (CDδe·|δe|), a few per cent.
        let cl_w = w / (q * s);
        let d_polar = q * s * (a.cd0 + a.k_induced * cl_w * cl_w);
        assert!(
            thrust > d_polar && thrust < 1.08 * d_polar,
            "{thrust} vs {d_polar}"
        );
    }

    /// Steady climb: along the flight path T·cos α − D − W·sin γ = 0 (wings level, small β).
    #[test]
    fn climb_trim_balances_weight_component() {
        let af = velis_airframe();
        let m = mass(&af);
        let p = plant(&af, &m);
        let v = crate::units::kt_to_mps(75.0);
        let gamma = 0.08;
        let t = trim(
            &p,
            &TrimRequest {
                tas_mps: v,
                rho_kg_m3: 1.1,
                heading_rad: 0.0,
                longitudinal: Longitudinal::FlightPath { gamma_rad: gamma },
                lateral: Lateral::Straight,
                throttle_max: 1.0,
            },
        )
        .unwrap();
        let aero = af.aero(
            &AeroInput {
                vel_air_body_mps: t.state.vel_body_mps,
                omega_body_rad_s: t.state.omega_body_rad_s,
                rho_kg_m3: 1.1,
            },
            &t.controls,
        );
        let w = m.mass_kg * crate::units::G0_MPS2;
        let thrust = t.controls.throttle * 2000.0;
        let along = thrust * aero.alpha_rad.cos() - aero.drag_n - w * gamma.sin();
        assert!(along.abs() < 1e-3 * w, "{along}");
        assert!((t.theta_rad() - (aero.alpha_rad + gamma)).abs() < 1e-6);
    }

    /// Coordinated level turn: ψ̇ = g·tan φ / V and load factor n = 1/cos φ.
    #[test]
    fn coordinated_turn_rate_and_load_factor() {
        let af = velis_airframe();
        let m = mass(&af);
        let p = plant(&af, &m);
        let v = crate::units::kt_to_mps(85.0);
        let phi = 30f64.to_radians();
        let t = trim(
            &p,
            &TrimRequest {
                tas_mps: v,
                rho_kg_m3: 1.225,
                heading_rad: 0.0,
                longitudinal: Longitudinal::FlightPath { gamma_rad: 0.0 },
                lateral: Lateral::Bank { phi_rad: phi },
                throttle_max: 1.0,
            },
        )
        .unwrap();
        let g = crate::units::G0_MPS2;
        assert!(
            (t.turn_rate_rad_s - g * phi.tan() / v).abs() < 2e-3 * t.turn_rate_rad_s,
            "{}",
            t.turn_rate_rad_s
        );
        let aero = af.aero(
            &AeroInput {
                vel_air_body_mps: t.state.vel_body_mps,
                omega_body_rad_s: t.state.omega_body_rad_s,
                rho_kg_m3: 1.225,
            },
            &t.controls,
        );
        let thrust = t.controls.throttle * 2000.0;
        let n = (aero.lift_n + thrust * aero.alpha_rad.sin()) / (m.mass_kg * g);
        assert!((n - 1.0 / phi.cos()).abs() < 5e-3, "{n}");
        // the same turn requested by rate gives the same bank
        let t2 = trim(
            &p,
            &TrimRequest {
                tas_mps: v,
                rho_kg_m3: 1.225,
                heading_rad: 0.0,
                longitudinal: Longitudinal::FlightPath { gamma_rad: 0.0 },
                lateral: Lateral::TurnRate {
                    rate_rad_s: t.turn_rate_rad_s,
                },
                throttle_max: 1.0,
            },
        )
        .unwrap();
        assert!((t2.phi_rad() - phi).abs() < 1e-5);
    }

    #[test]
    fn climb_beyond_power_available_is_refused_with_reason() {
        let af = velis_airframe();
        let m = mass(&af);
        let p = plant(&af, &m);
        let e = trim(
            &p,
            &TrimRequest {
                tas_mps: 38.0,
                rho_kg_m3: 1.225,
                heading_rad: 0.0,
                longitudinal: Longitudinal::FlightPath { gamma_rad: 0.3 },
                lateral: Lateral::Straight,
                throttle_max: 1.0,
            },
        )
        .unwrap_err();
        assert!(matches!(e, TrimError::ThrottleAbove { .. }), "{e}");
        assert!(e.to_string().contains("beyond the power available"));
        // too slow: beyond stall
        let e = trim(
            &p,
            &TrimRequest {
                tas_mps: 15.0,
                rho_kg_m3: 1.225,
                heading_rad: 0.0,
                longitudinal: Longitudinal::FlightPath { gamma_rad: 0.0 },
                lateral: Lateral::Straight,
                throttle_max: 1.0,
            },
        )
        .unwrap_err();
        assert!(
            matches!(e, TrimError::Stall { .. } | TrimError::SurfaceLimit { .. }),
            "{e}"
        );
    }

    /// A trim is an equilibrium: flying the trimmed controls open loop for 3 s keeps the
    /// accelerations and the attitude where they were (drift from integration only).
    #[test]
    fn trimmed_state_is_an_equilibrium() {
        let af = velis_airframe();
        let m = mass(&af);
        let p = plant(&af, &m);
        let t = trim(
            &p,
            &TrimRequest {
                tas_mps: 45.0,
                rho_kg_m3: 1.225,
                heading_rad: 1.0,
                longitudinal: Longitudinal::FlightPath { gamma_rad: 0.05 },
                lateral: Lateral::Straight,
                throttle_max: 1.0,
            },
        )
        .unwrap();
        let mut x = t.state;
        for _ in 0..150 {
            x = step_rigid_body(Integrator::Rk4, &x, 0.02, |s| {
                p.derivative(s, &t.controls, 1.225, &Vector3::zeros())
            });
        }
        assert!(
            (x.vel_body_mps - t.state.vel_body_mps).norm() < 1e-3,
            "{:?}",
            x.vel_body_mps - t.state.vel_body_mps
        );
        assert!((x.euler_rad - t.state.euler_rad).norm() < 1e-4);
        // climbed at γ: Δh = V·sin γ·t
        assert!((x.alt_msl_m() - 45.0 * 0.05f64.sin() * 3.0).abs() < 1e-2);
    }
}
