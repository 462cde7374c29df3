//! Equivalent-circuit (Thevenin) battery: `V = OCV(SOC) − I·R0 − Σ v_k`, with one or two RC
//! pairs `dv_k/dt = (I·R_k − v_k)/τ_k`, per cell and scaled to a pack of `Ns` series × `Np`
//! parallel cells (`V_pack = Ns·V_cell`, `I_cell = I/Np`, `R_pack = Ns/Np·R_cell`,
//! `Q_pack = Np·Q_cell`).
//!
//! - OCV(SOC), R0(SOC), R_k(SOC): piecewise-linear tables on one SOC grid; τ_k constant.
//! - Temperature: every resistance follows an Arrhenius law
//!   `R(T) = R(T_ref)·exp(Ea/R_gas·(1/T − 1/T_ref))` (T in K), the activation energy per cell
//!   file.
//! - State of health: capacity `Q = SOH·Q_new`; SOC is relative to that capacity (SPEC §2).
//!   Resistance rises linearly as capacity fades, `R = R_new·(1 + k_R·(1 − SOH))`, the relation
//!   of NASA's `BatteryElectroChemEOL` model (progpy: `dqMax/dt = wq·|i|`, `dRo/dt = wr·|i|`
//!   with wq = −1e-2, wr = 1e-6, qMax,new = 7600 C, Ro,new = 0.117215 Ω, so
//!   `k_R = (wr/|wq|)·qMax,new/Ro,new = 6.48`). `k_R` is a pack parameter.
//! - Heat: `I²·R0 + Σ v_k²/R_k` (the irreversible losses; no entropic term).
//! - Exact step of the RC branches over `dt` at constant current (exponential), so the
//!   constant-current response is `v_k = I·R_k·(1 − e^(−t/τ_k))` whatever the step.
//!
//! `available_energy_j(P)` integrates the terminal voltage over the remaining charge at a
//! constant power `P`, quasi-statically (RC branches at their steady state: the resistance is
//! `R0 + Σ R_k`, the present temperature held): at each SOC the current solves
//! `P = (OCV − I·R)·I`, `V = (OCV + √(OCV² − 4PR))/2`, and `E = Q·∫ V dSOC` down to the SOC where
//! `V` reaches the cut-off voltage (or the power can no longer be delivered). Three-point
//! Gauss–Legendre on each table segment (exact for a linear OCV at zero resistance) and a
//! bisection in the segment holding the cut-off: ~100 square roots, no allocation.

use crate::powertrain::battery::BatteryModel;
use crate::powertrain::electric_chain::PowertrainError;
use serde::{Deserialize, Serialize};

/// Universal gas constant, J/(mol·K).
pub const R_GAS_J_PER_MOL_K: f64 = 8.314_462_618;

/// One cell's parameters (a file in `assets/components/cells/`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CellParams {
    pub name: String,
    pub chemistry: String,
    /// Rated capacity of a new cell, A·h.
    pub capacity_ah: f64,
    pub mass_kg: f64,
    pub specific_heat_j_per_kg_k: f64,
    /// Charge end voltage and the data sheet's discharge cut-off, V.
    pub max_voltage_v: f64,
    pub min_voltage_v: f64,
    /// SOC grid (ascending, within 0–1) and the columns on it.
    pub soc: Vec<f64>,
    pub ocv_v: Vec<f64>,
    pub r0_ohm: Vec<f64>,
    pub r1_ohm: Vec<f64>,
    pub tau1_s: f64,
    /// Optional second RC pair.
    #[serde(default)]
    pub r2_ohm: Option<Vec<f64>>,
    #[serde(default)]
    pub tau2_s: Option<f64>,
    /// Temperature at which the resistance columns hold, °C.
    pub reference_temp_c: f64,
    /// Arrhenius activation energy of the resistances, J/mol.
    pub activation_energy_j_per_mol: f64,
    /// Data-sheet discharge temperature range, °C.
    pub min_discharge_temp_c: f64,
    pub max_discharge_temp_c: f64,
}

/// Pack topology and pack-level settings.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PackParams {
    pub cells_series: u32,
    pub cells_parallel: u32,
    /// End-of-discharge voltage at the pack terminals (under load), V.
    pub cutoff_voltage_v: f64,
    /// `k_R` in `R = R_new·(1 + k_R·(1 − SOH))`.
    pub resistance_growth_per_soh_loss: f64,
}

/// An equivalent-circuit pack.
#[derive(Debug, Clone)]
pub struct EcmBattery {
    soc_grid: Vec<f64>,
    /// Pack-level columns (already × Ns or × Ns/Np, × SOH factor): OCV, R0, R1, R2.
    ocv_v: Vec<f64>,
    r0_ohm: Vec<f64>,
    r_rc_ohm: [Vec<f64>; 2],
    tau_s: [f64; 2],
    n_rc: usize,
    capacity_ah: f64,
    cutoff_v: f64,
    ea_over_r_k: f64,
    ref_temp_k: f64,
    // state
    soc: f64,
    v_rc: [f64; 2],
    temp_c: f64,
    /// Arrhenius factor at `temp_c`.
    temp_factor: f64,
    soh: f64,
}

fn check_table(field: &str, v: &[f64], n: usize, positive: bool) -> Result<(), PowertrainError> {
    if v.len() != n {
        return Err(PowertrainError::invalid(
            field,
            &format!("has {} values but the SOC grid has {n}", v.len()),
        ));
    }
    if v.iter().any(|x| !x.is_finite() || (positive && *x < 0.0)) {
        return Err(PowertrainError::invalid(
            field,
            if positive {
                "values must be finite and non-negative"
            } else {
                "values must be finite"
            },
        ));
    }
    Ok(())
}

impl CellParams {
    /// Check the cell file's consistency.
    pub fn validate(&self) -> Result<(), PowertrainError> {
        let n = self.soc.len();
        if n < 2 {
            return Err(PowertrainError::invalid(
                "cell.soc",
                "needs at least two points",
            ));
        }
        if self.soc.iter().any(|s| !(0.0..=1.0).contains(s))
            || self.soc.windows(2).any(|w| w[1] <= w[0])
        {
            return Err(PowertrainError::invalid(
                "cell.soc",
                "must be strictly ascending within 0–1",
            ));
        }
        check_table("cell.ocv_v", &self.ocv_v, n, true)?;
        if self.ocv_v.windows(2).any(|w| w[1] < w[0]) {
            return Err(PowertrainError::invalid(
                "cell.ocv_v",
                "must not decrease with SOC",
            ));
        }
        check_table("cell.r0_ohm", &self.r0_ohm, n, true)?;
        check_table("cell.r1_ohm", &self.r1_ohm, n, true)?;
        match (&self.r2_ohm, self.tau2_s) {
            (Some(r2), Some(t2)) => {
                check_table("cell.r2_ohm", r2, n, true)?;
                if !(t2.is_finite() && t2 > 0.0) {
                    return Err(PowertrainError::invalid("cell.tau2_s", "must be positive"));
                }
            }
            (None, None) => {}
            _ => {
                return Err(PowertrainError::invalid(
                    "cell.r2_ohm",
                    "r2_ohm and tau2_s go together",
                ));
            }
        }
        let pos = [
            ("cell.capacity_ah", self.capacity_ah),
            ("cell.mass_kg", self.mass_kg),
            (
                "cell.specific_heat_j_per_kg_k",
                self.specific_heat_j_per_kg_k,
            ),
            ("cell.tau1_s", self.tau1_s),
            ("cell.max_voltage_v", self.max_voltage_v),
            ("cell.min_voltage_v", self.min_voltage_v),
        ];
        for (field, v) in pos {
            if !(v.is_finite() && v > 0.0) {
                return Err(PowertrainError::invalid(field, "must be a positive number"));
            }
        }
        if !(self.activation_energy_j_per_mol.is_finite()
            && self.activation_energy_j_per_mol >= 0.0)
        {
            return Err(PowertrainError::invalid(
                "cell.activation_energy_j_per_mol",
                "must be a non-negative number",
            ));
        }
        for (f, v) in [
            ("cell.reference_temp_c", self.reference_temp_c),
            ("cell.min_discharge_temp_c", self.min_discharge_temp_c),
            ("cell.max_discharge_temp_c", self.max_discharge_temp_c),
        ] {
            if !v.is_finite() || v <= -273.15 {
                return Err(PowertrainError::invalid(
                    f,
                    "must be a temperature above 0 K",
                ));
            }
        }
        Ok(())
    }

    /// ∫ OCV dQ over the whole table at zero current, one cell, W·h.
    pub fn nominal_energy_wh(&self) -> f64 {
        let e: f64 = self
            .soc
            .windows(2)
            .zip(self.ocv_v.windows(2))
            .map(|(s, v)| 0.5 * (v[0] + v[1]) * (s[1] - s[0]))
            .sum();
        e * self.capacity_ah
    }
}

/// Gauss–Legendre 3-point nodes on [−1, 1] and weights.
const GL3: [(f64, f64); 3] = [
    (-0.774_596_669_241_483_4, 5.0 / 9.0),
    (0.0, 8.0 / 9.0),
    (0.774_596_669_241_483_4, 5.0 / 9.0),
];

impl EcmBattery {
    /// Build a pack at a state of health (0–1], an initial SOC (0–1) and temperature.
    pub fn new(
        cell: &CellParams,
        pack: &PackParams,
        soh: f64,
        initial_soc: f64,
        temp_c: f64,
    ) -> Result<Self, PowertrainError> {
        cell.validate()?;
        if pack.cells_series == 0 || pack.cells_parallel == 0 {
            return Err(PowertrainError::invalid(
                "battery.cells_series/cells_parallel",
                "must be at least 1",
            ));
        }
        if !(pack.cutoff_voltage_v.is_finite() && pack.cutoff_voltage_v > 0.0) {
            return Err(PowertrainError::invalid(
                "battery.cutoff_voltage_v",
                "must be a positive number",
            ));
        }
        if !(pack.resistance_growth_per_soh_loss.is_finite()
            && pack.resistance_growth_per_soh_loss >= 0.0)
        {
            return Err(PowertrainError::invalid(
                "battery.resistance_growth_per_soh_loss",
                "must be a non-negative number",
            ));
        }
        if !(soh.is_finite() && soh > 0.0 && soh <= 1.0) {
            return Err(PowertrainError::invalid("battery.soh", "must be in (0, 1]"));
        }
        if !(initial_soc.is_finite() && (0.0..=1.0).contains(&initial_soc)) {
            return Err(PowertrainError::invalid(
                "battery.initial_soc",
                "must be in [0, 1]",
            ));
        }
        if !temp_c.is_finite() {
            return Err(PowertrainError::invalid(
                "battery.initial_temp_c",
                "must be finite",
            ));
        }
        let ns = pack.cells_series as f64;
        let np = pack.cells_parallel as f64;
        let r_scale = ns / np * (1.0 + pack.resistance_growth_per_soh_loss * (1.0 - soh));
        let scale = |v: &[f64], k: f64| v.iter().map(|x| x * k).collect::<Vec<_>>();
        let (r2, t2, n_rc) = match (&cell.r2_ohm, cell.tau2_s) {
            (Some(r), Some(t)) => (scale(r, r_scale), t, 2),
            _ => (vec![0.0; cell.soc.len()], 1.0, 1),
        };
        let mut b = Self {
            soc_grid: cell.soc.clone(),
            ocv_v: scale(&cell.ocv_v, ns),
            r0_ohm: scale(&cell.r0_ohm, r_scale),
            r_rc_ohm: [scale(&cell.r1_ohm, r_scale), r2],
            tau_s: [cell.tau1_s, t2],
            n_rc,
            capacity_ah: np * cell.capacity_ah * soh,
            cutoff_v: pack.cutoff_voltage_v,
            ea_over_r_k: cell.activation_energy_j_per_mol / R_GAS_J_PER_MOL_K,
            ref_temp_k: cell.reference_temp_c + 273.15,
            soc: initial_soc,
            v_rc: [0.0; 2],
            temp_c,
            temp_factor: 1.0,
            soh,
        };
        b.set_temp_c(temp_c);
        Ok(b)
    }

    pub fn soh(&self) -> f64 {
        self.soh
    }
    /// Pack capacity at the present state of health, A·h.
    pub fn capacity_ah(&self) -> f64 {
        self.capacity_ah
    }
    /// Voltages across the RC branches, V (pack).
    pub fn rc_voltages_v(&self) -> [f64; 2] {
        self.v_rc
    }
    pub fn rc_pairs(&self) -> usize {
        self.n_rc
    }
    /// Segment index and fraction for a SOC (clamped to the table).
    #[inline]
    fn locate(&self, soc: f64) -> (usize, f64) {
        let g = &self.soc_grid;
        let n = g.len();
        if soc <= g[0] {
            return (0, 0.0);
        }
        if soc >= g[n - 1] {
            return (n - 2, 1.0);
        }
        let i = g.partition_point(|x| *x <= soc).clamp(1, n - 1) - 1;
        (i, (soc - g[i]) / (g[i + 1] - g[i]))
    }
    #[inline]
    fn lerp(col: &[f64], i: usize, t: f64) -> f64 {
        col[i] + t * (col[i + 1] - col[i])
    }
    /// Pack OCV at any SOC (clamped), V.
    pub fn ocv_at(&self, soc: f64) -> f64 {
        let (i, t) = self.locate(soc);
        Self::lerp(&self.ocv_v, i, t)
    }
    /// Pack series resistance R0 at the present SOC and temperature, Ω.
    pub fn r0_ohm(&self) -> f64 {
        let (i, t) = self.locate(self.soc);
        Self::lerp(&self.r0_ohm, i, t) * self.temp_factor
    }
    /// Resistance of RC pair `k` at the present SOC and temperature, Ω.
    pub fn r_rc_ohm(&self, k: usize) -> f64 {
        let (i, t) = self.locate(self.soc);
        Self::lerp(&self.r_rc_ohm[k], i, t) * self.temp_factor
    }
    pub fn tau_s(&self, k: usize) -> f64 {
        self.tau_s[k]
    }
    /// Arrhenius factor on the resistances at a temperature.
    pub fn arrhenius_factor(&self, temp_c: f64) -> f64 {
        let t_k = (temp_c + 273.15).clamp(200.0, 400.0);
        (self.ea_over_r_k * (1.0 / t_k - 1.0 / self.ref_temp_k)).exp()
    }

    /// Largest power the terminals can deliver now without going below the cut-off voltage
    /// (and below the maximum-power point), W; 0 when already at or below cut-off.
    pub fn max_power_w(&self) -> f64 {
        let e = self.open_circuit_voltage_v() - self.v_rc[0] - self.v_rc[1];
        let r0 = self.r0_ohm();
        if e <= self.cutoff_v {
            return 0.0;
        }
        if r0 <= 0.0 {
            return f64::INFINITY;
        }
        let v = self.cutoff_v.max(0.5 * e);
        v * (e - v) / r0
    }

    /// Terminal voltage along the quasi-static discharge at constant power, in segment `i`.
    #[inline]
    fn qs_voltage(&self, i: usize, t: f64, power_w: f64) -> Option<f64> {
        let e = Self::lerp(&self.ocv_v, i, t);
        let mut r = Self::lerp(&self.r0_ohm, i, t);
        for k in 0..self.n_rc {
            r += Self::lerp(&self.r_rc_ohm[k], i, t);
        }
        r *= self.temp_factor;
        let disc = e * e - 4.0 * power_w * r;
        (disc >= 0.0).then(|| 0.5 * (e + disc.sqrt()))
    }
}

impl BatteryModel for EcmBattery {
    fn step_current(&mut self, current_a: f64, dt_s: f64) {
        if !(current_a.is_finite() && dt_s.is_finite() && dt_s > 0.0) {
            return;
        }
        for k in 0..self.n_rc {
            let r = self.r_rc_ohm(k);
            let a = (-dt_s / self.tau_s[k]).exp();
            self.v_rc[k] = self.v_rc[k] * a + current_a * r * (1.0 - a);
        }
        self.soc -= current_a * dt_s / (3600.0 * self.capacity_ah);
    }
    fn terminal_voltage_v(&self, current_a: f64) -> f64 {
        self.open_circuit_voltage_v() - self.v_rc[0] - self.v_rc[1] - current_a * self.r0_ohm()
    }
    fn open_circuit_voltage_v(&self) -> f64 {
        self.ocv_at(self.soc)
    }
    fn soc(&self) -> f64 {
        self.soc
    }
    fn capacity_ah(&self) -> f64 {
        self.capacity_ah
    }
    fn heat_w(&self, current_a: f64) -> f64 {
        let mut q = current_a * current_a * self.r0_ohm();
        for k in 0..self.n_rc {
            let r = self.r_rc_ohm(k);
            if r > 0.0 {
                q += self.v_rc[k] * self.v_rc[k] / r;
            }
        }
        q
    }
    fn temp_c(&self) -> f64 {
        self.temp_c
    }
    fn set_temp_c(&mut self, temp_c: f64) {
        if temp_c.is_finite() {
            self.temp_c = temp_c;
            self.temp_factor = self.arrhenius_factor(temp_c);
        }
    }
    fn cutoff_voltage_v(&self) -> f64 {
        self.cutoff_v
    }

    /// Closed form: `P = (E − I·R0)·I` with `E = OCV − Σ v_k`, the root below the maximum-power
    /// point, `I = 2P/(E + √(E² − 4·R0·P))`.
    fn current_for_power(&self, power_w: f64) -> Option<f64> {
        if !power_w.is_finite() {
            return None;
        }
        let e = self.open_circuit_voltage_v() - self.v_rc[0] - self.v_rc[1];
        let r0 = self.r0_ohm();
        let disc = e * e - 4.0 * r0 * power_w;
        if disc < 0.0 || e <= 0.0 {
            return None;
        }
        let i = 2.0 * power_w / (e + disc.sqrt());
        let v = e - i * r0;
        (power_w <= 0.0 || v >= self.cutoff_v).then_some(i)
    }

    fn available_energy_j(&self, power_w: f64) -> f64 {
        let p = if power_w.is_finite() {
            power_w.max(0.0)
        } else {
            0.0
        };
        let cut = self.cutoff_v;
        let g = &self.soc_grid;
        let s_now = self.soc.min(g[g.len() - 1]);
        if s_now <= g[0] {
            return 0.0;
        }
        let (mut i, t_now) = self.locate(s_now);
        let ok = |i: usize, t: f64| self.qs_voltage(i, t, p).filter(|v| *v >= cut);
        if ok(i, t_now).is_none() {
            return 0.0;
        }
        let mut t_hi = t_now;
        let mut integral = 0.0; // ∫ V dSOC
        loop {
            let width = g[i + 1] - g[i];
            // Lower end of this segment still above cut-off?
            let t_lo = if ok(i, 0.0).is_some() {
                0.0
            } else {
                // Bisection for the cut-off fraction in (0, t_hi].
                let (mut a, mut b) = (0.0, t_hi);
                for _ in 0..40 {
                    let m = 0.5 * (a + b);
                    if ok(i, m).is_some() { b = m } else { a = m }
                }
                b
            };
            let half = 0.5 * (t_hi - t_lo);
            let mid = 0.5 * (t_hi + t_lo);
            for (x, w) in GL3 {
                let v = self.qs_voltage(i, mid + half * x, p).unwrap_or(cut);
                integral += w * half * width * v;
            }
            if t_lo > 0.0 || i == 0 {
                break;
            }
            i -= 1;
            t_hi = 1.0;
        }
        integral * self.capacity_ah * 3600.0
    }
}

#[cfg(test)]
#[path = "battery_ecm_tests.rs"]
mod tests;
