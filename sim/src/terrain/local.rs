//! [`LocalTerrain`]: heights resampled on a regular east/north grid of a scene's
//! [`LocalFrame`], with a no-data mask, fast bilinear queries, and a parry3d [`HeightField`]
//! over the same nodes for ray casts and (later) rapier contacts.

use parry3d::math::{Pose, Rotation, Vector};
use parry3d::shape::{HeightField, HeightFieldCellStatus, Triangle};
use parry3d::utils::Array2;
use rayon::prelude::*;

use super::error::TerrainError;
use super::mosaic::{Resolution, Terrain};
use crate::frames::LocalFrame;

/// Default cell budget of a local grid (16 M nodes ≈ 64 MB of heights plus the height field's
/// own copy): e.g. 120 km × 120 km at 30 m.
pub const DEFAULT_MAX_CELLS: usize = 16_000_000;

/// Node class of a node whose source resolution is not known (no data, or a grid given
/// directly without resolutions).
pub(crate) const UNKNOWN_RESOLUTION: u8 = u8::MAX;

/// Heights (m MSL) on a regular grid in a local frame: node (`col`, `row`) is at
/// east = `east0_m + col·spacing_m`, north = `north0_m + row·spacing_m` (row 0 is the south
/// edge). NaN marks nodes without data. The height field covers the same nodes; cells touching a
/// no-data node are removed from it, so no-data is never ground.
#[derive(Clone)]
pub struct LocalTerrain {
    frame: LocalFrame,
    east0_m: f64,
    north0_m: f64,
    spacing_m: f64,
    nx: usize,
    ny: usize,
    heights_m: Vec<f32>,
    nodata_nodes: usize,
    /// Per node: index into `resolutions` of the source it was read from
    /// ([`UNKNOWN_RESOLUTION`] where unknown or no data).
    node_resolution: Vec<u8>,
    /// Distinct source resolutions, finest first.
    resolutions: Vec<Resolution>,
    field: HeightField,
    /// ENU position (east, north, alt MSL) of the height field's local origin.
    field_origin_enu_m: [f64; 3],
}

impl std::fmt::Debug for LocalTerrain {
    /// A summary (not the grid).
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("LocalTerrain")
            .field("frame", &self.frame)
            .field("east_range_m", &self.east_range_m())
            .field("north_range_m", &self.north_range_m())
            .field("spacing_m", &self.spacing_m)
            .field("size", &(self.nx, self.ny))
            .field("nodata_nodes", &self.nodata_nodes)
            .field("resolutions", &self.resolutions)
            .field("min_max_m", &self.min_max_m())
            .finish_non_exhaustive()
    }
}

impl LocalTerrain {
    /// Resample `terrain` over `east_range_m` × `north_range_m` (metres in `frame`) at
    /// `spacing_m`, refusing grids over [`DEFAULT_MAX_CELLS`] nodes. The grid starts at the
    /// ranges' minima and covers at least their maxima.
    pub fn build(
        terrain: &Terrain,
        frame: &LocalFrame,
        east_range_m: (f64, f64),
        north_range_m: (f64, f64),
        spacing_m: f64,
    ) -> Result<Self, TerrainError> {
        Self::build_with_max_cells(
            terrain,
            frame,
            east_range_m,
            north_range_m,
            spacing_m,
            DEFAULT_MAX_CELLS,
        )
    }

    /// [`LocalTerrain::build`] with an explicit node budget.
    pub fn build_with_max_cells(
        terrain: &Terrain,
        frame: &LocalFrame,
        east_range_m: (f64, f64),
        north_range_m: (f64, f64),
        spacing_m: f64,
        max_cells: usize,
    ) -> Result<Self, TerrainError> {
        let (nx, ny) = grid_size(east_range_m, north_range_m, spacing_m, max_cells)?;
        let (e0, n0) = (east_range_m.0, north_range_m.0);
        // Distinct resolutions of the sources (already finest first) and each source's class.
        let mut resolutions: Vec<Resolution> = Vec::new();
        let mut class_of_source: Vec<u8> = Vec::new();
        for s in terrain.sources() {
            let r = s.resolution();
            let k = match resolutions.iter().position(|q| q.key() == r.key()) {
                Some(k) => k,
                None => {
                    resolutions.push(r);
                    resolutions.len() - 1
                }
            };
            class_of_source.push(u8::try_from(k).unwrap_or(UNKNOWN_RESOLUTION));
        }
        let mut heights = vec![f32::NAN; nx * ny];
        let mut classes = vec![UNKNOWN_RESOLUTION; nx * ny];
        heights
            .par_chunks_mut(nx)
            .zip(classes.par_chunks_mut(nx))
            .enumerate()
            .for_each_init(Vec::new, |latlon, (r, (row, class_row))| {
                let north = n0 + r as f64 * spacing_m;
                frame.latlon_along_east(e0, spacing_m, nx, north, latlon);
                for ((h, k), &(lat, lon)) in
                    row.iter_mut().zip(class_row.iter_mut()).zip(latlon.iter())
                {
                    if let Some((v, i)) = terrain.sample(lat, lon) {
                        *h = v as f32;
                        *k = class_of_source[i];
                    }
                }
            });
        Self::from_grid(*frame, (e0, n0), spacing_m, nx, ny, heights)?
            .with_resolutions(resolutions, classes)
    }

    /// Attach, per node, the resolution of the source its height came from: `resolutions`
    /// (distinct, finest first) and `node_resolution` (row-major like the heights, an index into
    /// `resolutions`, or 255 for unknown). [`LocalTerrain::build`] does this itself; this is for
    /// grids given directly.
    pub fn with_resolutions(
        mut self,
        mut resolutions: Vec<Resolution>,
        mut node_resolution: Vec<u8>,
    ) -> Result<Self, TerrainError> {
        if node_resolution.len() != self.nx * self.ny {
            return Err(TerrainError::Grid {
                detail: format!(
                    "{} node resolutions for a {}×{} grid",
                    node_resolution.len(),
                    self.nx,
                    self.ny
                ),
            });
        }
        if resolutions.len() >= UNKNOWN_RESOLUTION as usize {
            return Err(TerrainError::Grid {
                detail: format!("{} resolutions (at most 254)", resolutions.len()),
            });
        }
        if let Some(bad) = node_resolution
            .iter()
            .find(|&&k| k != UNKNOWN_RESOLUTION && k as usize >= resolutions.len())
        {
            return Err(TerrainError::Grid {
                detail: format!(
                    "node resolution index {bad} with {} resolutions",
                    resolutions.len()
                ),
            });
        }
        // Keep them finest first (reports list them in this order).
        let mut order: Vec<usize> = (0..resolutions.len()).collect();
        order.sort_by_key(|&i| resolutions[i].key());
        if order.iter().enumerate().any(|(a, &b)| a != b) {
            let mut remap = vec![0u8; resolutions.len()];
            for (new, &old) in order.iter().enumerate() {
                remap[old] = new as u8;
            }
            for k in &mut node_resolution {
                if *k != UNKNOWN_RESOLUTION {
                    *k = remap[*k as usize];
                }
            }
            resolutions = order.iter().map(|&i| resolutions[i]).collect();
        }
        self.resolutions = resolutions;
        self.node_resolution = node_resolution;
        Ok(self)
    }

    /// A local terrain from a grid given directly (row-major, row 0 south, NaN = no data):
    /// synthetic surfaces in tests, or grids computed elsewhere.
    pub fn from_grid(
        frame: LocalFrame,
        (east0_m, north0_m): (f64, f64),
        spacing_m: f64,
        nx: usize,
        ny: usize,
        heights_m: Vec<f32>,
    ) -> Result<Self, TerrainError> {
        if nx < 2 || ny < 2 || heights_m.len() != nx * ny {
            return Err(TerrainError::Grid {
                detail: format!(
                    "{} heights for a {nx}×{ny} grid (at least 2×2 needed)",
                    heights_m.len()
                ),
            });
        }
        if !(spacing_m.is_finite()
            && spacing_m > 0.0
            && east0_m.is_finite()
            && north0_m.is_finite())
        {
            return Err(TerrainError::Grid {
                detail: format!("spacing {spacing_m} m or origin ({east0_m}, {north0_m}) unusable"),
            });
        }
        let nodata_nodes = heights_m.iter().filter(|h| h.is_nan()).count();
        let (field, field_origin_enu_m) =
            build_field(&heights_m, nx, ny, east0_m, north0_m, spacing_m);
        Ok(Self {
            frame,
            east0_m,
            north0_m,
            spacing_m,
            nx,
            ny,
            heights_m,
            nodata_nodes,
            node_resolution: vec![UNKNOWN_RESOLUTION; nx * ny],
            resolutions: Vec::new(),
            field,
            field_origin_enu_m,
        })
    }

    pub fn frame(&self) -> &LocalFrame {
        &self.frame
    }
    pub fn spacing_m(&self) -> f64 {
        self.spacing_m
    }
    /// Nodes along east and north.
    pub fn size(&self) -> (usize, usize) {
        (self.nx, self.ny)
    }
    /// (east_min, east_max) of the nodes, m.
    pub fn east_range_m(&self) -> (f64, f64) {
        (
            self.east0_m,
            self.east0_m + (self.nx - 1) as f64 * self.spacing_m,
        )
    }
    /// (north_min, north_max) of the nodes, m.
    pub fn north_range_m(&self) -> (f64, f64) {
        (
            self.north0_m,
            self.north0_m + (self.ny - 1) as f64 * self.spacing_m,
        )
    }
    /// Row-major node heights, row 0 south (NaN = no data).
    pub fn heights_m(&self) -> &[f32] {
        &self.heights_m
    }
    /// The distinct resolutions of the sources the nodes were read from, finest first (empty for
    /// a grid given directly without them).
    pub fn resolutions(&self) -> &[Resolution] {
        &self.resolutions
    }
    /// Resolution of the source node (`col`, `row`) was read from; `None` off the grid, without
    /// data, or unknown.
    pub fn node_resolution(&self, col: usize, row: usize) -> Option<Resolution> {
        if col >= self.nx || row >= self.ny {
            return None;
        }
        self.resolutions
            .get(self.node_resolution[row * self.nx + col] as usize)
            .copied()
    }
    /// Resolution class of cell (`c`, `r`): the coarsest of its four nodes' (a cell is only as
    /// good as its coarsest node); [`UNKNOWN_RESOLUTION`] if any node's is unknown.
    #[inline]
    pub(crate) fn cell_resolution_class(&self, c: usize, r: usize) -> u8 {
        let i = r * self.nx + c;
        let k = &self.node_resolution;
        // Classes are finest first, so the coarsest is the largest index (unknown = 255 wins).
        k[i].max(k[i + 1])
            .max(k[i + self.nx])
            .max(k[i + self.nx + 1])
    }
    /// Resolution of the terrain under a local point (the coarsest of its cell's nodes); `None`
    /// off the grid or where unknown.
    pub fn resolution_at(&self, east_m: f64, north_m: f64) -> Option<Resolution> {
        let (fx, fy) = self.frac(east_m, north_m);
        let (c, r) = self.cell_of(fx, fy)?;
        self.resolutions
            .get(self.cell_resolution_class(c, r) as usize)
            .copied()
    }
    /// Number of nodes without data.
    pub fn nodata_nodes(&self) -> usize {
        self.nodata_nodes
    }
    /// Node height (NaN = no data); `None` off the grid.
    pub fn node_m(&self, col: usize, row: usize) -> Option<f32> {
        (col < self.nx && row < self.ny).then(|| self.heights_m[row * self.nx + col])
    }
    /// (min, max) node height with data.
    pub fn min_max_m(&self) -> Option<(f32, f32)> {
        let mut it = self.heights_m.iter().copied().filter(|h| !h.is_nan());
        let f = it.next()?;
        Some(it.fold((f, f), |(a, b), h| (a.min(h), b.max(h))))
    }

    /// Fractional grid coordinates of a local point.
    #[inline]
    pub(crate) fn frac(&self, east_m: f64, north_m: f64) -> (f64, f64) {
        (
            (east_m - self.east0_m) / self.spacing_m,
            (north_m - self.north0_m) / self.spacing_m,
        )
    }

    /// The cell (lower-left node) holding fractional coordinates, if on the grid.
    #[inline]
    pub(crate) fn cell_of(&self, fx: f64, fy: f64) -> Option<(usize, usize)> {
        let (mx, my) = ((self.nx - 1) as f64, (self.ny - 1) as f64);
        if !(fx >= 0.0 && fy >= 0.0 && fx <= mx && fy <= my) {
            return None;
        }
        Some((
            (fx as usize).min(self.nx - 2),
            (fy as usize).min(self.ny - 2),
        ))
    }

    /// Bilinear value inside cell (`c`, `r`) at fractional coordinates (may be NaN).
    #[inline]
    pub(crate) fn bilinear_in_cell(&self, c: usize, r: usize, fx: f64, fy: f64) -> f64 {
        let i = r * self.nx + c;
        let hs = &self.heights_m;
        let (h00, h10, h01, h11) = (
            hs[i] as f64,
            hs[i + 1] as f64,
            hs[i + self.nx] as f64,
            hs[i + self.nx + 1] as f64,
        );
        let tx = fx - c as f64;
        let ty = fy - r as f64;
        let s = h00 + (h10 - h00) * tx;
        let n = h01 + (h11 - h01) * tx;
        s + (n - s) * ty
    }

    /// Whether every node of cell (`c`, `r`) has data.
    #[inline]
    pub(crate) fn cell_has_data(&self, c: usize, r: usize) -> bool {
        let i = r * self.nx + c;
        let hs = &self.heights_m;
        !(hs[i].is_nan()
            || hs[i + 1].is_nan()
            || hs[i + self.nx].is_nan()
            || hs[i + self.nx + 1].is_nan())
    }

    /// Bilinear terrain height (m MSL) under a local east/north point; `None` off the grid or
    /// where a node carrying weight has no data. No allocation; a few nanoseconds.
    #[inline]
    pub fn height_msl_m(&self, east_m: f64, north_m: f64) -> Option<f64> {
        let (fx, fy) = self.frac(east_m, north_m);
        let (c, r) = self.cell_of(fx, fy)?;
        let v = self.bilinear_in_cell(c, r, fx, fy);
        if !v.is_nan() {
            return Some(v);
        }
        // On a cell edge a no-data node may carry no weight.
        super::raster::bilinear(&self.heights_m, self.nx, self.ny, fx, fy)
    }

    /// Height above the terrain (m) of a local ENU point (east, north, alt MSL).
    #[inline]
    pub fn agl_m(&self, p_enu_m: [f64; 3]) -> Option<f64> {
        self.height_msl_m(p_enu_m[0], p_enu_m[1])
            .map(|h| p_enu_m[2] - h)
    }

    /// The parry3d height field over the grid nodes, in its own local frame: x = east, y = up,
    /// z = south, centred on the grid (see [`LocalTerrain::height_field_pose`]). Cells touching
    /// a no-data node are removed.
    pub fn height_field(&self) -> &HeightField {
        &self.field
    }

    /// `enu_from_field`: pose of the height field in the local ENU frame (x east, y north,
    /// z alt MSL) — a translation to [`LocalTerrain::height_field_origin_enu_m`] and +90° about
    /// x (field y → up, field z → south).
    pub fn height_field_pose(&self) -> Pose {
        let o = self.field_origin_enu_m;
        Pose::from_parts(
            Vector::new(o[0] as f32, o[1] as f32, o[2] as f32),
            Rotation::from_rotation_x(std::f32::consts::FRAC_PI_2),
        )
    }

    /// ENU position (east, north, alt MSL) of the height field's local origin (f64).
    pub fn height_field_origin_enu_m(&self) -> [f64; 3] {
        self.field_origin_enu_m
    }

    /// A local ENU point in the height field's frame (f32: millimetres within ±30 km).
    #[inline]
    pub fn field_from_enu(&self, p: [f64; 3]) -> Vector {
        let o = self.field_origin_enu_m;
        Vector::new(
            (p[0] - o[0]) as f32,
            (p[2] - o[2]) as f32,
            -(p[1] - o[1]) as f32,
        )
    }

    /// A direction in the height field's frame, back in ENU.
    #[inline]
    pub fn enu_from_field_dir(&self, v: Vector) -> [f64; 3] {
        [v.x as f64, -(v.z as f64), v.y as f64]
    }

    /// Height (m MSL) of the height field's triangulated surface under a point (what ray casts
    /// and contacts see); `None` off the grid or over a removed (no-data) cell. Within a cell it
    /// differs from the bilinear height by at most |h00 + h11 − h10 − h01| / 4.
    pub fn surface_height_msl_m(&self, east_m: f64, north_m: f64) -> Option<f64> {
        let (fx, fy) = self.frac(east_m, north_m);
        let (c, r) = self.cell_of(fx, fy)?;
        self.surface_in_cell(c, r, east_m, north_m).map(|(h, _)| h)
    }

    /// The height field's two triangles over grid cell (`c`, `r`) (row `r` from the south);
    /// `None` for a removed cell.
    pub(crate) fn field_triangles(&self, c: usize, r: usize) -> Option<[Triangle; 2]> {
        let i = self.ny - 2 - r;
        match self.field.triangles_at(i, c) {
            (Some(a), Some(b)) => Some([a, b]),
            _ => None,
        }
    }

    /// Triangulated surface height (m MSL) and upward ENU normal at a point, using the
    /// triangles of cell (`c`, `r`) (the point may lie on the cell's edge).
    pub(crate) fn surface_in_cell(
        &self,
        c: usize,
        r: usize,
        east_m: f64,
        north_m: f64,
    ) -> Option<(f64, [f64; 3])> {
        let tris = self.field_triangles(c, r)?;
        let o = self.field_origin_enu_m;
        let (x, z) = (east_m - o[0], -(north_m - o[1]));
        // The triangle whose (x, z) barycentric coordinates are least negative holds the point.
        let mut best: Option<(f64, &Triangle)> = None;
        for tri in &tris {
            let m = barycentric_min_xz(tri, x, z);
            if best.is_none_or(|(bm, _)| m > bm) {
                best = Some((m, tri));
            }
        }
        let (_, tri) = best?;
        let y = plane_y_at(tri, x, z)?;
        Some((y + o[2], triangle_normal_enu(tri)))
    }
}

/// Least barycentric coordinate of (x, z) in a triangle projected on the field's xz plane.
fn barycentric_min_xz(tri: &Triangle, x: f64, z: f64) -> f64 {
    let (ax, az) = (tri.a.x as f64, tri.a.z as f64);
    let (bx, bz) = (tri.b.x as f64, tri.b.z as f64);
    let (cx, cz) = (tri.c.x as f64, tri.c.z as f64);
    let det = (bx - ax) * (cz - az) - (cx - ax) * (bz - az);
    if det == 0.0 {
        return f64::NEG_INFINITY;
    }
    let l1 = ((x - ax) * (cz - az) - (cx - ax) * (z - az)) / det;
    let l2 = ((bx - ax) * (z - az) - (x - ax) * (bz - az)) / det;
    (1.0 - l1 - l2).min(l1).min(l2)
}

/// Upward unit normal of a field triangle, in ENU.
pub(crate) fn triangle_normal_enu(tri: &Triangle) -> [f64; 3] {
    let p = |v: Vector| [v.x as f64, v.y as f64, v.z as f64];
    let (a, b, c) = (p(tri.a), p(tri.b), p(tri.c));
    let u = [b[0] - a[0], b[1] - a[1], b[2] - a[2]];
    let v = [c[0] - a[0], c[1] - a[1], c[2] - a[2]];
    let n = [
        u[1] * v[2] - u[2] * v[1],
        u[2] * v[0] - u[0] * v[2],
        u[0] * v[1] - u[1] * v[0],
    ];
    // Field (x, y, z) → ENU (x, −z, y).
    let e = [n[0], -n[2], n[1]];
    let len = (e[0] * e[0] + e[1] * e[1] + e[2] * e[2]).sqrt();
    if len == 0.0 || !len.is_finite() {
        return [0.0, 0.0, 1.0];
    }
    let s = if e[2] < 0.0 { -1.0 } else { 1.0 } / len;
    [e[0] * s, e[1] * s, e[2] * s]
}

/// Height (field y) of a triangle's plane at field (x, z), in f64.
pub(crate) fn plane_y_at(tri: &Triangle, x: f64, z: f64) -> Option<f64> {
    let p = |v: Vector| [v.x as f64, v.y as f64, v.z as f64];
    let (a, b, c) = (p(tri.a), p(tri.b), p(tri.c));
    let u = [b[0] - a[0], b[1] - a[1], b[2] - a[2]];
    let v = [c[0] - a[0], c[1] - a[1], c[2] - a[2]];
    let n = [
        u[1] * v[2] - u[2] * v[1],
        u[2] * v[0] - u[0] * v[2],
        u[0] * v[1] - u[1] * v[0],
    ];
    if n[1].abs() < 1e-12 {
        return None;
    }
    Some(a[1] - (n[0] * (x - a[0]) + n[2] * (z - a[2])) / n[1])
}

fn grid_size(
    (e0, e1): (f64, f64),
    (n0, n1): (f64, f64),
    spacing_m: f64,
    max_cells: usize,
) -> Result<(usize, usize), TerrainError> {
    let bad = |d: String| Err(TerrainError::Grid { detail: d });
    if !(spacing_m.is_finite() && spacing_m > 0.0) {
        return bad(format!("spacing {spacing_m} m must be finite and positive"));
    }
    if !(e0.is_finite() && e1.is_finite() && n0.is_finite() && n1.is_finite() && e1 > e0 && n1 > n0)
    {
        return bad(format!(
            "east range ({e0}, {e1}) m and north range ({n0}, {n1}) m must be finite and increasing"
        ));
    }
    let cells = |lo: f64, hi: f64| ((hi - lo) / spacing_m - 1e-9).ceil().max(1.0) + 1.0;
    let (fx, fy) = (cells(e0, e1), cells(n0, n1));
    if fx * fy > max_cells as f64 {
        return bad(format!(
            "{fx}×{fy} nodes at {spacing_m} m spacing is over the budget of {max_cells} nodes; use a coarser spacing or a smaller area"
        ));
    }
    Ok((fx as usize, fy as usize))
}

/// Height field over the nodes: rows along field z (north → south), columns along x (west →
/// east), heights relative to the middle of the data range.
fn build_field(
    hs: &[f32],
    nx: usize,
    ny: usize,
    e0: f64,
    n0: f64,
    s: f64,
) -> (HeightField, [f64; 3]) {
    let (lo, hi) = hs
        .iter()
        .filter(|h| !h.is_nan())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &h| {
            (a.min(h as f64), b.max(h as f64))
        });
    let (cz, fill) = if lo.is_finite() {
        (0.5 * (lo + hi), (lo - 0.5 * (lo + hi)) as f32)
    } else {
        (0.0, 0.0)
    };
    let origin = [
        e0 + 0.5 * (nx - 1) as f64 * s,
        n0 + 0.5 * (ny - 1) as f64 * s,
        cz,
    ];
    // Column-major (i + j·nrows): field row i = grid row ny−1−i, field column j = grid column j.
    let mut data = Vec::with_capacity(nx * ny);
    for j in 0..nx {
        for i in 0..ny {
            let h = hs[(ny - 1 - i) * nx + j];
            data.push(if h.is_nan() {
                fill
            } else {
                (h as f64 - cz) as f32
            });
        }
    }
    let scale = Vector::new(
        ((nx - 1) as f64 * s) as f32,
        1.0,
        ((ny - 1) as f64 * s) as f32,
    );
    let mut field = HeightField::new(Array2::new(ny, nx, data), scale);
    for i in 0..ny - 1 {
        for j in 0..nx - 1 {
            let (r_top, r_bot) = (ny - 1 - i, ny - 2 - i);
            let nan = |r: usize, c: usize| hs[r * nx + c].is_nan();
            if nan(r_top, j) || nan(r_top, j + 1) || nan(r_bot, j) || nan(r_bot, j + 1) {
                field.set_cell_status(i, j, HeightFieldCellStatus::CELL_REMOVED);
            }
        }
    }
    (field, origin)
}
