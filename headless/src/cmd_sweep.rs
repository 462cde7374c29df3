//! `voltwake sweep SCENE --vary path=lo:hi:n ... [--lhs N --seed S] [--metric final_soc]
//! [--shard K/N] [--threads T] --out DIR` and `voltwake sweep-merge DIR... --out DIR`.
//!
//! Runs in parallel on all cores (or `--threads`), with a progress bar and an ETA; Ctrl-C stops
//! after the runs in flight and keeps every finished run (run the same command again to resume);
//! a second Ctrl-C exits at once. See `docs/sweeps.md`.

use anyhow::{Result, bail};
use std::path::PathBuf;
use std::sync::{Arc, Mutex};
use std::time::Instant;
use voltwake_sim::mission::sweep::{
    self, Design, Progress, Shard, Summary, SweepOptions, SweepSpec, parse_vary,
};
use voltwake_sim::runner::RunControl;

#[derive(clap::Args, Debug, Clone)]
pub struct SweepArgs {
    /// Scene file.
    pub scene: PathBuf,
    /// A varied scene field: `path=lo:hi:n` (n grid points, ends included) or `path=lo:hi` with
    /// --lhs. Repeat for each variable, e.g. `--vary atmosphere.isa_delta_c=-25:25:11`.
    #[arg(long = "vary", value_name = "PATH=LO:HI[:N]", required = true)]
    pub vary: Vec<String>,
    /// Latin-hypercube sample of N runs instead of the full grid.
    #[arg(long, value_name = "N")]
    pub lhs: Option<usize>,
    /// Seed of the Latin hypercube.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Metric plotted against each variable (a dotted path into the run metrics).
    #[arg(long, default_value = "final_soc")]
    pub metric: String,
    /// Run only the deterministic slice K of N (K 0-based: runs with index mod N = K).
    #[arg(long, value_name = "K/N")]
    pub shard: Option<String>,
    /// Worker threads (default: all cores).
    #[arg(long)]
    pub threads: Option<usize>,
    /// Output folder (runs.csv, runs.jsonl, summary.json, plots); an existing one is resumed.
    #[arg(long, value_name = "DIR")]
    pub out: PathBuf,
    /// Do not draw the PNG plots.
    #[arg(long)]
    pub no_plots: bool,
    /// No progress bar and no summary.
    #[arg(long, short)]
    pub quiet: bool,
}

#[derive(clap::Args, Debug, Clone)]
pub struct SweepMergeArgs {
    /// Folders of the shards (or partial runs) of one sweep.
    #[arg(required = true)]
    pub dirs: Vec<PathBuf>,
    /// Output folder.
    #[arg(long, value_name = "DIR")]
    pub out: PathBuf,
    #[arg(long)]
    pub no_plots: bool,
    #[arg(long, short)]
    pub quiet: bool,
}

/// Build the spec from the arguments.
pub fn spec_of(args: &SweepArgs) -> Result<SweepSpec> {
    let variables = args
        .vary
        .iter()
        .map(|v| parse_vary(v))
        .collect::<Result<Vec<_>, _>>()?;
    let design = match args.lhs {
        Some(n) => Design::Lhs {
            samples: n,
            seed: args.seed,
        },
        None => Design::Grid,
    };
    Ok(SweepSpec {
        scene: args.scene.clone(),
        variables,
        design,
        metric: args.metric.clone(),
    })
}

fn progress_bar(quiet: bool) -> indicatif::ProgressBar {
    if quiet {
        return indicatif::ProgressBar::hidden();
    }
    let pb = indicatif::ProgressBar::new(0);
    pb.set_style(
        indicatif::ProgressStyle::with_template(
            "{bar:40.cyan/blue} {pos}/{len} runs  {elapsed_precise} elapsed, ETA {eta_precise}  {msg}",
        )
        .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
    );
    pb
}

/// `voltwake sweep`.
pub fn run(args: &SweepArgs) -> Result<()> {
    let spec = spec_of(args)?;
    let shard = args.shard.as_deref().map(Shard::parse).transpose()?;
    let opts = SweepOptions {
        out_dir: args.out.clone(),
        threads: args.threads,
        shard,
        plots: !args.no_plots,
    };
    let control = Arc::new(RunControl::default());
    crate::interrupt::watch(
        control.clone(),
        "finishing the runs in flight (they are kept)",
    );
    let pb = progress_bar(args.quiet);
    let started = Mutex::new(None::<(Instant, usize)>);
    let on_progress = |p: Progress| {
        let mut s = started.lock().unwrap_or_else(|e| e.into_inner());
        if s.is_none() {
            pb.set_length(p.total as u64);
            pb.set_position(p.done as u64);
            pb.reset_eta();
            if p.resumed > 0 {
                pb.set_message(format!(
                    "({} resumed from {})",
                    p.resumed,
                    args.out.display()
                ));
            }
            *s = Some((Instant::now(), p.done));
        } else {
            pb.set_position(p.done as u64);
        }
    };
    let t0 = Instant::now();
    let result = sweep::run_sweep(&spec, &opts, &control, &on_progress);
    crate::interrupt::unwatch();
    pb.finish_and_clear();
    let result = result?;
    let wall = t0.elapsed().as_secs_f64();
    let threads = args.threads.unwrap_or_else(rayon::current_num_threads);
    if !args.quiet {
        print_summary(&result.summary, &args.out);
        // The timing line (benchmarks): wall time of this invocation's runs.
        println!(
            "timing: {} runs in {:.2} s wall ({:.1} ms/run, {} threads)",
            result.ran,
            wall,
            if result.ran > 0 {
                wall / result.ran as f64 * 1e3
            } else {
                0.0
            },
            threads
        );
    }
    if result.interrupted {
        bail!(
            "interrupted: {} of {} runs are in {}; run the same command again to resume",
            result.summary.runs_done,
            result.summary.runs_in_scope,
            args.out.display()
        );
    }
    Ok(())
}

/// `voltwake sweep-merge`.
pub fn run_merge(args: &SweepMergeArgs) -> Result<()> {
    let dirs: Vec<&std::path::Path> = args.dirs.iter().map(|d| d.as_path()).collect();
    let summary = sweep::merge(&dirs, &args.out, !args.no_plots)?;
    if !args.quiet {
        print_summary(&summary, &args.out);
    }
    if summary.missing > 0 {
        eprintln!(
            "warning: {} of {} runs are missing from the merged folders (first: {:?}); run `voltwake sweep` into {} to fill them in",
            summary.missing,
            summary.total_runs,
            &summary.missing_runs[..summary.missing_runs.len().min(10)],
            args.out.display()
        );
    }
    Ok(())
}

fn print_summary(s: &Summary, dir: &std::path::Path) {
    println!(
        "{}: {} of {} runs done ({} completed, {} ended early, {} failed){}",
        s.scene_name,
        s.runs_done,
        s.runs_in_scope,
        s.completed,
        s.ended_early,
        s.failed,
        s.shard
            .map(|sh| format!(", shard {}/{}", sh.index, sh.count))
            .unwrap_or_default()
    );
    if let Some(m) = &s.metric_stats {
        println!(
            "  {}: min {:.4} (run {}), max {:.4} (run {}), mean {:.4}",
            s.metric, m.min, m.min_run, m.max, m.max_run, m.mean
        );
    }
    if !s.below_min_landing_soc.is_empty() {
        println!(
            "  {} run(s) land below the {:.0} % minimum SOC",
            s.below_min_landing_soc.len(),
            s.min_landing_soc * 100.0
        );
    }
    if !s.limit_exceeded.is_empty() {
        let list: Vec<String> = s
            .limit_exceeded
            .iter()
            .take(20)
            .map(|r| format!("#{} {}", r.run, r.detail.as_deref().unwrap_or("")))
            .collect();
        println!(
            "  temperature limit exceeded in {} run(s): {}{}",
            s.limit_exceeded.len(),
            list.join(", "),
            if s.limit_exceeded.len() > 20 {
                ", …"
            } else {
                ""
            }
        );
    }
    for f in s.failures.iter().take(10) {
        println!(
            "  FAILED run {} {:?}: {}",
            f.run,
            f.values,
            f.detail.as_deref().unwrap_or("")
        );
    }
    if s.failures.len() > 10 {
        println!(
            "  … {} more failures in summary.json",
            s.failures.len() - 10
        );
    }
    println!(
        "  results in {}/runs.csv, summary.json{}",
        dir.display(),
        if s.plots.is_empty() {
            String::new()
        } else {
            format!(", plots {}", s.plots.join(", "))
        }
    );
}
