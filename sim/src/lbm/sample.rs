//! Sampling a lattice's velocity onto the nodes of an airwake table (building frame): a
//! precomputed trilinear gather, and the running mean / RMS / frames of one table.

#![allow(clippy::needless_range_loop)] // index loops mirror the lattice formulas

use super::voxel::Grid;

/// Precomputed trilinear gather of the lattice velocity at the table nodes.
pub(crate) struct Gather {
    /// Lower corner cell index per node (u32::MAX: outside the lattice).
    base: Vec<u32>,
    /// Fractions along x, y, z per node.
    frac: Vec<[f32; 3]>,
    dims: [usize; 3],
    /// Lattice → building frame turn (sin, cos of −yaw applied to velocities).
    yaw_sin_cos: (f32, f32),
    /// Lattice velocity → m/s.
    scale: f32,
}

/// A table's node grid in the building frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct TableGrid {
    pub origin_b_m: [f64; 3],
    pub spacing_m: f64,
    pub dims: [usize; 3],
}

impl TableGrid {
    pub fn nodes(&self) -> usize {
        self.dims.iter().product()
    }
}

impl Gather {
    /// `grid`/`dims`: the lattice; `yaw_rad`: turn of the building's x_b from the lattice x
    /// (counter-clockwise); `scale_mps`: lattice velocity unit in m/s.
    pub fn new(grid: &Grid, dims: [usize; 3], yaw_rad: f64, scale_mps: f64, t: &TableGrid) -> Self {
        let [tnx, tny, tnz] = t.dims;
        let [nx, ny, _] = dims;
        let (s, c) = yaw_rad.sin_cos();
        let n = tnx * tny * tnz;
        let mut base = Vec::with_capacity(n);
        let mut frac = Vec::with_capacity(n);
        for k in 0..tnz {
            for j in 0..tny {
                for i in 0..tnx {
                    let pb = [
                        t.origin_b_m[0] + i as f64 * t.spacing_m,
                        t.origin_b_m[1] + j as f64 * t.spacing_m,
                        t.origin_b_m[2] + k as f64 * t.spacing_m,
                    ];
                    // building frame → lattice frame: turn by yaw
                    let pl = [pb[0] * c - pb[1] * s, pb[0] * s + pb[1] * c, pb[2]];
                    let q = grid.cell_coords(pl);
                    let fl = q.map(f64::floor);
                    let ok = (0..3).all(|a| fl[a] >= 0.0 && (fl[a] as usize) + 1 < dims[a]);
                    if ok {
                        let (bi, bj, bk) = (fl[0] as usize, fl[1] as usize, fl[2] as usize);
                        base.push((bi + nx * (bj + ny * bk)) as u32);
                        frac.push([
                            (q[0] - fl[0]) as f32,
                            (q[1] - fl[1]) as f32,
                            (q[2] - fl[2]) as f32,
                        ]);
                    } else {
                        base.push(u32::MAX);
                        frac.push([0.0; 3]);
                    }
                }
            }
        }
        Self {
            base,
            frac,
            dims,
            yaw_sin_cos: (yaw_rad.sin() as f32, yaw_rad.cos() as f32),
            scale: scale_mps as f32,
        }
    }

    pub fn nodes(&self) -> usize {
        self.base.len()
    }

    /// Velocities at the table nodes in the building frame, m/s, from the macroscopic field
    /// (`4·n` floats: ρ, u_x, u_y, u_z planes).
    pub fn velocities(&self, mac: &[f32], out: &mut [[f32; 3]]) {
        use rayon::prelude::*;
        let [nx, ny, nz] = self.dims;
        let n = nx * ny * nz;
        let scale = self.scale;
        let (s, c) = self.yaw_sin_cos;
        out.par_iter_mut()
            .zip(self.base.par_iter().zip(self.frac.par_iter()))
            .for_each(|(o, (&b, f))| {
                if b == u32::MAX {
                    *o = [0.0; 3];
                    return;
                }
                let b = b as usize;
                let mut v = [0f32; 3];
                for dk in 0..2 {
                    let wz = if dk == 0 { 1.0 - f[2] } else { f[2] };
                    for dj in 0..2 {
                        let wy = if dj == 0 { 1.0 - f[1] } else { f[1] };
                        for di in 0..2 {
                            let wx = if di == 0 { 1.0 - f[0] } else { f[0] };
                            let idx = b + di + nx * (dj + ny * dk);
                            let w = wx * wy * wz;
                            for a in 0..3 {
                                v[a] += w * mac[(a + 1) * n + idx];
                            }
                        }
                    }
                }
                // lattice frame → building frame: turn by −yaw
                *o = [
                    scale * (v[0] * c + v[1] * s),
                    scale * (-v[0] * s + v[1] * c),
                    scale * v[2],
                ];
            });
    }
}

/// Running statistics and frames of one table.
pub(crate) struct TableAccum {
    pub gather: Gather,
    vel: Vec<[f32; 3]>,
    sum: Vec<[f64; 3]>,
    sum2: Vec<[f64; 3]>,
    frames: Vec<f32>,
    frames_wanted: usize,
    pub samples: u64,
}

impl TableAccum {
    pub fn new(gather: Gather, frames_wanted: usize) -> Self {
        let n = gather.nodes();
        Self {
            gather,
            vel: vec![[0.0; 3]; n],
            sum: vec![[0.0; 3]; n],
            sum2: vec![[0.0; 3]; n],
            frames: Vec::with_capacity(frames_wanted * n * 3),
            frames_wanted,
            samples: 0,
        }
    }

    pub fn frames_full(&self) -> bool {
        self.frames.len() >= self.frames_wanted * self.gather.nodes() * 3
    }

    /// Gather the present field and add it to the statistics and/or the frames.
    pub fn take(&mut self, mac: &[f32], stat: bool, frame: bool) {
        if !(stat || frame) {
            return;
        }
        self.gather.velocities(mac, &mut self.vel);
        if stat {
            self.samples += 1;
            for ((v, a), b) in self.vel.iter().zip(&mut self.sum).zip(&mut self.sum2) {
                for c in 0..3 {
                    let x = v[c] as f64;
                    a[c] += x;
                    b[c] += x * x;
                }
            }
        }
        if frame && !self.frames_full() {
            self.frames
                .extend(self.vel.iter().flat_map(|v| v.iter().copied()));
        }
    }

    /// Mean, RMS (both `[node][component]` flattened) and the frames taken.
    pub fn finish(self) -> (Vec<f32>, Vec<f32>, Vec<f32>) {
        let ns = self.samples.max(1) as f64;
        let n = self.sum.len();
        let mut mean = Vec::with_capacity(n * 3);
        let mut rms = Vec::with_capacity(n * 3);
        for (a, b) in self.sum.iter().zip(&self.sum2) {
            for c in 0..3 {
                let m = a[c] / ns;
                mean.push(m as f32);
                rms.push((b[c] / ns - m * m).max(0.0).sqrt() as f32);
            }
        }
        (mean, rms, self.frames)
    }
}
