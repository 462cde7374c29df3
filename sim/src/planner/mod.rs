//! Energy-aware route planning for the fixed-wing electric aircraft (`voltwake plan-route`) and
//! reachability (`voltwake reach`).
//!
//! The planner searches a lattice of positions × altitude levels over the terrain and the scene's
//! no-go areas ([`search`]), with segment costs from the calibrated model's steady performance
//! cached per level ([`performance`]): battery energy and time of each climb, power-off descent and
//! level segment in the scene's wind. The lattice route is then pulled straight where the terrain,
//! the zones and the climb performance allow, turned into trim segments (an ordinary scene,
//! [`scene_out`]) and re-flown with the full coupled simulation, whose numbers are the ones
//! reported; the estimate's error against it is reported beside them.
//!
//! Hard constraints: the clearance over the terrain (DEM resolution, fine-then-coarse mosaic, a
//! margin over coarse grids, a corridor either side of the track; [`terrain_need`]), the ceiling,
//! the no-go areas with their vertical bands, the climb performance at the local temperature
//! (ISA deviation of the scene), the landing reserve, and with `respect_limits` the components'
//! temperature limits in the re-flown run.
//!
//! | module | holds |
//! |---|---|
//! | `environment` | the aircraft, air, terrain, zones and battery a scene gives |
//! | `battery_estimate` | landing charge from a power profile through the scene's pack |
//! | `performance` | steady climb / level / power-off descent / best glide per level |
//! | `terrain_need` | the lowest allowed altitude along a segment (terrain, clearance, terminal areas) |
//! | `airspace` | no-go polygons and segment tests |
//! | `search` | the lattice, the segment cost model and the A* search |
//! | `scene_out` | planned route → scene file, re-fly with the full simulation |
//! | `reach` | glide and powered reach from a state, footprints, along a run |

pub mod airspace;
pub mod battery_estimate;
pub mod environment;
pub mod performance;
pub mod reach;
pub mod scene_out;
pub mod search;
pub mod terrain_need;

use std::time::Instant;

use crate::units::{ft_to_m, m_to_ft};
use airspace::NoGoZone;
pub use battery_estimate::BatteryEstimate;
pub use environment::{SceneEnvironment, scene_airport};
use performance::{ClimbSchedule, PerformanceTable, SpeedPerf};
use search::{CostModel, CostWeights, Lattice, SearchStats, SegmentFlight, SegmentGeom, State};
use terrain_need::{PlanTerrain, TerminalAreas};

/// What the planner optimises.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Objective {
    /// The most charge left on arrival (the least battery energy, the reserve kept).
    MaxLandingSoc,
    MinTime,
    MinEnergy,
}

impl Objective {
    pub fn name(&self) -> &'static str {
        match self {
            Objective::MaxLandingSoc => "max_landing_soc",
            Objective::MinTime => "min_time",
            Objective::MinEnergy => "min_energy",
        }
    }
}

impl std::str::FromStr for Objective {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "max_landing_soc" => Ok(Objective::MaxLandingSoc),
            "min_time" => Ok(Objective::MinTime),
            "min_energy" => Ok(Objective::MinEnergy),
            _ => Err(format!(
                "`{s}`: the objective is one of max_landing_soc, min_time, min_energy"
            )),
        }
    }
}

/// Planner settings (the CLI's flags).
#[derive(Debug, Clone, PartialEq)]
pub struct PlanOptions {
    pub objective: Objective,
    /// Clearance over the terrain en route, m.
    pub min_clearance_m: f64,
    /// Ceiling, m MSL.
    pub max_alt_msl_m: f64,
    /// Landing reserve, SOC (0.30: the Velis procedure).
    pub reserve_soc: f64,
    /// Also reject routes whose re-flown run exceeds a component temperature limit.
    pub respect_limits: bool,
    /// Lattice spacing, m.
    pub cell_m: f64,
    /// Altitude level spacing, m.
    pub level_step_m: f64,
    /// Routes to return (the best, then alternatives away from it).
    pub routes: usize,
    /// Half-width of the corridor checked either side of the track, m.
    pub corridor_half_width_m: f64,
    /// Added to heights read from coarse grids (> 250 m cells), m.
    pub coarse_margin_m: f64,
    /// No clearance required within this distance of the departure and destination, m.
    pub terminal_free_radius_m: f64,
    /// The full clearance applies from this distance of them, m.
    pub terminal_ramp_radius_m: f64,
    /// Arrival height above the destination field, m.
    pub pattern_agl_m: f64,
    /// The climb schedule (default: the aircraft's reference climb, else 75 KIAS at 48 kW).
    pub climb: ClimbSchedule,
}

impl Default for PlanOptions {
    fn default() -> Self {
        Self {
            objective: Objective::MaxLandingSoc,
            min_clearance_m: ft_to_m(1000.0),
            max_alt_msl_m: ft_to_m(12_000.0),
            reserve_soc: 0.30,
            respect_limits: false,
            cell_m: 2000.0,
            level_step_m: ft_to_m(500.0),
            routes: 3,
            corridor_half_width_m: 300.0,
            coarse_margin_m: 260.0,
            terminal_free_radius_m: 1500.0,
            terminal_ramp_radius_m: 6000.0,
            pattern_agl_m: ft_to_m(1000.0),
            climb: ClimbSchedule {
                cas_mps: crate::units::kt_to_mps(75.0),
                battery_power_w: 48_000.0,
            },
        }
    }
}

/// Departure or destination.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Endpoint {
    pub ident: String,
    pub lat_deg: f64,
    pub lon_deg: f64,
    pub elevation_msl_m: f64,
}

/// Everything the planner reads: the trip, and the aircraft, air, terrain and zones.
pub struct PlanInputs {
    pub env: SceneEnvironment,
    pub from: Endpoint,
    pub to: Endpoint,
}

/// One leg of a planned route (a straight segment between two points of the route).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct PlannedLeg {
    /// (east, north) of the leg's end in the scene's local frame, m.
    pub to_m: (f64, f64),
    pub to_lat_deg: f64,
    pub to_lon_deg: f64,
    pub from_alt_msl_m: f64,
    pub to_alt_msl_m: f64,
    pub distance_m: f64,
    pub course_deg: f64,
    /// Level speed after any climb or descent, KCAS.
    pub cruise_kcas: Option<f64>,
    /// Power-off descent speed, KCAS (descending legs).
    pub descent_kcas: Option<f64>,
    pub energy_j: f64,
    pub time_s: f64,
    /// Lowest margin of the planned profile over terrain + required clearance, m.
    pub clearance_margin_m: f64,
    pub max_terrain_m: f64,
}

/// The planner's own estimate of a route.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct RouteEstimate {
    pub energy_kwh: f64,
    pub flight_time_s: f64,
    pub distance_m: f64,
    pub landing_soc: f64,
    pub max_alt_msl_m: f64,
    pub min_clearance_margin_m: f64,
}

/// A planned route.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct PlannedRoute {
    /// 1-based, in the order found (the best first).
    pub index: usize,
    pub legs: Vec<PlannedLeg>,
    pub estimate: RouteEstimate,
    /// States of the lattice path before it was pulled straight.
    pub lattice_states: usize,
    /// The energy weight the time objective needed to keep the reserve (s per MJ), if any.
    pub energy_weight_s_per_mj: Option<f64>,
}

/// Statistics of a planning run.
#[derive(Debug, Clone, Default, PartialEq, serde::Serialize)]
pub struct PlanStats {
    pub lattice_nodes: usize,
    pub levels: usize,
    pub states: usize,
    pub expanded: u64,
    pub evaluations: u64,
    pub searches: usize,
    pub trims: usize,
    pub terrain_samples: u64,
    pub terrain_nodata_fraction: f64,
    pub terrain_coarse_fraction: f64,
    pub table_s: f64,
    pub terrain_s: f64,
    pub search_s: f64,
    pub total_s: f64,
    /// Segment-cost evaluations per second of search.
    pub evaluations_per_s: f64,
}

#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PlanError {
    #[error("{0}")]
    Input(String),
    /// No route exists under the constraints; the message names the one that closes it.
    #[error("no route from {from} to {to}: {reason}")]
    Infeasible {
        from: String,
        to: String,
        constraint: Constraint,
        reason: String,
    },
}

/// The constraint that makes a request infeasible.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Constraint {
    TerrainClearance,
    ClimbPerformance,
    NoGoAreas,
    LandingReserve,
}

/// The result of planning.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct PlanResult {
    pub from: Endpoint,
    pub to: Endpoint,
    pub objective: Objective,
    pub routes: Vec<PlannedRoute>,
    pub stats: PlanStats,
    pub levels_m: Vec<f64>,
    pub climb: ClimbSchedule,
}

/// A straight segment may replace lattice segments costing up to this factor less (one
/// continuous descent instead of a staircase of 500-ft steps costs a fraction of a percent).
const PULL_TOLERANCE: f64 = 1.005;

/// Distance from the straight line to look for alternatives, as a share of the trip.
const ALTERNATIVE_RADIUS_SHARE: f64 = 0.12;

struct Prepared<'a> {
    lattice: Lattice,
    perf: PerformanceTable,
    levels_m: Vec<f64>,
    start_level: usize,
    goal_level: usize,
    terrain: PlanTerrain<'a>,
    max_gs_mps: f64,
    table_s: f64,
    terrain_s: f64,
}

impl PlanInputs {
    /// The departure in the local frame (east, north), m.
    pub fn start_m(&self) -> (f64, f64) {
        self.env
            .frame
            .en_from_latlon(self.from.lat_deg, self.from.lon_deg)
    }

    fn start_alt_m(&self) -> f64 {
        // the route's default start: just after lift-off
        self.from.elevation_msl_m + ft_to_m(50.0)
    }

    fn levels(&self, opts: &PlanOptions) -> Result<(Vec<f64>, usize, usize), PlanError> {
        let start = self.start_alt_m();
        let pattern = self.to.elevation_msl_m + opts.pattern_agl_m;
        if opts.max_alt_msl_m < pattern.max(start) {
            return Err(PlanError::Input(format!(
                "the ceiling ({:.0} ft) is below the departure or the destination's pattern \
                 altitude ({:.0} ft)",
                m_to_ft(opts.max_alt_msl_m),
                m_to_ft(pattern)
            )));
        }
        let mut levels = vec![start, pattern];
        let low = start.min(pattern) + ft_to_m(100.0);
        let mut k = (low / opts.level_step_m).ceil();
        while k * opts.level_step_m <= opts.max_alt_msl_m + 1e-6 {
            let h = k * opts.level_step_m;
            if levels.iter().all(|l| (l - h).abs() > ft_to_m(100.0)) {
                levels.push(h);
            }
            k += 1.0;
        }
        levels.sort_by(f64::total_cmp);
        let find = |h: f64| levels.iter().position(|l| *l == h).expect("level added");
        Ok((levels.clone(), find(start), find(pattern)))
    }

    fn prepare(&self, opts: &PlanOptions) -> Result<Prepared<'_>, PlanError> {
        if !(opts.cell_m >= 200.0 && opts.cell_m <= 20_000.0) {
            return Err(PlanError::Input(format!(
                "cell {:.0} m is outside 200…20,000 m",
                opts.cell_m
            )));
        }
        if self.env.zones.len() > 64 {
            return Err(PlanError::Input(format!(
                "{} no-go areas: at most 64 are supported",
                self.env.zones.len()
            )));
        }
        let (levels_m, start_level, goal_level) = self.levels(opts)?;
        let t0 = Instant::now();
        let perf =
            PerformanceTable::build(&self.env.model, &self.env.atmosphere, opts.climb, &levels_m);
        let table_s = t0.elapsed().as_secs_f64();
        let a = self.start_m();
        let b = self
            .env
            .frame
            .en_from_latlon(self.to.lat_deg, self.to.lon_deg);
        let dist = (b.0 - a.0).hypot(b.1 - a.1);
        let margin = (0.3 * dist).max(20_000.0);
        let terrain = PlanTerrain {
            heights: self.env.heights.as_deref(),
            frame: self.env.frame,
            min_clearance_m: opts.min_clearance_m,
            coarse_margin_m: opts.coarse_margin_m,
            corridor_half_width_m: opts.corridor_half_width_m,
            terminals: TerminalAreas {
                centres_m: [a, b],
                free_radius_m: opts.terminal_free_radius_m,
                ramp_radius_m: opts
                    .terminal_ramp_radius_m
                    .max(opts.terminal_free_radius_m + 1.0),
            },
        };
        let t1 = Instant::now();
        let lattice = Lattice::build(
            &terrain,
            &self.env.zones,
            a,
            b,
            (a.0.min(b.0) - margin, a.0.max(b.0) + margin),
            (a.1.min(b.1) - margin, a.1.max(b.1) + margin),
            opts.cell_m,
        );
        let terrain_s = t1.elapsed().as_secs_f64();
        let max_tas = perf
            .levels
            .iter()
            .flat_map(|l| l.cruise.iter().chain(l.descent.iter()))
            .map(|s| s.tas_mps)
            .fold(1.0, f64::max);
        let max_wind = levels_m
            .iter()
            .map(|h| {
                self.env
                    .wind
                    .speed_at_mps((h - self.from.elevation_msl_m).max(0.0))
            })
            .fold(0.0, f64::max);
        Ok(Prepared {
            lattice,
            perf,
            levels_m,
            start_level,
            goal_level,
            terrain,
            max_gs_mps: max_tas + max_wind,
            table_s,
            terrain_s,
        })
    }

    fn cost_model<'a>(&'a self, p: &'a Prepared<'a>, weights: CostWeights) -> CostModel<'a> {
        let ground = 0.5 * (self.from.elevation_msl_m + self.to.elevation_msl_m);
        CostModel::new(
            p.levels_m.clone(),
            &p.perf,
            &self.env.wind,
            ground,
            &self.env.zones,
            weights,
        )
    }
}

/// A route as points with levels, before and after pulling it straight.
fn path_points(lattice: &Lattice, path: &[State]) -> Vec<((f64, f64), usize)> {
    path.iter()
        .map(|&(n, l)| (lattice.node_m(n as usize), l as usize))
        .collect()
}

fn geom(
    terrain: &PlanTerrain<'_>,
    zones: &[NoGoZone],
    a: (f64, f64),
    b: (f64, f64),
) -> SegmentGeom {
    let (de, dn) = (b.0 - a.0, b.1 - a.1);
    SegmentGeom {
        length_m: de.hypot(dn),
        course_rad: de.atan2(dn),
        need: terrain.segment(a, b),
        zones: zones
            .iter()
            .enumerate()
            .filter(|(_, z)| z.touches_segment(a, b))
            .fold(0u64, |m, (k, _)| m | (1u64 << k)),
    }
}

/// Pull the lattice route straight: from each kept point, the farthest later point reachable
/// by one straight segment that the cost model can fly (terrain, zones, climb), whose levels
/// change one way only and whose cost is within [`PULL_TOLERANCE`] of the lattice's between
/// them.
fn pull_straight(
    points: &[((f64, f64), usize)],
    model: &CostModel<'_>,
    terrain: &PlanTerrain<'_>,
    zones: &[NoGoZone],
) -> Vec<(usize, SegmentGeom, SegmentFlight)> {
    let fly = |i: usize, j: usize| {
        let g = geom(terrain, zones, points[i].0, points[j].0);
        model.fly(&g, points[i].1, points[j].1).map(|f| (g, f))
    };
    let mut out = Vec::new();
    let mut i = 0;
    while i + 1 < points.len() {
        let (g1, f1) = fly(i, i + 1).expect("a lattice segment flies");
        let mut best = (i + 1, g1, f1);
        let mut lattice_cost = model.cost(&f1);
        let mut dir = (points[i + 1].1 as i64 - points[i].1 as i64).signum();
        for j in i + 2..points.len() {
            let step = (points[j].1 as i64 - points[j - 1].1 as i64).signum();
            if step != 0 {
                if dir != 0 && step != dir {
                    break;
                }
                dir = step;
            }
            let Some((_, fj)) = fly(j - 1, j) else { break };
            lattice_cost += model.cost(&fj);
            match fly(i, j) {
                Some((g, f)) if model.cost(&f) as f64 <= PULL_TOLERANCE * lattice_cost as f64 => {
                    best = (j, g, f)
                }
                _ => break,
            }
        }
        i = best.0;
        out.push(best);
    }
    out
}

/// Plan routes.
pub fn plan(inputs: &PlanInputs, opts: &PlanOptions) -> Result<PlanResult, PlanError> {
    let t_all = Instant::now();
    let prepared = inputs.prepare(opts)?;
    let lat = &prepared.lattice;
    let mut stats = PlanStats {
        lattice_nodes: lat.nx * lat.ny + 1,
        levels: prepared.levels_m.len(),
        states: (lat.nx * lat.ny + 1) * prepared.levels_m.len(),
        trims: prepared.perf.trims,
        terrain_samples: lat.samples,
        terrain_nodata_fraction: lat.nodata as f64 / lat.samples.max(1) as f64,
        terrain_coarse_fraction: lat.coarse as f64 / lat.samples.max(1) as f64,
        table_s: prepared.table_s,
        terrain_s: prepared.terrain_s,
        ..Default::default()
    };
    let from = inputs.from.ident.clone();
    let to = inputs.to.ident.clone();
    let infeasible = |(constraint, reason): (Constraint, String)| PlanError::Infeasible {
        from: from.clone(),
        to: to.clone(),
        constraint,
        reason,
    };
    let trip_m = {
        let a = inputs.start_m();
        let b = lat.goal_m;
        (b.0 - a.0).hypot(b.1 - a.1)
    };
    // the weights to try: energy objectives one; time with increasing energy weight until the
    // reserve is kept
    let weight_list: Vec<CostWeights> = match opts.objective {
        Objective::MaxLandingSoc | Objective::MinEnergy => vec![CostWeights {
            per_j: 1.0,
            per_s: 1.0,
        }],
        Objective::MinTime => [0.0, 2.0, 5.0, 10.0, 20.0, 50.0, 200.0]
            .iter()
            .map(|s_per_mj| CostWeights {
                per_j: s_per_mj * 1e-6,
                per_s: 1.0,
            })
            .collect(),
    };
    let mut penalty = vec![0f32; lat.nx * lat.ny + 1];
    let mut routes: Vec<PlannedRoute> = Vec::new();
    let mut searched_s = 0.0;
    let mut reserve_failure: Option<RouteEstimate> = None;
    'routes: for k in 0..opts.routes.max(1) {
        for (wi, w) in weight_list.iter().enumerate() {
            let model = inputs.cost_model(&prepared, *w);
            let (found, s) = search::search(
                lat,
                &model,
                prepared.start_level,
                prepared.goal_level,
                &penalty,
                prepared.max_gs_mps,
            );
            accumulate(&mut stats, &s);
            searched_s += s.seconds;
            let Some((path, _)) = found else {
                if k == 0 {
                    return Err(infeasible(diagnose(inputs, opts, &prepared)));
                }
                break 'routes;
            };
            let mut points = path_points(lat, &path);
            let mut legs = pull_straight(&points, &model, &prepared.terrain, &inputs.env.zones);
            // pull again over the kept points until nothing merges (the first pass is greedy
            // from the departure and keeps the lattice's bends)
            for _ in 0..4 {
                let kept: Vec<_> = std::iter::once(points[0])
                    .chain(legs.iter().map(|(j, _, _)| points[*j]))
                    .collect();
                let again = pull_straight(&kept, &model, &prepared.terrain, &inputs.env.zones);
                let done = again.len() == legs.len();
                points = kept;
                legs = again;
                if done {
                    break;
                }
            }
            let route = summarise(inputs, &prepared, &points, &legs, k + 1);
            if route.estimate.landing_soc < opts.reserve_soc {
                reserve_failure.get_or_insert(route.estimate);
                if wi + 1 < weight_list.len() {
                    continue;
                }
                if k == 0 {
                    let e = reserve_failure.expect("set above");
                    return Err(infeasible((
                        Constraint::LandingReserve,
                        format!(
                            "the {:.0} % landing reserve: the best route found lands at {:.1} % \
                             SOC ({:.2} kWh, {:.0} min; estimate)",
                            100.0 * opts.reserve_soc,
                            100.0 * e.landing_soc,
                            e.energy_kwh,
                            e.flight_time_s / 60.0
                        ),
                    )));
                }
                break 'routes;
            }
            let mut route = route;
            if opts.objective == Objective::MinTime && w.per_j > 0.0 {
                route.energy_weight_s_per_mj = Some(w.per_j * 1e6);
            }
            // alternatives: penalise the nodes near this route
            let radius = (ALTERNATIVE_RADIUS_SHARE * trip_m).max(3.0 * opts.cell_m);
            let duplicate = routes
                .iter()
                .any(|r| mean_separation_m(r, &route) < 0.5 * radius);
            for (n, pen) in penalty.iter_mut().enumerate().take(lat.nx * lat.ny) {
                if route_distance_m(&route, inputs, lat.node_m(n)) < radius {
                    *pen += 0.15;
                }
            }
            if !duplicate {
                routes.push(route);
            }
            continue 'routes;
        }
    }
    for (i, r) in routes.iter_mut().enumerate() {
        r.index = i + 1;
    }
    stats.search_s = searched_s;
    stats.evaluations_per_s = stats.evaluations as f64 / searched_s.max(1e-9);
    stats.total_s = t_all.elapsed().as_secs_f64();
    Ok(PlanResult {
        from: inputs.from.clone(),
        to: inputs.to.clone(),
        objective: opts.objective,
        routes,
        stats,
        levels_m: prepared.levels_m.clone(),
        climb: opts.climb,
    })
}

fn accumulate(stats: &mut PlanStats, s: &SearchStats) {
    stats.expanded += s.expanded;
    stats.evaluations += s.evaluations;
    stats.searches += 1;
}

/// Why no route exists: the search again without the zones, then with a higher ceiling.
fn diagnose(
    inputs: &PlanInputs,
    opts: &PlanOptions,
    prepared: &Prepared<'_>,
) -> (Constraint, String) {
    let w = CostWeights {
        per_j: 1.0,
        per_s: 1.0,
    };
    if !inputs.env.zones.is_empty() {
        let none: Vec<NoGoZone> = Vec::new();
        let model = CostModel::new(
            prepared.levels_m.clone(),
            &prepared.perf,
            &inputs.env.wind,
            inputs.from.elevation_msl_m,
            &none,
            w,
        );
        let (found, _) = search::search(
            &prepared.lattice,
            &model,
            prepared.start_level,
            prepared.goal_level,
            &[],
            prepared.max_gs_mps,
        );
        if found.is_some() {
            let names: Vec<&str> = inputs.env.zones.iter().map(|z| z.name.as_str()).collect();
            return (
                Constraint::NoGoAreas,
                format!(
                    "the no-go areas ({}) close every route below the ceiling",
                    names.join(", ")
                ),
            );
        }
    }
    let top = prepared
        .perf
        .levels
        .iter()
        .rev()
        .find(|l| l.climb.is_some())
        .map(|l| l.alt_msl_m);
    match top {
        Some(h) if h + 1.0 < opts.max_alt_msl_m => (
            Constraint::ClimbPerformance,
            format!(
                "climb performance: the aircraft cannot climb above {:.0} ft (at the climb \
                 schedule, ISA{:+.0}), and no route clears the terrain by {:.0} ft below it",
                m_to_ft(h),
                inputs.env.atmosphere.isa_delta_c,
                m_to_ft(opts.min_clearance_m)
            ),
        ),
        _ => (
            Constraint::TerrainClearance,
            format!(
                "terrain clearance: no route clears the terrain (+{:.0} ft, +{:.0} m over \
                 coarse grids) below the {:.0} ft ceiling within the planning area",
                m_to_ft(opts.min_clearance_m),
                opts.coarse_margin_m,
                m_to_ft(opts.max_alt_msl_m)
            ),
        ),
    }
}

fn summarise(
    inputs: &PlanInputs,
    prepared: &Prepared<'_>,
    points: &[((f64, f64), usize)],
    legs: &[(usize, SegmentGeom, SegmentFlight)],
    index: usize,
) -> PlannedRoute {
    let mut out = Vec::new();
    let (mut energy, mut time, mut dist) = (0.0, 0.0, 0.0);
    let mut margin = f64::INFINITY;
    let lv = &prepared.levels_m;
    let mut max_alt: f64 = lv[points[0].1];
    let mut i = 0;
    for (j, g, f) in legs {
        let to_m = points[*j].0;
        let (lat, lon) = inputs.env.frame.latlon_from_en(to_m.0, to_m.1);
        energy += f.energy_j;
        time += f.time_s;
        dist += g.length_m;
        margin = margin.min(f.clearance_margin_m);
        max_alt = max_alt.max(lv[points[*j].1]);
        out.push(PlannedLeg {
            to_m,
            to_lat_deg: lat,
            to_lon_deg: lon,
            from_alt_msl_m: lv[points[i].1],
            to_alt_msl_m: lv[points[*j].1],
            distance_m: g.length_m,
            course_deg: crate::frames::wrap_360(g.course_rad.to_degrees()),
            cruise_kcas: f.cruise.as_ref().map(kcas_of),
            descent_kcas: f.descent.as_ref().map(kcas_of),
            energy_j: f.energy_j,
            time_s: f.time_s,
            clearance_margin_m: f.clearance_margin_m,
            max_terrain_m: g.need.max_terrain_m as f64,
        });
        i = *j;
    }
    let profile: Vec<(f64, f64)> = legs
        .iter()
        .map(|(_, _, f)| (f.energy_j / f.time_s.max(1e-9), f.time_s))
        .collect();
    let landing_soc = inputs.env.battery.soc_after_profile(&profile);
    PlannedRoute {
        index,
        legs: out,
        estimate: RouteEstimate {
            energy_kwh: energy / 3.6e6,
            flight_time_s: time,
            distance_m: dist,
            landing_soc,
            max_alt_msl_m: max_alt,
            min_clearance_margin_m: margin,
        },
        lattice_states: points.len(),
        energy_weight_s_per_mj: None,
    }
}

fn route_distance_m(route: &PlannedRoute, inputs: &PlanInputs, p: (f64, f64)) -> f64 {
    let mut a = inputs.start_m();
    let mut best = f64::INFINITY;
    for l in &route.legs {
        best = best.min(point_segment_m(p, a, l.to_m));
        a = l.to_m;
    }
    best
}

fn point_segment_m(p: (f64, f64), a: (f64, f64), b: (f64, f64)) -> f64 {
    let (dx, dy) = (b.0 - a.0, b.1 - a.1);
    let l2 = dx * dx + dy * dy;
    let t = if l2 > 0.0 {
        (((p.0 - a.0) * dx + (p.1 - a.1) * dy) / l2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    (p.0 - a.0 - t * dx).hypot(p.1 - a.1 - t * dy)
}

/// Mean distance of `b`'s leg ends from route `a`, m.
fn mean_separation_m(a: &PlannedRoute, b: &PlannedRoute) -> f64 {
    if b.legs.is_empty() {
        return 0.0;
    }
    let mut s = 0.0;
    for l in &b.legs {
        let mut best = f64::INFINITY;
        let mut prev: Option<(f64, f64)> = None;
        for m in &a.legs {
            best = best.min(match prev {
                Some(q) => point_segment_m(l.to_m, q, m.to_m),
                None => (l.to_m.0 - m.to_m.0).hypot(l.to_m.1 - m.to_m.1),
            });
            prev = Some(m.to_m);
        }
        s += best;
    }
    s / b.legs.len() as f64
}

/// Speed of a steady point in knots, rounded for a scene file.
pub(crate) fn kcas_of(s: &SpeedPerf) -> f64 {
    (s.kcas() * 10.0).round() / 10.0
}

impl PlanInputs {
    /// The inputs from a scene ([`SceneEnvironment::from_scene`]) between two of its airports.
    pub fn from_scene(
        loaded: &crate::scenario::LoadedScene,
        aircraft: Option<&std::path::Path>,
        from: &str,
        to: &str,
    ) -> Result<Self, PlanError> {
        Ok(Self {
            from: scene_airport(loaded, from, "--from")?,
            to: scene_airport(loaded, to, "--to")?,
            env: SceneEnvironment::from_scene(loaded, aircraft)?,
        })
    }
}

#[cfg(test)]
mod tests;
