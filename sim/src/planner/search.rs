//! The lattice and its search.
//!
//! States are (node, altitude level): nodes on a square grid of the local frame whose origin is
//! the departure (so the departure is a node), plus the destination as one extra node; levels
//! are the start altitude, the destination's pattern altitude and every 500 ft (by default) in
//! between up to the ceiling. From a node the aircraft may fly to 24 neighbours (8 adjacent, 8
//! knight's moves, 8 two cells away) and change level on the way (one up, or up to three down)
//! where the cost model says it can: a climb must be complete within [`CLIMB_FIT`] of the
//! segment at the level's climb rate, a power-off descent within the segment. The terrain test is
//! conservative: the altitude profile is bounded below by the slowest climb (or the steepest
//! descent) allowed, piece by piece, against the terrain's need ([`super::terrain_need`]).
//!
//! The search is A* ([`pathfinding::directed::astar`]) on integer costs (0.1 J, or 1 ms plus an
//! energy weight for the time objective) with an admissible heuristic (none for energy: a
//! descending glide can cost nothing; distance over the fastest ground speed for time). It is
//! deterministic: no randomness, ties broken by the crate's insertion order.

use std::cell::Cell;

use nalgebra::Vector3;

use super::airspace::NoGoZone;
use super::performance::{PerformanceTable, SpeedPerf};
use super::terrain_need::{PlanTerrain, SegmentNeed};
use crate::wind::{SteadyWind, wind_triangle};

/// A climb must be complete within this share of its segment.
pub const CLIMB_FIT: f64 = 0.85;
/// The terrain test assumes climbs this much slower (and descents this much steeper) than the
/// cost model.
pub const PROFILE_MARGIN: f64 = 0.85;

/// The 24 neighbour offsets (columns east, rows north).
pub const DIRS: [(i32, i32); 24] = [
    (1, 0),
    (2, 1),
    (1, 1),
    (1, 2),
    (0, 1),
    (-1, 2),
    (-1, 1),
    (-2, 1),
    (-1, 0),
    (-2, -1),
    (-1, -1),
    (-1, -2),
    (0, -1),
    (1, -2),
    (1, -1),
    (2, -1),
    (2, 0),
    (2, 2),
    (0, 2),
    (-2, 2),
    (-2, 0),
    (-2, -2),
    (0, -2),
    (2, -2),
];

/// What the search minimises.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CostWeights {
    /// Per joule of battery energy.
    pub per_j: f64,
    /// Per second of flight.
    pub per_s: f64,
}

/// A geometric segment between two points, with the terrain's need along it.
#[derive(Debug, Clone, PartialEq)]
pub struct SegmentGeom {
    pub length_m: f64,
    /// True course, rad from north.
    pub course_rad: f64,
    pub need: SegmentNeed,
    /// Bit k set: the segment touches no-go zone k (its vertical band is checked per level).
    pub zones: u64,
}

/// How one segment is flown between two levels, and what it costs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SegmentFlight {
    pub energy_j: f64,
    pub time_s: f64,
    /// Ground distance of the climb or descent part, m.
    pub transition_m: f64,
    /// Level speed after the transition (index into the level's `cruise`).
    pub cruise: Option<SpeedPerf>,
    /// Descent speed where the segment descends.
    pub descent: Option<SpeedPerf>,
    /// Lowest clearance of the lower-bound profile over the terrain + margin, m.
    pub clearance_margin_m: f64,
}

/// The cost model over the levels: performance, wind and no-go zones.
pub struct CostModel<'a> {
    pub levels_m: Vec<f64>,
    pub perf: &'a PerformanceTable,
    /// Wind (NED, m/s) at each level.
    pub wind_ned: Vec<Vector3<f64>>,
    pub zones: &'a [NoGoZone],
    pub weights: CostWeights,
    pub evaluations: Cell<u64>,
}

impl<'a> CostModel<'a> {
    pub fn new(
        levels_m: Vec<f64>,
        perf: &'a PerformanceTable,
        wind: &SteadyWind,
        ground_ref_msl_m: f64,
        zones: &'a [NoGoZone],
        weights: CostWeights,
    ) -> Self {
        let wind_ned = levels_m
            .iter()
            .map(|h| wind.ned_mps((h - ground_ref_msl_m).max(0.0)))
            .collect();
        Self {
            levels_m,
            perf,
            wind_ned,
            zones,
            weights,
            evaluations: Cell::new(0),
        }
    }

    fn gs(&self, level: usize, course: f64, tas: f64) -> Option<f64> {
        let (_, gs, _) = wind_triangle(course, tas, &self.wind_ned[level])?;
        (gs > 1.0).then_some(gs)
    }

    /// The cheapest level speed at a level for a course: (speed, J/m, s/m).
    pub fn best_cruise(&self, level: usize, course: f64) -> Option<(SpeedPerf, f64, f64)> {
        let w = self.weights;
        self.perf.levels[level]
            .cruise
            .iter()
            .filter_map(|s| {
                let gs = self.gs(level, course, s.tas_mps)?;
                Some((*s, s.battery_power_w / gs, 1.0 / gs))
            })
            .min_by(|a, b| {
                (w.per_j * a.1 + w.per_s * a.2).total_cmp(&(w.per_j * b.1 + w.per_s * b.2))
            })
    }

    /// Fly `g` from level `la` to level `lb`, or `None` where it cannot be flown.
    pub fn fly(&self, g: &SegmentGeom, la: usize, lb: usize) -> Option<SegmentFlight> {
        self.evaluations.set(self.evaluations.get() + 1);
        let (ha, hb) = (self.levels_m[la], self.levels_m[lb]);
        let d = g.length_m;
        if g.zones != 0 {
            let (lo, hi) = (ha.min(hb), ha.max(hb));
            for (k, z) in self.zones.iter().enumerate() {
                if g.zones & (1u64 << k) != 0 && z.overlaps_band(lo, hi) {
                    return None;
                }
            }
        }
        let w = self.weights;
        let cruise_b = self.best_cruise(lb, g.course_rad);
        let rest_cost = |m: f64| {
            cruise_b.map_or(f64::INFINITY, |(_, j, s)| {
                (w.per_j * j + w.per_s * s) * m.max(0.0)
            })
        };
        let (mut energy, mut time, mut trans_m, mut descent) = (0.0, 0.0, 0.0, None);
        // lower bound of the altitude at a fraction of the segment
        let profile: Box<dyn Fn(f64) -> f64> = if hb > ha {
            // climb at the rate of the level it starts from (the higher level climbs slower:
            // use the slower of the two)
            let (ca, cb) = (
                self.perf.levels[la].climb?,
                self.perf.levels[lb].climb.or(self.perf.levels[la].climb)?,
            );
            let roc = ca.roc_mps.min(cb.roc_mps);
            let gs = self.gs(la, g.course_rad, ca.tas_mps)?;
            let t = (hb - ha) / roc;
            trans_m = gs * t;
            if trans_m > CLIMB_FIT * d {
                return None;
            }
            energy += ca.battery_power_w * t;
            time += t;
            let slow = (trans_m / PROFILE_MARGIN / d).min(1.0);
            Box::new(move |f: f64| (ha + (hb - ha) * (f / slow)).min(hb))
        } else if hb < ha {
            // power-off descent at the speed the objective prefers among those that fit
            let best = self.perf.levels[la]
                .descent
                .iter()
                .filter_map(|s| {
                    let gs = self.gs(la, g.course_rad, s.tas_mps)?;
                    let t = (ha - hb) / s.sink_mps;
                    let dd = gs * t;
                    (dd <= d).then_some((*s, t, dd))
                })
                .min_by(|a, b| {
                    // the rest of the segment is flown level: compare the whole segment
                    let c = |x: &(SpeedPerf, f64, f64)| {
                        (w.per_j * x.0.battery_power_w + w.per_s) * x.1 + rest_cost(d - x.2)
                    };
                    c(a).total_cmp(&c(b))
                })?;
            energy += best.0.battery_power_w * best.1;
            time += best.1;
            trans_m = best.2;
            descent = Some(best.0);
            let steep = (trans_m * PROFILE_MARGIN / d).max(1e-9);
            Box::new(move |f: f64| (ha - (ha - hb) * (f / steep)).max(hb))
        } else {
            Box::new(move |_| ha)
        };
        // terrain: the profile's lower bound in each piece against the need there
        let mut margin = f64::INFINITY;
        let pieces = g.need.need_m.len();
        for (k, need) in g.need.need_m.iter().enumerate() {
            let need = *need as f64;
            if need == f64::NEG_INFINITY {
                continue;
            }
            let (f0, f1) = (k as f64 / pieces as f64, (k + 1) as f64 / pieces as f64);
            let low = profile(f0).min(profile(f1));
            margin = margin.min(low - need);
            if low < need {
                return None;
            }
        }
        let rest = d - trans_m;
        let cruise = if rest > 0.0 {
            let (s, j_per_m, s_per_m) = cruise_b?;
            energy += j_per_m * rest;
            time += s_per_m * rest;
            Some(s)
        } else {
            None
        };
        Some(SegmentFlight {
            energy_j: energy,
            time_s: time,
            transition_m: trans_m,
            cruise,
            descent,
            clearance_margin_m: margin,
        })
    }

    /// The objective's cost of a flight, in search units (0.1).
    pub fn cost(&self, f: &SegmentFlight) -> u64 {
        let c = self.weights.per_j * f.energy_j + self.weights.per_s * f.time_s;
        (10.0 * c.max(0.0)).round() as u64
    }
}

/// The lattice: grid, levels and the segments between neighbours.
pub struct Lattice {
    pub nx: usize,
    pub ny: usize,
    pub e0_m: f64,
    pub n0_m: f64,
    pub cell_m: f64,
    /// Per node and direction ([`DIRS`]): the segment, or `None` off the grid.
    pub edges: Vec<Option<SegmentGeom>>,
    /// Segments from nodes near the destination into it: (node, segment).
    pub into_goal: Vec<(usize, SegmentGeom)>,
    pub start_node: usize,
    /// (east, north) of the destination, m.
    pub goal_m: (f64, f64),
    /// Terrain samples read, and of them without data and from coarse grids.
    pub samples: u64,
    pub nodata: u64,
    pub coarse: u64,
}

impl Lattice {
    pub fn goal_node(&self) -> usize {
        self.nx * self.ny
    }

    pub fn node_m(&self, node: usize) -> (f64, f64) {
        if node == self.goal_node() {
            return self.goal_m;
        }
        let (c, r) = (node % self.nx, node / self.nx);
        (
            self.e0_m + c as f64 * self.cell_m,
            self.n0_m + r as f64 * self.cell_m,
        )
    }

    /// Build the grid over `east_range_m` × `north_range_m` with the departure at a node.
    #[allow(clippy::too_many_arguments)]
    pub fn build(
        terrain: &PlanTerrain<'_>,
        zones: &[NoGoZone],
        start_m: (f64, f64),
        goal_m: (f64, f64),
        east_range_m: (f64, f64),
        north_range_m: (f64, f64),
        cell_m: f64,
    ) -> Self {
        use rayon::prelude::*;
        // grid aligned on the start
        let c0 = ((start_m.0 - east_range_m.0) / cell_m).ceil();
        let r0 = ((start_m.1 - north_range_m.0) / cell_m).ceil();
        let e0 = start_m.0 - c0 * cell_m;
        let n0 = start_m.1 - r0 * cell_m;
        let nx = ((east_range_m.1 - e0) / cell_m).floor() as usize + 1;
        let ny = ((north_range_m.1 - n0) / cell_m).floor() as usize + 1;
        let start_node = r0 as usize * nx + c0 as usize;
        let pos = |c: i64, r: i64| (e0 + c as f64 * cell_m, n0 + r as f64 * cell_m);
        let zone_bits = |a: (f64, f64), b: (f64, f64)| {
            zones
                .iter()
                .enumerate()
                .filter(|(_, z)| z.touches_segment(a, b))
                .fold(0u64, |m, (k, _)| m | (1u64 << k))
        };
        let geom = |a: (f64, f64), b: (f64, f64), need: SegmentNeed| {
            let (de, dn) = (b.0 - a.0, b.1 - a.1);
            SegmentGeom {
                length_m: de.hypot(dn),
                course_rad: de.atan2(dn),
                need,
                zones: zone_bits(a, b),
            }
        };
        // Read each undirected segment once (the first 8 + 4 of the 24 directions, i.e. those
        // pointing east or north), then fill the reverse direction.
        let forward = |d: usize| {
            let (dc, dr) = DIRS[d];
            dc > 0 || (dc == 0 && dr > 0)
        };
        let nodes = nx * ny;
        let read: Vec<Vec<Option<SegmentGeom>>> = (0..nodes)
            .into_par_iter()
            .map(|node| {
                let (c, r) = ((node % nx) as i64, (node / nx) as i64);
                DIRS.iter()
                    .enumerate()
                    .map(|(d, &(dc, dr))| {
                        let (c2, r2) = (c + dc as i64, r + dr as i64);
                        if !forward(d) || c2 < 0 || r2 < 0 || c2 >= nx as i64 || r2 >= ny as i64 {
                            return None;
                        }
                        let (a, b) = (pos(c, r), pos(c2, r2));
                        Some(geom(a, b, terrain.segment(a, b)))
                    })
                    .collect()
            })
            .collect();
        let mut edges: Vec<Option<SegmentGeom>> = read.into_iter().flatten().collect();
        let (mut samples, mut nodata, mut coarse) = (0u64, 0u64, 0u64);
        for node in 0..nodes {
            let (c, r) = ((node % nx) as i64, (node / nx) as i64);
            for (d, &(dc, dr)) in DIRS.iter().enumerate() {
                if !forward(d) {
                    continue;
                }
                let Some(g) = edges[node * DIRS.len() + d].clone() else {
                    continue;
                };
                samples += g.need.samples as u64;
                nodata += g.need.nodata as u64;
                coarse += g.need.coarse as u64;
                let (c2, r2) = (c + dc as i64, r + dr as i64);
                let back = DIRS
                    .iter()
                    .position(|&o| o == (-dc, -dr))
                    .expect("every direction has its opposite");
                let node2 = r2 as usize * nx + c2 as usize;
                edges[node2 * DIRS.len() + back] = Some(SegmentGeom {
                    length_m: g.length_m,
                    course_rad: crate::frames::wrap_pi(g.course_rad + std::f64::consts::PI),
                    need: g.need.reversed(),
                    zones: g.zones,
                });
            }
        }
        // into the destination: every node within 1.6 cells
        let reach = 1.6 * cell_m;
        let into_goal: Vec<(usize, SegmentGeom)> = (0..nodes)
            .filter_map(|node| {
                let a = pos((node % nx) as i64, (node / nx) as i64);
                let dist = (a.0 - goal_m.0).hypot(a.1 - goal_m.1);
                (dist <= reach && dist > 1.0)
                    .then(|| (node, geom(a, goal_m, terrain.segment(a, goal_m))))
            })
            .collect();
        Self {
            nx,
            ny,
            e0_m: e0,
            n0_m: n0,
            cell_m,
            edges,
            into_goal,
            start_node,
            goal_m,
            samples,
            nodata,
            coarse,
        }
    }
}

/// A state of the search: node × level.
pub type State = (u32, u16);

/// Search statistics.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct SearchStats {
    pub expanded: u64,
    pub evaluations: u64,
    pub seconds: f64,
}

/// Search the lattice from (start node, `start_level`) to (goal, `goal_level`). `penalty` adds
/// a relative cost to segments leaving a penalised node (used to find alternatives).
pub fn search(
    lattice: &Lattice,
    model: &CostModel<'_>,
    start_level: usize,
    goal_level: usize,
    penalty: &[f32],
    max_gs_mps: f64,
) -> (Option<(Vec<State>, u64)>, SearchStats) {
    let t0 = std::time::Instant::now();
    let ev0 = model.evaluations.get();
    let expanded = Cell::new(0u64);
    let goal = lattice.goal_node();
    let nl = model.levels_m.len();
    // goal connectors by node
    let mut into_goal: Vec<Option<SegmentGeom>> = vec![None; lattice.nx * lattice.ny];
    for (n, g) in &lattice.into_goal {
        into_goal[*n] = Some(g.clone());
    }
    let successors = |&(node, level): &State| -> Vec<(State, u64)> {
        expanded.set(expanded.get() + 1);
        let node = node as usize;
        let la = level as usize;
        let mut out = Vec::new();
        if node == goal {
            return out;
        }
        let pen = 1.0 + penalty.get(node).copied().unwrap_or(0.0) as f64;
        let mut push = |to: usize, g: &SegmentGeom| {
            for lb in la.saturating_sub(3)..=(la + 1).min(nl - 1) {
                if to == goal && lb != goal_level {
                    continue;
                }
                if let Some(f) = model.fly(g, la, lb) {
                    let c = (model.cost(&f) as f64 * pen).round() as u64;
                    out.push(((to as u32, lb as u16), c));
                }
            }
        };
        let base = node * DIRS.len();
        let (c, r) = ((node % lattice.nx) as i64, (node / lattice.nx) as i64);
        for (d, &(dc, dr)) in DIRS.iter().enumerate() {
            if let Some(g) = &lattice.edges[base + d] {
                let to = (r + dr as i64) as usize * lattice.nx + (c + dc as i64) as usize;
                push(to, g);
            }
        }
        if let Some(g) = &into_goal[node] {
            push(goal, g);
        }
        out
    };
    let w = model.weights;
    let heuristic = |&(node, _): &State| -> u64 {
        if w.per_s <= 0.0 {
            return 0;
        }
        let p = lattice.node_m(node as usize);
        let d = (p.0 - lattice.goal_m.0).hypot(p.1 - lattice.goal_m.1);
        (10.0 * w.per_s * d / max_gs_mps).floor() as u64
    };
    let start: State = (lattice.start_node as u32, start_level as u16);
    let found = pathfinding::directed::astar::astar(&start, successors, heuristic, |s| {
        s.0 as usize == goal && s.1 as usize == goal_level
    });
    let stats = SearchStats {
        expanded: expanded.get(),
        evaluations: model.evaluations.get() - ev0,
        seconds: t0.elapsed().as_secs_f64(),
    };
    (found, stats)
}
