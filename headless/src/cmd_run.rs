//! `voltwake run SCENE [--save OUT.rrd | --spawn | --connect URL] [--metrics OUT.json] [--csv OUT.csv] [--set path=value]...`

use anyhow::{Context, Result, bail};
use std::path::{Path, PathBuf};
use voltwake_sim::recorder::rerun_rec::{RerunRecorder, RerunSink};
use voltwake_sim::recorder::{CsvRecorder, MultiRecorder, Recorder};
use voltwake_sim::runner::{RunControl, RunReport};
use voltwake_sim::scenario::{LoadedScene, apply_overrides, parse_set};
use voltwake_sim::work_budget::WorkBudget;

#[derive(clap::Args, Debug, Clone)]
pub struct RunArgs {
    /// Scene file (default: the embedded default scene, scenes/kvny_ktoa.toml).
    pub scene: Option<PathBuf>,
    /// Save the recording to an .rrd file.
    #[arg(long, value_name = "OUT.rrd", conflicts_with_all = ["spawn", "connect"])]
    pub save: Option<PathBuf>,
    /// Spawn the Rerun viewer (`rerun` on PATH) and stream to it.
    #[arg(long, conflicts_with = "connect")]
    pub spawn: bool,
    /// Stream to a running Rerun viewer (default rerun+http://127.0.0.1:9876/proxy).
    #[arg(long, value_name = "URL", num_args = 0..=1, default_missing_value = "")]
    pub connect: Option<String>,
    /// Do not record at all (metrics and CSV only).
    #[arg(long, conflicts_with_all = ["save", "spawn", "connect"])]
    pub no_record: bool,
    /// Write the metrics report as JSON.
    #[arg(long, value_name = "OUT.json")]
    pub metrics: Option<PathBuf>,
    /// Write every recorded scalar series as CSV (first column t_s).
    #[arg(long, value_name = "OUT.csv")]
    pub csv: Option<PathBuf>,
    /// Override a scene field, e.g. `--set atmosphere.isa_delta_c=25`.
    #[arg(long = "set", value_name = "PATH=VALUE")]
    pub set: Vec<String>,
    /// Work budget: integration steps to the scene's time limit (a run over it is refused
    /// before it starts, with its estimate).
    #[arg(long, value_name = "N", default_value_t = WorkBudget::default().max_ticks)]
    pub max_ticks: u64,
    /// Work budget: memory of the recorded series, MiB.
    #[arg(long, value_name = "MiB", default_value_t = WorkBudget::default().max_memory_bytes >> 20)]
    pub max_memory_mb: u64,
    /// Disk budget of the recording, MiB: estimated before the run, and a recording that grows
    /// past it stops the run there, complete up to that moment.
    #[arg(long, value_name = "MiB", default_value_t = WorkBudget::default().max_recording_bytes >> 20)]
    pub max_rrd_mb: u64,
    /// Create missing parent folders of --save, --metrics and --csv (otherwise an error).
    #[arg(long)]
    pub mkdir: bool,
    /// Print less.
    #[arg(long, short)]
    pub quiet: bool,
}

impl Default for RunArgs {
    /// What `voltwake run` takes with no options (the default budgets included).
    fn default() -> Self {
        let budget = WorkBudget::default();
        Self {
            scene: None,
            save: None,
            spawn: false,
            connect: None,
            no_record: false,
            metrics: None,
            csv: None,
            set: Vec::new(),
            max_ticks: budget.max_ticks,
            max_memory_mb: budget.max_memory_bytes >> 20,
            max_rrd_mb: budget.max_recording_bytes >> 20,
            mkdir: false,
            quiet: false,
        }
    }
}

impl RunArgs {
    pub fn budget(&self) -> WorkBudget {
        WorkBudget {
            max_ticks: self.max_ticks,
            max_memory_bytes: self.max_memory_mb.saturating_mul(1 << 20),
            max_recording_bytes: self.max_rrd_mb.saturating_mul(1 << 20),
        }
    }
}

/// Load a scene with `--set` overrides applied.
pub fn load_with_overrides(scene: &Path, set: &[String]) -> Result<LoadedScene> {
    let overrides = set
        .iter()
        .map(|s| parse_set(s).map_err(anyhow::Error::msg))
        .collect::<Result<Vec<_>>>()?;
    Ok(apply_overrides(scene, &overrides)?)
}

fn viewer_available() -> bool {
    let display =
        std::env::var_os("DISPLAY").is_some() || std::env::var_os("WAYLAND_DISPLAY").is_some();
    let on_path = std::env::var_os("PATH")
        .map(|p| std::env::split_paths(&p).any(|d| d.join("rerun").is_file()))
        .unwrap_or(false);
    display && on_path
}

/// Run a scene with the given sinks. Returns the report; writes metrics/CSV atomically.
pub fn run_scene(args: &RunArgs) -> Result<RunReport> {
    let scene_path = args
        .scene
        .clone()
        .unwrap_or_else(crate::scenes::default_scene);
    let loaded = load_with_overrides(&scene_path, &args.set)?;
    let mut sim = voltwake_sim::vehicle::build(&loaded)?;
    let sink = if args.no_record {
        None
    } else if let Some(p) = &args.save {
        Some(RerunSink::Save(p.clone()))
    } else if args.spawn {
        Some(RerunSink::Spawn)
    } else if let Some(url) = &args.connect {
        Some(RerunSink::Connect((!url.is_empty()).then(|| url.clone())))
    } else if viewer_available() {
        Some(RerunSink::Spawn)
    } else {
        let stem = scene_path
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_else(|| "run".into());
        Some(RerunSink::Save(
            PathBuf::from("out").join(format!("{stem}.rrd")),
        ))
    };
    // Output folders: the default `out/` is ours to create; a folder the user named is created
    // only with --mkdir.
    let default_save = args.save.is_none() && matches!(sink, Some(RerunSink::Save(_)));
    let explicit = [
        args.save.as_deref(),
        args.metrics.as_deref(),
        args.csv.as_deref(),
    ];
    let defaulted = match (&sink, default_save) {
        (Some(RerunSink::Save(p)), true) => Some(p.as_path()),
        _ => None,
    };
    for (p, create) in explicit
        .into_iter()
        .flatten()
        .map(|p| (p, args.mkdir))
        .chain(defaulted.map(|p| (p, true)))
    {
        let Some(dir) = p.parent().filter(|d| !d.as_os_str().is_empty()) else {
            continue;
        };
        if create {
            std::fs::create_dir_all(dir)
                .with_context(|| format!("cannot create {}", dir.display()))?;
        } else if !dir.is_dir() {
            bail!(
                "{}: the folder {} does not exist (create it, or pass --mkdir)",
                p.display(),
                dir.display()
            );
        }
    }
    // The work, before anything is opened or allocated.
    let estimate = voltwake_sim::work_budget::estimate(sim.as_ref());
    args.budget()
        .check(&estimate, args.csv.is_some(), sink.is_some())
        .with_context(|| format!("{}: refused before the run", scene_path.display()))?;
    // what an earlier run that was killed (SIGKILL, power loss) left beside the outputs
    let outputs = [
        match &sink {
            Some(RerunSink::Save(p)) => Some(p.as_path()),
            _ => None,
        },
        args.metrics.as_deref(),
        args.csv.as_deref(),
    ];
    for p in outputs.into_iter().flatten() {
        for f in voltwake_sim::assets::remove_stale_temps(p) {
            eprintln!(
                "removed {}: left by an earlier run that did not finish",
                f.display()
            );
        }
    }
    let mut rerun = match &sink {
        Some(s) => Some({
            let mut r = RerunRecorder::new(
                s,
                &voltwake_sim::recorder::scene_recording_id(&loaded.scene),
            )
            .context("cannot open the Rerun recording")?;
            r.describe_run(&loaded, &args.set)
                .context("cannot write the recording's properties")?;
            if let Some(layout) = sim.layout() {
                r.send_layout(&layout)
                    .context("cannot write the recording's blueprint")?;
            }
            if matches!(s, RerunSink::Save(_)) {
                r.max_bytes = args.budget().max_recording_bytes;
            }
            r
        }),
        None => None,
    };
    let mut csv = args.csv.as_ref().map(|_| CsvRecorder::new());
    let control = std::sync::Arc::new(RunControl::default());
    // Ctrl-C / SIGTERM: stop the run, discard the recording (no partial file), exit non-zero
    crate::interrupt::watch(
        control.clone(),
        "stopping the run; the recording is discarded",
    );
    let report = {
        let mut multi = MultiRecorder::default();
        if let Some(r) = rerun.as_mut() {
            multi.sinks.push(r);
        }
        if let Some(c) = csv.as_mut() {
            multi.sinks.push(c);
        }
        let extra: Option<&mut dyn Recorder> = if multi.sinks.is_empty() {
            None
        } else {
            Some(&mut multi)
        };
        voltwake_sim::runner::run(sim.as_mut(), extra, Some(&*control))
    };
    crate::interrupt::unwatch();
    if report.outcome.is_failure() {
        // Drop the recorder without finishing: no partial .rrd under the requested name.
        drop(rerun);
        if let Some(p) = &args.metrics {
            write_metrics(p, &report)?;
        }
        bail!("{}: {}", scene_path.display(), report.outcome.describe());
    }
    if let Some(r) = rerun.as_mut() {
        r.send_outcome(&report.outcome)
            .context("cannot write the recording's outcome")?;
        r.finish().with_context(|| match &sink {
            Some(RerunSink::Connect(u)) => format!(
                "cannot finish the Rerun recording streamed to {}",
                u.as_deref().unwrap_or("rerun+http://127.0.0.1:9876/proxy")
            ),
            _ => "cannot finish the Rerun recording".to_owned(),
        })?;
    }
    if let (Some(c), Some(p)) = (&csv, &args.csv) {
        c.write_to(p)?;
    }
    if let Some(p) = &args.metrics {
        write_metrics(p, &report)?;
    }
    if !args.quiet {
        println!("{}: {}", loaded.scene.name, report.outcome.describe());
        print_summary(&report);
        match &sink {
            Some(RerunSink::Save(p)) => println!("recording saved to {}", p.display()),
            Some(RerunSink::Spawn) => println!("recording streamed to the Rerun viewer"),
            Some(RerunSink::Connect(u)) => println!(
                "recording streamed to {}",
                u.as_deref().unwrap_or("the Rerun viewer")
            ),
            None => {}
        }
        if let Some(p) = &args.metrics {
            println!("metrics written to {}", p.display());
        }
        if let Some(p) = &args.csv {
            println!("series written to {}", p.display());
        }
    }
    Ok(report)
}

pub fn write_metrics(path: &Path, report: &RunReport) -> Result<()> {
    let text = serde_json::to_string_pretty(&serde_json::Value::Object(report.metrics.clone()))?;
    voltwake_sim::assets::write_atomic(path, text.as_bytes())
        .with_context(|| format!("cannot write {}", path.display()))
}

fn print_summary(r: &RunReport) {
    let m = &r.metrics;
    let f = |k: &str| m.get(k).and_then(|v| v.as_f64());
    if let Some(t) = f("flight_time_s") {
        println!("  flight time      {:>9.1} min", t / 60.0);
    }
    if let Some(d) = f("distance_m") {
        println!("  distance         {:>9.1} km", d / 1000.0);
    }
    if let Some(s) = f("final_soc") {
        println!("  final SOC        {:>9.1} %", s * 100.0);
    }
    if let Some(e) = f("energy_used_kwh") {
        println!("  energy used      {e:>9.2} kWh");
    }
    if let Some(e) = f("final_available_energy_kwh") {
        println!("  available energy {e:>9.2} kWh");
    }
    let res = m.get("min_agl_resolution").and_then(|v| v.as_str());
    match f("min_agl_m") {
        Some(a) => println!(
            "  min AGL          {a:>9.0} m over {} terrain ({:.1} % of the route checked)",
            res.unwrap_or("unknown-resolution"),
            100.0 * f("terrain_coverage").unwrap_or(0.0)
        ),
        None => println!("  min AGL          no terrain data along the route"),
    }
    if let Some(w) = m.get("min_agl_warning").and_then(|v| v.as_str()) {
        println!(
            "  WARNING          min AGL is from a {}: {w}",
            res.unwrap_or("coarse grid")
        );
    }
    if let Some(serde_json::Value::Array(by)) = m.get("terrain_coverage_by_resolution")
        && !by.is_empty()
    {
        let parts: Vec<String> = by
            .iter()
            .map(|c| {
                format!(
                    "{} {:.1} %{}",
                    c["resolution"].as_str().unwrap_or("?"),
                    100.0 * c["fraction"].as_f64().unwrap_or(f64::NAN),
                    if c["coarse"].as_bool() == Some(true) {
                        " (coarse: reads ridges low)"
                    } else {
                        ""
                    }
                )
            })
            .collect();
        println!(
            "  terrain checked  {}, unchecked {:.1} % (by path length)",
            parts.join(", "),
            100.0 * f("terrain_unchecked_fraction").unwrap_or(0.0)
        );
    }
    if let Some(serde_json::Value::Array(ex)) = m.get("limit_exceedances") {
        for e in ex {
            println!(
                "  LIMIT {} above {:.0} °C from t = {:.0} s for {:.0} s (max {:.1} °C)",
                e["component"].as_str().unwrap_or("?"),
                e["limit_c"].as_f64().unwrap_or(f64::NAN),
                e["start_s"].as_f64().unwrap_or(f64::NAN),
                e["duration_s"].as_f64().unwrap_or(f64::NAN),
                e["max_c"].as_f64().unwrap_or(f64::NAN)
            );
        }
    }
}
