//! The runnable hybrid mission ([`HybridSim`]): segments, per-tick powertrain split, energy
//! ledger, recording and metrics.

use super::BuildError;
use super::asset::{BatterySpec, HybridAircraftAsset, invalid};
use super::flight::{Airframe, Condition, FlightPower, required_power};
use crate::atmosphere::Atmosphere;
use crate::frames::sphere;
use crate::metrics::{FlightLog, StepSample};
use crate::powertrain::battery::BatteryModel;
use crate::powertrain::engine::FuelKind;
use crate::powertrain::hybrid::{
    Architecture, BatteryOverride, Demand, Flows, Powertrain, PropellerModel, RechargeRule,
    SplitContext, Strategy, StrategyState,
};
use crate::recorder::{MemoryRecorder, Recorder};
use crate::runner::{Outcome, Simulation, Step};
use crate::scenario::hybrid::{HybridMission, HybridSegmentKind};
use crate::scenario::{BatteryInit, LoadedScene};
use crate::time::Clock;
use crate::wind::wind_triangle_deg;
use serde_json::{Map, Value, json};

/// Makes the battery model an asset names (scaled to its pack), at the scene's initial state.
pub type BatteryFactory =
    dyn Fn(&BatterySpec, &BatteryInit, f64) -> Result<Box<dyn BatteryModel>, String> + Sync;

/// The Shepherd/Tremblay battery of the asset (`crate::powertrain::shepherd`).
pub fn default_battery_factory(
    spec: &BatterySpec,
    init: &BatteryInit,
    ambient_c: f64,
) -> Result<Box<dyn BatteryModel>, String> {
    super::battery_link::shepherd_from_spec(spec, init, ambient_c)
}

/// Overrides for studies (sizing sweeps) on top of the scene and asset.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct HybridSimConfig {
    pub architecture: Option<Architecture>,
    pub engine_max_power_w: Option<f64>,
    pub motor_max_power_w: Option<f64>,
    pub battery: Option<BatterySpec>,
    pub fuel_load_kg: Option<f64>,
    pub takeoff_mass_kg: Option<f64>,
    /// Skip per-tick recording work (metrics only).
    pub quiet: bool,
}

/// Energy integrals of a run, J. Sources: fuel (LHV) and battery (open-circuit voltage × current).
#[derive(Debug, Clone, Copy, Default, PartialEq, serde::Serialize)]
pub struct EnergyLedger {
    pub fuel_j: f64,
    pub battery_chem_j: f64,
    pub battery_terminal_j: f64,
    pub battery_discharged_j: f64,
    pub battery_charged_j: f64,
    pub engine_shaft_j: f64,
    pub propulsor_shaft_j: f64,
    pub thrust_j: f64,
    pub aux_j: f64,
    pub loss_engine_j: f64,
    pub loss_generator_j: f64,
    pub loss_gen_converter_j: f64,
    pub loss_gearbox_j: f64,
    pub loss_battery_internal_j: f64,
    pub loss_battery_path_j: f64,
    pub loss_motor_converter_j: f64,
    pub loss_motor_j: f64,
    pub loss_propeller_j: f64,
}

impl EnergyLedger {
    pub fn losses_j(&self) -> f64 {
        self.loss_engine_j
            + self.loss_generator_j
            + self.loss_gen_converter_j
            + self.loss_gearbox_j
            + self.loss_battery_internal_j
            + self.loss_battery_path_j
            + self.loss_motor_converter_j
            + self.loss_motor_j
            + self.loss_propeller_j
    }
    /// (sources − (useful + losses)) / sources.
    pub fn closure_error(&self) -> f64 {
        let src = self.fuel_j + self.battery_chem_j;
        let sink = self.thrust_j + self.aux_j + self.losses_j();
        (src - sink) / src.abs().max(1e-9)
    }
}

#[derive(Debug, Clone, Copy, PartialEq)]
enum Course {
    Fixed(f64),
    To { lat: f64, lon: f64 },
    Reciprocal(usize),
    Hold,
}

#[derive(Debug, Clone, Copy)]
struct Seg {
    kind: HybridSegmentKind,
    tas_mps: Option<f64>,
    course: Course,
    end_at_target: bool,
    to_alt_m: Option<f64>,
    rate_mps: f64,
    duration_s: Option<f64>,
    distance_m: Option<f64>,
    until_fuel: bool,
    wind_from_deg: f64,
    wind_speed_mps: f64,
    battery_override: Option<BatteryOverride>,
    sfc_g_per_kwh: Option<f64>,
    prop_eff: Option<f64>,
}

#[derive(Debug, Clone, Default, serde::Serialize)]
struct SegStats {
    name: String,
    kind: String,
    start_s: f64,
    duration_s: f64,
    distance_m: f64,
    fuel_kg: f64,
    battery_kwh: f64,
    shaft_energy_j: f64,
    max_shaft_w: f64,
    end_course_deg: f64,
    end_alt_m: f64,
}

#[derive(Debug, Clone, Copy, Default)]
struct Last {
    fp: FlightPower,
    flows: Flows,
    fuel_kg_s: f64,
    engine_speed_rad_s: f64,
    current_a: f64,
    voltage_v: f64,
    tas_mps: f64,
    gs_mps: f64,
    heading_deg: f64,
    course_deg: f64,
}

/// A hybrid mission, ready to run.
pub struct HybridSim {
    name: String,
    /// The common metrics (distance, battery energy, path for the terrain check), per tick.
    log: FlightLog,
    terrain: crate::vehicle::terrain_view::TerrainView,
    segs: Vec<Seg>,
    stats: Vec<SegStats>,
    idx: usize,
    t_seg_s: f64,
    dist_seg_m: f64,
    seg_start_tas: f64,
    prev_tas: f64,
    lat: f64,
    lon: f64,
    alt_m: f64,
    mass_kg: f64,
    fuel_kg: f64,
    fuel0_kg: f64,
    reserve_fuel_kg: f64,
    fuel: FuelKind,
    frame: crate::frames::LocalFrame,
    atmosphere: Atmosphere,
    airframe: Airframe,
    prop: PropellerModel,
    cruise_propulsors: u32,
    lift_rotors: u32,
    pt: Powertrain,
    strategy: Strategy,
    recharge: Option<RechargeRule>,
    sstate: StrategyState,
    battery: Option<Box<dyn BatteryModel>>,
    min_soc: f64,
    soc0: f64,
    last_bus_v: f64,
    ledger: EnergyLedger,
    engine_s: f64,
    dt_s: f64,
    max_time_s: f64,
    every: u64,
    last: Last,
    t_s: f64,
    fuel_out_at_s: Option<f64>,
    notes: Vec<String>,
    quiet: bool,
}

fn err(loaded: &LoadedScene, field: &str, msg: impl Into<String>) -> BuildError {
    BuildError::Scene(crate::scenario::SceneError::invalid(
        &loaded.path,
        field,
        msg,
    ))
}

impl HybridSim {
    /// Build from a scene with a battery factory and study overrides.
    pub fn from_scene(
        loaded: &LoadedScene,
        battery_factory: &BatteryFactory,
        cfg: &HybridSimConfig,
    ) -> Result<Self, BuildError> {
        crate::scenario::hybrid::validate(loaded)?;
        let scene = &loaded.scene;
        let mission: &HybridMission = scene.hybrid.as_ref().ok_or_else(|| {
            err(
                loaded,
                "hybrid",
                "a hybrid aircraft needs a [hybrid] mission section",
            )
        })?;
        let asset_path = loaded.resolve(&scene.aircraft.asset);
        let asset = HybridAircraftAsset::load(&asset_path)?;
        let arch = cfg
            .architecture
            .or(mission.architecture)
            .unwrap_or(asset.propulsion.architecture);
        if arch.has_engine() && asset.engine.is_none() {
            return Err(invalid(
                &asset_path,
                "engine",
                format!(
                    "missing engine data: a {} powertrain needs an [engine] section",
                    arch.name()
                ),
            )
            .into());
        }
        let battery_spec = cfg.battery.clone().or(asset.battery.clone());
        if arch.has_battery() && battery_spec.is_none() {
            return Err(invalid(
                &asset_path,
                "battery",
                format!("a {} powertrain needs a [battery] section", arch.name()),
            )
            .into());
        }
        // engine power: HF resizes the engine of a hybrid asset
        let mut engine_power = cfg.engine_max_power_w;
        if engine_power.is_none()
            && let Some(hf) = mission.hf
        {
            crate::powertrain::hybrid::check_hf(hf)
                .map_err(|e| err(loaded, "hybrid.hf", e.to_string()))?;
            if matches!(arch, Architecture::Series | Architecture::Parallel) {
                if hf <= 0.0 || hf >= 1.0 {
                    return Err(err(
                        loaded,
                        "hybrid.hf",
                        format!("a {} hybrid needs 0 < HF < 1, got {hf}", arch.name()),
                    ));
                }
                let p_em = cfg
                    .motor_max_power_w
                    .unwrap_or(asset.propulsion.motor_max_power_w);
                engine_power = Some(p_em * (1.0 - hf) / hf);
            }
        }
        let engine = asset.resolve_engine(&asset_path, engine_power)?;
        let pt = asset.powertrain(arch, engine.map(|e| e.model), cfg.motor_max_power_w);
        let strategy = mission
            .strategy
            .or(asset.propulsion.strategy)
            .unwrap_or(Strategy::GensetFirst);
        let fuel_kind = asset.fuel.as_ref().map_or(FuelKind::Gasoline, |f| f.kind);
        let fuel_props = fuel_kind.properties();
        let fuel_capacity_kg = mission
            .fuel_capacity_l
            .or(asset.fuel.as_ref().map(|f| f.capacity_l))
            .unwrap_or(0.0)
            * 1e-3
            * fuel_props.density_kg_per_m3;
        let fuel_kg = if !arch.has_engine() {
            0.0
        } else if let Some(f) = cfg.fuel_load_kg {
            f
        } else if let Some(f) = mission.fuel_load_kg {
            f
        } else if let Some(l) = mission.fuel_load_l {
            l * 1e-3 * fuel_props.density_kg_per_m3
        } else {
            fuel_capacity_kg
        };
        if !(fuel_kg.is_finite() && fuel_kg >= 0.0) {
            return Err(err(
                loaded,
                "hybrid.fuel_load_kg",
                format!("a negative fuel load ({fuel_kg} kg) is not possible"),
            ));
        }
        if cfg.fuel_load_kg.is_none() && fuel_kg > fuel_capacity_kg * (1.0 + 1e-9) {
            return Err(err(
                loaded,
                "hybrid.fuel_load_l",
                format!(
                    "fuel load {:.1} kg exceeds the tank capacity {:.1} kg",
                    fuel_kg, fuel_capacity_kg
                ),
            ));
        }
        // start point
        let start_name = &mission.start.at;
        let (lat, lon, field_alt_m) =
            if let Some(a) = scene.airports.iter().find(|a| &a.ident == start_name) {
                (
                    a.lat_deg,
                    a.lon_deg,
                    a.elevation_ft * crate::units::M_PER_FT,
                )
            } else if let Some(w) = scene.waypoints.iter().find(|w| &w.name == start_name) {
                (w.lat_deg, w.lon_deg, 0.0)
            } else {
                return Err(err(loaded, "hybrid.start.at", "unknown start point"));
            };
        let alt_m = mission.start.alt_m.unwrap_or(field_alt_m);
        let atmosphere = Atmosphere::with_delta(scene.atmosphere.isa_delta_c);
        let ambient_c = atmosphere.oat_c(alt_m);
        let battery = match (&battery_spec, arch.has_battery()) {
            (Some(spec), true) => Some(
                battery_factory(spec, &scene.aircraft.battery, ambient_c)
                    .map_err(|e| invalid(&asset_path, "battery", e))?,
            ),
            _ => None,
        };
        let min_soc = mission
            .min_soc
            .or(battery_spec.as_ref().map(|b| b.min_soc))
            .unwrap_or(0.05);
        let lookup = |name: &str| -> Option<(f64, f64)> {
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
        };
        let mut segs = Vec::with_capacity(mission.segments.len());
        let mut names = Vec::with_capacity(mission.segments.len());
        for (i, g) in mission.segments.iter().enumerate() {
            let course = if let Some(c) = g.course_deg {
                Course::Fixed(c)
            } else if let Some(t) = &g.to {
                let (lat, lon) = lookup(t).ok_or_else(|| {
                    err(loaded, &format!("hybrid.segments[{i}].to"), "unknown point")
                })?;
                Course::To { lat, lon }
            } else if let Some(r) = &g.reciprocal_of {
                let j = mission
                    .segments
                    .iter()
                    .position(|o| &o.name == r)
                    .unwrap_or(0);
                Course::Reciprocal(j)
            } else {
                Course::Hold
            };
            let rate = g.climb_rate_mps.or(g.descent_rate_mps).unwrap_or(0.0);
            let end_at_target = g.to.is_some()
                && g.to_alt_m.is_none()
                && g.duration_s.is_none()
                && g.distance_km.is_none()
                && !g.until_fuel;
            names.push(g.name.clone());
            segs.push(Seg {
                kind: g.kind,
                tas_mps: g.tas_mps(),
                course,
                end_at_target,
                to_alt_m: g.to_alt_m,
                rate_mps: rate,
                duration_s: g.duration_s,
                distance_m: g.distance_km.map(|d| d * 1e3),
                until_fuel: g.until_fuel,
                wind_from_deg: g.wind_from_deg.unwrap_or(scene.wind.from_deg),
                wind_speed_mps: g
                    .wind_speed_mps()
                    .unwrap_or(scene.wind.speed_kt * crate::units::MPS_PER_KT),
                battery_override: g
                    .battery_power_w
                    .map(BatteryOverride::Absolute)
                    .or(g.battery_power_fraction.map(BatteryOverride::Relative)),
                sfc_g_per_kwh: g.sfc_g_per_kwh,
                prop_eff: g.propeller_efficiency,
            });
        }
        let e_max = pt.engine.as_ref().map_or(0.0, |e| e.max_power_w());
        let recharge = mission.recharge_below_bus_v.map(|v| RechargeRule {
            below_bus_v: v,
            hysteresis_v: 0.01 * v,
            power_w: mission.recharge_power_w.unwrap_or(0.2 * e_max),
        });
        let dt_s = scene.sim.dt_s.unwrap_or(1.0);
        let out_hz = scene.sim.output_hz.unwrap_or(0.1);
        let every = ((1.0 / (out_hz * dt_s)).round() as u64).max(1);
        let base_mass = cfg
            .takeoff_mass_kg
            .or(scene.aircraft.mass_kg)
            .unwrap_or(asset.mass.takeoff_kg);
        let soc0 = battery.as_ref().map_or(0.0, |b| b.soc());
        let last_bus_v = battery.as_ref().map_or(0.0, |b| b.open_circuit_voltage_v());
        let mut notes = Vec::new();
        if scene.terrain.sources.is_empty() {
            notes.push("no terrain for this scene: terrain clearance not evaluated".to_string());
        }
        let frame = crate::frames::LocalFrame::new(scene.origin.lat_deg, scene.origin.lon_deg);
        let (e0, n0) = frame.en_from_latlon(lat, lon);
        let terrain = crate::vehicle::terrain_view::TerrainView::for_scene(loaded)
            .map_err(BuildError::Other)?;
        Ok(Self {
            name: scene.name.clone(),
            // no thermal model: no temperatures
            log: FlightLog::new([e0, n0, alt_m], Vec::new(), &[]),
            terrain,
            stats: segs
                .iter()
                .zip(&names)
                .map(|(s, n)| SegStats {
                    name: n.clone(),
                    kind: s.kind.name().into(),
                    ..SegStats::default()
                })
                .collect(),
            segs,
            idx: 0,
            t_seg_s: 0.0,
            dist_seg_m: 0.0,
            seg_start_tas: 0.0,
            prev_tas: 0.0,
            lat,
            lon,
            alt_m,
            mass_kg: base_mass,
            fuel_kg,
            fuel0_kg: fuel_kg,
            reserve_fuel_kg: mission.reserve_fuel_kg,
            fuel: fuel_kind,
            frame,
            atmosphere,
            airframe: Airframe {
                wing_area_m2: asset.airframe.wing_area_m2,
                cd0: asset.airframe.cd0,
                k: asset.airframe.k,
                cl_max: asset.airframe.cl_max,
            },
            prop: asset.propeller_model(),
            cruise_propulsors: asset.propulsion.cruise_propulsors,
            lift_rotors: asset.propulsion.lift_rotors,
            pt,
            strategy,
            recharge,
            sstate: StrategyState::default(),
            battery,
            min_soc,
            soc0,
            last_bus_v,
            ledger: EnergyLedger::default(),
            engine_s: 0.0,
            dt_s,
            max_time_s: scene.sim.max_time_s.unwrap_or(12.0 * 3600.0),
            every,
            last: Last::default(),
            t_s: 0.0,
            fuel_out_at_s: None,
            notes,
            quiet: cfg.quiet,
        })
    }

    pub fn powertrain(&self) -> &Powertrain {
        &self.pt
    }
    pub fn ledger(&self) -> &EnergyLedger {
        &self.ledger
    }
    pub fn fuel_remaining_kg(&self) -> f64 {
        self.fuel_kg.max(0.0)
    }
    pub fn soc(&self) -> f64 {
        self.battery.as_ref().map_or(0.0, |b| b.soc())
    }
    pub fn distance_m(&self) -> f64 {
        self.log.distance_m()
    }
    pub fn mass_kg(&self) -> f64 {
        self.mass_kg
    }
    pub fn position(&self) -> (f64, f64, f64) {
        (self.lat, self.lon, self.alt_m)
    }
    /// Fuel flow and battery power of the last tick (kg/s, W at the terminals).
    pub fn last_rates(&self) -> (f64, f64) {
        (self.last.fuel_kg_s, self.last.flows.batt_terminal_w)
    }
    /// The segment being flown (None after the last).
    pub fn segment_name(&self) -> Option<&str> {
        self.stats.get(self.idx).map(|s| s.name.as_str())
    }
    pub fn segment_time_s(&self, name: &str) -> Option<f64> {
        self.stats
            .iter()
            .find(|s| s.name == name)
            .map(|s| s.duration_s)
    }

    fn course_now(&self, seg: &Seg) -> f64 {
        match &seg.course {
            Course::Fixed(c) => *c,
            Course::To { lat, lon } => {
                let (d, b) = sphere::inverse_deg(self.lat, self.lon, *lat, *lon);
                if d < 1.0 { self.last.course_deg } else { b }
            }
            Course::Reciprocal(j) => crate::frames::wrap_360(self.stats[*j].end_course_deg + 180.0),
            Course::Hold => self.last.course_deg,
        }
    }

    fn segment_done(&self, seg: &Seg) -> bool {
        let dt = self.dt_s;
        let gs = self.last.gs_mps.max(0.0);
        if let Some(d) = seg.duration_s
            && self.t_seg_s >= d - 0.5 * dt
        {
            return true;
        }
        if let Some(d) = seg.distance_m
            && self.dist_seg_m >= d - 0.5 * gs * dt
        {
            return true;
        }
        if seg.until_fuel && self.t_seg_s > 0.0 && self.fuel_kg <= self.reserve_fuel_kg {
            return true;
        }
        if let Some(a) = seg.to_alt_m {
            let climbing = matches!(
                seg.kind,
                HybridSegmentKind::Climb | HybridSegmentKind::VerticalClimb
            );
            if (climbing && self.alt_m >= a - 1e-6) || (!climbing && self.alt_m <= a + 1e-6) {
                return true;
            }
        }
        if seg.end_at_target
            && let Course::To { lat, lon } = seg.course
        {
            let (d, _) = sphere::inverse_deg(self.lat, self.lon, lat, lon);
            if self.t_seg_s > 0.0 && d <= 0.5 * gs * dt + 1e-3 {
                return true;
            }
        }
        false
    }

    fn advance_segment(&mut self) {
        let s = &mut self.stats[self.idx];
        s.end_course_deg = self.last.course_deg;
        s.end_alt_m = self.alt_m;
        let text = match self.stats.get(self.idx + 1) {
            Some(next) => format!("end {}; begin {}", self.stats[self.idx].name, next.name),
            None => format!("end {}", self.stats[self.idx].name),
        };
        self.log
            .event(self.t_s, "hybrid/segment", crate::events::Level::Info, text);
        self.idx += 1;
        self.t_seg_s = 0.0;
        self.dist_seg_m = 0.0;
        self.seg_start_tas = self.prev_tas;
        if let Some(next) = self.stats.get_mut(self.idx) {
            next.start_s = self.t_s;
        }
    }

    fn seg_name(&self) -> &str {
        self.stats.get(self.idx).map_or("", |s| s.name.as_str())
    }

    fn fail_energy(&self, what: String) -> Step {
        Step::End(Outcome::EnergyExhausted {
            t_s: self.t_s,
            what: format!(
                "segment '{}' at t = {:.0} s: {what}",
                self.seg_name(),
                self.t_s
            ),
        })
    }

    fn tick(&mut self) -> Step {
        let dt = self.dt_s;
        loop {
            let Some(seg) = self.segs.get(self.idx) else {
                return Step::End(Outcome::Completed { t_s: self.t_s });
            };
            if self.segment_done(seg) {
                self.advance_segment();
                continue;
            }
            break;
        }
        let seg = self.segs[self.idx];
        // flight condition
        let (tas, accel) = match seg.kind {
            k if k.is_rotor_borne() => (0.0, 0.0),
            HybridSegmentKind::Transition => {
                let v1 = seg.tas_mps.unwrap_or(0.0);
                let d = seg.duration_s.unwrap_or(1.0);
                let s = ((self.t_seg_s + 0.5 * dt) / d).clamp(0.0, 1.0);
                (
                    self.seg_start_tas + (v1 - self.seg_start_tas) * s,
                    (v1 - self.seg_start_tas) / d,
                )
            }
            _ => (seg.tas_mps.unwrap_or(0.0), 0.0),
        };
        let mut rate = match seg.kind {
            HybridSegmentKind::Climb | HybridSegmentKind::VerticalClimb => seg.rate_mps,
            HybridSegmentKind::Descent | HybridSegmentKind::VerticalDescent => -seg.rate_mps,
            _ => 0.0,
        };
        if let Some(a) = seg.to_alt_m {
            // last step of a climb/descent: only what is left
            let left = a - self.alt_m;
            if rate.abs() * dt > left.abs() {
                rate = left / dt;
            }
        }
        let course = self.course_now(&seg);
        let (gs, wca) = if seg.kind.is_rotor_borne() {
            (0.0, 0.0)
        } else if seg.kind == HybridSegmentKind::Transition {
            (tas, 0.0)
        } else {
            match wind_triangle_deg(tas, course, seg.wind_from_deg, seg.wind_speed_mps) {
                Some(x) => x,
                None => {
                    return Step::End(Outcome::Diverged {
                        t_s: self.t_s,
                        what: format!(
                            "segment '{}': the wind ({:.1} m/s from {:.0}°) is too strong for {:.1} m/s TAS on course {:.0}°",
                            self.seg_name(),
                            seg.wind_speed_mps,
                            seg.wind_from_deg,
                            tas,
                            course
                        ),
                    });
                }
            }
        };
        let rho = self.atmosphere.at(self.alt_m).density_kg_m3;
        let cond = Condition {
            mass_kg: self.mass_kg,
            rho_kg_m3: rho,
            tas_mps: tas,
            climb_rate_mps: rate,
            accel_mps2: accel,
            rotor_borne: seg.kind.is_rotor_borne(),
            transition: seg.kind == HybridSegmentKind::Transition,
        };
        let fp = match required_power(
            &self.airframe,
            &self.prop,
            seg.prop_eff,
            self.cruise_propulsors,
            self.lift_rotors,
            &cond,
        ) {
            Ok(fp) => fp,
            Err(e) => {
                return Step::End(Outcome::Diverged {
                    t_s: self.t_s,
                    what: format!("segment '{}': {e}", self.seg_name()),
                });
            }
        };
        let demand = Demand {
            shaft_w: fp.shaft_w,
            shaft_omega_rad_s: fp.shaft_omega_rad_s,
            propulsors: fp.propulsors,
        };
        let soc = self.soc();
        let mut ctx = SplitContext {
            bus_voltage_v: self.last_bus_v,
            soc,
            fuel_available: self.fuel_kg > 0.0,
            battery_depleted: self.battery.is_some() && soc <= self.min_soc,
            battery_override: seg.battery_override,
            force_engine_max: false,
        };
        self.pt.update_state(
            &self.strategy,
            self.recharge.as_ref(),
            &ctx,
            &mut self.sstate,
        );
        let mut attempt = 0;
        let (flows, current) = loop {
            let flows = match self.pt.split(
                &self.strategy,
                self.recharge.as_ref(),
                &self.sstate,
                &demand,
                &ctx,
            ) {
                Ok(f) => f,
                Err(e) => return self.fail_energy(e),
            };
            let current = match &self.battery {
                None => Some(0.0),
                Some(b) => {
                    let p = flows.batt_terminal_w;
                    if p > 0.0 && b.soc() <= self.min_soc {
                        None
                    } else if p == 0.0 {
                        Some(0.0)
                    } else {
                        b.current_for_power(p)
                    }
                }
            };
            match current {
                Some(i) => break (flows, i),
                None if attempt == 0 && self.pt.engine.is_some() && ctx.fuel_available => {
                    ctx.force_engine_max = true;
                    attempt += 1;
                }
                None => {
                    let b = self.battery.as_ref().map_or(0.0, |b| b.soc());
                    return self.fail_energy(format!(
                            "the battery cannot deliver {:.2} kW at its terminals (SOC {:.3}, floor {:.3}){}",
                            flows.batt_terminal_w * 1e-3,
                            b,
                            self.min_soc,
                            if self.pt.engine.is_some() && !ctx.fuel_available { "; no fuel left" } else { "" }
                        ),
                    );
                }
            }
        };
        // engine
        let speed = self.pt.engine_speed_choice(&self.strategy, &demand);
        let ep = match &self.pt.engine {
            Some(e) if flows.engine_shaft_w > 0.0 => {
                match e.operate(flows.engine_shaft_w, speed, seg.sfc_g_per_kwh) {
                    Ok(p) => p,
                    Err(m) => return self.fail_energy(format!("engine: {m}")),
                }
            }
            _ => crate::powertrain::hybrid::EnginePoint {
                fuel_kg_s: 0.0,
                speed_rad_s: 0.0,
                torque_nm: 0.0,
            },
        };
        // battery
        let (ocv, v_term) = match &self.battery {
            Some(b) => (b.open_circuit_voltage_v(), b.terminal_voltage_v(current)),
            None => (0.0, 0.0),
        };
        if let Some(b) = self.battery.as_mut() {
            b.step_current(current, dt);
        }
        // ledger
        let lhv = self.fuel.properties().lhv_j_per_kg;
        let l = &mut self.ledger;
        let fuel_j = ep.fuel_kg_s * dt * lhv;
        l.fuel_j += fuel_j;
        l.engine_shaft_j += flows.engine_shaft_w * dt;
        l.loss_engine_j += fuel_j - flows.engine_shaft_w * dt;
        l.battery_chem_j += ocv * current * dt;
        let term_w = v_term * current;
        l.battery_terminal_j += term_w * dt;
        if term_w >= 0.0 {
            l.battery_discharged_j += term_w * dt;
        } else {
            l.battery_charged_j -= term_w * dt;
        }
        l.loss_battery_internal_j += (ocv - v_term) * current * dt;
        // battery path: bus side vs terminals (either direction: terminal − bus)
        l.loss_battery_path_j += (term_w - flows.batt_bus_w) * dt;
        l.loss_generator_j += flows.generator_loss_w() * dt;
        l.loss_gen_converter_j += flows.gen_converter_loss_w() * dt;
        if flows.engine_to_shaft_w > 0.0 {
            l.loss_gearbox_j += (flows.engine_shaft_w - flows.engine_to_shaft_w) * dt;
        }
        l.loss_motor_converter_j += flows.motor_converter_loss_w() * dt;
        l.loss_motor_j += flows.motor_loss_w() * dt;
        l.propulsor_shaft_j += flows.shaft_w * dt;
        l.thrust_j += fp.thrust_power_w * dt;
        l.loss_propeller_j += (flows.shaft_w - fp.thrust_power_w) * dt;
        l.aux_j += flows.aux_w * dt;
        // integrate
        let fuel_used = ep.fuel_kg_s * dt;
        self.fuel_kg -= fuel_used;
        self.mass_kg -= fuel_used;
        if self.fuel_kg <= 0.0 && self.fuel0_kg > 0.0 && self.fuel_out_at_s.is_none() {
            self.fuel_out_at_s = Some(self.t_s + dt);
        }
        if flows.engine_shaft_w > 0.0 {
            self.engine_s += dt;
        }
        self.alt_m += rate * dt;
        let step_m = gs * dt;
        if step_m > 0.0 {
            let (la, lo) = sphere::direct_deg(self.lat, self.lon, course, step_m);
            self.lat = la;
            self.lon = lo;
        }
        self.dist_seg_m += step_m;
        self.t_seg_s += dt;
        self.t_s += dt;
        self.prev_tas = tas;
        let (e, n) = self.frame.en_from_latlon(self.lat, self.lon);
        self.log.step(&StepSample {
            t_end_s: self.t_s,
            dt_s: dt,
            ground_step_m: step_m,
            pos_enu_m: [e, n, self.alt_m],
            battery_power_w: term_w,
            temps_c: &[],
        });
        let st = &mut self.stats[self.idx];
        st.duration_s += dt;
        st.distance_m += step_m;
        st.fuel_kg += fuel_used;
        st.battery_kwh += term_w * dt / 3.6e6;
        st.shaft_energy_j += flows.shaft_w * dt;
        st.max_shaft_w = st.max_shaft_w.max(flows.shaft_w);
        st.end_course_deg = course;
        self.last_bus_v = if self.battery.is_some() { v_term } else { 0.0 };
        self.last = Last {
            fp,
            flows,
            fuel_kg_s: ep.fuel_kg_s,
            engine_speed_rad_s: ep.speed_rad_s,
            current_a: current,
            voltage_v: v_term,
            tas_mps: tas,
            gs_mps: gs,
            heading_deg: crate::frames::wrap_360(course + wca),
            course_deg: course,
        };
        Step::Continue
    }

    /// Metrics of the run (also used by sizing studies without a recorder).
    pub fn metrics_map(&self, outcome: &Outcome) -> Map<String, Value> {
        let props = self.fuel.properties();
        let l = &self.ledger;
        let fuel_burnt = self.fuel0_kg - self.fuel_kg;
        let remaining_kwh = self.battery.as_ref().map_or(0.0, |b| {
            (b.soc() - self.min_soc).max(0.0) * b.capacity_ah() * b.open_circuit_voltage_v() / 1e3
        });
        let (common, _) = self
            .log
            .common(&self.terrain, self.t_s, self.soc(), remaining_kwh);
        let mut m = common.into_map();
        m.insert("initial_soc".into(), json!(self.soc0));
        m.insert("fuel_energy_kwh".into(), json!(l.fuel_j / 3.6e6));
        m.insert(
            "total_energy_used_kwh".into(),
            json!((l.fuel_j + l.battery_chem_j) / 3.6e6),
        );
        m.insert("fuel_burnt_kg".into(), json!(fuel_burnt));
        m.insert(
            "fuel_burnt_l".into(),
            json!(fuel_burnt / props.density_kg_per_m3 * 1e3),
        );
        m.insert("fuel_remaining_kg".into(), json!(self.fuel_kg.max(0.0)));
        m.insert("fuel".into(), json!(self.fuel.name()));
        m.insert(
            "battery_energy_kwh".into(),
            json!(l.battery_terminal_j / 3.6e6),
        );
        m.insert(
            "battery_discharged_kwh".into(),
            json!(l.battery_discharged_j / 3.6e6),
        );
        m.insert(
            "battery_charged_kwh".into(),
            json!(l.battery_charged_j / 3.6e6),
        );
        m.insert("battery_remaining_kwh".into(), json!(remaining_kwh));
        m.insert("engine_hours".into(), json!(self.engine_s / 3600.0));
        m.insert("co2_kg".into(), json!(fuel_burnt * props.co2_kg_per_kg));
        m.insert("architecture".into(), json!(self.pt.architecture.name()));
        m.insert(
            "hybridisation_factor".into(),
            json!(self.pt.hybridisation_factor()),
        );
        m.insert(
            "engine_max_power_w".into(),
            json!(self.pt.engine.as_ref().map_or(0.0, |e| e.max_power_w())),
        );
        m.insert("final_mass_kg".into(), json!(self.mass_kg));
        m.insert(
            "average_ground_speed_kmh".into(),
            json!(if self.t_s > 0.0 {
                self.log.distance_m() / self.t_s * 3.6
            } else {
                0.0
            }),
        );
        m.insert(
            "energy_balance".into(),
            json!({
                "ledger_j": l,
                "closure_error": l.closure_error(),
            }),
        );
        m.insert(
            "segments".into(),
            serde_json::to_value(&self.stats).unwrap_or_default(),
        );
        if let Some(t) = self.fuel_out_at_s {
            m.insert("fuel_exhausted_at_s".into(), json!(t));
        }
        m.insert("notes".into(), json!(self.notes));
        let _ = outcome;
        m
    }
}

impl Simulation for HybridSim {
    fn dt_s(&self) -> f64 {
        self.dt_s
    }
    fn step(&mut self, _clock: &Clock) -> Step {
        self.tick()
    }
    fn record(&self, rec: &mut dyn Recorder) {
        if self.quiet {
            return;
        }
        let l = &self.last;
        let f = &l.flows;
        let (e, n) = self.frame.en_from_latlon(self.lat, self.lon);
        rec.pose("world/aircraft", [e, n, self.alt_m], [0.0, 0.0, 0.0, 1.0]);
        rec.trail_point("world/aircraft_trail", [e, n, self.alt_m]);
        let s = |rec: &mut dyn Recorder, p: &str, v: f64| rec.scalar(p, v);
        s(rec, "hybrid/position/lat_deg", self.lat);
        s(rec, "hybrid/position/lon_deg", self.lon);
        s(rec, "hybrid/position/alt_msl_m", self.alt_m);
        s(rec, "hybrid/flight/tas_mps", l.tas_mps);
        s(rec, "hybrid/flight/ground_speed_mps", l.gs_mps);
        s(rec, "hybrid/flight/course_deg", l.course_deg);
        s(rec, "hybrid/flight/heading_deg", l.heading_deg);
        s(rec, "hybrid/flight/cl", l.fp.cl);
        s(rec, "hybrid/flight/drag_n", l.fp.drag_n);
        s(rec, "hybrid/flight/thrust_power_w", l.fp.thrust_power_w);
        s(rec, "hybrid/flight/distance_m", self.log.distance_m());
        s(rec, "hybrid/flight/mass_kg", self.mass_kg);
        s(rec, "hybrid/mission/segment_index", self.idx as f64);
        s(rec, "hybrid/powertrain/shaft_power_w", f.shaft_w);
        s(
            rec,
            "hybrid/powertrain/motor_shaft_power_w",
            f.motor_shaft_w,
        );
        s(rec, "hybrid/powertrain/engine_power_w", f.engine_shaft_w);
        s(
            rec,
            "hybrid/powertrain/engine_speed_rpm",
            crate::units::rad_s_to_rpm(l.engine_speed_rad_s),
        );
        s(rec, "hybrid/powertrain/generator_bus_power_w", f.gen_bus_w);
        s(rec, "hybrid/powertrain/battery_bus_power_w", f.batt_bus_w);
        s(rec, "hybrid/powertrain/recharging", f.recharge as u8 as f64);
        s(rec, "hybrid/fuel/flow_g_per_h", l.fuel_kg_s * 3.6e6);
        s(rec, "hybrid/fuel/remaining_kg", self.fuel_kg.max(0.0));
        s(rec, "hybrid/battery/soc", self.soc());
        s(rec, "hybrid/battery/voltage_v", l.voltage_v);
        s(rec, "hybrid/battery/current_a", l.current_a);
        s(rec, "hybrid/battery/power_w", l.voltage_v * l.current_a);
    }
    fn take_events(&mut self) -> Vec<crate::events::Event> {
        self.log.take_events()
    }
    fn record_static(&self, rec: &mut dyn Recorder) {
        if self.quiet || !rec.wants_geometry() {
            return;
        }
        let (e, n) = self.frame.en_from_latlon(self.lat, self.lon);
        rec.static_points(
            "world/start",
            &[[e, n, self.alt_m]],
            std::slice::from_ref(&self.name),
            [255, 200, 0, 255],
        );
    }
    fn metrics(&self, _series: &MemoryRecorder, outcome: &Outcome) -> Map<String, Value> {
        self.metrics_map(outcome)
    }
    fn max_time_s(&self) -> f64 {
        self.max_time_s
    }
    fn layout(&self) -> Option<crate::recorder::layout::Layout> {
        Some(super::layout::layout())
    }
    fn output_every_ticks(&self) -> u64 {
        self.every
    }
}
