//! A planned route as an ordinary scene (trim segments the user can open, edit and run), and its
//! re-flight with the full coupled simulation.
//!
//! Each leg becomes a waypoint (`PLAN<k>_<i>`, the destination keeps its ident) and one or two
//! segments: a climb at the climb schedule to the leg's altitude then a cruise to the waypoint, a
//! power-off descent to it then a cruise, or a cruise. The route uses the wind-triangle mode; the
//! scene keeps the base scene's terrain, atmosphere, wind, aircraft, airports, no-go areas and
//! simulation settings, with its file paths rebased for the folder it is written to.

use std::path::Path;

use super::{Objective, PlanResult, PlannedRoute};
use crate::runner::Outcome;
use crate::scenario::{LoadedScene, Route, RouteMode, RouteStart, Scene, Segment, Waypoint};
use crate::units::{m_to_ft, mps_to_kt};

/// The scene of a planned route, written as if it were saved at `out_path` (its relative paths
/// rebased from `base_path`).
pub fn route_scene(
    base: &Scene,
    base_path: &Path,
    out_path: &Path,
    result: &PlanResult,
    route: &PlannedRoute,
) -> Scene {
    let mut s = base.clone();
    s.name = format!(
        "{} to {}: planned route {} ({})",
        result.from.ident,
        result.to.ident,
        route.index,
        result.objective.name()
    );
    let e = &route.estimate;
    s.description = format!(
        "Written by `voltwake plan-route` (objective {}). Planner estimate: {:.2} kWh, {:.1} min, \
         {:.1} km, landing SOC {:.1} %, highest {:.0} ft MSL. The numbers of record are those of \
         running this scene.",
        result.objective.name(),
        e.energy_kwh,
        e.flight_time_s / 60.0,
        e.distance_m / 1000.0,
        100.0 * e.landing_soc,
        m_to_ft(e.max_alt_msl_m)
    );
    s.expect.clear();
    let climb_kias = (mps_to_kt(result_climb_cas(result)) * 10.0).round() / 10.0;
    let climb_kw = (result_climb_w(result) / 100.0).round() / 10.0;
    let taken = |n: &str, s: &Scene| {
        s.airports.iter().any(|a| a.ident == n) || s.waypoints.iter().any(|w| w.name == n)
    };
    let mut segments = Vec::new();
    let last = route.legs.len().saturating_sub(1);
    for (i, l) in route.legs.iter().enumerate() {
        let name = if i == last {
            result.to.ident.clone()
        } else {
            let mut n = format!("PLAN{}_{:02}", route.index, i + 1);
            while taken(&n, &s) {
                n.push('X');
            }
            s.waypoints.push(Waypoint {
                name: n.clone(),
                lat_deg: (l.to_lat_deg * 1e6).round() / 1e6,
                lon_deg: (l.to_lon_deg * 1e6).round() / 1e6,
            });
            n
        };
        let to_alt_ft = (m_to_ft(l.to_alt_msl_m) * 10.0).round() / 10.0;
        let cruise_kias = l.cruise_kcas.unwrap_or(climb_kias);
        if l.to_alt_msl_m > l.from_alt_msl_m + 0.5 {
            segments.push(Segment::Climb {
                airspeed_kias: climb_kias,
                to_alt_ft,
                climb_rate_fpm: None,
                flight_path_deg: None,
                power: None,
                power_kw: Some(climb_kw),
                to: Some(name.clone()),
                heading_deg: None,
            });
        } else if l.to_alt_msl_m < l.from_alt_msl_m - 0.5 {
            segments.push(Segment::Descend {
                airspeed_kias: l.descent_kcas.unwrap_or(cruise_kias),
                to_alt_ft,
                descent_rate_fpm: None,
                flight_path_deg: None,
                to: Some(name.clone()),
                heading_deg: None,
            });
        }
        segments.push(Segment::Cruise {
            airspeed_kias: cruise_kias,
            to: Some(name),
            heading_deg: None,
            distance_nm: None,
            duration_s: None,
        });
    }
    s.route = Some(Route {
        mode: RouteMode::WindTriangle,
        transition: Default::default(),
        start: RouteStart {
            at: result.from.ident.clone(),
            alt_ft: None,
            heading_deg: None,
        },
        segments,
    });
    rebase_paths(&mut s, base_path, out_path);
    s
}

fn result_climb_cas(r: &PlanResult) -> f64 {
    r.climb.cas_mps
}
fn result_climb_w(r: &PlanResult) -> f64 {
    r.climb.battery_power_w
}

/// Rewrite the scene's relative paths (relative to `from_scene`) relative to `to_scene`.
pub fn rebase_paths(scene: &mut Scene, from_scene: &Path, to_scene: &Path) {
    let abs = |p: &Path| -> std::path::PathBuf {
        let p = if p.is_absolute() {
            p.to_path_buf()
        } else {
            std::env::current_dir().unwrap_or_default().join(p)
        };
        std::fs::canonicalize(&p).unwrap_or(p)
    };
    let to_dir = abs(to_scene.parent().unwrap_or(Path::new(".")));
    for p in scene.paths_mut() {
        let target = abs(&crate::assets::resolve_relative(from_scene, p));
        if let Some(rel) = pathdiff::diff_paths(&target, &to_dir) {
            *p = rel;
        } else {
            *p = target;
        }
    }
}

/// The full run of a route's scene.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Reflight {
    pub outcome: Outcome,
    pub completed: bool,
    pub final_soc: Option<f64>,
    pub flight_time_s: Option<f64>,
    pub energy_used_kwh: Option<f64>,
    pub distance_m: Option<f64>,
    pub min_agl_m: Option<f64>,
    /// Components that went above their temperature limit.
    pub limit_exceedances: Vec<String>,
}

impl Reflight {
    /// The value the objective ranks by (lower is better), `None` for a run that did not arrive.
    pub fn rank_key(&self, objective: Objective) -> Option<f64> {
        if !self.completed {
            return None;
        }
        match objective {
            Objective::MaxLandingSoc => self.final_soc.map(|s| -s),
            Objective::MinTime => self.flight_time_s,
            Objective::MinEnergy => self.energy_used_kwh,
        }
    }
}

/// Run a scene (already loaded, its paths resolved against its file) with the full simulation.
pub fn refly(loaded: &LoadedScene) -> Result<Reflight, String> {
    let mut sim = crate::vehicle::build(loaded).map_err(|e| e.to_string())?;
    let report = crate::runner::run(sim.as_mut(), None, None);
    let m = &report.metrics;
    let num = |k: &str| m.get(k).and_then(|v| v.as_f64());
    let mut limit_exceedances: Vec<String> = m
        .get("limit_exceedances")
        .and_then(|v| v.as_array())
        .map(|a| {
            a.iter()
                .filter_map(|e| e.get("component").and_then(|c| c.as_str()))
                .map(str::to_owned)
                .collect()
        })
        .unwrap_or_default();
    limit_exceedances.dedup();
    Ok(Reflight {
        completed: matches!(report.outcome, Outcome::Completed { .. }),
        outcome: report.outcome,
        final_soc: num("final_soc"),
        flight_time_s: num("flight_time_s"),
        energy_used_kwh: num("energy_used_kwh"),
        distance_m: num("distance_m"),
        min_agl_m: num("min_agl_m"),
        limit_exceedances,
    })
}
