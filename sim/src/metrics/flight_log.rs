//! The common metrics accumulated online, at every simulation step (never from the recorded
//! series, so they do not change with the output rate): ground distance, battery energy, peak
//! temperatures and the periods above their limits, and the flown path for the terrain check,
//! kept at a fixed interval of simulated time. It also holds the vehicle's [`EventLog`]: the
//! limit crossings it sees, and whatever the vehicle pushes (phase, mode, segment changes).

use super::{CommonMetrics, LimitExceedance, METRICS_SCHEMA_VERSION};
use crate::events::{Event, EventLog, Level};
use crate::vehicle::terrain_view::{Clearance, TerrainView};
use std::collections::BTreeMap;

/// Interval of simulated time between two points of the path kept for the terrain check, s.
/// The check interpolates between points at the terrain grid's resolution, so this bounds how
/// much of a manoeuvre falls between two points, not the terrain resolution.
pub const PATH_INTERVAL_S: f64 = 0.1;

/// A temperature the vehicle models: its component name (the key under `max_temp_c`) and the
/// limit its asset declares, if any.
#[derive(Debug, Clone, PartialEq)]
pub struct TempChannel {
    pub component: String,
    pub limit_c: Option<f64>,
}

impl TempChannel {
    pub fn new(component: impl Into<String>, limit_c: Option<f64>) -> Self {
        Self {
            component: component.into(),
            limit_c,
        }
    }
}

#[derive(Debug, Clone)]
struct TempTrack {
    channel: TempChannel,
    max_c: f64,
    /// (start, peak) of a period above the limit still open.
    open: Option<(f64, f64)>,
    closed: Vec<LimitExceedance>,
}

impl TempTrack {
    fn exceedance(&self, start_s: f64, end_s: f64, max_c: f64, limit_c: f64) -> LimitExceedance {
        LimitExceedance {
            component: self.channel.component.clone(),
            start_s,
            duration_s: end_s - start_s,
            max_c,
            limit_c,
        }
    }

    /// Take a sample; the event text and level when it crosses the limit.
    fn sample(&mut self, t_s: f64, temp_c: f64) -> Option<(Level, String)> {
        if temp_c > self.max_c || self.max_c.is_nan() {
            self.max_c = temp_c;
        }
        let limit_c = self.channel.limit_c?;
        let name = &self.channel.component;
        match (self.open, temp_c > limit_c) {
            (None, true) => {
                self.open = Some((t_s, temp_c));
                Some((
                    Level::Warn,
                    format!("{name} above its {limit_c:.0} °C limit ({temp_c:.1} °C)"),
                ))
            }
            (Some((start, m)), true) => {
                self.open = Some((start, m.max(temp_c)));
                None
            }
            (Some((start, m)), false) => {
                let e = self.exceedance(start, t_s, m, limit_c);
                let text = format!(
                    "{name} back below its {limit_c:.0} °C limit after {:.1} s (peak {m:.1} °C)",
                    e.duration_s
                );
                self.closed.push(e);
                self.open = None;
                Some((Level::Info, text))
            }
            (None, false) => None,
        }
    }
}

/// What one simulation step did, as the common metrics need it.
#[derive(Debug, Clone, Copy)]
pub struct StepSample<'a> {
    /// Simulated time at the end of the step, s.
    pub t_end_s: f64,
    pub dt_s: f64,
    /// Ground distance covered in the step (the vehicle's own geodesy), m.
    pub ground_step_m: f64,
    /// Position at the end of the step, local ENU, m.
    pub pos_enu_m: [f64; 3],
    /// Power at the battery terminals over the step, W (positive discharging; 0 without a battery).
    pub battery_power_w: f64,
    /// Temperatures at the end of the step, °C, in the order of the log's channels.
    pub temps_c: &'a [f64],
}

/// Online accumulator of the common metrics of one flown vehicle.
#[derive(Debug, Clone)]
pub struct FlightLog {
    t_s: f64,
    distance_m: f64,
    battery_energy_j: f64,
    temps: Vec<TempTrack>,
    path_enu_m: Vec<[f64; 3]>,
    last_pos_enu_m: [f64; 3],
    next_path_t_s: f64,
    events: EventLog,
    limits_path: String,
}

impl FlightLog {
    /// A log starting at `start_enu_m` (time 0) with the starting temperatures of `channels`.
    pub fn new(start_enu_m: [f64; 3], channels: Vec<TempChannel>, start_temps_c: &[f64]) -> Self {
        let mut temps: Vec<TempTrack> = channels
            .into_iter()
            .map(|channel| TempTrack {
                channel,
                max_c: f64::NAN,
                open: None,
                closed: Vec::new(),
            })
            .collect();
        let mut events = EventLog::default();
        for (t, c) in temps.iter_mut().zip(start_temps_c) {
            if let Some((level, text)) = t.sample(0.0, *c) {
                events.push(0.0, "limits", level, text);
            }
        }
        Self {
            t_s: 0.0,
            distance_m: 0.0,
            battery_energy_j: 0.0,
            temps,
            path_enu_m: vec![start_enu_m],
            last_pos_enu_m: start_enu_m,
            next_path_t_s: PATH_INTERVAL_S,
            events,
            limits_path: "limits".into(),
        }
    }

    /// Log limit crossings under `path` (default `limits`; a lift+cruise strategy its own).
    pub fn with_limits_path(mut self, path: &str) -> Self {
        self.limits_path = path.to_owned();
        self
    }

    /// Push an event of the vehicle (logged by the runner at `t_s`).
    pub fn event(&mut self, t_s: f64, path: &str, level: Level, text: impl Into<String>) {
        self.events.push(t_s, path, level, text);
    }

    /// The events pushed since the last call, in time order.
    pub fn take_events(&mut self) -> Vec<Event> {
        self.events.take()
    }

    /// Account for one simulation step.
    pub fn step(&mut self, s: &StepSample) {
        self.t_s = s.t_end_s;
        self.distance_m += s.ground_step_m;
        self.battery_energy_j += s.battery_power_w * s.dt_s;
        for (t, c) in self.temps.iter_mut().zip(s.temps_c) {
            if let Some((level, text)) = t.sample(s.t_end_s, *c) {
                self.events.push(s.t_end_s, &self.limits_path, level, text);
            }
        }
        self.last_pos_enu_m = s.pos_enu_m;
        // A tolerance of a thousandth of a step keeps accumulated float time on the grid.
        if s.t_end_s + 1e-3 * s.dt_s >= self.next_path_t_s {
            self.path_enu_m.push(s.pos_enu_m);
            self.next_path_t_s =
                ((s.t_end_s / PATH_INTERVAL_S + 1e-6).floor() + 1.0) * PATH_INTERVAL_S;
        }
    }

    pub fn distance_m(&self) -> f64 {
        self.distance_m
    }

    /// Net energy delivered at the battery terminals so far, J (discharge less charge).
    pub fn battery_energy_j(&self) -> f64 {
        self.battery_energy_j
    }

    /// The kept path, with the present position as its last point.
    pub fn path_enu_m(&self) -> Vec<[f64; 3]> {
        let mut p = self.path_enu_m.clone();
        if p.last() != Some(&self.last_pos_enu_m) {
            p.push(self.last_pos_enu_m);
        }
        p
    }

    /// Peak temperature of each channel, °C.
    pub fn max_temp_c(&self) -> BTreeMap<String, f64> {
        self.temps
            .iter()
            .filter(|t| t.max_c.is_finite())
            .map(|t| (t.channel.component.clone(), t.max_c))
            .collect()
    }

    /// The periods above the limits, earliest first; a period still open lasts to now.
    pub fn limit_exceedances(&self) -> Vec<LimitExceedance> {
        let mut out: Vec<LimitExceedance> = Vec::new();
        for t in &self.temps {
            out.extend(t.closed.iter().cloned());
            if let (Some((start, m)), Some(limit)) = (t.open, t.channel.limit_c) {
                out.push(t.exceedance(start, self.t_s, m, limit));
            }
        }
        out.sort_by(|a, b| a.start_s.total_cmp(&b.start_s));
        out
    }

    /// The common metrics of the run so far, with the terrain check of the kept path.
    pub fn common(
        &self,
        terrain: &TerrainView,
        flight_time_s: f64,
        final_soc: f64,
        final_available_energy_kwh: f64,
    ) -> (CommonMetrics, Clearance) {
        let clearance = terrain.clearance(&self.path_enu_m());
        let temp_limits_c = self
            .temps
            .iter()
            .filter_map(|t| Some((t.channel.component.clone(), t.channel.limit_c?)))
            .collect();
        let m = CommonMetrics {
            metrics_schema: METRICS_SCHEMA_VERSION,
            flight_time_s,
            distance_m: self.distance_m,
            final_soc,
            final_available_energy_kwh,
            energy_used_kwh: self.battery_energy_j / 3.6e6,
            min_agl_m: clearance.min_agl_m,
            min_agl_resolution: clearance.min_agl_resolution.clone(),
            min_agl_warning: clearance.min_agl_warning.clone(),
            terrain_coverage: clearance.coverage,
            terrain_coverage_by_resolution: clearance.by_resolution.clone(),
            terrain_unchecked_fraction: (1.0 - clearance.coverage).clamp(0.0, 1.0),
            terrain_checked_length_m: clearance.checked_length_m,
            terrain_note: clearance.note.clone(),
            max_temp_c: self.max_temp_c(),
            temp_limits_c,
            limit_exceedances: self.limit_exceedances(),
        };
        (m, clearance)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn log_of(temps: &[f64], limit: f64) -> FlightLog {
        let mut log = FlightLog::new(
            [0.0; 3],
            vec![TempChannel::new("battery", Some(limit))],
            &temps[..1],
        );
        for (i, c) in temps.iter().enumerate().skip(1) {
            log.step(&StepSample {
                t_end_s: i as f64,
                dt_s: 1.0,
                ground_step_m: 10.0,
                pos_enu_m: [10.0 * i as f64, 0.0, 100.0],
                battery_power_w: 3600.0,
                temps_c: &[*c],
            });
        }
        log
    }

    #[test]
    fn exceedance_periods_at_the_step() {
        let log = log_of(&[50., 61., 65., 59., 50., 70., 72., 71., 73., 74.], 60.0);
        let e = log.limit_exceedances();
        assert_eq!(e.len(), 2);
        assert_eq!(
            (e[0].start_s, e[0].duration_s, e[0].max_c),
            (1.0, 2.0, 65.0)
        );
        // still open at the end: lasts to the last step
        assert_eq!(
            (e[1].start_s, e[1].duration_s, e[1].max_c),
            (5.0, 4.0, 74.0)
        );
        assert_eq!(log.max_temp_c()["battery"], 74.0);
        // two crossings up (WARN), one back down (INFO), at the steps they happened
        let mut log = log;
        let ev: Vec<(f64, Level)> = log.take_events().iter().map(|e| (e.t_s, e.level)).collect();
        assert_eq!(
            ev,
            [(1.0, Level::Warn), (3.0, Level::Info), (5.0, Level::Warn)]
        );
    }

    #[test]
    fn energy_distance_and_path() {
        let log = log_of(&[20.0; 11], 60.0);
        // 10 steps of 1 s at 3.6 kW = 36 kJ = 0.01 kWh; 10 m per step
        assert!((log.battery_energy_j() - 36_000.0).abs() < 1e-9);
        assert_eq!(log.distance_m(), 100.0);
        // 1 s steps are coarser than the path interval: every step is kept, start included
        assert_eq!(log.path_enu_m().len(), 11);
        assert!(log.limit_exceedances().is_empty());
    }

    #[test]
    fn path_is_kept_at_a_fixed_interval_whatever_the_step() {
        for dt in [0.001, 0.002, 0.01, 0.05] {
            let mut log = FlightLog::new([0.0; 3], vec![], &[]);
            let n = (10.0 / dt) as usize;
            for i in 1..=n {
                let t = i as f64 * dt;
                log.step(&StepSample {
                    t_end_s: t,
                    dt_s: dt,
                    ground_step_m: dt,
                    pos_enu_m: [t, 0.0, 0.0],
                    battery_power_w: 0.0,
                    temps_c: &[],
                });
            }
            // 10 s at 0.1 s: the start and 100 points
            assert_eq!(log.path_enu_m().len(), 101, "dt {dt}");
        }
    }
}
