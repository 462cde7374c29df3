//! Permanent-magnet synchronous motor (EMRAX-268 / Pipistrel E-811 class): torque/power envelope
//! and losses.
//!
//! Envelope (shaft torque `Q`, shaft speed `ω`):
//! - take-off: `Q ≤ Q_max` (220 N·m) and `Q·ω ≤ P_TO` (57.6 kW, reached at 2500 rpm), i.e.
//!   constant torque up to the take-off speed and constant power above it;
//! - maximum continuous: `Q ≤ P_MC/ω_MC` (49.2 kW / 2350 rpm = 199.9 N·m) and `Q·ω ≤ P_MC`.
//!
//! Losses (all W):
//! - copper `3·R_ph(T_w)·I²`, with `R_ph(T) = R_ref·(1 + α_Cu·(T − T_ref))` (α_Cu = 0.00393 /K,
//!   annealed copper) and the phase current `I = Q_em/k_t` (RMS, id = 0 control);
//! - iron `β·ω + γ·ω²` (hysteresis ∝ f, eddy currents ∝ f²; the EMRAX-268 free-run fit of
//!   FAST-OAD-CS23-HE, which also contains the bearing and windage losses of the free-running
//!   machine);
//! - mechanical/windage `k_w·ω³` on top (0 for the shipped data: already inside the free-run fit).
//!
//! The electromagnetic torque is the shaft torque plus the iron and mechanical loss torques,
//! `Q_em = Q + (P_fe + P_mech)/ω`; the electrical input is `Q·ω + P_loss`.

use crate::powertrain::electric_chain::PowertrainError;
use serde::{Deserialize, Serialize};

/// Asset parameters (`[motor]`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MotorParams {
    /// Shaft torque limit (take-off), N·m.
    pub torque_limit_nm: f64,
    /// Take-off power, W, and the speed at which it is reached with the full torque, rpm.
    pub takeoff_power_w: f64,
    pub takeoff_speed_rpm: f64,
    /// Maximum continuous power, W, and the speed it is rated at, rpm.
    pub max_continuous_power_w: f64,
    pub max_continuous_speed_rpm: f64,
    /// Mechanical speed limit, rpm.
    pub max_speed_rpm: f64,
    /// Torque constant, N·m per A (RMS phase current).
    pub torque_constant_nm_per_a: f64,
    /// Phase resistance at `resistance_reference_temp_c`, Ω.
    pub phase_resistance_ohm: f64,
    pub resistance_reference_temp_c: f64,
    /// Temperature coefficient of the winding resistance, 1/K.
    pub copper_temp_coeff_per_k: f64,
    /// Iron-loss coefficients: `β·ω + γ·ω²` (W with ω in rad/s).
    pub iron_loss_w_per_rad_s: f64,
    pub iron_loss_w_per_rad2_s2: f64,
    /// Extra windage `k_w·ω³`, W.
    pub windage_loss_w_per_rad3_s3: f64,
}

/// Which torque/power envelope applies.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum PowerSettingKind {
    /// Maximum continuous power (49.2 kW).
    MaxContinuous,
    /// Take-off power (57.6 kW, 90 s).
    TakeOff,
}

/// Loss breakdown at one operating point.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct MotorLosses {
    pub copper_w: f64,
    pub iron_w: f64,
    pub mechanical_w: f64,
    /// RMS phase current, A.
    pub phase_current_a: f64,
    /// RMS phase voltage (back-EMF plus resistive drop, unity power factor), V.
    pub phase_voltage_v: f64,
}

impl MotorLosses {
    pub fn total_w(&self) -> f64 {
        self.copper_w + self.iron_w + self.mechanical_w
    }
}

#[derive(Debug, Clone, PartialEq)]
pub struct Motor {
    p: MotorParams,
    omega_mc: f64,
    omega_max: f64,
}

impl Motor {
    pub fn new(p: &MotorParams) -> Result<Self, PowertrainError> {
        let pos = [
            ("motor.torque_limit_nm", p.torque_limit_nm),
            ("motor.takeoff_power_w", p.takeoff_power_w),
            ("motor.takeoff_speed_rpm", p.takeoff_speed_rpm),
            ("motor.max_continuous_power_w", p.max_continuous_power_w),
            ("motor.max_continuous_speed_rpm", p.max_continuous_speed_rpm),
            ("motor.max_speed_rpm", p.max_speed_rpm),
            ("motor.torque_constant_nm_per_a", p.torque_constant_nm_per_a),
            ("motor.phase_resistance_ohm", p.phase_resistance_ohm),
        ];
        for (field, v) in pos {
            if !(v.is_finite() && v > 0.0) {
                return Err(PowertrainError::invalid(field, "must be a positive number"));
            }
        }
        let nonneg = [
            ("motor.copper_temp_coeff_per_k", p.copper_temp_coeff_per_k),
            ("motor.iron_loss_w_per_rad_s", p.iron_loss_w_per_rad_s),
            ("motor.iron_loss_w_per_rad2_s2", p.iron_loss_w_per_rad2_s2),
            (
                "motor.windage_loss_w_per_rad3_s3",
                p.windage_loss_w_per_rad3_s3,
            ),
        ];
        for (field, v) in nonneg {
            if !(v.is_finite() && v >= 0.0) {
                return Err(PowertrainError::invalid(
                    field,
                    "must be a non-negative number",
                ));
            }
        }
        if !p.resistance_reference_temp_c.is_finite() {
            return Err(PowertrainError::invalid(
                "motor.resistance_reference_temp_c",
                "must be finite",
            ));
        }
        if p.max_continuous_power_w > p.takeoff_power_w {
            return Err(PowertrainError::invalid(
                "motor.max_continuous_power_w",
                "must not exceed motor.takeoff_power_w",
            ));
        }
        let rpm = std::f64::consts::PI / 30.0;
        Ok(Self {
            p: p.clone(),
            omega_mc: p.max_continuous_speed_rpm * rpm,
            omega_max: p.max_speed_rpm * rpm,
        })
    }

    pub fn params(&self) -> &MotorParams {
        &self.p
    }
    pub fn torque_limit_nm(&self) -> f64 {
        self.p.torque_limit_nm
    }
    pub fn max_speed_rad_s(&self) -> f64 {
        self.omega_max
    }
    /// The speed the maximum continuous rating is given at, the continuous speed limit, rad/s.
    pub fn max_continuous_speed_rad_s(&self) -> f64 {
        self.omega_mc
    }
    /// Torque and power limits of a setting: (torque N·m, power W).
    pub fn envelope(&self, setting: PowerSettingKind) -> (f64, f64) {
        match setting {
            PowerSettingKind::TakeOff => (self.p.torque_limit_nm, self.p.takeoff_power_w),
            PowerSettingKind::MaxContinuous => (
                (self.p.max_continuous_power_w / self.omega_mc).min(self.p.torque_limit_nm),
                self.p.max_continuous_power_w,
            ),
        }
    }
    /// Maximum shaft torque at a shaft speed in a setting, N·m.
    pub fn max_torque_nm(&self, omega_rad_s: f64, setting: PowerSettingKind) -> f64 {
        let (q, p) = self.envelope(setting);
        if omega_rad_s > 0.0 {
            q.min(p / omega_rad_s)
        } else {
            q
        }
    }
    /// Winding resistance per phase at a winding temperature, Ω.
    pub fn phase_resistance_ohm(&self, winding_temp_c: f64) -> f64 {
        let r = self.p.phase_resistance_ohm
            * (1.0
                + self.p.copper_temp_coeff_per_k
                    * (winding_temp_c - self.p.resistance_reference_temp_c));
        r.max(0.05 * self.p.phase_resistance_ohm)
    }
    /// Losses at a shaft torque (≥ 0) and speed. At zero torque the inverter is off and the
    /// motor draws nothing (its free-run drag is then supplied by the windmilling propeller and
    /// not modelled).
    pub fn losses(&self, torque_nm: f64, omega_rad_s: f64, winding_temp_c: f64) -> MotorLosses {
        let w = omega_rad_s.max(0.0);
        if torque_nm <= 0.0 {
            return MotorLosses::default();
        }
        let iron_w = self.p.iron_loss_w_per_rad_s * w + self.p.iron_loss_w_per_rad2_s2 * w * w;
        let mechanical_w = self.p.windage_loss_w_per_rad3_s3 * w * w * w;
        let q_em = if w > 1e-6 {
            torque_nm + (iron_w + mechanical_w) / w
        } else {
            torque_nm
        };
        let i = q_em / self.p.torque_constant_nm_per_a;
        let r = self.phase_resistance_ohm(winding_temp_c);
        // Per-phase back-EMF constant (V RMS per rad/s) for a 3-phase machine: k_t/3.
        let e = self.p.torque_constant_nm_per_a / 3.0 * w;
        MotorLosses {
            copper_w: 3.0 * r * i * i,
            iron_w,
            mechanical_w,
            phase_current_a: i,
            phase_voltage_v: e + r * i,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    fn params() -> MotorParams {
        MotorParams {
            torque_limit_nm: 220.0,
            takeoff_power_w: 57_600.0,
            takeoff_speed_rpm: 2500.0,
            max_continuous_power_w: 49_200.0,
            max_continuous_speed_rpm: 2350.0,
            max_speed_rpm: 4500.0,
            torque_constant_nm_per_a: 0.95,
            phase_resistance_ohm: 0.005725,
            resistance_reference_temp_c: 20.0,
            copper_temp_coeff_per_k: 0.00393,
            iron_loss_w_per_rad_s: 6.64,
            iron_loss_w_per_rad2_s2: 0.015,
            windage_loss_w_per_rad3_s3: 0.0,
        }
    }

    /// Published ratings (Velis Electro, Wikipedia): 57.6 kW at 2500 rpm is 220 N·m; 49.2 kW at
    /// 2350 rpm is 199.9 N·m; the envelope is constant torque then constant power.
    #[test]
    fn envelope_matches_published_ratings() {
        let m = Motor::new(&params()).unwrap();
        let w_to = 2500.0 * PI / 30.0;
        let q = m.max_torque_nm(w_to, PowerSettingKind::TakeOff);
        assert!((q - 220.0).abs() < 0.05, "{q}");
        assert!((q * w_to - 57_600.0).abs() < 20.0);
        let w_mc = 2350.0 * PI / 30.0;
        let q = m.max_torque_nm(w_mc, PowerSettingKind::MaxContinuous);
        assert!((q * w_mc - 49_200.0).abs() < 1e-6);
        assert!((q - 49_200.0 / w_mc).abs() < 1e-9);
        // constant power above: 3000 rpm take-off torque = 57.6 kW/ω
        let w = 3000.0 * PI / 30.0;
        assert!((m.max_torque_nm(w, PowerSettingKind::TakeOff) * w - 57_600.0).abs() < 1e-6);
        assert!((m.max_torque_nm(100.0, PowerSettingKind::TakeOff) - 220.0).abs() < 1e-12);
    }

    /// Copper loss = 3·R(T)·I² with R rising linearly with temperature; iron loss independent
    /// of torque; the loss model reproduces FAST-OAD's α·Q² + β·ω + γ·ω² form with
    /// α = 3R/k_t² (here 0.0190 at 20 °C against FAST-OAD's 0.016 for the EMRAX 268).
    #[test]
    fn loss_components() {
        let m = Motor::new(&params()).unwrap();
        let w = 240.0;
        let a = m.losses(100.0, w, 20.0);
        let b = m.losses(200.0, w, 20.0);
        let hot = m.losses(200.0, w, 120.0);
        assert!((a.iron_w - (6.64 * w + 0.015 * w * w)).abs() < 1e-9);
        assert_eq!(a.iron_w, b.iron_w);
        let i = (200.0 + b.iron_w / w) / 0.95;
        assert!((b.copper_w - 3.0 * 0.005725 * i * i).abs() < 1e-9);
        assert!((hot.copper_w / b.copper_w - (1.0 + 0.00393 * 100.0)).abs() < 1e-12);
        assert_eq!(m.losses(0.0, w, 20.0).total_w(), 0.0);
        assert!(b.total_w().is_finite() && m.losses(50.0, 0.0, 20.0).total_w().is_finite());
    }
}
