//! Run metrics: the common report every vehicle fills (`flight_time_s`, `final_soc`, energies,
//! terrain clearance, peak temperatures, limit exceedances), and helpers that derive metrics from
//! recorded series. Vehicle-specific metrics are added beside these keys.

use crate::recorder::memory::Series;
use crate::vehicle::terrain_view::CoverageShare;
use serde::Serialize;
use std::collections::BTreeMap;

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
    pub flight_time_s: f64,
    pub distance_m: f64,
    pub final_soc: f64,
    pub final_available_energy_kwh: f64,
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
    /// Peak temperatures by component, °C.
    pub max_temp_c: BTreeMap<String, f64>,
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

/// Periods where `series` exceeds `limit_c`. A period still open at the end lasts to the last sample.
pub fn exceedances(series: &Series, limit_c: f64, component: &str) -> Vec<LimitExceedance> {
    let mut out = Vec::new();
    let mut open: Option<(f64, f64)> = None; // (start, max)
    for (t, v) in series.t_s.iter().zip(&series.values) {
        match (&mut open, *v > limit_c) {
            (None, true) => open = Some((*t, *v)),
            (Some((_, m)), true) => *m = m.max(*v),
            (Some((start, m)), false) => {
                out.push(LimitExceedance {
                    component: component.to_owned(),
                    start_s: *start,
                    duration_s: t - *start,
                    max_c: *m,
                    limit_c,
                });
                open = None;
            }
            (None, false) => {}
        }
    }
    if let (Some((start, m)), Some(t_end)) = (open, series.t_s.last()) {
        out.push(LimitExceedance {
            component: component.to_owned(),
            start_s: start,
            duration_s: t_end - start,
            max_c: m,
            limit_c,
        });
    }
    out
}

/// Trapezoidal integral of a series over time (e.g. power → energy, J for W).
pub fn integrate(series: &Series) -> f64 {
    series
        .t_s
        .windows(2)
        .zip(series.values.windows(2))
        .map(|(t, v)| 0.5 * (v[0] + v[1]) * (t[1] - t[0]))
        .sum()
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
    fn exceedance_periods() {
        let s = Series {
            t_s: (0..10).map(|i| i as f64).collect(),
            values: vec![50., 61., 65., 59., 50., 70., 72., 71., 73., 74.],
        };
        let e = exceedances(&s, 60.0, "battery");
        assert_eq!(e.len(), 2);
        assert_eq!(
            (e[0].start_s, e[0].duration_s, e[0].max_c),
            (1.0, 2.0, 65.0)
        );
        assert_eq!(
            (e[1].start_s, e[1].duration_s, e[1].max_c),
            (5.0, 4.0, 74.0)
        );
    }

    #[test]
    fn trapezoid_integral_is_exact_for_linear_series() {
        let s = Series {
            t_s: vec![0.0, 1.0, 3.0],
            values: vec![0.0, 2.0, 6.0],
        };
        assert_eq!(integrate(&s), 9.0); // ∫0..3 2t dt
    }

    #[test]
    fn lookup_paths() {
        let v = serde_json::json!({"max_temp_c": {"motor": 80.0}, "rotors": [{"index": 1}]});
        assert_eq!(lookup(&v, "max_temp_c.motor").unwrap().as_f64(), Some(80.0));
        assert_eq!(lookup(&v, "rotors.0.index").unwrap().as_i64(), Some(1));
        assert!(lookup(&v, "nope").is_none());
    }
}
