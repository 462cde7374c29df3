//! Scene schema v1 types. Every struct rejects unknown fields. Defaults follow SPEC §2
//! ("ISA, SOC 100 %, SOH 100 %, battery at ambient, inverter ambient+5 °C, motor ambient+10 °C").

use schemars::JsonSchema;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::path::PathBuf;

/// A scenario document.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Scene {
    /// Must be 1 for this schema.
    pub schema_version: u32,
    /// Short name shown in the editor and in reports.
    pub name: String,
    /// Free text.
    #[serde(default, skip_serializing_if = "String::is_empty")]
    pub description: String,
    /// Origin of the local East-North-Up frame.
    pub origin: Origin,
    /// Digital elevation models (several are mosaicked; the first that covers a point wins).
    #[serde(default)]
    pub terrain: TerrainConfig,
    #[serde(default)]
    pub atmosphere: AtmosphereConfig,
    #[serde(default)]
    pub wind: WindConfig,
    pub aircraft: AircraftConfig,
    /// Airports (shown on maps, usable as waypoints by their ident).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub airports: Vec<Airport>,
    /// Named waypoints (usable by name in route segments).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub waypoints: Vec<Waypoint>,
    /// Areas the route planner keeps out of (restricted airspace, noise-sensitive areas).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub no_go: Vec<NoGoArea>,
    /// Fixed-wing route as trim segments.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub route: Option<Route>,
    /// Buildings (vertiports), with optional airwake tables.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub buildings: Vec<Building>,
    /// Timed events (faults, setpoint changes).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub events: Vec<EventConfig>,
    /// Lift+cruise eVTOL mission (approach, hover hold, FCS settings).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub evtol: Option<super::evtol::EvtolMission>,
    /// Quadrotor quasi-steady trip between vertiports.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub multirotor: Option<super::multirotor::MultirotorMission>,
    /// Hybrid-electric segment mission.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub hybrid: Option<super::hybrid::HybridMission>,
    #[serde(default)]
    pub sim: SimConfig,
    /// Stored expectations checked by `voltwake check`: metric path (dotted, into the metrics
    /// JSON) → expected value and tolerance.
    #[serde(default, skip_serializing_if = "BTreeMap::is_empty")]
    pub expect: BTreeMap<String, Expectation>,
}

#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Origin {
    /// Latitude, degrees north (WGS-84).
    pub lat_deg: f64,
    /// Longitude, degrees east (WGS-84).
    pub lon_deg: f64,
}

#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct TerrainConfig {
    /// GeoTIFF (`.tif`) or SRTM (`.hgt`) files, relative to the scene file.
    #[serde(default)]
    pub sources: Vec<PathBuf>,
}

#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct AtmosphereConfig {
    /// ISA temperature deviation ΔT, °C (ISA+ΔT; pressure altitude unchanged).
    #[serde(default)]
    pub isa_delta_c: f64,
}

/// Steady wind, optionally varying with height above ground.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct WindConfig {
    /// Wind speed at the reference height, knots.
    #[serde(default)]
    pub speed_kt: f64,
    /// Direction the wind blows FROM, degrees true (meteorological convention).
    #[serde(default)]
    pub from_deg: f64,
    #[serde(default)]
    pub profile: WindProfile,
}

#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize, JsonSchema)]
#[serde(tag = "type", rename_all = "snake_case", deny_unknown_fields)]
pub enum WindProfile {
    /// The same wind at every height.
    #[default]
    Uniform,
    /// `V(z) = V_ref·(z/z_ref)^α` above ground.
    PowerLaw {
        exponent: f64,
        ref_height_agl_m: f64,
    },
    /// `V(z) = V_ref·ln(z/z0)/ln(z_ref/z0)` above ground.
    Log {
        roughness_m: f64,
        ref_height_agl_m: f64,
    },
}

/// The aircraft, and the initial state of its components.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct AircraftConfig {
    /// Aircraft asset file (relative to the scene), e.g. `../assets/aircraft/velis_electro.toml`.
    pub asset: PathBuf,
    /// Take-off mass override, kg (default: the asset's reference mass).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mass_kg: Option<f64>,
    #[serde(default)]
    pub battery: BatteryInit,
    #[serde(default)]
    pub motor: ComponentInit,
    #[serde(default)]
    pub inverter: ComponentInit,
    /// Propeller options (a fitted response surface in place of the propeller model).
    #[serde(default, skip_serializing_if = "PropellerInit::is_default")]
    pub propeller: PropellerInit,
}

/// Propeller options of the scene.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct PropellerInit {
    /// Response-surface model (`model.json`, relative to the scene) of the shaft speed, output
    /// `rpm`, in place of the propeller's CT/CP model (thrust then from CT at that speed).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub surrogate: Option<PathBuf>,
}

impl PropellerInit {
    pub fn is_default(&self) -> bool {
        self == &Self::default()
    }
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct BatteryInit {
    /// Initial state of charge, 0–1, relative to the capacity at the present state of health.
    #[serde(default = "one")]
    pub initial_soc: f64,
    /// State of health (capacity fraction of new), 0–1.
    #[serde(default = "one")]
    pub soh: f64,
    /// Initial battery temperature, °C (default: ambient at the start point).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub initial_temp_c: Option<f64>,
    /// Response-surface model (`model.json`, relative to the scene) of the SOC rate, output
    /// `soc_rate_per_s`, in place of coulomb counting.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub surrogate: Option<PathBuf>,
    /// Model of the terminal (bus) voltage, output `motor_voltage_v` or `battery_voltage_v`, in
    /// place of the equivalent circuit's voltage.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub voltage_surrogate: Option<PathBuf>,
    /// Model of the battery's wasted thermal power, output `battery_heat_w`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub heat_surrogate: Option<PathBuf>,
    /// Model of the temperature-rise rate, output `battery_temp_rate_c_per_s`, in place of the
    /// lumped thermal model.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub thermal_surrogate: Option<PathBuf>,
}

impl Default for BatteryInit {
    fn default() -> Self {
        Self {
            initial_soc: 1.0,
            soh: 1.0,
            initial_temp_c: None,
            surrogate: None,
            voltage_surrogate: None,
            heat_surrogate: None,
            thermal_surrogate: None,
        }
    }
}

fn one() -> f64 {
    1.0
}

#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct ComponentInit {
    /// Initial temperature, °C (default: motor ambient+10 °C, inverter ambient+5 °C).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub initial_temp_c: Option<f64>,
    /// Response-surface model (`model.json`, relative to the scene) in place of the component's
    /// electrical model: for the motor, the motor controller's DC current (`motor_current_a`);
    /// for the inverter, its loss (`inverter_loss_w`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub surrogate: Option<PathBuf>,
    /// Model of the temperature-rise rate (`motor_temp_rate_c_per_s` /
    /// `inverter_temp_rate_c_per_s`) in place of the lumped thermal model.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub thermal_surrogate: Option<PathBuf>,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Airport {
    /// ICAO ident, e.g. `KVNY`.
    pub ident: String,
    #[serde(default, skip_serializing_if = "String::is_empty")]
    pub name: String,
    pub lat_deg: f64,
    pub lon_deg: f64,
    /// Published field elevation, ft MSL.
    pub elevation_ft: f64,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Waypoint {
    pub name: String,
    pub lat_deg: f64,
    pub lon_deg: f64,
}

/// An area the route planner must keep out of (`voltwake plan-route`): a polygon of
/// `[lat_deg, lon_deg]` vertices (closed implicitly, at least 3), optionally only between a floor
/// and a ceiling.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct NoGoArea {
    pub name: String,
    /// Vertices `[lat_deg, lon_deg]` in order around the area.
    pub points: Vec<[f64; 2]>,
    /// Floor, ft MSL (default: the surface).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub floor_ft: Option<f64>,
    /// Ceiling, ft MSL (default: unlimited).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub ceiling_ft: Option<f64>,
}

impl Scene {
    /// The scene as TOML text (schema v1), as Save and the planner write it.
    pub fn to_toml(&self) -> Result<String, String> {
        toml::to_string_pretty(self).map_err(|e| format!("cannot serialize the scene: {e}"))
    }

    /// Every file path the scene names (each relative to the scene file), to rebase a scene
    /// written into another folder.
    pub fn paths_mut(&mut self) -> Vec<&mut PathBuf> {
        let mut v: Vec<&mut PathBuf> = self.terrain.sources.iter_mut().collect();
        let a = &mut self.aircraft;
        v.push(&mut a.asset);
        for p in [
            &mut a.propeller.surrogate,
            &mut a.battery.surrogate,
            &mut a.battery.voltage_surrogate,
            &mut a.battery.heat_surrogate,
            &mut a.battery.thermal_surrogate,
            &mut a.motor.surrogate,
            &mut a.motor.thermal_surrogate,
            &mut a.inverter.surrogate,
            &mut a.inverter.thermal_surrogate,
        ] {
            v.extend(p.as_mut());
        }
        for b in &mut self.buildings {
            if let Some(w) = &mut b.airwake {
                v.push(&mut w.table);
                v.extend(w.nested.iter_mut());
            }
        }
        if let Some(m) = &mut self.multirotor {
            v.extend(m.battery.cell_asset.as_mut());
        }
        v
    }
}

/// How the route's lateral guidance treats the wind.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum RouteMode {
    /// Reference-study model: the aircraft points at the next waypoint and the wind is simply
    /// added to its ground displacement (it drifts and re-aims).
    #[default]
    GroundOffset,
    /// Wind triangle per segment: heading = course ± WCA with WCA = asin(WS·sin(WA)/TAS), so the
    /// ground track is the great circle; crosswind costs energy through the lower ground speed.
    WindTriangle,
}

/// How the aircraft passes from one trim segment to the next.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum Transition {
    /// Reset attitude, velocity and controls to the new trim at the segment boundary (the
    /// reference study's instant switching; position is continuous).
    #[default]
    Instant,
    /// The autopilot flies from the old trim to the new one.
    Smooth,
}

/// Fixed-wing route.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Route {
    #[serde(default)]
    pub mode: RouteMode,
    #[serde(default)]
    pub transition: Transition,
    pub start: RouteStart,
    pub segments: Vec<Segment>,
}

/// Where and how the route starts (airborne, trimmed).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct RouteStart {
    /// Airport ident or waypoint name where the flight starts.
    pub at: String,
    /// Start altitude, ft MSL (default: field elevation + 50 ft, just after lift-off).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub alt_ft: Option<f64>,
    /// Initial heading, degrees true (default: towards the first segment's target).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub heading_deg: Option<f64>,
}

/// Engine power setting for a segment flown at a fixed power instead of a fixed climb rate.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum PowerSetting {
    /// Maximum continuous power.
    MaxContinuous,
    /// Take-off power (time-limited; exceeding its limit is reported).
    Takeoff,
    /// Zero throttle (gliding descent).
    Idle,
}

/// One trim segment. `to` names an airport or waypoint to steer towards; without it the
/// segment holds `heading_deg` (or the current heading).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(tag = "type", rename_all = "snake_case", deny_unknown_fields)]
pub enum Segment {
    /// Climb at constant indicated airspeed to a target altitude, at a rate of climb, a
    /// flight-path angle or a power setting.
    Climb {
        airspeed_kias: f64,
        to_alt_ft: f64,
        #[serde(default, skip_serializing_if = "Option::is_none")]
        climb_rate_fpm: Option<f64>,
        #[serde(default, skip_serializing_if = "Option::is_none")]
        flight_path_deg: Option<f64>,
        #[serde(default, skip_serializing_if = "Option::is_none")]
        power: Option<PowerSetting>,
        /// Battery-side power held in the climb, kW: the power the cockpit indicates and the
        /// handbook's climb tables use (e.g. the Velis POH's 48 kW), capped by the motor's
        /// maximum-continuous envelope.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        power_kw: Option<f64>,
        #[serde(default, skip_serializing_if = "Option::is_none")]
        to: Option<String>,
        #[serde(default, skip_serializing_if = "Option::is_none")]
        heading_deg: Option<f64>,
    },
    /// Level flight at constant indicated airspeed: to a waypoint (`to`), or for a distance or a
    /// duration (steering towards `to` or on `heading_deg` when given).
    Cruise {
        airspeed_kias: f64,
        #[serde(default, skip_serializing_if = "Option::is_none")]
        to: Option<String>,
        #[serde(default, skip_serializing_if = "Option::is_none")]
        heading_deg: Option<f64>,
        #[serde(default, skip_serializing_if = "Option::is_none")]
        distance_nm: Option<f64>,
        #[serde(default, skip_serializing_if = "Option::is_none")]
        duration_s: Option<f64>,
    },
    /// Descent at constant indicated airspeed to a target altitude: zero throttle (the
    /// reference study's descents) unless a descent rate or flight-path angle is commanded.
    Descend {
        airspeed_kias: f64,
        to_alt_ft: f64,
        #[serde(default, skip_serializing_if = "Option::is_none")]
        descent_rate_fpm: Option<f64>,
        #[serde(default, skip_serializing_if = "Option::is_none")]
        flight_path_deg: Option<f64>,
        #[serde(default, skip_serializing_if = "Option::is_none")]
        to: Option<String>,
        #[serde(default, skip_serializing_if = "Option::is_none")]
        heading_deg: Option<f64>,
    },
    /// Level coordinated turn at a rate of turn or a bank angle, through a heading change or to
    /// a heading.
    Turn {
        airspeed_kias: f64,
        #[serde(default, skip_serializing_if = "Option::is_none")]
        turn_rate_dps: Option<f64>,
        #[serde(default, skip_serializing_if = "Option::is_none")]
        bank_deg: Option<f64>,
        #[serde(default, skip_serializing_if = "Option::is_none")]
        heading_change_deg: Option<f64>,
        #[serde(default, skip_serializing_if = "Option::is_none")]
        to_heading_deg: Option<f64>,
    },
}

impl Segment {
    pub fn kind_name(&self) -> &'static str {
        match self {
            Segment::Climb { .. } => "climb",
            Segment::Cruise { .. } => "cruise",
            Segment::Descend { .. } => "descend",
            Segment::Turn { .. } => "turn",
        }
    }
    pub fn airspeed_kias(&self) -> f64 {
        match self {
            Segment::Climb { airspeed_kias, .. }
            | Segment::Cruise { airspeed_kias, .. }
            | Segment::Descend { airspeed_kias, .. }
            | Segment::Turn { airspeed_kias, .. } => *airspeed_kias,
        }
    }
}

/// A rectangular building (vertiport), placed in the local frame.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Building {
    pub name: String,
    /// Centre of the footprint, m east of the scene origin.
    pub east_m: f64,
    /// Centre of the footprint, m north of the scene origin.
    pub north_m: f64,
    /// Ground elevation under the building, m MSL (default: terrain height, else 0).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub base_alt_msl_m: Option<f64>,
    /// Extent along the building's long axis, m.
    pub length_m: f64,
    /// Extent across, m.
    pub width_m: f64,
    /// Height above its base, m.
    pub height_m: f64,
    /// Direction of the long axis, degrees clockwise from true north.
    #[serde(default)]
    pub heading_deg: f64,
    /// Airwake table attached to this building.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub airwake: Option<AirwakeAttachment>,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct AirwakeAttachment {
    /// Table file (relative to the scene).
    pub table: PathBuf,
    /// Scale the table's velocities by the scene wind / the table's reference wind, and rotate
    /// it to the scene's wind direction (default true).
    #[serde(default = "yes")]
    pub scale_with_wind: bool,
    /// Finer tables of the same building and wind (a nested bake) over parts of `table`'s
    /// region, relative to the scene: each point takes the finest table that holds it, blended
    /// into `table` near the fine table's faces.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub nested: Vec<PathBuf>,
}

fn yes() -> bool {
    true
}

/// A timed event.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct EventConfig {
    /// Simulation time at which it fires, s.
    pub at_s: f64,
    pub action: EventAction,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(tag = "type", rename_all = "snake_case", deny_unknown_fields)]
pub enum EventAction {
    /// Limit a motor's torque to a fraction of its rating (a motor fault, e.g. from overheating).
    MotorTorqueLimit {
        /// Rotor/motor index (1-based as in the vehicle description).
        motor: u32,
        /// Remaining torque fraction, 0–1 (0.5 = 50 %).
        fraction: f64,
    },
}

/// Simulation settings.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct SimConfig {
    /// Integration step, s (default: the vehicle's reference step).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub dt_s: Option<f64>,
    /// Output (recording) rate, Hz (default 10).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub output_hz: Option<f64>,
    /// Stop after this simulation time, s (default: end of the mission, capped at 12 h).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max_time_s: Option<f64>,
}

/// An expected metric value with its tolerance (absolute, relative, or a range).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Expectation {
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub value: Option<f64>,
    /// Absolute tolerance on `value`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub tol: Option<f64>,
    /// Relative tolerance on `value` (fraction).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rel_tol: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub min: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max: Option<f64>,
}

/// Range and consistency checks after parsing. The first problem found is returned, naming the
/// field by its path.
pub(crate) fn validate(loaded: &super::LoadedScene) -> Result<(), super::SceneError> {
    use super::SceneError;
    let s = &loaded.scene;
    let p = loaded.path.as_path();
    super::load::check_version(s, p)?;
    let bad = |field: &str, msg: String| Err(SceneError::invalid(p, field, msg));
    let finite = |field: &str, v: f64| -> Result<(), SceneError> {
        if v.is_finite() {
            Ok(())
        } else {
            Err(SceneError::invalid(
                p,
                field,
                format!("must be a finite number, got {v}"),
            ))
        }
    };
    let in_range = |field: &str, v: f64, lo: f64, hi: f64| -> Result<(), SceneError> {
        finite(field, v)?;
        if v < lo || v > hi {
            return Err(SceneError::invalid(
                p,
                field,
                format!("{} is outside {lo}…{hi}", crate::units::number_text(v)),
            ));
        }
        Ok(())
    };
    in_range("origin.lat_deg", s.origin.lat_deg, -90.0, 90.0)?;
    in_range("origin.lon_deg", s.origin.lon_deg, -180.0, 180.0)?;
    in_range(
        "atmosphere.isa_delta_c",
        s.atmosphere.isa_delta_c,
        -60.0,
        60.0,
    )?;
    in_range("wind.speed_kt", s.wind.speed_kt, 0.0, 150.0)?;
    finite("wind.from_deg", s.wind.from_deg)?;
    match s.wind.profile {
        WindProfile::Uniform => {}
        WindProfile::PowerLaw {
            exponent,
            ref_height_agl_m,
        } => {
            in_range("wind.profile.exponent", exponent, 0.0, 1.0)?;
            in_range(
                "wind.profile.ref_height_agl_m",
                ref_height_agl_m,
                0.1,
                1000.0,
            )?;
        }
        WindProfile::Log {
            roughness_m,
            ref_height_agl_m,
        } => {
            in_range("wind.profile.roughness_m", roughness_m, 1e-5, 10.0)?;
            in_range(
                "wind.profile.ref_height_agl_m",
                ref_height_agl_m,
                roughness_m * 1.01,
                1000.0,
            )?;
        }
    }
    let a = &s.aircraft;
    if let Some(m) = a.mass_kg {
        in_range("aircraft.mass_kg", m, 0.1, 1.0e6)?;
    }
    in_range(
        "aircraft.battery.initial_soc",
        a.battery.initial_soc,
        0.0,
        1.0,
    )?;
    in_range("aircraft.battery.soh", a.battery.soh, 0.05, 1.0)?;
    if let Some(t) = a.battery.initial_temp_c {
        in_range("aircraft.battery.initial_temp_c", t, -60.0, 120.0)?;
    }
    if let Some(t) = a.motor.initial_temp_c {
        in_range("aircraft.motor.initial_temp_c", t, -60.0, 250.0)?;
    }
    if let Some(t) = a.inverter.initial_temp_c {
        in_range("aircraft.inverter.initial_temp_c", t, -60.0, 200.0)?;
    }
    for (field, path) in [
        ("aircraft.propeller.surrogate", &a.propeller.surrogate),
        ("aircraft.motor.surrogate", &a.motor.surrogate),
        (
            "aircraft.motor.thermal_surrogate",
            &a.motor.thermal_surrogate,
        ),
        ("aircraft.inverter.surrogate", &a.inverter.surrogate),
        (
            "aircraft.inverter.thermal_surrogate",
            &a.inverter.thermal_surrogate,
        ),
        ("aircraft.battery.surrogate", &a.battery.surrogate),
        (
            "aircraft.battery.voltage_surrogate",
            &a.battery.voltage_surrogate,
        ),
        ("aircraft.battery.heat_surrogate", &a.battery.heat_surrogate),
        (
            "aircraft.battery.thermal_surrogate",
            &a.battery.thermal_surrogate,
        ),
    ] {
        if path.as_ref().is_some_and(|p| p.as_os_str().is_empty()) {
            return bad(
                field,
                "empty path: name a model.json file (relative to the scene)".into(),
            );
        }
    }
    for (i, ap) in s.airports.iter().enumerate() {
        in_range(&format!("airports[{i}].lat_deg"), ap.lat_deg, -90.0, 90.0)?;
        in_range(&format!("airports[{i}].lon_deg"), ap.lon_deg, -180.0, 180.0)?;
        in_range(
            &format!("airports[{i}].elevation_ft"),
            ap.elevation_ft,
            -1500.0,
            30_000.0,
        )?;
    }
    for (i, w) in s.waypoints.iter().enumerate() {
        in_range(&format!("waypoints[{i}].lat_deg"), w.lat_deg, -90.0, 90.0)?;
        in_range(&format!("waypoints[{i}].lon_deg"), w.lon_deg, -180.0, 180.0)?;
    }
    for (i, z) in s.no_go.iter().enumerate() {
        if z.points.len() < 3 {
            return bad(
                &format!("no_go[{i}].points"),
                format!(
                    "a polygon needs at least 3 vertices, got {}",
                    z.points.len()
                ),
            );
        }
        for (k, [lat, lon]) in z.points.iter().enumerate() {
            in_range(&format!("no_go[{i}].points[{k}][0]"), *lat, -90.0, 90.0)?;
            in_range(&format!("no_go[{i}].points[{k}][1]"), *lon, -180.0, 180.0)?;
        }
        if let Some(f) = z.floor_ft {
            in_range(&format!("no_go[{i}].floor_ft"), f, -1500.0, 60_000.0)?;
        }
        if let Some(c) = z.ceiling_ft {
            in_range(&format!("no_go[{i}].ceiling_ft"), c, -1500.0, 60_000.0)?;
            if c <= z.floor_ft.unwrap_or(f64::NEG_INFINITY) {
                return bad(
                    &format!("no_go[{i}].ceiling_ft"),
                    format!("{c} ft is not above the floor"),
                );
            }
        }
    }
    let known = |name: &str| {
        s.airports.iter().any(|a| a.ident == name) || s.waypoints.iter().any(|w| w.name == name)
    };
    if let Some(route) = &s.route {
        if !known(&route.start.at) {
            return bad(
                "route.start.at",
                format!(
                    "`{}` is neither an airport ident nor a waypoint name of this scene",
                    route.start.at
                ),
            );
        }
        // the same ceiling as the segments' target altitudes: above it nothing can trim
        if let Some(a) = route.start.alt_ft {
            in_range("route.start.alt_ft", a, -1000.0, 60_000.0)?;
        }
        if let Some(h) = route.start.heading_deg {
            in_range("route.start.heading_deg", h, -360.0, 360.0)?;
        }
        if route.segments.is_empty() {
            return bad(
                "route.segments",
                "a route needs at least one segment".into(),
            );
        }
        for (i, seg) in route.segments.iter().enumerate() {
            let f = |name: &str| format!("route.segments[{i}].{name}");
            in_range(&f("airspeed_kias"), seg.airspeed_kias(), 20.0, 400.0)?;
            match seg {
                Segment::Climb {
                    to_alt_ft,
                    climb_rate_fpm,
                    flight_path_deg,
                    power,
                    power_kw,
                    to,
                    heading_deg,
                    ..
                } => {
                    in_range(&f("to_alt_ft"), *to_alt_ft, -1000.0, 60_000.0)?;
                    let n = climb_rate_fpm.is_some() as u8
                        + flight_path_deg.is_some() as u8
                        + power.is_some() as u8
                        + power_kw.is_some() as u8;
                    if n != 1 {
                        return bad(
                            &f("climb_rate_fpm"),
                            "give exactly one of climb_rate_fpm, flight_path_deg, power or power_kw"
                                .into(),
                        );
                    }
                    if let Some(p) = power_kw {
                        in_range(&f("power_kw"), *p, 1.0, 10_000.0)?;
                    }
                    if let Some(r) = climb_rate_fpm {
                        in_range(&f("climb_rate_fpm"), *r, 1.0, 10_000.0)?;
                    }
                    if let Some(g) = flight_path_deg {
                        in_range(&f("flight_path_deg"), *g, 0.1, 45.0)?;
                    }
                    if *power == Some(PowerSetting::Idle) {
                        return bad(&f("power"), "a climb cannot be flown at idle".into());
                    }
                    check_target(to, heading_deg, &f, &known, p)?;
                }
                Segment::Cruise {
                    to,
                    heading_deg,
                    distance_nm,
                    duration_s,
                    ..
                } => {
                    if distance_nm.is_some() && duration_s.is_some() {
                        return bad(
                            &f("distance_nm"),
                            "give at most one of distance_nm or duration_s".into(),
                        );
                    }
                    if to.is_none() && distance_nm.is_none() && duration_s.is_none() {
                        return bad(
                            &f("to"),
                            "a cruise needs an end: `to` (fly to a waypoint), distance_nm or duration_s".into(),
                        );
                    }
                    if let Some(d) = distance_nm {
                        in_range(&f("distance_nm"), *d, 0.0, 5000.0)?;
                    }
                    if let Some(d) = duration_s {
                        in_range(&f("duration_s"), *d, 0.0, 86_400.0)?;
                    }
                    check_target(to, heading_deg, &f, &known, p)?;
                }
                Segment::Descend {
                    to_alt_ft,
                    descent_rate_fpm,
                    flight_path_deg,
                    to,
                    heading_deg,
                    ..
                } => {
                    in_range(&f("to_alt_ft"), *to_alt_ft, -1000.0, 60_000.0)?;
                    if descent_rate_fpm.is_some() && flight_path_deg.is_some() {
                        return bad(
                            &f("descent_rate_fpm"),
                            "give at most one of descent_rate_fpm or flight_path_deg".into(),
                        );
                    }
                    if let Some(r) = descent_rate_fpm {
                        in_range(&f("descent_rate_fpm"), *r, 1.0, 10_000.0)?;
                    }
                    if let Some(g) = flight_path_deg {
                        in_range(&f("flight_path_deg"), *g, 0.1, 45.0)?;
                    }
                    check_target(to, heading_deg, &f, &known, p)?;
                }
                Segment::Turn {
                    turn_rate_dps,
                    bank_deg,
                    heading_change_deg,
                    to_heading_deg,
                    ..
                } => {
                    if turn_rate_dps.is_some() == bank_deg.is_some() {
                        return bad(
                            &f("turn_rate_dps"),
                            "give exactly one of turn_rate_dps or bank_deg".into(),
                        );
                    }
                    if heading_change_deg.is_some() == to_heading_deg.is_some() {
                        return bad(
                            &f("heading_change_deg"),
                            "give exactly one of heading_change_deg or to_heading_deg".into(),
                        );
                    }
                    if let Some(r) = turn_rate_dps {
                        in_range(&f("turn_rate_dps"), r.abs(), 0.01, 30.0)?;
                    }
                    if let Some(b) = bank_deg {
                        in_range(&f("bank_deg"), b.abs(), 0.5, 75.0)?;
                    }
                    if let Some(h) = heading_change_deg {
                        in_range(&f("heading_change_deg"), h.abs(), 0.0, 3600.0)?;
                    }
                }
            }
        }
    }
    for (i, b) in s.buildings.iter().enumerate() {
        let f = |name: &str| format!("buildings[{i}].{name}");
        finite(&f("east_m"), b.east_m)?;
        finite(&f("north_m"), b.north_m)?;
        in_range(&f("length_m"), b.length_m, 0.5, 2000.0)?;
        in_range(&f("width_m"), b.width_m, 0.5, 2000.0)?;
        in_range(&f("height_m"), b.height_m, 0.5, 1000.0)?;
        finite(&f("heading_deg"), b.heading_deg)?;
        if s.buildings[..i].iter().any(|o| o.name == b.name) {
            return bad(&f("name"), format!("two buildings are named `{}`", b.name));
        }
    }
    if let Some(m) = &s.multirotor {
        super::multirotor::validate(m, s, p)?;
    }
    if s.hybrid.is_some() {
        super::hybrid::validate(loaded)?;
    }
    if let Some(e) = &s.evtol {
        e.validate(s, p)?;
    }
    for (i, e) in s.events.iter().enumerate() {
        in_range(&format!("events[{i}].at_s"), e.at_s, 0.0, 1.0e6)?;
        match &e.action {
            EventAction::MotorTorqueLimit { fraction, .. } => {
                in_range(&format!("events[{i}].action.fraction"), *fraction, 0.0, 1.0)?
            }
        }
    }
    if let Some(dt) = s.sim.dt_s {
        in_range("sim.dt_s", dt, 1e-5, 1.0)?;
    }
    if let Some(hz) = s.sim.output_hz {
        in_range("sim.output_hz", hz, 0.01, 1000.0)?;
    }
    if let Some(t) = s.sim.max_time_s {
        in_range("sim.max_time_s", t, 0.0, 7.0 * 86_400.0)?;
    }
    for (k, e) in &s.expect {
        if e.value.is_none() && e.min.is_none() && e.max.is_none() {
            return bad(
                &format!("expect.{k}"),
                "give value (with tol or rel_tol), min or max".into(),
            );
        }
        if e.value.is_some() && e.tol.is_none() && e.rel_tol.is_none() {
            return bad(
                &format!("expect.{k}.tol"),
                "an expected value needs a tolerance (tol or rel_tol)".into(),
            );
        }
    }
    Ok(())
}

fn check_target(
    to: &Option<String>,
    heading_deg: &Option<f64>,
    f: &dyn Fn(&str) -> String,
    known: &dyn Fn(&str) -> bool,
    p: &std::path::Path,
) -> Result<(), super::SceneError> {
    if let Some(name) = to {
        if !known(name) {
            return Err(super::SceneError::invalid(
                p,
                f("to"),
                format!("`{name}` is neither an airport ident nor a waypoint name of this scene"),
            ));
        }
        if heading_deg.is_some() {
            return Err(super::SceneError::invalid(
                p,
                f("heading_deg"),
                "give either `to` or `heading_deg`, not both",
            ));
        }
    }
    if let Some(h) = heading_deg
        && !h.is_finite()
    {
        return Err(super::SceneError::invalid(
            p,
            f("heading_deg"),
            "must be finite",
        ));
    }
    Ok(())
}
