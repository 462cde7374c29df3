//! Per-tick trackers and the metrics JSON of a lift+cruise run (issue: fault metrics).
//!
//! The reference time is the fault time (or, for runs without a fault, the scene's
//! `reference_time_s`): "before" is the 5 s before it, "after" the 5 s after. Peaks are tracked
//! at every tick, not at the output rate, so short spikes are not missed.
//! - `peak_pitch_excursion_deg` / `peak_roll_excursion_deg`: largest |attitude − mean attitude
//!   of the 5 s before| during the 5 s after;
//! - `peak_heading_change_deg`: largest |heading − heading at the reference time| after it;
//! - `max_hover_drift_m`: largest horizontal distance from the hover station after it.
//! - `max_displacement_from_reference_m`: largest horizontal distance from the position at the
//!   reference time after it (the fault's own effect on position, without the hover capture);
//! - `max_altitude_change_m`: largest |altitude − altitude at the reference time| after it;
//! - `control_margins.<axis>`: the lift rotors' roll/pitch/yaw authority against the FCS demand
//!   (see [`crate::control::attainable`]), evaluated every `MARGIN_EVERY` ticks: the least
//!   margin over the run and after the reference time (N·m; negative: the demand was beyond
//!   what the rotors could give), when, the range and demand there, the margin at the first
//!   evaluation (trim) and the time the demand was unattainable;
//! - `saturation`: per actuator, seconds at each limit (collective stop, collective rate,
//!   motor torque), and the time any lift actuator was saturated (whole run, after reference);
//! - `assessment`: whether heading, position and altitude were kept after the reference time,
//!   graded against the ADS-33E-PRF hover mission-task element (§3.11.1: desired ±5° heading,
//!   ±3 ft position, ±2 ft altitude; adequate ±10°, ±6 ft, ±4 ft), and why, in words.
//! - `rotors[i].*_power_kw`: shaft power the motor of rotor i delivers (motor torque × speed,
//!   what its torque limit bounds; the rotor's aerodynamic power differs while the shaft speeds
//!   up or slows down); 9 = pusher.

use super::craft::{ActuatorSaturation, actuator_name};
use super::env::{DriveSample, PackModel};
use crate::airframe::lift_cruise::{N_LIFT, N_ROTORS};
use crate::control::attainable::AxisAuthority;
use crate::control::fcs::FcsMode;
use crate::rigid_body::RigidBodyState;
use crate::units::M_PER_FT;
use serde_json::{Map, Value, json};

/// Window either side of the reference time, s.
pub const WINDOW_S: f64 = 5.0;

#[derive(Debug, Clone)]
pub struct Trackers {
    pub ref_time_s: f64,
    pub fault_time_s: Option<f64>,
    pub flight_time_s: f64,
    sum_before: [f64; N_ROTORS],
    n_before: u64,
    sum_after: [f64; N_ROTORS],
    n_after: u64,
    peak_after_w: [f64; N_ROTORS],
    peak_winding_c: [f64; N_ROTORS],
    att_before_sum: [f64; 2],
    heading_ref: Option<f64>,
    peak_pitch_exc: f64,
    peak_roll_exc: f64,
    peak_heading: f64,
    max_drift_m: f64,
    pub min_soc: f64,
    pub final_soc: f64,
    pub initial_soc: f64,
    pub hover_capture_s: Option<f64>,
    peak_pack_power_w: f64,
    alt_ref_m: Option<f64>,
    max_alt_change_m: f64,
    drift_at_ref_m: Option<f64>,
    pos_ref_ne_m: Option<[f64; 2]>,
    max_disp_m: f64,
    margins: [MarginTrack; 3],
    /// Seconds at [collective stop, collective rate, torque] per actuator.
    sat_s: [[f64; 3]; N_ROTORS],
    any_lift_sat_s: f64,
    any_lift_sat_after_s: f64,
}

/// The control-margin record of one axis.
#[derive(Debug, Clone, Copy)]
struct MarginTrack {
    first: Option<AxisAuthority>,
    min: Option<(f64, AxisAuthority)>,
    min_after: Option<(f64, AxisAuthority)>,
    unattainable_s: f64,
    unattainable_after_s: f64,
}

impl Default for MarginTrack {
    fn default() -> Self {
        Self {
            first: None,
            min: None,
            min_after: None,
            unattainable_s: 0.0,
            unattainable_after_s: 0.0,
        }
    }
}

/// ADS-33E-PRF hover MTE (§3.11.1) performance bounds: heading deg, position m, altitude m.
pub const ADS33_HOVER_DESIRED: [f64; 3] = [5.0, 3.0 * M_PER_FT, 2.0 * M_PER_FT];
pub const ADS33_HOVER_ADEQUATE: [f64; 3] = [10.0, 6.0 * M_PER_FT, 4.0 * M_PER_FT];

/// How well a quantity was held, against the ADS-33E-PRF hover bounds.
pub fn grade(value: f64, axis: usize) -> &'static str {
    if !value.is_finite() {
        "not assessed"
    } else if value <= ADS33_HOVER_DESIRED[axis] {
        "desired"
    } else if value <= ADS33_HOVER_ADEQUATE[axis] {
        "adequate"
    } else {
        "beyond adequate"
    }
}

const AXES: [&str; 3] = ["roll", "pitch", "yaw"];

impl Trackers {
    pub fn new(ref_time_s: f64, fault_time_s: Option<f64>, initial_soc: f64) -> Self {
        Self {
            ref_time_s,
            fault_time_s,
            flight_time_s: 0.0,
            sum_before: [0.0; N_ROTORS],
            n_before: 0,
            sum_after: [0.0; N_ROTORS],
            n_after: 0,
            peak_after_w: [f64::NEG_INFINITY; N_ROTORS],
            peak_winding_c: [f64::NEG_INFINITY; N_ROTORS],
            att_before_sum: [0.0; 2],
            heading_ref: None,
            peak_pitch_exc: 0.0,
            peak_roll_exc: 0.0,
            peak_heading: 0.0,
            max_drift_m: 0.0,
            min_soc: initial_soc,
            final_soc: initial_soc,
            initial_soc,
            hover_capture_s: None,
            peak_pack_power_w: 0.0,
            alt_ref_m: None,
            max_alt_change_m: 0.0,
            drift_at_ref_m: None,
            pos_ref_ne_m: None,
            max_disp_m: 0.0,
            margins: [MarginTrack::default(); 3],
            sat_s: [[0.0; 3]; N_ROTORS],
            any_lift_sat_s: 0.0,
            any_lift_sat_after_s: 0.0,
        }
    }

    /// Actuator limits every tick; the control authority on the ticks it was evaluated
    /// (each evaluation stands for `margin_dt_s`).
    pub fn update_limits(
        &mut self,
        t_s: f64,
        dt_s: f64,
        sat: &[ActuatorSaturation; N_ROTORS],
        authority: Option<[AxisAuthority; 3]>,
        margin_dt_s: f64,
    ) {
        let after = t_s > self.ref_time_s;
        for (i, s) in sat.iter().enumerate() {
            for (k, on) in [s.collective_stop, s.collective_rate, s.torque]
                .into_iter()
                .enumerate()
            {
                if on {
                    self.sat_s[i][k] += dt_s;
                }
            }
        }
        if sat[..N_LIFT].iter().any(ActuatorSaturation::any) {
            self.any_lift_sat_s += dt_s;
            if after {
                self.any_lift_sat_after_s += dt_s;
            }
        }
        let Some(auth) = authority else { return };
        for (m, a) in self.margins.iter_mut().zip(auth) {
            let margin = a.margin_nm();
            if !margin.is_finite() {
                continue;
            }
            m.first.get_or_insert(a);
            if m.min.is_none_or(|(_, b)| margin < b.margin_nm()) {
                m.min = Some((t_s, a));
            }
            if after && m.min_after.is_none_or(|(_, b)| margin < b.margin_nm()) {
                m.min_after = Some((t_s, a));
            }
            if margin < 0.0 {
                m.unattainable_s += margin_dt_s;
                if after {
                    m.unattainable_after_s += margin_dt_s;
                }
            }
        }
    }

    pub fn on_mode_change(&mut self, t_s: f64, mode: FcsMode) {
        if mode == FcsMode::HoverHold && self.hover_capture_s.is_none() {
            self.hover_capture_s = Some(t_s);
        }
    }

    /// After the tick that started at `t_s` (windows are classified by the tick's start, so the
    /// first "after" tick is the one in which the fault acts).
    #[allow(clippy::too_many_arguments)]
    pub fn update(
        &mut self,
        t_s: f64,
        dt_s: f64,
        body: &RigidBodyState,
        drives: &[DriveSample; N_ROTORS],
        pack_power_w: f64,
        pack: &dyn PackModel,
        station_ne: [f64; 2],
    ) {
        self.flight_time_s = t_s + dt_s;
        self.peak_pack_power_w = self.peak_pack_power_w.max(pack_power_w);
        let soc = pack.soc();
        self.min_soc = self.min_soc.min(soc);
        self.final_soc = soc;
        for (i, d) in drives.iter().enumerate() {
            self.peak_winding_c[i] = self.peak_winding_c[i].max(d.winding_temp_c);
        }
        let r = self.ref_time_s;
        let (roll, pitch, yaw) = (body.euler_rad.x, body.euler_rad.y, body.euler_rad.z);
        if t_s > r - WINDOW_S && t_s <= r {
            for (i, d) in drives.iter().enumerate() {
                self.sum_before[i] += motor_power_w(d);
            }
            self.n_before += 1;
            self.att_before_sum[0] += pitch;
            self.att_before_sum[1] += roll;
            self.heading_ref = Some(yaw);
            self.alt_ref_m = Some(-body.pos_ned_m.z);
            self.pos_ref_ne_m = Some([body.pos_ned_m.x, body.pos_ned_m.y]);
            self.drift_at_ref_m = Some(
                ((body.pos_ned_m.x - station_ne[0]).powi(2)
                    + (body.pos_ned_m.y - station_ne[1]).powi(2))
                .sqrt(),
            );
        }
        if t_s > r {
            let ar = *self.alt_ref_m.get_or_insert(-body.pos_ned_m.z);
            self.max_alt_change_m = self.max_alt_change_m.max((-body.pos_ned_m.z - ar).abs());
            let pr = *self
                .pos_ref_ne_m
                .get_or_insert([body.pos_ned_m.x, body.pos_ned_m.y]);
            self.max_disp_m = self
                .max_disp_m
                .max((body.pos_ned_m.x - pr[0]).hypot(body.pos_ned_m.y - pr[1]));
            let hr = *self.heading_ref.get_or_insert(yaw);
            self.peak_heading = self
                .peak_heading
                .max(crate::frames::wrap_pi(yaw - hr).abs());
            let d = ((body.pos_ned_m.x - station_ne[0]).powi(2)
                + (body.pos_ned_m.y - station_ne[1]).powi(2))
            .sqrt();
            self.max_drift_m = self.max_drift_m.max(d);
        }
        if t_s > r && t_s <= r + WINDOW_S {
            for (i, d) in drives.iter().enumerate() {
                self.sum_after[i] += motor_power_w(d);
                self.peak_after_w[i] = self.peak_after_w[i].max(motor_power_w(d));
            }
            self.n_after += 1;
            let n = self.n_before.max(1) as f64;
            let (p0, r0) = (self.att_before_sum[0] / n, self.att_before_sum[1] / n);
            self.peak_pitch_exc = self.peak_pitch_exc.max((pitch - p0).abs());
            self.peak_roll_exc = self.peak_roll_exc.max((roll - r0).abs());
        }
    }

    /// The metrics object of one craft.
    pub fn to_json(&self, outcome: &crate::runner::Outcome) -> Map<String, Value> {
        let num = |v: f64| if v.is_finite() { json!(v) } else { Value::Null };
        let mut rotors = vec![];
        for i in 0..N_ROTORS {
            let mb = if self.n_before > 0 {
                self.sum_before[i] / self.n_before as f64 / 1000.0
            } else {
                f64::NAN
            };
            let ma = if self.n_after > 0 {
                self.sum_after[i] / self.n_after as f64 / 1000.0
            } else {
                f64::NAN
            };
            rotors.push(json!({
                "index": i + 1,
                "mean_power_before_fault_kw": num(mb),
                "mean_power_after_fault_kw": num(ma),
                "peak_power_after_fault_kw": num(self.peak_after_w[i] / 1000.0),
                "peak_winding_temp_c": num(self.peak_winding_c[i]),
            }));
        }
        let mut m = Map::new();
        m.insert("flight_time_s".into(), json!(self.flight_time_s));
        m.insert(
            "fault_time_s".into(),
            self.fault_time_s.map(|t| json!(t)).unwrap_or(Value::Null),
        );
        m.insert("reference_time_s".into(), json!(self.ref_time_s));
        m.insert("rotors".into(), Value::Array(rotors));
        m.insert(
            "peak_pitch_excursion_deg".into(),
            num(self.peak_pitch_exc.to_degrees()),
        );
        m.insert(
            "peak_roll_excursion_deg".into(),
            num(self.peak_roll_exc.to_degrees()),
        );
        m.insert(
            "peak_heading_change_deg".into(),
            num(self.peak_heading.to_degrees()),
        );
        m.insert("max_hover_drift_m".into(), num(self.max_drift_m));
        m.insert("final_soc".into(), num(self.final_soc));
        m.insert("min_soc".into(), num(self.min_soc));
        m.insert(
            "peak_battery_power_kw".into(),
            num(self.peak_pack_power_w / 1000.0),
        );
        m.insert(
            "hover_capture_s".into(),
            self.hover_capture_s
                .map(|t| json!(t))
                .unwrap_or(Value::Null),
        );
        m.insert("max_altitude_change_m".into(), num(self.max_alt_change_m));
        m.insert(
            "max_displacement_from_reference_m".into(),
            num(self.max_disp_m),
        );
        m.insert(
            "drift_at_reference_m".into(),
            self.drift_at_ref_m.map(num).unwrap_or(Value::Null),
        );
        let mut margins = Map::new();
        for (name, t) in AXES.iter().zip(&self.margins) {
            let at = |x: Option<(f64, AxisAuthority)>| match x {
                Some((t, a)) => json!({
                    "margin_nm": num(a.margin_nm()),
                    "t_s": t,
                    "demand_nm": num(a.demand_nm),
                    "available_min_nm": num(a.min_nm),
                    "available_max_nm": num(a.max_nm),
                }),
                None => Value::Null,
            };
            margins.insert(
                (*name).into(),
                json!({
                    "min": at(t.min),
                    "min_after_reference": at(t.min_after),
                    "at_start_nm": t.first.map(|a| num(a.margin_nm())).unwrap_or(Value::Null),
                    "unattainable_s": t.unattainable_s,
                    "unattainable_after_reference_s": t.unattainable_after_s,
                }),
            );
            m.insert(
                format!("{name}_margin_min_nm"),
                t.min
                    .map(|(_, a)| num(a.margin_nm()))
                    .unwrap_or(Value::Null),
            );
        }
        m.insert("control_margins".into(), Value::Object(margins));
        let per: Vec<Value> = (0..N_ROTORS)
            .map(|i| {
                json!({
                    "index": i + 1,
                    "collective_stop_s": self.sat_s[i][0],
                    "collective_rate_limit_s": self.sat_s[i][1],
                    "torque_limit_s": self.sat_s[i][2],
                })
            })
            .collect();
        m.insert(
            "saturation".into(),
            json!({
                "any_lift_actuator_s": self.any_lift_sat_s,
                "any_lift_actuator_after_reference_s": self.any_lift_sat_after_s,
                "actuators": per,
            }),
        );
        m.insert("assessment".into(), self.assessment());
        m.insert(
            "outcome".into(),
            serde_json::to_value(outcome).unwrap_or_default(),
        );
        m
    }

    /// Whether heading, position and altitude were kept after the reference time, and why.
    pub fn assessment(&self) -> Value {
        let heading = self.peak_heading.to_degrees();
        let drift = self.max_drift_m;
        let alt = self.max_alt_change_m;
        let grades = [grade(heading, 0), grade(drift, 1), grade(alt, 2)];
        let kept = |g: &str| g == "desired" || g == "adequate";
        let mut why = vec![];
        // yaw (heading) first: the axis the reference study found marginal
        // after the reference time where the run reaches it, else over the whole run
        let axis_words = |k: usize| -> String {
            let t = &self.margins[k];
            let (worst, unattainable_s) = match t.min_after {
                Some(w) => (w, t.unattainable_after_s),
                None => match t.min {
                    Some(w) => (w, t.unattainable_s),
                    None => return format!("{} margin not evaluated", AXES[k]),
                },
            };
            let (ts, a) = worst;
            if a.margin_nm() < 0.0 {
                return format!(
                    "the {} demand exceeded what the lift rotors could give for {unattainable_s:.2} s (worst {:.1} kN·m short at {ts:.2} s)",
                    AXES[k],
                    -a.margin_nm() / 1000.0
                );
            }
            let rel = t
                .first
                .map(|f| f.margin_nm())
                .filter(|f| *f > 0.0)
                .map(|f| {
                    format!(
                        " ({:.0} % of the {:.1} kN·m at the start)",
                        100.0 * a.margin_nm() / f,
                        f / 1000.0
                    )
                })
                .unwrap_or_default();
            format!(
                "{} margin never below {:.1} kN·m{rel}, least at {ts:.2} s",
                AXES[k],
                a.margin_nm() / 1000.0
            )
        };
        why.push(axis_words(2));
        why.push(axis_words(0));
        why.push(axis_words(1));
        let names = |k: usize| -> Vec<String> {
            (0..N_ROTORS)
                .filter(|&i| self.sat_s[i][k] > 0.05)
                .map(|i| format!("{} {:.1} s", actuator_name(i), self.sat_s[i][k]))
                .collect()
        };
        for (k, what) in [
            "at a collective stop",
            "collective rate-limited",
            "at its motor torque limit",
        ]
        .iter()
        .enumerate()
        {
            let n = names(k);
            if !n.is_empty() {
                why.push(format!("{what}: {}", n.join(", ")));
            }
        }
        if let Some(d) = self.drift_at_ref_m {
            why.push(format!(
                "{d:.2} m from the hover station at the reference time and at most {:.2} m from where it was then",
                self.max_disp_m
            ));
        }
        let text = format!(
            "heading {} (peak change {heading:.2}°), position {} (up to {drift:.2} m from the station), altitude {} (peak change {alt:.2} m) after {:.1} s, graded on ADS-33E-PRF hover (desired ±5°/±0.91 m/±0.61 m, adequate ±10°/±1.83 m/±1.22 m): {}.",
            if kept(grades[0]) { "kept" } else { "not kept" },
            if kept(grades[1]) { "kept" } else { "not kept" },
            if kept(grades[2]) { "kept" } else { "not kept" },
            self.ref_time_s,
            why.join("; ")
        );
        json!({
            "keeps_heading": kept(grades[0]),
            "keeps_position": kept(grades[1]),
            "keeps_altitude": kept(grades[2]),
            "heading_grade": grades[0],
            "position_grade": grades[1],
            "altitude_grade": grades[2],
            "text": text,
        })
    }
}

/// Mechanical power the motor delivers to the shaft (electromagnetic torque × speed), W.
pub fn motor_power_w(d: &super::env::DriveSample) -> f64 {
    d.motor_torque_nm * d.omega_rad_s
}

#[cfg(test)]
mod tests {
    use super::grade;

    /// ADS-33E-PRF §3.11.1 hover: desired ±5° / ±3 ft / ±2 ft, adequate ±10° / ±6 ft / ±4 ft.
    #[test]
    fn hover_grades_follow_the_ads33_bounds() {
        assert_eq!(grade(5.0, 0), "desired");
        assert_eq!(grade(5.1, 0), "adequate");
        assert_eq!(grade(10.1, 0), "beyond adequate");
        assert_eq!(grade(0.91, 1), "desired"); // 3 ft = 0.9144 m
        assert_eq!(grade(0.92, 1), "adequate");
        assert_eq!(grade(1.83, 1), "beyond adequate"); // 6 ft = 1.8288 m
        assert_eq!(grade(1.21, 2), "adequate"); // 4 ft = 1.2192 m
        assert_eq!(grade(1.22, 2), "beyond adequate");
        assert_eq!(grade(f64::NAN, 2), "not assessed");
    }
}
