//! The airwake table: a regular grid of air velocity around one building, in the building frame,
//! saved as `.npz` (format in `docs/airwake-format.md`). Loading validates everything the
//! sampler relies on, so sampling never fails on a loaded table.
//!
//! Building frame `b`: origin at the centre of the footprint on the ground (the building base),
//! `x_b` horizontal and 90° clockwise from the building heading (to the right of the long axis),
//! `y_b` along the heading (the long axis), `z_b` up. For heading 0 it is ENU shifted.

#![allow(clippy::needless_range_loop)] // index loops mirror the lattice formulas

use super::AirwakeError;
use super::npz::{NpyArray, NpyData, read_npz, write_npz};
use std::collections::BTreeMap;
use std::path::Path;

/// The format version this code writes and the only one it reads.
pub const FORMAT_VERSION: i64 = 1;
/// Value of the `kind` member.
pub const FORMAT_KIND: &str = "voltwake-airwake";

/// The building the table was computed for.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TableBuilding {
    /// Extent across the long axis (along `x_b`), m.
    pub width_m: f64,
    /// Extent along the long axis (along `y_b`), m.
    pub length_m: f64,
    pub height_m: f64,
    /// Pose in the baking scene (informational; the table is used at the pose of the building
    /// it is attached to).
    pub east_m: f64,
    pub north_m: f64,
    pub base_alt_msl_m: f64,
    pub heading_deg: f64,
}

/// The wind the table was computed for.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RefWind {
    /// Inflow speed at `ref_height_m` above ground, m/s (> 0).
    pub speed_mps: f64,
    /// Direction the wind blows FROM, degrees clockwise from the building heading.
    pub from_rel_deg: f64,
    /// Height above ground where `speed_mps` applies, m (0 for a uniform inflow).
    pub ref_height_m: f64,
}

/// Time-resolved velocity frames, played in a loop.
#[derive(Debug, Clone, PartialEq)]
pub struct Frames {
    /// Time between consecutive frames at the reference wind, s (> 0).
    pub interval_s: f64,
    /// Number of frames.
    pub count: usize,
    /// `[frame][k][j][i][component]`, building frame, m/s.
    pub uvw: Vec<f32>,
}

/// A loaded (or freshly baked) airwake table.
#[derive(Debug, Clone, PartialEq)]
pub struct AirwakeTable {
    /// Building-frame position of grid node (0, 0, 0), m.
    pub origin_m: [f64; 3],
    /// Node spacing along x_b, y_b, z_b, m (> 0).
    pub spacing_m: [f64; 3],
    /// Nodes along x_b, y_b, z_b (each ≥ 2).
    pub dims: [usize; 3],
    pub building: TableBuilding,
    pub ref_wind: RefWind,
    /// Mean velocity `[k][j][i][component]` (C order, x fastest), building frame, m/s.
    pub mean_uvw: Vec<f32>,
    /// Standard deviation of each velocity component about the mean, same layout, m/s.
    pub rms_uvw: Vec<f32>,
    pub frames: Option<Frames>,
    /// Free text: how it was made (command, solver settings).
    pub provenance: String,
}

/// Element type of the velocity fields on disk.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Storage {
    /// IEEE binary32: exact.
    #[default]
    F32,
    /// IEEE binary16: half the size; round-to-nearest with a relative error ≤ 2⁻¹¹ (4.9·10⁻⁴)
    /// of each component, plus ≤ 2⁻²⁵ m/s absolute below 6.1·10⁻⁵ m/s (subnormals): ≤ 16 mm/s
    /// below 32 m/s, ≤ 4 mm/s below 8 m/s. Components beyond ±65504 m/s cannot be stored.
    F16,
}

/// Largest velocity component error of [`Storage::F16`] for a component of magnitude `v_mps`.
pub fn f16_error_bound_mps(v_mps: f64) -> f64 {
    (v_mps.abs() * 2f64.powi(-11)).max(2f64.powi(-25))
}

/// Most grid nodes an airwake table may have (2^27 ≈ 134 M: 1.6 GB per f32 frame of three
/// components); a larger `dims` is refused at load.
pub const MAX_TABLE_NODES: usize = 1 << 27;

impl AirwakeTable {
    /// Number of grid nodes.
    pub fn node_count(&self) -> usize {
        self.dims.iter().product()
    }

    /// Far corner of the grid, building frame, m.
    pub fn max_corner_m(&self) -> [f64; 3] {
        std::array::from_fn(|a| self.origin_m[a] + self.spacing_m[a] * (self.dims[a] - 1) as f64)
    }

    /// Loop period of the frames at the reference wind, s (None for a mean-only table).
    pub fn period_s(&self) -> Option<f64> {
        self.frames.as_ref().map(|f| f.interval_s * f.count as f64)
    }

    /// Read and validate a table.
    pub fn load(path: &Path) -> Result<AirwakeTable, AirwakeError> {
        let f = crate::input_file::open_regular(path).map_err(|e| AirwakeError::Io {
            path: path.display().to_string(),
            source: e,
        })?;
        let arrays = read_npz(std::io::BufReader::new(f)).map_err(|e| AirwakeError::Format {
            path: path.display().to_string(),
            msg: e.to_string(),
        })?;
        Self::from_arrays(&path.display().to_string(), &arrays)
    }

    /// Build and validate from the arrays of an `.npz` (`src` names the source in errors).
    pub fn from_arrays(
        src: &str,
        a: &BTreeMap<String, NpyArray>,
    ) -> Result<AirwakeTable, AirwakeError> {
        let fmt = |msg: String| AirwakeError::Format {
            path: src.to_owned(),
            msg,
        };
        let get = |name: &str| {
            a.get(name).ok_or_else(|| AirwakeError::MissingArray {
                path: src.to_owned(),
                name: name.to_owned(),
            })
        };
        let nums = |name: &str, n: usize| -> Result<Vec<f64>, AirwakeError> {
            let arr = get(name)?;
            let v = arr
                .to_f64()
                .ok_or_else(|| fmt(format!("`{name}` must be numeric")))?;
            if v.len() != n || arr.shape_len() != n {
                return Err(AirwakeError::DimsMismatch {
                    path: src.to_owned(),
                    array: name.to_owned(),
                    expected: format!("{n} value(s)"),
                    found: format!("shape {:?}", arr.shape),
                });
            }
            if let Some(i) = v.iter().position(|x| !x.is_finite()) {
                return Err(AirwakeError::NonFinite {
                    path: src.to_owned(),
                    array: name.to_owned(),
                    at: format!("element {i}"),
                });
            }
            Ok(v)
        };

        // version first: an unknown version may have a different layout
        let ver_arr = get("format_version")?;
        let ver = ver_arr
            .to_i64()
            .filter(|v| v.len() == 1)
            .ok_or_else(|| fmt("`format_version` must be one integer".into()))?[0];
        if ver != FORMAT_VERSION {
            return Err(AirwakeError::UnknownVersion {
                path: src.to_owned(),
                found: ver,
                supported: FORMAT_VERSION,
            });
        }
        if let Some(k) = a.get("kind") {
            match &k.data {
                NpyData::Str(s) if s.first().map(String::as_str) == Some(FORMAT_KIND) => {}
                _ => return Err(fmt(format!("`kind` is not \"{FORMAT_KIND}\""))),
            }
        }
        let origin = nums("origin_m", 3)?;
        let spacing = nums("spacing_m", 3)?;
        for (axis, &s) in ["x", "y", "z"].iter().zip(&spacing) {
            if s <= 0.0 {
                return Err(AirwakeError::BadSpacing {
                    path: src.to_owned(),
                    axis: (*axis).to_owned(),
                    value: s,
                });
            }
        }
        let dims_arr = get("dims")?;
        let dims_v = dims_arr
            .to_i64()
            .filter(|v| v.len() == 3)
            .ok_or_else(|| fmt("`dims` must be three integers (nx, ny, nz)".into()))?;
        if dims_v.iter().any(|&d| d < 2) {
            return Err(fmt(format!(
                "`dims` {dims_v:?}: each axis needs at least 2 nodes"
            )));
        }
        // Checked against a stated limit before any field is read or indexed.
        let nodes = dims_v
            .iter()
            .try_fold(1i64, |a, &d| a.checked_mul(d))
            .filter(|&n| n <= MAX_TABLE_NODES as i64);
        if nodes.is_none() {
            return Err(fmt(format!(
                "`dims` {dims_v:?}: more than {MAX_TABLE_NODES} nodes"
            )));
        }
        let dims = [dims_v[0] as usize, dims_v[1] as usize, dims_v[2] as usize];
        let ext = nums("building_extent_m", 3)?;
        let pose = nums("building_pose", 4)?;
        if ext.iter().any(|&e| e <= 0.0) {
            return Err(fmt(format!("`building_extent_m` {ext:?} must be positive")));
        }
        let speed = nums("ref_wind_speed_mps", 1)?[0];
        if speed <= 0.0 {
            return Err(fmt(format!(
                "`ref_wind_speed_mps` = {speed}: the reference wind must be > 0"
            )));
        }
        let from_rel = nums("ref_wind_from_rel_deg", 1)?[0];
        let ref_h = nums("ref_wind_height_m", 1)?[0];
        let [nx, ny, nz] = dims;
        let field = |name: &str, lead: &[usize]| -> Result<Vec<f32>, AirwakeError> {
            let arr = get(name)?;
            let mut want: Vec<usize> = lead.to_vec();
            want.extend_from_slice(&[nz, ny, nx, 3]);
            if arr.shape != want {
                return Err(AirwakeError::DimsMismatch {
                    path: src.to_owned(),
                    array: name.to_owned(),
                    expected: format!("shape {want:?} from dims (nx, ny, nz) = {dims:?}"),
                    found: format!("shape {:?}", arr.shape),
                });
            }
            let v = match &arr.data {
                NpyData::F16(v) => v
                    .iter()
                    .map(|&b| half::f16::from_bits(b).to_f32())
                    .collect(),
                NpyData::F32(v) => v.clone(),
                NpyData::F64(v) => v.iter().map(|&x| x as f32).collect(),
                _ => {
                    return Err(fmt(format!("`{name}` must be float16, float32 or float64")));
                }
            };
            if v.len() != arr.shape_len() {
                return Err(fmt(format!("`{name}` holds fewer values than its shape")));
            }
            if let Some(p) = v.iter().position(|x| !x.is_finite()) {
                let c = p % 3;
                let n = p / 3;
                let i = n % nx;
                let j = (n / nx) % ny;
                let k = (n / (nx * ny)) % nz;
                let fr = n / (nx * ny * nz);
                let at = if lead.is_empty() {
                    format!("node (i, j, k) = ({i}, {j}, {k}), component {c}")
                } else {
                    format!("frame {fr}, node (i, j, k) = ({i}, {j}, {k}), component {c}")
                };
                return Err(AirwakeError::NonFinite {
                    path: src.to_owned(),
                    array: name.to_owned(),
                    at,
                });
            }
            Ok(v)
        };
        let mean = field("mean_uvw", &[])?;
        let rms = field("rms_uvw", &[])?;
        let frames = match a.get("frames_uvw") {
            None => None,
            Some(fa) => {
                let nt = *fa.shape.first().unwrap_or(&0);
                if nt == 0 {
                    return Err(fmt("`frames_uvw` has no frames".into()));
                }
                let uvw = field("frames_uvw", &[nt])?;
                let interval = nums("frame_interval_s", 1)?[0];
                if interval <= 0.0 {
                    return Err(fmt(format!("`frame_interval_s` = {interval} must be > 0")));
                }
                Some(Frames {
                    interval_s: interval,
                    count: nt,
                    uvw,
                })
            }
        };
        let provenance = match a.get("provenance").map(|p| &p.data) {
            Some(NpyData::Str(s)) => s.join("\n"),
            _ => String::new(),
        };
        Ok(AirwakeTable {
            origin_m: [origin[0], origin[1], origin[2]],
            spacing_m: [spacing[0], spacing[1], spacing[2]],
            dims,
            building: TableBuilding {
                width_m: ext[0],
                length_m: ext[1],
                height_m: ext[2],
                east_m: pose[0],
                north_m: pose[1],
                base_alt_msl_m: pose[2],
                heading_deg: pose[3],
            },
            ref_wind: RefWind {
                speed_mps: speed,
                from_rel_deg: from_rel,
                ref_height_m: ref_h,
            },
            mean_uvw: mean,
            rms_uvw: rms,
            frames,
            provenance,
        })
    }

    /// The arrays written to disk (velocity fields as float32).
    pub fn to_arrays(&self) -> BTreeMap<String, NpyArray> {
        self.to_arrays_as(Storage::F32)
    }

    /// The arrays written to disk, velocity fields stored as `storage`.
    pub fn to_arrays_as(&self, storage: Storage) -> BTreeMap<String, NpyArray> {
        let field = |shape: Vec<usize>, v: &[f32]| match storage {
            Storage::F32 => NpyArray::f32_nd(shape, v.to_vec()),
            Storage::F16 => NpyArray {
                shape,
                data: NpyData::F16(
                    v.iter()
                        .map(|&x| half::f16::from_f32(x).to_bits())
                        .collect(),
                ),
            },
        };
        let [nx, ny, nz] = self.dims;
        let b = &self.building;
        let mut m = BTreeMap::new();
        let mut put = |k: &str, a: NpyArray| {
            m.insert(k.to_owned(), a);
        };
        put("format_version", NpyArray::scalar_i64(FORMAT_VERSION));
        put("kind", NpyArray::string(FORMAT_KIND));
        put("origin_m", NpyArray::vec_f64(&self.origin_m));
        put("spacing_m", NpyArray::vec_f64(&self.spacing_m));
        put(
            "dims",
            NpyArray::vec_i64(&[nx as i64, ny as i64, nz as i64]),
        );
        put(
            "building_extent_m",
            NpyArray::vec_f64(&[b.width_m, b.length_m, b.height_m]),
        );
        put(
            "building_pose",
            NpyArray::vec_f64(&[b.east_m, b.north_m, b.base_alt_msl_m, b.heading_deg]),
        );
        put(
            "ref_wind_speed_mps",
            NpyArray::scalar_f64(self.ref_wind.speed_mps),
        );
        put(
            "ref_wind_from_rel_deg",
            NpyArray::scalar_f64(self.ref_wind.from_rel_deg),
        );
        put(
            "ref_wind_height_m",
            NpyArray::scalar_f64(self.ref_wind.ref_height_m),
        );
        put("mean_uvw", field(vec![nz, ny, nx, 3], &self.mean_uvw));
        put("rms_uvw", field(vec![nz, ny, nx, 3], &self.rms_uvw));
        if let Some(f) = &self.frames {
            put("frames_uvw", field(vec![f.count, nz, ny, nx, 3], &f.uvw));
            put("frame_interval_s", NpyArray::scalar_f64(f.interval_s));
        }
        put("provenance", NpyArray::string(&self.provenance));
        m
    }

    /// Write the table atomically (temporary file beside it, then rename): an interrupted
    /// write never leaves a half-written table under `path`.
    pub fn save(&self, path: &Path) -> Result<(), AirwakeError> {
        self.save_as(path, Storage::F32)
    }

    /// As [`Self::save`], velocity fields stored as `storage`.
    pub fn save_as(&self, path: &Path, storage: Storage) -> Result<(), AirwakeError> {
        if storage == Storage::F16 {
            let big = |v: &[f32]| v.iter().any(|x| x.abs() > 65504.0);
            if big(&self.mean_uvw)
                || big(&self.rms_uvw)
                || self.frames.as_ref().is_some_and(|f| big(&f.uvw))
            {
                return Err(AirwakeError::Format {
                    path: path.display().to_string(),
                    msg: "a velocity beyond ±65504 m/s cannot be stored as float16".into(),
                });
            }
        }
        let io = |e: std::io::Error| AirwakeError::Io {
            path: path.display().to_string(),
            source: e,
        };
        let mut cur = std::io::Cursor::new(Vec::new());
        write_npz(&mut cur, &self.to_arrays_as(storage)).map_err(|e| AirwakeError::Format {
            path: path.display().to_string(),
            msg: e.to_string(),
        })?;
        crate::assets::write_atomic(path, cur.get_ref()).map_err(io)
    }

    /// Trilinear interpolation weights for a building-frame point: base node and fractions.
    #[inline]
    fn locate(&self, p_b: [f64; 3]) -> Option<([usize; 3], [f32; 3])> {
        let mut base = [0usize; 3];
        let mut frac = [0f32; 3];
        for a in 0..3 {
            let s = (p_b[a] - self.origin_m[a]) / self.spacing_m[a];
            let n = (self.dims[a] - 1) as f64;
            // NaN fails both comparisons and is rejected too; a rounding hair outside the
            // boundary counts as on it
            if !(s >= -1e-9 && s <= n + 1e-9) {
                return None;
            }
            let s = s.clamp(0.0, n);
            let i = (s.floor() as usize).min(self.dims[a] - 2);
            base[a] = i;
            frac[a] = (s - i as f64) as f32;
        }
        Some((base, frac))
    }

    #[inline]
    fn trilinear(&self, data: &[f32], offset: usize, base: [usize; 3], fr: [f32; 3]) -> [f32; 3] {
        let [nx, ny, _] = self.dims;
        let idx = |i: usize, j: usize, k: usize| offset + 3 * (i + nx * (j + ny * k));
        let mut out = [0f32; 3];
        for dk in 0..2 {
            let wz = if dk == 0 { 1.0 - fr[2] } else { fr[2] };
            for dj in 0..2 {
                let wy = if dj == 0 { 1.0 - fr[1] } else { fr[1] };
                for di in 0..2 {
                    let wx = if di == 0 { 1.0 - fr[0] } else { fr[0] };
                    let w = wx * wy * wz;
                    let n = idx(base[0] + di, base[1] + dj, base[2] + dk);
                    out[0] += w * data[n];
                    out[1] += w * data[n + 1];
                    out[2] += w * data[n + 2];
                }
            }
        }
        out
    }

    /// How deep a building-frame point lies inside the grid, as a blend weight: 0 on the
    /// faces rising smoothly (smoothstep) to 1 at `band_m` inside; None outside.
    pub fn interior_weight(&self, p_b: [f64; 3], band_m: f64) -> Option<f64> {
        let hi = self.max_corner_m();
        let mut d = f64::INFINITY;
        for a in 0..3 {
            let da = (p_b[a] - self.origin_m[a]).min(hi[a] - p_b[a]);
            if da.is_nan() || da < -1e-9 {
                return None;
            }
            d = d.min(da);
        }
        if band_m <= 0.0 {
            return Some(1.0);
        }
        let x = (d / band_m).clamp(0.0, 1.0);
        Some(x * x * (3.0 - 2.0 * x))
    }

    /// Mean velocity at a building-frame point, m/s (None outside the grid).
    pub fn sample_mean_b(&self, p_b: [f64; 3]) -> Option<[f64; 3]> {
        let (b, f) = self.locate(p_b)?;
        let v = self.trilinear(&self.mean_uvw, 0, b, f);
        Some(v.map(f64::from))
    }

    /// Velocity fluctuation standard deviation at a building-frame point, m/s.
    pub fn sample_rms_b(&self, p_b: [f64; 3]) -> Option<[f64; 3]> {
        let (b, f) = self.locate(p_b)?;
        let v = self.trilinear(&self.rms_uvw, 0, b, f);
        Some(v.map(f64::from))
    }

    /// Velocity at a building-frame point and table time `t_table_s` (the frames loop; linear
    /// between frames). A mean-only table returns the mean. None outside the grid.
    pub fn sample_b(&self, p_b: [f64; 3], t_table_s: f64) -> Option<[f64; 3]> {
        let (b, f) = self.locate(p_b)?;
        let Some(fr) = &self.frames else {
            return Some(self.trilinear(&self.mean_uvw, 0, b, f).map(f64::from));
        };
        let n = fr.count;
        let stride = 3 * self.node_count();
        let phase = if t_table_s.is_finite() {
            (t_table_s / fr.interval_s).rem_euclid(n as f64)
        } else {
            0.0
        };
        let k0 = (phase.floor() as usize).min(n - 1);
        let k1 = (k0 + 1) % n;
        let w1 = (phase - k0 as f64) as f32;
        let v0 = self.trilinear(&fr.uvw, k0 * stride, b, f);
        if n == 1 || w1 == 0.0 {
            return Some(v0.map(f64::from));
        }
        let v1 = self.trilinear(&fr.uvw, k1 * stride, b, f);
        Some(std::array::from_fn(|c| {
            f64::from(v0[c] * (1.0 - w1) + v1[c] * w1)
        }))
    }
}
