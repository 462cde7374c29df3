//! The planner's cost model: steady-state performance of the calibrated fixed-wing model
//! ([`SteadyModel`]: the trimmed 6-DoF airframe with the full electric chain), solved once per
//! altitude level of the lattice and cached, so that a segment's energy and time inside the
//! search are a wind triangle and a few multiplications.
//!
//! Per level: the climb at the aircraft's climb schedule (calibrated airspeed and battery-side
//! power, capped by the maximum-continuous envelope), level flight at every candidate speed the
//! maximum-continuous envelope can hold, power-off descents at the same speeds, and the best
//! glide. Battery state: [`crate::validation::steady::STEADY_BATTERY_SOC`] at full health (the
//! same state as the validation against the handbook).

use rayon::prelude::*;

use crate::atmosphere::{AirState, Atmosphere};
use crate::powertrain::electric_chain::PowerSettingKind;
use crate::units::{kt_to_mps, mps_to_kt};
use crate::validation::steady::SteadyModel;

/// How the aircraft climbs: at a calibrated airspeed and a battery-side power (the handbook's
/// climb schedule, e.g. the Velis POH's 75 KIAS at 48 kW).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct ClimbSchedule {
    pub cas_mps: f64,
    pub battery_power_w: f64,
}

/// Steady climb at one level.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ClimbPerf {
    pub cas_mps: f64,
    pub tas_mps: f64,
    /// Rate of climb through the air mass, m/s.
    pub roc_mps: f64,
    pub battery_power_w: f64,
}

/// A steady point (level flight, or a power-off descent).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SpeedPerf {
    pub cas_mps: f64,
    pub tas_mps: f64,
    /// Rate of descent, m/s (0 in level flight).
    pub sink_mps: f64,
    /// Battery terminal power, W (≥ 0: the planner does not count on windmilling regeneration).
    pub battery_power_w: f64,
}

/// Everything the search needs at one altitude.
#[derive(Debug, Clone, PartialEq)]
pub struct LevelPerf {
    pub alt_msl_m: f64,
    pub air: AirState,
    pub climb: Option<ClimbPerf>,
    /// Level flight within the maximum-continuous envelope, by increasing speed.
    pub cruise: Vec<SpeedPerf>,
    /// Power-off descents, by increasing speed.
    pub descent: Vec<SpeedPerf>,
    /// Best glide: speed and still-air glide ratio.
    pub best_glide: Option<(SpeedPerf, f64)>,
}

/// Candidate cruise and descent speeds, KCAS.
pub const CANDIDATE_KCAS: [f64; 11] = [
    60.0, 65.0, 70.0, 75.0, 80.0, 85.0, 90.0, 95.0, 100.0, 105.0, 110.0,
];

/// The performance at every level, cached.
#[derive(Debug, Clone)]
pub struct PerformanceTable {
    pub levels: Vec<LevelPerf>,
    pub schedule: ClimbSchedule,
    /// Trims solved to build the table.
    pub trims: usize,
}

impl PerformanceTable {
    /// Solve the table at `alts_msl_m` (each level independently, in parallel).
    pub fn build(
        model: &SteadyModel,
        atmosphere: &Atmosphere,
        schedule: ClimbSchedule,
        alts_msl_m: &[f64],
    ) -> Self {
        let solved: Vec<(LevelPerf, usize)> = alts_msl_m
            .par_iter()
            .map(|&h| level_perf(model, atmosphere, schedule, h))
            .collect();
        let trims = solved.iter().map(|(_, n)| n).sum();
        Self {
            levels: solved.into_iter().map(|(l, _)| l).collect(),
            schedule,
            trims,
        }
    }
}

fn level_perf(
    model: &SteadyModel,
    atmosphere: &Atmosphere,
    schedule: ClimbSchedule,
    alt_msl_m: f64,
) -> (LevelPerf, usize) {
    let air = atmosphere.at(alt_msl_m);
    let mut trims = 0usize;
    let climb = model
        .climb(schedule.cas_mps, schedule.battery_power_w, &air)
        .ok()
        .filter(|p| p.climb_rate_mps > 0.05)
        .map(|p| ClimbPerf {
            cas_mps: p.cas_mps,
            tas_mps: p.tas_mps,
            roc_mps: p.climb_rate_mps,
            battery_power_w: p.chain.battery_power_w,
        });
    trims += 1;
    let chain = model.chain(&air).ok();
    let mcp_throttle = |tas: f64| {
        chain.as_ref().map(|c| {
            c.throttle_for_setting(PowerSettingKind::MaxContinuous, tas, air.density_kg_m3)
        })
    };
    let mut cruise = Vec::new();
    let mut descent = Vec::new();
    for kcas in CANDIDATE_KCAS {
        let cas = kt_to_mps(kcas);
        trims += 2;
        if let Ok(p) = model.level_at(cas, &air)
            && mcp_throttle(p.tas_mps).is_some_and(|t| p.trim.controls.throttle <= t + 1e-9)
        {
            cruise.push(SpeedPerf {
                cas_mps: p.cas_mps,
                tas_mps: p.tas_mps,
                sink_mps: 0.0,
                battery_power_w: p.chain.battery_power_w.max(0.0),
            });
        }
        if let Ok(p) = model.glide(cas, &air)
            && p.climb_rate_mps < 0.0
        {
            descent.push(SpeedPerf {
                cas_mps: p.cas_mps,
                tas_mps: p.tas_mps,
                sink_mps: -p.climb_rate_mps,
                battery_power_w: p.chain.battery_power_w.max(0.0),
            });
        }
    }
    trims += 32;
    let best_glide = model.best_glide(&air).ok().and_then(|p| {
        let ratio = p.glide_ratio();
        (ratio.is_finite() && ratio > 0.0).then_some((
            SpeedPerf {
                cas_mps: p.cas_mps,
                tas_mps: p.tas_mps,
                sink_mps: -p.climb_rate_mps,
                battery_power_w: 0.0,
            },
            ratio,
        ))
    });
    (
        LevelPerf {
            alt_msl_m,
            air,
            climb,
            cruise,
            descent,
            best_glide,
        },
        trims,
    )
}

impl SpeedPerf {
    pub fn kcas(&self) -> f64 {
        mps_to_kt(self.cas_mps)
    }
}
