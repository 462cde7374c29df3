//! Hybrid-electric aircraft flying segment missions with wind (SPEC §5): a quasi-steady point
//! mass over a spherical Earth (great-circle navigation, wind triangle per segment), the
//! powertrain of [`crate::powertrain::hybrid`] split each tick by its strategy, a battery
//! through [`BatteryModel`], fuel burnt from the engine model.
//!
//! Order of one tick: segment bookkeeping (end conditions, next segment) → flight condition →
//! required thrust and shaft power → strategy split → engine fuel flow → battery current →
//! integrate (battery, fuel, mass, position, altitude) → energy ledger.
//!
//! | submodule | holds |
//! |---|---|
//! | `asset` | the `kind = "hybrid"` aircraft asset file and the powertrain it composes |
//! | `flight` | required power: drag polar, rotor-borne flight from the propeller map, wind triangle |
//! | `sim` | the runnable simulation ([`HybridSim`]), its recording and metrics |

pub mod asset;
mod battery_link;
pub mod flight;
mod layout;
mod sim;

pub use asset::HybridAircraftAsset;
pub use sim::{BatteryFactory, EnergyLedger, HybridSim, HybridSimConfig, default_battery_factory};

use crate::runner::Simulation;
use crate::scenario::LoadedScene;

/// Why a scene could not be built into a hybrid simulation.
#[derive(Debug, thiserror::Error)]
pub enum BuildError {
    #[error(transparent)]
    Asset(#[from] crate::assets::AssetError),
    #[error(transparent)]
    Scene(#[from] crate::scenario::SceneError),
    #[error("{0}")]
    Other(String),
}

/// Build a runnable hybrid simulation from a loaded scene (the scene's `[hybrid]` section and
/// its `kind = "hybrid"` aircraft asset), with the battery model the asset names.
pub fn build(loaded: &LoadedScene) -> Result<Box<dyn Simulation>, BuildError> {
    Ok(Box::new(HybridSim::from_scene(
        loaded,
        &default_battery_factory,
        &HybridSimConfig::default(),
    )?))
}
