//! Run metrics: the common report every vehicle class fills with the same keys, types and
//! meanings ([`CommonMetrics`], documented in `docs/metrics.md`), accumulated online at the
//! simulation step by a [`FlightLog`]; vehicle-specific metrics are added beside these keys under
//! their own names.

pub mod flight_log;

pub use flight_log::{FlightLog, StepSample, TempChannel};

use crate::vehicle::terrain_view::CoverageShare;
use serde::Serialize;
use std::collections::BTreeMap;

/// Version of the metrics schema (`metrics_schema` in every run's metrics; `docs/metrics.md`).
/// 2: one schema for every vehicle class (energies from the battery terminals at the step,
/// `max_temp_c` an object for every class, terrain keys everywhere).
pub const METRICS_SCHEMA_VERSION: u32 = 2;

/// A period during which a temperature stayed above its limit.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LimitExceedance {
    pub component: String,
    pub start_s: f64,
    pub duration_s: f64,
    pub max_c: f64,
    pub limit_c: f64,
}

/// The keys every run reports (SPEC §2 metrics; issue 2 item 9).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CommonMetrics {
    /// [`METRICS_SCHEMA_VERSION`].
    pub metrics_schema: u32,
    pub flight_time_s: f64,
    /// Ground distance flown, m.
    pub distance_m: f64,
    pub final_soc: f64,
    /// Energy the battery could still deliver at the end, kWh (the class's own definition of
    /// "available": `docs/metrics.md`).
    pub final_available_energy_kwh: f64,
    /// Net energy delivered at the battery terminals (discharge less regeneration and charging),
    /// integrated at the simulation step, kWh. Fuel energy is reported apart (`fuel_energy_kwh`).
    pub energy_used_kwh: f64,
    /// Minimum height above terrain along the flown path, m (`null` when no terrain data covered it).
    pub min_agl_m: Option<f64>,
    /// Resolution of the terrain source under that minimum (`1″`, `3″`, `30″`, ...).
    pub min_agl_resolution: Option<String>,
    /// Set when the minimum came from a coarse grid (e.g. 30″), which reads ridges low.
    pub min_agl_warning: Option<String>,
    /// Fraction of the flown path (by length) over terrain with data, 0–1.
    pub terrain_coverage: f64,
    /// `terrain_coverage` split by source resolution, finest first (fractions of the path
    /// length; they add up to `terrain_coverage`).
    pub terrain_coverage_by_resolution: Vec<CoverageShare>,
    /// Fraction of the flown path (by length) that could not be checked, 0–1.
    pub terrain_unchecked_fraction: f64,
    /// Length of the path checked against terrain data, m.
    pub terrain_checked_length_m: f64,
    /// The terrain check in words (what was checked, on which grid, or why nothing was).
    pub terrain_note: String,
    /// Peak temperature of each component the class models, °C (at the simulation step).
    pub max_temp_c: BTreeMap<String, f64>,
    /// The temperature limits the assets declare, °C (components without one are absent).
    pub temp_limits_c: BTreeMap<String, f64>,
    /// Periods above those limits, earliest first.
    pub limit_exceedances: Vec<LimitExceedance>,
}

impl CommonMetrics {
    pub fn into_map(self) -> serde_json::Map<String, serde_json::Value> {
        match serde_json::to_value(self) {
            Ok(serde_json::Value::Object(m)) => m,
            _ => serde_json::Map::new(),
        }
    }
}

/// Look up a dotted path (`max_temp_c.motor`, `rotors.0.peak_winding_temp_c`) in a metrics object.
pub fn lookup<'a>(metrics: &'a serde_json::Value, path: &str) -> Option<&'a serde_json::Value> {
    let mut cur = metrics;
    for part in path.split('.') {
        cur = match cur {
            serde_json::Value::Object(m) => m.get(part)?,
            serde_json::Value::Array(a) => a.get(part.parse::<usize>().ok()?)?,
            _ => return None,
        };
    }
    Some(cur)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lookup_paths() {
        let v = serde_json::json!({"max_temp_c": {"motor": 80.0}, "rotors": [{"index": 1}]});
        assert_eq!(lookup(&v, "max_temp_c.motor").unwrap().as_f64(), Some(80.0));
        assert_eq!(lookup(&v, "rotors.0.index").unwrap().as_i64(), Some(1));
        assert!(lookup(&v, "nope").is_none());
    }
}
