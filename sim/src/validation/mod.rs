//! Model validation against published reference data (`voltwake validate-model`).
//!
//! A vehicle's reference file (e.g. `assets/aircraft/velis_electro/reference_performance.toml`)
//! holds the published rows with their sources and tolerances. The checks fly each reference
//! condition with the full model (the trimmed 6-DoF airframe with the complete electric chain for
//! steady climbs, level flight and glides; the equivalent-circuit battery for the per-phase energy
//! table) and compare: [`report::validate_fixed_wing`] gives the rows, model beside reference,
//! with the error and whether it is inside its tolerance.
//!
//! - [`reference`]: the reference file's types.
//! - [`steady`]: steady-state performance of the fixed-wing model at a flight condition.
//! - [`battery_phases`]: %SOC used by a phase, energy per 100 % SOC.
//! - [`report`]: the comparison rows and the Markdown report.
//! - [`plots`]: PNG plots of model against reference.
//! - [`lift_cruise`]: the lift+cruise validation (mission calculator against the reference
//!   study's table, drag build-up).
//! - [`fit`]: the calibration of the parameters to named rows, on the fast longitudinal
//!   equations of [`point_mass`].

pub mod battery_phases;
pub mod fit;
pub mod lift_cruise;
pub mod plots;
pub mod point_mass;
pub mod reference;
pub mod report;
pub mod steady;

/// Errors of a validation run.
#[derive(Debug, thiserror::Error)]
pub enum ValidationError {
    #[error(transparent)]
    Asset(#[from] crate::assets::AssetError),
    #[error(transparent)]
    Powertrain(#[from] crate::powertrain::electric_chain::PowertrainError),
    #[error("{file}: field `{field}`: {message}")]
    Invalid {
        file: String,
        field: String,
        message: String,
    },
    #[error("{0}")]
    Other(String),
}

/// The `kind` of an aircraft asset file (`fixed_wing`, `lift_cruise`, …), to pick its validation.
pub fn asset_kind(path: &std::path::Path) -> Result<String, ValidationError> {
    let file = path.display().to_string();
    let text = crate::input_file::read_text(path).map_err(|source| {
        ValidationError::Asset(crate::assets::AssetError::Io {
            file: file.clone(),
            source,
        })
    })?;
    let table: toml::Table = toml::from_str(&text).map_err(|e| ValidationError::Invalid {
        file: file.clone(),
        field: String::new(),
        message: e.to_string(),
    })?;
    table
        .get("kind")
        .and_then(|v| v.as_str())
        .map(str::to_owned)
        .ok_or_else(|| ValidationError::Invalid {
            file,
            field: "kind".into(),
            message: "missing: the asset must say its vehicle kind".into(),
        })
}
