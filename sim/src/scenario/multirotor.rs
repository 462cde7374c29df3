//! Quadrotor trip section `[multirotor]` (SPEC §4): from/to vertiports, cruise altitude, the
//! battery model and pack, the power normalisation and the mission-profile settings (their
//! defaults are the reference study's profile).
//!
//! ```toml
//! [multirotor]
//! from = "KSQL"                 # airport idents of this scene
//! to = "KCCR"
//! cruise_alt_msl_m = 1000.0
//! battery = { model = "electrochem" }            # electrochem | shepherd | ecm
//! power_normalisation = { mode = "cruise_c_rate", c_rate = 0.6 }
//! ```

use crate::powertrain::battery::PackTopology;
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};
use std::path::PathBuf;

#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct MultirotorMission {
    /// Departure vertiport: an airport ident of this scene (`airports`).
    pub from: String,
    /// Destination vertiport: an airport ident of this scene.
    pub to: String,
    /// Cruise altitude, m MSL.
    pub cruise_alt_msl_m: f64,
    #[serde(default)]
    pub battery: MultirotorBattery,
    #[serde(default)]
    pub power_normalisation: PowerNormalisation,
    #[serde(default)]
    pub profile: MissionProfile,
}

/// Which battery model and pack the trip draws from.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct MultirotorBattery {
    #[serde(default)]
    pub model: BatteryModelChoice,
    /// Cell asset (relative to the scene file); default: the aircraft asset's cell for the model.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub cell_asset: Option<PathBuf>,
    /// Pack topology; default: the aircraft asset's pack.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub topology: Option<PackTopology>,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum BatteryModelChoice {
    /// NASA electrochemistry model (Daigle & Kulkarni 2013).
    #[default]
    Electrochem,
    /// Shepherd/Tremblay generic model.
    Shepherd,
    /// Equivalent circuit (OCV(SOC), R0 + RC).
    Ecm,
}

impl BatteryModelChoice {
    pub fn name(&self) -> &'static str {
        match self {
            BatteryModelChoice::Electrochem => "electrochem",
            BatteryModelChoice::Shepherd => "shepherd",
            BatteryModelChoice::Ecm => "ecm",
        }
    }
}

/// How the vehicle's electrical power is mapped onto the simulated pack.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize, JsonSchema)]
#[serde(tag = "mode", rename_all = "snake_case", deny_unknown_fields)]
pub enum PowerNormalisation {
    /// The pack supplies the vehicle's power as it is (a full-size vehicle pack).
    #[default]
    None,
    /// Scale the vehicle power so that steady cruise (best-range speed at cruise altitude)
    /// draws `c_rate` × capacity at the pack's nominal voltage (the reference study: 0.6 C on a
    /// 6S1P 22 A·h pack). The whole power history is scaled by the same factor.
    CruiseCRate { c_rate: f64 },
}

/// Mission-profile settings. Defaults are SPEC §4's profile; airspeeds default to the
/// computed maximum-endurance (climb, descent, approach) and best-range (cruise) speeds.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields, default)]
pub struct MissionProfile {
    /// Vertical take-off and landing acceleration, g (0.2).
    pub vertical_accel_g: f64,
    /// Height of the vertical take-off and landing segments, m AGL (15).
    pub vertical_height_agl_m: f64,
    /// Climb flight-path angle, degrees (10).
    pub climb_path_deg: f64,
    /// Descent flight-path angle, degrees below the horizon (45).
    pub descent_path_deg: f64,
    /// Approach flight-path angle, degrees below the horizon (8).
    pub approach_path_deg: f64,
    /// Height above the destination where the approach begins, m (150; assumed: ≈ 500 ft, a
    /// common heliport approach gate; not given by the reference study).
    pub approach_start_agl_m: f64,
    /// Along-path acceleration and deceleration limit between speeds, g (0.1; assumed).
    pub speed_change_accel_g: f64,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub climb_airspeed_mps: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub cruise_airspeed_mps: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub descent_airspeed_mps: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub approach_airspeed_mps: Option<f64>,
}

impl Default for MissionProfile {
    fn default() -> Self {
        Self {
            vertical_accel_g: 0.2,
            vertical_height_agl_m: 15.0,
            climb_path_deg: 10.0,
            descent_path_deg: 45.0,
            approach_path_deg: 8.0,
            approach_start_agl_m: 150.0,
            speed_change_accel_g: 0.1,
            climb_airspeed_mps: None,
            cruise_airspeed_mps: None,
            descent_airspeed_mps: None,
            approach_airspeed_mps: None,
        }
    }
}

/// Range and consistency checks of the `[multirotor]` section; the error names the field
/// (`multirotor.…`) and the file.
pub fn validate(
    m: &MultirotorMission,
    scene: &super::Scene,
    file: &std::path::Path,
) -> Result<(), super::SceneError> {
    let err = |field: &str, msg: String| {
        Err(super::SceneError::invalid(
            file,
            format!("multirotor.{field}"),
            msg,
        ))
    };
    let range = |field: &str, v: f64, lo: f64, hi: f64| -> Result<(), super::SceneError> {
        if !v.is_finite() || v < lo || v > hi {
            return err(
                field,
                format!("{} is outside {lo}…{hi}", crate::units::number_text(v)),
            );
        }
        Ok(())
    };
    for (field, ident) in [("from", &m.from), ("to", &m.to)] {
        if !scene.airports.iter().any(|a| &a.ident == ident) {
            return err(
                field,
                format!("`{ident}` is not an airport ident of this scene"),
            );
        }
    }
    if m.from == m.to {
        return err("to", "departure and destination are the same".into());
    }
    range("cruise_alt_msl_m", m.cruise_alt_msl_m, -400.0, 8000.0)?;
    if let Some(t) = &m.battery.topology {
        t.validate()
            .or_else(|(f, msg)| err(&format!("battery.topology.{f}"), msg))?;
    }
    if let PowerNormalisation::CruiseCRate { c_rate } = m.power_normalisation {
        range("power_normalisation.c_rate", c_rate, 1e-3, 20.0)?;
    }
    let p = &m.profile;
    range("profile.vertical_accel_g", p.vertical_accel_g, 0.01, 1.0)?;
    range(
        "profile.vertical_height_agl_m",
        p.vertical_height_agl_m,
        1.0,
        500.0,
    )?;
    range("profile.climb_path_deg", p.climb_path_deg, 1.0, 60.0)?;
    range("profile.descent_path_deg", p.descent_path_deg, 1.0, 80.0)?;
    range("profile.approach_path_deg", p.approach_path_deg, 1.0, 45.0)?;
    range(
        "profile.approach_start_agl_m",
        p.approach_start_agl_m,
        p.vertical_height_agl_m + 1.0,
        3000.0,
    )?;
    range(
        "profile.speed_change_accel_g",
        p.speed_change_accel_g,
        0.01,
        1.0,
    )?;
    for (f, v) in [
        ("profile.climb_airspeed_mps", p.climb_airspeed_mps),
        ("profile.cruise_airspeed_mps", p.cruise_airspeed_mps),
        ("profile.descent_airspeed_mps", p.descent_airspeed_mps),
        ("profile.approach_airspeed_mps", p.approach_airspeed_mps),
    ] {
        if let Some(v) = v {
            range(f, v, 1.0, 150.0)?;
        }
    }
    Ok(())
}
