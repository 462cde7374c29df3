//! Recorders: where a run's outputs go. The runner calls a [`Recorder`] at every output tick;
//! implementations keep series in memory (metrics, plots), write CSV, or stream to Rerun
//! (`rerun` feature, [`rerun_rec`]). Entity paths are the names of the series everywhere (CSV
//! columns, Rerun entities, metrics) and are listed in `docs/entity-paths.md`.

use crate::events::Level;
pub mod csv_rec;
pub mod layout;
pub mod memory;
#[cfg(feature = "rerun")]
pub mod rerun_blueprint;
#[cfg(feature = "rerun")]
pub mod rerun_rec;
pub mod series_style;

pub use csv_rec::CsvRecorder;
pub use memory::MemoryRecorder;

/// Most characters of the scene name kept in a recording id.
pub const RECORDING_ID_NAME_CHARS: usize = 40;

/// A recording id from a scene name and a hash of what else identifies the run:
/// `voltwake-<name>-<hash>`, the name reduced to letters, digits, `_` and `-` and cut to
/// [`RECORDING_ID_NAME_CHARS`] characters. The id is written into every chunk of a recording,
/// so it must stay short whatever the name (a 1 MB scene name once made a 3.5 GB `.rrd`); the
/// whole name is stored once, as the recording's name property (`RerunRecorder::new`).
pub fn recording_id(scene_name: &str, hash: u64) -> String {
    let name: String = scene_name
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '-' {
                c
            } else {
                '_'
            }
        })
        .take(RECORDING_ID_NAME_CHARS)
        .collect();
    format!("voltwake-{name}-{hash:016x}")
}

/// The recording id of a scene as flown (its `--set` overrides applied): a hash of the whole
/// scene, so the CLI and the editor give the same scene the same id (re-runs replace each other
/// in the viewer) and any change gives another. FNV-1a 64 over the scene's TOML: stable across
/// builds and platforms, unlike the standard library's hasher.
pub fn scene_recording_id(scene: &crate::scenario::Scene) -> String {
    let text = toml::to_string(scene).unwrap_or_else(|_| scene.name.clone());
    recording_id(&scene.name, fnv1a_64(text.as_bytes()))
}

/// FNV-1a, 64 bits (Fowler–Noll–Vo; offset basis 0xcbf29ce484222325, prime 0x100000001b3).
fn fnv1a_64(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325u64, |h, b| {
        (h ^ u64::from(*b)).wrapping_mul(0x0100_0000_01b3)
    })
}

#[cfg(test)]
mod tests {
    #[test]
    fn fnv1a_matches_the_published_test_vectors() {
        // the reference implementation's vectors (Noll, "FNV hash", test suite)
        assert_eq!(super::fnv1a_64(b""), 0xcbf29ce484222325);
        assert_eq!(super::fnv1a_64(b"a"), 0xaf63dc4c8601ec8c);
        assert_eq!(super::fnv1a_64(b"foobar"), 0x85944171f73967e8);
    }

    #[test]
    fn scene_recording_id_follows_the_scene_content() {
        let path =
            std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenes/kvny_ktoa.toml");
        let a = crate::scenario::load_scene(&path).unwrap().scene;
        let id = super::scene_recording_id(&a);
        assert_eq!(id, super::scene_recording_id(&a.clone()));
        assert!(id.starts_with("voltwake-KVNY_to_KTOA_commute-"), "{id}");
        let mut b = a.clone();
        b.atmosphere.isa_delta_c += 1.0;
        assert_ne!(id, super::scene_recording_id(&b));
    }

    #[test]
    fn recording_id_is_short_whatever_the_name() {
        let long = "é".repeat(1_000_000);
        let id = super::recording_id(&long, 7);
        assert_eq!(id.len(), "voltwake--".len() + 40 + 16);
        assert_eq!(
            super::recording_id("Rooftop approach, rotor 1", 0xab),
            "voltwake-Rooftop_approach__rotor_1-00000000000000ab"
        );
    }
}

/// A coloured triangle mesh in the local ENU display frame (x east, y north, z up, metres).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Mesh {
    pub positions_enu_m: Vec<[f32; 3]>,
    pub triangles: Vec<[u32; 3]>,
    /// Per-vertex RGBA colours (may be empty).
    pub colors_rgba: Vec<[u8; 4]>,
}

/// An axis-aligned box in a body's own frame, placed by a pose.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BoxShape {
    pub center_enu_m: [f64; 3],
    pub half_size_m: [f64; 3],
    /// Rotation about the up axis, rad (counter-clockwise from east).
    pub yaw_rad: f64,
    pub color_rgba: [u8; 4],
}

/// Receives a run's outputs. Every method but `scalar` has a no-op default so simple recorders
/// (CSV, metrics) implement only what they use. Times are simulation time only (`sim_time`);
/// no wall-clock data may be recorded.
pub trait Recorder {
    /// Start of an output tick at simulation time `t_s`.
    fn set_time(&mut self, t_s: f64);
    /// One value of a scalar time series.
    fn scalar(&mut self, path: &str, value: f64);
    /// Pose of a body: position in local ENU (m) and orientation quaternion `enu_from_body`
    /// as `[x, y, z, w]`.
    fn pose(&mut self, _path: &str, _pos_enu_m: [f64; 3], _quat_enu_from_body_xyzw: [f64; 4]) {}
    /// Append a point to a growing trail (the flown path).
    fn trail_point(&mut self, _path: &str, _pos_enu_m: [f64; 3]) {}
    /// Display geometry at the current time, in the frame of the parent entity's pose: flat
    /// ellipsoids (rotor discs) given by centre and half sizes, with colours.
    fn discs(
        &mut self,
        _path: &str,
        _centers: &[[f64; 3]],
        _half_sizes: &[[f64; 3]],
        _colors: &[[u8; 4]],
    ) {
    }
    /// Arrows at the current time (thrust vectors), in the frame of the parent entity's pose.
    fn arrows(
        &mut self,
        _path: &str,
        _origins: &[[f64; 3]],
        _vectors: &[[f64; 3]],
        _colors: &[[u8; 4]],
    ) {
    }
    /// A discrete event (fault, mode change, limit exceedance) at the current time, with its
    /// level ([`crate::events`]).
    fn event(&mut self, _path: &str, _level: Level, _text: &str) {}
    /// Whether this recorder shows static display geometry (terrain mesh, wake slices, route
    /// lines). Recorders that keep only series (memory, CSV) say no, so a run that records
    /// nothing does not build the display data.
    fn wants_geometry(&self) -> bool {
        true
    }
    /// Static geometry, logged once.
    fn static_mesh(&mut self, _path: &str, _mesh: &Mesh) {}
    fn static_line_strip(&mut self, _path: &str, _points_enu_m: &[[f64; 3]], _color_rgba: [u8; 4]) {
    }
    fn static_points(
        &mut self,
        _path: &str,
        _points_enu_m: &[[f64; 3]],
        _labels: &[String],
        _color_rgba: [u8; 4],
    ) {
    }
    fn static_boxes(&mut self, _path: &str, _boxes: &[BoxShape]) {}
    /// A coloured image (e.g. a slice of an airwake field) placed as a static entity.
    fn static_image_rgba(&mut self, _path: &str, _width: u32, _height: u32, _rgba: &[u8]) {}
    /// Flush and close; after this returns Ok the output is complete on disk.
    fn finish(&mut self) -> Result<(), RecorderError> {
        Ok(())
    }
    /// Why the run should stop now (an output reached its budget); asked after every output
    /// tick.
    fn stop_requested(&self) -> Option<String> {
        None
    }
}

#[derive(Debug, thiserror::Error)]
pub enum RecorderError {
    #[error("cannot write {path}: {source}")]
    Io {
        path: String,
        source: std::io::Error,
    },
    #[error("recording stream error: {0}")]
    Stream(String),
}

/// Fan-out to several recorders.
#[derive(Default)]
pub struct MultiRecorder<'a> {
    pub sinks: Vec<&'a mut dyn Recorder>,
}

impl Recorder for MultiRecorder<'_> {
    fn wants_geometry(&self) -> bool {
        self.sinks.iter().any(|s| s.wants_geometry())
    }
    fn set_time(&mut self, t_s: f64) {
        self.sinks.iter_mut().for_each(|s| s.set_time(t_s));
    }
    fn scalar(&mut self, path: &str, value: f64) {
        self.sinks.iter_mut().for_each(|s| s.scalar(path, value));
    }
    fn pose(&mut self, path: &str, pos: [f64; 3], q: [f64; 4]) {
        self.sinks.iter_mut().for_each(|s| s.pose(path, pos, q));
    }
    fn trail_point(&mut self, path: &str, pos: [f64; 3]) {
        self.sinks.iter_mut().for_each(|s| s.trail_point(path, pos));
    }
    fn discs(&mut self, path: &str, c: &[[f64; 3]], h: &[[f64; 3]], col: &[[u8; 4]]) {
        self.sinks.iter_mut().for_each(|s| s.discs(path, c, h, col));
    }
    fn arrows(&mut self, path: &str, o: &[[f64; 3]], v: &[[f64; 3]], col: &[[u8; 4]]) {
        self.sinks
            .iter_mut()
            .for_each(|s| s.arrows(path, o, v, col));
    }
    fn event(&mut self, path: &str, level: Level, text: &str) {
        self.sinks
            .iter_mut()
            .for_each(|s| s.event(path, level, text));
    }
    fn static_mesh(&mut self, path: &str, mesh: &Mesh) {
        self.sinks
            .iter_mut()
            .for_each(|s| s.static_mesh(path, mesh));
    }
    fn static_line_strip(&mut self, path: &str, pts: &[[f64; 3]], c: [u8; 4]) {
        self.sinks
            .iter_mut()
            .for_each(|s| s.static_line_strip(path, pts, c));
    }
    fn static_points(&mut self, path: &str, pts: &[[f64; 3]], labels: &[String], c: [u8; 4]) {
        self.sinks
            .iter_mut()
            .for_each(|s| s.static_points(path, pts, labels, c));
    }
    fn static_boxes(&mut self, path: &str, boxes: &[BoxShape]) {
        self.sinks
            .iter_mut()
            .for_each(|s| s.static_boxes(path, boxes));
    }
    fn static_image_rgba(&mut self, path: &str, w: u32, h: u32, rgba: &[u8]) {
        self.sinks
            .iter_mut()
            .for_each(|s| s.static_image_rgba(path, w, h, rgba));
    }
    fn finish(&mut self) -> Result<(), RecorderError> {
        for s in self.sinks.iter_mut() {
            s.finish()?;
        }
        Ok(())
    }
    fn stop_requested(&self) -> Option<String> {
        self.sinks.iter().find_map(|s| s.stop_requested())
    }
}

/// A recorder that drops everything (benchmarks with recording off).
#[derive(Debug, Default)]
pub struct NullRecorder;
impl Recorder for NullRecorder {
    fn wants_geometry(&self) -> bool {
        false
    }
    fn set_time(&mut self, _t_s: f64) {}
    fn scalar(&mut self, _path: &str, _value: f64) {}
}
