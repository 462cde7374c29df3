//! A fitted response surface as saved in `model.json`, loading with checks, and evaluation.
//!
//! The coefficients multiply the monomials of the *standardised* inputs (see [`super::poly`]);
//! [`SurrogateModel::raw_coefficients`] re-expresses them in the raw inputs for reading.

use super::SurrogateError;
use super::poly::{MAX_DEGREE, MAX_INPUTS, PolyBasis};
use serde::{Deserialize, Serialize};
use std::path::Path;

/// `format` of a model file.
pub const FORMAT: &str = "voltwake-response-surface";
/// `version` of the model file layout this build reads and writes.
pub const VERSION: u32 = 1;

/// Per-input mean and standard deviation of the training rows: `z = (x − mean)/std`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Standardisation {
    pub mean: Vec<f64>,
    pub std: Vec<f64>,
}

/// Range of each input over all rows (evaluation clamps to it: no polynomial extrapolation).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct InputRange {
    pub min: Vec<f64>,
    pub max: Vec<f64>,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SplitInfo {
    pub train_fraction: f64,
    pub seed: u64,
    pub rows_train: usize,
    pub rows_validation: usize,
}

/// The data a model was fitted on.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DataSource {
    /// File name of the log (no directories).
    pub file: String,
    /// Data rows in the file.
    pub rows: usize,
}

/// A polynomial response surface.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SurrogateModel {
    pub format: String,
    pub version: u32,
    /// Input column names, in the order of the standardisation and the exponents.
    pub inputs: Vec<String>,
    pub output: String,
    pub degree: u32,
    pub standardisation: Standardisation,
    pub input_range: InputRange,
    /// Term names in coefficient order (`1`, `a`, `a^2`, `a*b`, …; checked on load).
    pub terms: Vec<String>,
    /// Coefficients on the standardised monomials.
    pub coefficients: Vec<f64>,
    pub r2_train: f64,
    pub r2_validation: f64,
    pub rmse_train: f64,
    pub rmse_validation: f64,
    pub split: SplitInfo,
    pub data: DataSource,
    /// Row filters the fit used (`torque_nm>0`); empty: every row.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub row_filter: Vec<String>,
    /// Fitted on synthetic logs (generated from the physics models), not flight data.
    pub synthetic: bool,
    #[serde(skip)]
    pub(crate) basis: Option<PolyBasis>,
}

impl PartialEq for SurrogateModel {
    fn eq(&self, o: &Self) -> bool {
        serde_json::to_value(self).ok() == serde_json::to_value(o).ok()
    }
}

impl SurrogateModel {
    /// Attach the evaluation basis (after construction or deserialisation).
    pub(crate) fn compiled(mut self) -> Self {
        self.basis = Some(PolyBasis::new(self.inputs.len(), self.degree));
        self
    }

    /// A linear model `y = c0 + Σ c_i·x_i` over given input ranges (hand-made surfaces, tests).
    pub fn linear(
        inputs: &[&str],
        output: &str,
        c0: f64,
        c: &[f64],
        ranges: &[(f64, f64)],
    ) -> Result<Self, SurrogateError> {
        let n = inputs.len();
        let mut coefficients = vec![c0];
        coefficients.extend_from_slice(c);
        let inputs: Vec<String> = inputs.iter().map(|s| s.to_string()).collect();
        let m = SurrogateModel {
            format: FORMAT.into(),
            version: VERSION,
            terms: PolyBasis::new(n, 1).term_names(&inputs),
            inputs,
            output: output.into(),
            degree: 1,
            standardisation: Standardisation {
                mean: vec![0.0; n],
                std: vec![1.0; n],
            },
            input_range: InputRange {
                min: ranges.iter().map(|r| r.0).collect(),
                max: ranges.iter().map(|r| r.1).collect(),
            },
            coefficients,
            r2_train: 1.0,
            r2_validation: 1.0,
            rmse_train: 0.0,
            rmse_validation: 0.0,
            split: SplitInfo {
                train_fraction: super::TRAIN_FRACTION,
                seed: 0,
                rows_train: 0,
                rows_validation: 0,
            },
            data: DataSource {
                file: "(hand-made)".into(),
                rows: 0,
            },
            row_filter: Vec::new(),
            synthetic: false,
            basis: None,
        };
        m.validate("(linear model)")?;
        Ok(m.compiled())
    }

    fn basis(&self) -> std::borrow::Cow<'_, PolyBasis> {
        match &self.basis {
            Some(b) => std::borrow::Cow::Borrowed(b),
            None => std::borrow::Cow::Owned(PolyBasis::new(self.inputs.len(), self.degree)),
        }
    }

    /// Read and check a model file. Errors name the file and the field.
    pub fn load(path: &Path) -> Result<Self, SurrogateError> {
        let file = path.display().to_string();
        let text = crate::input_file::read_text(path).map_err(|source| SurrogateError::Io {
            file: file.clone(),
            source,
        })?;
        Self::from_json(&text, &file)
    }

    /// Parse and check model JSON; `file` names the source in errors.
    pub fn from_json(text: &str, file: &str) -> Result<Self, SurrogateError> {
        let de = &mut serde_json::Deserializer::from_str(text);
        let m: SurrogateModel =
            serde_path_to_error::deserialize(de).map_err(|e| SurrogateError::Model {
                file: file.to_owned(),
                field: e.path().to_string(),
                message: e.into_inner().to_string(),
            })?;
        m.validate(file)?;
        Ok(m.compiled())
    }

    /// Write as pretty JSON (atomically).
    pub fn save(&self, path: &Path) -> Result<(), SurrogateError> {
        let text = serde_json::to_string_pretty(self).expect("model serialises") + "\n";
        crate::assets::write_atomic(path, text.as_bytes()).map_err(|e| SurrogateError::Csv {
            file: path.display().to_string(),
            message: e.to_string(),
        })
    }

    fn validate(&self, file: &str) -> Result<(), SurrogateError> {
        let bad = |field: &str, message: String| {
            Err(SurrogateError::Model {
                file: file.to_owned(),
                field: field.to_owned(),
                message,
            })
        };
        if self.format != FORMAT {
            return bad(
                "format",
                format!("expected \"{FORMAT}\", got \"{}\"", self.format),
            );
        }
        if self.version != VERSION {
            return bad(
                "version",
                format!(
                    "this build reads version {VERSION}, the file has {}",
                    self.version
                ),
            );
        }
        let n = self.inputs.len();
        if n == 0 || n > MAX_INPUTS {
            return bad("inputs", format!("{n} inputs; must be 1…{MAX_INPUTS}"));
        }
        if !(1..=MAX_DEGREE).contains(&self.degree) {
            return bad("degree", format!("{}; must be 1…{MAX_DEGREE}", self.degree));
        }
        for (field, v) in [
            ("standardisation.mean", &self.standardisation.mean),
            ("standardisation.std", &self.standardisation.std),
            ("input_range.min", &self.input_range.min),
            ("input_range.max", &self.input_range.max),
        ] {
            if v.len() != n {
                return bad(field, format!("has {} values for {n} inputs", v.len()));
            }
            if v.iter().any(|x| !x.is_finite()) {
                return bad(field, "values must be finite".into());
            }
        }
        if let Some(k) = (0..n).find(|&k| self.input_range.min[k] > self.input_range.max[k]) {
            return bad(
                "input_range",
                format!(
                    "input {k} ({}): min {} is above max {}",
                    self.inputs[k], self.input_range.min[k], self.input_range.max[k]
                ),
            );
        }
        if self.standardisation.std.iter().any(|s| *s <= 0.0) {
            return bad("standardisation.std", "values must be positive".into());
        }
        let basis = PolyBasis::new(n, self.degree);
        let names = basis.term_names(&self.inputs);
        if self.terms != names {
            return bad(
                "terms",
                format!(
                    "do not match the degree-{} basis of the inputs (expected {} terms: {})",
                    self.degree,
                    names.len(),
                    names.join(", ")
                ),
            );
        }
        if self.coefficients.len() != names.len() {
            return bad(
                "coefficients",
                format!(
                    "has {} values for {} terms",
                    self.coefficients.len(),
                    names.len()
                ),
            );
        }
        if self.coefficients.iter().any(|c| !c.is_finite()) {
            return bad("coefficients", "values must be finite".into());
        }
        Ok(())
    }

    /// Value at raw inputs given in the model's input order. Inputs are clamped to the range
    /// seen in the data (a polynomial must not extrapolate).
    pub fn predict(&self, x: &[f64]) -> f64 {
        let n = self.inputs.len();
        let mut z = [0.0f64; MAX_INPUTS];
        let s = &self.standardisation;
        let r = &self.input_range;
        for (k, zk) in z.iter_mut().enumerate().take(n) {
            let v = x.get(k).copied().unwrap_or(s.mean[k]);
            let v = if v.is_finite() {
                v.clamp(r.min[k], r.max[k])
            } else {
                s.mean[k]
            };
            *zk = (v - s.mean[k]) / s.std[k];
        }
        self.basis().evaluate(&self.coefficients, &z[..n])
    }

    /// Value without clamping (for tests of the fitted polynomial itself).
    pub fn predict_unclamped(&self, x: &[f64]) -> f64 {
        let n = self.inputs.len();
        let mut z = [0.0f64; MAX_INPUTS];
        let s = &self.standardisation;
        for k in 0..n {
            z[k] = (x[k] - s.mean[k]) / s.std[k];
        }
        self.basis().evaluate(&self.coefficients, &z[..n])
    }

    /// Coefficients of the same polynomial in the raw (unstandardised) inputs, on the basis
    /// named by `terms`.
    pub fn raw_coefficients(&self) -> Vec<f64> {
        self.basis().raw_coefficients(
            &self.coefficients,
            &self.standardisation.mean,
            &self.standardisation.std,
        )
    }

    /// A one-paragraph description (CLI output, test logs).
    pub fn summary(&self) -> String {
        format!(
            "{} = poly{}({}): {} terms, R² train {:.5} ({} rows), validation {:.5} ({} rows), RMSE {:.4e} / {:.4e}; data {} ({} rows{})",
            self.output,
            self.degree,
            self.inputs.join(", "),
            self.terms.len(),
            self.r2_train,
            self.split.rows_train,
            self.r2_validation,
            self.split.rows_validation,
            self.rmse_train,
            self.rmse_validation,
            self.data.file,
            self.data.rows,
            if self.synthetic { ", SYNTHETIC" } else { "" }
        )
    }
}
