//! Scene documents (schema v1): serde types, loading with file/line/column/field errors,
//! `--set path=value` overrides, validation, and the JSON Schema reference.
//!
//! A scene is TOML. Unknown fields are rejected everywhere (`deny_unknown_fields`). Paths to
//! assets are relative to the scene file. Field names carry their units (`airspeed_kias`,
//! `alt_ft`, `isa_delta_c`); inside the code everything is converted to SI.

pub mod evtol;
pub mod fixtures;
pub mod hybrid;
mod load;
pub mod multirotor;
mod overrides;
pub mod types;

pub(crate) use load::line_col;
pub use load::{LoadedScene, SceneError, load_scene, load_scene_str, parse_scene_value};
pub use overrides::{SetOverride, apply_overrides, parse_set};
pub use types::*;

/// The schema version this build reads and writes.
pub const SCHEMA_VERSION: u32 = 1;

/// The JSON Schema of scene documents (the field reference kept in `docs/scene-schema.json`).
pub fn json_schema() -> serde_json::Value {
    let schema = schemars::schema_for!(Scene);
    serde_json::to_value(schema).expect("schema serialises")
}

#[cfg(test)]
mod tests;
