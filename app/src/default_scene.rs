//! The scene a "New" document starts from.

use voltwake_sim::scenario::{
    AircraftConfig, Airport, AtmosphereConfig, BatteryInit, ComponentInit, Origin, SCHEMA_VERSION,
    Scene, SimConfig, TerrainConfig, WindConfig,
};

/// A new scene over Los Angeles: origin at Van Nuys, the Velis Electro, KVNY and KTOA, no route.
/// Airport positions and field elevations: FAA airport data (KVNY 34.20981 N 118.48998 W,
/// 802 ft; KTOA 33.80339 N 118.33962 W, 103 ft).
pub fn empty_scene() -> Scene {
    Scene {
        schema_version: SCHEMA_VERSION,
        name: "untitled".into(),
        description: String::new(),
        origin: Origin {
            lat_deg: 34.20981,
            lon_deg: -118.48998,
        },
        terrain: TerrainConfig::default(),
        atmosphere: AtmosphereConfig::default(),
        wind: WindConfig::default(),
        aircraft: AircraftConfig {
            asset: "../assets/aircraft/velis_electro.toml".into(),
            mass_kg: None,
            battery: BatteryInit::default(),
            motor: ComponentInit::default(),
            inverter: ComponentInit::default(),
            propeller: Default::default(),
        },
        airports: vec![
            Airport {
                ident: "KVNY".into(),
                name: "Van Nuys".into(),
                lat_deg: 34.20981,
                lon_deg: -118.48998,
                elevation_ft: 802.0,
            },
            Airport {
                ident: "KTOA".into(),
                name: "Zamperini Field (Torrance)".into(),
                lat_deg: 33.80339,
                lon_deg: -118.33962,
                elevation_ft: 103.0,
            },
        ],
        waypoints: Vec::new(),
        no_go: Vec::new(),
        route: None,
        buildings: Vec::new(),
        events: Vec::new(),
        evtol: None,
        multirotor: None,
        hybrid: None,
        sim: SimConfig::default(),
        expect: Default::default(),
    }
}
