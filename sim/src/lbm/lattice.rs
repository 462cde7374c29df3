//! D3Q19 lattice: velocity set, weights, cell flags and the population storage.
//!
//! Storage is structure-of-arrays, `f32`: direction `i` of cell `idx` lives at `i·n + idx`,
//! `idx = x + nx·(y + ny·z)`, so each direction streams contiguously along x. Two copies
//! (source and destination) are swapped after every step (pull scheme: each cell gathers its
//! incoming populations, collides, and writes its own cell only, so rows run in parallel).

#![allow(clippy::needless_range_loop)] // index loops mirror the lattice formulas

/// Number of discrete velocities.
pub const Q: usize = 19;

/// Discrete velocities: rest, 6 axis neighbours, 12 edge diagonals.
pub const C: [[i32; 3]; Q] = [
    [0, 0, 0],
    [1, 0, 0],
    [-1, 0, 0],
    [0, 1, 0],
    [0, -1, 0],
    [0, 0, 1],
    [0, 0, -1],
    [1, 1, 0],
    [-1, -1, 0],
    [1, -1, 0],
    [-1, 1, 0],
    [1, 0, 1],
    [-1, 0, -1],
    [1, 0, -1],
    [-1, 0, 1],
    [0, 1, 1],
    [0, -1, -1],
    [0, 1, -1],
    [0, -1, 1],
];

/// Index of the opposite velocity.
pub const OPP: [usize; Q] = [
    0, 2, 1, 4, 3, 6, 5, 8, 7, 10, 9, 12, 11, 14, 13, 16, 15, 18, 17,
];

const W0: f32 = 1.0 / 3.0;
const W1: f32 = 1.0 / 18.0;
const W2: f32 = 1.0 / 36.0;
/// Lattice weights.
pub const W: [f32; Q] = [
    W0, W1, W1, W1, W1, W1, W1, W2, W2, W2, W2, W2, W2, W2, W2, W2, W2, W2, W2,
];

/// Index of the velocity `c`, if it is one of the set.
pub fn dir_index(c: [i32; 3]) -> Option<usize> {
    C.iter().position(|&d| d == c)
}

/// Cell kinds (low 3 bits of a flag byte).
pub mod flag {
    /// Fluid: collides and streams.
    pub const FLUID: u8 = 0;
    /// No-slip wall (half-way bounce-back).
    pub const SOLID: u8 = 1;
    /// Fixed equilibrium populations at a prescribed velocity (velocity inlet).
    pub const INFLOW: u8 = 2;
    /// Pressure outlet (ρ = 1): equilibrium at the upstream neighbour's velocity plus its
    /// non-equilibrium part (Guo, Zheng & Shi 2002 extrapolation), upstream = −x.
    pub const OUTFLOW: u8 = 3;
    /// Free-slip wall (specular reflection); the axes to mirror are in [`SLIP_X`]… bits.
    pub const SLIP: u8 = 4;
    /// Moving no-slip wall at the lattice's lid velocity (Ladd's bounce-back).
    pub const LID: u8 = 5;
    /// No-slip wall whose momentum exchange is summed (drag of an obstacle).
    pub const SOLID_MEASURED: u8 = 6;
    pub const KIND_MASK: u8 = 0x07;
    pub const SLIP_X: u8 = 0x10;
    pub const SLIP_Y: u8 = 0x20;
    pub const SLIP_Z: u8 = 0x40;
    /// Set on fluid cells whose 18 neighbours are all plain (fluid, inflow, outflow) and that
    /// need no x wrap: they take the vectorised path.
    pub const FAST: u8 = 0x80;

    /// Whether a neighbour of this kind supplies its populations unchanged.
    #[inline]
    pub fn plain(f: u8) -> bool {
        matches!(f & KIND_MASK, FLUID | INFLOW | OUTFLOW)
    }
}

/// Which faces wrap around (periodic) along x, y, z.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Periodic(pub [bool; 3]);

/// Second-order equilibrium `f_i^eq(ρ, u)`.
#[inline(always)]
pub fn feq(i: usize, rho: f32, u: [f32; 3]) -> f32 {
    let c = C[i];
    let cu = c[0] as f32 * u[0] + c[1] as f32 * u[1] + c[2] as f32 * u[2];
    let u2 = u[0] * u[0] + u[1] * u[1] + u[2] * u[2];
    W[i] * rho * (1.0 + 3.0 * cu + 4.5 * cu * cu - 1.5 * u2)
}

/// Density and velocity of one cell's populations.
#[inline]
pub fn moments_of(g: &[f32; Q]) -> (f32, [f32; 3]) {
    let mut rho = 0f32;
    let mut j = [0f32; 3];
    for (i, &v) in g.iter().enumerate() {
        rho += v;
        for a in 0..3 {
            j[a] += C[i][a] as f32 * v;
        }
    }
    (rho, j.map(|x| x / rho))
}

/// The populations and flags of a box of cells.
#[derive(Debug)]
pub struct Lattice {
    pub nx: usize,
    pub ny: usize,
    pub nz: usize,
    pub flags: Vec<u8>,
    /// Source populations (post-collision of the last step), SoA.
    pub(crate) f_src: Vec<f32>,
    pub(crate) f_dst: Vec<f32>,
    pub periodic: Periodic,
    /// Velocity of [`flag::LID`] walls, lattice units.
    pub lid_velocity: [f32; 3],
    /// Wall distance fractions `q ∈ (0, 1]` of fluid→solid links (`i·n + cell`, NaN where
    /// none) for curved walls: interpolated bounce-back (Bouzidi, Firdaouss & Lallemand 2001)
    /// instead of half-way bounce-back.
    pub link_q: Option<Vec<f32>>,
    /// Boundary links and fluid runs of the production kernel, from the flags.
    pub(crate) links: super::links::Links,
}

impl Lattice {
    /// Bytes a lattice of `cells` cells needs (two population copies plus flags; the boundary
    /// links are small next to them).
    pub fn bytes_for(cells: usize) -> u64 {
        cells as u64 * (2 * Q as u64 * 4 + 1)
    }

    /// An all-fluid lattice at rest (ρ = 1). Call [`Self::refresh_fast_flags`] after editing
    /// flags.
    pub fn new(nx: usize, ny: usize, nz: usize, periodic: Periodic) -> Self {
        let n = nx * ny * nz;
        let mut f = vec![0f32; Q * n];
        for i in 0..Q {
            f[i * n..(i + 1) * n].fill(W[i]);
        }
        let mut l = Self {
            nx,
            ny,
            nz,
            flags: vec![flag::FLUID; n],
            f_dst: f.clone(),
            f_src: f,
            periodic,
            lid_velocity: [0.0; 3],
            link_q: None,
            links: Default::default(),
        };
        l.refresh_fast_flags();
        l
    }

    pub fn cells(&self) -> usize {
        self.nx * self.ny * self.nz
    }

    #[inline]
    pub fn idx(&self, x: usize, y: usize, z: usize) -> usize {
        x + self.nx * (y + self.ny * z)
    }

    pub fn coords(&self, idx: usize) -> [usize; 3] {
        [
            idx % self.nx,
            (idx / self.nx) % self.ny,
            idx / (self.nx * self.ny),
        ]
    }

    /// Neighbour coordinate along an axis with wrap-around (the caller's boundary layers keep
    /// non-periodic axes from wrapping into fluid).
    #[inline]
    pub fn wrap(n: usize, x: usize, d: i32) -> usize {
        ((x + n) as i64 + d as i64) as usize % n
    }

    pub fn kind(&self, idx: usize) -> u8 {
        self.flags[idx] & flag::KIND_MASK
    }

    pub fn set_flag(&mut self, x: usize, y: usize, z: usize, f: u8) {
        let i = self.idx(x, y, z);
        self.flags[i] = f;
    }

    /// Recompute what the kernels derive from the flags (the boundary links and fluid runs,
    /// and the [`flag::FAST`] bits of the reference kernel). Call after editing flags.
    pub fn refresh_fast_flags(&mut self) {
        let (nx, ny, nz) = (self.nx, self.ny, self.nz);
        for z in 0..nz {
            for y in 0..ny {
                for x in 0..nx {
                    let i = self.idx(x, y, z);
                    let kind = self.flags[i] & !flag::FAST;
                    let mut fast = kind == flag::FLUID && x >= 1 && x + 1 < nx;
                    if fast {
                        for c in &C[1..] {
                            let j = self.idx(
                                Self::wrap(nx, x, -c[0]),
                                Self::wrap(ny, y, -c[1]),
                                Self::wrap(nz, z, -c[2]),
                            );
                            if !flag::plain(self.flags[j]) {
                                fast = false;
                                break;
                            }
                        }
                    }
                    self.flags[i] = if fast { kind | flag::FAST } else { kind };
                }
            }
        }
        self.links = super::links::build(self);
    }

    /// Set the populations of one cell (both copies) to equilibrium.
    pub fn set_equilibrium(&mut self, idx: usize, rho: f32, u: [f32; 3]) {
        let n = self.cells();
        for i in 0..Q {
            let v = feq(i, rho, u);
            self.f_src[i * n + idx] = v;
            self.f_dst[i * n + idx] = v;
        }
    }

    /// Density and velocity of a cell from its current (post-collision) populations.
    pub fn moments(&self, idx: usize) -> (f32, [f32; 3]) {
        let n = self.cells();
        moments_of(&std::array::from_fn(|i| self.f_src[i * n + idx]))
    }

    /// Total mass of the fluid cells.
    pub fn fluid_mass(&self) -> f64 {
        let n = self.cells();
        (0..n)
            .filter(|&c| self.kind(c) == flag::FLUID)
            .map(|c| (0..Q).map(|i| self.f_src[i * n + c] as f64).sum::<f64>())
            .sum()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn velocity_set_is_consistent() {
        // isotropy conditions of D3Q19 (Qian, d'Humières & Lallemand 1992):
        // Σw = 1, Σw c_a c_b = δ_ab/3, Σw c_a = 0
        let sw: f64 = W.iter().map(|&w| w as f64).sum();
        assert!((sw - 1.0).abs() < 1e-6);
        for a in 0..3 {
            let s1: f64 = (0..Q).map(|i| W[i] as f64 * C[i][a] as f64).sum();
            assert!(s1.abs() < 1e-7);
            for b in 0..3 {
                let s2: f64 = (0..Q)
                    .map(|i| W[i] as f64 * (C[i][a] * C[i][b]) as f64)
                    .sum();
                let e = if a == b { 1.0 / 3.0 } else { 0.0 };
                assert!((s2 - e).abs() < 1e-6);
            }
        }
        for i in 0..Q {
            let o = C[OPP[i]];
            assert_eq!([-C[i][0], -C[i][1], -C[i][2]], o);
            assert_eq!(dir_index(C[i]), Some(i));
        }
    }
}
