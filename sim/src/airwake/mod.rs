//! Airwake tables: on-disk format, loading with validation, sampling (trilinear in space, linear
//! in time), scaling to the scene wind, attached to a building pose, slices for display.
//!
//! ```no_run
//! use voltwake_sim::airwake::{AirwakeTable, AttachedAirwake};
//! # fn f(scene: &voltwake_sim::scenario::Scene) -> Result<(), Box<dyn std::error::Error>> {
//! let b = &scene.buildings[0];
//! let table = AirwakeTable::load(std::path::Path::new("assets/airwake/vertiport_10kt_n.npz"))?;
//! let wake = AttachedAirwake::new(table, b, &scene.wind)?;
//! if let Some(v) = wake.wind_enu_mps([0.0, 10.0, 35.0], 1.5) { /* air velocity, ENU m/s */ }
//! # Ok(()) }
//! ```
//!
//! The format is documented in `docs/airwake-format.md`.

pub mod analytic;
pub mod attach;
pub mod npz;
pub mod slice;
pub mod table;

pub use analytic::AnalyticWake;
pub use attach::{AttachedAirwake, DEFAULT_DIRECTION_TOLERANCE_DEG};
pub use slice::{SliceField, SliceImage, SlicePlane, heat_rgba};
pub use table::{
    AirwakeTable, FORMAT_VERSION, Frames, RefWind, Storage, TableBuilding, f16_error_bound_mps,
};

/// Errors of loading, validating and attaching airwake tables.
#[derive(Debug, thiserror::Error)]
pub enum AirwakeError {
    #[error("{path}: {source}")]
    Io {
        path: String,
        source: std::io::Error,
    },
    #[error("{path}: not a valid airwake table: {msg}")]
    Format { path: String, msg: String },
    #[error("{path}: airwake table has no `{name}` array")]
    MissingArray { path: String, name: String },
    #[error(
        "{path}: airwake table format version {found} is not supported (this build reads version {supported})"
    )]
    UnknownVersion {
        path: String,
        found: i64,
        supported: i64,
    },
    #[error("{path}: `{array}` does not match the header: expected {expected}, found {found}")]
    DimsMismatch {
        path: String,
        array: String,
        expected: String,
        found: String,
    },
    #[error("{path}: `spacing_m` along {axis} is {value}; spacing must be > 0")]
    BadSpacing {
        path: String,
        axis: String,
        value: f64,
    },
    #[error("{path}: `{array}` holds a NaN or infinite value at {at}")]
    NonFinite {
        path: String,
        array: String,
        at: String,
    },
    #[error("building `{building}`: {msg}")]
    BuildingMismatch { building: String, msg: String },
    #[error(
        "building `{building}`: the scene wind comes from {scene_rel_deg:.1}° relative to the building \
         but the table was computed for {table_rel_deg:.1}° (residual {residual_deg:.1}° after the \
         building's symmetry, tolerance {tolerance_deg}°); bake a table for this direction"
    )]
    DirectionMismatch {
        building: String,
        table_rel_deg: f64,
        scene_rel_deg: f64,
        residual_deg: f64,
        tolerance_deg: f64,
    },
    #[error("{path}: cannot be nested in `{base}`: {msg}")]
    Nest {
        path: String,
        base: String,
        msg: String,
    },
    #[error("bad wind: {0}")]
    BadWind(String),
}

#[cfg(test)]
mod tests;
