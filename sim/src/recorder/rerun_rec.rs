//! Rerun recorder (feature `rerun`): streams a run to a spawned or connected viewer, or saves an
//! `.rrd`. One timeline, `sim_time` (seconds); the wall-clock `log_time` column and the recording
//! properties (which carry a start time) are turned off so recordings are reproducible; the
//! recording id is derived from the scene, not random.
//!
//! Scalar series are buffered and sent as columns (`send_columns`): a series is sent when it
//! holds `flush_rows` samples (and, for a live viewer, every `flush_every_s` of simulated time so
//! the view keeps up), so a file holds a few chunks per series whatever the step (issue 13: the
//! 10-hour e-Genius flight was 98,537 one-row chunks). Trails are appended: each trail keeps its
//! own timer and is logged in segments of [`TRAIL_SEGMENT_POINTS`] points, each its own entity
//! under the trail's path (`world/aircraft_trail/000003`), so the path so far is the segments
//! logged so far and nothing is re-logged. Saving writes to a temporary file beside the
//! target and renames it when the stream is complete, so no partial `.rrd` is ever left under the
//! requested name.

use super::{BoxShape, Mesh, Recorder, RecorderError};
use rerun::{RecordingStream, RecordingStreamBuilder};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// Where the stream goes.
#[derive(Debug, Clone, PartialEq)]
pub enum RerunSink {
    /// Save to an `.rrd` file (atomically).
    Save(PathBuf),
    /// Spawn the `rerun` viewer (from PATH) and stream to it.
    Spawn,
    /// Connect to a running viewer (`rerun+http://127.0.0.1:9876/proxy` by default).
    Connect(Option<String>),
}

pub struct RerunRecorder {
    rec: RecordingStream,
    t_s: f64,
    scalars: BTreeMap<String, (Vec<f64>, Vec<f64>)>,
    trails: BTreeMap<String, Trail>,
    last_flush_s: f64,
    /// (temporary path, final path) when saving.
    save: Option<(PathBuf, PathBuf)>,
    error: Option<String>,
    /// Live viewers only: send the buffered series every this much simulated time.
    pub flush_every_s: f64,
    /// Samples a series is buffered to before it is sent.
    pub flush_rows: usize,
    pub trail_every_s: f64,
    /// Disk budget of a saved recording, bytes: when what was logged (or the file) passes it,
    /// [`Recorder::stop_requested`] asks the runner to stop, and the file closes complete.
    pub max_bytes: u64,
    /// Bytes handed to the stream so far (samples, poses, trails, static geometry).
    bytes_logged: u64,
    stop: Option<String>,
    /// Series whose name and colour have been logged.
    styled: std::collections::BTreeSet<String>,
}

impl std::fmt::Debug for RerunRecorder {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("RerunRecorder")
            .field("t_s", &self.t_s)
            .field("save", &self.save)
            .finish()
    }
}

/// How long `finish` waits for a live viewer to take the rest of the stream, s.
const LIVE_FLUSH_TIMEOUT_S: u64 = 5;

fn stream_err(e: impl std::fmt::Display) -> RecorderError {
    RecorderError::Stream(e.to_string())
}

/// How the viewer we spawn is started: it listens on loopback only (`--bind 127.0.0.1`; the
/// viewer's default is 0.0.0.0, every interface), shows no welcome screen (which fetches the
/// examples manifest from rerun.io), and sends no usage analytics (the viewer's analytics
/// pipeline, `re_analytics::native::pipeline`, stays off when `CI` is set; that is the switch
/// that needs neither a change to the user's own viewer configuration nor a network call).
/// Our users fly proprietary designs: nothing of a recording leaves the machine.
pub fn viewer_spawn_options() -> rerun::SpawnOptions {
    rerun::SpawnOptions {
        extra_args: vec!["--bind".into(), "127.0.0.1".into()],
        extra_env: vec![("CI".into(), "1".into())],
        hide_welcome_screen: true,
        ..Default::default()
    }
}

impl RerunRecorder {
    /// Properties of the recording, shown in the viewer's recording panel so that several
    /// recordings opened together are told apart (scene, vehicle, overrides, version, outcome):
    /// one static `AnyValues` per group under the recording's properties.
    pub fn send_properties(
        &self,
        group: &str,
        fields: &[(&'static str, String)],
    ) -> Result<(), RecorderError> {
        let values = fields
            .iter()
            .fold(rerun::AnyValues::default(), |v, (k, text)| {
                v.with_component::<rerun::components::Text>(*k, [text.clone()])
            });
        self.rec.send_property(group, &values).map_err(stream_err)
    }

    /// Name the recording after its scene and store what the run was: the scene file, its
    /// aircraft (name and kind from the asset), the `--set` overrides and the version that
    /// flew it. [`Self::send_outcome`] adds how it ended.
    pub fn describe_run(
        &self,
        loaded: &crate::scenario::LoadedScene,
        overrides: &[String],
    ) -> Result<(), RecorderError> {
        self.send_recording_name(&loaded.scene.name)?;
        let asset = loaded.resolve(&loaded.scene.aircraft.asset);
        let vehicle = match crate::assets::load_toml::<crate::assets::AssetHeader>(&asset) {
            Ok(h) if !h.name.is_empty() => format!("{} ({})", h.name, h.kind),
            Ok(h) => h.kind,
            Err(_) => asset.display().to_string(),
        };
        self.send_properties(
            "run",
            &[
                ("scene_file", loaded.path.display().to_string()),
                ("vehicle", vehicle),
                ("asset", asset.display().to_string()),
                (
                    "overrides",
                    if overrides.is_empty() {
                        "none".to_owned()
                    } else {
                        overrides.join(" ")
                    },
                ),
                ("voltwake_version", env!("CARGO_PKG_VERSION").to_owned()),
            ],
        )
    }

    /// How the run ended, as a recording property (logged before [`Recorder::finish`]).
    pub fn send_outcome(&self, outcome: &crate::runner::Outcome) -> Result<(), RecorderError> {
        let kind = serde_json::to_value(outcome)
            .ok()
            .and_then(|v| v.get("kind").and_then(|k| k.as_str()).map(str::to_owned))
            .unwrap_or_default();
        self.send_properties(
            "outcome",
            &[("kind", kind), ("description", outcome.describe())],
        )
    }

    /// Send the vehicle's layout as the recording's blueprint ([`super::rerun_blueprint`]).
    pub fn send_layout(&self, layout: &super::layout::Layout) -> Result<(), RecorderError> {
        super::rerun_blueprint::send_layout(&self.rec, layout)
    }

    /// Store the scene's name once, as the recording's name property (not per chunk).
    pub fn send_recording_name(&self, name: &str) -> Result<(), RecorderError> {
        self.rec.send_recording_name(name).map_err(stream_err)
    }

    /// Open a stream. `recording_id` should be derived from the scene (deterministic) and
    /// short ([`super::recording_id`]): it is written into every chunk.
    pub fn new(sink: &RerunSink, recording_id: &str) -> Result<Self, RecorderError> {
        let builder = RecordingStreamBuilder::new("voltwake")
            .recording_id(recording_id.to_owned())
            .send_properties(false);
        let (rec, save) = match sink {
            RerunSink::Save(path) => {
                let tmp = temp_beside(path);
                // Chunks cut by size only (never by the wall-clock tick): the same run gives the
                // same chunks, so two recordings of one scene compare equal.
                let batcher = rerun::log::ChunkBatcherConfig {
                    flush_tick: std::time::Duration::MAX,
                    ..rerun::log::ChunkBatcherConfig::DEFAULT
                };
                let rec = builder
                    .batcher_config(batcher)
                    .save(&tmp)
                    .map_err(stream_err)?;
                (rec, Some((tmp, path.clone())))
            }
            RerunSink::Spawn => (
                builder
                    .spawn_opts(&viewer_spawn_options())
                    .map_err(stream_err)?,
                None,
            ),
            RerunSink::Connect(url) => {
                let url = url
                    .clone()
                    .unwrap_or_else(|| "rerun+http://127.0.0.1:9876/proxy".to_owned());
                (builder.connect_grpc_opts(url).map_err(stream_err)?, None)
            }
        };
        rec.set_log_time_enabled(false);
        rec.set_log_tick_enabled(false);
        // ENU display frame: x east, y north, z up.
        let _ = rec.log_static("world", &rerun::ViewCoordinates::RIGHT_HAND_Z_UP());
        Ok(Self {
            rec,
            t_s: 0.0,
            scalars: BTreeMap::new(),
            trails: BTreeMap::new(),
            last_flush_s: 0.0,
            save,
            error: None,
            flush_every_s: 10.0,
            flush_rows: FLUSH_ROWS,
            trail_every_s: 1.0,
            max_bytes: u64::MAX,
            bytes_logged: 0,
            stop: None,
            styled: Default::default(),
        })
    }

    fn note<E: std::fmt::Display>(&mut self, r: Result<(), E>) {
        if let Err(e) = r {
            self.error.get_or_insert_with(|| e.to_string());
        }
    }

    /// Send one buffered series as a column chunk.
    fn send_series(&mut self, path: &str, t: Vec<f64>, v: Vec<f64>) {
        if t.is_empty() {
            return;
        }
        self.bytes_logged = self.bytes_logged.saturating_add(16 * t.len() as u64);
        let times = rerun::TimeColumn::new_duration_secs("sim_time", t);
        match rerun::Scalars::new(v).columns_of_unit_batches() {
            Ok(cols) => {
                let r = self.rec.send_columns(path, [times], cols);
                self.note(r);
            }
            Err(e) => {
                self.error.get_or_insert_with(|| e.to_string());
            }
        }
    }

    fn flush_scalars(&mut self) {
        let series = std::mem::take(&mut self.scalars);
        for (path, (t, v)) in series {
            self.send_series(&path, t, v);
        }
    }

    /// Log the pending points of every trail as a new segment.
    fn flush_trails(&mut self) {
        let paths: Vec<String> = self.trails.keys().cloned().collect();
        for p in paths {
            self.flush_trail(&p);
        }
    }

    fn flush_trail(&mut self, path: &str) {
        let Some(trail) = self.trails.get_mut(path) else {
            return;
        };
        // a segment starts at the last point of the one before, so the line is unbroken
        let mut pts: Vec<[f32; 3]> = trail.joint.iter().copied().collect();
        pts.append(&mut trail.pending);
        if pts.len() < 2 {
            trail.pending = pts;
            return;
        }
        trail.joint = pts.last().copied();
        let entity = format!("{path}/{:06}", trail.segments);
        trail.segments += 1;
        self.bytes_logged = self.bytes_logged.saturating_add(12 * pts.len() as u64);
        let r = self.rec.log(
            entity.as_str(),
            &rerun::LineStrips3D::new([pts])
                .with_colors([rerun::Color::from_rgb(255, 140, 0)])
                .with_radii([rerun::Radius::new_ui_points(2.0)]),
        );
        self.note(r);
    }
}

/// A growing flown path: points not yet logged, the last point logged, its own timer.
#[derive(Debug, Default)]
struct Trail {
    pending: Vec<[f32; 3]>,
    joint: Option<[f32; 3]>,
    last_point_s: Option<f64>,
    segments: u32,
}

/// Points per logged trail segment (one minute of flight at the default 1 s trail interval).
pub const TRAIL_SEGMENT_POINTS: usize = 60;
/// Samples a scalar series is buffered to before it is sent (a 10 Hz series: 7 min per chunk).
pub const FLUSH_ROWS: usize = 4096;

fn temp_beside(path: &Path) -> PathBuf {
    let name = path
        .file_name()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| "out.rrd".into());
    path.with_file_name(format!(".{name}.partial-{}", std::process::id()))
}

fn rgba_color(c: [u8; 4]) -> rerun::Color {
    rerun::Color::from_unmultiplied_rgba(c[0], c[1], c[2], c[3])
}

fn f32x3(p: [f64; 3]) -> [f32; 3] {
    [p[0] as f32, p[1] as f32, p[2] as f32]
}

impl RerunRecorder {
    /// After a flush: has the saved recording (what was logged, or the file itself, whichever
    /// is larger) reached its disk budget?
    fn check_budget(&mut self) {
        if self.stop.is_some() || self.max_bytes == u64::MAX {
            return;
        }
        let on_disk = self
            .save
            .as_ref()
            .and_then(|(tmp, _)| std::fs::metadata(tmp).ok())
            .map_or(0, |m| m.len());
        let size = self.bytes_logged.max(on_disk);
        if size > self.max_bytes {
            self.stop = Some(format!(
                "the recording reached its disk budget of {} (raise it with --max-rrd-mb); it \
                 holds the run up to here",
                crate::input_file::human_bytes(self.max_bytes)
            ));
        }
    }
}

impl Recorder for RerunRecorder {
    fn stop_requested(&self) -> Option<String> {
        self.stop.clone()
    }
    fn set_time(&mut self, t_s: f64) {
        self.t_s = t_s;
        self.rec.set_duration_secs("sim_time", t_s);
        // a live viewer gets what is buffered every `flush_every_s`; a file by row count only
        if self.save.is_none() && t_s - self.last_flush_s >= self.flush_every_s {
            self.flush_scalars();
            self.flush_trails();
            self.last_flush_s = t_s;
        }
    }
    fn scalar(&mut self, path: &str, value: f64) {
        if !value.is_finite() {
            return;
        }
        if !self.styled.contains(path) {
            self.styled.insert(path.to_owned());
            // once per series: a display name with its unit and a fixed colour
            let r = self.rec.log_static(
                path,
                &rerun::SeriesLines::new()
                    .with_names([super::series_style::series_label(path)])
                    .with_colors([{
                        let [r, g, b] = super::series_style::series_color(path);
                        rerun::Color::from_rgb(r, g, b)
                    }]),
            );
            self.note(r);
        }
        let e = self.scalars.entry(path.to_owned()).or_default();
        e.0.push(self.t_s);
        e.1.push(value);
        if e.0.len() >= self.flush_rows {
            let (t, v) = std::mem::take(e);
            self.send_series(path, t, v);
            self.check_budget();
        }
    }
    fn pose(&mut self, path: &str, pos: [f64; 3], q: [f64; 4]) {
        self.bytes_logged = self.bytes_logged.saturating_add(64);
        let r = self.rec.log(
            path,
            &rerun::Transform3D::from_translation_rotation(
                f32x3(pos),
                rerun::Quaternion::from_xyzw([q[0] as f32, q[1] as f32, q[2] as f32, q[3] as f32]),
            ),
        );
        self.note(r);
    }
    fn trail_point(&mut self, path: &str, pos: [f64; 3]) {
        let t = self.t_s;
        let trail = self.trails.entry(path.to_owned()).or_default();
        if trail
            .last_point_s
            .is_none_or(|last| t - last >= self.trail_every_s)
        {
            trail.pending.push(f32x3(pos));
            trail.last_point_s = Some(t);
            if trail.pending.len() >= TRAIL_SEGMENT_POINTS {
                self.flush_trail(path);
                self.check_budget();
            }
        }
    }
    fn discs(&mut self, path: &str, c: &[[f64; 3]], h: &[[f64; 3]], col: &[[u8; 4]]) {
        self.bytes_logged = self.bytes_logged.saturating_add(28 * c.len() as u64);
        let rgba = col.iter().map(|c| rgba_color(*c));
        let r = self.rec.log(
            path,
            &rerun::Ellipsoids3D::from_centers_and_half_sizes(
                c.iter().map(|p| f32x3(*p)),
                h.iter().map(|p| f32x3(*p)),
            )
            .with_colors(rgba)
            .with_fill_mode(rerun::FillMode::Solid),
        );
        self.note(r);
    }
    fn arrows(&mut self, path: &str, o: &[[f64; 3]], v: &[[f64; 3]], col: &[[u8; 4]]) {
        self.bytes_logged = self.bytes_logged.saturating_add(28 * o.len() as u64);
        let rgba = col.iter().map(|c| rgba_color(*c));
        let r = self.rec.log(
            path,
            &rerun::Arrows3D::from_vectors(v.iter().map(|p| f32x3(*p)))
                .with_origins(o.iter().map(|p| f32x3(*p)))
                .with_colors(rgba),
        );
        self.note(r);
    }
    fn event(&mut self, path: &str, level: crate::events::Level, text: &str) {
        let level = match level {
            crate::events::Level::Info => rerun::TextLogLevel::INFO,
            crate::events::Level::Warn => rerun::TextLogLevel::WARN,
            crate::events::Level::Error => rerun::TextLogLevel::ERROR,
        };
        let r = self.rec.log(
            path,
            &rerun::TextLog::new(text.to_owned()).with_level(level),
        );
        self.note(r);
    }
    fn static_mesh(&mut self, path: &str, mesh: &Mesh) {
        let mut m = rerun::Mesh3D::new(mesh.positions_enu_m.clone())
            .with_triangle_indices(mesh.triangles.clone());
        if !mesh.colors_rgba.is_empty() {
            m = m.with_vertex_colors(
                mesh.colors_rgba
                    .iter()
                    .map(|c| rerun::Color::from_unmultiplied_rgba(c[0], c[1], c[2], c[3])),
            );
        }
        self.bytes_logged = self.bytes_logged.saturating_add(
            12 * mesh.positions_enu_m.len() as u64
                + 12 * mesh.triangles.len() as u64
                + 4 * mesh.colors_rgba.len() as u64,
        );
        let r = self.rec.log_static(path, &m);
        self.note(r);
    }
    fn static_line_strip(&mut self, path: &str, pts: &[[f64; 3]], c: [u8; 4]) {
        let strip: Vec<[f32; 3]> = pts.iter().map(|p| f32x3(*p)).collect();
        let r = self.rec.log_static(
            path,
            &rerun::LineStrips3D::new([strip])
                .with_colors([rerun::Color::from_unmultiplied_rgba(c[0], c[1], c[2], c[3])])
                .with_radii([rerun::Radius::new_ui_points(1.5)]),
        );
        self.note(r);
    }
    fn static_points(&mut self, path: &str, pts: &[[f64; 3]], labels: &[String], c: [u8; 4]) {
        let p: Vec<[f32; 3]> = pts.iter().map(|p| f32x3(*p)).collect();
        let r = self.rec.log_static(
            path,
            &rerun::Points3D::new(p)
                .with_labels(labels.iter().cloned())
                .with_colors([rerun::Color::from_unmultiplied_rgba(c[0], c[1], c[2], c[3])])
                .with_radii([rerun::Radius::new_ui_points(6.0)]),
        );
        self.note(r);
    }
    fn static_boxes(&mut self, path: &str, boxes: &[BoxShape]) {
        let centers: Vec<[f32; 3]> = boxes.iter().map(|b| f32x3(b.center_enu_m)).collect();
        let halves: Vec<[f32; 3]> = boxes.iter().map(|b| f32x3(b.half_size_m)).collect();
        let rots: Vec<rerun::RotationAxisAngle> = boxes
            .iter()
            .map(|b| {
                rerun::RotationAxisAngle::new(
                    [0.0, 0.0, 1.0],
                    rerun::Angle::from_radians(b.yaw_rad as f32),
                )
            })
            .collect();
        let colors: Vec<rerun::Color> = boxes
            .iter()
            .map(|b| {
                rerun::Color::from_unmultiplied_rgba(
                    b.color_rgba[0],
                    b.color_rgba[1],
                    b.color_rgba[2],
                    b.color_rgba[3],
                )
            })
            .collect();
        let r = self.rec.log_static(
            path,
            &rerun::Boxes3D::from_centers_and_half_sizes(centers, halves)
                .with_rotation_axis_angles(rots)
                .with_colors(colors)
                .with_fill_mode(rerun::FillMode::Solid),
        );
        self.note(r);
    }
    fn static_image_rgba(&mut self, path: &str, w: u32, h: u32, rgba: &[u8]) {
        self.bytes_logged = self.bytes_logged.saturating_add(rgba.len() as u64);
        let r = self
            .rec
            .log_static(path, &rerun::Image::from_rgba32(rgba.to_vec(), [w, h]));
        self.note(r);
    }
    fn finish(&mut self) -> Result<(), RecorderError> {
        self.flush_scalars();
        self.flush_trails();
        // A file is flushed completely; a live viewer gets a bounded wait (one that has exited,
        // e.g. without a usable GPU, must not hang the run that fed it).
        let flushed = if self.save.is_some() {
            self.rec.flush_blocking()
        } else {
            self.rec
                .flush_with_timeout(std::time::Duration::from_secs(LIVE_FLUSH_TIMEOUT_S))
        };
        // Close the file sink by replacing the stream with a disabled one.
        let rec = std::mem::replace(&mut self.rec, RecordingStream::disabled());
        if self.save.is_some() {
            drop(rec);
        } else {
            // A live stream whose viewer is gone (or never answered) blocks in its drop while
            // the gRPC client retries: drop it on a thread of its own and do not wait for it.
            std::thread::spawn(move || drop(rec));
        }
        if self.save.is_none()
            && let Err(rerun::sink::SinkFlushError::Timeout) = &flushed
        {
            return Err(RecorderError::Stream(format!(
                "the viewer did not take the recording within {LIVE_FLUSH_TIMEOUT_S} s (is it \
                 running and listening at that address?)"
            )));
        }
        if let Some(e) = self
            .error
            .take()
            .or_else(|| flushed.err().map(|e| e.to_string()))
        {
            if let Some((tmp, _)) = &self.save {
                let _ = std::fs::remove_file(tmp);
            }
            return Err(RecorderError::Stream(e));
        }
        if let Some((tmp, path)) = self.save.take() {
            std::fs::rename(&tmp, &path).map_err(|source| RecorderError::Io {
                path: path.display().to_string(),
                source,
            })?;
        }
        Ok(())
    }
}

impl Drop for RerunRecorder {
    fn drop(&mut self) {
        // A recorder dropped without `finish` (error, panic, Ctrl-C) leaves no partial file.
        if let Some((tmp, _)) = self.save.take() {
            let rec = std::mem::replace(&mut self.rec, RecordingStream::disabled());
            drop(rec);
            let _ = std::fs::remove_file(tmp);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Issue 13: one trail timer was shared by all trails, so with two strategies recorded at
    /// the same output tick the second trail never got a second point. Each trail now keeps its
    /// own, and trails are appended in segments (each starting where the one before ended).
    #[test]
    fn every_trail_keeps_its_own_timer_and_is_appended_in_segments() {
        let dir = tempfile::tempdir().unwrap();
        let out = dir.path().join("t.rrd");
        let mut r = RerunRecorder::new(&RerunSink::Save(out.clone()), "trail-test").unwrap();
        let n = 2 * TRAIL_SEGMENT_POINTS + 5;
        for k in 0..n {
            r.set_time(k as f64);
            r.trail_point("world/strategy/mirror/aircraft_trail", [k as f64, 0.0, 0.0]);
            r.trail_point("world/strategy/ftca/aircraft_trail", [0.0, k as f64, 0.0]);
        }
        for name in ["mirror", "ftca"] {
            let t = &r.trails[&format!("world/strategy/{name}/aircraft_trail")];
            assert_eq!(t.segments, 2, "{name}");
            assert_eq!(t.pending.len(), 5, "{name}");
            assert_eq!(
                t.joint.map(|p| p[0] + p[1]),
                Some((2 * TRAIL_SEGMENT_POINTS - 1) as f32)
            );
        }
        r.finish().unwrap();
        assert!(out.is_file());
    }

    /// A file gets a series in chunks of `flush_rows` samples, not one per flush interval.
    #[test]
    fn series_are_sent_by_row_count() {
        let dir = tempfile::tempdir().unwrap();
        let mut r =
            RerunRecorder::new(&RerunSink::Save(dir.path().join("s.rrd")), "rows-test").unwrap();
        r.flush_rows = 100;
        for k in 0..250 {
            r.set_time(k as f64 * 10.0); // every sample past the old 10 s flush interval
            r.scalar("battery/soc", 1.0 - k as f64 * 1e-3);
        }
        // two chunks of 100 sent, 50 samples still buffered
        assert_eq!(r.scalars["battery/soc"].0.len(), 50);
        assert_eq!(r.bytes_logged, 2 * 100 * 16);
        r.finish().unwrap();
    }

    /// The viewer we spawn listens on loopback only, shows no welcome screen (no examples
    /// manifest fetched) and has its analytics off.
    #[test]
    fn the_spawned_viewer_stays_on_this_machine() {
        let o = viewer_spawn_options();
        let bind = o.extra_args.iter().position(|a| a == "--bind").unwrap();
        assert_eq!(o.extra_args[bind + 1], "127.0.0.1");
        assert!(o.hide_welcome_screen);
        assert!(o.extra_env.iter().any(|(k, v)| k == "CI" && v == "1"));
    }
}
