//! The runner: steps a built [`Simulation`] at fixed integer ticks to the end of its mission (or
//! to an event that ends it), feeds the recorder at every output tick, and returns a report.
//! The CLI, the editor and the tests all call [`run`].

use crate::events::{Event, Level};
use crate::recorder::{MemoryRecorder, MultiRecorder, Recorder};
use crate::time::Clock;
use serde::Serialize;

/// How a run ended.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Outcome {
    /// The mission was flown to its end.
    Completed { t_s: f64 },
    /// Stopped by the scene's `sim.max_time_s` (or the 12 h cap) before the mission ended.
    TimeLimit { t_s: f64 },
    /// The vehicle hit terrain or a building.
    Crashed { t_s: f64, what: String },
    /// The vehicle left the region where its inputs are defined (e.g. the airwake table).
    LeftDomain { t_s: f64, what: String },
    /// The battery (or fuel) could not deliver the power asked of it.
    EnergyExhausted { t_s: f64, what: String },
    /// The state became non-finite or ran away; stopped with a report instead of NaNs.
    Diverged { t_s: f64, what: String },
    /// A segment could not be trimmed at the conditions met in flight.
    Untrimmable { t_s: f64, what: String },
    /// Stopped on request (the editor's Cancel, Ctrl-C).
    Cancelled { t_s: f64 },
    /// Stopped because an output reached its budget (the recording's disk budget): what was
    /// recorded up to here is complete and kept.
    OutputLimit { t_s: f64, what: String },
}

impl Outcome {
    pub fn t_s(&self) -> f64 {
        match self {
            Outcome::Completed { t_s }
            | Outcome::TimeLimit { t_s }
            | Outcome::Cancelled { t_s }
            | Outcome::Crashed { t_s, .. }
            | Outcome::LeftDomain { t_s, .. }
            | Outcome::EnergyExhausted { t_s, .. }
            | Outcome::Diverged { t_s, .. }
            | Outcome::Untrimmable { t_s, .. }
            | Outcome::OutputLimit { t_s, .. } => *t_s,
        }
    }
    /// The level of the outcome's event: completion is routine, a physical end (terrain,
    /// energy, domain, time limit) must be seen, a divergence, untrimmable segment or crash is
    /// an error.
    pub fn level(&self) -> Level {
        match self {
            Outcome::Completed { .. } | Outcome::Cancelled { .. } => Level::Info,
            Outcome::TimeLimit { .. }
            | Outcome::LeftDomain { .. }
            | Outcome::EnergyExhausted { .. }
            | Outcome::OutputLimit { .. } => Level::Warn,
            Outcome::Crashed { .. } | Outcome::Diverged { .. } | Outcome::Untrimmable { .. } => {
                Level::Error
            }
        }
    }
    /// A run that should make a command-line tool exit non-zero.
    pub fn is_failure(&self) -> bool {
        matches!(
            self,
            Outcome::Diverged { .. } | Outcome::Untrimmable { .. } | Outcome::Cancelled { .. }
        )
    }
    pub fn describe(&self) -> String {
        match self {
            Outcome::Completed { t_s } => format!("completed at t = {t_s:.1} s"),
            Outcome::TimeLimit { t_s } => format!("stopped at the time limit, t = {t_s:.1} s"),
            Outcome::Crashed { t_s, what } => format!("crashed at t = {t_s:.2} s: {what}"),
            Outcome::LeftDomain { t_s, what } => {
                format!("left the modelled domain at t = {t_s:.2} s: {what}")
            }
            Outcome::EnergyExhausted { t_s, what } => {
                format!("energy exhausted at t = {t_s:.1} s: {what}")
            }
            Outcome::Diverged { t_s, what } => format!("diverged at t = {t_s:.3} s: {what}"),
            Outcome::Untrimmable { t_s, what } => format!("stopped at t = {t_s:.1} s: {what}"),
            Outcome::Cancelled { t_s } => format!("cancelled at t = {t_s:.1} s"),
            Outcome::OutputLimit { t_s, what } => format!("stopped at t = {t_s:.1} s: {what}"),
        }
    }
}

/// What one tick did.
#[derive(Debug, Clone, PartialEq)]
pub enum Step {
    Continue,
    /// The run ends with this outcome (after this tick is recorded).
    End(Outcome),
}

/// A built, runnable scene. Implemented per vehicle class (`vehicle::*`).
pub trait Simulation: Send {
    /// Integration step, s.
    fn dt_s(&self) -> f64;
    /// Advance one tick. `clock` holds the time at the *start* of the tick.
    fn step(&mut self, clock: &Clock) -> Step;
    /// Log the present state (all scalar series, poses) at an output tick.
    fn record(&self, rec: &mut dyn Recorder);
    /// Log static content once (terrain mesh, route, airports, buildings, wake slices).
    fn record_static(&self, rec: &mut dyn Recorder);
    /// The events pushed since the last call (the runner logs each at its own time after every
    /// step: [`crate::events`]).
    fn take_events(&mut self) -> Vec<Event> {
        Vec::new()
    }
    /// Metrics of the finished run, a JSON object: the common keys from the vehicle's
    /// [`crate::metrics::FlightLog`] (accumulated at the step, `docs/metrics.md`) and the class's
    /// own beside them; `series` holds the recorded outputs for what needs them.
    fn metrics(
        &self,
        series: &MemoryRecorder,
        outcome: &Outcome,
    ) -> serde_json::Map<String, serde_json::Value>;
    /// Upper bound on the simulated time, s (the runner stops there with `TimeLimit`).
    fn max_time_s(&self) -> f64;
    /// Output (recording) interval in ticks.
    fn output_every_ticks(&self) -> u64;
    /// Checks that need more than building, done before a run by `voltwake validate` (e.g. that
    /// every route segment trims at its planned conditions). A message naming the field on failure.
    fn preflight(&mut self) -> Result<(), String> {
        Ok(())
    }
    /// How a recording of this vehicle should open (views, tabs, plotted series): sent as the
    /// recording's blueprint by the Rerun recorder.
    fn layout(&self) -> Option<crate::recorder::layout::Layout> {
        None
    }
}

/// Cooperative cancellation and progress, shared with a UI or a signal handler.
#[derive(Debug, Default)]
pub struct RunControl {
    pub cancel: std::sync::atomic::AtomicBool,
    /// Progress as simulated time, in milliseconds (read by progress bars).
    pub sim_time_ms: std::sync::atomic::AtomicU64,
}

/// The result of a run.
#[derive(Debug, Clone)]
pub struct RunReport {
    pub outcome: Outcome,
    pub metrics: serde_json::Map<String, serde_json::Value>,
    pub series: MemoryRecorder,
    pub ticks: u64,
}

/// Run a simulation to its end. `extra` receives every output (Rerun, CSV); the in-memory series
/// used for the metrics are always kept.
pub fn run(
    sim: &mut dyn Simulation,
    extra: Option<&mut dyn Recorder>,
    control: Option<&RunControl>,
) -> RunReport {
    use std::sync::atomic::Ordering;
    let mut memory = MemoryRecorder::default();
    let mut clock = Clock::new(sim.dt_s());
    let every = sim.output_every_ticks().max(1);
    let max_ticks = (sim.max_time_s() / sim.dt_s()).ceil() as u64;
    let outcome;
    {
        let mut sinks = MultiRecorder::default();
        sinks.sinks.push(&mut memory);
        if let Some(e) = extra {
            sinks.sinks.push(e);
        }
        sinks.set_time(0.0);
        sim.record_static(&mut sinks);
        sim.record(&mut sinks);
        let emit = |sim: &mut dyn Simulation, sinks: &mut MultiRecorder| {
            for e in sim.take_events() {
                sinks.set_time(e.t_s);
                sinks.event(&e.path, e.level, &e.text);
            }
        };
        emit(sim, &mut sinks);
        loop {
            if let Some(c) = control
                && c.cancel.load(Ordering::Relaxed)
            {
                outcome = Outcome::Cancelled { t_s: clock.t_s() };
                break;
            }
            if clock.tick >= max_ticks {
                outcome = Outcome::TimeLimit { t_s: clock.t_s() };
                break;
            }
            let step = sim.step(&clock);
            clock.advance();
            emit(sim, &mut sinks);
            let end = matches!(step, Step::End(_));
            if end || clock.every(every) {
                sinks.set_time(clock.t_s());
                sim.record(&mut sinks);
                if let Some(c) = control {
                    c.sim_time_ms
                        .store((clock.t_s() * 1000.0) as u64, Ordering::Relaxed);
                }
                if !end && let Some(what) = sinks.stop_requested() {
                    outcome = Outcome::OutputLimit {
                        t_s: clock.t_s(),
                        what,
                    };
                    break;
                }
            }
            if let Step::End(o) = step {
                outcome = o;
                break;
            }
        }
        sinks.set_time(outcome.t_s());
        sinks.event("run/outcome", outcome.level(), &outcome.describe());
    }
    let mut metrics = sim.metrics(&memory, &outcome);
    metrics.insert(
        "outcome".into(),
        serde_json::to_value(&outcome).unwrap_or_default(),
    );
    RunReport {
        outcome,
        metrics,
        series: memory,
        ticks: clock.tick,
    }
}
