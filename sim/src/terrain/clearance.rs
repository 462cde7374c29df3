//! Clearance of a path over a [`LocalTerrain`]: minimum height above the (bilinear) terrain,
//! how much of the path could be checked, and the first impact with the height field found by
//! parry3d ray casts.
//!
//! Each path segment is split where it crosses grid lines, so each piece lies in one cell. In a
//! cell the bilinear surface along a straight line is a quadratic in the line parameter, so the
//! minimum AGL over a piece is found exactly (ends and the parabola's vertex). A piece counts as
//! checked when all four nodes of its cell have data; `checked_fraction` is the checked share of
//! the 3-D path length.
//!
//! Coverage by resolution: each checked piece is credited to its cell's resolution — the
//! coarsest of the sources its four nodes were read from (a cell is only as good as its
//! coarsest node) — so [`ClearanceReport::checked_by_resolution`] splits the checked length
//! (3-D path length, like `checked_fraction`) by source resolution, finest first, and the
//! minimum clearance carries the resolution of the cell it lies over
//! ([`ClearanceReport::min_agl_resolution`]).
//!
//! The first impact is the first point where the path is below the height field's triangulated
//! surface: a crossing found by parry3d ray casts of each segment against the field's triangles
//! (those of each piece's cell and its eight neighbours, so a path running exactly along a grid
//! line or through a node is not missed between two cells), refined in f64 on the hit triangle's
//! plane; or, where the path reaches terrain with data (its start, or the edge of the data), the
//! point itself if it is already below the surface there.

use parry3d::math::Vector;
use parry3d::query::{Ray, RayCast};
use parry3d::shape::Triangle;

use super::local::{LocalTerrain, UNKNOWN_RESOLUTION, plane_y_at, triangle_normal_enu};
use super::mosaic::Resolution;

/// The first point where a path goes below the terrain's height field.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Impact {
    /// Index of the segment's first point (the impact lies between `segment_index` and
    /// `segment_index + 1`).
    pub segment_index: usize,
    /// Position along that segment, 0–1.
    pub fraction: f64,
    /// Impact point, ENU (east, north, alt MSL), m.
    pub point_enu_m: [f64; 3],
    /// Path length from the first point to the impact, m.
    pub distance_along_path_m: f64,
    /// Upward unit normal of the terrain at the impact, ENU.
    pub normal_enu: [f64; 3],
    /// True when the path was already below the surface where it reached the terrain's data
    /// (its start, or its entry over terrain with data), rather than crossing the surface.
    pub started_below: bool,
}

/// The part of a path checked against one source resolution.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ResolutionCoverage {
    /// `None`: the grid did not say which source its nodes came from
    /// ([`LocalTerrain::from_grid`] without [`LocalTerrain::with_resolutions`]).
    pub resolution: Option<Resolution>,
    /// Path length (3-D) checked against it, m.
    pub length_m: f64,
    /// Share of the whole path length, 0–1.
    pub fraction: f64,
}

/// Clearance of a path over terrain.
#[derive(Debug, Clone, PartialEq)]
pub struct ClearanceReport {
    /// Minimum height above the bilinear terrain, m, over the parts with data.
    pub min_agl_m: Option<f64>,
    /// Segment (index of its first point) where the minimum occurs; equals the point's own
    /// index when the minimum is at a path point.
    pub min_agl_index: Option<usize>,
    /// Where the minimum occurs, ENU (east, north, alt MSL), m.
    pub min_agl_point_enu_m: Option<[f64; 3]>,
    /// Resolution of the terrain under the minimum (its cell's coarsest source); `None` when
    /// there is no minimum or the grid does not know. If [`Resolution::is_coarse`], the margin
    /// is optimistic: a coarse grid reads ridges low.
    pub min_agl_resolution: Option<Resolution>,
    /// Share (0–1) of the path length over terrain with data. For a path of zero length: 1 if
    /// every point has data, else 0.
    pub checked_fraction: f64,
    pub checked_length_m: f64,
    pub total_length_m: f64,
    /// The checked part split by source resolution, finest first (shares of the whole path
    /// length; they add up to `checked_fraction`). Empty when nothing was checked.
    pub checked_by_resolution: Vec<ResolutionCoverage>,
    pub first_impact: Option<Impact>,
}

impl ClearanceReport {
    /// Share (0–1) of the path that could not be checked (no terrain data).
    pub fn unchecked_fraction(&self) -> f64 {
        (1.0 - self.checked_fraction).clamp(0.0, 1.0)
    }
    /// Share (0–1) of the path checked against a coarse grid ([`Resolution::is_coarse`]).
    pub fn coarse_fraction(&self) -> f64 {
        self.checked_by_resolution
            .iter()
            .filter(|c| c.resolution.is_some_and(|r| r.is_coarse()))
            .map(|c| c.fraction)
            .sum()
    }
}

/// A piece of a segment: parameters and the cell (with data) it lies over.
#[derive(Debug, Clone, Copy)]
struct Piece {
    t0: f64,
    t1: f64,
    cell: Option<(usize, usize)>,
}

impl LocalTerrain {
    /// Clearance along a path of ENU points (east, north, alt MSL); see the module docs.
    pub fn clearance_along(&self, path_enu_m: &[[f64; 3]]) -> ClearanceReport {
        self.clearance_along_with_tolerance(path_enu_m, 0.0)
    }

    /// As [`LocalTerrain::clearance_along`], but an impact is reported only where the path goes
    /// more than `ground_tolerance_m` below the surface (e.g. a take-off roll computed on the
    /// bilinear surface sits within centimetres of the triangulated height field).
    pub fn clearance_along_with_tolerance(
        &self,
        path_enu_m: &[[f64; 3]],
        ground_tolerance_m: f64,
    ) -> ClearanceReport {
        let mut rep = ClearanceReport {
            min_agl_m: None,
            min_agl_index: None,
            min_agl_point_enu_m: None,
            min_agl_resolution: None,
            checked_fraction: 0.0,
            checked_length_m: 0.0,
            total_length_m: 0.0,
            checked_by_resolution: Vec::new(),
            first_impact: None,
        };
        // Checked length per resolution class (index into `self.resolutions()`; the last slot
        // is the unknown class).
        let n_res = self.resolutions().len();
        let slot = |k: u8| {
            if k == UNKNOWN_RESOLUTION {
                n_res
            } else {
                k as usize
            }
        };
        let mut len_by_class = vec![0.0f64; n_res + 1];
        let mut min_class: Option<u8> = None;
        let tol = if ground_tolerance_m.is_finite() {
            ground_tolerance_m.max(0.0)
        } else {
            0.0
        };
        let consider = |rep: &mut ClearanceReport,
                        min_class: &mut Option<u8>,
                        class: u8,
                        agl: f64,
                        idx: usize,
                        p: [f64; 3]| {
            if rep.min_agl_m.is_none_or(|m| agl < m) {
                rep.min_agl_m = Some(agl);
                rep.min_agl_index = Some(idx);
                rep.min_agl_point_enu_m = Some(p);
                *min_class = Some(class);
            }
        };
        // The class of the cell under a point (for a path without length).
        let class_at = |p: [f64; 3]| {
            let (fx, fy) = self.frac(p[0], p[1]);
            self.cell_of(fx, fy).map_or(UNKNOWN_RESOLUTION, |(c, r)| {
                self.cell_resolution_class(c, r)
            })
        };
        if path_enu_m.len() == 1 {
            let p = path_enu_m[0];
            if let Some(agl) = self.agl_m(p) {
                let class = class_at(p);
                consider(&mut rep, &mut min_class, class, agl, 0, p);
                rep.checked_fraction = 1.0;
                len_by_class[slot(class)] = 1.0;
                let (fx, fy) = self.frac(p[0], p[1]);
                if let Some((c, r)) = self.cell_of(fx, fy) {
                    rep.first_impact = self.below_in_cell(c, r, p, 0, 0.0, 0.0, tol);
                }
            }
            self.finish_by_resolution(&mut rep, &len_by_class, 1.0, min_class);
            return rep;
        }
        let mut breaks: Vec<f64> = Vec::new();
        let mut pieces: Vec<Piece> = Vec::new();
        let mut prev_had_data = false;
        let mut along_m = 0.0;
        let mut all_points_have_data = !path_enu_m.is_empty();
        for (k, w) in path_enu_m.windows(2).enumerate() {
            let (a, b) = (w[0], w[1]);
            for p in [a, b] {
                if !p.iter().all(|v| v.is_finite()) || self.height_msl_m(p[0], p[1]).is_none() {
                    all_points_have_data = false;
                }
            }
            let d = [b[0] - a[0], b[1] - a[1], b[2] - a[2]];
            let len = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
            if !len.is_finite() {
                prev_had_data = false;
                continue;
            }
            let at = |t: f64| [a[0] + d[0] * t, a[1] + d[1] * t, a[2] + d[2] * t];
            self.breakpoints(a, b, &mut breaks);
            pieces.clear();
            for pw in breaks.windows(2) {
                let pm = at(0.5 * (pw[0] + pw[1]));
                let (fx, fy) = self.frac(pm[0], pm[1]);
                let cell = self
                    .cell_of(fx, fy)
                    .filter(|&(c, r)| self.cell_has_data(c, r));
                pieces.push(Piece {
                    t0: pw[0],
                    t1: pw[1],
                    cell,
                });
            }
            for pc in &pieces {
                let Some((c, r)) = pc.cell else { continue };
                let (t0, t1) = (pc.t0, pc.t1);
                let tm = 0.5 * (t0 + t1);
                let class = self.cell_resolution_class(c, r);
                rep.checked_length_m += (t1 - t0) * len;
                len_by_class[slot(class)] += (t1 - t0) * len;
                // AGL along the piece is a quadratic in t: ends and vertex.
                let agl = |t: f64| {
                    let p = at(t);
                    let (fx, fy) = self.frac(p[0], p[1]);
                    p[2] - self.bilinear_in_cell(c, r, fx, fy)
                };
                let (f0, fm, f1) = (agl(t0), agl(tm), agl(t1));
                let idx_at = |t: f64| if t >= 1.0 { k + 1 } else { k };
                consider(&mut rep, &mut min_class, class, f0, idx_at(t0), at(t0));
                consider(&mut rep, &mut min_class, class, f1, idx_at(t1), at(t1));
                let qa = 2.0 * f0 - 4.0 * fm + 2.0 * f1;
                let qb = -3.0 * f0 + 4.0 * fm - f1;
                if qa > 0.0 {
                    let s = -qb / (2.0 * qa);
                    if s > 0.0 && s < 1.0 {
                        let t = t0 + s * (t1 - t0);
                        consider(&mut rep, &mut min_class, class, agl(t), k, at(t));
                    }
                }
            }
            if rep.first_impact.is_none() {
                rep.first_impact =
                    self.impact_on_segment(a, b, k, along_m, len, &pieces, prev_had_data, tol);
            }
            prev_had_data = pieces.last().is_some_and(|p| p.cell.is_some());
            along_m += len;
        }
        rep.total_length_m = along_m;
        rep.checked_fraction = if along_m > 0.0 {
            (rep.checked_length_m / along_m).clamp(0.0, 1.0)
        } else if all_points_have_data {
            // No length: every point has data; credit the first point's resolution.
            len_by_class[slot(class_at(path_enu_m[0]))] = 1.0;
            1.0
        } else {
            0.0
        };
        let denom = if along_m > 0.0 { along_m } else { 1.0 };
        self.finish_by_resolution(&mut rep, &len_by_class, denom, min_class);
        rep
    }

    /// Fill the report's per-resolution shares (`len_by_class` over `denom`) and the
    /// resolution under its minimum.
    fn finish_by_resolution(
        &self,
        rep: &mut ClearanceReport,
        len_by_class: &[f64],
        denom: f64,
        min_class: Option<u8>,
    ) {
        let res = self.resolutions();
        rep.checked_by_resolution = len_by_class
            .iter()
            .enumerate()
            .filter(|&(_, &l)| l > 0.0)
            .map(|(k, &l)| ResolutionCoverage {
                resolution: res.get(k).copied(),
                // A path without length has none to split: its share only.
                length_m: if rep.total_length_m > 0.0 { l } else { 0.0 },
                fraction: (l / denom).clamp(0.0, 1.0),
            })
            .collect();
        rep.min_agl_resolution = min_class.and_then(|k| res.get(k as usize).copied());
    }

    /// Sorted parameters in [0, 1] where segment a→b crosses grid lines, with 0 and 1.
    fn breakpoints(&self, a: [f64; 3], b: [f64; 3], out: &mut Vec<f64>) {
        out.clear();
        out.push(0.0);
        let (ax, ay) = self.frac(a[0], a[1]);
        let (bx, by) = self.frac(b[0], b[1]);
        for (p0, p1, n) in [(ax, bx, self.size().0), (ay, by, self.size().1)] {
            let dp = p1 - p0;
            if dp == 0.0 || !dp.is_finite() {
                continue;
            }
            let (lo, hi) = (p0.min(p1), p0.max(p1));
            let k0 = lo.ceil().max(0.0);
            let k1 = hi.floor().min((n - 1) as f64);
            let mut kf = k0;
            while kf <= k1 {
                let t = (kf - p0) / dp;
                if t > 0.0 && t < 1.0 {
                    out.push(t);
                }
                kf += 1.0;
            }
        }
        out.push(1.0);
        out.sort_by(f64::total_cmp);
        out.dedup();
    }

    /// An impact at `p` if it is below the surface of cell (`c`, `r`) by more than `tol`.
    #[allow(clippy::too_many_arguments)]
    fn below_in_cell(
        &self,
        c: usize,
        r: usize,
        p: [f64; 3],
        k: usize,
        t: f64,
        along_m: f64,
        tol: f64,
    ) -> Option<Impact> {
        let (s, normal_enu) = self.surface_in_cell(c, r, p[0], p[1])?;
        (p[2] + tol < s).then_some(Impact {
            segment_index: k,
            fraction: t,
            point_enu_m: p,
            distance_along_path_m: along_m,
            normal_enu,
            started_below: true,
        })
    }

    #[allow(clippy::too_many_arguments)]
    fn impact_on_segment(
        &self,
        a: [f64; 3],
        b: [f64; 3],
        k: usize,
        along_m: f64,
        len: f64,
        pieces: &[Piece],
        mut prev_had_data: bool,
        tol: f64,
    ) -> Option<Impact> {
        let at = |t: f64| {
            [
                a[0] + (b[0] - a[0]) * t,
                a[1] + (b[1] - a[1]) * t,
                a[2] + (b[2] - a[2]) * t,
            ]
        };
        let lift = |p: [f64; 3]| [p[0], p[1], p[2] + tol];
        let o = self.field_from_enu(lift(a));
        let e = self.field_from_enu(lift(b));
        let ray = Ray::new(o, e - o);
        let (nx, ny) = self.size();
        let crossing = |t: f64, tri: &Triangle| Impact {
            segment_index: k,
            fraction: t,
            point_enu_m: at(t),
            distance_along_path_m: along_m + t * len,
            normal_enu: triangle_normal_enu(tri),
            started_below: false,
        };
        let mut best: Option<Impact> = None;
        for pc in pieces {
            if best.is_some_and(|b| b.fraction <= pc.t0) {
                break;
            }
            let Some((c, r)) = pc.cell else {
                prev_had_data = false;
                continue;
            };
            // Entering terrain with data: already below it?
            if !prev_had_data
                && let Some(imp) =
                    self.below_in_cell(c, r, at(pc.t0), k, pc.t0, along_m + pc.t0 * len, tol)
            {
                return Some(imp);
            }
            prev_had_data = true;
            // Cast against this cell's triangles and its neighbours'.
            for rr in r.saturating_sub(1)..=(r + 1).min(ny - 2) {
                for cc in c.saturating_sub(1)..=(c + 1).min(nx - 2) {
                    let Some(tris) = self.field_triangles(cc, rr) else {
                        continue;
                    };
                    for tri in &tris {
                        let Some(toi) = tri.cast_local_ray(&ray, 1.0, true) else {
                            continue;
                        };
                        let t = refine_t(tri, o, e)
                            .filter(|t| (0.0..=1.0).contains(t) && (t - toi as f64).abs() < 1e-3)
                            .unwrap_or(toi as f64);
                        if best.is_none_or(|b| t < b.fraction) {
                            best = Some(crossing(t, tri));
                        }
                    }
                }
            }
            if best.is_some_and(|b| b.fraction <= pc.t1) {
                break;
            }
        }
        best
    }
}

/// Parameter where o→e meets a triangle's plane, in f64.
fn refine_t(tri: &Triangle, o: Vector, e: Vector) -> Option<f64> {
    let (ox, oy, oz) = (o.x as f64, o.y as f64, o.z as f64);
    let (dx, dy, dz) = (e.x as f64 - ox, e.y as f64 - oy, e.z as f64 - oz);
    // f(t) = y(t) − plane_y(x(t), z(t)) is linear in t.
    let f =
        |t: f64| -> Option<f64> { Some(oy + dy * t - plane_y_at(tri, ox + dx * t, oz + dz * t)?) };
    let (f0, f1) = (f(0.0)?, f(1.0)?);
    let den = f0 - f1;
    (den.abs() > 1e-15).then(|| f0 / den)
}
