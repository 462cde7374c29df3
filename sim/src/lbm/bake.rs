//! Baking an airwake table: a scene's building is placed in a wind-aligned lattice (x
//! downwind, y to the left, z up; ground at z = 0), the flow is run past its transient and
//! sampled into a table in the building frame (see [`crate::airwake::table`]).
//!
//! Boundaries: velocity inlet at x = 0 with the scene's wind profile (uniform, power or log
//! law), pressure outlet at the far x end, free-slip side and top walls, no-slip ground
//! (half-way bounce-back; at the coarse spacings used here the first cell is far from the wall,
//! so this acts like a rough wall). Every building of the scene that reaches into the domain
//! is voxelised; the target building must lie inside with its margins.
//!
//! [`plan_bake`] sizes everything and refuses bad settings before any allocation;
//! [`run_bake`] allocates and runs.

#![allow(clippy::needless_range_loop)] // index loops mirror the lattice formulas

use super::LbmError;
use super::kernel::Collision;
use super::lattice::{Lattice, Periodic, flag};
use super::nest::{NestConfig, NestPlan, build_fine, plan_nest};
use super::sample::{Gather, TableAccum, TableGrid};
use super::units::LatticeUnits;
use super::voxel::{Grid, StandingBox, voxelise_box};
use crate::airwake::{AirwakeTable, Frames, RefWind, TableBuilding};
use crate::scenario::{Building, Scene, WindProfile};
use std::sync::atomic::{AtomicBool, Ordering};

/// Settings of a bake. Lengths in building heights `H` where named `_h`.
#[derive(Debug, Clone, PartialEq)]
pub struct BakeConfig {
    /// Name of the building to bake.
    pub building: String,
    /// Output table spacing, m.
    pub spacing_m: f64,
    /// Lattice spacing, m (default: `spacing_m`).
    pub lattice_spacing_m: Option<f64>,
    /// Wind speed at the profile's reference height, m/s (default: the scene's).
    pub wind_mps: Option<f64>,
    /// Direction the wind blows from, degrees true (default: the scene's).
    pub wind_from_deg: Option<f64>,
    /// Height profile of the inflow (default: the scene's).
    pub profile: Option<WindProfile>,
    /// Lattice speed of the fastest inflow (sets Δt).
    pub u_lattice: f64,
    /// Smagorinsky constant.
    pub smagorinsky_c: f64,
    /// Kinematic viscosity of air, m²/s.
    pub nu_m2_s: f64,
    /// Domain margins from the building's wind-aligned bounds, in building heights.
    pub upstream_h: f64,
    pub downstream_h: f64,
    pub lateral_h: f64,
    /// Domain top above ground, in building heights.
    pub top_h: f64,
    /// Table region: margin around the footprint and top above the base, building heights.
    pub table_margin_h: f64,
    pub table_top_h: f64,
    /// Flow-through times (domain length / reference wind) run before sampling, and sampled.
    pub transient_flow_throughs: f64,
    pub sample_flow_throughs: f64,
    /// Time-resolved frames to store (0: mean + RMS only) and their interval, s (default:
    /// 0.2·H/U).
    pub frames: usize,
    pub frame_interval_s: Option<f64>,
    /// Steps between statistics samples (default: about 400 samples in the window).
    pub sample_every: Option<u64>,
    /// Memory the run may use, bytes (default: 80 % of the available memory).
    pub max_memory_bytes: Option<u64>,
    /// Free text stored in the table (the command line).
    pub provenance: String,
    /// A nested finer lattice and its tables (see [`super::nest`]).
    pub nest: Option<NestConfig>,
}

impl BakeConfig {
    pub fn new(building: &str, spacing_m: f64) -> Self {
        Self {
            building: building.to_owned(),
            spacing_m,
            lattice_spacing_m: None,
            wind_mps: None,
            wind_from_deg: None,
            profile: None,
            u_lattice: 0.08,
            smagorinsky_c: 0.14,
            nu_m2_s: 1.5e-5,
            upstream_h: 2.0,
            downstream_h: 5.0,
            lateral_h: 2.5,
            top_h: 3.0,
            table_margin_h: 1.5,
            table_top_h: 2.0,
            transient_flow_throughs: 2.0,
            sample_flow_throughs: 1.5,
            frames: 0,
            frame_interval_s: None,
            sample_every: None,
            max_memory_bytes: None,
            provenance: String::new(),
            nest: None,
        }
    }
}

/// Everything decided before allocating.
#[derive(Debug, Clone, PartialEq)]
pub struct BakePlan {
    pub cfg: BakeConfig,
    pub building: Building,
    pub units: LatticeUnits,
    pub dims: [usize; 3],
    pub grid: Grid,
    /// Yaw of the building's x_b axis from the lattice x axis (counter-clockwise), rad.
    pub yaw_rad: f64,
    /// Reference wind speed and height, the fastest inflow, m/s.
    pub wind_mps: f64,
    pub ref_height_m: f64,
    pub u_max_mps: f64,
    pub wind_from_deg: f64,
    pub profile: WindProfile,
    pub table_dims: [usize; 3],
    pub table_origin_m: [f64; 3],
    pub transient_steps: u64,
    pub sample_steps: u64,
    pub sample_every: u64,
    pub frame_every: u64,
    pub memory_bytes: u64,
    /// Other buildings of the scene that reach into the domain.
    pub others: Vec<Building>,
    pub nest: Option<NestPlan>,
}

impl BakePlan {
    pub fn cells(&self) -> u64 {
        self.dims.iter().map(|&d| d as u64).product()
    }
    pub fn total_steps(&self) -> u64 {
        self.transient_steps + self.sample_steps
    }
    /// Coarse step at which the nested fine lattice starts (None without one).
    pub fn fine_start_step(&self) -> Option<u64> {
        self.nest.as_ref().map(|n| {
            self.transient_steps
                .saturating_sub(n.transient_coarse_steps)
        })
    }
    /// Cell updates of the whole bake, both lattices.
    pub fn cell_updates(&self) -> u64 {
        let fine = match (&self.nest, self.fine_start_step()) {
            (Some(n), Some(s0)) => n.cells() * (self.total_steps() - s0 - 1) * n.ratio,
            _ => 0,
        };
        self.cells() * self.total_steps() + fine
    }
}

/// Progress reporting and cancellation for [`run_bake`].
pub struct BakeProgress<'a> {
    /// Called after every step with (steps done, total steps).
    pub on_step: &'a mut dyn FnMut(u64, u64),
    /// Set to stop the run; it then returns [`LbmError::Cancelled`] and writes nothing.
    pub cancel: &'a AtomicBool,
}

impl std::fmt::Debug for BakeProgress<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("BakeProgress")
    }
}

/// The result of a bake.
#[derive(Debug, Clone)]
pub struct BakeReport {
    pub table: AirwakeTable,
    pub plan: BakePlan,
    /// Statistics samples taken.
    pub samples: u64,
    /// The nested fine tables, by name (empty without a nest).
    pub fine: Vec<(String, AirwakeTable)>,
}

/// Memory available to this process, bytes (`MemAvailable` of /proc/meminfo; 8 GB if unknown).
pub fn available_memory_bytes() -> u64 {
    std::fs::read_to_string("/proc/meminfo")
        .ok()
        .and_then(|s| {
            s.lines()
                .find(|l| l.starts_with("MemAvailable:"))
                .and_then(|l| l.split_whitespace().nth(1))
                .and_then(|v| v.parse::<u64>().ok())
        })
        .map(|kb| kb * 1024)
        .unwrap_or(8 << 30)
}

/// Inflow speed at height `z_m` above ground for a profile whose speed at `z_ref` is `u_ref`.
pub fn profile_speed(profile: &WindProfile, u_ref: f64, z_m: f64) -> f64 {
    let z = z_m.max(0.0);
    match *profile {
        WindProfile::Uniform => u_ref,
        WindProfile::PowerLaw {
            exponent,
            ref_height_agl_m,
        } => u_ref * (z / ref_height_agl_m).powf(exponent),
        WindProfile::Log {
            roughness_m,
            ref_height_agl_m,
        } => {
            let z = z.max(roughness_m * 1.01);
            u_ref * (z / roughness_m).ln() / (ref_height_agl_m / roughness_m).ln()
        }
    }
}

fn bad(field: &str, msg: String) -> LbmError {
    LbmError::BadSetting {
        field: field.to_owned(),
        msg,
    }
}

/// Size the bake and check every setting; allocates nothing large.
pub fn plan_bake(scene: &Scene, cfg: &BakeConfig) -> Result<BakePlan, LbmError> {
    let b = scene
        .buildings
        .iter()
        .find(|b| b.name == cfg.building)
        .ok_or_else(|| {
            LbmError::NoSuchBuilding(
                cfg.building.clone(),
                scene
                    .buildings
                    .iter()
                    .map(|b| b.name.as_str())
                    .collect::<Vec<_>>()
                    .join(", "),
            )
        })?
        .clone();
    for (f, v) in [
        ("length_m", b.length_m),
        ("width_m", b.width_m),
        ("height_m", b.height_m),
    ] {
        if !(v.is_finite() && v > 0.0) {
            return Err(bad(
                &format!("building {}.{f}", b.name),
                format!("must be > 0, got {v}"),
            ));
        }
    }
    let pos = |f: &str, v: f64| -> Result<(), LbmError> {
        if v.is_finite() && v > 0.0 {
            Ok(())
        } else {
            Err(bad(f, format!("must be > 0, got {v}")))
        }
    };
    pos("spacing_m", cfg.spacing_m)?;
    let dx = cfg.lattice_spacing_m.unwrap_or(cfg.spacing_m);
    pos("lattice_spacing_m", dx)?;
    pos("top_h", cfg.top_h)?;
    pos("table_top_h", cfg.table_top_h)?;
    for (f, v) in [
        ("transient_flow_throughs", cfg.transient_flow_throughs),
        ("sample_flow_throughs", cfg.sample_flow_throughs),
        ("table_margin_h", cfg.table_margin_h),
    ] {
        if !(v.is_finite() && v >= 0.0) {
            return Err(bad(f, format!("must be ≥ 0, got {v}")));
        }
    }
    if !(cfg.smagorinsky_c.is_finite() && cfg.smagorinsky_c >= 0.0) {
        return Err(bad(
            "smagorinsky_c",
            format!("must be ≥ 0, got {}", cfg.smagorinsky_c),
        ));
    }
    let h = b.height_m;
    let wind_mps = cfg
        .wind_mps
        .unwrap_or_else(|| crate::units::kt_to_mps(scene.wind.speed_kt));
    if !(wind_mps.is_finite() && wind_mps > 0.0) {
        return Err(LbmError::ZeroWind(wind_mps));
    }
    let from_deg = cfg.wind_from_deg.unwrap_or(scene.wind.from_deg);
    if !from_deg.is_finite() {
        return Err(bad(
            "wind_from_deg",
            format!("must be finite, got {from_deg}"),
        ));
    }
    let profile = cfg.profile.unwrap_or(scene.wind.profile);
    let ref_height_m = match profile {
        WindProfile::Uniform => 0.0,
        WindProfile::PowerLaw {
            ref_height_agl_m, ..
        }
        | WindProfile::Log {
            ref_height_agl_m, ..
        } => ref_height_agl_m,
    };

    // wind-aligned frame: lattice x = direction the wind blows to
    let to = (from_deg + 180.0).to_radians();
    let yaw = to - b.heading_deg.to_radians() - std::f64::consts::FRAC_PI_2;
    let target = StandingBox {
        centre_xy_m: [0.0, 0.0],
        base_z_m: 0.0,
        half_xy_m: [0.5 * b.width_m, 0.5 * b.length_m],
        height_m: h,
        yaw_rad: yaw,
    };
    let (blo, bhi) = target.aabb();
    // table region (building frame) → its bounds in the lattice frame
    let tm = cfg.table_margin_h * h;
    let thx = 0.5 * b.width_m + tm;
    let thy = 0.5 * b.length_m + tm;
    let table_box = StandingBox {
        half_xy_m: [thx, thy],
        height_m: cfg.table_top_h * h,
        ..target
    };
    let (tlo, thi) = table_box.aabb();
    for (f, v) in [
        ("upstream_h", cfg.upstream_h),
        ("downstream_h", cfg.downstream_h),
        ("lateral_h", cfg.lateral_h),
    ] {
        if !v.is_finite() || v * h < 2.0 * dx {
            return Err(LbmError::BuildingOutsideDomain {
                name: b.name.clone(),
                msg: format!(
                    "{f} = {v} H = {:.1} m leaves less than two cells ({:.1} m) between the \
                     building and the domain boundary",
                    v * h,
                    2.0 * dx
                ),
            });
        }
    }
    if cfg.top_h * h < h + 2.0 * dx {
        return Err(LbmError::BuildingOutsideDomain {
            name: b.name.clone(),
            msg: format!(
                "the domain top ({:.1} m) is not above the building ({h} m) by two cells",
                cfg.top_h * h
            ),
        });
    }
    // domain = building margins ∪ table region (+ two cells)
    let slack = 2.0 * dx;
    let xmin = (blo[0] - cfg.upstream_h * h).min(tlo[0] - slack);
    let xmax = (bhi[0] + cfg.downstream_h * h).max(thi[0] + slack);
    let ymin = (blo[1] - cfg.lateral_h * h).min(tlo[1] - slack);
    let ymax = (bhi[1] + cfg.lateral_h * h).max(thi[1] + slack);
    let zmax = (cfg.top_h * h).max(cfg.table_top_h * h + slack);
    // put the building's upwind face on a cell face: cells below it = whole number
    let nup = ((blo[0] - xmin) / dx).ceil();
    let nleft = ((blo[1] - ymin) / dx).ceil();
    let ninx = nup + ((xmax - blo[0]) / dx).ceil();
    let niny = nleft + ((ymax - blo[1]) / dx).ceil();
    let ninz = (zmax / dx).ceil();
    let dims_f = [ninx + 2.0, niny + 2.0, ninz + 2.0];
    let cells_f: f64 = dims_f.iter().product();
    if !cells_f.is_finite() || cells_f > 1e13 {
        return Err(LbmError::TooMuchMemory {
            cells: u64::MAX,
            spacing_m: dx,
            needed_gb: f64::INFINITY,
            limit_gb: cfg.max_memory_bytes.unwrap_or_else(available_memory_bytes) as f64 / 1e9,
        });
    }
    let dims = dims_f.map(|d| d as usize);
    // cell i's centre: x = x0 + i·dx with ghost i = 0; the face between cells nup and nup+1
    // (counting the ghost) sits on blo[0]
    let x0 = blo[0] - (nup + 0.5) * dx;
    let y0 = blo[1] - (nleft + 0.5) * dx;
    let grid = Grid {
        origin_m: [x0, y0, -0.5 * dx],
        dx_m: dx,
    };
    let top_z = ninz * dx;
    let u_max = profile_speed(&profile, wind_mps, top_z).max(wind_mps);
    let units = LatticeUnits::from_physical(
        dx,
        u_max,
        cfg.u_lattice,
        cfg.nu_m2_s,
        cfg.smagorinsky_c > 0.0,
    )?;
    // table grid in the building frame
    let ts = cfg.spacing_m;
    let tn = |ext: f64| ((ext / ts).ceil() as usize + 1).max(2);
    let table_dims = [tn(2.0 * thx), tn(2.0 * thy), tn(cfg.table_top_h * h)];
    let table_origin_m = [-thx, -thy, 0.0];
    let table_nodes: u64 = table_dims.iter().map(|&d| d as u64).product();
    // steps
    let length_m = (dims[0] - 2) as f64 * dx;
    let flow_through_s = length_m / wind_mps;
    let transient_steps = units.steps(cfg.transient_flow_throughs * flow_through_s);
    let mut sample_steps = units
        .steps(cfg.sample_flow_throughs * flow_through_s)
        .max(1);
    let frame_interval_s = match cfg.frame_interval_s {
        Some(v) if !(v.is_finite() && v > 0.0) => {
            return Err(bad("frame_interval_s", format!("must be > 0, got {v}")));
        }
        Some(v) => v,
        None => 0.2 * h / wind_mps,
    };
    let frame_every = units.steps(frame_interval_s).max(1);
    if cfg.frames > 0 {
        sample_steps = sample_steps.max(frame_every * cfg.frames as u64);
    }
    let sample_every = cfg
        .sample_every
        .unwrap_or((sample_steps / 400).max(1))
        .max(1);
    // memory: lattice + macroscopic field + table statistics + frames
    let cells = cells_f as u64;
    let memory_bytes = Lattice::bytes_for(cells as usize)
        + cells * 16
        + table_nodes * (6 * 8 + 8 * 4 + 8 * 4)
        + cfg.frames as u64 * table_nodes * 12;
    let nest = match &cfg.nest {
        None => None,
        Some(nc) => Some(plan_nest(
            nc,
            &grid,
            dims,
            &units,
            yaw,
            sample_steps,
            wind_mps,
            u_max,
            cfg.u_lattice,
            cfg.nu_m2_s,
            cfg.smagorinsky_c > 0.0,
        )?),
    };
    let memory_bytes = memory_bytes + nest.as_ref().map_or(0, |n| n.memory_bytes);
    let limit = cfg
        .max_memory_bytes
        .unwrap_or_else(|| (available_memory_bytes() as f64 * 0.8) as u64);
    if memory_bytes > limit {
        return Err(LbmError::TooMuchMemory {
            cells,
            spacing_m: dx,
            needed_gb: memory_bytes as f64 / 1e9,
            limit_gb: limit as f64 / 1e9,
        });
    }
    // other buildings reaching into the domain
    let (sto, cto) = to.sin_cos();
    let base0 = b.base_alt_msl_m.unwrap_or(0.0);
    let others = scene
        .buildings
        .iter()
        .filter(|o| o.name != b.name)
        .filter(|o| {
            let ob = other_box(o, &b, base0, sto, cto, to);
            let (lo, hi) = ob.aabb();
            hi[0] > xmin && lo[0] < xmax && hi[1] > ymin && lo[1] < ymax
        })
        .cloned()
        .collect();
    Ok(BakePlan {
        cfg: cfg.clone(),
        building: b,
        units,
        dims,
        grid,
        yaw_rad: yaw,
        wind_mps,
        ref_height_m,
        u_max_mps: u_max,
        wind_from_deg: from_deg,
        profile,
        table_dims,
        table_origin_m,
        transient_steps,
        sample_steps,
        sample_every,
        frame_every,
        memory_bytes,
        others,
        nest,
    })
}

/// Another building in the lattice frame of `target` (wind blowing to `to` rad).
fn other_box(
    o: &Building,
    target: &Building,
    base0: f64,
    sto: f64,
    cto: f64,
    to: f64,
) -> StandingBox {
    let de = o.east_m - target.east_m;
    let dn = o.north_m - target.north_m;
    // lattice x̂ = (sin to, cos to) in ENU, ŷ = (−cos to, sin to)
    let x = de * sto + dn * cto;
    let y = -de * cto + dn * sto;
    StandingBox {
        centre_xy_m: [x, y],
        base_z_m: o.base_alt_msl_m.unwrap_or(0.0) - base0,
        half_xy_m: [0.5 * o.width_m, 0.5 * o.length_m],
        height_m: o.height_m,
        yaw_rad: to - o.heading_deg.to_radians() - std::f64::consts::FRAC_PI_2,
    }
}

/// The target building and the others reaching into the domain, in the lattice frame.
fn solid_boxes(plan: &BakePlan) -> Vec<StandingBox> {
    let b = &plan.building;
    let mut out = vec![StandingBox {
        centre_xy_m: [0.0, 0.0],
        base_z_m: 0.0,
        half_xy_m: [0.5 * b.width_m, 0.5 * b.length_m],
        height_m: b.height_m,
        yaw_rad: plan.yaw_rad,
    }];
    let to = (plan.wind_from_deg + 180.0).to_radians();
    let (sto, cto) = to.sin_cos();
    let base0 = b.base_alt_msl_m.unwrap_or(0.0);
    out.extend(
        plan.others
            .iter()
            .map(|o| other_box(o, b, base0, sto, cto, to)),
    );
    out
}

/// Build the lattice of a plan: boundaries, buildings, initial flow.
pub fn build_lattice(plan: &BakePlan) -> Lattice {
    let [nx, ny, nz] = plan.dims;
    let mut lat = Lattice::new(nx, ny, nz, Periodic([false; 3]));
    for z in 0..nz {
        for y in 0..ny {
            for x in 0..nx {
                let mut f = flag::FLUID;
                let side = y == 0 || y == ny - 1;
                let top = z == nz - 1;
                if side || top {
                    f = flag::SLIP
                        | if side { flag::SLIP_Y } else { 0 }
                        | if top { flag::SLIP_Z } else { 0 };
                }
                if x == 0 {
                    f = flag::INFLOW;
                } else if x == nx - 1 && !side && !top {
                    f = flag::OUTFLOW;
                }
                if z == 0 {
                    f = flag::SOLID;
                }
                lat.set_flag(x, y, z, f);
            }
        }
    }
    for b in solid_boxes(plan) {
        voxelise_box(&mut lat, &plan.grid, &b, flag::SOLID);
    }
    lat.refresh_fast_flags();
    // initial and inflow state: the inflow profile everywhere
    for z in 0..nz {
        let zc = plan.grid.centre(0, 0, z)[2];
        let u = plan
            .units
            .lattice_u(profile_speed(&plan.profile, plan.wind_mps, zc)) as f32;
        for y in 0..ny {
            for x in 0..nx {
                let i = lat.idx(x, y, z);
                let k = lat.kind(i);
                if k == flag::FLUID || k == flag::INFLOW || k == flag::OUTFLOW {
                    lat.set_equilibrium(i, 1.0, [u, 0.0, 0.0]);
                }
            }
        }
    }
    lat
}

/// Allocate, run and sample a planned bake.
pub fn run_bake(plan: &BakePlan, progress: BakeProgress) -> Result<BakeReport, LbmError> {
    let mut lat = build_lattice(plan);
    let col = Collision {
        tau0: plan.units.tau0 as f32,
        smagorinsky_c: plan.cfg.smagorinsky_c as f32,
        force: [0.0; 3],
        u_limit: 0.35,
    };
    let scale = plan.units.dx_m / plan.units.dt_s;
    let table_grid = TableGrid {
        origin_b_m: plan.table_origin_m,
        spacing_m: plan.cfg.spacing_m,
        dims: plan.table_dims,
    };
    let mut acc = TableAccum::new(
        Gather::new(&plan.grid, plan.dims, plan.yaw_rad, scale, &table_grid),
        plan.cfg.frames,
    );
    let frames_wanted = plan.cfg.frames;
    let frame_start = plan.total_steps() - plan.frame_every * frames_wanted as u64;
    let fine_start = plan.fine_start_step();
    let mut fine = None;
    let window_fine = plan
        .nest
        .as_ref()
        .map_or(0, |n| plan.sample_steps * n.ratio);
    let mut mac: Vec<f32> = Vec::new();
    let total = plan.total_steps();
    for s in 0..total {
        if progress.cancel.load(Ordering::Relaxed) {
            return Err(LbmError::Cancelled(s));
        }
        let in_window = s >= plan.transient_steps;
        let take_stat = in_window && (s - plan.transient_steps).is_multiple_of(plan.sample_every);
        let take_frame = frames_wanted > 0
            && s >= frame_start
            && (s - frame_start).is_multiple_of(plan.frame_every)
            && !acc.frames_full();
        let fine_on = fine_start.is_some_and(|f0| s >= f0);
        let want_mac = take_stat || take_frame || fine_on;
        lat.step(&col, s, if want_mac { Some(&mut mac) } else { None })?;
        acc.take(&mac, take_stat, take_frame);
        if let (true, Some(np)) = (fine_on, &plan.nest) {
            let f = fine.get_or_insert_with(|| {
                build_fine(
                    np,
                    &solid_boxes(plan),
                    &lat,
                    &plan.grid,
                    plan.yaw_rad,
                    plan.cfg.smagorinsky_c,
                )
            });
            f.advance(np, &mac, lat.cells(), in_window, window_fine)?;
        }
        (progress.on_step)(s + 1, total);
    }
    let samples = acc.samples;
    let (mean_uvw, rms_uvw, frames) = acc.finish();
    let nodes = table_grid.nodes();
    let frames = (frames_wanted > 0).then(|| Frames {
        interval_s: plan.frame_every as f64 * plan.units.dt_s,
        count: frames.len() / (nodes * 3),
        uvw: frames,
    });
    let table = make_table(
        plan,
        &table_grid,
        mean_uvw,
        rms_uvw,
        frames,
        describe(plan, samples, None),
    );
    let mut fine_tables = Vec::new();
    if let (Some(np), Some(f)) = (&plan.nest, fine) {
        let fine_steps = f.steps;
        for (tp, acc) in np.tables.iter().zip(f.accums) {
            let samples = acc.samples;
            let (mean, rms, fr) = acc.finish();
            let nodes = tp.nodes() as usize;
            let frames = (np.cfg.frames > 0).then(|| Frames {
                interval_s: np.frame_every as f64 * np.units.dt_s,
                count: fr.len() / (nodes * 3),
                uvw: fr,
            });
            let text = describe(
                plan,
                samples,
                Some(format!(
                    "nested table `{}` from the fine lattice: dx = {} m, dt = {:.5} s, tau0 = \
                     {:.6}, {} × {} × {} cells at lattice origin ({:.2}, {:.2}, {:.2}) m, {} fine \
                     steps ({} per coarse step), driven on its faces by the coarse lattice \
                     (one-way), {samples} samples",
                    tp.name,
                    np.units.dx_m,
                    np.units.dt_s,
                    np.units.tau0,
                    np.dims[0],
                    np.dims[1],
                    np.dims[2],
                    np.grid.origin_m[0],
                    np.grid.origin_m[1],
                    np.grid.origin_m[2],
                    fine_steps,
                    np.ratio
                )),
            );
            fine_tables.push((
                tp.name.clone(),
                make_table(plan, &tp.grid(), mean, rms, frames, text),
            ));
        }
    }
    Ok(BakeReport {
        table,
        plan: plan.clone(),
        samples,
        fine: fine_tables,
    })
}

fn describe(plan: &BakePlan, samples: u64, fine: Option<String>) -> String {
    let b = &plan.building;
    let u = &plan.units;
    format!(
        "voltwake LBM bake (D3Q19, regularised BGK + Smagorinsky C_s = {cs}); building `{name}` \
         {w} × {l} × {h} m; wind {ws:.3} m/s from {wd}° ({prof:?}); lattice dx = {dx} m, dt = \
         {dt:.5} s, tau0 = {tau:.6}, u_lattice(max) = {ul}; domain {nx} × {ny} × {nz} cells; \
         {tr} transient + {sa} sampled steps, {samples} samples{fine}{cmd}",
        cs = plan.cfg.smagorinsky_c,
        name = b.name,
        w = b.width_m,
        l = b.length_m,
        h = b.height_m,
        ws = plan.wind_mps,
        wd = plan.wind_from_deg,
        prof = plan.profile,
        dx = u.dx_m,
        dt = u.dt_s,
        tau = u.tau0,
        ul = plan.cfg.u_lattice,
        nx = plan.dims[0],
        ny = plan.dims[1],
        nz = plan.dims[2],
        tr = plan.transient_steps,
        sa = plan.sample_steps,
        fine = fine.map(|f| format!("; {f}")).unwrap_or_default(),
        cmd = if plan.cfg.provenance.is_empty() {
            String::new()
        } else {
            format!("; command: {}", plan.cfg.provenance)
        }
    )
}

fn make_table(
    plan: &BakePlan,
    g: &TableGrid,
    mean_uvw: Vec<f32>,
    rms_uvw: Vec<f32>,
    frames: Option<Frames>,
    provenance: String,
) -> AirwakeTable {
    let b = &plan.building;
    AirwakeTable {
        origin_m: g.origin_b_m,
        spacing_m: [g.spacing_m; 3],
        dims: g.dims,
        building: TableBuilding {
            width_m: b.width_m,
            length_m: b.length_m,
            height_m: b.height_m,
            east_m: b.east_m,
            north_m: b.north_m,
            base_alt_msl_m: b.base_alt_msl_m.unwrap_or(0.0),
            heading_deg: b.heading_deg,
        },
        ref_wind: RefWind {
            speed_mps: plan.wind_mps,
            from_rel_deg: ((plan.wind_from_deg - b.heading_deg + 180.0).rem_euclid(360.0)) - 180.0,
            ref_height_m: plan.ref_height_m,
        },
        mean_uvw,
        rms_uvw,
        frames,
        provenance,
    }
}

/// Plan and run in one call.
pub fn bake_airwake(
    scene: &Scene,
    cfg: &BakeConfig,
    progress: BakeProgress,
) -> Result<BakeReport, LbmError> {
    let plan = plan_bake(scene, cfg)?;
    run_bake(&plan, progress)
}
