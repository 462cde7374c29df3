//! The production fused stream-collide step (pull scheme, two population copies A/B).
//!
//! Every fluid cell gathers its 19 incoming populations as if all its neighbours were plain
//! fluid: population `i` of the cells `x0..x0+L` of a row comes from one contiguous slice of
//! the source copy, so the bulk has no per-cell branch on the cell kind and no flag reads. The
//! few populations that do not stream that way (walls, free-slip mirrors, the x wrap) are the
//! precomputed boundary links of [`super::links`]; they overwrite the gathered values before
//! the collision. Collision: [`super::collide`] (regularised BGK + Smagorinsky, Guo forcing),
//! `L` cells at a time (16 lanes with AVX-512, 8 with AVX2, detected at run time).
//!
//! Boundary rules (as in the readable per-cell reference kernel kept for the tests): half-way
//! bounce-back, interpolated bounce-back where wall distances are known (Bouzidi, Firdaouss &
//! Lallemand 2001), Ladd moving walls, specular free-slip walls, velocity inlet cells held at
//! their equilibrium, and a pressure outlet (equilibrium at ρ = 1 and the upstream velocity
//! plus the upstream non-equilibrium part).
//!
//! Rows (fixed y, z) run in parallel with rayon, each thread a contiguous block of rows.

#![allow(clippy::needless_range_loop)] // index loops mirror the lattice formulas

use super::LbmError;
use super::collide::{Consts, collide};
use super::lattice::{C, Lattice, OPP, Q, W, feq, flag, moments_of};
use super::links::{Link, Links, kind};
use rayon::prelude::*;

/// Collision and body-force parameters, lattice units.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Collision {
    /// Molecular relaxation time τ0 = 3ν + 1/2 (> 1/2).
    pub tau0: f32,
    /// Smagorinsky constant C_s (0: no subgrid model).
    pub smagorinsky_c: f32,
    /// Body force density, lattice units (Guo forcing; zero: off).
    pub force: [f32; 3],
    /// A cell whose |u| exceeds this (or that holds a NaN) stops the run as unstable.
    pub u_limit: f32,
}

impl Collision {
    pub fn bgk(tau0: f32) -> Self {
        Self {
            tau0,
            smagorinsky_c: 0.0,
            force: [0.0; 3],
            u_limit: 0.4,
        }
    }
}

/// What a step measured.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct StepOut {
    /// Momentum exchanged with [`flag::SOLID_MEASURED`] walls this step = force on them,
    /// lattice units.
    pub force_on_measured: [f64; 3],
}

#[derive(Clone, Copy, Default)]
struct RowOut {
    bad: bool,
    force: [f64; 3],
}

/// Raw pointer shared by the row tasks. Each task writes only the cells of its own rows, so
/// writes never overlap.
#[derive(Clone, Copy)]
struct SyncPtr(*mut f32);
unsafe impl Send for SyncPtr {}
unsafe impl Sync for SyncPtr {}

struct Ctx<'a> {
    nx: usize,
    ny: usize,
    nz: usize,
    n: usize,
    src: &'a [f32],
    dst: SyncPtr,
    mac: SyncPtr,
    k: Consts,
    lid: [f32; 3],
    link_q: Option<&'a [f32]>,
    links: &'a Links,
}

/// No-slip wall link: half-way bounce-back, or interpolated where a wall distance is known.
#[inline]
fn wall_value(ctx: &Ctx, i: usize, me: usize, far: usize, bounce: f32) -> f32 {
    let Some(lq) = ctx.link_q else {
        return bounce;
    };
    let q = lq[i * ctx.n + me];
    if !q.is_finite() {
        bounce
    } else if q < 0.5 {
        if far != usize::MAX {
            2.0 * q * bounce + (1.0 - 2.0 * q) * ctx.src[OPP[i] * ctx.n + far]
        } else {
            bounce
        }
    } else {
        (bounce + (2.0 * q - 1.0) * ctx.src[i * ctx.n + me]) / (2.0 * q)
    }
}

/// The incoming population of one boundary link of cell `me`; the momentum exchanged with a
/// measured wall is added to `out` when `count`.
#[inline(never)]
fn link_value(ctx: &Ctx, l: &Link, me: usize, out: &mut RowOut, count: bool) -> f32 {
    let i = l.dir as usize;
    let bounce = ctx.src[OPP[i] * ctx.n + me];
    match l.kind {
        kind::COPY => ctx.src[l.aux],
        kind::WALL => wall_value(ctx, i, me, l.aux, bounce),
        kind::WALL_MEASURED => {
            let v = wall_value(ctx, i, me, l.aux, bounce);
            if count {
                for a in 0..3 {
                    out.force[a] -= (bounce + v) as f64 * C[i][a] as f64;
                }
            }
            v
        }
        kind::LID => {
            let c = C[i];
            let cu = c[0] as f32 * ctx.lid[0] + c[1] as f32 * ctx.lid[1] + c[2] as f32 * ctx.lid[2];
            bounce + 6.0 * W[i] * cu
        }
        _ => bounce,
    }
}

/// Floats ahead of the current chunk that [`prefetch_ahead`] asks the caches for.
const PREFETCH_AHEAD: usize = 64;

/// Software prefetch of the 19 source streams and the 19 destination streams
/// [`PREFETCH_AHEAD`] floats ahead (one cache line each per 16-cell chunk): the hardware
/// prefetchers track fewer streams than the 38 a D3Q19 A/B step runs, and the collision of
/// one chunk is long enough to fill the out-of-order window while its loads miss. Past the
/// end of a row this fetches the next row of the same block, which is what comes next.
#[inline(always)]
fn prefetch_ahead(ctx: &Ctx, base: &[usize; Q], row0: usize, x0: usize) {
    #[cfg(target_arch = "x86_64")]
    {
        use std::arch::x86_64::{_MM_HINT_ET0, _MM_HINT_T0, _mm_prefetch};
        let src = ctx.src.as_ptr();
        for i in 0..Q {
            // prefetches never fault; the addresses are only formed with wrapping arithmetic
            let s = src.wrapping_add(base[i] + x0 + PREFETCH_AHEAD);
            let d = ctx
                .dst
                .0
                .wrapping_add(i * ctx.n + row0 + x0 + PREFETCH_AHEAD);
            // SAFETY: a prefetch is a hint that does not access memory architecturally
            unsafe {
                _mm_prefetch::<_MM_HINT_T0>(s.cast());
                _mm_prefetch::<_MM_HINT_ET0>(d.cast_const().cast());
            }
        }
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        let _ = (ctx, base, row0, x0);
    }
}

/// Stream, fix the links and collide the `LN` cells `x0..x0 + LN` of row `r` (all fluid).
/// Links at `x < fresh` were already counted by an overlapping chunk.
///
/// # Safety
/// As [`row_impl`].
#[inline(always)]
unsafe fn chunk<const LN: usize, const FORCE: bool, const MACRO: bool>(
    ctx: &Ctx,
    base: &[usize; Q],
    row0: usize,
    links: &[Link],
    x0: usize,
    fresh: usize,
    out: &mut RowOut,
) {
    if LN > 1 {
        prefetch_ahead(ctx, base, row0, x0);
    }
    let mut f = [[0f32; LN]; Q];
    for i in 0..Q {
        let s = base[i] + x0;
        f[i].copy_from_slice(&ctx.src[s..s + LN]);
    }
    let first = links.partition_point(|l| (l.x as usize) < x0);
    for l in &links[first..] {
        let x = l.x as usize;
        if x >= x0 + LN {
            break;
        }
        f[l.dir as usize][x - x0] = if l.kind == kind::COPY {
            ctx.src[l.aux]
        } else {
            link_value(ctx, l, row0 + x, out, x >= fresh)
        };
    }
    let mut mac = [[0f32; LN]; 4];
    out.bad |= collide::<LN, FORCE, MACRO>(&mut f, &ctx.k, &mut mac);
    let n = ctx.n;
    for (i, fi) in f.iter().enumerate() {
        // SAFETY: row-disjoint writes (see the contract of `row_impl`)
        unsafe { std::ptr::copy_nonoverlapping(fi.as_ptr(), ctx.dst.0.add(i * n + row0 + x0), LN) };
    }
    if MACRO {
        for (a, m) in mac.iter().enumerate() {
            // SAFETY: as above, macro buffer of 4·n floats
            unsafe {
                std::ptr::copy_nonoverlapping(m.as_ptr(), ctx.mac.0.add(a * n + row0 + x0), LN)
            };
        }
    }
}

/// Process one row `r = y + ny·z`: its fluid runs in chunks of `L` cells (the last chunk of a
/// run overlaps the previous one; a run shorter than `L` goes cell by cell).
///
/// # Safety
/// `ctx.dst` (and `ctx.mac` when `MACRO`) must point to buffers of `Q·n` (`4·n`) floats that
/// no other task writes in row `r`.
#[inline(always)]
unsafe fn row_impl<const L: usize, const FORCE: bool, const MACRO: bool>(
    ctx: &Ctx,
    r: usize,
) -> RowOut {
    let (nx, ny, nz, n) = (ctx.nx, ctx.ny, ctx.nz, ctx.n);
    let y = r % ny;
    let z = r / ny;
    let row0 = r * nx;
    // base[i] + x = source of population i arriving at cell x of this row, ignoring the x
    // wrap (x − c_x stays inside the population array; wrapped links are fixed up)
    let mut base = [0usize; Q];
    for i in 0..Q {
        let ys = Lattice::wrap(ny, y, -C[i][1]);
        let zs = Lattice::wrap(nz, z, -C[i][2]);
        base[i] = (i * n + (ys + ny * zs) * nx).wrapping_add_signed(-(C[i][0] as isize));
    }
    let links = ctx.links.row(r);
    let mut out = RowOut::default();
    for &(xa, xb) in ctx.links.runs(r) {
        let (xa, xb) = (xa as usize, xb as usize);
        if xb - xa >= L {
            let mut x = xa;
            while x < xb {
                let x0 = x.min(xb - L);
                // SAFETY: forwarded contract
                unsafe { chunk::<L, FORCE, MACRO>(ctx, &base, row0, links, x0, x, &mut out) };
                x = x0 + L;
            }
        } else {
            for x in xa..xb {
                // SAFETY: forwarded contract
                unsafe { chunk::<1, FORCE, MACRO>(ctx, &base, row0, links, x, x, &mut out) };
            }
        }
    }
    out
}

macro_rules! row_fns {
    ($generic:ident, $avx2:ident, $avx512:ident, $force:expr, $mac:expr) => {
        fn $generic(ctx: &Ctx, r: usize) -> RowOut {
            // SAFETY: called once per row per step (row-disjoint writes)
            unsafe { row_impl::<4, $force, $mac>(ctx, r) }
        }
        #[cfg(target_arch = "x86_64")]
        #[target_feature(enable = "avx2,fma")]
        unsafe fn $avx2(ctx: &Ctx, r: usize) -> RowOut {
            // SAFETY: as above; the caller checked the CPU features
            unsafe { row_impl::<8, $force, $mac>(ctx, r) }
        }
        #[cfg(target_arch = "x86_64")]
        #[target_feature(enable = "avx512f,avx2,fma")]
        unsafe fn $avx512(ctx: &Ctx, r: usize) -> RowOut {
            // SAFETY: as above; the caller checked the CPU features
            unsafe { row_impl::<16, $force, $mac>(ctx, r) }
        }
    };
}
row_fns!(row_p, row_p_avx2, row_p_avx512, false, false);
row_fns!(row_f, row_f_avx2, row_f_avx512, true, false);
row_fns!(row_pm, row_pm_avx2, row_pm_avx512, false, true);
row_fns!(row_fm, row_fm_avx2, row_fm_avx512, true, true);

/// Vector width the CPU supports: 2 = AVX-512, 1 = AVX2 + FMA, 0 = baseline.
fn simd_level() -> u8 {
    #[cfg(target_arch = "x86_64")]
    {
        static LEVEL: std::sync::OnceLock<u8> = std::sync::OnceLock::new();
        *LEVEL.get_or_init(|| {
            if std::env::var_os("VOLTWAKE_LBM_NO_AVX512").is_none()
                && std::arch::is_x86_feature_detected!("avx512f")
                && std::arch::is_x86_feature_detected!("avx2")
                && std::arch::is_x86_feature_detected!("fma")
            {
                2
            } else if std::arch::is_x86_feature_detected!("avx2")
                && std::arch::is_x86_feature_detected!("fma")
            {
                1
            } else {
                0
            }
        })
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        0
    }
}

fn run_row(ctx: &Ctx, r: usize, force: bool, mac: bool, level: u8) -> RowOut {
    #[cfg(target_arch = "x86_64")]
    if level == 2 {
        // SAFETY: CPU features checked at run time; row-disjoint writes
        return unsafe {
            match (force, mac) {
                (false, false) => row_p_avx512(ctx, r),
                (true, false) => row_f_avx512(ctx, r),
                (false, true) => row_pm_avx512(ctx, r),
                (true, true) => row_fm_avx512(ctx, r),
            }
        };
    } else if level == 1 {
        // SAFETY: as above
        return unsafe {
            match (force, mac) {
                (false, false) => row_p_avx2(ctx, r),
                (true, false) => row_f_avx2(ctx, r),
                (false, true) => row_pm_avx2(ctx, r),
                (true, true) => row_fm_avx2(ctx, r),
            }
        };
    }
    let _ = level;
    match (force, mac) {
        (false, false) => row_p(ctx, r),
        (true, false) => row_f(ctx, r),
        (false, true) => row_pm(ctx, r),
        (true, true) => row_fm(ctx, r),
    }
}

impl Lattice {
    /// One time step. With `macro_out` (resized to `4·n`: ρ, u_x, u_y, u_z planes) the
    /// pre-collision density and velocity of every fluid cell are stored too.
    ///
    /// The boundary links are those of the last [`Lattice::refresh_fast_flags`] (call it after
    /// editing flags); wall distances and the lid velocity are read every step.
    pub fn step(
        &mut self,
        col: &Collision,
        step_index: u64,
        macro_out: Option<&mut Vec<f32>>,
    ) -> Result<StepOut, LbmError> {
        let n = self.cells();
        let want_mac = macro_out.is_some();
        let mac_ptr = match macro_out {
            Some(m) => {
                m.resize(4 * n, 0.0);
                SyncPtr(m.as_mut_ptr())
            }
            None => SyncPtr(std::ptr::null_mut()),
        };
        let force = col.force != [0.0; 3];
        let level = simd_level();
        let rows = self.ny * self.nz;
        let outs: Vec<RowOut> = {
            let ctx = Ctx {
                nx: self.nx,
                ny: self.ny,
                nz: self.nz,
                n,
                src: &self.f_src,
                dst: SyncPtr(self.f_dst.as_mut_ptr()),
                mac: mac_ptr,
                k: Consts::new(col),
                lid: self.lid_velocity,
                link_q: self.link_q.as_deref(),
                links: &self.links,
            };
            let min_len = (4096 / self.nx.max(1)).max(1);
            (0..rows)
                .into_par_iter()
                .with_min_len(min_len)
                .map(|r| run_row(&ctx, r, force, want_mac, level))
                .collect()
        };
        self.outflow_pass();
        std::mem::swap(&mut self.f_src, &mut self.f_dst);
        let mut so = StepOut::default();
        let mut any_bad = false;
        for o in &outs {
            any_bad |= o.bad;
            for a in 0..3 {
                so.force_on_measured[a] += o.force[a];
            }
        }
        if any_bad {
            return Err(self.locate_instability(col, step_index));
        }
        Ok(so)
    }

    /// Pressure outlet: for each outflow cell, equilibrium at ρ = 1 and the velocity of its
    /// −x neighbour, plus that neighbour's non-equilibrium part.
    fn outflow_pass(&mut self) {
        let n = self.cells();
        for &(o, up) in &self.links.outflow {
            let g: [f32; Q] = std::array::from_fn(|i| self.f_dst[i * n + up]);
            let (rho, u) = moments_of(&g);
            for (i, gi) in g.iter().enumerate() {
                self.f_dst[i * n + o] = feq(i, 1.0, u) + (gi - feq(i, rho, u));
            }
        }
    }

    /// Find the first fluid cell that is non-finite or too fast.
    pub(crate) fn locate_instability(&self, col: &Collision, step: u64) -> LbmError {
        let n = self.cells();
        for c in 0..n {
            if self.kind(c) != flag::FLUID {
                continue;
            }
            let (rho, u) = self.moments(c);
            let s = (u[0] * u[0] + u[1] * u[1] + u[2] * u[2]).sqrt();
            if !(rho.is_finite() && s.is_finite() && s <= col.u_limit) {
                return LbmError::Unstable {
                    step,
                    cell: self.coords(c),
                    rho,
                    speed: s,
                    limit: col.u_limit,
                };
            }
        }
        LbmError::Unstable {
            step,
            cell: [0, 0, 0],
            rho: f32::NAN,
            speed: f32::NAN,
            limit: col.u_limit,
        }
    }
}
