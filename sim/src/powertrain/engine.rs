//! Internal-combustion engine by the Willans-line method (SPEC §5).
//!
//! The engine is described in normalised variables, so one fitted model serves any displacement
//! and stroke (Guzzella & Onder 2010, "Introduction to Modeling and Control of Internal
//! Combustion Engine Systems", 2nd ed., §2.x; Guzzella & Sciarretta 2013, "Vehicle Propulsion
//! Systems", 3rd ed., §3.2 "Willans approximation"):
//!
//! * mean piston speed `cm = S·ω/π` (m/s),
//! * mean effective pressure `pme = 2π·n_r·T / V_d` (Pa), with `n_r` crank revolutions per cycle
//!   (2 for a four-stroke engine),
//! * available mean effective pressure `pma = H_l·ṁ_f·2π·n_r / (ω·V_d)` (Pa): the fuel energy
//!   supplied per cycle and per unit displacement.
//!
//! The extended Willans line is
//! `pme = e0(cm)·pma − e1(cm)·pma² − pme_loss(cm)` with `e0 = e00 + e01·cm + e02·cm²`,
//! `e1 = e10 + e11·cm` and `pme_loss = pmloss0 + pmloss2·cm²`. It is linear in the seven
//! coefficients, which [`fit_willans`] finds by multiple linear regression (nalgebra SVD) from
//! engine test points, returning R².
//!
//! Brake-specific fuel consumption at fixed speed is `bsfc ∝ pma/pme`; it falls with load while
//! `pma < sqrt(pme_loss/e1)` and rises beyond (closed form used by the tests).

mod asset;
mod iol;

pub use asset::{EngineAsset, EngineTestPointRow, FullLoadRow, load_engine_asset};
pub use iol::{IdealOperatingLine, IolPoint};

use nalgebra::{DMatrix, DVector};
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

/// Fuels with their properties.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum FuelKind {
    Gasoline,
    Diesel,
    JetA,
}

/// Lower heating value, density and CO2 emission factor of a fuel.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FuelProperties {
    /// Lower heating value (net calorific value), J/kg.
    pub lhv_j_per_kg: f64,
    /// Density at 15 °C, kg/m³.
    pub density_kg_per_m3: f64,
    /// CO2 emitted per kg of fuel burnt, kg/kg.
    pub co2_kg_per_kg: f64,
}

impl FuelKind {
    /// Properties. LHV: IPCC 2006 Guidelines for National Greenhouse Gas Inventories, Vol. 2
    /// (Energy), Ch. 1, Table 1.2 default net calorific values (motor gasoline 44.3, gas/diesel
    /// oil 43.0, jet kerosene 44.1 TJ/Gg). CO2: the same guidelines, Table 1.4 default carbon
    /// dioxide emission factors (69 300, 74 100, 71 500 kg/TJ) × the NCV above. Density: the
    /// middle of the specification ranges at 15 °C: EN 228 gasoline 720–775 kg/m³, EN 590
    /// diesel 820–845 kg/m³, ASTM D1655 Jet A 775–840 kg/m³.
    pub fn properties(self) -> FuelProperties {
        let (ncv_mj_kg, co2_kg_per_tj, rho) = match self {
            FuelKind::Gasoline => (44.3, 69_300.0, 747.5),
            FuelKind::Diesel => (43.0, 74_100.0, 832.5),
            FuelKind::JetA => (44.1, 71_500.0, 807.5),
        };
        FuelProperties {
            lhv_j_per_kg: ncv_mj_kg * 1.0e6,
            density_kg_per_m3: rho,
            co2_kg_per_kg: co2_kg_per_tj * ncv_mj_kg * 1.0e-6,
        }
    }
    pub fn name(self) -> &'static str {
        match self {
            FuelKind::Gasoline => "gasoline",
            FuelKind::Diesel => "diesel",
            FuelKind::JetA => "jet_a",
        }
    }
}

/// Errors of the engine model.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum EngineError {
    #[error("{0}")]
    Data(String),
    #[error(
        "the test points do not determine the Willans coefficients (rank {rank} of 7): give points at ≥ 3 speeds and ≥ 3 loads per speed"
    )]
    RankDeficient { rank: usize },
    #[error("speed {rpm:.0} rpm is outside the engine's range {min_rpm:.0}…{max_rpm:.0} rpm")]
    SpeedOutOfRange {
        rpm: f64,
        min_rpm: f64,
        max_rpm: f64,
    },
    #[error(
        "torque {torque_nm:.2} N·m exceeds the full-load torque {max_nm:.2} N·m at {rpm:.0} rpm"
    )]
    TorqueAboveFullLoad {
        torque_nm: f64,
        max_nm: f64,
        rpm: f64,
    },
}

/// Displacement, stroke and cycle of an engine.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EngineGeometry {
    /// Total swept volume, m³.
    pub displacement_m3: f64,
    /// Piston stroke, m.
    pub stroke_m: f64,
    /// Crank revolutions per working cycle: 2 (four-stroke) or 1 (two-stroke).
    pub revs_per_cycle: f64,
}

impl EngineGeometry {
    pub fn mean_piston_speed_mps(&self, omega_rad_s: f64) -> f64 {
        self.stroke_m * omega_rad_s / PI
    }
    pub fn omega_from_cm(&self, cm_mps: f64) -> f64 {
        PI * cm_mps / self.stroke_m
    }
    pub fn pme_pa(&self, torque_nm: f64) -> f64 {
        2.0 * PI * self.revs_per_cycle * torque_nm / self.displacement_m3
    }
    pub fn torque_from_pme_nm(&self, pme_pa: f64) -> f64 {
        pme_pa * self.displacement_m3 / (2.0 * PI * self.revs_per_cycle)
    }
    pub fn pma_pa(&self, omega_rad_s: f64, fuel_kg_s: f64, lhv_j_per_kg: f64) -> f64 {
        lhv_j_per_kg * fuel_kg_s * 2.0 * PI * self.revs_per_cycle
            / (omega_rad_s * self.displacement_m3)
    }
    pub fn fuel_from_pma_kg_s(&self, omega_rad_s: f64, pma_pa: f64, lhv_j_per_kg: f64) -> f64 {
        pma_pa * omega_rad_s * self.displacement_m3
            / (lhv_j_per_kg * 2.0 * PI * self.revs_per_cycle)
    }
}

/// Coefficients of the extended Willans line (pressures in Pa, `cm` in m/s).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct WillansCoefficients {
    pub e00: f64,
    pub e01: f64,
    pub e02: f64,
    pub e10: f64,
    pub e11: f64,
    pub pmloss0: f64,
    pub pmloss2: f64,
}

impl WillansCoefficients {
    pub fn e0(&self, cm: f64) -> f64 {
        self.e00 + self.e01 * cm + self.e02 * cm * cm
    }
    pub fn e1(&self, cm: f64) -> f64 {
        self.e10 + self.e11 * cm
    }
    pub fn pme_loss_pa(&self, cm: f64) -> f64 {
        self.pmloss0 + self.pmloss2 * cm * cm
    }
    /// Brake mean effective pressure from the available one.
    pub fn pme_pa(&self, cm: f64, pma_pa: f64) -> f64 {
        self.e0(cm) * pma_pa - self.e1(cm) * pma_pa * pma_pa - self.pme_loss_pa(cm)
    }
    /// The available mean effective pressure that gives `pme_pa` (on the rising branch);
    /// `Some(0)` when the engine is motored (fuel cut), `None` where the line cannot reach it.
    pub fn pma_for_pme_pa(&self, cm: f64, pme_pa: f64) -> Option<f64> {
        let c = pme_pa + self.pme_loss_pa(cm);
        if c <= 0.0 {
            return Some(0.0);
        }
        let (e0, e1) = (self.e0(cm), self.e1(cm));
        let disc = e0 * e0 - 4.0 * e1 * c;
        if disc < 0.0 || e0 <= 0.0 {
            return None;
        }
        // stable form of the smaller root of e1·x² − e0·x + c = 0
        Some(2.0 * c / (e0 + disc.sqrt()))
    }
    /// The field names, in the order of `as_array`.
    pub const FIELDS: [&'static str; 7] = ["e00", "e01", "e02", "e10", "e11", "pmloss0", "pmloss2"];
    pub(crate) fn as_array(&self) -> [f64; 7] {
        [
            self.e00,
            self.e01,
            self.e02,
            self.e10,
            self.e11,
            self.pmloss0,
            self.pmloss2,
        ]
    }
    /// Largest relative difference to another set (per coefficient, relative to the larger
    /// magnitude of the pair, with `floor` as the smallest scale).
    pub fn max_rel_diff(&self, other: &Self, floor: &Self) -> f64 {
        let (a, b, f) = (self.as_array(), other.as_array(), floor.as_array());
        (0..7)
            .map(|i| (a[i] - b[i]).abs() / a[i].abs().max(b[i].abs()).max(f[i].abs()))
            .fold(0.0, f64::max)
    }
}

/// One engine test point (steady state).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EngineTestPoint {
    pub speed_rad_s: f64,
    pub torque_nm: f64,
    pub fuel_kg_s: f64,
}

/// Result of a Willans fit.
#[derive(Debug, Clone, PartialEq)]
pub struct WillansFit {
    pub coeffs: WillansCoefficients,
    /// Coefficient of determination of the fitted pme over the test points.
    pub r_squared: f64,
    /// Root-mean-square residual of pme, Pa.
    pub rmse_pa: f64,
    pub n_points: usize,
}

/// Fit the Willans coefficients to test points by multiple linear regression (SVD least
/// squares). Errors: fewer than 7 usable points, non-finite data, or points that do not span
/// speed and load (rank-deficient regression).
pub fn fit_willans(
    points: &[EngineTestPoint],
    geometry: &EngineGeometry,
    lhv_j_per_kg: f64,
) -> Result<WillansFit, EngineError> {
    if points.len() < 7 {
        return Err(EngineError::Data(format!(
            "a Willans fit needs at least 7 test points (7 coefficients), got {}",
            points.len()
        )));
    }
    let n = points.len();
    let mut a = DMatrix::<f64>::zeros(n, 7);
    let mut y = DVector::<f64>::zeros(n);
    // Scale columns to similar magnitude for a well-conditioned SVD: pressures in MPa-ish.
    const P_SCALE: f64 = 1.0e6;
    for (i, p) in points.iter().enumerate() {
        if !(p.speed_rad_s.is_finite()
            && p.torque_nm.is_finite()
            && p.fuel_kg_s.is_finite()
            && p.speed_rad_s > 0.0
            && p.fuel_kg_s >= 0.0)
        {
            return Err(EngineError::Data(format!(
                "test point {i} is not usable (speed {} rad/s, torque {} N·m, fuel {} kg/s)",
                p.speed_rad_s, p.torque_nm, p.fuel_kg_s
            )));
        }
        let cm = geometry.mean_piston_speed_mps(p.speed_rad_s);
        let pma = geometry.pma_pa(p.speed_rad_s, p.fuel_kg_s, lhv_j_per_kg) / P_SCALE;
        let pme = geometry.pme_pa(p.torque_nm) / P_SCALE;
        let row = [
            pma,
            cm * pma,
            cm * cm * pma,
            -pma * pma,
            -cm * pma * pma,
            -1.0,
            -cm * cm,
        ];
        for (j, v) in row.iter().enumerate() {
            a[(i, j)] = *v;
        }
        y[i] = pme;
    }
    // column normalisation
    let mut col_scale = [1.0; 7];
    for (j, s) in col_scale.iter_mut().enumerate() {
        let norm = a.column(j).norm();
        if norm > 0.0 {
            *s = norm;
            let mut c = a.column_mut(j);
            c /= norm;
        }
    }
    let svd =
        crate::linalg::svd_checked(a.clone()).map_err(|e| EngineError::Data(e.to_string()))?;
    let smax = svd.singular_values.max();
    let rank = svd.rank(smax * 1e-10);
    if rank < 7 {
        return Err(EngineError::RankDeficient { rank });
    }
    let x = svd
        .solve(&y, smax * 1e-12)
        .map_err(|e| EngineError::Data(format!("least-squares solve failed: {e}")))?;
    let resid = &a * &x - &y;
    let mean = y.mean();
    let ss_tot: f64 = y.iter().map(|v| (v - mean).powi(2)).sum();
    let ss_res: f64 = resid.iter().map(|v| v * v).sum();
    // undo scalings: x_j was for column/scale_j in units of MPa
    let c: Vec<f64> = x.iter().zip(col_scale).map(|(xj, sj)| xj / sj).collect();
    // Units: pme[MPa] = e0·pma[MPa] − e1·pma[MPa]² − loss[MPa]  →  e1 in 1/MPa, loss in MPa.
    let coeffs = WillansCoefficients {
        e00: c[0],
        e01: c[1],
        e02: c[2],
        e10: c[3] / P_SCALE,
        e11: c[4] / P_SCALE,
        pmloss0: c[5] * P_SCALE,
        pmloss2: c[6] * P_SCALE,
    };
    Ok(WillansFit {
        coeffs,
        r_squared: if ss_tot > 0.0 {
            1.0 - ss_res / ss_tot
        } else {
            1.0
        },
        rmse_pa: (ss_res / n as f64).sqrt() * P_SCALE,
        n_points: n,
    })
}

/// A Willans engine: coefficients, geometry, fuel and the full-load curve in normalised form.
#[derive(Debug, Clone, PartialEq)]
pub struct WillansEngine {
    pub name: String,
    pub fuel: FuelKind,
    pub geometry: EngineGeometry,
    pub coeffs: WillansCoefficients,
    /// Full-load curve: mean piston speed (m/s, ascending) and maximum pme (Pa).
    pub full_load_cm_mps: Vec<f64>,
    pub full_load_pme_pa: Vec<f64>,
}

/// A grid of BSFC over speed and torque (None above full load).
#[derive(Debug, Clone, PartialEq)]
pub struct BsfcMap {
    pub speeds_rad_s: Vec<f64>,
    pub torques_nm: Vec<f64>,
    /// `bsfc_g_per_kwh[i_speed][i_torque]`.
    pub bsfc_g_per_kwh: Vec<Vec<Option<f64>>>,
}

impl WillansEngine {
    pub fn new(
        name: impl Into<String>,
        fuel: FuelKind,
        geometry: EngineGeometry,
        coeffs: WillansCoefficients,
        full_load: &[(f64, f64)],
    ) -> Result<Self, EngineError> {
        if full_load.len() < 2 {
            return Err(EngineError::Data(
                "the full-load curve needs at least two (speed, torque) points".into(),
            ));
        }
        if !(geometry.displacement_m3 > 0.0 && geometry.stroke_m > 0.0) {
            return Err(EngineError::Data(
                "displacement and stroke must be positive".into(),
            ));
        }
        let mut pts: Vec<(f64, f64)> = full_load
            .iter()
            .map(|(w, t)| (geometry.mean_piston_speed_mps(*w), geometry.pme_pa(*t)))
            .collect();
        pts.sort_by(|a, b| a.0.total_cmp(&b.0));
        if pts.windows(2).any(|w| w[1].0 <= w[0].0)
            || pts.iter().any(|p| p.1.is_nan() || p.1 <= 0.0)
        {
            return Err(EngineError::Data(
                "the full-load curve needs distinct speeds and positive torques".into(),
            ));
        }
        Ok(Self {
            name: name.into(),
            fuel,
            geometry,
            coeffs,
            full_load_cm_mps: pts.iter().map(|p| p.0).collect(),
            full_load_pme_pa: pts.iter().map(|p| p.1).collect(),
        })
    }

    pub fn lhv_j_per_kg(&self) -> f64 {
        self.fuel.properties().lhv_j_per_kg
    }

    /// Operating speed range, rad/s.
    pub fn speed_range_rad_s(&self) -> (f64, f64) {
        (
            self.geometry.omega_from_cm(self.full_load_cm_mps[0]),
            self.geometry
                .omega_from_cm(*self.full_load_cm_mps.last().unwrap_or(&0.0)),
        )
    }

    /// Full-load torque at a speed (0 outside the speed range), N·m.
    pub fn max_torque_nm(&self, omega_rad_s: f64) -> f64 {
        let cm = self.geometry.mean_piston_speed_mps(omega_rad_s);
        match interp(&self.full_load_cm_mps, &self.full_load_pme_pa, cm) {
            Some(pme) => self.geometry.torque_from_pme_nm(pme),
            None => 0.0,
        }
    }

    /// Maximum power over the speed range and the speed where it occurs, (W, rad/s).
    pub fn max_power(&self) -> (f64, f64) {
        let (w0, w1) = self.speed_range_rad_s();
        let mut best = (0.0, w0);
        for i in 0..=400 {
            let w = w0 + (w1 - w0) * i as f64 / 400.0;
            let p = self.max_torque_nm(w) * w;
            if p > best.0 {
                best = (p, w);
            }
        }
        best
    }

    pub fn max_power_w(&self) -> f64 {
        self.max_power().0
    }

    /// Fuel mass flow at an operating point, kg/s.
    pub fn fuel_rate_kg_s(&self, omega_rad_s: f64, torque_nm: f64) -> Result<f64, EngineError> {
        let (w0, w1) = self.speed_range_rad_s();
        let rpm = crate::units::rad_s_to_rpm(omega_rad_s);
        if !(omega_rad_s >= w0 * (1.0 - 1e-9) && omega_rad_s <= w1 * (1.0 + 1e-9)) {
            return Err(EngineError::SpeedOutOfRange {
                rpm,
                min_rpm: crate::units::rad_s_to_rpm(w0),
                max_rpm: crate::units::rad_s_to_rpm(w1),
            });
        }
        let tmax = self.max_torque_nm(omega_rad_s.clamp(w0, w1));
        if torque_nm > tmax * (1.0 + 1e-9) {
            return Err(EngineError::TorqueAboveFullLoad {
                torque_nm,
                max_nm: tmax,
                rpm,
            });
        }
        let cm = self.geometry.mean_piston_speed_mps(omega_rad_s);
        let pme = self.geometry.pme_pa(torque_nm);
        let pma = self.coeffs.pma_for_pme_pa(cm, pme).ok_or_else(|| {
            EngineError::Data(format!(
                "the Willans line cannot reach {:.2} bar at {rpm:.0} rpm",
                pme * 1e-5
            ))
        })?;
        Ok(self
            .geometry
            .fuel_from_pma_kg_s(omega_rad_s, pma, self.lhv_j_per_kg()))
    }

    /// Brake-specific fuel consumption at an operating point, g/kWh (None at zero power or
    /// outside the map).
    pub fn bsfc_g_per_kwh(&self, omega_rad_s: f64, torque_nm: f64) -> Option<f64> {
        let p = omega_rad_s * torque_nm;
        if p <= 0.0 {
            return None;
        }
        let f = self.fuel_rate_kg_s(omega_rad_s, torque_nm).ok()?;
        Some(f / p * 3.6e9)
    }

    /// Brake thermal efficiency at an operating point.
    pub fn efficiency(&self, omega_rad_s: f64, torque_nm: f64) -> Option<f64> {
        let f = self.fuel_rate_kg_s(omega_rad_s, torque_nm).ok()?;
        (f > 0.0).then(|| omega_rad_s * torque_nm / (f * self.lhv_j_per_kg()))
    }

    /// The same engine (same normalised map) with another displacement and stroke.
    pub fn scaled(&self, displacement_m3: f64, stroke_m: f64) -> Result<Self, EngineError> {
        if !(displacement_m3 > 0.0 && stroke_m > 0.0) {
            return Err(EngineError::Data(
                "displacement and stroke must be positive".into(),
            ));
        }
        let mut e = self.clone();
        e.geometry.displacement_m3 = displacement_m3;
        e.geometry.stroke_m = stroke_m;
        Ok(e)
    }

    /// Scaled to a maximum power with the stroke-to-bore ratio (and cylinder count) kept:
    /// `V_d ∝ S³` and, at equal mean piston speeds, `P ∝ V_d/S ∝ S²`.
    pub fn scaled_to_power(&self, max_power_w: f64) -> Result<Self, EngineError> {
        if !(max_power_w > 0.0 && max_power_w.is_finite()) {
            return Err(EngineError::Data(format!(
                "engine power must be positive, got {max_power_w} W"
            )));
        }
        let k = (max_power_w / self.max_power_w()).sqrt();
        self.scaled(
            self.geometry.displacement_m3 * k.powi(3),
            self.geometry.stroke_m * k,
        )
    }

    /// BSFC over a regular grid of speed and torque.
    pub fn bsfc_map(&self, n_speed: usize, n_torque: usize) -> BsfcMap {
        let (w0, w1) = self.speed_range_rad_s();
        let n_speed = n_speed.max(2);
        let n_torque = n_torque.max(2);
        let tmax = (0..=200)
            .map(|i| self.max_torque_nm(w0 + (w1 - w0) * i as f64 / 200.0))
            .fold(0.0, f64::max);
        let speeds: Vec<f64> = (0..n_speed)
            .map(|i| w0 + (w1 - w0) * i as f64 / (n_speed - 1) as f64)
            .collect();
        let torques: Vec<f64> = (1..=n_torque)
            .map(|i| tmax * i as f64 / n_torque as f64)
            .collect();
        let bsfc = speeds
            .iter()
            .map(|w| {
                torques
                    .iter()
                    .map(|t| self.bsfc_g_per_kwh(*w, *t))
                    .collect()
            })
            .collect();
        BsfcMap {
            speeds_rad_s: speeds,
            torques_nm: torques,
            bsfc_g_per_kwh: bsfc,
        }
    }

    /// The ideal operating line: for each power, the speed of minimum fuel flow, with cubic fits.
    pub fn ideal_operating_line(&self, n_points: usize) -> Result<IdealOperatingLine, EngineError> {
        IdealOperatingLine::compute(self, n_points)
    }

    /// The single operating point of minimum BSFC over the whole map: (power W, speed rad/s,
    /// torque N·m, bsfc g/kWh).
    pub fn best_point(&self) -> (f64, f64, f64, f64) {
        let (w0, w1) = self.speed_range_rad_s();
        let mut best = (0.0, w0, 0.0, f64::INFINITY);
        for i in 0..=60 {
            let w = w0 + (w1 - w0) * i as f64 / 60.0;
            let tmax = self.max_torque_nm(w);
            for j in 1..=60 {
                let t = tmax * j as f64 / 60.0;
                if let Some(b) = self.bsfc_g_per_kwh(w, t)
                    && b < best.3
                {
                    best = (w * t, w, t, b);
                }
            }
        }
        best
    }
}

/// Linear interpolation on ascending `xs`; None outside the range.
pub(crate) fn interp(xs: &[f64], ys: &[f64], x: f64) -> Option<f64> {
    let n = xs.len();
    if n == 0 || x < xs[0] * (1.0 - 1e-12) || x > xs[n - 1] * (1.0 + 1e-12) {
        return None;
    }
    if n == 1 {
        return Some(ys[0]);
    }
    let i = xs.partition_point(|v| *v <= x).clamp(1, n - 1);
    let (x0, x1, y0, y1) = (xs[i - 1], xs[i], ys[i - 1], ys[i]);
    let s = ((x - x0) / (x1 - x0)).clamp(0.0, 1.0);
    Some(y0 + s * (y1 - y0))
}

/// Least-squares polynomial fit of degree `deg`; returns (coefficients low→high, R²).
pub fn polyfit(xs: &[f64], ys: &[f64], deg: usize) -> Option<(Vec<f64>, f64)> {
    let n = xs.len();
    if n <= deg || n != ys.len() {
        return None;
    }
    let a = DMatrix::from_fn(n, deg + 1, |i, j| xs[i].powi(j as i32));
    let y = DVector::from_column_slice(ys);
    let svd = crate::linalg::svd_checked(a.clone()).ok()?;
    let x = svd.solve(&y, 1e-14).ok()?;
    let resid = &a * &x - &y;
    let mean = y.mean();
    let ss_tot: f64 = y.iter().map(|v| (v - mean).powi(2)).sum();
    let ss_res: f64 = resid.iter().map(|v| v * v).sum();
    Some((
        x.iter().copied().collect(),
        if ss_tot > 0.0 {
            1.0 - ss_res / ss_tot
        } else {
            1.0
        },
    ))
}

pub fn polyval(c: &[f64], x: f64) -> f64 {
    c.iter().rev().fold(0.0, |acc, ci| acc * x + ci)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn geometry() -> EngineGeometry {
        EngineGeometry {
            displacement_m3: 1.0e-3,
            stroke_m: 0.08,
            revs_per_cycle: 2.0,
        }
    }

    #[test]
    fn fuel_properties_match_ipcc_products() {
        // IPCC 2006 Vol. 2 Table 1.4: diesel 74 100 kg/TJ × 43.0 TJ/Gg = 3.186 kg CO2 per kg.
        let d = FuelKind::Diesel.properties();
        assert!((d.co2_kg_per_kg - 3.1863).abs() < 1e-3);
        assert!((FuelKind::JetA.properties().co2_kg_per_kg - 3.153).abs() < 2e-3);
    }

    #[test]
    fn pma_inverse_round_trips() {
        let c = WillansCoefficients {
            e00: 0.42,
            e01: -0.002,
            e02: -1e-5,
            e10: 1.0e-8,
            e11: 1.0e-10,
            pmloss0: 1.2e5,
            pmloss2: 400.0,
        };
        for cm in [4.0, 8.0, 14.0] {
            for pma in [3.0e5, 1.0e6, 2.0e6] {
                let pme = c.pme_pa(cm, pma);
                let back = c.pma_for_pme_pa(cm, pme).unwrap();
                assert!((back - pma).abs() < 1e-6 * pma, "{back} vs {pma}");
            }
        }
        let g = geometry();
        let f = g.fuel_from_pma_kg_s(300.0, 1.0e6, 43e6);
        assert!((g.pma_pa(300.0, f, 43e6) - 1.0e6).abs() < 1e-3);
    }

    #[test]
    fn interp_and_polyfit() {
        assert_eq!(interp(&[0.0, 1.0], &[0.0, 2.0], 0.5), Some(1.0));
        assert_eq!(interp(&[0.0, 1.0], &[0.0, 2.0], 1.5), None);
        let xs: Vec<f64> = (0..10).map(|i| i as f64 / 9.0).collect();
        let ys: Vec<f64> = xs.iter().map(|x| 1.0 - 2.0 * x + 0.5 * x * x * x).collect();
        let (c, r2) = polyfit(&xs, &ys, 3).unwrap();
        assert!((c[0] - 1.0).abs() < 1e-9 && (c[3] - 0.5).abs() < 1e-8 && r2 > 0.999_999);
        assert!((polyval(&c, 0.3) - (1.0 - 0.6 + 0.5 * 0.027)).abs() < 1e-9);
    }
}
