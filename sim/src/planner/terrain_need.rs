//! What the terrain asks of a straight segment: along it, the lowest altitude the aircraft may
//! fly at (terrain + required clearance), in equal pieces of at most [`PIECE_M`] (at least
//! [`MIN_PIECES`]), sampled at the DEM's own resolution across a corridor either side of the
//! track.
//!
//! - The mosaic is read directly (fine source first, then coarse, as everywhere); a height read
//!   from a coarse grid (cells > 250 m, e.g. the 30″ GMTED) gets [`PlanTerrain::coarse_margin_m`]
//!   added, since such a grid reads ridges low by up to that much (ramped in near the airfields
//!   like the clearance).
//! - Near the departure and the destination the required clearance ramps from nothing (within
//!   [`TerminalAreas::free_radius_m`], the runway environment) to the full en-route clearance at
//!   [`TerminalAreas::ramp_radius_m`].
//! - No data: the point is taken at sea level and counted as unchecked.

use crate::frames::LocalFrame;
use crate::terrain::Terrain;

/// Fewest pieces per segment in the clearance test.
pub const MIN_PIECES: usize = 8;
/// Longest piece, m.
pub const PIECE_M: f64 = 300.0;

/// Terrain heights for the planner: m MSL and whether the value came from a coarse grid.
pub trait Heights: Sync {
    fn height(&self, lat_deg: f64, lon_deg: f64) -> Option<(f64, bool)>;
    /// Sample spacing to read the heights at, m (half the finest source's cell or finer).
    fn sample_step_m(&self) -> f64;
}

impl Heights for Terrain {
    fn height(&self, lat_deg: f64, lon_deg: f64) -> Option<(f64, bool)> {
        self.sample_with_resolution(lat_deg, lon_deg)
            .map(|(h, r)| (h, r.is_coarse()))
    }
    fn sample_step_m(&self) -> f64 {
        self.sources()
            .first()
            .map_or(30.0, |s| (0.8 * s.resolution().cell_m).clamp(10.0, 400.0))
    }
}

/// A synthetic terrain given as a function of (lat, lon) (tests, flat ground).
pub struct FnHeights<F: Fn(f64, f64) -> f64 + Sync> {
    pub f: F,
    pub step_m: f64,
}

impl<F: Fn(f64, f64) -> f64 + Sync> Heights for FnHeights<F> {
    fn height(&self, lat_deg: f64, lon_deg: f64) -> Option<(f64, bool)> {
        Some(((self.f)(lat_deg, lon_deg), false))
    }
    fn sample_step_m(&self) -> f64 {
        self.step_m
    }
}

/// The reduced-clearance areas around the departure and the destination.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TerminalAreas {
    /// (east, north) of the airports, m.
    pub centres_m: [(f64, f64); 2],
    pub free_radius_m: f64,
    pub ramp_radius_m: f64,
}

impl TerminalAreas {
    /// Fraction of the en-route clearance required at a point, or `None` inside the runway
    /// environment (no check).
    fn clearance_share(&self, p: (f64, f64)) -> Option<f64> {
        let r = self
            .centres_m
            .iter()
            .map(|c| (p.0 - c.0).hypot(p.1 - c.1))
            .fold(f64::INFINITY, f64::min);
        if r < self.free_radius_m {
            return None;
        }
        Some(((r - self.free_radius_m) / (self.ramp_radius_m - self.free_radius_m)).clamp(0.0, 1.0))
    }
}

/// The terrain as the planner reads it.
pub struct PlanTerrain<'a> {
    pub heights: Option<&'a dyn Heights>,
    pub frame: LocalFrame,
    pub min_clearance_m: f64,
    pub coarse_margin_m: f64,
    /// Half-width of the corridor checked either side of the track, m.
    pub corridor_half_width_m: f64,
    pub terminals: TerminalAreas,
}

/// The result of reading one segment.
#[derive(Debug, Clone, PartialEq)]
pub struct SegmentNeed {
    /// Lowest allowed altitude in each piece, m MSL (−∞ where nothing is required).
    pub need_m: Vec<f32>,
    /// Highest terrain under the segment, m MSL (for reports).
    pub max_terrain_m: f32,
    /// Samples read, and of them without data and from coarse grids.
    pub samples: u32,
    pub nodata: u32,
    pub coarse: u32,
}

impl PlanTerrain<'_> {
    /// Read the segment from `a` to `b` (east, north, m).
    pub fn segment(&self, a: (f64, f64), b: (f64, f64)) -> SegmentNeed {
        let (de, dn) = (b.0 - a.0, b.1 - a.1);
        let len = de.hypot(dn);
        let pieces = ((len / PIECE_M).ceil() as usize).max(MIN_PIECES);
        let mut out = SegmentNeed {
            need_m: vec![f32::NEG_INFINITY; pieces],
            max_terrain_m: f32::NEG_INFINITY,
            samples: 0,
            nodata: 0,
            coarse: 0,
        };
        let step = self.heights.map_or(len.max(1.0), |h| h.sample_step_m());
        let n = ((len / step).ceil() as usize).max(1);
        // unit normal for the corridor
        let (ue, un) = if len > 0.0 {
            (dn / len, -de / len)
        } else {
            (0.0, 0.0)
        };
        let w = self.corridor_half_width_m;
        // lat/lon of the ends of the three lines, interpolated linearly along them (segments of
        // a few km: the error against the exact inverse is far below a DEM cell)
        let lines: Vec<((f64, f64), (f64, f64))> = [-w, 0.0, w]
            .iter()
            .filter(|&&o| o == 0.0 || w > 0.0)
            .map(|&o| {
                let p = self.frame.latlon_from_en(a.0 + o * ue, a.1 + o * un);
                let q = self.frame.latlon_from_en(b.0 + o * ue, b.1 + o * un);
                (p, q)
            })
            .collect();
        for i in 0..=n {
            let f = i as f64 / n as f64;
            let piece = ((f * pieces as f64) as usize).min(pieces - 1);
            let at = (a.0 + f * de, a.1 + f * dn);
            let Some(share) = self.terminals.clearance_share(at) else {
                continue;
            };
            let req = share * self.min_clearance_m;
            for (p, q) in &lines {
                let (lat, lon) = (p.0 + f * (q.0 - p.0), p.1 + f * (q.1 - p.1));
                out.samples += 1;
                // the coarse-grid margin ramps in with the clearance (near the airfields the
                // ground is the runway's, not a ridge the coarse grid reads low)
                let h = match self.heights.and_then(|t| t.height(lat, lon)) {
                    Some((h, coarse)) => {
                        if coarse {
                            out.coarse += 1;
                            h + share * self.coarse_margin_m
                        } else {
                            h
                        }
                    }
                    None => {
                        out.nodata += 1;
                        0.0
                    }
                };
                out.max_terrain_m = out.max_terrain_m.max(h as f32);
                let need = (h + req) as f32;
                if need > out.need_m[piece] {
                    out.need_m[piece] = need;
                }
                // a sample on a piece boundary bounds both pieces
                if piece > 0 && (f * pieces as f64).fract() == 0.0 && need > out.need_m[piece - 1] {
                    out.need_m[piece - 1] = need;
                }
            }
        }
        out
    }
}

impl SegmentNeed {
    /// The same segment flown the other way.
    pub fn reversed(&self) -> Self {
        let mut r = self.clone();
        r.need_m.reverse();
        r
    }
}
