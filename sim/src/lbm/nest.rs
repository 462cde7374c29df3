//! A nested fine lattice inside a bake's lattice (one-way concurrent nesting): a box of finer
//! cells around the parts of the building that need them (the roof's separated flow, an
//! approach path), driven on all six faces by the coarse lattice's flow.
//!
//! - **Geometry**: the fine lattice shares the coarse lattice's wind-aligned frame; its cells
//!   are `r` times smaller (`r` an integer) and their faces include the coarse cell faces, so
//!   the building's faces fall on fine cell faces as on coarse ones. It covers the union of the
//!   requested fine tables (building frame boxes) plus a margin.
//! - **Time**: the fine time step is the coarse one over `r` (same lattice velocity scale, so
//!   lattice velocities and densities carry over unchanged). After each coarse step the fine
//!   lattice takes `r` steps.
//! - **Coupling**: the fine lattice's outer layer of cells takes the coarse flow, trilinear in
//!   space over the coarse fluid cells around each boundary cell and linear in time between
//!   consecutive coarse steps (the fine lattice runs one coarse step behind, so both ends are
//!   known): its velocity is imposed by non-equilibrium extrapolation from the cell inside
//!   (`FineLevel::apply_boundary`).
//! - **Where the box must reach**: the faces impose the coarse flow, so they belong where the
//!   coarse lattice is right: outside the building's separated regions. Checked against a bake
//!   with the fine spacing everywhere: a box 6 m beyond the building's sides and wake gave a
//!   roof recirculation 1.5 m/s too strong 4 m above the roof; a box 10 m beyond the sides,
//!   upstream face and wake came within ≈ 0.3 m/s near the roof. Hence `box_b_m`. Nothing flows back
//!   to the coarse lattice (one-way): the coarse solution outside is what the coarse lattice
//!   alone gives.
//! - **Start**: the fine lattice starts from the coarse flow interpolated onto it, after the
//!   coarse transient less the fine transient, then runs its own transient (flow-throughs of
//!   the fine box) before the common sampling window.
//!
//! Limits: one-way coupling cannot return the fine flow's effect on the coarse one (small
//! here: the fine box holds the same building, only resolved better); eddies smaller than the
//! coarse cells cannot enter through the faces, so the fine flow near a face where air enters
//! is smoother than further in until its own turbulence develops.

#![allow(clippy::needless_range_loop)] // index loops mirror the lattice formulas

use super::LbmError;
use super::kernel::Collision;
use super::lattice::{Lattice, Periodic, flag};
use super::sample::{Gather, TableAccum, TableGrid};
use super::units::LatticeUnits;
use super::voxel::{Grid, StandingBox, voxelise_box};

/// One fine table: a box in the building frame, m.
#[derive(Debug, Clone, PartialEq)]
pub struct NestTableSpec {
    /// Name, used in the output file name (`<out>.<name>.npz`).
    pub name: String,
    pub lo_b_m: [f64; 3],
    pub hi_b_m: [f64; 3],
}

/// Settings of the nested fine lattice.
#[derive(Debug, Clone, PartialEq)]
pub struct NestConfig {
    /// Fine lattice spacing, m: the coarse lattice spacing over an integer ≥ 2.
    pub lattice_spacing_m: f64,
    /// Fine table spacing, m (default: the fine lattice spacing).
    pub spacing_m: Option<f64>,
    pub tables: Vec<NestTableSpec>,
    /// A region the fine lattice must cover besides the tables (building frame, min and max
    /// corners, m): to put its faces where the coarse flow is right.
    pub box_b_m: Option<([f64; 3], [f64; 3])>,
    /// Fine lattice beyond the tables' (and box's) union on every side, m (default: 4 fine
    /// cells, at least 2 m).
    pub margin_m: Option<f64>,
    /// Flow-throughs of the fine box (its length along the wind / the wind) run before the
    /// sampling window.
    pub transient_flow_throughs: f64,
    /// Frames to store in each fine table and their interval, s (default 0.3 s).
    pub frames: usize,
    pub frame_interval_s: Option<f64>,
}

impl NestConfig {
    pub fn new(lattice_spacing_m: f64, tables: Vec<NestTableSpec>) -> Self {
        Self {
            lattice_spacing_m,
            spacing_m: None,
            tables,
            box_b_m: None,
            margin_m: None,
            transient_flow_throughs: 1.0,
            frames: 0,
            frame_interval_s: None,
        }
    }
}

/// A fine table's node grid.
#[derive(Debug, Clone, PartialEq)]
pub struct NestTablePlan {
    pub name: String,
    pub origin_b_m: [f64; 3],
    pub spacing_m: f64,
    pub dims: [usize; 3],
}

impl NestTablePlan {
    pub fn nodes(&self) -> u64 {
        self.dims.iter().map(|&d| d as u64).product()
    }
    pub(crate) fn grid(&self) -> TableGrid {
        TableGrid {
            origin_b_m: self.origin_b_m,
            spacing_m: self.spacing_m,
            dims: self.dims,
        }
    }
}

/// Everything about the fine lattice decided before allocating.
#[derive(Debug, Clone, PartialEq)]
pub struct NestPlan {
    pub cfg: NestConfig,
    pub units: LatticeUnits,
    pub dims: [usize; 3],
    pub grid: Grid,
    /// Fine steps per coarse step (= coarse spacing / fine spacing).
    pub ratio: u64,
    pub tables: Vec<NestTablePlan>,
    /// Coarse steps the fine lattice runs before the sampling window.
    pub transient_coarse_steps: u64,
    /// Fine steps between statistics samples and between frames.
    pub sample_every: u64,
    pub frame_every: u64,
    pub memory_bytes: u64,
}

impl NestPlan {
    pub fn cells(&self) -> u64 {
        self.dims.iter().map(|&d| d as u64).product()
    }
}

fn bad(field: &str, msg: String) -> LbmError {
    LbmError::BadSetting {
        field: format!("nest.{field}"),
        msg,
    }
}

/// Size the fine lattice inside a coarse plan (`coarse_*`: the coarse lattice's grid, dims
/// and units; `yaw_rad`: building x_b from lattice x; `sample_steps`: coarse steps of the
/// sampling window; `u_max_mps`, `u_lattice`, `nu`, `les`: as the coarse lattice's).
#[allow(clippy::too_many_arguments)]
pub(crate) fn plan_nest(
    cfg: &NestConfig,
    coarse_grid: &Grid,
    coarse_dims: [usize; 3],
    coarse_units: &LatticeUnits,
    yaw_rad: f64,
    sample_steps: u64,
    wind_mps: f64,
    u_max_mps: f64,
    u_lattice: f64,
    nu_m2_s: f64,
    les: bool,
) -> Result<NestPlan, LbmError> {
    let dxf = cfg.lattice_spacing_m;
    if !(dxf.is_finite() && dxf > 0.0) {
        return Err(bad("lattice_spacing_m", format!("must be > 0, got {dxf}")));
    }
    let dxc = coarse_grid.dx_m;
    let rf = dxc / dxf;
    let r = rf.round();
    if !(r >= 2.0 && (rf - r).abs() <= 1e-6 * r) {
        return Err(bad(
            "lattice_spacing_m",
            format!(
                "{dxf} m must be the coarse lattice spacing ({dxc} m) divided by an integer ≥ 2 \
                 (e.g. {:.4} m or {:.4} m)",
                dxc / rf.floor().max(2.0),
                dxc / rf.ceil().max(2.0)
            ),
        ));
    }
    if cfg.tables.is_empty() {
        return Err(bad(
            "tables",
            "a nested lattice needs at least one table".into(),
        ));
    }
    let ts = cfg.spacing_m.unwrap_or(dxf);
    if !(ts.is_finite() && ts > 0.0) {
        return Err(bad("spacing_m", format!("must be > 0, got {ts}")));
    }
    if !(cfg.transient_flow_throughs.is_finite() && cfg.transient_flow_throughs >= 0.0) {
        return Err(bad(
            "transient_flow_throughs",
            format!("must be ≥ 0, got {}", cfg.transient_flow_throughs),
        ));
    }
    let margin = cfg.margin_m.unwrap_or((4.0 * dxf).max(2.0));
    if !(margin.is_finite() && margin >= 2.0 * dxf) {
        return Err(bad(
            "margin_m",
            format!(
                "must be at least two fine cells ({} m), got {margin}",
                2.0 * dxf
            ),
        ));
    }
    // tables and the union of their boxes in the lattice frame
    let (s, c) = yaw_rad.sin_cos();
    let mut lo = [f64::INFINITY; 3];
    let mut hi = [f64::NEG_INFINITY; 3];
    let mut tables = Vec::with_capacity(cfg.tables.len());
    for (k, t) in cfg.tables.iter().enumerate() {
        if t.name.is_empty()
            || !t
                .name
                .chars()
                .all(|ch| ch.is_ascii_alphanumeric() || ch == '_' || ch == '-')
        {
            return Err(bad(
                &format!("tables[{k}].name"),
                format!("`{}` must be letters, digits, `_` or `-`", t.name),
            ));
        }
        if cfg.tables[..k].iter().any(|o| o.name == t.name) {
            return Err(bad(
                &format!("tables[{k}].name"),
                format!("`{}` is used twice", t.name),
            ));
        }
        for a in 0..3 {
            if !(t.lo_b_m[a].is_finite() && t.hi_b_m[a].is_finite() && t.hi_b_m[a] > t.lo_b_m[a]) {
                return Err(bad(
                    &format!("tables[{k}]"),
                    format!(
                        "`{}`: axis {} runs from {} to {} m; it must be finite and increasing",
                        t.name,
                        ["x", "y", "z"][a],
                        t.lo_b_m[a],
                        t.hi_b_m[a]
                    ),
                ));
            }
        }
        let dims: [usize; 3] = std::array::from_fn(|a| {
            (((t.hi_b_m[a] - t.lo_b_m[a]) / ts - 1e-9).ceil() as usize + 1).max(2)
        });
        for &x in &[t.lo_b_m[0], t.hi_b_m[0]] {
            for &y in &[t.lo_b_m[1], t.hi_b_m[1]] {
                let p = [x * c - y * s, x * s + y * c];
                for a in 0..2 {
                    lo[a] = lo[a].min(p[a]);
                    hi[a] = hi[a].max(p[a]);
                }
            }
        }
        lo[2] = lo[2].min(t.lo_b_m[2]);
        hi[2] = hi[2].max(t.lo_b_m[2] + (dims[2] - 1) as f64 * ts);
        tables.push(NestTablePlan {
            name: t.name.clone(),
            origin_b_m: t.lo_b_m,
            spacing_m: ts,
            dims,
        });
    }
    if let Some((blo, bhi)) = cfg.box_b_m {
        for a in 0..3 {
            if !(blo[a].is_finite() && bhi[a].is_finite() && bhi[a] > blo[a]) {
                return Err(bad(
                    "box_b_m",
                    format!(
                        "axis {} runs from {} to {} m; it must be finite and increasing",
                        ["x", "y", "z"][a],
                        blo[a],
                        bhi[a]
                    ),
                ));
            }
        }
        for &x in &[blo[0], bhi[0]] {
            for &y in &[blo[1], bhi[1]] {
                let p = [x * c - y * s, x * s + y * c];
                for a in 0..2 {
                    lo[a] = lo[a].min(p[a]);
                    hi[a] = hi[a].max(p[a]);
                }
            }
        }
        lo[2] = lo[2].min(blo[2]);
        hi[2] = hi[2].max(bhi[2]);
    }
    // fine grid: cell faces on the coarse cell faces, a ghost layer outside the margin
    let mut origin = [0.0; 3];
    let mut dims = [0usize; 3];
    for a in 0..3 {
        let f0 = coarse_grid.origin_m[a] + 0.5 * dxc - 0.5 * dxf;
        let m = ((lo[a] - margin - f0) / dxf).floor() - 1.0;
        origin[a] = f0 + m * dxf;
        let n = ((hi[a] + margin - origin[a]) / dxf).ceil() + 2.0;
        if !(n.is_finite() && n < 1e6) {
            return Err(bad(
                "tables",
                format!("the fine box is too large ({n} cells)"),
            ));
        }
        dims[a] = n as usize;
        // inside the coarse lattice, two coarse cells from its boundary layer
        let c_lo = coarse_grid.origin_m[a] + 2.0 * dxc;
        let c_hi = coarse_grid.origin_m[a] + (coarse_dims[a] as f64 - 3.0) * dxc;
        let f_hi = origin[a] + (dims[a] - 1) as f64 * dxf;
        // the ground: a fine box may reach below it (cells there become solid)
        let below_ok = a == 2;
        if (!below_ok && origin[a] < c_lo) || f_hi > c_hi {
            return Err(bad(
                "tables",
                format!(
                    "the fine box ({:.1} … {:.1} m along lattice {}) is not inside the coarse \
                     domain ({:.1} … {:.1} m) by two coarse cells; shrink the tables or widen the \
                     domain",
                    origin[a],
                    f_hi,
                    ["x (downwind)", "y", "z"][a],
                    c_lo,
                    c_hi
                ),
            ));
        }
    }
    let units = LatticeUnits::from_physical(dxf, u_max_mps, u_lattice, nu_m2_s, les)?;
    let ratio = r as u64;
    debug_assert!((units.dt_s * r - coarse_units.dt_s).abs() < 1e-9 * coarse_units.dt_s);
    let length_m = (dims[0] - 2) as f64 * dxf;
    let transient_coarse_steps = coarse_units
        .steps(cfg.transient_flow_throughs * length_m / wind_mps)
        .max(1);
    let frame_interval_s = match cfg.frame_interval_s {
        Some(v) if !(v.is_finite() && v > 0.0) => {
            return Err(bad("frame_interval_s", format!("must be > 0, got {v}")));
        }
        Some(v) => v,
        None => 0.3,
    };
    let frame_every = units.steps(frame_interval_s).max(1);
    let window_fine = sample_steps * ratio;
    if cfg.frames as u64 * frame_every > window_fine {
        return Err(bad(
            "frames",
            format!(
                "{} frames every {} fine steps do not fit in the sampling window of {window_fine} \
                 fine steps; sample more flow-throughs or take fewer frames",
                cfg.frames, frame_every
            ),
        ));
    }
    let sample_every = (window_fine / 800).max(1);
    let cells: u64 = dims.iter().map(|&d| d as u64).product();
    let boundary: u64 = 2
        * (dims[0] as u64 * dims[1] as u64
            + dims[1] as u64 * dims[2] as u64
            + dims[0] as u64 * dims[2] as u64);
    let nodes: u64 = tables.iter().map(NestTablePlan::nodes).sum();
    let memory_bytes = Lattice::bytes_for(cells as usize)
        + cells * 16
        // every fine cell's coarse stencil, held until the first coarse field starts the flow
        + cells * std::mem::size_of::<Option<CoarseStencil>>() as u64
        + boundary * (8 * 4 + 8 * 4 + 8 + 19 * 4)
        + nodes * (6 * 8 + 8 * 4 + 8 * 4)
        + cfg.frames as u64 * nodes * 12;
    Ok(NestPlan {
        cfg: cfg.clone(),
        units,
        dims,
        grid: Grid {
            origin_m: origin,
            dx_m: dxf,
        },
        ratio,
        tables,
        transient_coarse_steps,
        sample_every,
        frame_every,
        memory_bytes,
    })
}

/// Trilinear weights over the coarse fluid cells around a point (renormalised; solid or
/// boundary cells take no part).
#[derive(Debug, Clone, Copy)]
struct CoarseStencil {
    idx: [u32; 8],
    w: [f32; 8],
}

fn stencil(coarse: &Lattice, grid: &Grid, p: [f64; 3]) -> Option<CoarseStencil> {
    let q = grid.cell_coords(p);
    let dims = [coarse.nx, coarse.ny, coarse.nz];
    let fl = q.map(f64::floor);
    if !(0..3).all(|a| fl[a] >= 0.0 && (fl[a] as usize) + 1 < dims[a]) {
        return None;
    }
    let f = [q[0] - fl[0], q[1] - fl[1], q[2] - fl[2]];
    let mut st = CoarseStencil {
        idx: [0; 8],
        w: [0.0; 8],
    };
    let mut total = 0.0;
    for k in 0..8 {
        let (di, dj, dk) = (k & 1, (k >> 1) & 1, (k >> 2) & 1);
        let i = coarse.idx(
            fl[0] as usize + di,
            fl[1] as usize + dj,
            fl[2] as usize + dk,
        );
        let w = (if di == 0 { 1.0 - f[0] } else { f[0] })
            * (if dj == 0 { 1.0 - f[1] } else { f[1] })
            * (if dk == 0 { 1.0 - f[2] } else { f[2] });
        st.idx[k] = i as u32;
        if coarse.kind(i) == flag::FLUID {
            st.w[k] = w as f32;
            total += w;
        }
    }
    if total <= 1e-6 {
        return None;
    }
    for w in &mut st.w {
        *w /= total as f32;
    }
    Some(st)
}

/// (ρ, u) of the coarse macroscopic field at a stencil.
#[inline]
fn eval(st: &CoarseStencil, mac: &[f32], n: usize) -> [f32; 4] {
    let mut out = [0f32; 4];
    for k in 0..8 {
        let w = st.w[k];
        if w == 0.0 {
            continue;
        }
        let i = st.idx[k] as usize;
        for a in 0..4 {
            out[a] += w * mac[a * n + i];
        }
    }
    out
}

/// The running fine lattice.
pub(crate) struct FineLevel {
    pub lat: Lattice,
    col: Collision,
    /// Boundary cells, their coarse stencils, and (ρ, u) at the previous and present coarse
    /// step.
    bc_cells: Vec<u32>,
    /// Each boundary cell's interior neighbour (one cell inwards along the outward normal;
    /// u32::MAX where that is not fluid).
    bc_inner: Vec<u32>,
    bc_stencil: Vec<Option<CoarseStencil>>,
    bc_prev: Vec<[f32; 4]>,
    bc_next: Vec<[f32; 4]>,
    /// The boundary cells' next populations.
    bc_buf: Vec<[f32; super::lattice::Q]>,
    pub accums: Vec<TableAccum>,
    mac: Vec<f32>,
    /// Fine steps taken, and the fine step at which sampling (and frames) start.
    pub steps: u64,
    sample_start: Option<u64>,
    frame_start: u64,
    /// Coarse stencils of every fine cell, until the first coarse field initialises the flow.
    init_from: Option<Vec<Option<CoarseStencil>>>,
}

/// Solid boxes of the bake (lattice frame) for the fine lattice.
pub(crate) fn build_fine(
    plan: &NestPlan,
    solids: &[StandingBox],
    coarse: &Lattice,
    coarse_grid: &Grid,
    yaw_rad: f64,
    smagorinsky_c: f64,
) -> FineLevel {
    let [nx, ny, nz] = plan.dims;
    let mut lat = Lattice::new(nx, ny, nz, Periodic([false; 3]));
    for z in 0..nz {
        for y in 0..ny {
            for x in 0..nx {
                let shell = x == 0 || y == 0 || z == 0 || x == nx - 1 || y == ny - 1 || z == nz - 1;
                let zc = plan.grid.centre(x, y, z)[2];
                let f = if zc < 0.0 {
                    flag::SOLID
                } else if shell {
                    flag::INFLOW
                } else {
                    flag::FLUID
                };
                lat.set_flag(x, y, z, f);
            }
        }
    }
    for b in solids {
        voxelise_box(&mut lat, &plan.grid, b, flag::SOLID);
    }
    lat.refresh_fast_flags();
    let mut bc_cells = Vec::new();
    let mut bc_inner = Vec::new();
    let mut bc_stencil = Vec::new();
    let mut init_stencils = Vec::with_capacity(lat.cells());
    for i in 0..lat.cells() {
        let [x, y, z] = lat.coords(i);
        let p = plan.grid.centre(x, y, z);
        let k = lat.kind(i);
        let st = if k == flag::FLUID || k == flag::INFLOW {
            stencil(coarse, coarse_grid, p)
        } else {
            None
        };
        if k == flag::INFLOW {
            let side = |v: usize, n: usize| -> i64 {
                if v == 0 {
                    -1
                } else if v == n - 1 {
                    1
                } else {
                    0
                }
            };
            let nrm = [side(x, nx), side(y, ny), side(z, nz)];
            let inner = [x as i64 - nrm[0], y as i64 - nrm[1], z as i64 - nrm[2]];
            let j = lat.idx(inner[0] as usize, inner[1] as usize, inner[2] as usize);
            bc_cells.push(i as u32);
            bc_inner.push(if lat.kind(j) == flag::FLUID {
                j as u32
            } else {
                u32::MAX
            });
            bc_stencil.push(st);
        }
        init_stencils.push(st);
    }
    let scale = plan.units.dx_m / plan.units.dt_s;
    let accums = plan
        .tables
        .iter()
        .map(|t| {
            TableAccum::new(
                Gather::new(&plan.grid, plan.dims, yaw_rad, scale, &t.grid()),
                plan.cfg.frames,
            )
        })
        .collect();
    let nb = bc_cells.len();
    let mut fine = FineLevel {
        lat,
        col: Collision {
            tau0: plan.units.tau0 as f32,
            smagorinsky_c: smagorinsky_c as f32,
            force: [0.0; 3],
            u_limit: 0.35,
        },
        bc_cells,
        bc_inner,
        bc_stencil,
        bc_prev: vec![[1.0, 0.0, 0.0, 0.0]; nb],
        bc_next: vec![[1.0, 0.0, 0.0, 0.0]; nb],
        bc_buf: vec![[0.0; super::lattice::Q]; nb],
        accums,
        mac: Vec::new(),
        steps: 0,
        sample_start: None,
        frame_start: 0,
        init_from: None,
    };
    fine.init_from = Some(init_stencils);
    fine
}

impl FineLevel {
    /// Set the boundary cells' populations for the next step from the coarse velocity at
    /// fraction `w` between the previous and the present coarse step, by non-equilibrium
    /// extrapolation from the interior neighbour (Guo, Zheng & Shi 2002): the equilibrium at
    /// the coarse velocity and the neighbour's density, plus the neighbour's non-equilibrium
    /// part (so the stress is continuous through the face). A boundary cell without a fluid
    /// neighbour takes the coarse equilibrium.
    ///
    /// Chosen against the alternatives by baking a small case both nested and with the fine
    /// spacing everywhere (the reference): imposing the coarse density where the flow leaves
    /// the box (a pressure face) made the roof's recirculation twice as tall as the
    /// reference's; plain coarse equilibria on the faces gave the same means as this within the
    /// sampling noise.
    fn apply_boundary(&mut self, w: f32) {
        use super::lattice::{Q, feq, moments_of};
        use rayon::prelude::*;
        let n = self.lat.cells();
        let src = &self.lat.f_src;
        let (cells, inner) = (&self.bc_cells, &self.bc_inner);
        let (prev, next) = (&self.bc_prev, &self.bc_next);
        // computed in parallel (each from its own neighbour), then written plane by plane
        self.bc_buf
            .par_iter_mut()
            .enumerate()
            .with_min_len(1024)
            .for_each(|(b, out)| {
                let (a, z) = (prev[b], next[b]);
                let v: [f32; 4] = std::array::from_fn(|k| a[k] + w * (z[k] - a[k]));
                let (rho_c, u_c) = (v[0], [v[1], v[2], v[3]]);
                if inner[b] == u32::MAX {
                    *out = std::array::from_fn(|i| feq(i, rho_c, u_c));
                    return;
                }
                let m = inner[b] as usize;
                let g: [f32; Q] = std::array::from_fn(|i| src[i * n + m]);
                let (rho_m, u_m) = moments_of(&g);
                // the coarse velocity with the neighbour's density and non-equilibrium part
                *out = std::array::from_fn(|i| feq(i, rho_m, u_c) + (g[i] - feq(i, rho_m, u_m)));
            });
        // only the source copy: the kernel reads boundary cells from it and never writes them,
        // and this runs before every step
        let dst = &mut self.lat.f_src;
        for i in 0..Q {
            let plane = &mut dst[i * n..(i + 1) * n];
            for (f, &c) in self.bc_buf.iter().zip(cells) {
                plane[c as usize] = f[i];
            }
        }
    }

    /// Take the coarse field of the coarse step just run (`mac`: its macroscopic planes).
    /// The first call initialises the fine flow from it; later calls run `ratio` fine steps
    /// from the previous coarse field to this one. `sampling`: whether the coarse lattice is
    /// in its sampling window (the fine one samples from the same moment, one coarse step
    /// behind).
    pub fn advance(
        &mut self,
        plan: &NestPlan,
        mac: &[f32],
        coarse_cells: usize,
        sampling: bool,
        window_fine_steps: u64,
    ) -> Result<(), LbmError> {
        let n = coarse_cells;
        for (o, st) in self.bc_next.iter_mut().zip(&self.bc_stencil) {
            *o = match st {
                Some(st) => eval(st, mac, n),
                None => [1.0, 0.0, 0.0, 0.0],
            };
        }
        if let Some(init) = self.init_from.take() {
            for (i, st) in init.iter().enumerate() {
                if let Some(st) = st {
                    let v = eval(st, mac, n);
                    self.lat.set_equilibrium(i, v[0], [v[1], v[2], v[3]]);
                }
            }
            std::mem::swap(&mut self.bc_prev, &mut self.bc_next);
            return Ok(());
        }
        if sampling && self.sample_start.is_none() {
            self.sample_start = Some(self.steps);
            self.frame_start =
                self.steps + window_fine_steps - plan.frame_every * plan.cfg.frames as u64;
        }
        let r = plan.ratio;
        for m in 0..r {
            let w = (m as f32 + 0.5) / r as f32;
            self.apply_boundary(w);
            let (stat, frame) = match self.sample_start {
                Some(s0) => {
                    let k = self.steps - s0;
                    let stat = k.is_multiple_of(plan.sample_every);
                    let frame = plan.cfg.frames > 0
                        && self.steps >= self.frame_start
                        && (self.steps - self.frame_start).is_multiple_of(plan.frame_every);
                    (stat, frame)
                }
                None => (false, false),
            };
            let want = stat || frame;
            self.lat
                .step(
                    &self.col,
                    self.steps,
                    if want { Some(&mut self.mac) } else { None },
                )
                .map_err(|e| LbmError::FineLattice(Box::new(e)))?;
            if want {
                for acc in &mut self.accums {
                    acc.take(&self.mac, stat, frame);
                }
            }
            self.steps += 1;
        }
        std::mem::swap(&mut self.bc_prev, &mut self.bc_next);
        Ok(())
    }
}
