//! Discrete events of a run (phase and mode changes, segment ends, faults, saturation, limit
//! exceedances): one mechanism for every vehicle class. A simulation pushes them into an
//! [`EventLog`] during its step; the runner takes them after every step
//! ([`crate::runner::Simulation::take_events`]) and logs each to every recorder at the time it
//! happened, with its level (not at the next output tick, and not from `record`).

use serde::Serialize;

/// How much an event matters (the Rerun text-log level it is shown at).
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Level {
    /// Routine: a phase, mode or segment change, a touchdown.
    Info,
    /// Something a reviewer must see: a fault, actuator saturation, a temperature above its limit.
    Warn,
    /// The run cannot go on as planned.
    Error,
}

impl Level {
    pub fn name(self) -> &'static str {
        match self {
            Level::Info => "INFO",
            Level::Warn => "WARN",
            Level::Error => "ERROR",
        }
    }
}

/// One event: when, on which entity path, how much it matters, what happened.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Event {
    pub t_s: f64,
    pub path: String,
    pub level: Level,
    pub text: String,
}

/// Events pushed during a step, waiting for the runner.
#[derive(Debug, Clone, Default)]
pub struct EventLog {
    pending: Vec<Event>,
}

impl EventLog {
    pub fn push(&mut self, t_s: f64, path: &str, level: Level, text: impl Into<String>) {
        self.pending.push(Event {
            t_s,
            path: path.to_owned(),
            level,
            text: text.into(),
        });
    }

    /// The events pushed since the last call, in time order.
    pub fn take(&mut self) -> Vec<Event> {
        let mut v = std::mem::take(&mut self.pending);
        v.sort_by(|a, b| a.t_s.total_cmp(&b.t_s));
        v
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn take_returns_pending_events_in_time_order_once() {
        let mut log = EventLog::default();
        log.push(2.0, "a", Level::Warn, "later");
        log.push(1.0, "a", Level::Info, "earlier");
        let e = log.take();
        assert_eq!(
            e.iter().map(|e| e.text.as_str()).collect::<Vec<_>>(),
            ["earlier", "later"]
        );
        assert!(log.take().is_empty());
        assert!(Level::Warn > Level::Info && Level::Error > Level::Warn);
    }
}
