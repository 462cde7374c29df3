//! Lattice-Boltzmann solver (D3Q19) that bakes airwake tables. Offline only: never inside a
//! flight step.
//!
//! - [`lattice`]: velocity set, flags, SoA `f32` populations (two copies, pull scheme);
//! - [`kernel`]: fused stream-collide step (regularised BGK + Smagorinsky, Guo forcing,
//!   bounce-back / moving / free-slip walls, velocity inlet, pressure outlet), rayon rows,
//!   branch-free bulk with precomputed boundary links (`links`) and the collision in `collide`
//!   vectorised over 16 (AVX-512) or 8 (AVX2) cells; `reference` (tests only) is the
//!   per-cell kernel it is checked against;
//! - [`units`]: lattice ↔ physical conversion and the stability checks;
//! - [`voxel`]: buildings (oriented boxes) and spheres onto the lattice;
//! - [`bake`]: scene building → wind-aligned domain → run → airwake table; [`nest`]: a finer
//!   lattice inside it (one-way concurrent nesting) for finer tables; `sample`: lattice →
//!   table nodes (trilinear gather, mean / RMS / frames);
//! - [`vti`]: ParaView ImageData export; [`bench`]: MLUPS and memory bandwidth;
//! - [`validation`]: the reference cases (Poiseuille, lid-driven cavity, sphere) and their
//!   published data.

pub mod bake;
pub mod bench;
mod collide;
pub mod kernel;
pub mod lattice;
mod links;
pub mod nest;
#[cfg(test)]
mod reference;
mod sample;
pub mod units;
pub mod validation;
pub mod voxel;
pub mod vti;

pub use bake::{BakeConfig, BakeProgress, BakeReport, bake_airwake};
pub use kernel::{Collision, StepOut};
pub use lattice::{Lattice, Periodic};
pub use units::LatticeUnits;

/// Errors of setting up or running a lattice-Boltzmann simulation.
#[derive(Debug, thiserror::Error)]
pub enum LbmError {
    #[error(
        "the lattice needs about {needed_gb:.2} GB ({cells} cells at {spacing_m} m) but only \
         {limit_gb:.2} GB may be used; use a coarser --lattice-spacing-m or smaller margins"
    )]
    TooMuchMemory {
        cells: u64,
        spacing_m: f64,
        needed_gb: f64,
        limit_gb: f64,
    },
    #[error("building `{name}` is not inside the simulation domain: {msg}")]
    BuildingOutsideDomain { name: String, msg: String },
    #[error("no building named `{0}` in the scene (buildings: {1})")]
    NoSuchBuilding(String, String),
    #[error("the wind speed must be > 0 to bake an airwake (got {0} m/s)")]
    ZeroWind(f64),
    #[error("unstable lattice setting: {0}")]
    UnstableSetting(String),
    #[error("bad setting {field}: {msg}")]
    BadSetting { field: String, msg: String },
    #[error(
        "the simulation went unstable at step {step}: cell (x, y, z) = ({}, {}, {}) has ρ = {rho}, \
         |u| = {speed} (limit {limit}, lattice units)",
        cell[0], cell[1], cell[2]
    )]
    Unstable {
        step: u64,
        cell: [usize; 3],
        rho: f32,
        speed: f32,
        limit: f32,
    },
    #[error("nested fine lattice: {0}")]
    FineLattice(Box<LbmError>),
    #[error("cancelled at step {0}; nothing was written")]
    Cancelled(u64),
    #[error(transparent)]
    Airwake(#[from] crate::airwake::AirwakeError),
    #[error("{path}: {source}")]
    Io {
        path: String,
        source: std::io::Error,
    },
}

#[cfg(test)]
mod kernel_tests;
#[cfg(test)]
mod tests;
