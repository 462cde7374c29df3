//! Rerun recorder (feature `rerun`): streams a run to a spawned or connected viewer, or saves an
//! `.rrd`. One timeline, `sim_time` (seconds); the wall-clock `log_time` column and the recording
//! properties (which carry a start time) are turned off so recordings are reproducible; the
//! recording id is derived from the scene, not random.
//!
//! Scalar series are buffered and sent as columns (`send_columns`) every `flush_every_s` of
//! simulated time: one chunk per series per flush instead of one per sample, which is what keeps
//! writing a 20-minute flight well under a second. Saving writes to a temporary file beside the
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
    trails: BTreeMap<String, Vec<[f32; 3]>>,
    last_flush_s: f64,
    last_trail_s: f64,
    /// (temporary path, final path) when saving.
    save: Option<(PathBuf, PathBuf)>,
    error: Option<String>,
    pub flush_every_s: f64,
    pub trail_every_s: f64,
    /// Disk budget of a saved recording, bytes: when what was logged (or the file) passes it,
    /// [`Recorder::stop_requested`] asks the runner to stop, and the file closes complete.
    pub max_bytes: u64,
    /// Bytes handed to the stream so far (samples, poses, trails, static geometry).
    bytes_logged: u64,
    stop: Option<String>,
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

impl RerunRecorder {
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
            RerunSink::Spawn => (builder.spawn().map_err(stream_err)?, None),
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
            last_trail_s: f64::NEG_INFINITY,
            save,
            error: None,
            flush_every_s: 10.0,
            trail_every_s: 1.0,
            max_bytes: u64::MAX,
            bytes_logged: 0,
            stop: None,
        })
    }

    fn note<E: std::fmt::Display>(&mut self, r: Result<(), E>) {
        if let Err(e) = r {
            self.error.get_or_insert_with(|| e.to_string());
        }
    }

    fn flush_scalars(&mut self) {
        let series = std::mem::take(&mut self.scalars);
        for (path, (t, v)) in series {
            if t.is_empty() {
                continue;
            }
            self.bytes_logged = self.bytes_logged.saturating_add(16 * t.len() as u64);
            let times = rerun::TimeColumn::new_duration_secs("sim_time", t);
            match rerun::Scalars::new(v).columns_of_unit_batches() {
                Ok(cols) => {
                    let r = self.rec.send_columns(path.as_str(), [times], cols);
                    self.note(r);
                }
                Err(e) => {
                    self.error.get_or_insert_with(|| e.to_string());
                }
            }
        }
    }

    fn log_trails(&mut self) {
        let trails: Vec<(String, Vec<[f32; 3]>)> = self
            .trails
            .iter()
            .map(|(k, v)| (k.clone(), v.clone()))
            .collect();
        for (path, pts) in trails {
            if pts.len() >= 2 {
                self.bytes_logged = self.bytes_logged.saturating_add(12 * pts.len() as u64);
                let r = self.rec.log(
                    path.as_str(),
                    &rerun::LineStrips3D::new([pts])
                        .with_colors([rerun::Color::from_rgb(255, 140, 0)])
                        .with_radii([rerun::Radius::new_ui_points(2.0)]),
                );
                self.note(r);
            }
        }
    }
}

fn temp_beside(path: &Path) -> PathBuf {
    let name = path
        .file_name()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| "out.rrd".into());
    path.with_file_name(format!(".{name}.partial-{}", std::process::id()))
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
        if t_s - self.last_flush_s >= self.flush_every_s {
            self.flush_scalars();
            self.log_trails();
            self.last_flush_s = t_s;
            self.check_budget();
        }
    }
    fn scalar(&mut self, path: &str, value: f64) {
        if !value.is_finite() {
            return;
        }
        let e = self.scalars.entry(path.to_owned()).or_default();
        e.0.push(self.t_s);
        e.1.push(value);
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
        if trail.is_empty() || t - self.last_trail_s >= self.trail_every_s {
            trail.push(f32x3(pos));
            self.last_trail_s = t;
        }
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
        self.log_trails();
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
