//! An airwake table attached to a building of a scene, scaled and turned to the scene's wind.
//!
//! Scaling (Reynolds-number independence of sharp-edged bluff-body flow): velocities scale with
//! `s = scene wind speed / table reference speed`, and time with `1/s` (the table is played at
//! `t_table = s·t`, so eddies pass `s` times faster).
//!
//! Direction: the table holds the flow for one wind direction relative to the building
//! (`ref_wind.from_rel_deg`). The scene's relative direction is `wind.from_deg −
//! building.heading_deg`. The difference is first reduced by the building's symmetry (a multiple
//! of 180° for a rectangle, of 90° for a square footprint: the flow field is turned with the
//! building, which maps onto itself). What remains must be within a tolerance (10° by default,
//! [`DEFAULT_DIRECTION_TOLERANCE_DEG`]), else [`AirwakeError::DirectionMismatch`]: a wake for
//! another direction would put the wake on the wrong side. Within the tolerance the velocity
//! vectors are turned by the residual angle (the wake geometry stays fixed to the building), so
//! the far field matches the scene wind.
//!
//! Nesting ([`AttachedAirwake::with_nested`]): finer tables of the same building and wind (from
//! the same nested bake) over parts of the base table's region. A point takes the finest table
//! that holds it, blended linearly (smoothstep weight) into the base table over a band of one
//! base-table spacing inside the fine table's faces, so a rotor crossing a fine table's edge
//! sees no jump. Of overlapping fine tables the one with the largest weight is used.

use super::{AirwakeError, AirwakeTable};
use crate::scenario::{Building, WindConfig};
use std::sync::Arc;

/// Largest accepted residual between the scene's and the table's relative wind direction, deg.
pub const DEFAULT_DIRECTION_TOLERANCE_DEG: f64 = 10.0;
/// Largest accepted relative difference between the table's and the scene's building size.
pub const BUILDING_SIZE_TOLERANCE: f64 = 0.05;

/// A table placed at a building pose and scaled to the scene wind. Sampling allocates nothing.
#[derive(Debug, Clone)]
pub struct AttachedAirwake {
    table: Arc<AirwakeTable>,
    /// Finer tables inside the base table's region, finest first.
    fine: Vec<Arc<AirwakeTable>>,
    /// Width of the blend band inside a fine table's faces, m.
    blend_m: f64,
    east_m: f64,
    north_m: f64,
    base_alt_msl_m: f64,
    cos_h: f64,
    sin_h: f64,
    /// Rotation of points from the building frame into the table frame (symmetry turn).
    pt_cos: f64,
    pt_sin: f64,
    /// Rotation of velocities from the table frame into the building frame (symmetry turn plus
    /// residual), including the speed scale.
    vel_cos_s: f64,
    vel_sin_s: f64,
    speed_scale: f64,
    /// Residual direction difference actually applied, deg.
    residual_deg: f64,
}

fn wrap_deg(a: f64) -> f64 {
    (a + 180.0).rem_euclid(360.0) - 180.0
}

impl AttachedAirwake {
    /// Attach with the default direction tolerance. The building's `base_alt_msl_m` defaults to
    /// 0 when the scene leaves it to the terrain; use [`Self::with_base_alt_msl_m`] to set it.
    pub fn new(
        table: impl Into<Arc<AirwakeTable>>,
        building: &Building,
        wind: &WindConfig,
    ) -> Result<Self, AirwakeError> {
        let scale = building.airwake.as_ref().is_none_or(|a| a.scale_with_wind);
        Self::with_options(
            table.into(),
            building,
            wind,
            scale,
            DEFAULT_DIRECTION_TOLERANCE_DEG,
        )
    }

    /// Attach with explicit options. `scale_with_wind = false` uses the table as baked (its
    /// velocities, its direction relative to the building), ignoring the scene wind.
    pub fn with_options(
        table: Arc<AirwakeTable>,
        building: &Building,
        wind: &WindConfig,
        scale_with_wind: bool,
        direction_tolerance_deg: f64,
    ) -> Result<Self, AirwakeError> {
        let tb = &table.building;
        let name = building.name.clone();
        let check = |what: &str, table_v: f64, scene_v: f64| -> Result<(), AirwakeError> {
            if !scene_v.is_finite()
                || (table_v - scene_v).abs() > BUILDING_SIZE_TOLERANCE * table_v.abs().max(1e-9)
            {
                return Err(AirwakeError::BuildingMismatch {
                    building: name.clone(),
                    msg: format!(
                        "{what} is {scene_v} m in the scene but the table was computed for \
                         {table_v} m (tolerance {:.0} %)",
                        BUILDING_SIZE_TOLERANCE * 100.0
                    ),
                });
            }
            Ok(())
        };
        check("length_m", tb.length_m, building.length_m)?;
        check("width_m", tb.width_m, building.width_m)?;
        check("height_m", tb.height_m, building.height_m)?;
        for (f, v) in [
            ("east_m", building.east_m),
            ("north_m", building.north_m),
            ("heading_deg", building.heading_deg),
        ] {
            if !v.is_finite() {
                return Err(AirwakeError::BuildingMismatch {
                    building: name.clone(),
                    msg: format!("{f} must be finite, got {v}"),
                });
            }
        }
        let h = building.heading_deg.to_radians();
        let mut out = Self {
            table: table.clone(),
            fine: Vec::new(),
            blend_m: 0.0,
            east_m: building.east_m,
            north_m: building.north_m,
            base_alt_msl_m: building.base_alt_msl_m.unwrap_or(0.0),
            cos_h: h.cos(),
            sin_h: h.sin(),
            pt_cos: 1.0,
            pt_sin: 0.0,
            vel_cos_s: 1.0,
            vel_sin_s: 0.0,
            speed_scale: 1.0,
            residual_deg: 0.0,
        };
        if !scale_with_wind {
            return Ok(out);
        }
        let speed_mps = crate::units::kt_to_mps(wind.speed_kt);
        if !(speed_mps.is_finite() && speed_mps >= 0.0 && wind.from_deg.is_finite()) {
            return Err(AirwakeError::BadWind(format!(
                "speed {} kt from {}° is not a valid wind",
                wind.speed_kt, wind.from_deg
            )));
        }
        let s = speed_mps / table.ref_wind.speed_mps;
        out.speed_scale = s;
        if speed_mps == 0.0 {
            // calm: no wake; direction is meaningless
            out.vel_cos_s = 0.0;
            return Ok(out);
        }
        let scene_rel = wrap_deg(wind.from_deg - building.heading_deg);
        let table_rel = table.ref_wind.from_rel_deg;
        // counter-clockwise turn of the flow from the table into the building frame
        let alpha = wrap_deg(table_rel - scene_rel);
        let square = (tb.length_m - tb.width_m).abs() <= 0.01 * tb.length_m.max(tb.width_m);
        let step = if square { 90.0 } else { 180.0 };
        let k = (alpha / step).round();
        let sym = k * step;
        let residual = wrap_deg(alpha - sym);
        if residual.abs() > direction_tolerance_deg {
            return Err(AirwakeError::DirectionMismatch {
                building: name,
                table_rel_deg: table_rel,
                scene_rel_deg: scene_rel,
                residual_deg: residual,
                tolerance_deg: direction_tolerance_deg,
            });
        }
        let sr = sym.to_radians();
        // points: building → table frame is the inverse turn
        out.pt_cos = sr.cos();
        out.pt_sin = -sr.sin();
        let ar = (sym + residual).to_radians();
        out.vel_cos_s = ar.cos() * s;
        out.vel_sin_s = ar.sin() * s;
        out.residual_deg = residual;
        Ok(out)
    }

    /// Nest finer tables (each with the source named in errors) in the base table. Each must
    /// be for the same building (extents within 10⁻⁶) and reference wind, and finer than the
    /// base (its largest spacing below the base's smallest).
    pub fn with_nested(
        mut self,
        tables: Vec<(String, AirwakeTable)>,
        base_src: &str,
    ) -> Result<Self, AirwakeError> {
        let base = self.table.clone();
        let same = |a: f64, b: f64| (a - b).abs() <= 1e-6 * a.abs().max(b.abs()).max(1.0);
        for (src, t) in tables {
            let err = |msg: String| AirwakeError::Nest {
                path: src.clone(),
                base: base_src.to_owned(),
                msg,
            };
            let (tb, bb) = (&t.building, &base.building);
            if !(same(tb.width_m, bb.width_m)
                && same(tb.length_m, bb.length_m)
                && same(tb.height_m, bb.height_m))
            {
                return Err(err(format!(
                    "it is for a {} × {} × {} m building, the base table for {} × {} × {} m",
                    tb.width_m, tb.length_m, tb.height_m, bb.width_m, bb.length_m, bb.height_m
                )));
            }
            let (tw, bw) = (&t.ref_wind, &base.ref_wind);
            if !(same(tw.speed_mps, bw.speed_mps)
                && same(tw.from_rel_deg, bw.from_rel_deg)
                && same(tw.ref_height_m, bw.ref_height_m))
            {
                return Err(err(format!(
                    "its reference wind ({} m/s from {}° at {} m) is not the base table's ({} m/s \
                     from {}° at {} m)",
                    tw.speed_mps,
                    tw.from_rel_deg,
                    tw.ref_height_m,
                    bw.speed_mps,
                    bw.from_rel_deg,
                    bw.ref_height_m
                )));
            }
            let fine_max = t.spacing_m.iter().copied().fold(0.0, f64::max);
            let base_min = base.spacing_m.iter().copied().fold(f64::INFINITY, f64::min);
            if fine_max >= base_min {
                return Err(err(format!(
                    "its spacing ({fine_max} m) is not finer than the base table's ({base_min} m)"
                )));
            }
            self.fine.push(Arc::new(t));
        }
        self.fine.sort_by(|a, b| {
            let m = |t: &AirwakeTable| t.spacing_m.iter().copied().fold(0.0, f64::max);
            m(a).total_cmp(&m(b))
        });
        self.blend_m = base.spacing_m.iter().copied().fold(0.0, f64::max);
        Ok(self)
    }

    /// The nested finer tables, finest first.
    pub fn nested_tables(&self) -> impl Iterator<Item = &AirwakeTable> {
        self.fine.iter().map(|t| t.as_ref())
    }

    /// `f` of the finest table holding table-frame point `p_t`, blended into the base table
    /// near the fine table's faces.
    #[inline]
    fn blended(
        &self,
        p_t: [f64; 3],
        f: impl Fn(&AirwakeTable) -> Option<[f64; 3]>,
    ) -> Option<[f64; 3]> {
        let mut best: Option<(f64, &AirwakeTable)> = None;
        for t in &self.fine {
            if let Some(w) = t.interior_weight(p_t, self.blend_m)
                && best.is_none_or(|(bw, _)| w > bw)
            {
                best = Some((w, t));
                if w >= 1.0 {
                    break;
                }
            }
        }
        match best {
            None => f(&self.table),
            Some((w, t)) if w >= 1.0 => f(t),
            Some((w, t)) => match f(&self.table) {
                Some(c) => {
                    let v = f(t)?;
                    Some(std::array::from_fn(|a| c[a] + w * (v[a] - c[a])))
                }
                None => f(t),
            },
        }
    }

    /// Set the building base altitude (e.g. from the terrain under it), m MSL.
    pub fn with_base_alt_msl_m(mut self, base_alt_msl_m: f64) -> Self {
        self.base_alt_msl_m = base_alt_msl_m;
        self
    }

    pub fn table(&self) -> &AirwakeTable {
        &self.table
    }
    /// Velocity scale applied (scene speed / table reference speed).
    pub fn speed_scale(&self) -> f64 {
        self.speed_scale
    }
    /// Residual direction difference the velocities were turned by, deg.
    pub fn residual_direction_deg(&self) -> f64 {
        self.residual_deg
    }
    pub fn base_alt_msl_m(&self) -> f64 {
        self.base_alt_msl_m
    }

    /// Building-frame coordinates of a scene ENU point (vertical = altitude MSL).
    #[inline]
    pub fn building_from_enu(&self, pos_enu_m: [f64; 3]) -> [f64; 3] {
        let de = pos_enu_m[0] - self.east_m;
        let dn = pos_enu_m[1] - self.north_m;
        [
            de * self.cos_h - dn * self.sin_h,
            de * self.sin_h + dn * self.cos_h,
            pos_enu_m[2] - self.base_alt_msl_m,
        ]
    }

    /// Scene ENU coordinates of a building-frame point.
    #[inline]
    pub fn enu_from_building(&self, p_b: [f64; 3]) -> [f64; 3] {
        [
            self.east_m + p_b[0] * self.cos_h + p_b[1] * self.sin_h,
            self.north_m - p_b[0] * self.sin_h + p_b[1] * self.cos_h,
            p_b[2] + self.base_alt_msl_m,
        ]
    }

    #[inline]
    fn table_from_building(&self, p_b: [f64; 3]) -> [f64; 3] {
        [
            p_b[0] * self.pt_cos - p_b[1] * self.pt_sin,
            p_b[0] * self.pt_sin + p_b[1] * self.pt_cos,
            p_b[2],
        ]
    }

    #[inline]
    fn enu_velocity(&self, v_t: [f64; 3], scale_z: f64) -> [f64; 3] {
        // table → building frame (turn + scale), then building → ENU
        let vx = v_t[0] * self.vel_cos_s - v_t[1] * self.vel_sin_s;
        let vy = v_t[0] * self.vel_sin_s + v_t[1] * self.vel_cos_s;
        [
            vx * self.cos_h + vy * self.sin_h,
            -vx * self.sin_h + vy * self.cos_h,
            v_t[2] * scale_z,
        ]
    }

    /// Air velocity (where the air moves to) at a scene point and simulation time, ENU m/s.
    /// None outside the table (the vehicle reports that it left the table).
    #[inline]
    pub fn wind_enu_mps(&self, pos_enu_m: [f64; 3], t_s: f64) -> Option<[f64; 3]> {
        let p_t = self.table_from_building(self.building_from_enu(pos_enu_m));
        let tt = t_s * self.speed_scale;
        let v = if self.fine.is_empty() {
            self.table.sample_b(p_t, tt)?
        } else {
            self.blended(p_t, |t| t.sample_b(p_t, tt))?
        };
        Some(self.enu_velocity(v, self.speed_scale))
    }

    /// Mean air velocity (no fluctuation), ENU m/s.
    pub fn mean_wind_enu_mps(&self, pos_enu_m: [f64; 3]) -> Option<[f64; 3]> {
        let p_t = self.table_from_building(self.building_from_enu(pos_enu_m));
        let v = self.blended(p_t, |t| t.sample_mean_b(p_t))?;
        Some(self.enu_velocity(v, self.speed_scale))
    }

    /// Fluctuation standard deviation of each ENU component, m/s (the table's components are
    /// taken as uncorrelated when turned into ENU).
    pub fn rms_enu_mps(&self, pos_enu_m: [f64; 3]) -> Option<[f64; 3]> {
        let p_t = self.table_from_building(self.building_from_enu(pos_enu_m));
        let r = self.blended(p_t, |t| t.sample_rms_b(p_t))?;
        // columns of the table → ENU matrix
        let ex = self.enu_velocity([1.0, 0.0, 0.0], 0.0);
        let ey = self.enu_velocity([0.0, 1.0, 0.0], 0.0);
        Some([
            ((ex[0] * r[0]).powi(2) + (ey[0] * r[1]).powi(2)).sqrt(),
            ((ex[1] * r[0]).powi(2) + (ey[1] * r[1]).powi(2)).sqrt(),
            (r[2] * self.speed_scale).abs(),
        ])
    }

    /// Whether a scene point lies inside the table.
    pub fn contains(&self, pos_enu_m: [f64; 3]) -> bool {
        let p_t = self.table_from_building(self.building_from_enu(pos_enu_m));
        self.table.sample_mean_b(p_t).is_some()
            || self.fine.iter().any(|t| t.sample_mean_b(p_t).is_some())
    }

    /// Corners of the table region in the building frame after the symmetry turn
    /// (min, max), m.
    pub fn building_frame_bounds_m(&self) -> ([f64; 3], [f64; 3]) {
        let t = &self.table;
        let lo = t.origin_m;
        let hi = t.max_corner_m();
        let mut bmin = [f64::INFINITY; 3];
        let mut bmax = [f64::NEG_INFINITY; 3];
        for &x in &[lo[0], hi[0]] {
            for &y in &[lo[1], hi[1]] {
                // inverse of table_from_building
                let bx = x * self.pt_cos + y * self.pt_sin;
                let by = -x * self.pt_sin + y * self.pt_cos;
                bmin[0] = bmin[0].min(bx);
                bmax[0] = bmax[0].max(bx);
                bmin[1] = bmin[1].min(by);
                bmax[1] = bmax[1].max(by);
            }
        }
        bmin[2] = lo[2];
        bmax[2] = hi[2];
        (bmin, bmax)
    }
}
