//! Engine test-point files (`assets/components/engine_*.toml`): geometry, fuel, full-load curve
//! and steady-state test points, from which the Willans coefficients are fitted on load.

use super::{
    EngineGeometry, EngineTestPoint, FuelKind, WillansCoefficients, WillansEngine, WillansFit,
    fit_willans,
};
use crate::assets::AssetError;
use serde::Deserialize;
use std::path::Path;

/// One row of the full-load curve: speed and either torque or BMEP.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FullLoadRow {
    pub rpm: f64,
    #[serde(default)]
    pub torque_nm: Option<f64>,
    #[serde(default)]
    pub bmep_kpa: Option<f64>,
}

/// One steady-state test point: speed, load (torque or BMEP), fuel (flow or BSFC).
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EngineTestPointRow {
    pub rpm: f64,
    #[serde(default)]
    pub torque_nm: Option<f64>,
    #[serde(default)]
    pub bmep_kpa: Option<f64>,
    #[serde(default)]
    pub fuel_g_h: Option<f64>,
    #[serde(default)]
    pub bsfc_g_kwh: Option<f64>,
}

/// An engine data file.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EngineAsset {
    /// Always `engine`.
    pub kind: String,
    pub name: String,
    /// Where the data come from (free text; each row may also carry a comment).
    #[serde(default)]
    pub source: String,
    pub fuel: FuelKind,
    pub displacement_l: f64,
    pub stroke_mm: f64,
    #[serde(default)]
    pub bore_mm: Option<f64>,
    #[serde(default)]
    pub cylinders: Option<u32>,
    /// 4 (four-stroke) or 2 (two-stroke).
    pub strokes: u32,
    #[serde(default)]
    pub full_load: Vec<FullLoadRow>,
    #[serde(default)]
    pub test_points: Vec<EngineTestPointRow>,
    /// Known coefficients (optional): used instead of a fit when there are no test points.
    #[serde(default)]
    pub willans: Option<WillansCoefficients>,
}

fn invalid(path: &Path, field: &str, message: impl Into<String>) -> AssetError {
    AssetError::Invalid {
        file: path.display().to_string(),
        field: field.into(),
        message: message.into(),
    }
}

impl EngineAsset {
    pub fn geometry(&self) -> EngineGeometry {
        EngineGeometry {
            displacement_m3: self.displacement_l * 1.0e-3,
            stroke_m: self.stroke_mm * 1.0e-3,
            revs_per_cycle: if self.strokes == 2 { 1.0 } else { 2.0 },
        }
    }

    /// Build the engine: validate, convert the rows to SI and fit (or take) the coefficients.
    pub fn build(&self, path: &Path) -> Result<(WillansEngine, Option<WillansFit>), AssetError> {
        if self.kind != "engine" {
            return Err(invalid(
                path,
                "kind",
                format!("expected `engine`, got `{}`", self.kind),
            ));
        }
        // Physical ranges, from a 5 cm³ model engine to a 100 L radial (issue 14: a stroke of
        // 1e308 mm passed the positivity check and hung the fit on infinite piston speeds).
        let range = |field: &str, v: f64, lo: f64, hi: f64| {
            if v.is_finite() && (lo..=hi).contains(&v) {
                Ok(())
            } else {
                Err(invalid(
                    path,
                    field,
                    format!(
                        "{} is outside {lo}…{hi} (an engine's plausible range)",
                        crate::units::number_text(v)
                    ),
                ))
            }
        };
        range("displacement_l", self.displacement_l, 0.005, 100.0)?;
        range("stroke_mm", self.stroke_mm, 5.0, 500.0)?;
        if let Some(b) = self.bore_mm {
            range("bore_mm", b, 5.0, 500.0)?;
        }
        if let Some(c) = self.cylinders
            && !(1..=64).contains(&c)
        {
            return Err(invalid(path, "cylinders", format!("{c} is outside 1…64")));
        }
        for (i, r) in self.full_load.iter().enumerate() {
            range(&format!("full_load[{i}].rpm"), r.rpm, 100.0, 30_000.0)?;
            if let Some(t) = r.torque_nm {
                range(&format!("full_load[{i}].torque_nm"), t, 1e-3, 1e5)?;
            }
            if let Some(b) = r.bmep_kpa {
                range(&format!("full_load[{i}].bmep_kpa"), b, 1.0, 10_000.0)?;
            }
        }
        for (i, r) in self.test_points.iter().enumerate() {
            range(&format!("test_points[{i}].rpm"), r.rpm, 100.0, 30_000.0)?;
            if let Some(t) = r.torque_nm {
                range(&format!("test_points[{i}].torque_nm"), t, -1e5, 1e5)?;
            }
            if let Some(b) = r.bmep_kpa {
                range(
                    &format!("test_points[{i}].bmep_kpa"),
                    b,
                    -10_000.0,
                    10_000.0,
                )?;
            }
            if let Some(f) = r.fuel_g_h {
                range(&format!("test_points[{i}].fuel_g_h"), f, 0.0, 1e7)?;
            }
            if let Some(b) = r.bsfc_g_kwh {
                range(&format!("test_points[{i}].bsfc_g_kwh"), b, 50.0, 10_000.0)?;
            }
        }
        if let Some(w) = &self.willans {
            for (k, v) in w.as_array().iter().enumerate() {
                if !v.is_finite() {
                    return Err(invalid(
                        path,
                        &format!("willans.{}", WillansCoefficients::FIELDS[k]),
                        format!("{v} is not a finite number"),
                    ));
                }
            }
        }
        if self.strokes != 2 && self.strokes != 4 {
            return Err(invalid(path, "strokes", "must be 2 or 4"));
        }
        let g = self.geometry();
        let lhv = self.fuel.properties().lhv_j_per_kg;
        let torque = |t: Option<f64>, b: Option<f64>, field: String| -> Result<f64, AssetError> {
            match (t, b) {
                (Some(t), None) => Ok(t),
                (None, Some(b)) => Ok(g.torque_from_pme_nm(b * 1.0e3)),
                _ => Err(invalid(
                    path,
                    &field,
                    "give exactly one of torque_nm or bmep_kpa",
                )),
            }
        };
        if self.full_load.len() < 2 {
            return Err(invalid(
                path,
                "full_load",
                "missing engine data: the full-load curve needs at least two rows",
            ));
        }
        let mut full_load = Vec::with_capacity(self.full_load.len());
        for (i, r) in self.full_load.iter().enumerate() {
            let t = torque(r.torque_nm, r.bmep_kpa, format!("full_load[{i}]"))?;
            if !(r.rpm > 0.0 && t > 0.0 && t.is_finite()) {
                return Err(invalid(
                    path,
                    &format!("full_load[{i}]"),
                    "speed and torque must be positive",
                ));
            }
            full_load.push((crate::units::rpm_to_rad_s(r.rpm), t));
        }
        let mut points = Vec::with_capacity(self.test_points.len());
        for (i, r) in self.test_points.iter().enumerate() {
            let field = format!("test_points[{i}]");
            let t = torque(r.torque_nm, r.bmep_kpa, field.clone())?;
            let w = crate::units::rpm_to_rad_s(r.rpm);
            let fuel = match (r.fuel_g_h, r.bsfc_g_kwh) {
                (Some(f), None) => f / 3.6e6,
                (None, Some(b)) => b * (w * t) / 3.6e9,
                _ => {
                    return Err(invalid(
                        path,
                        &field,
                        "give exactly one of fuel_g_h or bsfc_g_kwh",
                    ));
                }
            };
            if !(w > 0.0 && fuel.is_finite() && fuel >= 0.0 && t.is_finite()) {
                return Err(invalid(
                    path,
                    &field,
                    "speed, load and fuel must be finite and positive",
                ));
            }
            points.push(EngineTestPoint {
                speed_rad_s: w,
                torque_nm: t,
                fuel_kg_s: fuel,
            });
        }
        let (coeffs, fit) = if !points.is_empty() {
            let fit = fit_willans(&points, &g, lhv)
                .map_err(|e| invalid(path, "test_points", e.to_string()))?;
            (fit.coeffs, Some(fit))
        } else if let Some(c) = self.willans {
            (c, None)
        } else {
            return Err(invalid(
                path,
                "test_points",
                "missing engine data: give test points (or known willans coefficients)",
            ));
        };
        let engine = WillansEngine::new(self.name.clone(), self.fuel, g, coeffs, &full_load)
            .map_err(|e| invalid(path, "full_load", e.to_string()))?;
        Ok((engine, fit))
    }
}

/// Load an engine file and build the engine (fitting the test points).
pub fn load_engine_asset(
    path: &Path,
) -> Result<(WillansEngine, Option<WillansFit>, EngineAsset), AssetError> {
    let asset: EngineAsset = crate::assets::load_toml(path)?;
    let (engine, fit) = asset.build(path)?;
    Ok((engine, fit, asset))
}
