//! Inspector for the selected route segment or waypoint. Returns commands; never edits the scene.

use crate::commands::{Command, segment_target};
use crate::widgets::{NumSpec, num_field, opt_num_field};
use egui::{Color32, RichText, Ui};
use voltwake_sim::scenario::{PowerSetting, Scene, Segment};

const AIRSPEED: NumSpec = NumSpec::new("Airspeed", "KIAS", 20.0, 400.0);
const TO_ALT: NumSpec = NumSpec::new("Target altitude", "ft MSL", -1000.0, 60_000.0).decimals(0);
const CLIMB_RATE: NumSpec = NumSpec::new("Climb rate", "ft/min", 1.0, 10_000.0).decimals(0);
const DESCENT_RATE: NumSpec = NumSpec::new("Descent rate", "ft/min", 1.0, 10_000.0).decimals(0);
const FPA: NumSpec = NumSpec::new("Flight-path angle", "deg", 0.1, 45.0);
const POWER_KW: NumSpec =
    NumSpec::new("Indicated power", "kW (battery)", 1.0, 10_000.0).decimals(1);
/// Default indicated climb power for a new power-by-kW climb: the Velis POH climb power.
const DEFAULT_CLIMB_KW: f64 = 48.0;
const HEADING: NumSpec = NumSpec::new("Heading", "deg true", 0.0, 360.0);
const DISTANCE: NumSpec = NumSpec::new("Distance", "NM", 0.0, 5000.0).decimals(2);
const DURATION: NumSpec = NumSpec::new("Duration", "s", 0.0, 86_400.0);
const TURN_RATE: NumSpec = NumSpec::new("Turn rate", "deg/s (− left)", -30.0, 30.0).decimals(2);
const BANK: NumSpec = NumSpec::new("Bank angle", "deg (− left)", -75.0, 75.0);
const HDG_CHANGE: NumSpec = NumSpec::new("Heading change", "deg", 0.0, 3600.0);
const TO_HEADING: NumSpec = NumSpec::new("To heading", "deg true", 0.0, 360.0);

/// Names a segment can steer to.
fn target_names(scene: &Scene) -> Vec<String> {
    scene
        .airports
        .iter()
        .map(|a| a.ident.clone())
        .chain(scene.waypoints.iter().map(|w| w.name.clone()))
        .collect()
}

/// One-line summary of a segment for lists.
pub fn segment_summary(i: usize, s: &Segment) -> String {
    let tgt = segment_target(s)
        .map(|t| format!(" -> {t}"))
        .unwrap_or_default();
    let extra = match s {
        Segment::Climb { to_alt_ft, .. } | Segment::Descend { to_alt_ft, .. } => {
            format!(" to {to_alt_ft:.0} ft")
        }
        Segment::Cruise {
            distance_nm,
            duration_s,
            ..
        } => match (distance_nm, duration_s) {
            (Some(d), _) => format!(" {d} NM"),
            (_, Some(t)) => format!(" {t} s"),
            _ => String::new(),
        },
        Segment::Turn {
            heading_change_deg,
            to_heading_deg,
            ..
        } => match (heading_change_deg, to_heading_deg) {
            (Some(c), _) => format!(" {c}°"),
            (_, Some(h)) => format!(" to {h}°"),
            _ => String::new(),
        },
    };
    format!(
        "{} {}{tgt}{extra} @ {:.0} KIAS",
        i + 1,
        s.kind_name(),
        s.airspeed_kias()
    )
}

/// Convert a segment to another kind, keeping what carries over (airspeed, target).
pub fn convert_segment(s: &Segment, kind: &str, current_alt_ft: f64) -> Segment {
    let v = s.airspeed_kias();
    let to = segment_target(s).map(str::to_owned);
    match kind {
        "climb" => Segment::Climb {
            airspeed_kias: v,
            to_alt_ft: current_alt_ft + 1000.0,
            climb_rate_fpm: Some(500.0),
            flight_path_deg: None,
            power: None,
            power_kw: None,
            to,
            heading_deg: None,
        },
        "descend" => Segment::Descend {
            airspeed_kias: v,
            to_alt_ft: (current_alt_ft - 1000.0).max(0.0),
            descent_rate_fpm: None,
            flight_path_deg: None,
            to,
            heading_deg: None,
        },
        "turn" => Segment::Turn {
            airspeed_kias: v,
            turn_rate_dps: Some(3.0),
            bank_deg: None,
            heading_change_deg: Some(90.0),
            to_heading_deg: None,
        },
        _ => Segment::Cruise {
            airspeed_kias: v,
            heading_deg: if to.is_none() { Some(0.0) } else { None },
            to: to.clone(),
            distance_nm: None,
            duration_s: if to.is_none() { Some(60.0) } else { None },
        },
    }
}

/// The segment inspector. `problem` is the simulator's complaint about this segment, if any;
/// `alt_before` the planned altitude where it starts, ft MSL (defaults for new climbs).
pub fn segment_ui(
    ui: &mut Ui,
    scene: &Scene,
    index: usize,
    seg: &Segment,
    problem: Option<&str>,
    alt_before: f64,
) -> Vec<Command> {
    let mut out = Vec::new();
    let set = |segment: Segment, field: &'static str| Command::SetSegment {
        index,
        segment,
        field,
    };
    ui.heading(format!("Segment {}", index + 1));
    if let Some(p) = problem {
        ui.label(RichText::new(format!("⚠ {p}")).color(Color32::from_rgb(230, 80, 60)));
    }
    ui.horizontal(|ui| {
        ui.label("Type");
        for kind in ["climb", "cruise", "descend", "turn"] {
            if ui.selectable_label(seg.kind_name() == kind, kind).clicked()
                && seg.kind_name() != kind
            {
                out.push(set(convert_segment(seg, kind, alt_before), "type"));
            }
        }
    });
    let names = target_names(scene);
    egui::Grid::new(("segment-grid", index))
        .num_columns(2)
        .show(ui, |ui| {
            let mut s = seg.clone();
            if let Some(v) = num_field(ui, index, AIRSPEED, seg.airspeed_kias()) {
                match &mut s {
                    Segment::Climb { airspeed_kias, .. }
                    | Segment::Cruise { airspeed_kias, .. }
                    | Segment::Descend { airspeed_kias, .. }
                    | Segment::Turn { airspeed_kias, .. } => *airspeed_kias = v,
                }
                out.push(set(s.clone(), "airspeed"));
            }
            match &mut s {
                Segment::Climb {
                    to_alt_ft,
                    climb_rate_fpm,
                    flight_path_deg,
                    power,
                    power_kw,
                    to,
                    heading_deg,
                    ..
                } => {
                    if let Some(v) = num_field(ui, index, TO_ALT, *to_alt_ft) {
                        *to_alt_ft = v;
                        out.push(set(s.clone(), "target altitude"));
                        return;
                    }
                    ui.label("Climb by");
                    let mode = if power_kw.is_some() {
                        3
                    } else if power.is_some() {
                        2
                    } else if flight_path_deg.is_some() {
                        1
                    } else {
                        0
                    };
                    let mut new_mode = mode;
                    ui.horizontal(|ui| {
                        ui.radio_value(&mut new_mode, 0, "rate");
                        ui.radio_value(&mut new_mode, 1, "flight-path angle");
                        ui.radio_value(&mut new_mode, 2, "power setting");
                        ui.radio_value(&mut new_mode, 3, "indicated kW");
                    });
                    ui.end_row();
                    if new_mode != mode {
                        *climb_rate_fpm = (new_mode == 0).then_some(500.0);
                        *flight_path_deg = (new_mode == 1).then_some(3.0);
                        *power = (new_mode == 2).then_some(PowerSetting::MaxContinuous);
                        *power_kw = (new_mode == 3).then_some(DEFAULT_CLIMB_KW);
                        out.push(set(s.clone(), "climb mode"));
                        return;
                    }
                    match new_mode {
                        0 => {
                            if let Some(v) =
                                num_field(ui, index, CLIMB_RATE, climb_rate_fpm.unwrap_or(500.0))
                            {
                                *climb_rate_fpm = Some(v);
                                out.push(set(s.clone(), "climb rate"));
                                return;
                            }
                        }
                        1 => {
                            if let Some(v) =
                                num_field(ui, index, FPA, flight_path_deg.unwrap_or(3.0))
                            {
                                *flight_path_deg = Some(v);
                                out.push(set(s.clone(), "flight-path angle"));
                                return;
                            }
                        }
                        3 => {
                            if let Some(v) =
                                num_field(ui, index, POWER_KW, power_kw.unwrap_or(DEFAULT_CLIMB_KW))
                            {
                                *power_kw = Some(v);
                                out.push(set(s.clone(), "indicated power"));
                                return;
                            }
                        }
                        _ => {
                            ui.label("Power");
                            let mut p = power.unwrap_or(PowerSetting::MaxContinuous);
                            ui.horizontal(|ui| {
                                ui.radio_value(
                                    &mut p,
                                    PowerSetting::MaxContinuous,
                                    "max continuous",
                                );
                                ui.radio_value(&mut p, PowerSetting::Takeoff, "take-off");
                            });
                            ui.end_row();
                            if Some(p) != *power {
                                *power = Some(p);
                                out.push(set(s.clone(), "power"));
                                return;
                            }
                        }
                    }
                    if let Some(c) = target_ui(ui, index, &names, to, heading_deg) {
                        out.push(set(s.clone(), c));
                    }
                }
                Segment::Descend {
                    to_alt_ft,
                    descent_rate_fpm,
                    flight_path_deg,
                    to,
                    heading_deg,
                    ..
                } => {
                    if let Some(v) = num_field(ui, index, TO_ALT, *to_alt_ft) {
                        *to_alt_ft = v;
                        out.push(set(s.clone(), "target altitude"));
                        return;
                    }
                    ui.label("Descend by");
                    let mode = if descent_rate_fpm.is_some() {
                        1
                    } else if flight_path_deg.is_some() {
                        2
                    } else {
                        0
                    };
                    let mut new_mode = mode;
                    ui.horizontal(|ui| {
                        ui.radio_value(&mut new_mode, 0, "idle glide");
                        ui.radio_value(&mut new_mode, 1, "rate");
                        ui.radio_value(&mut new_mode, 2, "flight-path angle");
                    });
                    ui.end_row();
                    if new_mode != mode {
                        *descent_rate_fpm = (new_mode == 1).then_some(500.0);
                        *flight_path_deg = (new_mode == 2).then_some(3.0);
                        out.push(set(s.clone(), "descent mode"));
                        return;
                    }
                    if new_mode == 1 {
                        if let Some(v) =
                            num_field(ui, index, DESCENT_RATE, descent_rate_fpm.unwrap_or(500.0))
                        {
                            *descent_rate_fpm = Some(v);
                            out.push(set(s.clone(), "descent rate"));
                            return;
                        }
                    } else if new_mode == 2
                        && let Some(v) = num_field(ui, index, FPA, flight_path_deg.unwrap_or(3.0))
                    {
                        *flight_path_deg = Some(v);
                        out.push(set(s.clone(), "flight-path angle"));
                        return;
                    }
                    if let Some(c) = target_ui(ui, index, &names, to, heading_deg) {
                        out.push(set(s.clone(), c));
                    }
                }
                Segment::Cruise {
                    to,
                    heading_deg,
                    distance_nm,
                    duration_s,
                    ..
                } => {
                    ui.label("Until");
                    let mode = if to.is_some() {
                        0
                    } else if distance_nm.is_some() {
                        1
                    } else {
                        2
                    };
                    let mut new_mode = mode;
                    ui.horizontal(|ui| {
                        ui.radio_value(&mut new_mode, 0, "waypoint");
                        ui.radio_value(&mut new_mode, 1, "distance");
                        ui.radio_value(&mut new_mode, 2, "duration");
                    });
                    ui.end_row();
                    if new_mode != mode {
                        *to = (new_mode == 0).then(|| names.last().cloned()).flatten();
                        *distance_nm = (new_mode == 1).then_some(10.0);
                        *duration_s = (new_mode == 2).then_some(300.0);
                        *heading_deg = if new_mode == 0 {
                            None
                        } else {
                            Some(heading_deg.unwrap_or(0.0))
                        };
                        out.push(set(s.clone(), "end condition"));
                        return;
                    }
                    match new_mode {
                        0 => {
                            if let Some(c) = target_ui(ui, index, &names, to, heading_deg) {
                                out.push(set(s.clone(), c));
                            }
                        }
                        1 => {
                            if let Some(v) =
                                num_field(ui, index, DISTANCE, distance_nm.unwrap_or(10.0))
                            {
                                *distance_nm = Some(v);
                                out.push(set(s.clone(), "distance"));
                                return;
                            }
                            if let Some(h) = opt_num_field(ui, index, HEADING, *heading_deg) {
                                *heading_deg = h;
                                out.push(set(s.clone(), "heading"));
                            }
                        }
                        _ => {
                            if let Some(v) =
                                num_field(ui, index, DURATION, duration_s.unwrap_or(300.0))
                            {
                                *duration_s = Some(v);
                                out.push(set(s.clone(), "duration"));
                                return;
                            }
                            if let Some(h) = opt_num_field(ui, index, HEADING, *heading_deg) {
                                *heading_deg = h;
                                out.push(set(s.clone(), "heading"));
                            }
                        }
                    }
                }
                Segment::Turn {
                    turn_rate_dps,
                    bank_deg,
                    heading_change_deg,
                    to_heading_deg,
                    ..
                } => {
                    ui.label("Turn by");
                    let by_bank = bank_deg.is_some();
                    let mut nb = by_bank;
                    ui.horizontal(|ui| {
                        ui.radio_value(&mut nb, false, "rate");
                        ui.radio_value(&mut nb, true, "bank angle");
                    });
                    ui.end_row();
                    if nb != by_bank {
                        *turn_rate_dps = (!nb).then_some(3.0);
                        *bank_deg = nb.then_some(20.0);
                        out.push(set(s.clone(), "turn mode"));
                        return;
                    }
                    if nb {
                        if let Some(v) = num_field(ui, index, BANK, bank_deg.unwrap_or(20.0)) {
                            *bank_deg = Some(v);
                            out.push(set(s.clone(), "bank"));
                            return;
                        }
                    } else if let Some(v) =
                        num_field(ui, index, TURN_RATE, turn_rate_dps.unwrap_or(3.0))
                    {
                        *turn_rate_dps = Some(v);
                        out.push(set(s.clone(), "turn rate"));
                        return;
                    }
                    ui.label("Through");
                    let by_change = heading_change_deg.is_some();
                    let mut nc = by_change;
                    ui.horizontal(|ui| {
                        ui.radio_value(&mut nc, true, "a heading change");
                        ui.radio_value(&mut nc, false, "to a heading");
                    });
                    ui.end_row();
                    if nc != by_change {
                        *heading_change_deg = nc.then_some(90.0);
                        *to_heading_deg = (!nc).then_some(0.0);
                        out.push(set(s.clone(), "turn end"));
                        return;
                    }
                    if nc {
                        if let Some(v) =
                            num_field(ui, index, HDG_CHANGE, heading_change_deg.unwrap_or(90.0))
                        {
                            *heading_change_deg = Some(v);
                            out.push(set(s.clone(), "heading change"));
                        }
                    } else if let Some(v) =
                        num_field(ui, index, TO_HEADING, to_heading_deg.unwrap_or(0.0))
                    {
                        *to_heading_deg = Some(v);
                        out.push(set(s.clone(), "to heading"));
                    }
                }
            }
        });
    ui.horizontal(|ui| {
        let n = scene.route.as_ref().map(|r| r.segments.len()).unwrap_or(0);
        if ui.button("Insert segment before").clicked() {
            out.push(Command::InsertSegment {
                index,
                segment: convert_segment(seg, "cruise", alt_before),
            });
        }
        if ui.button("Delete segment").clicked() && n > 0 {
            out.push(Command::DeleteSegment { index });
        }
    });
    out
}

/// "Steer to" combo: a named point, or a fixed heading. Returns the edited field's name.
fn target_ui(
    ui: &mut Ui,
    index: usize,
    names: &[String],
    to: &mut Option<String>,
    heading_deg: &mut Option<f64>,
) -> Option<&'static str> {
    ui.label("Steer to");
    let mut changed = None;
    let shown = to.clone().unwrap_or_else(|| "(heading)".into());
    egui::ComboBox::from_id_salt(("steer", index))
        .selected_text(shown)
        .show_ui(ui, |ui| {
            if ui.selectable_label(to.is_none(), "(heading)").clicked() && to.is_some() {
                *to = None;
                *heading_deg = Some(0.0);
                changed = Some("target");
            }
            for n in names {
                if ui.selectable_label(to.as_deref() == Some(n), n).clicked()
                    && to.as_deref() != Some(n)
                {
                    *to = Some(n.clone());
                    *heading_deg = None;
                    changed = Some("target");
                }
            }
        });
    ui.end_row();
    if to.is_none()
        && changed.is_none()
        && let Some(h) = opt_num_field(ui, index, HEADING, *heading_deg)
    {
        *heading_deg = h;
        changed = Some("heading");
    }
    changed
}

/// Inspector of a waypoint.
pub fn waypoint_ui(ui: &mut Ui, scene: &Scene, name: &str) -> Vec<Command> {
    let mut out = Vec::new();
    let Some(w) = scene.waypoints.iter().find(|w| w.name == name) else {
        return out;
    };
    ui.heading(format!("Waypoint {name}"));
    egui::Grid::new("wp-grid").num_columns(2).show(ui, |ui| {
        let lat = NumSpec::new("Latitude", "deg N", -90.0, 90.0).decimals(6);
        let lon = NumSpec::new("Longitude", "deg E", -180.0, 180.0).decimals(6);
        if let Some(v) = num_field(ui, name, lat, w.lat_deg) {
            out.push(Command::MoveWaypoint {
                name: name.into(),
                lat_deg: v,
                lon_deg: w.lon_deg,
                gesture: 0,
            });
        }
        if let Some(v) = num_field(ui, name, lon, w.lon_deg) {
            out.push(Command::MoveWaypoint {
                name: name.into(),
                lat_deg: w.lat_deg,
                lon_deg: v,
                gesture: 0,
            });
        }
    });
    if ui.button("Delete waypoint").clicked() {
        out.push(Command::DeleteWaypoint { name: name.into() });
    }
    out
}
