//! Voltwake simulation library: all physics and the scenario model. Knows nothing of any GUI.
//!
//! Data flow (see `ARCHITECTURE.md` at the repository root):
//! scene `.toml` → [`scenario`] (parse, validate) → `build` → a runnable world →
//! [`runner`] steps it at fixed integer ticks → [`recorder`] outputs → [`metrics`] report.
//!
//! Everything inside is SI with units in names (`alt_msl_m`, `power_w`, `temp_c`);
//! transforms are named `a_from_b`.

pub mod airframe;
pub mod airwake;
pub mod assets;
pub mod atmosphere;
pub mod control;
pub mod events;
pub mod frames;
pub mod input_file;
pub mod integrate;
pub mod lbm;
pub mod linalg;
pub mod metrics;
pub mod mission;
pub mod planner;
pub mod powertrain;
pub mod recorder;
pub mod rigid_body;
pub mod runner;
pub mod scenario;
pub mod terrain;
#[cfg(test)]
pub(crate) mod test_support;
pub mod thermal;
pub mod time;
pub mod trim;
pub mod units;
pub mod validation;
pub mod vehicle;
pub mod wind;
pub mod work_budget;
