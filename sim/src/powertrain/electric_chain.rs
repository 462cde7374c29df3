//! The fixed-wing electric chain (Velis Electro class): fixed-pitch propeller ← motor ← inverter
//! ← battery (equivalent circuit), with lumped battery / motor / inverter thermal models.
//!
//! Throttle is the fraction of the maximum shaft-torque command (220 N·m), capped by the motor's
//! take-off envelope (57.6 kW above 2500 rpm) and the mechanical speed limit, and by the power
//! the battery can deliver above its cut-off voltage. The propeller sets the shaft speed for
//! that torque at the flight condition (closed form), the motor and inverter add their losses,
//! and the battery supplies `P_dc = Q·ω + P_motor + P_inverter` at its terminal voltage (the
//! bus voltage). By construction the battery terminal energy equals the shaft energy plus the
//! motor and inverter losses in every step.
//!
//! Order inside [`ElectricChain::step`]: operating point from the state at the start of the step
//! (battery OCV/RC voltages/temperature, winding and inverter temperatures) → battery heat →
//! battery advanced at constant current → thermal nodes advanced with the step's heat and
//! conductances (cooling air = momentum-theory velocity at the propeller disk) → battery model
//! given its new temperature.

use crate::assets::{AssetError, load_toml, resolve_relative};
use crate::atmosphere::AirState;
use crate::powertrain::battery::BatteryModel;
use crate::powertrain::battery_ecm::{CellParams, EcmBattery, PackParams};
use crate::powertrain::inverter::{Inverter, InverterParams};
use crate::powertrain::motor::{Motor, MotorParams};
use crate::powertrain::propeller::{Propeller, PropellerParams};
use crate::thermal::components::{ComponentThermalParams, LumpedComponent};
use serde::{Deserialize, Serialize};
use std::path::Path;

pub use crate::powertrain::motor::PowerSettingKind;

/// The Velis Electro powertrain asset, relative to the repository root.
pub const VELIS_POWERTRAIN_ASSET: &str = "assets/aircraft/velis_electro/powertrain.toml";

#[derive(Debug, thiserror::Error)]
pub enum PowertrainError {
    #[error(transparent)]
    Asset(#[from] AssetError),
    #[error("field `{field}`: {message}")]
    Invalid { field: String, message: String },
    #[error("{file}: {source}")]
    InFile {
        file: String,
        #[source]
        source: Box<PowertrainError>,
    },
}

impl PowertrainError {
    pub fn invalid(field: &str, message: &str) -> Self {
        Self::Invalid {
            field: field.to_owned(),
            message: message.to_owned(),
        }
    }
    fn in_file(self, file: &Path) -> Self {
        match self {
            e @ (Self::Asset(_) | Self::InFile { .. }) => e,
            e => Self::InFile {
                file: file.display().to_string(),
                source: Box::new(e),
            },
        }
    }
}

/// `[battery]`: the cell (a file or inline) and the pack.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BatterySection {
    /// Cell parameter file, relative to the powertrain file.
    #[serde(default)]
    pub cell_file: Option<String>,
    /// Inline cell parameters (filled from `cell_file` by [`ElectricChainParams::load`]).
    #[serde(default)]
    pub cell: Option<CellParams>,
    pub cells_series: u32,
    pub cells_parallel: u32,
    pub cutoff_voltage_v: f64,
    pub resistance_growth_per_soh_loss: f64,
    /// Calibrated cell capacity, A·h, in place of the cell file's (applied by
    /// [`ElectricChainParams::load`]): the pack's cell may differ from the cell whose curves are used.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub cell_capacity_ah: Option<f64>,
    /// Calibrated factor on the cell file's resistance tables (R0 and the RC resistances).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub cell_resistance_scale: Option<f64>,
}

impl BatterySection {
    pub fn pack(&self) -> PackParams {
        PackParams {
            cells_series: self.cells_series,
            cells_parallel: self.cells_parallel,
            cutoff_voltage_v: self.cutoff_voltage_v,
            resistance_growth_per_soh_loss: self.resistance_growth_per_soh_loss,
        }
    }
}

/// `[thermal]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ChainThermalParams {
    /// Cool with the momentum-theory air speed at the propeller disk (true) or the airspeed.
    pub cooling_in_slipstream: bool,
    pub battery: ComponentThermalParams,
    pub motor: ComponentThermalParams,
    pub inverter: ComponentThermalParams,
}

/// Everything in a powertrain file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ElectricChainParams {
    pub propeller: PropellerParams,
    pub motor: MotorParams,
    pub inverter: InverterParams,
    pub battery: BatterySection,
    pub thermal: ChainThermalParams,
}

impl ElectricChainParams {
    /// Read a powertrain file, load its cell file and check every section (errors name the
    /// file and the field).
    pub fn load(path: &Path) -> Result<Self, PowertrainError> {
        let mut p: Self = load_toml(path)?;
        if let Some(rel) = p.battery.cell_file.clone() {
            if p.battery.cell.is_some() {
                return Err(PowertrainError::invalid(
                    "battery.cell_file",
                    "give either `cell_file` or an inline `[battery.cell]`, not both",
                )
                .in_file(path));
            }
            let cell_path = resolve_relative(path, Path::new(&rel));
            let mut cell: CellParams = load_toml(&cell_path)?;
            cell.validate().map_err(|e| e.in_file(&cell_path))?;
            if let Some(c) = p.battery.cell_capacity_ah {
                if !(c.is_finite() && c > 0.0) {
                    return Err(PowertrainError::invalid(
                        "battery.cell_capacity_ah",
                        "must be a positive number",
                    )
                    .in_file(path));
                }
                cell.capacity_ah = c;
            }
            if let Some(s) = p.battery.cell_resistance_scale {
                if !(s.is_finite() && s > 0.0) {
                    return Err(PowertrainError::invalid(
                        "battery.cell_resistance_scale",
                        "must be a positive number",
                    )
                    .in_file(path));
                }
                cell.r0_ohm
                    .iter_mut()
                    .chain(cell.r1_ohm.iter_mut())
                    .for_each(|r| *r *= s);
            }
            p.battery.cell = Some(cell);
        }
        p.validate().map_err(|e| e.in_file(path))?;
        Ok(p)
    }

    /// Check by building every component once (SOH 1, full, 15 °C).
    pub fn validate(&self) -> Result<(), PowertrainError> {
        ElectricChain::new(self, &ChainInit::from_ambient(15.0, 1.0, 1.0)).map(|_| ())
    }
}

/// Initial state of the chain (from the scene).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ChainInit {
    pub initial_soc: f64,
    pub soh: f64,
    pub battery_temp_c: f64,
    pub motor_temp_c: f64,
    pub inverter_temp_c: f64,
}

impl ChainInit {
    /// SPEC §2 defaults: battery at ambient, inverter ambient + 5 °C, motor ambient + 10 °C.
    pub fn from_ambient(ambient_c: f64, initial_soc: f64, soh: f64) -> Self {
        Self {
            initial_soc,
            soh,
            battery_temp_c: ambient_c,
            motor_temp_c: ambient_c + 10.0,
            inverter_temp_c: ambient_c + 5.0,
        }
    }
}

/// Shaft operating point.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ShaftPoint {
    pub thrust_n: f64,
    pub torque_nm: f64,
    pub omega_rad_s: f64,
    pub shaft_power_w: f64,
}

/// Whether the battery delivered the power the throttle asked for.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum SupplyStatus {
    /// Delivered as demanded.
    #[default]
    Normal,
    /// The demand exceeded the battery's power at its cut-off voltage: torque was reduced.
    PowerLimited,
    /// At or below cut-off: no power available.
    Depleted,
}

/// Everything worth recording after one step.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ChainOutput {
    /// Throttle actually applied after the battery limit (0–1).
    pub throttle_applied: f64,
    pub thrust_n: f64,
    pub torque_nm: f64,
    pub omega_rad_s: f64,
    pub rpm: f64,
    pub shaft_power_w: f64,
    pub motor_loss_w: f64,
    pub inverter_loss_w: f64,
    /// Electrical power at the battery terminals (= DC bus power), W.
    pub dc_power_w: f64,
    pub battery_current_a: f64,
    pub battery_voltage_v: f64,
    pub battery_power_w: f64,
    pub battery_heat_w: f64,
    pub battery_ocv_v: f64,
    pub soc: f64,
    pub battery_temp_c: f64,
    pub motor_temp_c: f64,
    pub inverter_temp_c: f64,
    /// Air speed used for cooling (disk velocity or TAS), m/s.
    pub cooling_speed_mps: f64,
    /// Continuous time spent above the maximum continuous power, s (take-off limit 90 s).
    pub above_max_continuous_s: f64,
    pub supply: SupplyStatus,
}

/// A component temperature limit.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ComponentLimit {
    /// `"battery"`, `"motor"` or `"inverter"`.
    pub component: &'static str,
    pub limit_c: f64,
}

/// Internal: the full operating point at a throttle.
#[derive(Debug, Clone, Copy, Default)]
struct OpPoint {
    throttle: f64,
    shaft: ShaftPoint,
    motor_loss_w: f64,
    inverter_loss_w: f64,
    dc_power_w: f64,
    current_a: f64,
    voltage_v: f64,
    supply: SupplyStatus,
}

#[derive(Debug, Clone)]
pub struct ElectricChain {
    prop: Propeller,
    motor: Motor,
    inverter: Inverter,
    battery: EcmBattery,
    battery_th: LumpedComponent,
    motor_th: LumpedComponent,
    inverter_th: LumpedComponent,
    cooling_in_slipstream: bool,
    above_mc_s: f64,
}

impl ElectricChain {
    pub fn new(params: &ElectricChainParams, init: &ChainInit) -> Result<Self, PowertrainError> {
        let prop = Propeller::new(&params.propeller)?;
        let motor = Motor::new(&params.motor)?;
        let inverter = Inverter::new(&params.inverter)?;
        let Some(cell) = params.battery.cell.as_ref() else {
            return Err(PowertrainError::invalid(
                "battery.cell",
                "no cell parameters (give `cell_file` and load with ElectricChainParams::load)",
            ));
        };
        let battery = EcmBattery::new(
            cell,
            &params.battery.pack(),
            init.soh,
            init.initial_soc,
            init.battery_temp_c,
        )?;
        let t = &params.thermal;
        let battery_th = LumpedComponent::new(
            "battery",
            "thermal.battery",
            &t.battery,
            init.battery_temp_c,
        )?;
        let motor_th = LumpedComponent::new("motor", "thermal.motor", &t.motor, init.motor_temp_c)?;
        let inverter_th = LumpedComponent::new(
            "inverter",
            "thermal.inverter",
            &t.inverter,
            init.inverter_temp_c,
        )?;
        Ok(Self {
            prop,
            motor,
            inverter,
            battery,
            battery_th,
            motor_th,
            inverter_th,
            cooling_in_slipstream: t.cooling_in_slipstream,
            above_mc_s: 0.0,
        })
    }

    pub fn propeller(&self) -> &Propeller {
        &self.prop
    }
    pub fn motor(&self) -> &Motor {
        &self.motor
    }
    pub fn inverter(&self) -> &Inverter {
        &self.inverter
    }
    pub fn battery(&self) -> &EcmBattery {
        &self.battery
    }
    pub fn battery_temp_c(&self) -> f64 {
        self.battery_th.temp_c()
    }
    pub fn motor_temp_c(&self) -> f64 {
        self.motor_th.temp_c()
    }
    pub fn inverter_temp_c(&self) -> f64 {
        self.inverter_th.temp_c()
    }

    /// Shaft torque and speed for a throttle from the motor envelope and the propeller only.
    fn shaft_for_throttle(&self, throttle: f64, tas_mps: f64, rho: f64) -> ShaftPoint {
        let q_max = self.motor.torque_limit_nm();
        let (_, p_to) = self.motor.envelope(PowerSettingKind::TakeOff);
        let mut q = throttle * q_max;
        let mut w = self.prop.omega_for_torque(q, tas_mps, rho);
        if q * w > p_to {
            w = self.prop.omega_for_power(p_to, tas_mps, rho);
            q = p_to / w;
        }
        let w_max = self.motor.max_speed_rad_s();
        if w > w_max && q > 0.0 {
            q = self.prop.point(w_max, tas_mps, rho).torque_nm.clamp(0.0, q);
            w = self.prop.omega_for_torque(q, tas_mps, rho);
        }
        let pt = self.prop.point(w, tas_mps, rho);
        ShaftPoint {
            thrust_n: pt.thrust_n,
            torque_nm: q,
            omega_rad_s: w,
            shaft_power_w: q * w,
        }
    }

    /// Electrical side at a shaft point: (motor loss, inverter loss, P_dc, current, voltage);
    /// `None` when the battery cannot deliver it.
    fn electrical(&self, s: &ShaftPoint) -> Option<(f64, f64, f64, f64, f64)> {
        if s.torque_nm <= 0.0 {
            let v = self.battery.terminal_voltage_v(0.0);
            return Some((0.0, 0.0, 0.0, 0.0, v));
        }
        let ml = self
            .motor
            .losses(s.torque_nm, s.omega_rad_s, self.motor_th.temp_c());
        let p_ac = s.shaft_power_w + ml.total_w();
        let t_inv = self.inverter_th.temp_c();
        // Bus voltage: first at the present open-circuit (incl. RC) voltage, then at the loaded
        // voltage (it only enters the modulation index).
        let mut v_bus = self.battery.terminal_voltage_v(0.0);
        let mut out = None;
        for _ in 0..2 {
            let il = self
                .inverter
                .losses(ml.phase_current_a, ml.phase_voltage_v, v_bus, t_inv);
            let p_dc = p_ac + il.total_w();
            let i = self.battery.current_for_power(p_dc)?;
            v_bus = self.battery.terminal_voltage_v(i);
            out = Some((ml.total_w(), il.total_w(), p_dc, i, v_bus));
        }
        out
    }

    fn op_point(&self, throttle: f64, tas_mps: f64, rho: f64) -> OpPoint {
        let thr = if throttle.is_finite() {
            throttle.clamp(0.0, 1.0)
        } else {
            0.0
        };
        let v = if tas_mps.is_finite() {
            tas_mps.max(0.0)
        } else {
            0.0
        };
        let rho = if rho.is_finite() && rho > 0.0 {
            rho
        } else {
            1e-6
        };
        let make = |t: f64, s: ShaftPoint, e: (f64, f64, f64, f64, f64), supply| OpPoint {
            throttle: t,
            shaft: s,
            motor_loss_w: e.0,
            inverter_loss_w: e.1,
            dc_power_w: e.2,
            current_a: e.3,
            voltage_v: e.4,
            supply,
        };
        let s = self.shaft_for_throttle(thr, v, rho);
        if let Some(e) = self.electrical(&s) {
            return make(thr, s, e, SupplyStatus::Normal);
        }
        // The battery cannot deliver: largest throttle it can (bisection, monotone in throttle).
        let (mut lo, mut hi) = (0.0, thr);
        for _ in 0..48 {
            let m = 0.5 * (lo + hi);
            if self
                .electrical(&self.shaft_for_throttle(m, v, rho))
                .is_some()
            {
                lo = m;
            } else {
                hi = m;
            }
        }
        let s = self.shaft_for_throttle(lo, v, rho);
        match self.electrical(&s) {
            Some(e) if lo > 0.0 => make(lo, s, e, SupplyStatus::PowerLimited),
            _ => {
                // Nothing deliverable: inverter off, propeller windmilling.
                let s = self.shaft_for_throttle(0.0, v, rho);
                let volts = self.battery.terminal_voltage_v(0.0);
                make(0.0, s, (0.0, 0.0, 0.0, 0.0, volts), SupplyStatus::Depleted)
            }
        }
    }

    /// Pure: shaft operating point for a throttle capped by the motor's torque/power/speed
    /// envelope only — not by the battery. The flight dynamics use it inside the integrator
    /// with the throttle that [`ElectricChain::step`] actually applied (`throttle_applied`),
    /// which already carries the battery limit, so the electrical side is solved once per tick.
    pub fn shaft_point_unlimited(&self, throttle: f64, tas_mps: f64, rho_kg_m3: f64) -> ShaftPoint {
        let thr = if throttle.is_finite() {
            throttle.clamp(0.0, 1.0)
        } else {
            0.0
        };
        let v = if tas_mps.is_finite() {
            tas_mps.max(0.0)
        } else {
            0.0
        };
        let rho = if rho_kg_m3.is_finite() && rho_kg_m3 > 0.0 {
            rho_kg_m3
        } else {
            1e-6
        };
        self.shaft_for_throttle(thr, v, rho)
    }

    /// Pure (no state change): shaft operating point for a throttle (0–1 = fraction of the
    /// 220 N·m torque command, capped by the power/speed limits and by what the battery can
    /// deliver now) at a true airspeed and density.
    pub fn shaft_point(&self, throttle: f64, tas_mps: f64, rho_kg_m3: f64) -> ShaftPoint {
        self.op_point(throttle, tas_mps, rho_kg_m3).shaft
    }

    /// Throttle for the max-continuous and take-off settings at this flight condition.
    /// Maximum continuous is capped by its torque, its power and its rated speed (TCDS: 49.2 kW
    /// at 2,350 rpm; a fixed-pitch propeller in thin air reaches the speed first).
    pub fn throttle_for_setting(
        &self,
        setting: PowerSettingKind,
        tas_mps: f64,
        rho_kg_m3: f64,
    ) -> f64 {
        let q_max = self.motor.torque_limit_nm();
        match setting {
            PowerSettingKind::TakeOff => 1.0,
            PowerSettingKind::MaxContinuous => {
                let (q_mc, p_mc) = self.motor.envelope(PowerSettingKind::MaxContinuous);
                let v = tas_mps.max(0.0);
                let rho = rho_kg_m3.max(1e-6);
                let w = self.prop.omega_for_torque(q_mc, v, rho);
                let q = if q_mc * w <= p_mc {
                    q_mc
                } else {
                    p_mc / self.prop.omega_for_power(p_mc, v, rho)
                };
                let q_speed = self
                    .prop
                    .point(self.motor.max_continuous_speed_rad_s(), v, rho)
                    .torque_nm
                    .max(0.0);
                (q.min(q_speed) / q_max).clamp(0.0, 1.0)
            }
        }
    }

    /// Throttle at which the battery delivers `battery_power_w` at its terminals (the power the
    /// cockpit indicates) at this flight condition and the present battery state; the highest
    /// throttle the battery can deliver when it cannot deliver that much. Bisection: the
    /// terminal power rises monotonically with throttle.
    pub fn throttle_for_battery_power(
        &self,
        battery_power_w: f64,
        tas_mps: f64,
        rho_kg_m3: f64,
    ) -> f64 {
        let p = |thr: f64| {
            let op = self.op_point(thr, tas_mps, rho_kg_m3);
            (op.current_a * op.voltage_v, op.supply)
        };
        if battery_power_w.is_nan() || battery_power_w <= 0.0 {
            return 0.0;
        }
        let full = self.op_point(1.0, tas_mps, rho_kg_m3);
        if full.current_a * full.voltage_v <= battery_power_w {
            return full.throttle;
        }
        let (mut lo, mut hi) = (0.0, 1.0);
        for _ in 0..50 {
            let m = 0.5 * (lo + hi);
            let (pm, supply) = p(m);
            if pm < battery_power_w && supply == SupplyStatus::Normal {
                lo = m;
            } else {
                hi = m;
            }
        }
        0.5 * (lo + hi)
    }

    /// Losses and battery-side power at a given shaft torque and speed, now (for the efficiency
    /// of the chain at a rating point): (motor loss W, inverter loss W, battery power W); `None`
    /// when the battery cannot deliver it.
    pub fn electrical_at_shaft(&self, torque_nm: f64, omega_rad_s: f64) -> Option<(f64, f64, f64)> {
        let s = ShaftPoint {
            thrust_n: 0.0,
            torque_nm,
            omega_rad_s,
            shaft_power_w: torque_nm * omega_rad_s,
        };
        self.electrical(&s)
            .map(|(ml, il, _p_dc, i, v)| (ml, il, i * v))
    }

    /// The full operating point at a throttle, without changing any state (for steady-state
    /// performance checks such as `voltwake validate-model`).
    pub fn operating_point(&self, throttle: f64, tas_mps: f64, rho_kg_m3: f64) -> ChainOutput {
        let op = self.op_point(throttle, tas_mps, rho_kg_m3);
        self.output_of(&op, tas_mps, rho_kg_m3)
    }

    /// Throttle that gives a required thrust at this flight condition (`None` when the thrust
    /// is out of reach: beyond the take-off envelope, or below the windmilling thrust).
    pub fn throttle_for_thrust(&self, thrust_n: f64, tas_mps: f64, rho_kg_m3: f64) -> Option<f64> {
        let w = self.prop.omega_for_thrust(thrust_n, tas_mps, rho_kg_m3)?;
        let q = self.prop.point(w, tas_mps, rho_kg_m3).torque_nm;
        let thr = q / self.motor.torque_limit_nm();
        if !(0.0..=1.0).contains(&thr) {
            return None;
        }
        let s = self.shaft_for_throttle(thr, tas_mps, rho_kg_m3);
        ((s.thrust_n - thrust_n).abs() <= 1e-6 * thrust_n.abs().max(1.0)).then_some(thr)
    }

    /// Air speed that cools the components: the momentum-theory velocity at the propeller disk,
    /// `(V + √(V² + 2T/(ρA)))/2`, or the airspeed.
    pub fn cooling_speed_mps(&self, thrust_n: f64, tas_mps: f64, rho_kg_m3: f64) -> f64 {
        let v = tas_mps.max(0.0);
        if !self.cooling_in_slipstream || thrust_n <= 0.0 {
            return v;
        }
        let a = self.prop.disk_area_m2();
        0.5 * (v + (v * v + 2.0 * thrust_n / (rho_kg_m3.max(1e-6) * a)).sqrt())
    }

    /// Advance battery and thermal states by `dt_s`.
    pub fn step(&mut self, throttle: f64, tas_mps: f64, air: &AirState, dt_s: f64) -> ChainOutput {
        let op = self.op_point(throttle, tas_mps, air.density_kg_m3);
        let dt = if dt_s.is_finite() { dt_s.max(0.0) } else { 0.0 };
        let battery_heat_w = self.battery.heat_w(op.current_a);
        let ocv = self.battery.open_circuit_voltage_v();
        if dt > 0.0 {
            self.battery.step_current(op.current_a, dt);
            let vc = self.cooling_speed_mps(op.shaft.thrust_n, tas_mps, air.density_kg_m3);
            self.battery_th.step(battery_heat_w, vc, air, dt);
            self.motor_th.step(op.motor_loss_w, vc, air, dt);
            self.inverter_th.step(op.inverter_loss_w, vc, air, dt);
            self.battery.set_temp_c(self.battery_th.temp_c());
            let (_, p_mc) = self.motor.envelope(PowerSettingKind::MaxContinuous);
            if op.shaft.shaft_power_w > p_mc * (1.0 + 1e-9) {
                self.above_mc_s += dt;
            } else {
                self.above_mc_s = 0.0;
            }
        }
        let mut out = self.output_of(&op, tas_mps, air.density_kg_m3);
        out.battery_heat_w = battery_heat_w;
        out.battery_ocv_v = ocv;
        out
    }

    fn output_of(&self, op: &OpPoint, tas_mps: f64, rho_kg_m3: f64) -> ChainOutput {
        let cooling = self.cooling_speed_mps(op.shaft.thrust_n, tas_mps, rho_kg_m3);
        ChainOutput {
            throttle_applied: op.throttle,
            thrust_n: op.shaft.thrust_n,
            torque_nm: op.shaft.torque_nm,
            omega_rad_s: op.shaft.omega_rad_s,
            rpm: op.shaft.omega_rad_s * 30.0 / std::f64::consts::PI,
            shaft_power_w: op.shaft.shaft_power_w,
            motor_loss_w: op.motor_loss_w,
            inverter_loss_w: op.inverter_loss_w,
            dc_power_w: op.dc_power_w,
            battery_current_a: op.current_a,
            battery_voltage_v: op.voltage_v,
            battery_power_w: op.current_a * op.voltage_v,
            battery_heat_w: self.battery.heat_w(op.current_a),
            battery_ocv_v: self.battery.open_circuit_voltage_v(),
            soc: self.battery.soc(),
            battery_temp_c: self.battery_th.temp_c(),
            motor_temp_c: self.motor_th.temp_c(),
            inverter_temp_c: self.inverter_th.temp_c(),
            cooling_speed_mps: cooling,
            above_max_continuous_s: self.above_mc_s,
            supply: op.supply,
        }
    }

    /// Energy the battery can still deliver at its terminals at a constant terminal power
    /// (W, e.g. the present `dc_power_w`) down to cut-off, net of resistive loss, kWh.
    pub fn available_energy_kwh(&self, power_w: f64) -> f64 {
        self.battery.available_energy_j(power_w) / 3.6e6
    }

    /// Temperature limits of the components.
    pub fn limits(&self) -> Vec<ComponentLimit> {
        [&self.battery_th, &self.motor_th, &self.inverter_th]
            .iter()
            .map(|c| ComponentLimit {
                component: c.name(),
                limit_c: c.limit_c(),
            })
            .collect()
    }
}

#[cfg(test)]
#[path = "electric_chain_tests.rs"]
mod tests;
