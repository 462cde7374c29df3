//! Lift+cruise eVTOL mission section `[evtol]` (SPEC §3).
//!
//! Either a coupled approach / hover-hold run (`start`, `hover`, `duration_s`, fault strategies
//! compared side by side), or a quasi-steady multi-leg design mission (`design_mission`) that
//! sizes the battery. Faults come from the scene's `[[events]]` (`motor_torque_limit`).

use super::SceneError;
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};
use std::path::Path;

#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct EvtolMission {
    /// Initial condition of the coupled run: trimmed forward ascent (or hover) at this point.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub start: Option<EvtolStart>,
    /// Hover station held at the end of the approach.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub hover: Option<EvtolHover>,
    /// Length of the coupled run, s.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub duration_s: Option<f64>,
    /// Fault strategies flown side by side from the same initial state (default: `mirror`).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub strategies: Vec<FaultStrategy>,
    /// Rotor inflow model (default Pitt–Peters dynamic inflow).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub inflow: Option<crate::airframe::rotor::InflowModel>,
    /// Time constant of the collective actuators, s (default 0.05).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub collective_time_constant_s: Option<f64>,
    /// Reference time of the before/after metrics windows when the run has no fault, s
    /// (default: half the duration); with a fault the fault time is used.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub reference_time_s: Option<f64>,
    /// Quasi-steady multi-leg design mission over terrain (battery sizing).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub design_mission: Option<DesignMission>,
    /// What a `motor_torque_limit` event's `fraction` is a fraction of (default `rating`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub fault_basis: Option<FaultBasis>,
}

/// Basis of a motor fault's `fraction`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum FaultBasis {
    /// Of the motor's rated torque (the event's own definition).
    #[default]
    Rating,
    /// Of the power the motor was delivering when the fault came (SPEC §3: "rotor 1 limited to
    /// 50 % power"): at constant rpm the torque ceiling becomes `fraction ×` its mean torque over
    /// the last ≈ 0.5 s. The mirror strategy limits the mirror rotor to the same fraction of its
    /// own mean torque.
    PresentPower,
}

/// How the vehicle responds to a lift-motor fault.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum FaultStrategy {
    /// Reference mitigation: the mirrored rotor (1↔8, 2↔7, 3↔6, 4↔5) is limited equally; the
    /// fixed mixer is kept.
    Mirror,
    /// Fault-tolerant control allocation: bounded weighted least squares with the faulted
    /// rotor's reduced thrust ceiling.
    Ftca,
}

impl FaultStrategy {
    pub fn name(&self) -> &'static str {
        match self {
            FaultStrategy::Mirror => "mirror",
            FaultStrategy::Ftca => "ftca",
        }
    }
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct EvtolStart {
    /// Start position, m east / north of the scene origin.
    pub east_m: f64,
    pub north_m: f64,
    /// Start height above the ground beneath, m.
    pub height_agl_m: f64,
    /// Ground speed along the course to the hover station, kt (0 = start in hover).
    #[serde(default)]
    pub ground_speed_kt: f64,
    /// Climb rate, ft/min.
    #[serde(default)]
    pub climb_rate_fpm: f64,
    /// Heading held, degrees true (default: the course to the hover station).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub heading_deg: Option<f64>,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct EvtolHover {
    /// Hover station, m east / north of the scene origin.
    pub east_m: f64,
    pub north_m: f64,
    /// Radar altitude held over the station (height above the roof or ground beneath), m.
    pub radar_alt_m: f64,
    /// Start already in hover hold at the station (the baseline hover scenes).
    #[serde(default)]
    pub start_in_hover: bool,
}

/// Multi-leg design mission between named waypoints/airports of the scene.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct DesignMission {
    pub legs: Vec<DesignLeg>,
    /// Hover at each end of each leg, s (SPEC: 60).
    #[serde(default = "sixty")]
    pub hover_s: f64,
    /// Cruise speed, kt (true airspeed).
    #[serde(default = "hundred")]
    pub cruise_speed_kt: f64,
    /// Cruise height band above the terrain beneath, ft.
    #[serde(default = "thousand")]
    pub cruise_min_agl_ft: f64,
    #[serde(default = "fifteen_hundred")]
    pub cruise_max_agl_ft: f64,
    /// Vertical climb / descent between the pad and the transition height, ft AGL.
    #[serde(default = "fifty")]
    pub transition_agl_ft: f64,
    /// Quasi-steady time step, s.
    #[serde(default = "one")]
    pub step_s: f64,
}

fn sixty() -> f64 {
    60.0
}
fn hundred() -> f64 {
    100.0
}
fn thousand() -> f64 {
    1000.0
}
fn fifteen_hundred() -> f64 {
    1500.0
}
fn fifty() -> f64 {
    50.0
}
fn one() -> f64 {
    1.0
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct DesignLeg {
    /// Waypoint name or airport ident of the scene.
    pub from: String,
    pub to: String,
}

impl EvtolMission {
    /// Range and consistency checks; the field is named by its path in the scene.
    pub fn validate(&self, scene: &super::Scene, file: &Path) -> Result<(), SceneError> {
        let bad = |field: &str, msg: String| {
            Err(SceneError::invalid(file, format!("evtol.{field}"), msg))
        };
        let in_range = |field: &str, v: f64, lo: f64, hi: f64| -> Result<(), SceneError> {
            if !v.is_finite() || v < lo || v > hi {
                return Err(SceneError::invalid(
                    file,
                    format!("evtol.{field}"),
                    format!("{} is outside {lo}…{hi}", crate::units::number_text(v)),
                ));
            }
            Ok(())
        };
        if let Some(dm) = &self.design_mission {
            if self.start.is_some() || self.hover.is_some() {
                return bad(
                    "design_mission",
                    "a design mission excludes `start` and `hover` (it is a separate study)".into(),
                );
            }
            if dm.legs.is_empty() {
                return bad("design_mission.legs", "needs at least one leg".into());
            }
            let known = |n: &str| {
                scene.airports.iter().any(|a| a.ident == n)
                    || scene.waypoints.iter().any(|w| w.name == n)
            };
            for (i, l) in dm.legs.iter().enumerate() {
                for (f, n) in [("from", &l.from), ("to", &l.to)] {
                    if !known(n) {
                        return bad(
                            &format!("design_mission.legs[{i}].{f}"),
                            format!(
                                "`{n}` is neither an airport ident nor a waypoint name of this scene"
                            ),
                        );
                    }
                }
                if l.from == l.to {
                    return bad(
                        &format!("design_mission.legs[{i}].to"),
                        "a leg must go somewhere else".into(),
                    );
                }
            }
            in_range("design_mission.hover_s", dm.hover_s, 0.0, 3600.0)?;
            in_range(
                "design_mission.cruise_speed_kt",
                dm.cruise_speed_kt,
                60.0,
                200.0,
            )?;
            in_range(
                "design_mission.cruise_min_agl_ft",
                dm.cruise_min_agl_ft,
                100.0,
                10_000.0,
            )?;
            in_range(
                "design_mission.cruise_max_agl_ft",
                dm.cruise_max_agl_ft,
                dm.cruise_min_agl_ft,
                12_000.0,
            )?;
            in_range(
                "design_mission.transition_agl_ft",
                dm.transition_agl_ft,
                0.0,
                dm.cruise_min_agl_ft,
            )?;
            in_range("design_mission.step_s", dm.step_s, 0.01, 60.0)?;
            return Ok(());
        }
        let Some(start) = &self.start else {
            return bad(
                "start",
                "a coupled lift+cruise run needs `start` (or a `design_mission`)".into(),
            );
        };
        let Some(hover) = &self.hover else {
            return bad(
                "hover",
                "a coupled lift+cruise run needs a hover station `hover`".into(),
            );
        };
        in_range("start.east_m", start.east_m, -1e5, 1e5)?;
        in_range("start.north_m", start.north_m, -1e5, 1e5)?;
        in_range("start.height_agl_m", start.height_agl_m, 0.5, 3000.0)?;
        in_range("start.ground_speed_kt", start.ground_speed_kt, 0.0, 60.0)?;
        in_range(
            "start.climb_rate_fpm",
            start.climb_rate_fpm,
            -1000.0,
            1500.0,
        )?;
        if let Some(h) = start.heading_deg {
            in_range("start.heading_deg", h, -360.0, 360.0)?;
        }
        in_range("hover.east_m", hover.east_m, -1e5, 1e5)?;
        in_range("hover.north_m", hover.north_m, -1e5, 1e5)?;
        in_range("hover.radar_alt_m", hover.radar_alt_m, 1.0, 1000.0)?;
        if let Some(d) = self.duration_s {
            in_range("duration_s", d, 0.01, 3600.0)?;
        }
        if let Some(t) = self.reference_time_s {
            in_range("reference_time_s", t, 0.0, 3600.0)?;
        }
        if let Some(t) = self.collective_time_constant_s {
            in_range("collective_time_constant_s", t, 0.0, 1.0)?;
        }
        for (i, s) in self.strategies.iter().enumerate() {
            if self.strategies[..i].contains(s) {
                return bad(
                    &format!("strategies[{i}]"),
                    format!("`{}` is listed twice", s.name()),
                );
            }
        }
        Ok(())
    }

    /// Strategies to fly (default: the reference mirror strategy).
    pub fn strategies_or_default(&self) -> Vec<FaultStrategy> {
        if self.strategies.is_empty() {
            vec![FaultStrategy::Mirror]
        } else {
            self.strategies.clone()
        }
    }
}
