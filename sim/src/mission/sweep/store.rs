//! What a sweep keeps on disk, in its output folder:
//!
//! - `sweep.json` — the manifest: scene (path, name, content hash), variables, design, run count,
//!   shard. A folder holds one sweep (one shard of it); resuming checks the manifest matches.
//! - `runs.jsonl` — the journal: one JSON line per finished run, appended and flushed as each
//!   run finishes (in completion order). It is the source of everything else.
//! - `runs.csv` — one row per run, sorted by run index: `run`, `status`, `outcome`, the varied
//!   values, every scalar metric (flattened: `max_temp_c.battery`, `outcome.t_s`; lists as
//!   `<name>.count`; `limits_exceeded` lists the components), `reason` last.
//! - `summary.json` — counts, failures with reasons, the metric's range, runs below the 30 %
//!   landing SOC, runs that exceeded a temperature limit, the plot files.

use super::{
    Design, MIN_LANDING_SOC, RunRecord, RunStatus, Shard, SweepError, SweepSpec, Variable,
};
use serde::{Deserialize, Serialize};
use std::collections::{BTreeMap, BTreeSet};
use std::io::Write;
use std::path::Path;

pub const MANIFEST: &str = "sweep.json";
pub const JOURNAL: &str = "runs.jsonl";
pub const RUNS_CSV: &str = "runs.csv";
pub const SUMMARY: &str = "summary.json";

const FORMAT: &str = "voltwake-sweep";

/// FNV-1a, 64 bit: a stable content hash (the same on every platform and Rust version).
fn fnv1a(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325u64, |h, b| {
        (h ^ *b as u64).wrapping_mul(0x0000_0100_0000_01b3)
    })
}

/// The sweep a folder holds.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Manifest {
    pub format: String,
    pub version: u32,
    /// Scene file as given on the command line (informative: shards may run elsewhere).
    pub scene: String,
    pub scene_name: String,
    /// FNV-1a hash of the scene file's bytes.
    pub scene_hash: String,
    pub variables: Vec<Variable>,
    pub design: Design,
    pub metric: String,
    pub total_runs: usize,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub shard: Option<Shard>,
}

impl Manifest {
    pub fn new(
        spec: &SweepSpec,
        total_runs: usize,
        shard: Option<Shard>,
    ) -> Result<Self, SweepError> {
        let bytes = crate::input_file::read_bounded(&spec.scene, crate::input_file::MAX_TEXT_BYTES)
            .map_err(|e| SweepError::io(&spec.scene, e))?;
        let loaded = crate::scenario::load_scene(&spec.scene)?;
        Ok(Self {
            format: FORMAT.into(),
            version: 1,
            scene: spec.scene.display().to_string(),
            scene_name: loaded.scene.name,
            scene_hash: format!("{:016x}", fnv1a(&bytes)),
            variables: spec.variables.clone(),
            design: spec.design.clone(),
            metric: spec.metric.clone(),
            total_runs,
            shard,
        })
    }

    /// Same design over the same scene (path, metric and shard aside).
    pub fn same_sweep(&self, o: &Manifest) -> Option<String> {
        if self.scene_hash != o.scene_hash {
            return Some(format!(
                "the scene file differs (content hash {} vs {})",
                self.scene_hash, o.scene_hash
            ));
        }
        if self.variables != o.variables {
            return Some("the varied fields or their ranges differ".into());
        }
        if self.design != o.design {
            return Some("the design (grid / --lhs N --seed S) differs".into());
        }
        if self.total_runs != o.total_runs {
            return Some("the number of runs differs".into());
        }
        None
    }

    pub fn read(dir: &Path) -> Result<Self, SweepError> {
        let p = dir.join(MANIFEST);
        let text = crate::input_file::read_text(&p).map_err(|e| SweepError::io(&p, e))?;
        let m: Manifest = serde_json::from_str(&text).map_err(|e| SweepError::io(&p, e))?;
        if m.format != FORMAT {
            return Err(SweepError::io(&p, "not a voltwake sweep manifest"));
        }
        Ok(m)
    }

    pub(crate) fn write(&self, dir: &Path) -> Result<(), SweepError> {
        let p = dir.join(MANIFEST);
        let text = serde_json::to_string_pretty(self).expect("manifest serialises") + "\n";
        crate::assets::write_atomic(&p, text.as_bytes()).map_err(|e| SweepError::io(&p, e))
    }

    /// Resume check: a folder with a manifest must hold this very sweep (and shard).
    pub(crate) fn check_or_write(&self, dir: &Path) -> Result<(), SweepError> {
        if dir.join(MANIFEST).exists() {
            let old = Manifest::read(dir)?;
            let why = self
                .same_sweep(&old)
                .or_else(|| (old.shard != self.shard).then(|| "it holds another shard".to_owned()));
            if let Some(why) = why {
                return Err(SweepError::Spec(format!(
                    "{} already holds a different sweep ({why}); choose another --out or delete it",
                    dir.display()
                )));
            }
        }
        self.write(dir)
    }
}

/// The append-only journal of finished runs.
pub(crate) struct Journal {
    file: std::fs::File,
    path: std::path::PathBuf,
    done: BTreeSet<usize>,
}

impl Journal {
    pub(crate) fn open(dir: &Path) -> Result<Self, SweepError> {
        let path = dir.join(JOURNAL);
        let text = journal_text(&path)?;
        let done = parse_journal(&text).iter().map(|r| r.run).collect();
        // A line cut short by a hard kill is skipped when reading; start on a fresh line.
        let needs_newline = !text.is_empty() && !text.ends_with('\n');
        let mut file = std::fs::OpenOptions::new()
            .create(true)
            .append(true)
            .open(&path)
            .map_err(|e| SweepError::io(&path, e))?;
        if needs_newline {
            file.write_all(b"\n")
                .map_err(|e| SweepError::io(&path, e))?;
        }
        Ok(Self { file, path, done })
    }
    pub(crate) fn has(&self, run: usize) -> bool {
        self.done.contains(&run)
    }
    pub(crate) fn append(&mut self, rec: &RunRecord) -> Result<(), SweepError> {
        let mut line = serde_json::to_string(rec).map_err(|e| SweepError::io(&self.path, e))?;
        line.push('\n');
        self.file
            .write_all(line.as_bytes())
            .and_then(|_| self.file.flush())
            .map_err(|e| SweepError::io(&self.path, e))?;
        self.done.insert(rec.run);
        Ok(())
    }
}

/// Every run recorded in a folder's journal, sorted by run index (the first record of a run
/// wins; unreadable lines, e.g. one cut short by a hard kill, are skipped).
pub fn read_journal(dir: &Path) -> Result<Vec<RunRecord>, SweepError> {
    Ok(parse_journal(&journal_text(&dir.join(JOURNAL))?))
}

/// The journal's text (empty when there is none yet), read within the CSV size limit.
fn journal_text(path: &Path) -> Result<String, SweepError> {
    match crate::input_file::read_text_bounded(path, crate::input_file::MAX_CSV_BYTES) {
        Ok(t) => Ok(t),
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => Ok(String::new()),
        Err(e) => Err(SweepError::io(path, e)),
    }
}

fn parse_journal(text: &str) -> Vec<RunRecord> {
    let mut by_run: BTreeMap<usize, RunRecord> = BTreeMap::new();
    for line in text.lines().filter(|l| !l.trim().is_empty()) {
        if let Ok(r) = serde_json::from_str::<RunRecord>(line) {
            by_run.entry(r.run).or_insert(r);
        }
    }
    by_run.into_values().collect()
}

/// A CSV cell.
#[derive(Debug, Clone, PartialEq)]
pub enum Cell {
    Num(f64),
    Text(String),
    Empty,
}

impl Cell {
    fn render(&self) -> String {
        match self {
            Cell::Num(v) => format!("{v}"),
            Cell::Text(s) => s.clone(),
            Cell::Empty => String::new(),
        }
    }
    pub fn as_f64(&self) -> Option<f64> {
        match self {
            Cell::Num(v) => Some(*v),
            _ => None,
        }
    }
}

/// Flatten a metrics object into dotted scalar columns.
pub fn flatten_metrics(m: &serde_json::Map<String, serde_json::Value>) -> BTreeMap<String, Cell> {
    fn walk(prefix: &str, v: &serde_json::Value, out: &mut BTreeMap<String, Cell>) {
        use serde_json::Value as V;
        match v {
            V::Object(o) => {
                for (k, x) in o {
                    let key = if prefix.is_empty() {
                        k.clone()
                    } else {
                        format!("{prefix}.{k}")
                    };
                    walk(&key, x, out);
                }
            }
            V::Number(n) => {
                out.insert(prefix.to_owned(), n.as_f64().map_or(Cell::Empty, Cell::Num));
            }
            V::Bool(b) => {
                out.insert(prefix.to_owned(), Cell::Num(if *b { 1.0 } else { 0.0 }));
            }
            V::String(s) => {
                out.insert(prefix.to_owned(), Cell::Text(s.clone()));
            }
            V::Null => {
                out.insert(prefix.to_owned(), Cell::Empty);
            }
            V::Array(a) => {
                out.insert(format!("{prefix}.count"), Cell::Num(a.len() as f64));
            }
        }
    }
    let mut out = BTreeMap::new();
    walk("", &serde_json::Value::Object(m.clone()), &mut out);
    if m.contains_key("limit_exceedances") {
        out.insert("limits_exceeded".into(), Cell::Text(exceeded_components(m)));
    }
    out
}

/// Components that exceeded a temperature limit, sorted and joined by `+` (empty: none).
pub fn exceeded_components(m: &serde_json::Map<String, serde_json::Value>) -> String {
    let set: BTreeSet<String> = m
        .get("limit_exceedances")
        .and_then(|v| v.as_array())
        .map(|a| {
            a.iter()
                .filter_map(|e| {
                    e.get("component")
                        .and_then(|c| c.as_str())
                        .map(str::to_owned)
                })
                .collect()
        })
        .unwrap_or_default();
    set.into_iter().collect::<Vec<_>>().join("+")
}

/// The value of a metric in a run (dotted path), if numeric.
pub fn metric_value(r: &RunRecord, metric: &str) -> Option<f64> {
    let v = serde_json::Value::Object(r.metrics.clone());
    crate::metrics::lookup(&v, metric).and_then(|x| x.as_f64())
}

fn write_csv(path: &Path, m: &Manifest, records: &[RunRecord]) -> Result<(), SweepError> {
    let flat: Vec<BTreeMap<String, Cell>> = records
        .iter()
        .map(|r| flatten_metrics(&r.metrics))
        .collect();
    let keys: BTreeSet<&String> = flat.iter().flat_map(|f| f.keys()).collect();
    let mut w = csv::WriterBuilder::new().from_writer(Vec::new());
    let mut header: Vec<String> = vec!["run".into(), "status".into(), "outcome".into()];
    header.extend(m.variables.iter().map(|v| v.path.clone()));
    header.extend(keys.iter().map(|k| (*k).clone()));
    header.push("reason".into());
    let err = |e: csv::Error| SweepError::io(path, e);
    w.write_record(&header).map_err(err)?;
    for (r, f) in records.iter().zip(&flat) {
        let mut row: Vec<String> = vec![
            r.run.to_string(),
            serde_json::to_value(r.status)
                .ok()
                .and_then(|v| v.as_str().map(str::to_owned))
                .unwrap_or_default(),
            r.outcome.clone(),
        ];
        row.extend(r.values.iter().map(|v| format!("{v}")));
        row.extend(
            keys.iter()
                .map(|k| f.get(*k).map(Cell::render).unwrap_or_default()),
        );
        row.push(r.reason.clone().unwrap_or_default());
        w.write_record(&row).map_err(err)?;
    }
    let bytes = w.into_inner().map_err(|e| SweepError::io(path, e))?;
    crate::assets::write_atomic(path, &bytes).map_err(|e| SweepError::io(path, e))
}

/// A run named in the summary.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RunRef {
    pub run: usize,
    pub values: Vec<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub value: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub detail: Option<String>,
}

#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MetricStats {
    pub runs: usize,
    pub min: f64,
    pub min_run: usize,
    pub max: f64,
    pub max_run: usize,
    pub mean: f64,
}

/// `summary.json`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Summary {
    pub scene: String,
    pub scene_name: String,
    pub variables: Vec<String>,
    pub design: Design,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub shard: Option<Shard>,
    pub metric: String,
    /// Runs of the whole sweep.
    pub total_runs: usize,
    /// Runs this folder is responsible for (its shard, or all).
    pub runs_in_scope: usize,
    pub runs_done: usize,
    pub completed: usize,
    pub ended_early: usize,
    pub failed: usize,
    /// Runs of the scope not done yet (interrupted, or shards missing from a merge).
    pub missing: usize,
    pub missing_runs: Vec<usize>,
    pub metric_stats: Option<MetricStats>,
    pub min_landing_soc: f64,
    /// Runs whose `final_soc` is below the minimum landing SOC.
    pub below_min_landing_soc: Vec<RunRef>,
    /// Runs that exceeded a temperature limit (`detail`: the components).
    pub limit_exceeded: Vec<RunRef>,
    /// Failed runs with their reasons.
    pub failures: Vec<RunRef>,
    pub plots: Vec<String>,
}

/// Write `runs.csv`, `summary.json` and (optionally) the plots for the records of a folder.
pub fn write_outputs(
    dir: &Path,
    m: &Manifest,
    records: &[RunRecord],
    plots: bool,
) -> Result<Summary, SweepError> {
    write_csv(&dir.join(RUNS_CSV), m, records)?;
    let in_scope: Vec<usize> = (0..m.total_runs)
        .filter(|i| m.shard.is_none_or(|s| s.contains(*i)))
        .collect();
    let done: BTreeSet<usize> = records.iter().map(|r| r.run).collect();
    let missing: Vec<usize> = in_scope
        .iter()
        .copied()
        .filter(|i| !done.contains(i))
        .collect();
    let count = |s: RunStatus| records.iter().filter(|r| r.status == s).count();
    let vals: Vec<(usize, f64)> = records
        .iter()
        .filter(|r| r.status != RunStatus::Failed)
        .filter_map(|r| metric_value(r, &m.metric).map(|v| (r.run, v)))
        .collect();
    let metric_stats = (!vals.is_empty()).then(|| {
        let (min_run, min) =
            vals.iter().copied().fold(
                (0, f64::INFINITY),
                |a, (i, v)| if v < a.1 { (i, v) } else { a },
            );
        let (max_run, max) =
            vals.iter().copied().fold(
                (0, f64::NEG_INFINITY),
                |a, (i, v)| if v > a.1 { (i, v) } else { a },
            );
        MetricStats {
            runs: vals.len(),
            min,
            min_run,
            max,
            max_run,
            mean: vals.iter().map(|(_, v)| v).sum::<f64>() / vals.len() as f64,
        }
    });
    let below = records
        .iter()
        .filter(|r| r.status != RunStatus::Failed)
        .filter_map(|r| {
            metric_value(r, "final_soc")
                .filter(|v| *v < MIN_LANDING_SOC)
                .map(|v| RunRef {
                    run: r.run,
                    values: r.values.clone(),
                    value: Some(v),
                    detail: None,
                })
        })
        .collect();
    let limit_exceeded = records
        .iter()
        .filter_map(|r| {
            let c = exceeded_components(&r.metrics);
            (!c.is_empty()).then(|| RunRef {
                run: r.run,
                values: r.values.clone(),
                value: None,
                detail: Some(c),
            })
        })
        .collect();
    let failures = records
        .iter()
        .filter(|r| r.status == RunStatus::Failed)
        .map(|r| RunRef {
            run: r.run,
            values: r.values.clone(),
            value: None,
            detail: r.reason.clone(),
        })
        .collect();
    let mut plot_files = Vec::new();
    if plots {
        for j in 0..m.variables.len() {
            let name = super::plot::plot_metric(dir, m, records, j)?;
            plot_files.push(name);
        }
    }
    let summary = Summary {
        scene: m.scene.clone(),
        scene_name: m.scene_name.clone(),
        variables: m.variables.iter().map(|v| v.path.clone()).collect(),
        design: m.design.clone(),
        shard: m.shard,
        metric: m.metric.clone(),
        total_runs: m.total_runs,
        runs_in_scope: in_scope.len(),
        runs_done: records.len(),
        completed: count(RunStatus::Completed),
        ended_early: count(RunStatus::Ended),
        failed: count(RunStatus::Failed),
        missing: missing.len(),
        missing_runs: missing.iter().copied().take(1000).collect(),
        metric_stats,
        min_landing_soc: MIN_LANDING_SOC,
        below_min_landing_soc: below,
        limit_exceeded,
        failures,
        plots: plot_files,
    };
    let p = dir.join(SUMMARY);
    let text = serde_json::to_string_pretty(&summary).expect("summary serialises") + "\n";
    crate::assets::write_atomic(&p, text.as_bytes()).map_err(|e| SweepError::io(&p, e))?;
    Ok(summary)
}

/// Join the folders of a sweep's shards (or partial runs) into `out`: checks they hold the same
/// sweep, takes every run once (a run present twice must agree), and writes the journal,
/// `runs.csv`, `summary.json` and the plots there. Runs missing from every folder are listed in
/// the summary (`missing`); running the sweep again into `out` fills them in.
pub fn merge(dirs: &[&Path], out: &Path, plots: bool) -> Result<Summary, SweepError> {
    let Some(first) = dirs.first() else {
        return Err(SweepError::Spec(
            "sweep-merge: give at least one folder".into(),
        ));
    };
    let m0 = Manifest::read(first)?;
    let mut by_run: BTreeMap<usize, (RunRecord, &Path)> = BTreeMap::new();
    for d in dirs {
        let m = Manifest::read(d)?;
        if let Some(why) = m0.same_sweep(&m) {
            return Err(SweepError::Spec(format!(
                "{} and {} hold different sweeps: {why}",
                first.display(),
                d.display()
            )));
        }
        for r in read_journal(d)? {
            match by_run.get(&r.run) {
                Some((old, from)) if old != &r => {
                    return Err(SweepError::Spec(format!(
                        "run {} differs between {} and {}",
                        r.run,
                        from.display(),
                        d.display()
                    )));
                }
                Some(_) => {}
                None => {
                    by_run.insert(r.run, (r, d));
                }
            }
        }
    }
    std::fs::create_dir_all(out).map_err(|e| SweepError::io(out, e))?;
    let mut merged = m0.clone();
    merged.shard = None;
    merged.write(out)?;
    let records: Vec<RunRecord> = by_run.into_values().map(|(r, _)| r).collect();
    let mut text = String::new();
    for r in &records {
        text.push_str(&serde_json::to_string(r).map_err(|e| SweepError::io(out, e))?);
        text.push('\n');
    }
    let jp = out.join(JOURNAL);
    crate::assets::write_atomic(&jp, text.as_bytes()).map_err(|e| SweepError::io(&jp, e))?;
    write_outputs(out, &merged, &records, plots)
}
