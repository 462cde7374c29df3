//! The quadrotor aircraft asset (`assets/aircraft/quadrotor_*.toml`, `kind = "quadrotor"`).

use crate::airframe::multirotor::{MultirotorAero, ProfilePowerFactor};
use crate::assets::AssetError;
use crate::powertrain::battery::PackTopology;
use serde::Deserialize;
use std::path::{Path, PathBuf};

#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct QuadrotorAsset {
    /// `quadrotor`.
    pub kind: String,
    pub name: String,
    #[serde(default)]
    pub description: String,
    pub mass: MassData,
    pub rotor: RotorData,
    pub airframe: AirframeData,
    pub drive: DriveData,
    pub battery: BatteryData,
}

#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MassData {
    pub gross_mass_kg: f64,
}

#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RotorData {
    pub count: u32,
    pub radius_m: f64,
    pub solidity: f64,
    pub tip_speed_mps: f64,
    pub kappa_hover: f64,
    pub kappa_mu_coeff: f64,
    pub cd_mean: f64,
    #[serde(default = "exact")]
    pub profile_factor: ProfilePowerFactor,
}

fn exact() -> ProfilePowerFactor {
    ProfilePowerFactor::Exact
}

#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AirframeData {
    pub flat_plate_area_m2: f64,
}

#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DriveData {
    /// Battery-to-shaft efficiency (motor × controller).
    pub efficiency: f64,
}

#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BatteryData {
    /// Electrochemistry cell asset, relative to this file.
    pub electrochem_cell: PathBuf,
    /// Shepherd cell asset, relative to this file.
    pub shepherd_cell: PathBuf,
    /// Equivalent-circuit cell (`powertrain::battery_ecm::CellParams`), relative to this file.
    #[serde(default)]
    pub ecm_cell: Option<PathBuf>,
    pub topology: PackTopology,
    /// The reference vehicle's battery energy, kWh (information; checked by tests).
    #[serde(default)]
    pub reference_energy_kwh: Option<f64>,
    #[serde(default)]
    pub reference_mass_kg: Option<f64>,
}

impl QuadrotorAsset {
    pub fn aero(&self) -> MultirotorAero {
        let r = &self.rotor;
        MultirotorAero {
            n_rotors: r.count,
            radius_m: r.radius_m,
            solidity: r.solidity,
            tip_speed_mps: r.tip_speed_mps,
            cd_mean: r.cd_mean,
            kappa_hover: r.kappa_hover,
            kappa_mu_coeff: r.kappa_mu_coeff,
            flat_plate_area_m2: self.airframe.flat_plate_area_m2,
            profile_factor: r.profile_factor,
        }
    }

    fn validate(&self, file: &Path) -> Result<(), AssetError> {
        let bad = |field: &str, message: String| {
            Err(AssetError::Invalid {
                file: file.display().to_string(),
                field: field.into(),
                message,
            })
        };
        if self.kind != "quadrotor" {
            return bad("kind", format!("expected `quadrotor`, got `{}`", self.kind));
        }
        let r = &self.rotor;
        if r.count == 0 || r.count > 64 {
            return bad("rotor.count", format!("{} is outside 1…64", r.count));
        }
        for (f, v, lo, hi) in [
            ("mass.gross_mass_kg", self.mass.gross_mass_kg, 0.1, 1e6),
            ("rotor.radius_m", r.radius_m, 0.01, 50.0),
            ("rotor.solidity", r.solidity, 1e-3, 1.0),
            ("rotor.tip_speed_mps", r.tip_speed_mps, 1.0, 340.0),
            ("rotor.kappa_hover", r.kappa_hover, 1.0, 3.0),
            ("rotor.kappa_mu_coeff", r.kappa_mu_coeff, 0.0, 100.0),
            ("rotor.cd_mean", r.cd_mean, 0.0, 0.5),
            (
                "airframe.flat_plate_area_m2",
                self.airframe.flat_plate_area_m2,
                0.0,
                1000.0,
            ),
            ("drive.efficiency", self.drive.efficiency, 0.05, 1.0),
        ] {
            if !(v.is_finite() && v >= lo && v <= hi) {
                return bad(
                    f,
                    format!("{} is outside {lo}…{hi}", crate::units::number_text(v)),
                );
            }
        }
        if let ProfilePowerFactor::Linear { k } = r.profile_factor
            && !(k.is_finite() && (0.0..=20.0).contains(&k))
        {
            return bad("rotor.profile_factor.k", format!("{k} is outside 0…20"));
        }
        self.battery
            .topology
            .validate()
            .or_else(|(f, m)| bad(&format!("battery.topology.{f}"), m))
    }
}

/// Load and validate a quadrotor asset.
pub fn load_quadrotor_asset(path: &Path) -> Result<QuadrotorAsset, AssetError> {
    let a: QuadrotorAsset = crate::assets::load_toml(path)?;
    a.validate(path)?;
    Ok(a)
}
