//! `voltwake bake-airwake SCENE --building NAME --out TABLE`: bake a building's airwake table
//! with the lattice-Boltzmann solver (see `voltwake_sim::lbm::bake`).

use anyhow::Context;
use std::path::PathBuf;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Instant;
use voltwake_sim::airwake::Storage;
use voltwake_sim::lbm::bake::{BakeConfig, plan_bake, run_bake};
use voltwake_sim::lbm::nest::{NestConfig, NestTableSpec};
use voltwake_sim::lbm::{BakeProgress, LbmError};

#[derive(clap::Args, Debug)]
pub struct BakeAirwakeArgs {
    /// Scene file holding the building.
    pub scene: PathBuf,
    /// Name of the building to bake.
    #[arg(long)]
    pub building: String,
    /// Output table spacing, m.
    #[arg(long, default_value_t = 0.4)]
    pub spacing_m: f64,
    /// Lattice spacing, m (default: --spacing-m).
    #[arg(long)]
    pub lattice_spacing_m: Option<f64>,
    /// Wind speed at the profile's reference height, m/s (default: the scene's).
    #[arg(long)]
    pub wind_mps: Option<f64>,
    /// Direction the wind blows from, degrees true (default: the scene's).
    #[arg(long)]
    pub wind_from_deg: Option<f64>,
    /// Lattice velocity of the fastest inflow (sets the time step; ≤ 0.15).
    #[arg(long, default_value_t = 0.08)]
    pub u_lattice: f64,
    /// Smagorinsky constant of the subgrid model.
    #[arg(long, default_value_t = 0.14)]
    pub smagorinsky: f64,
    /// Domain margin upstream of the building, building heights.
    #[arg(long, default_value_t = 2.0)]
    pub upstream_h: f64,
    /// Domain margin downstream of the building, building heights.
    #[arg(long, default_value_t = 5.0)]
    pub downstream_h: f64,
    /// Domain margin on each side, building heights.
    #[arg(long, default_value_t = 2.5)]
    pub lateral_h: f64,
    /// Domain top above ground, building heights.
    #[arg(long, default_value_t = 3.0)]
    pub top_h: f64,
    /// Table region: margin around the footprint, building heights.
    #[arg(long, default_value_t = 1.5)]
    pub table_margin_h: f64,
    /// Table region: top above the base, building heights.
    #[arg(long, default_value_t = 2.0)]
    pub table_top_h: f64,
    /// Flow-through times run before sampling.
    #[arg(long, default_value_t = 2.0)]
    pub flow_throughs: f64,
    /// Flow-through times sampled for the statistics.
    #[arg(long, default_value_t = 1.5)]
    pub sample_flow_throughs: f64,
    /// Time-resolved frames to store (0: mean + RMS only).
    #[arg(long, default_value_t = 0)]
    pub frames: usize,
    /// Interval between frames, s (default 0.2·H/U).
    #[arg(long)]
    pub frame_interval_s: Option<f64>,
    /// Memory the run may use, GB (default: 80 % of the available memory).
    #[arg(long)]
    pub max_memory_gb: Option<f64>,
    /// Worker threads (default: all cores).
    #[arg(long)]
    pub threads: Option<usize>,
    /// Also write the mean/RMS field as ParaView ImageData.
    #[arg(long)]
    pub vti: Option<PathBuf>,
    /// Print the plan (size, memory, steps) and stop.
    #[arg(long)]
    pub dry_run: bool,
    /// No progress bar.
    #[arg(long)]
    pub quiet: bool,
    /// Output table (.npz).
    #[arg(long)]
    pub out: PathBuf,
    /// Store the velocity fields as float16 (half the size; error ≤ 2⁻¹¹ of each component).
    #[arg(long)]
    pub f16: bool,
    /// A nested fine table `NAME:XMIN,XMAX,YMIN,YMAX,ZMIN,ZMAX` (building frame, m), written
    /// beside --out as `<out stem>.NAME.npz`; repeat for several. Needs --fine-lattice-spacing-m.
    #[arg(long = "fine-table", value_parser = parse_fine_table)]
    pub fine_tables: Vec<NestTableSpec>,
    /// Spacing of the nested fine lattice, m: the coarse lattice spacing over an integer ≥ 2.
    #[arg(long)]
    pub fine_lattice_spacing_m: Option<f64>,
    /// Spacing of the fine tables, m (default: the fine lattice spacing).
    #[arg(long)]
    pub fine_spacing_m: Option<f64>,
    /// Time-resolved frames in each fine table.
    #[arg(long, default_value_t = 0)]
    pub fine_frames: usize,
    /// Interval between the fine tables' frames, s (default 0.3).
    #[arg(long)]
    pub fine_frame_interval_s: Option<f64>,
    /// Flow-throughs of the fine box run before sampling.
    #[arg(long, default_value_t = 1.0)]
    pub fine_flow_throughs: f64,
    /// Fine lattice beyond the fine tables on every side, m (default: 4 fine cells, ≥ 2 m).
    #[arg(long)]
    pub fine_margin_m: Option<f64>,
    /// A region `XMIN,XMAX,YMIN,YMAX,ZMIN,ZMAX` (building frame, m) the fine lattice covers
    /// besides its tables: put its faces where the coarse flow is right, outside the building's
    /// separated regions.
    #[arg(long, value_parser = parse_box)]
    pub fine_box: Option<([f64; 3], [f64; 3])>,
}

fn parse_box(s: &str) -> Result<([f64; 3], [f64; 3]), String> {
    let t = parse_fine_table(&format!("box:{s}"))?;
    Ok((t.lo_b_m, t.hi_b_m))
}

fn parse_fine_table(s: &str) -> Result<NestTableSpec, String> {
    let (name, rest) = s
        .split_once(':')
        .ok_or_else(|| format!("`{s}`: expected NAME:XMIN,XMAX,YMIN,YMAX,ZMIN,ZMAX"))?;
    let v: Vec<f64> = rest
        .split(',')
        .map(|x| x.trim().parse::<f64>())
        .collect::<Result<_, _>>()
        .map_err(|e| format!("`{s}`: {e}"))?;
    if v.len() != 6 {
        return Err(format!(
            "`{s}`: expected six numbers XMIN,XMAX,YMIN,YMAX,ZMIN,ZMAX, got {}",
            v.len()
        ));
    }
    Ok(NestTableSpec {
        name: name.trim().to_owned(),
        lo_b_m: [v[0], v[2], v[4]],
        hi_b_m: [v[1], v[3], v[5]],
    })
}

/// Where a fine table is written: `<dir>/<out stem>.<name>.npz`.
pub fn fine_table_path(out: &std::path::Path, name: &str) -> PathBuf {
    let stem = out
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| "airwake".into());
    out.with_file_name(format!("{stem}.{name}.npz"))
}

pub fn run(args: &BakeAirwakeArgs) -> anyhow::Result<()> {
    let loaded = voltwake_sim::scenario::load_scene(&args.scene)?;
    let mut cfg = BakeConfig::new(&args.building, args.spacing_m);
    cfg.lattice_spacing_m = args.lattice_spacing_m;
    cfg.wind_mps = args.wind_mps;
    cfg.wind_from_deg = args.wind_from_deg;
    cfg.u_lattice = args.u_lattice;
    cfg.smagorinsky_c = args.smagorinsky;
    cfg.upstream_h = args.upstream_h;
    cfg.downstream_h = args.downstream_h;
    cfg.lateral_h = args.lateral_h;
    cfg.top_h = args.top_h;
    cfg.table_margin_h = args.table_margin_h;
    cfg.table_top_h = args.table_top_h;
    cfg.transient_flow_throughs = args.flow_throughs;
    cfg.sample_flow_throughs = args.sample_flow_throughs;
    cfg.frames = args.frames;
    cfg.frame_interval_s = args.frame_interval_s;
    cfg.max_memory_bytes = args.max_memory_gb.map(|g| (g * 1e9) as u64);
    cfg.provenance = std::env::args().collect::<Vec<_>>().join(" ");
    match (args.fine_lattice_spacing_m, args.fine_tables.is_empty()) {
        (Some(dx), false) => {
            let mut n = NestConfig::new(dx, args.fine_tables.clone());
            n.spacing_m = args.fine_spacing_m;
            n.frames = args.fine_frames;
            n.frame_interval_s = args.fine_frame_interval_s;
            n.transient_flow_throughs = args.fine_flow_throughs;
            n.margin_m = args.fine_margin_m;
            n.box_b_m = args.fine_box;
            cfg.nest = Some(n);
        }
        (None, false) => anyhow::bail!("--fine-table needs --fine-lattice-spacing-m"),
        (Some(_), true) => {
            anyhow::bail!("--fine-lattice-spacing-m needs at least one --fine-table")
        }
        (None, true) => {}
    }
    let plan = plan_bake(&loaded.scene, &cfg)?;
    let u = &plan.units;
    eprintln!(
        "bake-airwake: building `{}`, wind {:.2} m/s from {}°; lattice {} × {} × {} = {:.2} M cells \
         at {} m (Δt {:.4} s, τ0 {:.6}); memory ≈ {:.2} GB; {} + {} steps; table {} × {} × {} at {} m",
        plan.building.name,
        plan.wind_mps,
        plan.wind_from_deg,
        plan.dims[0],
        plan.dims[1],
        plan.dims[2],
        plan.cells() as f64 / 1e6,
        u.dx_m,
        u.dt_s,
        u.tau0,
        plan.memory_bytes as f64 / 1e9,
        plan.transient_steps,
        plan.sample_steps,
        plan.table_dims[0],
        plan.table_dims[1],
        plan.table_dims[2],
        cfg.spacing_m,
    );
    if let Some(n) = &plan.nest {
        eprintln!(
            "bake-airwake: nested lattice {} × {} × {} = {:.2} M cells at {} m (Δt {:.5} s, τ0 \
             {:.6}, {} steps per coarse step) from coarse step {}; memory ≈ {:.2} GB; {:.2e} cell \
             updates in all; fine tables: {}",
            n.dims[0],
            n.dims[1],
            n.dims[2],
            n.cells() as f64 / 1e6,
            n.units.dx_m,
            n.units.dt_s,
            n.units.tau0,
            n.ratio,
            plan.fine_start_step().unwrap_or(0),
            n.memory_bytes as f64 / 1e9,
            plan.cell_updates() as f64,
            n.tables
                .iter()
                .map(|t| format!(
                    "{} {} × {} × {} at {} m → {}",
                    t.name,
                    t.dims[0],
                    t.dims[1],
                    t.dims[2],
                    t.spacing_m,
                    fine_table_path(&args.out, &t.name).display()
                ))
                .collect::<Vec<_>>()
                .join("; ")
        );
    }
    if args.dry_run {
        return Ok(());
    }
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(args.threads.unwrap_or(0))
        .build()
        .context("cannot start the worker threads")?;
    let cancel = Arc::new(AtomicBool::new(false));
    {
        let c = cancel.clone();
        // a handler may already be installed by the caller; then Ctrl-C ends the process and
        // the atomic write still leaves no partial table
        let _ = ctrlc::try_set_handler(move || c.store(true, Ordering::Relaxed));
    }
    let bar = if args.quiet {
        indicatif::ProgressBar::hidden()
    } else {
        let b = indicatif::ProgressBar::new(plan.total_steps());
        b.set_style(
            indicatif::ProgressStyle::with_template(
                "{spinner} [{elapsed_precise}] {wide_bar} {pos}/{len} steps, ETA {eta} ({per_sec})",
            )
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
        );
        b
    };
    let t0 = Instant::now();
    let mut on_step = |s: u64, _total: u64| {
        if s.is_multiple_of(16) {
            bar.set_position(s);
        }
    };
    let result = pool.install(|| {
        run_bake(
            &plan,
            BakeProgress {
                on_step: &mut on_step,
                cancel: &cancel,
            },
        )
    });
    bar.finish_and_clear();
    let report = match result {
        Err(LbmError::Cancelled(s)) => {
            anyhow::bail!("interrupted at step {s}; no table was written")
        }
        r => r?,
    };
    let wall = t0.elapsed().as_secs_f64();
    let storage = if args.f16 { Storage::F16 } else { Storage::F32 };
    report
        .table
        .save_as(&args.out, storage)
        .with_context(|| format!("writing {}", args.out.display()))?;
    for (name, t) in &report.fine {
        let p = fine_table_path(&args.out, name);
        t.save_as(&p, storage)
            .with_context(|| format!("writing {}", p.display()))?;
        eprintln!(
            "bake-airwake: wrote {} ({} × {} × {} nodes{})",
            p.display(),
            t.dims[0],
            t.dims[1],
            t.dims[2],
            t.frames
                .as_ref()
                .map(|f| format!(", {} frames every {:.3} s", f.count, f.interval_s))
                .unwrap_or_default()
        );
    }
    if let Some(v) = &args.vti {
        voltwake_sim::lbm::vti::write_table_vti(v, &report.table)
            .with_context(|| format!("writing {}", v.display()))?;
    }
    let mlups = plan.cell_updates() as f64 / wall / 1e6;
    eprintln!(
        "bake-airwake: wrote {} ({} samples{}) in {:.1} s ({:.1} MLUPS, {} threads)",
        args.out.display(),
        report.samples,
        report
            .table
            .frames
            .as_ref()
            .map(|f| format!(", {} frames every {:.3} s", f.count, f.interval_s))
            .unwrap_or_default(),
        wall,
        mlups,
        pool.current_num_threads()
    );
    Ok(())
}
