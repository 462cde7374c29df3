//! Parameter sweeps over any scene field (SPEC §2 "Sweeps"): a full grid or a seeded Latin
//! hypercube, run in parallel with rayon, deterministic and independent of the thread count.
//!
//! - Each run applies its values to the scene as `--set` overrides (type-checked and validated
//!   like the file itself), builds the vehicle, runs it with no recorder and keeps the metrics.
//! - Runs share nothing mutable; results are collected by run index, so `runs.csv` is the same
//!   byte for byte on 1 thread, on many, or merged from shards.
//! - `--shard K/N` runs the runs `i` with `i mod N = K` (K 0-based, as `SLURM_ARRAY_TASK_ID`
//!   with `--array=0-(N−1)` or a Kubernetes indexed Job's `JOB_COMPLETION_INDEX`).
//! - Every finished run is appended to `DIR/runs.jsonl` and flushed at once, so an interrupted
//!   sweep keeps them; the same command again skips them (resume). A run that fails (the scene
//!   cannot be built at those values, the trim fails, the state diverges, a panic) is recorded
//!   as failed with its reason and the sweep goes on.
//! - At the end (or on interruption) `DIR/runs.csv`, `DIR/summary.json` and the PNG plots are
//!   written from the journal, sorted by run index.
//!
//! | file | holds |
//! |---|---|
//! | `design` | grid and Latin-hypercube design points |
//! | `store` | the manifest, the journal, `runs.csv`, `summary.json`, merging shards |
//! | `plot` | PNG plots of a metric against each variable (plotters, PNG through the `png` crate) |

mod design;
mod plot;
mod store;

pub use design::{MAX_RUNS, grid_values, points};
pub use plot::{plot_metric, register_font};
pub use store::{
    JOURNAL, MANIFEST, Manifest, RUNS_CSV, SUMMARY, Summary, flatten_metrics, merge, read_journal,
    write_outputs,
};

use crate::runner::{Outcome, RunControl};
use crate::scenario::{SceneError, SetOverride, apply_overrides};
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};
use std::sync::atomic::Ordering;

/// Minimum recommended landing SOC of the reference aircraft (SPEC §2), drawn on SOC plots.
pub const MIN_LANDING_SOC: f64 = 0.30;

#[derive(Debug, thiserror::Error)]
pub enum SweepError {
    #[error("{0}")]
    Spec(String),
    #[error("--vary {path}: {source}")]
    Field {
        path: String,
        #[source]
        source: SceneError,
    },
    #[error(transparent)]
    Scene(#[from] SceneError),
    #[error("{file}: {message}")]
    Io { file: String, message: String },
}

impl SweepError {
    pub(crate) fn io(file: &Path, e: impl std::fmt::Display) -> Self {
        SweepError::Io {
            file: file.display().to_string(),
            message: e.to_string(),
        }
    }
}

/// One varied scene field.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Variable {
    /// Dotted scene path, e.g. `aircraft.battery.soh` or `route.segments[1].airspeed_kias`.
    pub path: String,
    pub lo: f64,
    pub hi: f64,
    /// Grid points (inclusive of both ends); unused by a Latin hypercube.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub n: Option<usize>,
    /// `lo` and `hi` were written as integers: integral values are passed as TOML integers.
    #[serde(default)]
    pub integer: bool,
}

impl Variable {
    /// The TOML value given to the scene for `x`.
    pub fn toml_value(&self, x: f64) -> toml::Value {
        if self.integer && x.fract() == 0.0 && x.abs() < 9.0e15 {
            toml::Value::Integer(x as i64)
        } else {
            toml::Value::Float(x)
        }
    }
}

/// Parse `path=lo:hi:n` (grid) or `path=lo:hi` (Latin hypercube).
pub fn parse_vary(expr: &str) -> Result<Variable, SweepError> {
    let bad = |m: String| SweepError::Spec(format!("--vary {expr}: {m}"));
    let (path, range) = expr
        .split_once('=')
        .ok_or_else(|| bad("expected path=lo:hi:n (grid) or path=lo:hi (with --lhs)".into()))?;
    let path = path.trim();
    if path.is_empty() {
        return Err(bad("empty field path".into()));
    }
    let parts: Vec<&str> = range.split(':').map(str::trim).collect();
    if !(2..=3).contains(&parts.len()) {
        return Err(bad("expected lo:hi:n (grid) or lo:hi (with --lhs)".into()));
    }
    let num = |s: &str, what: &str| -> Result<f64, SweepError> {
        s.parse::<f64>()
            .ok()
            .filter(|v| v.is_finite())
            .ok_or_else(|| bad(format!("{what} `{s}` is not a finite number")))
    };
    let lo = num(parts[0], "lo")?;
    let hi = num(parts[1], "hi")?;
    let n = match parts.get(2) {
        Some(s) => Some(
            s.parse::<usize>()
                .map_err(|_| bad(format!("n `{s}` is not a whole number of points")))?,
        ),
        None => None,
    };
    if hi < lo {
        return Err(bad(format!("empty range: hi {hi} < lo {lo}")));
    }
    if n == Some(0) {
        return Err(bad("empty range: n = 0 points".into()));
    }
    if lo == hi && n.is_some_and(|n| n > 1) {
        return Err(bad(format!(
            "empty range: lo = hi = {lo} with {} points (give n = 1 or a wider range)",
            n.unwrap_or(0)
        )));
    }
    let is_int = |s: &str| s.parse::<i64>().is_ok();
    Ok(Variable {
        path: path.to_owned(),
        lo,
        hi,
        n,
        integer: is_int(parts[0]) && is_int(parts[1]),
    })
}

/// Grid or Latin hypercube.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "type", rename_all = "snake_case")]
pub enum Design {
    Grid,
    Lhs { samples: usize, seed: u64 },
}

/// A deterministic 1/N slice: runs with `index mod count = index_k`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct Shard {
    /// K, 0-based.
    pub index: usize,
    /// N.
    pub count: usize,
}

impl Shard {
    /// Parse `K/N` (K in 0…N−1).
    pub fn parse(s: &str) -> Result<Self, SweepError> {
        let bad = |m: &str| SweepError::Spec(format!("--shard {s}: {m}"));
        let (k, n) = s
            .split_once('/')
            .ok_or_else(|| bad("expected K/N, e.g. 0/3"))?;
        let k: usize = k
            .trim()
            .parse()
            .map_err(|_| bad("K is not a whole number"))?;
        let n: usize = n
            .trim()
            .parse()
            .map_err(|_| bad("N is not a whole number"))?;
        if n == 0 {
            return Err(bad("N must be at least 1"));
        }
        if k >= n {
            return Err(bad(
                "K must be 0…N−1 (0-based, as SLURM_ARRAY_TASK_ID with --array=0-(N−1) or JOB_COMPLETION_INDEX)",
            ));
        }
        Ok(Self { index: k, count: n })
    }
    pub fn contains(&self, run: usize) -> bool {
        run % self.count == self.index
    }
}

/// What to sweep.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepSpec {
    pub scene: PathBuf,
    pub variables: Vec<Variable>,
    pub design: Design,
    /// Metric plotted and summarised (dotted path into the metrics, default `final_soc`).
    pub metric: String,
}

/// How to run it.
#[derive(Debug, Clone, Default)]
pub struct SweepOptions {
    pub out_dir: PathBuf,
    /// Worker threads (default: all cores).
    pub threads: Option<usize>,
    pub shard: Option<Shard>,
    /// Write the PNG plots (default true in the CLI).
    pub plots: bool,
}

/// How a run ended, as recorded.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum RunStatus {
    /// The mission was flown to its end.
    Completed,
    /// It ended early for a physical reason (terrain, energy, time limit): a valid result.
    Ended,
    /// No result: the scene could not be built at these values, the trim or the integration
    /// failed, or the run panicked. `reason` says why.
    Failed,
}

/// One finished run (a line of the journal).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RunRecord {
    pub run: usize,
    pub values: Vec<f64>,
    pub status: RunStatus,
    /// Outcome kind (`completed`, `crashed`, …, or `build_error` / `panic`).
    pub outcome: String,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub reason: Option<String>,
    #[serde(default)]
    pub metrics: serde_json::Map<String, serde_json::Value>,
}

/// Progress reported after each run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Progress {
    /// Runs of this sweep (or shard) finished so far, including those resumed from disk.
    pub done: usize,
    /// Runs of this sweep (or shard) in all.
    pub total: usize,
    /// Runs that were already on disk when this invocation started.
    pub resumed: usize,
}

/// Result of [`run_sweep`].
#[derive(Debug, Clone)]
pub struct SweepResult {
    pub summary: Summary,
    /// Runs done in this invocation.
    pub ran: usize,
    /// Stopped by the cancel flag before every run was done.
    pub interrupted: bool,
}

/// Check the spec against the scene: the scene loads, and every variable at its low and high
/// end gives a valid scene (unknown paths, wrong types and out-of-range ends are reported here,
/// naming the field).
pub fn check_spec(spec: &SweepSpec) -> Result<(), SweepError> {
    if spec.variables.is_empty() {
        return Err(SweepError::Spec(
            "give at least one --vary path=lo:hi:n".into(),
        ));
    }
    for (i, v) in spec.variables.iter().enumerate() {
        if spec.variables[..i].iter().any(|o| o.path == v.path) {
            return Err(SweepError::Spec(format!("--vary {}: given twice", v.path)));
        }
        if spec.design == Design::Grid && v.n.is_none() {
            return Err(SweepError::Spec(format!(
                "--vary {}: a grid needs the number of points, path=lo:hi:n (or use --lhs N)",
                v.path
            )));
        }
    }
    if spec.metric.trim().is_empty() {
        return Err(SweepError::Spec("--metric: empty metric name".into()));
    }
    crate::scenario::load_scene(&spec.scene)?;
    let base: Vec<SetOverride> = spec
        .variables
        .iter()
        .map(|v| SetOverride {
            path: v.path.clone(),
            value: v.toml_value(v.lo),
        })
        .collect();
    for (j, v) in spec.variables.iter().enumerate() {
        for x in [v.lo, v.hi] {
            let mut ovs = base.clone();
            ovs[j].value = v.toml_value(x);
            apply_overrides(&spec.scene, &ovs).map_err(|source| SweepError::Field {
                path: format!("{}={x}", v.path),
                source,
            })?;
        }
    }
    Ok(())
}

fn outcome_kind(o: &Outcome) -> String {
    serde_json::to_value(o)
        .ok()
        .and_then(|v| v.get("kind").and_then(|k| k.as_str()).map(str::to_owned))
        .unwrap_or_else(|| "unknown".into())
}

/// Run one design point. `None` when cancelled (not recorded: a resume runs it again).
pub fn run_one(
    spec: &SweepSpec,
    run: usize,
    values: &[f64],
    control: &RunControl,
) -> Option<RunRecord> {
    let ovs: Vec<SetOverride> = spec
        .variables
        .iter()
        .zip(values)
        .map(|(v, x)| SetOverride {
            path: v.path.clone(),
            value: v.toml_value(*x),
        })
        .collect();
    let failed = |outcome: &str, reason: String| RunRecord {
        run,
        values: values.to_vec(),
        status: RunStatus::Failed,
        outcome: outcome.to_owned(),
        reason: Some(reason),
        metrics: serde_json::Map::new(),
    };
    let work = || -> Option<RunRecord> {
        let loaded = match apply_overrides(&spec.scene, &ovs) {
            Ok(l) => l,
            Err(e) => return Some(failed("build_error", e.to_string())),
        };
        let mut sim = match crate::vehicle::build(&loaded) {
            Ok(s) => s,
            Err(e) => return Some(failed("build_error", e.to_string())),
        };
        // A design point over the default work budget fails on its own, before it runs (the
        // sweep's other points go on).
        let estimate = crate::work_budget::estimate(sim.as_ref());
        if let Err(e) = crate::work_budget::WorkBudget::default().check(&estimate, false, false) {
            return Some(failed("over_budget", e.to_string()));
        }
        let report = crate::runner::run(sim.as_mut(), None, Some(control));
        let status = match &report.outcome {
            Outcome::Cancelled { .. } => return None,
            Outcome::Completed { .. } => RunStatus::Completed,
            o if o.is_failure() => RunStatus::Failed,
            _ => RunStatus::Ended,
        };
        let reason = (status != RunStatus::Completed).then(|| report.outcome.describe());
        Some(RunRecord {
            run,
            values: values.to_vec(),
            status,
            outcome: outcome_kind(&report.outcome),
            reason,
            metrics: report.metrics,
        })
    };
    match std::panic::catch_unwind(std::panic::AssertUnwindSafe(work)) {
        Ok(r) => r,
        Err(p) => {
            let msg = p
                .downcast_ref::<String>()
                .cloned()
                .or_else(|| p.downcast_ref::<&str>().map(|s| (*s).to_owned()))
                .unwrap_or_else(|| "panic".into());
            Some(failed("panic", format!("the run panicked: {msg}")))
        }
    }
}

/// Run a sweep (or one shard of it) into `opts.out_dir`, resuming what is already there.
/// `control.cancel` stops it (finished runs are kept); `progress` is called after every run
/// from the collecting thread.
pub fn run_sweep(
    spec: &SweepSpec,
    opts: &SweepOptions,
    control: &RunControl,
    progress: &(dyn Fn(Progress) + Sync),
) -> Result<SweepResult, SweepError> {
    check_spec(spec)?;
    let points = points(&spec.variables, &spec.design)?;
    let manifest = Manifest::new(spec, points.len(), opts.shard)?;
    std::fs::create_dir_all(&opts.out_dir).map_err(|e| SweepError::io(&opts.out_dir, e))?;
    manifest.check_or_write(&opts.out_dir)?;
    let mut journal = store::Journal::open(&opts.out_dir)?;
    let mine: Vec<usize> = (0..points.len())
        .filter(|i| opts.shard.is_none_or(|s| s.contains(*i)))
        .collect();
    let pending: Vec<usize> = mine.iter().copied().filter(|i| !journal.has(*i)).collect();
    let resumed = mine.len() - pending.len();
    let total = mine.len();
    progress(Progress {
        done: resumed,
        total,
        resumed,
    });
    let mut builder = rayon::ThreadPoolBuilder::new();
    if let Some(t) = opts.threads {
        if t == 0 {
            return Err(SweepError::Spec("--threads must be at least 1".into()));
        }
        builder = builder.num_threads(t);
    }
    let pool = builder
        .build()
        .map_err(|e| SweepError::Spec(format!("cannot start the worker threads: {e}")))?;
    let (tx, rx) = std::sync::mpsc::channel::<RunRecord>();
    let mut ran = 0usize;
    let mut write_err: Option<SweepError> = None;
    std::thread::scope(|scope| {
        let pending = &pending;
        let points = &points;
        scope.spawn(move || {
            use rayon::prelude::*;
            pool.install(|| {
                pending
                    .par_iter()
                    .with_max_len(1)
                    .for_each_with(tx, |tx, &i| {
                        if control.cancel.load(Ordering::Relaxed) {
                            return;
                        }
                        if let Some(rec) = run_one(spec, i, &points[i], control) {
                            let _ = tx.send(rec);
                        }
                    });
            });
        });
        for rec in rx {
            if write_err.is_none()
                && let Err(e) = journal.append(&rec)
            {
                write_err = Some(e);
                control.cancel.store(true, Ordering::Relaxed);
            }
            ran += 1;
            progress(Progress {
                done: resumed + ran,
                total,
                resumed,
            });
        }
    });
    if let Some(e) = write_err {
        return Err(e);
    }
    let interrupted = resumed + ran < total;
    let records = read_journal(&opts.out_dir)?;
    let summary = write_outputs(&opts.out_dir, &manifest, &records, opts.plots)?;
    Ok(SweepResult {
        summary,
        ran,
        interrupted,
    })
}
