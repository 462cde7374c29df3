//! Results of the last run: outcome, metrics, plots of state of charge, temperatures and power
//! (egui_plot), and the limit exceedances, each clickable to its time.

use egui::{Color32, RichText, Ui};
use egui_plot::{Legend, Line, Plot, PlotPoints, VLine};
use voltwake_sim::frames::LocalFrame;
use voltwake_sim::recorder::MemoryRecorder;
use voltwake_sim::runner::RunReport;

/// A limit exceedance or other event of the run, with its time.
#[derive(Debug, Clone, PartialEq)]
pub struct RunEvent {
    pub t_s: f64,
    pub path: String,
    pub text: String,
    pub is_exceedance: bool,
}

pub struct ResultsView {
    pub report: RunReport,
    pub notes: Vec<String>,
    /// Metrics flattened to dotted keys, sorted.
    pub metrics: Vec<(String, String)>,
    pub events: Vec<RunEvent>,
    /// Time the user picked (from an exceedance), shown as a cursor in the plots.
    pub selected_t_s: Option<f64>,
    /// Flown paths (east, north) the run recorded (one per variant flown side by side).
    pub flown: Vec<Vec<[f64; 2]>>,
    /// Sample times of each flown path, s.
    pub flown_t_s: Vec<Vec<f64>>,
    /// Set by a click on an exceedance or event: the plots re-centre on this time next frame.
    jump_to_s: Option<f64>,
    /// Last simulated time of the run, s.
    pub end_t_s: f64,
}

/// Plot groups: which series go in which plot (matched on the entity path's last part).
const GROUPS: [(&str, &[&str]); 3] = [
    ("State of charge", &["soc"]),
    ("Temperatures (°C)", &["temp_c"]),
    ("Power (kW)", &["power_kw", "power_w"]),
];

impl ResultsView {
    /// `frame`: the scene's local frame (paths recorded as latitude/longitude are drawn in it).
    pub fn new(report: RunReport, notes: Vec<String>, frame: &LocalFrame) -> Self {
        let mut metrics = Vec::new();
        let mut shown = report.metrics.clone();
        shown.remove("limit_exceedances");
        flatten("", &serde_json::Value::Object(shown), &mut metrics);
        let mut events = metric_exceedances(&report.metrics);
        events.extend(collect_events(&report.series));
        events.sort_by(|a, b| a.t_s.total_cmp(&b.t_s));
        let (flown, flown_t_s) = flown_paths(&report.series, frame).into_iter().unzip();
        let end_t_s = report
            .series
            .iter()
            .filter_map(|(_, s)| s.t_s.last().copied())
            .fold(0.0, f64::max);
        Self {
            report,
            notes,
            metrics,
            events,
            selected_t_s: None,
            flown,
            flown_t_s,
            jump_to_s: None,
            end_t_s,
        }
    }

    /// Jump to a time: a cursor in every plot, the plots centred on it, the aircraft's position
    /// then marked on the map.
    pub fn select_time(&mut self, t_s: f64) {
        self.selected_t_s = Some(t_s);
        self.jump_to_s = Some(t_s);
    }

    /// Where each flown path was at the selected time (east, north).
    pub fn positions_at_selected(&self) -> Vec<[f64; 2]> {
        let Some(t) = self.selected_t_s else {
            return Vec::new();
        };
        self.flown
            .iter()
            .zip(&self.flown_t_s)
            .filter_map(|(p, ts)| {
                let i = ts.partition_point(|x| *x < t);
                p.get(i.min(p.len().saturating_sub(1))).copied()
            })
            .collect()
    }

    pub fn ui(&mut self, ui: &mut Ui) {
        let mut jump = None;
        let jump_now = self.jump_to_s.take();
        let half_window_s = (0.05 * self.end_t_s).max(5.0);
        ui.horizontal(|ui| {
            ui.strong("Outcome:");
            ui.label(self.report.outcome.describe());
            ui.label(format!("({} ticks)", self.report.ticks));
        });
        for n in &self.notes {
            ui.label(RichText::new(n).color(Color32::from_rgb(230, 170, 40)));
        }
        ui.columns(2, |cols| {
            egui::ScrollArea::vertical()
                .id_salt("metrics-scroll")
                .max_height(cols[0].available_height())
                .show(&mut cols[0], |ui| {
                    ui.strong("Metrics");
                    egui::Grid::new("metrics-grid")
                        .striped(true)
                        .show(ui, |ui| {
                            for (k, v) in &self.metrics {
                                ui.label(k);
                                ui.monospace(v);
                                ui.end_row();
                            }
                        });
                    ui.separator();
                    let n_exc = self.events.iter().filter(|e| e.is_exceedance).count();
                    ui.strong(format!("Limit exceedances ({n_exc})"));
                    if n_exc == 0 {
                        ui.label("none");
                    }
                    for e in self.events.iter().filter(|e| e.is_exceedance) {
                        let t = format!("t = {:.1} s  {}: {}", e.t_s, e.path, e.text);
                        if ui
                            .link(RichText::new(t).color(Color32::from_rgb(255, 90, 70)))
                            .clicked()
                        {
                            jump = Some(e.t_s);
                        }
                    }
                    let others: Vec<_> = self.events.iter().filter(|e| !e.is_exceedance).collect();
                    if !others.is_empty() {
                        ui.separator();
                        ui.strong("Events");
                        for e in others {
                            if ui
                                .link(format!("t = {:.1} s  {}: {}", e.t_s, e.path, e.text))
                                .clicked()
                            {
                                jump = Some(e.t_s);
                            }
                        }
                    }
                });
            let ui = &mut cols[1];
            if let Some(t) = self.selected_t_s {
                ui.label(format!("Cursor at t = {t:.1} s"));
            }
            // Three plots, each under a title line: fit them in what is left, or the panel
            // (which grows to fit its content) would grow a little every frame.
            let n = GROUPS.len() as f32;
            let title_h =
                ui.text_style_height(&egui::TextStyle::Body) + 2.0 * ui.spacing().item_spacing.y;
            let h = ((ui.available_height() - n * title_h - 8.0) / n).max(60.0);
            for (title, keys) in GROUPS {
                let series: Vec<(&str, &voltwake_sim::recorder::memory::Series)> = self
                    .report
                    .series
                    .iter()
                    .filter(|(p, _)| {
                        let last = p.rsplit('/').next().unwrap_or(p);
                        keys.iter().any(|k| {
                            last == *k
                                || last.ends_with(&format!("_{k}"))
                                || last.starts_with(&format!("{k}_"))
                        })
                    })
                    .collect();
                ui.label(title);
                let sel = self.selected_t_s;
                Plot::new(("result-plot", title))
                    .height(h)
                    .legend(Legend::default())
                    .link_axis("results", [true, false])
                    .link_cursor("results", [true, false])
                    .x_axis_label("sim time (s)")
                    .show(ui, |pu| {
                        for (path, s) in series {
                            let scale = if path.ends_with("power_w") { 1e-3 } else { 1.0 };
                            let pts: PlotPoints = s
                                .t_s
                                .iter()
                                .zip(&s.values)
                                .map(|(t, v)| [*t, v * scale])
                                .collect();
                            pu.line(Line::new(path.to_owned(), pts));
                        }
                        if let Some(t) = jump_now {
                            pu.set_plot_bounds_x(t - half_window_s..=t + half_window_s);
                        }
                        if let Some(t) = sel {
                            pu.vline(
                                VLine::new("selected time", t)
                                    .color(Color32::from_rgb(255, 90, 70)),
                            );
                        }
                    });
            }
        });
        if let Some(t) = jump {
            self.select_time(t);
            ui.ctx().request_repaint();
        }
    }
}

/// Flatten a JSON value into (dotted key, display value) rows.
pub fn flatten(prefix: &str, v: &serde_json::Value, out: &mut Vec<(String, String)>) {
    match v {
        serde_json::Value::Object(m) => {
            let mut keys: Vec<_> = m.keys().collect();
            keys.sort();
            for k in keys {
                let p = if prefix.is_empty() {
                    k.clone()
                } else {
                    format!("{prefix}.{k}")
                };
                flatten(&p, &m[k], out);
            }
        }
        serde_json::Value::Number(n) => {
            let s = n
                .as_f64()
                .map(|f| {
                    if f.fract() == 0.0 && f.abs() < 1e15 {
                        format!("{f:.0}")
                    } else {
                        format!("{f:.4}")
                    }
                })
                .unwrap_or_else(|| n.to_string());
            out.push((prefix.to_owned(), s));
        }
        serde_json::Value::String(s) => out.push((prefix.to_owned(), s.clone())),
        serde_json::Value::Array(a) if a.iter().all(|x| !x.is_object()) => {
            out.push((prefix.to_owned(), v.to_string()))
        }
        serde_json::Value::Array(a) => {
            for (i, x) in a.iter().enumerate() {
                flatten(&format!("{prefix}[{i}]"), x, out);
            }
        }
        other => out.push((prefix.to_owned(), other.to_string())),
    }
}

/// The limit exceedances the simulator's metrics report (`limit_exceedances`: component,
/// start_s, duration_s, max_c, limit_c).
pub fn metric_exceedances(metrics: &serde_json::Map<String, serde_json::Value>) -> Vec<RunEvent> {
    let Some(serde_json::Value::Array(list)) = metrics.get("limit_exceedances") else {
        return Vec::new();
    };
    list.iter()
        .filter_map(|e| {
            let f = |k: &str| e.get(k).and_then(|v| v.as_f64());
            let component = e.get("component").and_then(|v| v.as_str()).unwrap_or("?");
            Some(RunEvent {
                t_s: f("start_s")?,
                path: format!("limits/{component}"),
                text: format!(
                    "{:.1} °C above the {:.0} °C limit (peak {:.1} °C) for {:.0} s",
                    f("max_c")? - f("limit_c")?,
                    f("limit_c")?,
                    f("max_c")?,
                    f("duration_s").unwrap_or(0.0)
                ),
                is_exceedance: true,
            })
        })
        .collect()
}

/// Events of the run; those on a `limits` path or mentioning an exceedance are exceedances.
/// The outcome's event is left out: the panel shows the outcome above the list.
pub fn collect_events(series: &MemoryRecorder) -> Vec<RunEvent> {
    series
        .events
        .iter()
        .filter(|e| e.path != "run/outcome")
        .map(|e| RunEvent {
            t_s: e.t_s,
            path: e.path.clone(),
            text: e.text.clone(),
            is_exceedance: e.path.contains("limit") || e.text.to_lowercase().contains("exceed"),
        })
        .collect()
}

/// The flown paths: `…/east_m` + `…/north_m` series with the same prefix (fixed-wing
/// `flight/`, lift+cruise `<strategy>/aircraft/`), else `…/lat_deg` + `…/lon_deg` (quadrotor
/// `vehicle/`, hybrid `hybrid/position/`) turned into the scene's local frame.
pub fn flown_paths(series: &MemoryRecorder, frame: &LocalFrame) -> Vec<(Vec<[f64; 2]>, Vec<f64>)> {
    let pairs = |a: &str,
                 b: &str|
     -> Vec<(
        &voltwake_sim::recorder::memory::Series,
        &voltwake_sim::recorder::memory::Series,
    )> {
        series
            .iter()
            .filter(|(p, _)| p.ends_with(a))
            .filter_map(|(p, s)| {
                let other = format!("{}{b}", p.strip_suffix(a)?);
                Some((s, series.get(&other)?))
            })
            .collect()
    };
    let mut out: Vec<(Vec<[f64; 2]>, Vec<f64>)> = pairs("east_m", "north_m")
        .into_iter()
        .map(|(e, n)| {
            let p = e
                .values
                .iter()
                .zip(&n.values)
                .map(|(e, n)| [*e, *n])
                .collect();
            (p, e.t_s.clone())
        })
        .collect();
    if out.is_empty() {
        out = pairs("lat_deg", "lon_deg")
            .into_iter()
            .map(|(la, lo)| {
                let p = la
                    .values
                    .iter()
                    .zip(&lo.values)
                    .map(|(la, lo)| {
                        let (e, n) = frame.en_from_latlon(*la, *lo);
                        [e, n]
                    })
                    .collect();
                (p, la.t_s.clone())
            })
            .collect();
    }
    out.retain(|(p, _)| p.len() >= 2);
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use voltwake_sim::recorder::Recorder;

    #[test]
    fn flown_paths_from_local_metres_or_latitude_longitude() {
        let frame = LocalFrame::new(34.0, -118.0);
        let mut m = MemoryRecorder::default();
        for k in 0..3 {
            m.set_time(k as f64);
            m.scalar("a/aircraft/east_m", k as f64);
            m.scalar("a/aircraft/north_m", -(k as f64));
            m.scalar("b/aircraft/east_m", 2.0 * k as f64);
            m.scalar("b/aircraft/north_m", 0.0);
        }
        let p = flown_paths(&m, &frame);
        assert_eq!(p.len(), 2, "one path per prefix");
        assert_eq!(p[0].0, vec![[0.0, 0.0], [1.0, -1.0], [2.0, -2.0]]);
        assert_eq!(p[0].1, vec![0.0, 1.0, 2.0]);
        let mut q = MemoryRecorder::default();
        for (k, lat) in [34.0, 34.01].into_iter().enumerate() {
            q.set_time(k as f64);
            q.scalar("vehicle/lat_deg", lat);
            q.scalar("vehicle/lon_deg", -118.0);
        }
        let p = flown_paths(&q, &frame);
        assert_eq!(p.len(), 1);
        // 0.01° of latitude north of the origin: about 1.11 km north, nothing east.
        let [e, n] = p[0].0[1];
        assert!(e.abs() < 1.0 && (n - 1109.0).abs() < 5.0, "{e} {n}");
    }

    #[test]
    fn flatten_nests_with_dots() {
        let v = serde_json::json!({"b": {"x": 1.0, "y": "s"}, "a": 0.25});
        let mut out = Vec::new();
        flatten("", &v, &mut out);
        assert_eq!(
            out,
            vec![
                ("a".into(), "0.2500".into()),
                ("b.x".into(), "1".into()),
                ("b.y".into(), "s".into())
            ]
        );
    }
}
