//! Published performance of a fixed-wing electric aircraft, as data (`reference_performance.toml`
//! beside the aircraft's asset files). Every table names its source key; the loader checks that
//! the keys exist and the tables are consistent, with errors naming the file and the field.

use super::ValidationError;
use crate::assets::load_toml;
use serde::Deserialize;
use std::collections::BTreeMap;
use std::path::Path;

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FixedWingReference {
    pub schema_version: u32,
    pub aircraft: String,
    /// The mass every table is given at, kg.
    pub mass_kg: f64,
    /// Source key → citation.
    pub sources: BTreeMap<String, String>,
    pub evidence: Evidence,
    pub static_thrust: StaticThrust,
    pub climb: ClimbTable,
    pub level: LevelTable,
    pub glide: GlideRef,
    pub phases: PhaseTable,
    pub battery: BatteryRef,
    pub thermal: ThermalRef,
    /// Rows the calibrated model is known not to meet, each with its measured cause: reported as
    /// disagreements (not passes) and not counted as failures. Any other row outside its
    /// tolerance fails the validation.
    #[serde(default)]
    pub disagreements: Vec<Disagreement>,
}

/// A known disagreement between the model and a published row.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Disagreement {
    /// Report group (`climb`, `level flight`, `phase %SOC`, …).
    pub group: String,
    /// Rows whose condition starts with this text.
    pub condition: String,
    pub cause: String,
}

impl FixedWingReference {
    /// The disagreement that covers a row, if any.
    pub fn disagreement(&self, group: &str, condition: &str) -> Option<&Disagreement> {
        self.disagreements
            .iter()
            .find(|d| d.group == group && condition.starts_with(&d.condition))
    }
}

/// Why the handbook's power is battery-side, and the take-off rating it implies.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Evidence {
    pub takeoff_shaft_power_w: f64,
    pub takeoff_speed_rpm: f64,
    /// Indicated (battery-side) power at take-off power, W: [low, high].
    pub takeoff_indicated_power_w: [f64; 2],
    pub bus_to_motor_ratio: f64,
}

impl Evidence {
    /// Motor + inverter efficiency band at take-off implied by the figures: [low, high].
    pub fn takeoff_chain_efficiency(&self) -> [f64; 2] {
        [
            self.takeoff_shaft_power_w / self.takeoff_indicated_power_w[1],
            self.takeoff_shaft_power_w / self.takeoff_indicated_power_w[0],
        ]
    }
}

/// Static thrust at a shaft torque (propeller at rest in still air).
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StaticThrust {
    pub source: String,
    pub thrust_n: f64,
    pub torque_nm: f64,
    pub tolerance_rel: f64,
}

impl StaticThrust {
    /// The model's static thrust at this torque: `T = 2π·Q·CT(0)/(CP(0)·D)`.
    pub fn model_thrust_n(&self, prop: &crate::powertrain::propeller::PropellerParams) -> f64 {
        2.0 * std::f64::consts::PI * self.torque_nm * prop.ct[0] / (prop.cp[0] * prop.diameter_m)
    }
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ClimbTable {
    pub source: String,
    pub airspeed_kias: f64,
    pub battery_power_w: f64,
    pub tolerance_rel: f64,
    pub isa_delta_c: Vec<f64>,
    pub rows: Vec<ClimbRow>,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ClimbRow {
    pub pressure_alt_ft: f64,
    /// Rate of climb at each of the table's ISA deviations, ft/min.
    pub rate_fpm: Vec<f64>,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LevelTable {
    pub source: String,
    pub pressure_alt_ft: f64,
    pub isa_delta_c: f64,
    pub tolerance_kt: f64,
    pub rows: Vec<LevelRow>,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LevelRow {
    pub battery_power_w: f64,
    pub rpm: f64,
    pub kias: f64,
    pub kcas: f64,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GlideRef {
    pub source: String,
    pub airspeed_kias: f64,
    pub lift_to_drag: f64,
    pub tolerance_rel: f64,
    pub vy_kias: f64,
    pub vx_kias: f64,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PhaseTable {
    pub sources: Vec<String>,
    /// The handbook's SOH columns, % (its own scale, see [`SohScale`]).
    pub handbook_soh_pct: Vec<f64>,
    pub tolerance_points: f64,
    pub soh_scale: SohScale,
    pub rows: Vec<PhaseRow>,
}

/// The handbook's SOH scale in terms of SPEC's `soh` (capacity now / new):
/// `soh = capacity_at_zero + (1 − capacity_at_zero) × SOH_handbook`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SohScale {
    pub capacity_at_zero: f64,
    pub note: String,
}

impl SohScale {
    /// SPEC `soh` (0–1] for a handbook SOH in %.
    pub fn spec_soh(&self, handbook_soh_pct: f64) -> f64 {
        self.capacity_at_zero + (1.0 - self.capacity_at_zero) * handbook_soh_pct / 100.0
    }
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PhaseRow {
    pub name: String,
    /// Duration and battery-side power where the handbook states them; rows without them are
    /// shown, not simulated.
    #[serde(default)]
    pub duration_s: Option<f64>,
    #[serde(default)]
    pub battery_power_w: Option<f64>,
    #[serde(default)]
    pub power_from: Option<String>,
    /// %SOC used at each SOH column, transcription A and B.
    pub a: Vec<f64>,
    pub b: Vec<f64>,
}

impl PhaseRow {
    /// The published band at SOH column `k`: [min(A, B), max(A, B)], %.
    pub fn band(&self, k: usize) -> [f64; 2] {
        let (a, b) = (self.a[k], self.b[k]);
        [a.min(b), a.max(b)]
    }
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BatteryRef {
    pub source: String,
    pub energy_per_100pct_soc: Vec<EnergyRow>,
    pub tolerance_rel: f64,
    pub nominal_energy_kwh: f64,
    pub cells: String,
    pub landing_reserve_soc: f64,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EnergyRow {
    /// The BMS's SOH, % (on the handbook's scale: see [`SohScale`]).
    pub bms_soh_pct: f64,
    pub energy_kwh: f64,
    pub note: String,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ThermalRef {
    pub source: String,
    pub cell_temp_rise_median_c: f64,
    pub cell_temp_rise_max_c: f64,
    pub cell_temp_never_above_c: f64,
    pub flights: u32,
    pub soc_per_min_same_between_c: [f64; 2],
    pub training_flight_min: f64,
}

impl ThermalRef {
    /// Average battery-side power of a training flight from 100 % to the landing reserve in
    /// `training_flight_min`, with `energy_kwh` per 100 % SOC, W.
    pub fn training_power_w(&self, energy_kwh: f64, reserve_soc: f64) -> f64 {
        energy_kwh * 3.6e6 * (1.0 - reserve_soc) / (self.training_flight_min * 60.0)
    }
}

impl FixedWingReference {
    /// Read and check a reference file.
    pub fn load(path: &Path) -> Result<Self, ValidationError> {
        let r: Self = load_toml(path)?;
        r.check(path)?;
        Ok(r)
    }

    fn check(&self, path: &Path) -> Result<(), ValidationError> {
        let bad = |field: &str, message: String| ValidationError::Invalid {
            file: path.display().to_string(),
            field: field.to_owned(),
            message,
        };
        if self.schema_version != 1 {
            return Err(bad(
                "schema_version",
                format!("{} is not a known version (1)", self.schema_version),
            ));
        }
        let known = |field: &str, key: &str| {
            if self.sources.contains_key(key) {
                Ok(())
            } else {
                Err(bad(
                    field,
                    format!("source `{key}` is not listed in [sources]"),
                ))
            }
        };
        known("climb.source", &self.climb.source)?;
        known("static_thrust.source", &self.static_thrust.source)?;
        known("level.source", &self.level.source)?;
        known("glide.source", &self.glide.source)?;
        known("battery.source", &self.battery.source)?;
        known("thermal.source", &self.thermal.source)?;
        for (i, s) in self.phases.sources.iter().enumerate() {
            known(&format!("phases.sources[{i}]"), s)?;
        }
        let n = self.climb.isa_delta_c.len();
        for (i, row) in self.climb.rows.iter().enumerate() {
            if row.rate_fpm.len() != n {
                return Err(bad(
                    &format!("climb.rows[{i}].rate_fpm"),
                    format!(
                        "{} values for {n} ISA deviations in climb.isa_delta_c",
                        row.rate_fpm.len()
                    ),
                ));
            }
        }
        let m = self.phases.handbook_soh_pct.len();
        for (i, row) in self.phases.rows.iter().enumerate() {
            for (name, v) in [("a", &row.a), ("b", &row.b)] {
                if v.len() != m {
                    return Err(bad(
                        &format!("phases.rows[{i}].{name}"),
                        format!("{} values for {m} SOH columns", v.len()),
                    ));
                }
            }
            if row.duration_s.is_some() != row.battery_power_w.is_some() {
                return Err(bad(
                    &format!("phases.rows[{i}]"),
                    "give both duration_s and battery_power_w, or neither".into(),
                ));
            }
            if let Some(p) = &row.power_from {
                known(&format!("phases.rows[{i}].power_from"), p)?;
            }
        }
        let c = self.phases.soh_scale.capacity_at_zero;
        if !(0.0..1.0).contains(&c) {
            return Err(bad(
                "phases.soh_scale.capacity_at_zero",
                format!("{c} must be in [0, 1)"),
            ));
        }
        Ok(())
    }
}
