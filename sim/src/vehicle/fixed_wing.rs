//! Fixed-wing electric aeroplane flying a route of trim segments (SPEC §2).
//!
//! Step order of one tick (fixed, documented; JSBSim-style executive):
//! 1. **mission**: end condition of the current leg → next leg (trim at the conditions met,
//!    instant or smooth transition); periodic re-trim of the feed-forward as altitude changes;
//! 2. **guidance**: desired course (towards the fix / heading), wind triangle when asked;
//! 3. **autopilot** → controls (surface limits applied);
//! 4. **powertrain**: battery and thermal states advance at this throttle and airspeed;
//! 5. **flight dynamics**: RK4 of the 12-state rigid body with aero + thrust, wind added to the
//!    ground displacement;
//! 6. **checks**: non-finite or runaway state (diverged), terrain impact (crashed), battery that
//!    cannot deliver the power (energy exhausted).
//!
//! Outputs are recorded at the output rate (entity paths in `docs/entity-paths.md`).

use super::BuildError;
use super::terrain_view::TerrainView;
use crate::airframe::fixed_wing::{AirframeParams, Controls};
use crate::atmosphere::{AirState, Atmosphere, cas_from_tas, tas_from_cas};
use crate::control::fixed_wing_autopilot::{AutopilotTarget, FixedWingAutopilot, LongitudinalMode};
use crate::events::{Event, Level};
use crate::frames::{LocalFrame, wrap_360};
use crate::integrate::{Integrator, step_rigid_body};
use crate::metrics::{FlightLog, StepSample, TempChannel};
use crate::mission::route::{EndCondition, LegProgress, Position, Profile, RoutePlan, Steer, Turn};
use crate::powertrain::electric_chain::{
    ChainInit, ChainOutput, ElectricChain, ElectricChainParams, PowerSettingKind, SupplyStatus,
};
use crate::recorder::memory::MemoryRecorder;
use crate::recorder::{BoxShape, Recorder};
use crate::rigid_body::{MassProperties, RigidBodyState};
use crate::runner::{Outcome, Simulation, Step};
use crate::scenario::{LoadedScene, PowerSetting, RouteMode, Transition};
use crate::time::Clock;
use crate::trim::{
    FixedWingPlant, Lateral, Longitudinal, Propulsion, TrimError, TrimPoint, TrimRequest, trim,
};
use crate::units::{G0_MPS2, mps_to_kt};
use crate::wind::{SteadyWind, wind_triangle};
use nalgebra::{UnitQuaternion, Vector3};
use serde::Deserialize;

/// What the fixed-wing vehicle needs from its powertrain (implemented by
/// [`crate::powertrain::electric_chain::ElectricChain`]).
pub trait FixedWingPowertrain: Propulsion + Send {
    /// Highest throttle allowed at a power setting at this flight condition.
    fn throttle_for(&self, setting: PowerSetting, tas_mps: f64, rho_kg_m3: f64) -> f64;
    /// Throttle at which the battery delivers this power at its terminals (the cockpit's
    /// indicated power) now, at this flight condition; capped by what the battery can deliver.
    fn throttle_for_battery_power(&self, battery_power_w: f64, tas_mps: f64, rho_kg_m3: f64)
    -> f64;
    /// Advance battery and thermal states by one step at this throttle.
    fn step(&mut self, throttle: f64, tas_mps: f64, air: &AirState, dt_s: f64) -> PowertrainSample;
    /// Energy still extractable at a constant battery power, kWh.
    fn available_energy_kwh(&self, power_w: f64) -> f64;
    /// Temperature limits: (component, limit °C).
    fn limits(&self) -> Vec<(String, f64)>;
}

/// One step of the powertrain, as recorded.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct PowertrainSample {
    /// Throttle the powertrain actually applied (≤ the command when the battery limits power).
    pub throttle_applied: f64,
    pub thrust_n: f64,
    pub torque_nm: f64,
    pub rpm: f64,
    pub shaft_power_w: f64,
    pub motor_loss_w: f64,
    pub inverter_loss_w: f64,
    pub battery_power_w: f64,
    pub battery_current_a: f64,
    pub battery_voltage_v: f64,
    pub battery_heat_w: f64,
    pub soc: f64,
    pub battery_temp_c: f64,
    pub motor_temp_c: f64,
    pub inverter_temp_c: f64,
    /// Continuous time above the maximum continuous power, s (take-off power is limited to 90 s).
    pub above_max_continuous_s: f64,
    /// At or below the cut-off: the battery can deliver no power.
    pub depleted: bool,
    /// The demand exceeded what the battery can deliver above its cut-off voltage (torque reduced).
    pub power_limited: bool,
}

/// The fixed-wing view of one step of the physics electric chain.
impl From<&ChainOutput> for PowertrainSample {
    fn from(o: &ChainOutput) -> Self {
        PowertrainSample {
            throttle_applied: o.throttle_applied,
            thrust_n: o.thrust_n,
            torque_nm: o.torque_nm,
            rpm: o.rpm,
            shaft_power_w: o.shaft_power_w,
            motor_loss_w: o.motor_loss_w,
            inverter_loss_w: o.inverter_loss_w,
            battery_power_w: o.battery_power_w,
            battery_current_a: o.battery_current_a,
            battery_voltage_v: o.battery_voltage_v,
            battery_heat_w: o.battery_heat_w,
            soc: o.soc,
            battery_temp_c: o.battery_temp_c,
            motor_temp_c: o.motor_temp_c,
            inverter_temp_c: o.inverter_temp_c,
            above_max_continuous_s: o.above_max_continuous_s,
            depleted: o.supply == SupplyStatus::Depleted,
            power_limited: o.supply == SupplyStatus::PowerLimited,
        }
    }
}

/// The aircraft asset file for `kind = "fixed_wing"`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FixedWingAsset {
    pub kind: String,
    #[serde(default)]
    pub name: String,
    pub airframe: std::path::PathBuf,
    pub powertrain: std::path::PathBuf,
    pub dt_s: f64,
}

/// Default output rate, Hz.
pub const DEFAULT_OUTPUT_HZ: f64 = 10.0;
/// Re-trim the feed-forward when the altitude has changed by this much since the last trim, m.
const RETRIM_ALT_M: f64 = 150.0;
/// A battery that stays power-limited this long (s) can no longer fly the segment: the run ends
/// with `EnergyExhausted` (a short limit, e.g. a take-off transient, is only recorded).
const POWER_LIMITED_END_S: f64 = 10.0;
/// Airspeed below the segment's by more than this (m/s, ≈ 5 kt) while power-limited counts
/// towards [`POWER_LIMITED_END_S`].
const POWER_LIMITED_CAS_DEFICIT_MPS: f64 = 2.5;

/// The components whose temperatures the fixed-wing chain models (keys of `max_temp_c`).
const TEMP_COMPONENTS: [&str; 3] = ["battery", "motor", "inverter"];

pub struct FixedWingSim {
    name: String,
    frame: LocalFrame,
    atmosphere: Atmosphere,
    wind: SteadyWind,
    plan: RoutePlan,
    airframe: AirframeParams,
    mass: MassProperties,
    powertrain: Box<dyn FixedWingPowertrain>,
    autopilot: FixedWingAutopilot,
    terrain: TerrainView,
    state: RigidBodyState,
    controls: Controls,
    leg: usize,
    progress: LegProgress,
    last_trim_alt_m: f64,
    throttle_max: f64,
    sample: PowertrainSample,
    /// Continuous time the battery has been power-limited, s.
    power_limited_s: f64,
    dt_s: f64,
    output_every: u64,
    max_time_s: f64,
    t_s: f64,
    /// The common metrics, accumulated at every step.
    log: FlightLog,
    buildings: Vec<BoxShape>,
    leg_trims: Vec<Option<TrimPoint>>,
}

impl std::fmt::Debug for FixedWingSim {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("FixedWingSim")
            .field("name", &self.name)
            .field("t_s", &self.t_s)
            .field("leg", &self.leg)
            .finish()
    }
}

struct PlantRef<'a> {
    pt: &'a dyn FixedWingPowertrain,
}
impl Propulsion for PlantRef<'_> {
    fn thrust_torque(&self, throttle: f64, tas_mps: f64, rho_kg_m3: f64) -> (f64, f64) {
        self.pt.thrust_torque(throttle, tas_mps, rho_kg_m3)
    }
}

/// Trim request for a leg at the given conditions.
fn leg_request(
    leg: &crate::mission::route::Leg,
    tas_mps: f64,
    air: &AirState,
    heading_rad: f64,
    pt: &dyn FixedWingPowertrain,
) -> (TrimRequest, f64) {
    let rho = air.density_kg_m3;
    let mc = pt.throttle_for(PowerSetting::MaxContinuous, tas_mps, rho);
    let (longitudinal, throttle_max) = match leg.profile {
        Profile::VerticalSpeed { mps } => (
            Longitudinal::FlightPath {
                gamma_rad: (mps / tas_mps).clamp(-0.9, 0.9).asin(),
            },
            mc,
        ),
        Profile::FlightPath { rad } => (Longitudinal::FlightPath { gamma_rad: rad }, mc),
        Profile::Level => (Longitudinal::FlightPath { gamma_rad: 0.0 }, mc),
        Profile::Power { setting } => {
            let thr = pt.throttle_for(setting, tas_mps, rho);
            (Longitudinal::Throttle { throttle: thr }, thr.max(mc))
        }
        Profile::BatteryPower { w } => {
            let thr = pt.throttle_for_battery_power(w, tas_mps, rho).min(mc);
            (Longitudinal::Throttle { throttle: thr }, thr)
        }
    };
    let lateral = match leg.turn {
        Turn::None => Lateral::Straight,
        Turn::Rate { rad_s } => Lateral::TurnRate { rate_rad_s: rad_s },
        Turn::Bank { rad } => Lateral::Bank { phi_rad: rad },
    };
    (
        TrimRequest {
            tas_mps,
            rho_kg_m3: rho,
            heading_rad,
            longitudinal,
            lateral,
            throttle_max,
        },
        throttle_max,
    )
}

impl FixedWingSim {
    /// Build from a scene whose asset is `kind = "fixed_wing"`, with a given powertrain.
    pub fn new(
        loaded: &LoadedScene,
        asset: &FixedWingAsset,
        airframe: AirframeParams,
        powertrain: Box<dyn FixedWingPowertrain>,
        terrain: TerrainView,
    ) -> Result<Self, BuildError> {
        let scene = &loaded.scene;
        let file = loaded.path.display().to_string();
        let route = scene.route.as_ref().ok_or_else(|| BuildError::Scene {
            file: file.clone(),
            field: "route".into(),
            message: "a fixed-wing scene needs a [route] with segments".into(),
        })?;
        let frame = LocalFrame::new(scene.origin.lat_deg, scene.origin.lon_deg);
        let plan = RoutePlan::build(scene, route, &frame).map_err(|e| BuildError::Scene {
            file: file.clone(),
            field: e.field,
            message: e.message,
        })?;
        let atmosphere = Atmosphere::with_delta(scene.atmosphere.isa_delta_c);
        let wind = SteadyWind::from_config(&scene.wind);
        let m = &airframe.mass;
        let mass_kg = scene.aircraft.mass_kg.unwrap_or(m.mass_kg);
        // Inertia scales with mass (same mass distribution) when the take-off mass is overridden.
        let mass = MassProperties::new(
            m.mass_kg,
            m.ixx_kg_m2,
            m.iyy_kg_m2,
            m.izz_kg_m2,
            m.ixz_kg_m2,
        )
        .scaled_to_mass(mass_kg);
        let dt_s = scene.sim.dt_s.unwrap_or(asset.dt_s);
        let output_hz = scene.sim.output_hz.unwrap_or(DEFAULT_OUTPUT_HZ);
        let output_every = ((1.0 / output_hz) / dt_s).round().max(1.0) as u64;
        let max_time_s = scene.sim.max_time_s.unwrap_or(12.0 * 3600.0);

        // Initial state: airborne at the start fix, trimmed for the first leg.
        let start = &plan.fixes[plan.start_fix];
        let alt = plan.start_alt_msl_m;
        let air = atmosphere.at(alt);
        let first = plan.legs.first().ok_or_else(|| BuildError::Scene {
            file: file.clone(),
            field: "route.segments".into(),
            message: "no segments".into(),
        })?;
        let tas = tas_from_cas(first.cas_mps, &air);
        let (req, throttle_max) = leg_request(
            first,
            tas,
            &air,
            plan.start_heading_rad,
            powertrain.as_ref(),
        );
        let tp = {
            let prop = PlantRef {
                pt: powertrain.as_ref(),
            };
            let plant = FixedWingPlant {
                airframe: &airframe,
                mass: &mass,
                propulsion: &prop,
                gravity_mps2: G0_MPS2,
            };
            trim(&plant, &req).map_err(|e| BuildError::Trim {
                file: file.clone(),
                segment: 0,
                kind: first.kind,
                error: e,
            })?
        };
        let mut state = tp.state;
        state.pos_ned_m = Vector3::new(start.north_m, start.east_m, -alt);
        let buildings = scene
            .buildings
            .iter()
            .map(|b| {
                let base = b
                    .base_alt_msl_m
                    .or_else(|| terrain.height_msl_m(b.east_m, b.north_m))
                    .unwrap_or(0.0);
                BoxShape {
                    center_enu_m: [b.east_m, b.north_m, base + 0.5 * b.height_m],
                    half_size_m: [0.5 * b.width_m, 0.5 * b.length_m, 0.5 * b.height_m],
                    yaw_rad: -b.heading_deg.to_radians(),
                    color_rgba: [150, 150, 160, 255],
                }
            })
            .collect();
        let initial_soc = scene.aircraft.battery.initial_soc;
        let mut sim = Self {
            name: scene.name.clone(),
            frame,
            atmosphere,
            wind,
            autopilot: FixedWingAutopilot::new(tp, throttle_max),
            controls: tp.controls,
            progress: LegProgress::new(0.0, plan.start_heading_rad, alt),
            leg_trims: vec![None; plan.legs.len()],
            plan,
            airframe,
            mass,
            powertrain,
            terrain,
            state,
            leg: 0,
            last_trim_alt_m: alt,
            throttle_max,
            sample: PowertrainSample {
                soc: initial_soc,
                ..Default::default()
            },
            power_limited_s: 0.0,
            dt_s,
            output_every,
            max_time_s,
            t_s: 0.0,
            log: FlightLog::new([0.0; 3], Vec::new(), &[]),
            buildings,
        };
        sim.leg_trims[0] = Some(tp);
        // A first powertrain evaluation so that t = 0 is recorded with real values.
        sim.sample = sim.powertrain.step(sim.controls.throttle, tas, &air, 0.0);
        let limits = sim.powertrain.limits();
        let channels = TEMP_COMPONENTS
            .iter()
            .map(|c| {
                let limit = limits.iter().find(|(n, _)| n == c).map(|(_, l)| *l);
                TempChannel::new(*c, limit)
            })
            .collect();
        sim.log = FlightLog::new(sim.pos_enu_m(), channels, &sim.temps_c());
        Ok(sim)
    }

    pub fn state(&self) -> &RigidBodyState {
        &self.state
    }
    pub fn current_leg(&self) -> usize {
        self.leg
    }

    fn air(&self) -> AirState {
        self.atmosphere.at(self.state.alt_msl_m())
    }

    fn wind_ned(&self) -> Vector3<f64> {
        if self.wind.is_calm() {
            return Vector3::zeros();
        }
        let agl = self
            .terrain
            .height_msl_m(self.state.pos_ned_m.y, self.state.pos_ned_m.x)
            .map(|h| self.state.alt_msl_m() - h)
            .unwrap_or(self.state.alt_msl_m());
        self.wind.ned_mps(agl)
    }

    fn trim_for(&self, leg_index: usize, heading_rad: f64) -> Result<(TrimPoint, f64), TrimError> {
        let leg = &self.plan.legs[leg_index];
        let air = self.air();
        let tas = tas_from_cas(leg.cas_mps, &air);
        let (req, throttle_max) =
            leg_request(leg, tas, &air, heading_rad, self.powertrain.as_ref());
        let prop = PlantRef {
            pt: self.powertrain.as_ref(),
        };
        let plant = FixedWingPlant {
            airframe: &self.airframe,
            mass: &self.mass,
            propulsion: &prop,
            gravity_mps2: G0_MPS2,
        };
        trim(&plant, &req).map(|t| (t, throttle_max))
    }

    /// Trim every leg at the altitudes its segment starts and ends at in the plan (still air,
    /// planned heading where the segment gives one). The first failure, naming the segment.
    pub fn check_planned_trims(&mut self) -> Result<(), String> {
        let saved = self.state;
        let mut alt = self.plan.start_alt_msl_m;
        let mut heading = self.plan.start_heading_rad;
        let mut result = Ok(());
        'legs: for i in 0..self.plan.legs.len() {
            let leg = self.plan.legs[i].clone();
            if let Steer::Heading(h) = leg.steer {
                heading = h;
            }
            let end_alt = match leg.end {
                EndCondition::AltitudeAbove { alt_msl_m }
                | EndCondition::AltitudeBelow { alt_msl_m } => alt_msl_m,
                _ => alt,
            };
            for a in [alt, end_alt] {
                self.state.pos_ned_m.z = -a;
                if let Err(e) = self.trim_for(i, heading) {
                    result = Err(format!(
                        "field `route.segments[{}]` ({}) cannot be trimmed at {:.0} ft: {e}",
                        leg.segment,
                        leg.kind,
                        a / 0.3048
                    ));
                    break 'legs;
                }
            }
            alt = end_alt;
        }
        self.state = saved;
        result
    }

    /// Start the next leg. Returns an outcome when the mission is over or the leg cannot be trimmed.
    fn next_leg(&mut self) -> Option<Outcome> {
        self.leg += 1;
        if self.leg >= self.plan.legs.len() {
            return Some(Outcome::Completed { t_s: self.t_s });
        }
        let psi = self.state.euler_rad.z;
        match self.trim_for(self.leg, psi) {
            Ok((tp, thr_max)) => {
                if self.plan.transition == Transition::Instant {
                    let pos = self.state.pos_ned_m;
                    self.state = tp.state;
                    self.state.pos_ned_m = pos;
                    self.controls = tp.controls;
                }
                self.autopilot.set_trim(tp, thr_max);
                self.throttle_max = thr_max;
                self.last_trim_alt_m = self.state.alt_msl_m();
                self.leg_trims[self.leg] = Some(tp);
                self.progress = LegProgress::new(self.t_s, psi, self.state.alt_msl_m());
                let (prev, leg) = (&self.plan.legs[self.leg - 1], &self.plan.legs[self.leg]);
                if prev.segment != leg.segment {
                    self.log.event(
                        self.t_s,
                        "route/events",
                        Level::Info,
                        format!("route.segments[{}] ({}) begins", leg.segment, leg.kind),
                    );
                }
                None
            }
            Err(e) => {
                let leg = &self.plan.legs[self.leg];
                Some(Outcome::Untrimmable {
                    t_s: self.t_s,
                    what: format!(
                        "route.segments[{}] ({}) cannot be trimmed: {e}",
                        leg.segment, leg.kind
                    ),
                })
            }
        }
    }

    fn target(&self, air: &AirState, wind_ned: &Vector3<f64>) -> AutopilotTarget {
        let leg = &self.plan.legs[self.leg];
        let x = &self.state;
        let tas_cmd = tas_from_cas(leg.cas_mps, air);
        let (e, n) = (x.pos_ned_m.y, x.pos_ned_m.x);
        let course = leg.desired_course(
            &self.plan,
            self.progress.start_heading_rad,
            e,
            n,
            x.euler_rad.z,
        );
        let heading = match self.plan.mode {
            RouteMode::GroundOffset => course,
            RouteMode::WindTriangle => wind_triangle(course, tas_cmd, wind_ned)
                .map(|(h, _, _)| h)
                .unwrap_or(course),
        };
        let trim = self.autopilot.trim();
        let longitudinal = match leg.profile {
            Profile::Level => LongitudinalMode::Altitude {
                alt_msl_m: self.progress.start_alt_msl_m,
            },
            Profile::VerticalSpeed { mps } => LongitudinalMode::FlightPath {
                gamma_rad: (mps / tas_cmd).clamp(-0.9, 0.9).asin(),
            },
            Profile::FlightPath { rad } => LongitudinalMode::FlightPath { gamma_rad: rad },
            Profile::Power { .. } | Profile::BatteryPower { .. } => {
                LongitudinalMode::FixedThrottle {
                    throttle: trim.controls.throttle,
                }
            }
        };
        AutopilotTarget {
            tas_mps: tas_cmd,
            heading_rad: heading,
            longitudinal,
            hold_trim_bank: leg.turn != Turn::None,
        }
    }

    /// How far the route still went when the energy ran out, and the energy that would have
    /// taken at the consumption of the flight so far (battery energy per ground distance): the
    /// ", N km short of FIX, ≈ E kWh more needed" part of an energy-exhausted outcome.
    fn shortfall(&self) -> String {
        let Some(dest) = self.plan.legs.iter().rev().find_map(|l| match l.steer {
            crate::mission::route::Steer::Fix(f) => Some(f),
            _ => None,
        }) else {
            return String::new();
        };
        let (_, d_m) =
            self.plan
                .bearing_distance_to(dest, self.state.pos_ned_m.y, self.state.pos_ned_m.x);
        let distance_m = self.log.distance_m();
        if distance_m < 1000.0 {
            return String::new();
        }
        let per_km = self.log.battery_energy_j() / 3.6e6 / (distance_m / 1000.0);
        format!(
            ", {:.1} km short of {} (≈ {:.1} kWh more at the {:.3} kWh/km flown so far)",
            d_m / 1000.0,
            self.plan.fixes[dest].name,
            per_km * d_m / 1000.0,
            per_km
        )
    }
}

impl Simulation for FixedWingSim {
    fn dt_s(&self) -> f64 {
        self.dt_s
    }

    fn step(&mut self, clock: &Clock) -> Step {
        let dt = self.dt_s;
        self.t_s = clock.t_s();
        // 1. mission
        let (e, n) = (self.state.pos_ned_m.y, self.state.pos_ned_m.x);
        let done = {
            let leg = &self.plan.legs[self.leg];
            let at = Position {
                east_m: e,
                north_m: n,
                alt_msl_m: self.state.alt_msl_m(),
                heading_rad: self.state.euler_rad.z,
            };
            leg.is_done(&self.plan, &mut self.progress, self.t_s, &at)
        };
        if done {
            if let Some(outcome) = self.next_leg() {
                return Step::End(outcome);
            }
        } else if (self.state.alt_msl_m() - self.last_trim_alt_m).abs() > RETRIM_ALT_M {
            // Keep the feed-forward current as density changes in long climbs and descents.
            if let Ok((tp, thr_max)) = self.trim_for(self.leg, self.state.euler_rad.z) {
                self.autopilot.update_feedforward(tp);
                self.throttle_max = thr_max;
            }
            self.last_trim_alt_m = self.state.alt_msl_m();
        }
        // 2–3. guidance and autopilot (air and wind evaluated once per tick)
        let air = self.air();
        let wind = self.wind_ned();
        let target = self.target(&air, &wind);
        let mut c = self.autopilot.update(&self.state, &target, dt, G0_MPS2);
        let lim = self.airframe.surface_limits_rad();
        c.elevator_rad = c.elevator_rad.clamp(lim[0].0, lim[0].1);
        c.aileron_rad = c.aileron_rad.clamp(lim[1].0, lim[1].1);
        c.rudder_rad = c.rudder_rad.clamp(lim[2].0, lim[2].1);
        c.throttle = c.throttle.clamp(0.0, self.throttle_max.max(0.0));
        // 4. powertrain
        let tas = self.state.tas_mps();
        self.sample = self.powertrain.step(c.throttle, tas, &air, dt);
        // Power-limited and no longer holding the segment's airspeed: the battery cannot fly it.
        // (Limited at full power while the airspeed holds, e.g. a cold or aged pack at take-off,
        // only flies a shallower climb.)
        let cas_deficit_mps = self.plan.legs[self.leg].cas_mps - cas_from_tas(tas, &air);
        if self.sample.power_limited && cas_deficit_mps > POWER_LIMITED_CAS_DEFICIT_MPS {
            self.power_limited_s += dt;
        } else {
            self.power_limited_s = 0.0;
        }
        let c = Controls {
            throttle: self.sample.throttle_applied,
            ..c
        };
        self.controls = c;
        // 5. flight dynamics
        let rho = air.density_kg_m3;
        let before = self.state.pos_ned_m;
        {
            let prop = PlantRef {
                pt: self.powertrain.as_ref(),
            };
            let plant = FixedWingPlant {
                airframe: &self.airframe,
                mass: &self.mass,
                propulsion: &prop,
                gravity_mps2: G0_MPS2,
            };
            self.state = step_rigid_body(Integrator::Rk4, &self.state, dt, |s| {
                plant.derivative(s, &c, rho, &wind)
            });
        }
        let ground_step = (self.state.pos_ned_m - before).xy().norm();
        self.progress.advance(ground_step, self.state.euler_rad.z);
        let t_end = self.t_s + dt;
        let temps_c = self.temps_c();
        self.log.step(&StepSample {
            t_end_s: t_end,
            dt_s: dt,
            ground_step_m: ground_step,
            pos_enu_m: self.pos_enu_m(),
            battery_power_w: self.sample.battery_power_w,
            temps_c: &temps_c,
        });
        // 6. checks
        if !self.state.is_finite()
            || self.state.tas_mps() > 300.0
            || self.state.euler_rad.y.abs() > 1.4
        {
            return Step::End(Outcome::Diverged {
                t_s: t_end,
                what: format!(
                    "fixed-wing state ran away in route.segments[{}] (V = {:.1} m/s, θ = {:.1}°)",
                    self.plan.legs[self.leg].segment,
                    self.state.tas_mps(),
                    self.state.euler_rad.y.to_degrees()
                ),
            });
        }
        if let Some(h) = self
            .terrain
            .height_msl_m(self.state.pos_ned_m.y, self.state.pos_ned_m.x)
            && self.state.alt_msl_m() < h
        {
            return Step::End(Outcome::Crashed {
                t_s: t_end,
                what: format!(
                    "terrain impact at {:.0} m MSL (terrain {:.0} m) in route.segments[{}]",
                    self.state.alt_msl_m(),
                    h,
                    self.plan.legs[self.leg].segment
                ),
            });
        }
        let seg = self.plan.legs[self.leg].segment;
        if self.sample.depleted {
            return Step::End(Outcome::EnergyExhausted {
                t_s: t_end,
                what: format!(
                    "the battery reached its cut-off voltage ({:.0} V) at SOC {:.1} % in \
                     route.segments[{seg}]",
                    self.sample.battery_voltage_v,
                    self.sample.soc * 100.0,
                ),
            });
        }
        if self.power_limited_s >= POWER_LIMITED_END_S {
            return Step::End(Outcome::EnergyExhausted {
                t_s: t_end,
                what: format!(
                    "the battery could not deliver the power to hold the segment's airspeed for \
                     {POWER_LIMITED_END_S:.0} s (delivering {:.1} kW at {:.0} V, SOC {:.1} %) in route.segments[{seg}]{}",
                    self.sample.battery_power_w / 1000.0,
                    self.sample.battery_voltage_v,
                    self.sample.soc * 100.0,
                    self.shortfall(),
                ),
            });
        }
        Step::Continue
    }

    fn record(&self, rec: &mut dyn Recorder) {
        let x = &self.state;
        let air = self.air();
        let tas = x.tas_mps();
        let v_ned = x.ned_from_body() * x.vel_body_mps + self.wind_ned();
        let (e, n, alt) = (x.pos_ned_m.y, x.pos_ned_m.x, x.alt_msl_m());
        let s = &self.sample;
        rec.scalar("flight/kias", mps_to_kt(cas_from_tas(tas, &air)));
        rec.scalar("flight/tas_mps", tas);
        rec.scalar("flight/ground_speed_mps", v_ned.xy().norm());
        let (lat, lon) = self.frame.latlon_from_en(e, n);
        rec.scalar("flight/lat_deg", lat);
        rec.scalar("flight/lon_deg", lon);
        rec.scalar("flight/east_m", e);
        rec.scalar("flight/north_m", n);
        rec.scalar("flight/alt_msl_m", alt);
        if let Some(h) = self.terrain.height_msl_m(e, n) {
            rec.scalar("flight/alt_agl_m", alt - h);
        }
        rec.scalar("flight/rate_of_climb_mps", -v_ned.z);
        rec.scalar("flight/oat_c", air.temp_c());
        rec.scalar("flight/pitch_deg", x.euler_rad.y.to_degrees());
        rec.scalar("flight/roll_deg", x.euler_rad.x.to_degrees());
        rec.scalar("flight/heading_deg", wrap_360(x.euler_rad.z.to_degrees()));
        rec.scalar("flight/alpha_deg", x.alpha_rad().to_degrees());
        rec.scalar(
            "flight/segment",
            self.plan.legs[self.leg.min(self.plan.legs.len() - 1)].segment as f64,
        );
        rec.scalar("powertrain/throttle", self.controls.throttle);
        rec.scalar("powertrain/rpm", s.rpm);
        rec.scalar("powertrain/torque_nm", s.torque_nm);
        rec.scalar("powertrain/shaft_power_kw", s.shaft_power_w / 1000.0);
        rec.scalar("powertrain/thrust_n", s.thrust_n);
        rec.scalar("powertrain/motor_loss_w", s.motor_loss_w);
        rec.scalar("powertrain/inverter_loss_w", s.inverter_loss_w);
        rec.scalar(
            "powertrain/above_max_continuous_s",
            s.above_max_continuous_s,
        );
        rec.scalar("battery/soc", s.soc);
        rec.scalar("battery/current_a", s.battery_current_a);
        rec.scalar("battery/voltage_v", s.battery_voltage_v);
        rec.scalar("battery/power_kw", s.battery_power_w / 1000.0);
        rec.scalar(
            "battery/available_energy_kwh",
            self.powertrain
                .available_energy_kwh(s.battery_power_w.max(1.0)),
        );
        rec.scalar("thermal/battery_temp_c", s.battery_temp_c);
        rec.scalar("thermal/motor_temp_c", s.motor_temp_c);
        rec.scalar("thermal/inverter_temp_c", s.inverter_temp_c);
        // pose: enu_from_body = enu_from_ned · ned_from_body
        let q_ned = UnitQuaternion::from_euler_angles(x.euler_rad.x, x.euler_rad.y, x.euler_rad.z);
        let enu_from_ned =
            UnitQuaternion::from_rotation_matrix(&nalgebra::Rotation3::from_matrix_unchecked(
                nalgebra::Matrix3::new(0.0, 1.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, -1.0),
            ));
        let q = enu_from_ned * q_ned;
        rec.pose("world/aircraft", [e, n, alt], [q.i, q.j, q.k, q.w]);
        rec.trail_point("world/aircraft_trail", [e, n, alt]);
    }

    fn record_static(&self, rec: &mut dyn Recorder) {
        if !rec.wants_geometry() {
            return;
        }
        if let Some(mesh) = self.terrain.display_mesh(60_000) {
            rec.static_mesh("world/terrain", &mesh);
        }
        let pts: Vec<[f64; 3]> = self
            .plan
            .fixes
            .iter()
            .map(|f| {
                [
                    f.east_m,
                    f.north_m,
                    f.elevation_msl_m
                        .or_else(|| self.terrain.height_msl_m(f.east_m, f.north_m))
                        .unwrap_or(0.0),
                ]
            })
            .collect();
        let labels: Vec<String> = self.plan.fixes.iter().map(|f| f.name.clone()).collect();
        rec.static_points("world/fixes", &pts, &labels, [230, 60, 60, 255]);
        rec.static_line_strip(
            "world/route/planned",
            &self.plan.planned_polyline_enu(),
            [40, 120, 255, 255],
        );
        if !self.buildings.is_empty() {
            rec.static_boxes("world/buildings", &self.buildings);
        }
        // A simple aircraft glyph in body axes (x forward, y right, z down), scaled up on
        // purpose with the scene: about 1/50 of the planned route's extent (≈ 1 km long over
        // the 50 km commute), at least ×20, labelled.
        let polyline = self.plan.planned_polyline_enu();
        let extent_m = polyline
            .iter()
            .map(|p| p[0].abs().max(p[1].abs()))
            .fold(0.0f64, f64::max);
        let s = ((extent_m / 500.0) as f32).max(20.0);
        rec.static_points(
            "world/aircraft/label",
            &[[0.0, 0.0, -3.0 * f64::from(s)]],
            &["aircraft".to_owned()],
            [255, 170, 0, 255],
        );
        let glyph = crate::recorder::Mesh {
            positions_enu_m: vec![
                [4.0 * s, 0.0, 0.0],
                [-3.0 * s, -5.3 * s, 0.0],
                [-3.0 * s, 5.3 * s, 0.0],
                [-3.0 * s, 0.0, -1.5 * s],
            ],
            triangles: vec![[0, 1, 2], [0, 2, 3], [0, 3, 1]],
            colors_rgba: vec![
                [255, 170, 0, 255],
                [250, 250, 250, 255],
                [250, 250, 250, 255],
                [255, 170, 0, 255],
            ],
        };
        rec.static_mesh("world/aircraft/glyph", &glyph);
    }

    fn take_events(&mut self) -> Vec<Event> {
        self.log.take_events()
    }

    fn metrics(
        &self,
        _series: &MemoryRecorder,
        outcome: &Outcome,
    ) -> serde_json::Map<String, serde_json::Value> {
        let final_avail = self
            .powertrain
            .available_energy_kwh(self.sample.battery_power_w.max(1.0));
        let (common, _) =
            self.log
                .common(&self.terrain, outcome.t_s(), self.sample.soc, final_avail);
        let mut m = common.into_map();
        let segs: Vec<serde_json::Value> = self
            .plan
            .legs
            .iter()
            .zip(&self.leg_trims)
            .map(|(l, t)| {
                serde_json::json!({
                    "segment": l.segment,
                    "kind": l.kind,
                    "flown": t.is_some(),
                    "trim_throttle": t.map(|t| t.controls.throttle),
                    "trim_alpha_deg": t.map(|t| t.alpha_rad().to_degrees()),
                })
            })
            .collect();
        m.insert("segments".into(), segs.into());
        m
    }

    fn max_time_s(&self) -> f64 {
        self.max_time_s
    }

    fn preflight(&mut self) -> Result<(), String> {
        self.check_planned_trims()
    }
    fn layout(&self) -> Option<crate::recorder::layout::Layout> {
        Some(layout::layout())
    }
    fn output_every_ticks(&self) -> u64 {
        self.output_every
    }
}

/// The Velis electric chain as the fixed-wing vehicle's powertrain.
impl Propulsion for ElectricChain {
    fn thrust_torque(&self, throttle: f64, tas_mps: f64, rho_kg_m3: f64) -> (f64, f64) {
        let s = self.shaft_point_unlimited(throttle, tas_mps, rho_kg_m3);
        (s.thrust_n, s.torque_nm)
    }
}

impl FixedWingPowertrain for ElectricChain {
    fn throttle_for(&self, setting: PowerSetting, tas_mps: f64, rho_kg_m3: f64) -> f64 {
        match setting {
            PowerSetting::Idle => 0.0,
            PowerSetting::MaxContinuous => {
                self.throttle_for_setting(PowerSettingKind::MaxContinuous, tas_mps, rho_kg_m3)
            }
            PowerSetting::Takeoff => {
                self.throttle_for_setting(PowerSettingKind::TakeOff, tas_mps, rho_kg_m3)
            }
        }
    }
    fn throttle_for_battery_power(
        &self,
        battery_power_w: f64,
        tas_mps: f64,
        rho_kg_m3: f64,
    ) -> f64 {
        ElectricChain::throttle_for_battery_power(self, battery_power_w, tas_mps, rho_kg_m3)
    }
    fn step(&mut self, throttle: f64, tas_mps: f64, air: &AirState, dt_s: f64) -> PowertrainSample {
        let o = ElectricChain::step(self, throttle, tas_mps, air, dt_s);
        PowertrainSample::from(&o)
    }
    fn available_energy_kwh(&self, power_w: f64) -> f64 {
        ElectricChain::available_energy_kwh(self, power_w)
    }
    fn limits(&self) -> Vec<(String, f64)> {
        ElectricChain::limits(self)
            .into_iter()
            .map(|l| (l.component.to_owned(), l.limit_c))
            .collect()
    }
}

/// Build a fixed-wing simulation from a scene (asset `kind = "fixed_wing"`), with the scene's
/// surrogates in place of physics components where it names any.
pub fn build(
    loaded: &LoadedScene,
    asset_path: &std::path::Path,
) -> Result<Box<dyn Simulation>, BuildError> {
    let sim = build_with(loaded, asset_path, |p, init, chain| {
        crate::powertrain::surrogate_chain::select(loaded, p, init, chain)
    })?;
    Ok(Box::new(sim))
}

/// [`build`] with the powertrain chosen by `wrap` from the physics chain (surrogates, logging).
pub fn build_with(
    loaded: &LoadedScene,
    asset_path: &std::path::Path,
    wrap: impl FnOnce(
        &ElectricChainParams,
        &ChainInit,
        ElectricChain,
    ) -> Result<Box<dyn FixedWingPowertrain>, BuildError>,
) -> Result<FixedWingSim, BuildError> {
    let asset: FixedWingAsset = crate::assets::load_toml(asset_path)?;
    // The same range as the scene's `sim.dt_s` (a zero step would never end the run).
    if !(asset.dt_s.is_finite() && (1e-5..=1.0).contains(&asset.dt_s)) {
        return Err(BuildError::Scene {
            file: asset_path.display().to_string(),
            field: "dt_s".into(),
            message: format!("{} s is outside 1e-5…1 s", asset.dt_s),
        });
    }
    let resolve = |p: &std::path::Path| crate::assets::resolve_relative(asset_path, p);
    let airframe_path = resolve(&asset.airframe);
    let airframe: AirframeParams = crate::assets::load_toml(&airframe_path)?;
    airframe
        .validate()
        .map_err(|(field, message)| BuildError::Scene {
            file: airframe_path.display().to_string(),
            field,
            message,
        })?;
    let chain_params = ElectricChainParams::load(&resolve(&asset.powertrain))
        .map_err(|e| BuildError::Other(e.to_string()))?;
    let scene = &loaded.scene;
    let terrain = TerrainView::for_scene(loaded).map_err(|e| BuildError::Other(e.to_string()))?;
    // Ambient at the start point for the default component temperatures (SPEC §2).
    let frame = LocalFrame::new(scene.origin.lat_deg, scene.origin.lon_deg);
    let start_alt = scene
        .route
        .as_ref()
        .and_then(|r| RoutePlan::build(scene, r, &frame).ok())
        .map(|p| p.start_alt_msl_m)
        .unwrap_or(0.0);
    let ambient_c = Atmosphere::with_delta(scene.atmosphere.isa_delta_c).oat_c(start_alt);
    let b = &scene.aircraft.battery;
    let mut init = ChainInit::from_ambient(ambient_c, b.initial_soc, b.soh);
    if let Some(t) = b.initial_temp_c {
        init.battery_temp_c = t;
    }
    if let Some(t) = scene.aircraft.motor.initial_temp_c {
        init.motor_temp_c = t;
    }
    if let Some(t) = scene.aircraft.inverter.initial_temp_c {
        init.inverter_temp_c = t;
    }
    let chain =
        ElectricChain::new(&chain_params, &init).map_err(|e| BuildError::Other(e.to_string()))?;
    let powertrain = wrap(&chain_params, &init, chain)?;
    FixedWingSim::new(loaded, &asset, airframe, powertrain, terrain)
}

impl FixedWingSim {
    /// Position, local ENU, m.
    fn pos_enu_m(&self) -> [f64; 3] {
        let p = &self.state.pos_ned_m;
        [p.y, p.x, self.state.alt_msl_m()]
    }

    /// Temperatures of [`TEMP_COMPONENTS`], °C.
    fn temps_c(&self) -> [f64; 3] {
        let s = &self.sample;
        [s.battery_temp_c, s.motor_temp_c, s.inverter_temp_c]
    }
}

/// Planned-condition trim check of every segment (for `validate` and the editor): trims each leg
/// at the altitude the plan expects it to start at, in still air.
pub fn check_segment_trims(
    sim_airframe: &AirframeParams,
    mass: &MassProperties,
    pt: &dyn FixedWingPowertrain,
    plan: &RoutePlan,
    atmosphere: &Atmosphere,
) -> Vec<Result<TrimPoint, TrimError>> {
    let prop = PlantRef { pt };
    let plant = FixedWingPlant {
        airframe: sim_airframe,
        mass,
        propulsion: &prop,
        gravity_mps2: G0_MPS2,
    };
    let mut alt = plan.start_alt_msl_m;
    let mut out = Vec::new();
    for leg in &plan.legs {
        let air = atmosphere.at(alt);
        let tas = tas_from_cas(leg.cas_mps, &air);
        let (req, _) = leg_request(leg, tas, &air, 0.0, pt);
        out.push(trim(&plant, &req));
        if let crate::mission::route::EndCondition::AltitudeAbove { alt_msl_m }
        | crate::mission::route::EndCondition::AltitudeBelow { alt_msl_m } = leg.end
        {
            alt = alt_msl_m;
        }
    }
    out
}

mod layout;
#[cfg(test)]
mod tests;
