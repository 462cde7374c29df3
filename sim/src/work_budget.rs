//! The work a run will take, estimated before it starts, and the budget it must fit (issue 14:
//! the worst `sim.dt_s` × `sim.max_time_s` pair a scene allows is ≈ 38 h of run, and a 10⁻⁵ s
//! quadrotor step filled memory whatever the output rate). The estimate reads the built
//! simulation itself: its step, its time limit, its output interval and the series one output
//! tick records (one dry [`Simulation::record`] into a counter), so it needs no vehicle-specific
//! code. `voltwake run` and `voltwake validate` refuse a run over the budget with the figures and
//! the flag that raises it; the limits are listed in `docs/limits.md`.

use crate::events::Level;
use crate::recorder::Recorder;
use crate::runner::Simulation;

/// Bytes one recorded scalar sample costs in memory (time and value as f64): the in-memory
/// series every run keeps for its metrics, and the CSV recorder when `--csv` is given.
pub const MEMORY_BYTES_PER_SAMPLE: u64 = 16;
/// Bytes one scalar sample costs in an `.rrd` (time and value columns, before compression,
/// which the recorder's file does not apply) and one pose (translation, rotation, time).
pub const RRD_BYTES_PER_SAMPLE: u64 = 16;
pub const RRD_BYTES_PER_POSE: u64 = 64;

/// What a run will take at most (its mission may end earlier than its time limit).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WorkEstimate {
    pub dt_s: f64,
    pub max_time_s: f64,
    /// Integration steps to the time limit.
    pub ticks: u64,
    /// Output (recording) ticks.
    pub output_ticks: u64,
    /// Scalar series and poses one output tick records.
    pub series: u64,
    pub poses: u64,
    /// Scalar samples of the whole run (every series at every output tick).
    pub samples: u64,
}

impl WorkEstimate {
    /// Memory of the recorded series: the in-memory copy, and a second for CSV.
    pub fn memory_bytes(&self, csv: bool) -> u64 {
        self.samples
            .saturating_mul(MEMORY_BYTES_PER_SAMPLE)
            .saturating_mul(if csv { 2 } else { 1 })
    }
    /// Size of the `.rrd` recording.
    pub fn recording_bytes(&self) -> u64 {
        self.samples
            .saturating_mul(RRD_BYTES_PER_SAMPLE)
            .saturating_add(
                self.output_ticks
                    .saturating_mul(self.poses)
                    .saturating_mul(RRD_BYTES_PER_POSE),
            )
    }
}

/// Counts what one output tick records.
#[derive(Default)]
struct Counter {
    scalars: u64,
    poses: u64,
}

impl Recorder for Counter {
    fn wants_geometry(&self) -> bool {
        false
    }
    fn set_time(&mut self, _t_s: f64) {}
    fn scalar(&mut self, _path: &str, _value: f64) {
        self.scalars += 1;
    }
    fn pose(&mut self, _path: &str, _pos: [f64; 3], _q: [f64; 4]) {
        self.poses += 1;
    }
    fn event(&mut self, _path: &str, _level: Level, _text: &str) {}
}

/// Estimate the work of running `sim` to its time limit.
pub fn estimate(sim: &dyn Simulation) -> WorkEstimate {
    let dt_s = sim.dt_s();
    let max_time_s = sim.max_time_s();
    let ticks_f = (max_time_s / dt_s).ceil();
    let ticks = if ticks_f.is_finite() && ticks_f >= 0.0 {
        ticks_f.min(u64::MAX as f64) as u64
    } else {
        u64::MAX
    };
    let output_ticks = (ticks / sim.output_every_ticks().max(1)).saturating_add(1);
    let mut c = Counter::default();
    sim.record(&mut c);
    WorkEstimate {
        dt_s,
        max_time_s,
        ticks,
        output_ticks,
        series: c.scalars,
        poses: c.poses,
        samples: output_ticks.saturating_mul(c.scalars),
    }
}

/// The limits a run must fit; each has a command-line flag (`voltwake run --max-ticks`,
/// `--max-memory-mb`, `--max-rrd-mb`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WorkBudget {
    pub max_ticks: u64,
    pub max_memory_bytes: u64,
    pub max_recording_bytes: u64,
}

impl Default for WorkBudget {
    /// 20 million steps (minutes for the heaviest vehicle; the longest shipped scene, the
    /// e-Genius single-pilot range flight, is 200,000), 4 GiB of series in memory, 2 GiB of
    /// recording.
    fn default() -> Self {
        Self {
            max_ticks: 20_000_000,
            max_memory_bytes: 4 << 30,
            max_recording_bytes: 2 << 30,
        }
    }
}

#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{0}")]
pub struct OverBudget(pub String);

impl WorkBudget {
    /// Refuse a run whose estimate exceeds the budget: which limit, the figures, and what
    /// raises it or makes the run smaller. `csv` and `recording` say which outputs are asked.
    pub fn check(&self, e: &WorkEstimate, csv: bool, recording: bool) -> Result<(), OverBudget> {
        use crate::input_file::human_bytes;
        if e.ticks > self.max_ticks {
            return Err(OverBudget(format!(
                "the run would take up to {} steps (sim.max_time_s = {} s at sim.dt_s = {} s), over \
                 the budget of {}: raise it with --max-ticks, or lower sim.max_time_s / raise \
                 sim.dt_s (--set sim.max_time_s=…)",
                e.ticks, e.max_time_s, e.dt_s, self.max_ticks
            )));
        }
        let mem = e.memory_bytes(csv);
        if mem > self.max_memory_bytes {
            return Err(OverBudget(format!(
                "the run would keep up to {} samples ({} series × {} output ticks), {} in memory, \
                 over the budget of {}: raise it with --max-memory-mb, or record less often \
                 (--set sim.output_hz=…)",
                e.samples,
                e.series,
                e.output_ticks,
                human_bytes(mem),
                human_bytes(self.max_memory_bytes)
            )));
        }
        let rrd = e.recording_bytes();
        if recording && rrd > self.max_recording_bytes {
            return Err(OverBudget(format!(
                "the recording would be about {} ({} samples, {} poses per output tick), over the \
                 budget of {}: raise it with --max-rrd-mb, record less often (--set \
                 sim.output_hz=…) or run with --no-record",
                human_bytes(rrd),
                e.samples,
                e.poses,
                human_bytes(self.max_recording_bytes)
            )));
        }
        Ok(())
    }
}
