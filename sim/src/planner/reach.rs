//! Reachability from a state of a flight: which airports the aircraft can still reach with the
//! reserve kept, power off (best glide) and with power (best-range cruise, climbing where the
//! terrain asks), and the footprints of both on the terrain.
//!
//! - Glide: at the best-glide speed of the calibrated model at the present altitude, the ground
//!   glide ratio is the still-air ratio × ground speed / true airspeed along each bearing (wind
//!   at the present height). The glide path must stay above the terrain + `glide_clearance_m`
//!   and arrive over an airport at least `glide_arrival_agl_m` above the field.
//! - Power: the energy to the reserve ([`super::BatteryEstimate`]) against the best-range cruise
//!   energy per ground metre (the cheapest level speed for the course in the wind), plus any climb
//!   the terrain along the line needs (terrain + `powered_clearance_m`), at the climb schedule.
//! - Footprints: the same along 72 bearings, marched every `step_m`.

use super::BatteryEstimate;
use super::performance::{LevelPerf, PerformanceTable};
use super::terrain_need::Heights;
use crate::frames::LocalFrame;
use crate::units::{ft_to_m, mps_to_kt};
use crate::wind::{SteadyWind, wind_triangle};

/// The state reach is computed from.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct ReachState {
    pub t_s: f64,
    pub east_m: f64,
    pub north_m: f64,
    pub alt_msl_m: f64,
    pub soc: f64,
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ReachOptions {
    pub reserve_soc: f64,
    pub glide_clearance_m: f64,
    pub glide_arrival_agl_m: f64,
    pub powered_clearance_m: f64,
    pub bearings: usize,
    pub step_m: f64,
    /// Farthest distance a footprint is marched to, m.
    pub max_range_m: f64,
}

impl Default for ReachOptions {
    fn default() -> Self {
        Self {
            reserve_soc: 0.30,
            glide_clearance_m: ft_to_m(200.0),
            glide_arrival_agl_m: ft_to_m(500.0),
            powered_clearance_m: ft_to_m(1000.0),
            bearings: 72,
            step_m: 100.0,
            max_range_m: 400_000.0,
        }
    }
}

/// An airport to reach.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Field {
    pub ident: String,
    pub east_m: f64,
    pub north_m: f64,
    pub elevation_msl_m: f64,
}

/// Whether one airport can be reached.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct AirportReach {
    pub ident: String,
    pub distance_m: f64,
    pub bearing_deg: f64,
    pub by_glide: bool,
    /// Height above the field + arrival margin on arrival by glide (negative: short), m.
    pub glide_arrival_margin_m: f64,
    /// Where the glide would meet the terrain first, m along the line (when it does).
    pub glide_blocked_at_m: Option<f64>,
    pub by_power: bool,
    /// Battery energy the powered flight needs, kWh.
    pub powered_energy_kwh: f64,
    /// SOC on arrival with power (estimate).
    pub powered_arrival_soc: f64,
}

/// Reach from one state.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct ReachResult {
    pub state: ReachState,
    pub glide_ratio: f64,
    pub best_glide_kcas: f64,
    /// Energy above the reserve, kWh.
    pub energy_to_reserve_kwh: f64,
    pub airports: Vec<AirportReach>,
    /// Footprint vertices (east, north), m, one per bearing from north.
    pub glide_footprint_m: Vec<(f64, f64)>,
    pub powered_footprint_m: Vec<(f64, f64)>,
}

impl ReachResult {
    pub fn any_by_glide(&self) -> bool {
        self.airports.iter().any(|a| a.by_glide)
    }
    pub fn any_by_power(&self) -> bool {
        self.airports.iter().any(|a| a.by_power)
    }
}

/// What reach needs: performance by level, wind, terrain and the battery.
pub struct Reach<'a> {
    pub perf: &'a PerformanceTable,
    pub wind: &'a SteadyWind,
    pub heights: Option<&'a dyn Heights>,
    pub frame: LocalFrame,
    pub battery: &'a BatteryEstimate,
    pub fields: &'a [Field],
    pub opts: ReachOptions,
}

/// The performance table reach uses: every 1,000 ft from sea level to 15,000 ft.
pub fn reach_table(env: &super::SceneEnvironment) -> PerformanceTable {
    let levels: Vec<f64> = (0..=15).map(|k| ft_to_m(1000.0 * k as f64)).collect();
    PerformanceTable::build(&env.model, &env.atmosphere, env.climb, &levels)
}

/// The airports of a scene as fields to reach, in its local frame.
pub fn scene_fields(scene: &crate::scenario::Scene, frame: &LocalFrame) -> Vec<Field> {
    scene
        .airports
        .iter()
        .map(|a| {
            let (e, n) = frame.en_from_latlon(a.lat_deg, a.lon_deg);
            Field {
                ident: a.ident.clone(),
                east_m: e,
                north_m: n,
                elevation_msl_m: ft_to_m(a.elevation_ft),
            }
        })
        .collect()
}

impl<'a> Reach<'a> {
    /// Reach in a scene's environment (its wind, terrain, frame and battery), with `perf` solved
    /// for that aircraft.
    pub fn in_environment(
        env: &'a super::SceneEnvironment,
        perf: &'a PerformanceTable,
        fields: &'a [Field],
        opts: ReachOptions,
    ) -> Self {
        Self {
            perf,
            wind: &env.wind,
            heights: env.heights.as_deref(),
            frame: env.frame,
            battery: &env.battery,
            fields,
            opts,
        }
    }

    fn level(&self, alt_msl_m: f64) -> &LevelPerf {
        self.perf
            .levels
            .iter()
            .min_by(|a, b| {
                (a.alt_msl_m - alt_msl_m)
                    .abs()
                    .total_cmp(&(b.alt_msl_m - alt_msl_m).abs())
            })
            .expect("a table with levels")
    }

    fn terrain(&self, east_m: f64, north_m: f64) -> Option<f64> {
        let h = self.heights?;
        let (lat, lon) = self.frame.latlon_from_en(east_m, north_m);
        h.height(lat, lon).map(|(v, _)| v)
    }

    fn wind_ned(&self, s: &ReachState) -> nalgebra::Vector3<f64> {
        let ground = self.terrain(s.east_m, s.north_m).unwrap_or(0.0);
        self.wind.ned_mps((s.alt_msl_m - ground).max(0.0))
    }

    /// Ground glide ratio along a course (0 where the wind leaves no progress).
    fn ground_glide_ratio(&self, s: &ReachState, course_rad: f64) -> f64 {
        let Some((g, ratio)) = self.level(s.alt_msl_m).best_glide else {
            return 0.0;
        };
        match wind_triangle(course_rad, g.tas_mps, &self.wind_ned(s)) {
            Some((_, gs, _)) if gs > 0.0 => ratio * gs / g.tas_mps,
            _ => 0.0,
        }
    }

    /// March a glide along a course: (distance where it meets terrain + clearance or ends,
    /// altitude there, blocked).
    fn glide_along(&self, s: &ReachState, course_rad: f64, until_m: f64) -> (f64, f64, bool) {
        let gr = self.ground_glide_ratio(s, course_rad);
        if gr <= 0.0 {
            return (0.0, s.alt_msl_m, true);
        }
        let (se, ce) = course_rad.sin_cos();
        let step = self.opts.step_m;
        let mut d = 0.0;
        loop {
            let next = (d + step).min(until_m);
            let h = s.alt_msl_m - next / gr;
            let floor = self
                .terrain(s.east_m + next * se, s.north_m + next * ce)
                .unwrap_or(0.0)
                + self.opts.glide_clearance_m;
            if h < floor {
                // the crossing, linearly within the step
                let h0 = s.alt_msl_m - d / gr;
                let f0 = h0 - floor;
                let f1 = h - floor;
                let x = if f0 > f1 { f0 / (f0 - f1) } else { 0.0 };
                let at = d + x * (next - d);
                return (at, s.alt_msl_m - at / gr, true);
            }
            d = next;
            if d >= until_m {
                return (d, h, false);
            }
        }
    }

    /// Powered flight along a course, marched every `step_m`: cruise at the cheapest level speed
    /// for the course at the altitude the terrain asks for so far (terrain + clearance, never
    /// below the present altitude), climbing at the climb schedule where it asks for more.
    /// Stops at `until_m` or where the energy passes `budget_j`: (distance, energy J), or `None`
    /// where the aircraft cannot fly the course (no progress against the wind, above its
    /// climb ceiling).
    fn powered_march(
        &self,
        s: &ReachState,
        course_rad: f64,
        until_m: f64,
        budget_j: f64,
    ) -> Option<(f64, f64)> {
        let (se, ce) = course_rad.sin_cos();
        let w = self.wind_ned(s);
        let j_per_m = |alt: f64| {
            self.level(alt)
                .cruise
                .iter()
                .filter_map(|c| {
                    let (_, gs, _) = wind_triangle(course_rad, c.tas_mps, &w)?;
                    (gs > 1.0).then_some(c.battery_power_w / gs)
                })
                .fold(f64::INFINITY, f64::min)
        };
        let mut alt = s.alt_msl_m;
        let mut cost = j_per_m(alt);
        let (mut d, mut e) = (0.0, 0.0);
        while d < until_m {
            let next = (d + self.opts.step_m).min(until_m);
            if let Some(h) = self.terrain(s.east_m + next * se, s.north_m + next * ce) {
                let need = h + self.opts.powered_clearance_m;
                if need > alt {
                    let c = self.level(0.5 * (need + alt)).climb?;
                    e += c.battery_power_w * (need - alt) / c.roc_mps;
                    alt = need;
                    cost = j_per_m(alt);
                }
            }
            if !cost.is_finite() {
                return None;
            }
            let de = cost * (next - d);
            if e + de > budget_j {
                let f = ((budget_j - e) / de).clamp(0.0, 1.0);
                return Some((d + f * (next - d), budget_j));
            }
            e += de;
            d = next;
        }
        Some((d, e))
    }

    /// Reach from a state.
    pub fn from_state(&self, s: &ReachState) -> ReachResult {
        let avail_j = self.battery.energy_between_j(s.soc, self.opts.reserve_soc);
        let mut airports = Vec::new();
        for f in self.fields {
            let (de, dn) = (f.east_m - s.east_m, f.north_m - s.north_m);
            let dist = de.hypot(dn);
            let course = de.atan2(dn);
            let (_, h_end, blocked_glide) = if dist > 1.0 {
                self.glide_along(s, course, dist)
            } else {
                (0.0, s.alt_msl_m, false)
            };
            let margin = h_end - (f.elevation_msl_m + self.opts.glide_arrival_agl_m);
            let blocked_at = if blocked_glide {
                Some(self.glide_along(s, course, dist).0)
            } else {
                None
            };
            let powered_energy = self
                .powered_march(s, course, dist, f64::INFINITY)
                .map_or(f64::INFINITY, |(_, e)| e);
            let arrival_soc = if powered_energy.is_finite() {
                self.battery.soc_after_energy(s.soc, powered_energy)
            } else {
                f64::NEG_INFINITY
            };
            airports.push(AirportReach {
                ident: f.ident.clone(),
                distance_m: dist,
                bearing_deg: crate::frames::wrap_360(course.to_degrees()),
                by_glide: !blocked_glide && margin >= 0.0,
                glide_arrival_margin_m: margin,
                glide_blocked_at_m: blocked_at,
                by_power: powered_energy <= avail_j,
                powered_energy_kwh: powered_energy / 3.6e6,
                powered_arrival_soc: arrival_soc,
            });
        }
        let n = self.opts.bearings.max(8);
        let mut glide_fp = Vec::with_capacity(n);
        let mut power_fp = Vec::with_capacity(n);
        for k in 0..n {
            let course = k as f64 * std::f64::consts::TAU / n as f64;
            let (se, ce) = course.sin_cos();
            let (r, _, _) = self.glide_along(s, course, self.opts.max_range_m);
            glide_fp.push((s.east_m + r * se, s.north_m + r * ce));
            let r = self
                .powered_march(s, course, self.opts.max_range_m, avail_j)
                .map_or(0.0, |(d, _)| d);
            power_fp.push((s.east_m + r * se, s.north_m + r * ce));
        }
        let (bg_kcas, gr) = self
            .level(s.alt_msl_m)
            .best_glide
            .map_or((0.0, 0.0), |(g, r)| (mps_to_kt(g.cas_mps), r));
        ReachResult {
            state: *s,
            glide_ratio: gr,
            best_glide_kcas: bg_kcas,
            energy_to_reserve_kwh: avail_j / 3.6e6,
            airports,
            glide_footprint_m: glide_fp,
            powered_footprint_m: power_fp,
        }
    }
}
