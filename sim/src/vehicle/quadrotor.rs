//! `quadrotor`: quasi-steady multirotor trips between vertiports (SPEC §4).
//!
//! Each tick, in this order: guidance (phase machine, path and speed commands → desired ground
//! acceleration) → controls (thrust vector that realises it: thrust magnitude, tip-path-plane
//! pitch and bank) → rotor power (momentum theory, [`crate::airframe::multirotor`]) →
//! electrical power (÷ drive efficiency; a negative shaft power in steep descents is not
//! recovered) → battery (× the power normalisation; current for that power, one step) →
//! point-mass integration (RK4, [`dynamics`]) → per-phase accounting.
//!
//! Terrain comes through [`TerrainView`] (the scene's `terrain.sources`): it gives the ground
//! under the vehicle (for the wind profile, the terrain-impact check outside the vertical
//! phases and the recorded height above ground) and the clearance metrics (`min_agl_m`,
//! `terrain_coverage`). Where it has no data the ground is the pad elevations interpolated along
//! the route and the metrics say nothing was checked. Entity paths:
//! `docs/entity-paths-quadrotor.md`.

pub mod asset;
pub mod dynamics;
mod layout;
mod output;

use super::BuildError;
use super::terrain_view::TerrainView;
use crate::airframe::multirotor::{MultirotorAero, PowerBreakdown};
use crate::atmosphere::Atmosphere;
use crate::events::{Event, Level};
use crate::frames::LocalFrame;
use crate::frames::sphere::EARTH_MEAN_RADIUS_M as EARTH_RADIUS_M;
use crate::metrics::{FlightLog, StepSample, TempChannel};
use crate::mission::quadrotor_trip::{Phase, PhaseAirspeeds, TripGuidance, TripPlan, Vertiport};
use crate::powertrain::battery::BatteryModel;
use crate::powertrain::battery_ecm::{CellParams, EcmBattery, PackParams};
use crate::powertrain::electrochem::{self, ElectrochemPack};
use crate::powertrain::shepherd::{self, ShepherdPack};
use crate::runner::{Outcome, Simulation, Step};
use crate::scenario::multirotor::{BatteryModelChoice, MultirotorMission, PowerNormalisation};
use crate::scenario::{LoadedScene, SceneError};
use crate::time::Clock;
use crate::wind::SteadyWind;
use asset::QuadrotorAsset;
use dynamics::{Air, PointMass};

fn scene_error(e: SceneError) -> BuildError {
    match e {
        SceneError::Invalid {
            file,
            field,
            message,
        } => BuildError::Scene {
            file,
            field,
            message,
        },
        other => BuildError::Other(other.to_string()),
    }
}

/// The pack the trip draws from.
#[derive(Debug, Clone)]
pub enum QuadBattery {
    Electrochem(Box<ElectrochemPack>),
    Shepherd(ShepherdPack),
    Ecm(Box<EcmBattery>),
}

impl QuadBattery {
    pub fn model(&self) -> &dyn BatteryModel {
        match self {
            QuadBattery::Electrochem(b) => b.as_ref(),
            QuadBattery::Shepherd(b) => b,
            QuadBattery::Ecm(b) => b.as_ref(),
        }
    }
    pub fn model_mut(&mut self) -> &mut dyn BatteryModel {
        match self {
            QuadBattery::Electrochem(b) => b.as_mut(),
            QuadBattery::Shepherd(b) => b,
            QuadBattery::Ecm(b) => b.as_mut(),
        }
    }
    /// The voltage the model reports after its last step (electrochem: the dynamic output;
    /// Shepherd: the terminal voltage at the last current), V.
    pub fn voltage_v(&self, last_current_a: f64) -> f64 {
        match self {
            QuadBattery::Electrochem(b) => b.voltage_v(),
            QuadBattery::Shepherd(b) => b.terminal_voltage_v(last_current_a),
            QuadBattery::Ecm(b) => b.terminal_voltage_v(last_current_a),
        }
    }
    pub fn nominal_voltage_v(&self) -> f64 {
        match self {
            QuadBattery::Electrochem(b) => b.nominal_voltage_v(),
            QuadBattery::Shepherd(b) => b.nominal_voltage_v(),
            // mean open-circuit voltage over SOC 0…1
            QuadBattery::Ecm(b) => {
                (0..200)
                    .map(|k| b.ocv_at((k as f64 + 0.5) / 200.0))
                    .sum::<f64>()
                    / 200.0
            }
        }
    }
}

/// Steady air: ISA+ΔT and the scene's steady wind, its speed varying with height above the
/// ground (the terrain where there is data, else the pad elevations interpolated along the route).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TripAir {
    pub atmosphere: Atmosphere,
    pub wind: SteadyWind,
}

impl TripAir {
    /// Wind over the ground (ENU) at an altitude, with the ground height there.
    pub fn wind_enu_at(&self, alt_msl_m: f64, ground_msl_m: f64) -> [f64; 3] {
        if self.wind.is_calm() {
            return [0.0; 3];
        }
        let w = self.wind.ned_mps(alt_msl_m - ground_msl_m);
        [w.y, w.x, -w.z]
    }
}

/// Air held constant over one integration step (density and wind at the step's start; the
/// altitude changes by at most a few metres in a step).
#[derive(Debug, Clone, Copy, PartialEq)]
struct StepAir {
    density_kg_m3: f64,
    wind_enu_mps: [f64; 3],
}

impl Air for StepAir {
    fn density_kg_m3(&self, _alt_msl_m: f64) -> f64 {
        self.density_kg_m3
    }
    fn wind_enu_mps(&self, _alt_msl_m: f64) -> [f64; 3] {
        self.wind_enu_mps
    }
}

/// Time, energy and power of one phase.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct PhaseTotals {
    pub duration_s: f64,
    /// Vehicle electrical energy, J.
    pub energy_j: f64,
}

/// What the last tick computed (recorded at the following output tick).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
struct TickOut {
    power: PowerBreakdown,
    electric_w: f64,
    battery_w: f64,
    current_a: f64,
    thrust_n: f64,
    pitch_rad: f64,
    bank_rad: f64,
    heading_rad: f64,
    airspeed_mps: f64,
    s_m: f64,
    to_go_m: f64,
}

/// A built quadrotor trip.
#[derive(Debug)]
pub struct QuadrotorSim {
    pub name: String,
    pub asset: QuadrotorAsset,
    pub aero: MultirotorAero,
    pub mass_kg: f64,
    pub drive_efficiency: f64,
    pub air: TripAir,
    pub terrain: TerrainView,
    pub frame: LocalFrame,
    pub guidance: TripGuidance,
    pub state: PointMass,
    pub battery: QuadBattery,
    pub battery_model: BatteryModelChoice,
    pub topology: crate::powertrain::battery::PackTopology,
    /// Battery power ÷ vehicle electrical power.
    pub power_scale: f64,
    /// Planned steady-cruise electrical power (best-range speed at cruise altitude), W.
    pub cruise_power_w: f64,
    dt_s: f64,
    output_every: u64,
    max_time_s: f64,
    out: TickOut,
    phase_totals: [PhaseTotals; 6],
    flight_time_s: f64,
    /// The common metrics (distance, battery energy, temperatures, path for the terrain
    /// check), accumulated at every tick.
    log: FlightLog,
    max_electric_w: f64,
    min_voltage_v: f64,
    /// (time, phase) of every phase entry.
    phase_log: Vec<(f64, Phase)>,
    /// (t_s, mean vehicle electrical power W over the interval from t_s to the next sample),
    /// the input of the pack-normalisation study ([`crate::mission::quadrotor_trip::study`]).
    power_history: PowerHistory,
}

/// The longest interval one power-history sample stands for, s: the reference step, so the
/// shipped scenes keep one sample per tick, while a run at `dt_s = 1e-5` keeps 5 per second
/// instead of 100,000 (issue 14: it grew by ≈ 10 MB/s whatever the output rate).
const POWER_HISTORY_INTERVAL_S: f64 = 0.2;

/// Electrical power averaged over intervals of [`POWER_HISTORY_INTERVAL_S`]: energy is kept
/// (each sample holds until the next), memory grows with flight time, not with ticks.
#[derive(Debug, Clone, Default)]
struct PowerHistory {
    samples: Vec<(f64, f64)>,
    start_s: f64,
    energy_j: f64,
    span_s: f64,
}

impl PowerHistory {
    fn push(&mut self, t_s: f64, power_w: f64, dt_s: f64) {
        if self.span_s == 0.0 {
            self.start_s = t_s;
        }
        self.energy_j += power_w * dt_s;
        self.span_s += dt_s;
        if self.span_s >= POWER_HISTORY_INTERVAL_S * (1.0 - 1e-9) {
            self.samples
                .push((self.start_s, self.energy_j / self.span_s));
            self.energy_j = 0.0;
            self.span_s = 0.0;
        }
    }
}

fn invalid(loaded: &LoadedScene, field: &str, message: String) -> BuildError {
    BuildError::Scene {
        file: loaded.path.display().to_string(),
        field: field.into(),
        message,
    }
}

/// Build the scene as a runnable simulation (the lead's `kind = "quadrotor"` entry point).
pub fn build(loaded: &LoadedScene) -> Result<Box<dyn Simulation>, BuildError> {
    Ok(Box::new(build_quadrotor(loaded)?))
}

/// Build the concrete simulation (tests and studies read its fields).
pub fn build_quadrotor(loaded: &LoadedScene) -> Result<QuadrotorSim, BuildError> {
    let scene = &loaded.scene;
    let mission: &MultirotorMission = scene.multirotor.as_ref().ok_or_else(|| {
        invalid(
            loaded,
            "multirotor",
            "a quadrotor scene needs a [multirotor] section".into(),
        )
    })?;
    crate::scenario::multirotor::validate(mission, scene, &loaded.path).map_err(scene_error)?;
    let asset_path = loaded.resolve(&scene.aircraft.asset);
    let asset = asset::load_quadrotor_asset(&asset_path)?;
    let aero = asset.aero();
    let mass_kg = scene.aircraft.mass_kg.unwrap_or(asset.mass.gross_mass_kg);
    let atmosphere = Atmosphere::with_delta(scene.atmosphere.isa_delta_c);

    let vertiport = |ident: &str| -> Vertiport {
        let a = scene
            .airports
            .iter()
            .find(|a| a.ident == ident)
            .expect("validated");
        Vertiport {
            ident: a.ident.clone(),
            lat_rad: a.lat_deg.to_radians(),
            lon_rad: a.lon_deg.to_radians(),
            elevation_msl_m: crate::units::ft_to_m(a.elevation_ft),
        }
    };
    let (from, to) = (vertiport(&mission.from), vertiport(&mission.to));
    let prof = mission.profile;
    let rho = |h: f64| atmosphere.at(h).density_kg_m3;
    let h_c = mission.cruise_alt_msl_m;
    let v_me = |h: f64| aero.max_endurance_speed_mps(rho(h), mass_kg);
    let speeds = PhaseAirspeeds {
        climb_mps: prof
            .climb_airspeed_mps
            .unwrap_or_else(|| v_me(0.5 * (from.elevation_msl_m + h_c))),
        cruise_mps: prof
            .cruise_airspeed_mps
            .unwrap_or_else(|| aero.best_range_speed_mps(rho(h_c), mass_kg)),
        descent_mps: prof
            .descent_airspeed_mps
            .unwrap_or_else(|| v_me(0.5 * (to.elevation_msl_m + h_c))),
        approach_mps: prof.approach_airspeed_mps.unwrap_or_else(|| {
            v_me(
                to.elevation_msl_m + 0.5 * (prof.approach_start_agl_m + prof.vertical_height_agl_m),
            )
        }),
    };
    let plan = TripPlan::new(from.clone(), to.clone(), h_c, prof, speeds)
        .map_err(|e| invalid(loaded, &format!("multirotor.{}", e.field), e.message))?;

    // battery
    let init = &scene.aircraft.battery;
    let topology = mission.battery.topology.unwrap_or(asset.battery.topology);
    let cell_path = |default: &std::path::Path| match &mission.battery.cell_asset {
        Some(p) => loaded.resolve(p),
        None => crate::assets::resolve_relative(&asset_path, default),
    };
    let oat_c = atmosphere.oat_c(from.elevation_msl_m);
    let temp0_c = init.initial_temp_c.unwrap_or(oat_c);
    let pack_err = |field: String, message: String| {
        invalid(loaded, &format!("multirotor.battery.{field}"), message)
    };
    let mut battery = match mission.battery.model {
        BatteryModelChoice::Electrochem => {
            let cell = electrochem::load_cell_asset(&cell_path(&asset.battery.electrochem_cell))?;
            let mut pack = ElectrochemPack::new(cell.params, topology, init.initial_soc, init.soh)
                .map_err(|e| pack_err(e.field, e.message))?;
            pack.set_ambient_temp_c(oat_c);
            QuadBattery::Electrochem(Box::new(pack))
        }
        BatteryModelChoice::Shepherd => {
            let (_, p) = shepherd::load_asset(&cell_path(&asset.battery.shepherd_cell))?;
            let pack = ShepherdPack::new(p, topology, init.initial_soc, init.soh)
                .map_err(|e| pack_err(e.field, e.message))?;
            QuadBattery::Shepherd(pack)
        }
        BatteryModelChoice::Ecm => {
            let Some(default_cell) = asset.battery.ecm_cell.as_deref() else {
                return Err(invalid(
                    loaded,
                    "multirotor.battery.cell_asset",
                    "the aircraft asset names no `battery.ecm_cell`: give one here".into(),
                ));
            };
            if topology.cell_capacity_scale != 1.0 {
                return Err(invalid(
                    loaded,
                    "multirotor.battery.topology.cell_capacity_scale",
                    "the equivalent-circuit pack is built of whole cells: it must be 1".into(),
                ));
            }
            let path = cell_path(default_cell);
            let cell: CellParams = crate::assets::load_toml(&path)?;
            let pack = PackParams {
                cells_series: topology.cells_series,
                cells_parallel: topology.cells_parallel,
                cutoff_voltage_v: topology.cells_series as f64 * cell.min_voltage_v,
                // k_R of battery_ecm's docs (from NASA's EOL model rates)
                resistance_growth_per_soh_loss: 6.48,
            };
            let b = EcmBattery::new(&cell, &pack, init.soh, init.initial_soc, temp0_c)
                .map_err(|e| BuildError::Other(format!("{}: {e}", path.display())))?;
            QuadBattery::Ecm(Box::new(b))
        }
    };
    battery.model_mut().set_temp_c(temp0_c);

    let cruise_power_w = aero
        .steady_power(rho(h_c), mass_kg, speeds.cruise_mps, 0.0)
        .total_w
        / asset.drive.efficiency;
    let power_scale = match mission.power_normalisation {
        PowerNormalisation::None => 1.0,
        PowerNormalisation::CruiseCRate { c_rate } => {
            c_rate * battery.model().capacity_ah() * battery.nominal_voltage_v() / cruise_power_w
        }
    };

    let dt_s = scene.sim.dt_s.unwrap_or(0.2);
    let output_hz = scene.sim.output_hz.unwrap_or(10.0);
    let output_every = ((1.0 / (output_hz * dt_s)).round() as u64).max(1);
    let max_time_s = scene.sim.max_time_s.unwrap_or(4.0 * 3600.0);
    let air = TripAir {
        atmosphere,
        wind: SteadyWind::from_config(&scene.wind),
    };
    let terrain = TerrainView::for_scene(loaded).map_err(BuildError::Other)?;
    let state = PointMass {
        lat_rad: from.lat_rad,
        lon_rad: from.lon_rad,
        alt_msl_m: from.elevation_msl_m,
        vel_enu_mps: [0.0; 3],
    };
    let v0 = battery.model().open_circuit_voltage_v();
    let drive_efficiency = asset.drive.efficiency;
    let frame = LocalFrame::new(scene.origin.lat_deg, scene.origin.lon_deg);
    let start = frame.enu_from_geodetic(&crate::frames::Geodetic::new(
        state.lat_rad.to_degrees(),
        state.lon_rad.to_degrees(),
        state.alt_msl_m,
    ));
    let start_enu_m = [start.x, start.y, start.z];
    Ok(QuadrotorSim {
        name: scene.name.clone(),
        aero,
        mass_kg,
        drive_efficiency,
        air,
        terrain,
        frame,
        guidance: TripGuidance::new(plan),
        state,
        battery,
        battery_model: mission.battery.model,
        topology,
        power_scale,
        cruise_power_w,
        dt_s,
        output_every,
        max_time_s,
        out: TickOut::default(),
        phase_totals: [PhaseTotals::default(); 6],
        flight_time_s: 0.0,
        log: {
            let mut log = FlightLog::new(
                start_enu_m,
                vec![TempChannel::new("battery", None)],
                &[temp0_c],
            );
            log.event(
                0.0,
                "mission/phase",
                Level::Info,
                Phase::VerticalTakeoff.name(),
            );
            log
        },
        max_electric_w: 0.0,
        min_voltage_v: v0,
        phase_log: vec![(0.0, Phase::VerticalTakeoff)],
        power_history: PowerHistory::default(),
        asset,
    })
}

impl QuadrotorSim {
    pub fn plan(&self) -> &TripPlan {
        &self.guidance.plan
    }

    /// Local ENU display position of a state, m.
    pub fn enu_m(&self, x: &PointMass) -> [f64; 3] {
        let p = self.frame.enu_from_geodetic(&crate::frames::Geodetic::new(
            x.lat_rad.to_degrees(),
            x.lon_rad.to_degrees(),
            x.alt_msl_m,
        ));
        [p.x, p.y, p.z]
    }

    /// Ground height under a state, m MSL, and whether it came from terrain data (else the
    /// pad elevations interpolated along the route).
    pub fn ground_msl_m(&self, x: &PointMass) -> (f64, bool) {
        let p = self.enu_m(x);
        if let Some(h) = self.terrain.height_msl_m(p[0], p[1]) {
            return (h, true);
        }
        let plan = self.plan();
        let to_go = crate::frames::sphere::distance_m(
            x.lat_rad,
            x.lon_rad,
            plan.to.lat_rad,
            plan.to.lon_rad,
        );
        let f = (1.0 - to_go / plan.distance_m).clamp(0.0, 1.0);
        (
            plan.from.elevation_msl_m + f * (plan.to.elevation_msl_m - plan.from.elevation_msl_m),
            false,
        )
    }
    pub fn phase_totals(&self) -> &[PhaseTotals; 6] {
        &self.phase_totals
    }
    /// (t_s, mean electrical power W until the next sample): one sample per
    /// `POWER_HISTORY_INTERVAL_S` (0.2 s) of flight, or per tick when the step is longer.
    pub fn power_history(&self) -> &[(f64, f64)] {
        &self.power_history.samples
    }
    /// (time, phase) of every phase entry.
    pub fn phase_log(&self) -> &[(f64, Phase)] {
        &self.phase_log
    }

    fn exhausted(&self, t_s: f64, phase: Phase, what: String) -> Step {
        Step::End(Outcome::EnergyExhausted {
            t_s,
            what: format!("phase `{}`: {what}", phase.name()),
        })
    }
}

impl Simulation for QuadrotorSim {
    fn dt_s(&self) -> f64 {
        self.dt_s
    }

    fn step(&mut self, clock: &Clock) -> Step {
        let t = clock.t_s();
        let dt = self.dt_s;
        let x = self.state;
        let ground = self.ground_msl_m(&x);
        let wind = self.air.wind_enu_at(x.alt_msl_m, ground.0);
        let step_air = StepAir {
            density_kg_m3: self.air.atmosphere.at(x.alt_msl_m).density_kg_m3,
            wind_enu_mps: wind,
        };
        let k = crate::mission::quadrotor_trip::Kinematics {
            lat_rad: x.lat_rad,
            lon_rad: x.lon_rad,
            alt_msl_m: x.alt_msl_m,
            vel_enu_mps: x.vel_enu_mps,
        };
        let cmd = self.guidance.update(t, dt, &k, wind);
        if let Some(p) = cmd.entered {
            self.phase_log.push((t, p));
            self.log.event(t, "mission/phase", Level::Info, p.name());
        }
        let f = self.aero.flat_plate_area_m2;
        let thrust = dynamics::thrust_for_accel(&x, cmd.accel_enu_mps2, self.mass_kg, &step_air, f);
        let (t_n, pitch, bank) = dynamics::tpp_controls(thrust, cmd.heading_rad);
        let va = [
            x.vel_enu_mps[0] - wind[0],
            x.vel_enu_mps[1] - wind[1],
            x.vel_enu_mps[2] - wind[2],
        ];
        let v_air = (va[0] * va[0] + va[1] * va[1] + va[2] * va[2]).sqrt();
        let sin_a = if v_air > 1e-9 && t_n > 0.0 {
            (thrust[0] * va[0] + thrust[1] * va[1] + thrust[2] * va[2]) / (t_n * v_air)
        } else {
            0.0
        };
        let power = self.aero.power(step_air.density_kg_m3, t_n, v_air, sin_a);
        let electric_w = power.total_w.max(0.0) / self.drive_efficiency;
        let battery_w = electric_w * self.power_scale;
        let phase = cmd.phase;
        let Some(current_a) = self.battery.model().current_for_power(battery_w) else {
            let b = self.battery.model();
            // V(I) = E − R·I: the most it can give above cut-off Vc
            let e = b.terminal_voltage_v(0.0);
            let r = e - b.terminal_voltage_v(1.0);
            let vc = b.cutoff_voltage_v();
            let p_max_kw = if r.is_nan() || r <= 0.0 || e <= vc {
                0.0
            } else if vc <= 0.5 * e {
                e * e / (4.0 * r) / 1e3
            } else {
                vc * (e - vc) / r / 1e3
            };
            return self.exhausted(
                t,
                phase,
                format!(
                    "the battery cannot deliver {:.1} kW at t = {t:.1} s (SOC {:.3}, at most ≈ {p_max_kw:.1} kW above {:.1} V cut-off)",
                    battery_w / 1e3,
                    b.soc(),
                    b.cutoff_voltage_v()
                ),
            );
        };
        self.battery.model_mut().step_current(current_a, dt);
        let next = dynamics::step(&x, dt, thrust, self.mass_kg, &step_air, f);
        if !next.is_finite() || !power.total_w.is_finite() {
            return Step::End(Outcome::Diverged {
                t_s: t,
                what: format!("non-finite state in phase `{}`", phase.name()),
            });
        }
        // accounting
        let pt = &mut self.phase_totals[phase.index()];
        pt.duration_s += dt;
        pt.energy_j += electric_w * dt;
        self.flight_time_s += dt;
        let (vh0, vh1) = (
            x.vel_enu_mps[0].hypot(x.vel_enu_mps[1]),
            next.vel_enu_mps[0].hypot(next.vel_enu_mps[1]),
        );
        let ground_step_m = 0.5 * (vh0 + vh1) * dt * EARTH_RADIUS_M
            / (EARTH_RADIUS_M + 0.5 * (x.alt_msl_m + next.alt_msl_m));
        self.max_electric_w = self.max_electric_w.max(electric_w);
        let v_now = self.battery.voltage_v(current_a);
        self.min_voltage_v = self.min_voltage_v.min(v_now);
        self.power_history.push(t, electric_w, dt);
        self.state = next;
        let p_enu = self.enu_m(&next);
        self.log.step(&StepSample {
            t_end_s: t + dt,
            dt_s: dt,
            ground_step_m,
            pos_enu_m: p_enu,
            battery_power_w: battery_w,
            temps_c: &[self.battery.model().temp_c()],
        });
        if !matches!(phase, Phase::VerticalTakeoff | Phase::VerticalLanding)
            && let Some(h) = self.terrain.height_msl_m(p_enu[0], p_enu[1])
            && next.alt_msl_m < h
        {
            return Step::End(Outcome::Crashed {
                t_s: t + dt,
                what: format!(
                    "terrain impact in phase `{}` at {:.0} m MSL (terrain {h:.0} m)",
                    phase.name(),
                    next.alt_msl_m
                ),
            });
        }
        self.out = TickOut {
            power,
            electric_w,
            battery_w,
            current_a,
            thrust_n: t_n,
            pitch_rad: pitch,
            bank_rad: bank,
            heading_rad: cmd.heading_rad,
            airspeed_mps: v_air,
            s_m: cmd.s_m,
            to_go_m: cmd.to_go_m,
        };
        if v_now.is_nan() || v_now < self.battery.model().cutoff_voltage_v() {
            return self.exhausted(
                t + dt,
                phase,
                format!(
                    "end of discharge at t = {:.1} s: terminal voltage {v_now:.1} V below the {:.1} V cut-off (SOC {:.3})",
                    t + dt,
                    self.battery.model().cutoff_voltage_v(),
                    self.battery.model().soc()
                ),
            );
        }
        if cmd.finished {
            return Step::End(Outcome::Completed { t_s: t + dt });
        }
        Step::Continue
    }

    fn record(&self, rec: &mut dyn crate::recorder::Recorder) {
        output::record(self, rec);
    }

    fn take_events(&mut self) -> Vec<Event> {
        self.log.take_events()
    }

    fn record_static(&self, rec: &mut dyn crate::recorder::Recorder) {
        output::record_static(self, rec);
    }

    fn metrics(
        &self,
        _series: &crate::recorder::MemoryRecorder,
        outcome: &Outcome,
    ) -> serde_json::Map<String, serde_json::Value> {
        output::metrics(self, outcome)
    }

    fn max_time_s(&self) -> f64 {
        self.max_time_s
    }

    fn layout(&self) -> Option<crate::recorder::layout::Layout> {
        Some(layout::layout())
    }
    fn output_every_ticks(&self) -> u64 {
        self.output_every
    }
}

#[cfg(test)]
mod tests {
    use super::PowerHistory;

    /// Issue 14: at `dt_s = 1e-5` the history kept 100,000 samples per second of flight; now
    /// it keeps 5, and the energy they stand for is the energy of the ticks (∫ P dt of a ramp
    /// P = 1000·t W over 1 s is 500 J), each sample's power the mean over its interval.
    #[test]
    fn power_history_is_bounded_by_flight_time_and_keeps_energy() {
        let mut h = PowerHistory::default();
        let dt = 1e-5;
        for k in 0..100_000 {
            let t = k as f64 * dt;
            h.push(t, 1000.0 * (t + 0.5 * dt), dt);
        }
        assert_eq!(h.samples.len(), 5);
        let energy_j: f64 = h.samples.iter().map(|(_, p)| p * 0.2).sum();
        assert!((energy_j - 500.0).abs() < 1e-6, "{energy_j}");
        assert!((h.samples[1].0 - 0.2).abs() < 1e-9);
        assert!((h.samples[1].1 - 300.0).abs() < 1e-6, "{:?}", h.samples[1]);
        // at the reference step every tick is its own sample, as before
        let mut h = PowerHistory::default();
        for k in 0..10 {
            h.push(k as f64 * 0.2, k as f64, 0.2);
        }
        assert_eq!(h.samples.len(), 10);
        assert_eq!(h.samples[7], (7.0 * 0.2, 7.0));
    }
}
