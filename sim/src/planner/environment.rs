//! The aircraft and its surroundings as a scene gives them (model, climb schedule, atmosphere,
//! wind, terrain, no-go zones, battery): what planning and reach read, and the scene's airports.

use super::airspace::NoGoZone;
use super::performance::ClimbSchedule;
use super::terrain_need::Heights;
use super::{BatteryEstimate, Endpoint, PlanError, PlanOptions};
use crate::atmosphere::Atmosphere;
use crate::frames::LocalFrame;
use crate::units::ft_to_m;
use crate::validation::steady::SteadyModel;
use crate::wind::SteadyWind;

/// The aircraft and its surroundings as a scene gives them: what planning and reach read.
pub struct SceneEnvironment {
    pub frame: LocalFrame,
    pub model: SteadyModel,
    /// The aircraft's reference climb (`reference_performance.toml` beside the asset) when it
    /// has one, else the default.
    pub climb: ClimbSchedule,
    pub atmosphere: Atmosphere,
    pub wind: SteadyWind,
    pub heights: Option<Box<dyn Heights>>,
    pub zones: Vec<NoGoZone>,
    pub battery: BatteryEstimate,
}

impl SceneEnvironment {
    /// From a scene: its terrain, atmosphere, wind, no-go areas and battery state, with the
    /// aircraft asset of the scene or `aircraft`.
    pub fn from_scene(
        loaded: &crate::scenario::LoadedScene,
        aircraft: Option<&std::path::Path>,
    ) -> Result<Self, PlanError> {
        use crate::powertrain::electric_chain::{ChainInit, ElectricChain};
        let s = &loaded.scene;
        let file = loaded.path.display().to_string();
        let asset = match aircraft {
            Some(p) => p.to_path_buf(),
            None => loaded.resolve(&s.aircraft.asset),
        };
        let (airframe, chain_params) = crate::validation::report::load_fixed_wing(&asset)
            .map_err(|e| PlanError::Input(e.to_string()))?;
        let mass_kg = s.aircraft.mass_kg.unwrap_or(airframe.mass.mass_kg);
        let reference = crate::validation::report::default_reference_path(&asset);
        let climb = if reference.exists() {
            let r = crate::validation::reference::FixedWingReference::load(&reference)
                .map_err(|e| PlanError::Input(e.to_string()))?;
            ClimbSchedule {
                cas_mps: crate::units::kt_to_mps(r.climb.airspeed_kias),
                battery_power_w: r.climb.battery_power_w,
            }
        } else {
            PlanOptions::default().climb
        };
        let b = &s.aircraft.battery;
        // the pack at the scene's battery temperature, else the sea-level outside air
        let atmosphere = Atmosphere::with_delta(s.atmosphere.isa_delta_c);
        let mut init = ChainInit::from_ambient(atmosphere.oat_c(0.0), b.initial_soc, b.soh);
        if let Some(t) = b.initial_temp_c {
            init.battery_temp_c = t;
        }
        let chain = ElectricChain::new(&chain_params, &init)
            .map_err(|e| PlanError::Input(format!("{}: {e}", asset.display())))?;
        let battery = BatteryEstimate::from_battery(chain.battery(), b.initial_soc);
        let frame = LocalFrame::new(s.origin.lat_deg, s.origin.lon_deg);
        let heights: Option<Box<dyn Heights>> = if s.terrain.sources.is_empty() {
            None
        } else {
            let paths: Vec<_> = s
                .terrain
                .sources
                .iter()
                .map(|p| loaded.resolve(p))
                .collect();
            let t = crate::terrain::Terrain::load(&paths)
                .map_err(|e| PlanError::Input(format!("{file}: terrain.sources: {e}")))?;
            Some(Box::new(t))
        };
        Ok(Self {
            frame,
            model: SteadyModel::new(airframe, chain_params, mass_kg),
            climb,
            atmosphere,
            wind: SteadyWind::from_config(&s.wind),
            heights,
            zones: s
                .no_go
                .iter()
                .map(|z| NoGoZone::from_scene(z, &frame))
                .collect(),
            battery,
        })
    }
}

/// An airport of a scene by ident (case-insensitive), the error naming the scene and listing
/// its airports.
pub fn scene_airport(
    loaded: &crate::scenario::LoadedScene,
    ident: &str,
    flag: &str,
) -> Result<Endpoint, PlanError> {
    let s = &loaded.scene;
    s.airports
        .iter()
        .find(|a| a.ident.eq_ignore_ascii_case(ident))
        .map(|a| Endpoint {
            ident: a.ident.clone(),
            lat_deg: a.lat_deg,
            lon_deg: a.lon_deg,
            elevation_msl_m: ft_to_m(a.elevation_ft),
        })
        .ok_or_else(|| {
            let known: Vec<&str> = s.airports.iter().map(|a| a.ident.as_str()).collect();
            PlanError::Input(format!(
                "{}: {flag} `{ident}` is not an airport of this scene (airports: {})",
                loaded.path.display(),
                if known.is_empty() {
                    "none".into()
                } else {
                    known.join(", ")
                }
            ))
        })
}
