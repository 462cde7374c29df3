//! The fixed-wing electric chain with fitted response surfaces in place of physics components
//! (SPEC §2 "use a fitted surrogate in place of any physics component").
//!
//! A scene names `model.json` files (paths relative to the scene) in its `[aircraft]` tables:
//!
//! | field | model output | stands in for |
//! |---|---|---|
//! | `aircraft.propeller.surrogate` | `rpm` | the propeller's shaft speed at the commanded torque (thrust from the CT curve at that speed) |
//! | `aircraft.motor.surrogate` | `motor_current_a` | motor + inverter electrics: the DC current the motor controller draws at the bus voltage |
//! | `aircraft.inverter.surrogate` | `inverter_loss_w` | the inverter loss model (its share of the loss with a motor surrogate) |
//! | `aircraft.battery.surrogate` | `soc_rate_per_s` | coulomb counting: the SOC follows the fitted rate |
//! | `aircraft.battery.voltage_surrogate` | `motor_voltage_v` or `battery_voltage_v` | the equivalent circuit's terminal voltage |
//! | `aircraft.battery.heat_surrogate` | `battery_heat_w` | the battery's wasted thermal power |
//! | `aircraft.{battery,motor,inverter}.thermal_surrogate` | `<component>_temp_rate_c_per_s` | that lumped thermal model (the temperature follows the fitted rate) |
//!
//! Everything not replaced is the physics of [`crate::powertrain::electric_chain`], stepped in the
//! same order (shaft → electrical → heat → states). A model's inputs are names of
//! [`crate::mission::surrogate::signals::Signal`]s computed before its own output in the step;
//! they are checked when the scene is built.
//!
//! Energy stays consistent: the battery always supplies `P_dc = P_shaft + P_motor + P_inverter`
//! at its terminals with every loss ≥ 0 (a motor-current surrogate that would give less than the
//! shaft power is raised to it), and it is stepped with the current that delivers `P_dc`; the
//! available-energy figure comes from the equivalent circuit stepped with that current.

use crate::atmosphere::{AirState, Atmosphere, cas_from_tas};
use crate::mission::surrogate::SurrogateModel;
use crate::mission::surrogate::signals::{ChargeWindow, Signal, SignalValues};
pub use crate::mission::surrogate::slots::{
    Bound, Slot, altitude_from_pressure_m, bind_model, scene_slots,
};
use crate::powertrain::battery::BatteryModel;
use crate::powertrain::battery_ecm::EcmBattery;
use crate::powertrain::electric_chain::{
    ChainInit, ElectricChain, ElectricChainParams, PowerSettingKind, ShaftPoint,
};
use crate::powertrain::inverter::Inverter;
use crate::powertrain::motor::Motor;
use crate::powertrain::propeller::Propeller;
use crate::scenario::{LoadedScene, PowerSetting};
use crate::thermal::components::LumpedComponent;
use crate::trim::Propulsion;
use crate::units::mps_to_kt;
use crate::vehicle::BuildError;
use crate::vehicle::fixed_wing::{FixedWingPowertrain, PowertrainSample};
use std::cell::Cell;

/// The powertrain a fixed-wing scene flies with: the physics chain, or the chain with the
/// scene's surrogates in place.
pub fn select(
    loaded: &LoadedScene,
    params: &ElectricChainParams,
    init: &ChainInit,
    chain: ElectricChain,
) -> Result<Box<dyn FixedWingPowertrain>, BuildError> {
    let slots = scene_slots(loaded);
    if slots.is_empty() {
        return Ok(Box::new(chain));
    }
    let mut models = Vec::new();
    for (slot, rel) in slots {
        let (model, inputs) = bind_model(&loaded.path, slot, &loaded.resolve(&rel))?;
        models.push((slot, model, inputs));
    }
    let atmosphere = Atmosphere::with_delta(loaded.scene.atmosphere.isa_delta_c);
    let sc = SurrogateChain::new(params, init, atmosphere, models)
        .map_err(|e| BuildError::Other(e.to_string()))?;
    Ok(Box::new(sc))
}

#[derive(Debug, Clone, Copy, Default)]
struct Elec {
    motor_loss_w: f64,
    inverter_loss_w: f64,
    current_a: f64,
    voltage_v: f64,
}

#[derive(Debug, Clone, Copy, Default)]
struct Op {
    throttle: f64,
    shaft: ShaftPoint,
    elec: Elec,
    depleted: bool,
    /// The throttle was reduced to what the battery can deliver above its cut-off.
    power_limited: bool,
}

/// The chain with surrogates. See the module documentation.
#[derive(Debug, Clone)]
pub struct SurrogateChain {
    prop: Propeller,
    motor: Motor,
    inverter: Inverter,
    battery: EcmBattery,
    battery_th: LumpedComponent,
    motor_th: LumpedComponent,
    inverter_th: LumpedComponent,
    cooling_in_slipstream: bool,
    atmosphere: Atmosphere,
    m: [Option<Bound>; 9],
    /// SOC when the battery surrogate integrates it.
    soc: f64,
    /// Temperatures when thermal surrogates integrate them: battery, motor, inverter.
    temp_c: [f64; 3],
    window: ChargeWindow,
    above_mc_s: f64,
    /// Flight condition of the last step (the integrator asks for thrust at its density).
    last_air: Cell<Option<(f64, f64, AirState)>>,
}

fn slot_index(s: Slot) -> usize {
    Slot::ALL.iter().position(|x| *x == s).unwrap_or(0)
}

impl SurrogateChain {
    /// Build the physics parts from the powertrain parameters and bind the models.
    pub fn new(
        params: &ElectricChainParams,
        init: &ChainInit,
        atmosphere: Atmosphere,
        models: Vec<(Slot, SurrogateModel, Vec<Signal>)>,
    ) -> Result<Self, crate::powertrain::electric_chain::PowertrainError> {
        let physics = ElectricChain::new(params, init)?;
        let t = &params.thermal;
        let mut m: [Option<Bound>; 9] = Default::default();
        for (slot, model, inputs) in models {
            m[slot_index(slot)] = Some(Bound { model, inputs });
        }
        Ok(Self {
            prop: physics.propeller().clone(),
            motor: physics.motor().clone(),
            inverter: physics.inverter().clone(),
            battery: physics.battery().clone(),
            battery_th: LumpedComponent::new(
                "battery",
                "thermal.battery",
                &t.battery,
                init.battery_temp_c,
            )?,
            motor_th: LumpedComponent::new("motor", "thermal.motor", &t.motor, init.motor_temp_c)?,
            inverter_th: LumpedComponent::new(
                "inverter",
                "thermal.inverter",
                &t.inverter,
                init.inverter_temp_c,
            )?,
            cooling_in_slipstream: t.cooling_in_slipstream,
            atmosphere,
            m,
            soc: init.initial_soc,
            temp_c: [init.battery_temp_c, init.motor_temp_c, init.inverter_temp_c],
            window: ChargeWindow::default(),
            above_mc_s: 0.0,
            last_air: Cell::new(None),
        })
    }

    fn model(&self, s: Slot) -> Option<&Bound> {
        self.m[slot_index(s)].as_ref()
    }

    pub fn soc(&self) -> f64 {
        if self.model(Slot::BatterySoc).is_some() {
            self.soc
        } else {
            self.battery.soc()
        }
    }
    pub fn battery_temp_c(&self) -> f64 {
        if self.model(Slot::BatteryThermal).is_some() {
            self.temp_c[0]
        } else {
            self.battery_th.temp_c()
        }
    }
    pub fn motor_temp_c(&self) -> f64 {
        if self.model(Slot::MotorThermal).is_some() {
            self.temp_c[1]
        } else {
            self.motor_th.temp_c()
        }
    }
    pub fn inverter_temp_c(&self) -> f64 {
        if self.model(Slot::InverterThermal).is_some() {
            self.temp_c[2]
        } else {
            self.inverter_th.temp_c()
        }
    }

    /// Air at a density: the last stepped condition when it matches, else solved from the
    /// scene's atmosphere (trim at a new altitude).
    fn air_for_rho(&self, rho: f64) -> (f64, AirState) {
        if let Some((r, alt, air)) = self.last_air.get()
            && r == rho
        {
            return (alt, air);
        }
        // Density falls monotonically with altitude in the troposphere and lower stratosphere.
        let (mut lo, mut hi) = (-1000.0f64, 20_000.0f64);
        for _ in 0..50 {
            let m = 0.5 * (lo + hi);
            if self.atmosphere.at(m).density_kg_m3 > rho {
                lo = m;
            } else {
                hi = m;
            }
        }
        let alt = 0.5 * (lo + hi);
        let air = self.atmosphere.at(alt);
        self.last_air.set(Some((rho, alt, air)));
        (alt, air)
    }

    /// Stage-0 signals: flight condition and states at the start of the step.
    fn condition(&self, throttle: f64, tas: f64, alt: f64, air: &AirState) -> SignalValues {
        let mut s = SignalValues::default();
        s.set(Signal::IasKt, mps_to_kt(cas_from_tas(tas, air)));
        s.set(Signal::TasMps, tas);
        s.set(Signal::AltM, alt);
        s.set(Signal::OatC, air.temp_c());
        s.set(Signal::RhoKgM3, air.density_kg_m3);
        s.set(Signal::Throttle, throttle);
        s.set(Signal::Soc, self.soc());
        s.set(Signal::BatteryTempC, self.battery_temp_c());
        s.set(Signal::MotorTempC, self.motor_temp_c());
        s.set(Signal::InverterTempC, self.inverter_temp_c());
        s.set(Signal::AvgCurrent10sA, self.window.average_a());
        s
    }

    /// Shaft speed for a torque: propeller surrogate or physics.
    fn omega_for_torque(&self, q: f64, v: f64, rho: f64, sig: &mut SignalValues) -> f64 {
        match self.model(Slot::Propeller) {
            Some(b) => {
                sig.set(Signal::TorqueNm, q);
                (b.eval(sig) * std::f64::consts::PI / 30.0).max(0.0)
            }
            None => self.prop.omega_for_torque(q, v, rho),
        }
    }

    /// Largest torque ≤ `q_hi` whose `q·ω(q)` stays within `p_w` (surrogate: bisection).
    fn torque_for_power(
        &self,
        p_w: f64,
        q_hi: f64,
        v: f64,
        rho: f64,
        sig: &mut SignalValues,
    ) -> f64 {
        let (mut lo, mut hi) = (0.0, q_hi);
        for _ in 0..50 {
            let m = 0.5 * (lo + hi);
            if m * self.omega_for_torque(m, v, rho, sig) > p_w {
                hi = m;
            } else {
                lo = m;
            }
        }
        lo
    }

    /// Shaft point for a throttle within the motor envelope (as the physics chain).
    fn shaft_for_throttle(
        &self,
        throttle: f64,
        v: f64,
        rho: f64,
        sig: &mut SignalValues,
    ) -> ShaftPoint {
        let q_max = self.motor.torque_limit_nm();
        let (_, p_to) = self.motor.envelope(PowerSettingKind::TakeOff);
        let w_max = self.motor.max_speed_rad_s();
        let surrogate = self.model(Slot::Propeller).is_some();
        let mut q = throttle * q_max;
        let mut w = self.omega_for_torque(q, v, rho, sig);
        if q * w > p_to {
            if surrogate {
                q = self.torque_for_power(p_to, q, v, rho, sig);
                w = self.omega_for_torque(q, v, rho, sig);
            } else {
                w = self.prop.omega_for_power(p_to, v, rho);
                q = p_to / w;
            }
        }
        if w > w_max && q > 0.0 {
            if surrogate {
                let (mut lo, mut hi) = (0.0, q);
                for _ in 0..50 {
                    let m = 0.5 * (lo + hi);
                    if self.omega_for_torque(m, v, rho, sig) > w_max {
                        hi = m;
                    } else {
                        lo = m;
                    }
                }
                q = lo;
            } else {
                q = self.prop.point(w_max, v, rho).torque_nm.clamp(0.0, q);
            }
            w = self.omega_for_torque(q, v, rho, sig);
        }
        let pt = self.prop.point(w, v, rho);
        sig.set(Signal::TorqueNm, q);
        sig.set(Signal::Rpm, w * 30.0 / std::f64::consts::PI);
        sig.set(Signal::ShaftPowerW, q * w);
        ShaftPoint {
            thrust_n: pt.thrust_n,
            torque_nm: q,
            omega_rad_s: w,
            shaft_power_w: q * w,
        }
    }

    /// Bus (terminal) voltage at a current: voltage surrogate or the equivalent circuit.
    fn bus_voltage(&self, i: f64, sig: &mut SignalValues) -> f64 {
        match self.model(Slot::BatteryVoltage) {
            Some(b) => {
                sig.set(Signal::BatteryCurrentA, i);
                sig.set(Signal::MotorCurrentA, i);
                b.eval(sig)
            }
            None => self.battery.terminal_voltage_v(i),
        }
    }

    /// Current that delivers `p_w` at the terminals; `None` beyond what the battery can give.
    fn current_for_power(&self, p_w: f64, sig: &mut SignalValues) -> Option<f64> {
        if self.model(Slot::BatteryVoltage).is_none() {
            return self.battery.current_for_power(p_w);
        }
        let mut i = p_w / self.bus_voltage(0.0, sig).max(1.0);
        for _ in 0..30 {
            let v = self.bus_voltage(i, sig);
            if v.is_nan() || v <= 0.0 {
                return None;
            }
            i = p_w / v;
        }
        let v = self.bus_voltage(i, sig);
        (i.is_finite() && (p_w <= 0.0 || v >= self.battery.cutoff_voltage_v())).then_some(i)
    }

    fn inverter_loss(&self, phase_i: f64, phase_v: f64, v_bus: f64, sig: &SignalValues) -> f64 {
        match self.model(Slot::Inverter) {
            Some(b) => b.eval(sig).max(0.0),
            None => self
                .inverter
                .losses(phase_i, phase_v, v_bus, self.inverter_temp_c())
                .total_w(),
        }
    }

    /// Electrical side at a shaft point; `None` when the battery cannot deliver it.
    fn electrical(&self, s: &ShaftPoint, sig: &mut SignalValues) -> Option<Elec> {
        if s.torque_nm <= 0.0 {
            let v = self.bus_voltage(0.0, sig);
            return Some(Elec {
                voltage_v: v,
                ..Default::default()
            });
        }
        let p_shaft = s.shaft_power_w;
        let ml = self
            .motor
            .losses(s.torque_nm, s.omega_rad_s, self.motor_temp_c());
        if let Some(b) = self.model(Slot::Motor) {
            // The motor controller's DC current at the bus voltage; losses ≥ 0.
            let i_m = b.eval(sig).max(0.0);
            let v = self.bus_voltage(i_m, sig);
            let (i, v) = if i_m * v >= p_shaft {
                (i_m, v)
            } else {
                let i = self.current_for_power(p_shaft, sig)?;
                (i, self.bus_voltage(i, sig))
            };
            if v < self.battery.cutoff_voltage_v() {
                return None;
            }
            let p_dc = i * v;
            let total_loss = (p_dc - p_shaft).max(0.0);
            let inv = self
                .inverter_loss(ml.phase_current_a, ml.phase_voltage_v, v, sig)
                .min(total_loss);
            return Some(Elec {
                motor_loss_w: total_loss - inv,
                inverter_loss_w: inv,
                current_a: i,
                voltage_v: v,
            });
        }
        let p_ac = p_shaft + ml.total_w();
        let mut v_bus = self.bus_voltage(0.0, sig);
        let mut out = None;
        for _ in 0..2 {
            let il = self.inverter_loss(ml.phase_current_a, ml.phase_voltage_v, v_bus, sig);
            let p_dc = p_ac + il;
            let i = self.current_for_power(p_dc, sig)?;
            v_bus = self.bus_voltage(i, sig);
            out = Some(Elec {
                motor_loss_w: ml.total_w(),
                inverter_loss_w: il,
                current_a: i,
                voltage_v: v_bus,
            });
        }
        out
    }

    fn op_point(&self, throttle: f64, v: f64, rho: f64, sig: &mut SignalValues) -> Op {
        let s = self.shaft_for_throttle(throttle, v, rho, sig);
        if let Some(e) = self.electrical(&s, sig) {
            return Op {
                throttle,
                shaft: s,
                elec: e,
                depleted: false,
                power_limited: false,
            };
        }
        let (mut lo, mut hi) = (0.0, throttle);
        for _ in 0..48 {
            let m = 0.5 * (lo + hi);
            let sm = self.shaft_for_throttle(m, v, rho, sig);
            if self.electrical(&sm, sig).is_some() {
                lo = m;
            } else {
                hi = m;
            }
        }
        let s = self.shaft_for_throttle(lo, v, rho, sig);
        match self.electrical(&s, sig) {
            Some(e) if lo > 0.0 => Op {
                throttle: lo,
                shaft: s,
                elec: e,
                depleted: false,
                power_limited: true,
            },
            _ => {
                let s = self.shaft_for_throttle(0.0, v, rho, sig);
                let volts = self.bus_voltage(0.0, sig);
                Op {
                    throttle: 0.0,
                    shaft: s,
                    elec: Elec {
                        voltage_v: volts,
                        ..Default::default()
                    },
                    depleted: true,
                    power_limited: false,
                }
            }
        }
    }

    fn cooling_speed(&self, thrust_n: f64, v: f64, rho: f64) -> f64 {
        if !self.cooling_in_slipstream || thrust_n <= 0.0 {
            return v;
        }
        let a = self.prop.disk_area_m2();
        0.5 * (v + (v * v + 2.0 * thrust_n / (rho.max(1e-6) * a)).sqrt())
    }

    fn sanitize(throttle: f64, tas: f64, rho: f64) -> (f64, f64, f64) {
        let thr = if throttle.is_finite() {
            throttle.clamp(0.0, 1.0)
        } else {
            0.0
        };
        let v = if tas.is_finite() { tas.max(0.0) } else { 0.0 };
        let rho = if rho.is_finite() && rho > 0.0 {
            rho
        } else {
            1e-6
        };
        (thr, v, rho)
    }

    /// One step; returns the sample and the signal values of the step (for logs and tests).
    pub fn step_signals(
        &mut self,
        throttle: f64,
        tas_mps: f64,
        air: &AirState,
        dt_s: f64,
    ) -> (PowertrainSample, SignalValues) {
        let (thr, v, rho) = Self::sanitize(throttle, tas_mps, air.density_kg_m3);
        let alt = altitude_from_pressure_m(air.pressure_pa);
        self.last_air.set(Some((air.density_kg_m3, alt, *air)));
        let mut sig = self.condition(thr, v, alt, air);
        let op = self.op_point(thr, v, rho, &mut sig);
        // Re-evaluate the chosen point so the signals hold its values.
        let _ = self.shaft_for_throttle(op.throttle, v, rho, &mut sig);
        let e = op.elec;
        for (s, x) in [
            (Signal::Throttle, op.throttle),
            (Signal::MotorCurrentA, e.current_a),
            (Signal::BatteryCurrentA, e.current_a),
            (Signal::MotorVoltageV, e.voltage_v),
            (Signal::BatteryVoltageV, e.voltage_v),
            (Signal::BatteryPowerW, e.current_a * e.voltage_v),
            (Signal::MotorLossW, e.motor_loss_w),
            (Signal::InverterLossW, e.inverter_loss_w),
        ] {
            sig.set(s, x);
        }
        let battery_heat = match self.model(Slot::BatteryHeat) {
            Some(b) => b.eval(&sig).max(0.0),
            None => self.battery.heat_w(e.current_a),
        };
        let vc = self.cooling_speed(op.shaft.thrust_n, v, rho);
        sig.set(Signal::BatteryHeatW, battery_heat);
        sig.set(
            Signal::ThermalPowerW,
            battery_heat + e.motor_loss_w + e.inverter_loss_w,
        );
        sig.set(Signal::CoolingSpeedMps, vc);
        let dt = if dt_s.is_finite() { dt_s.max(0.0) } else { 0.0 };
        let soc0 = self.soc();
        let temps0 = [
            self.battery_temp_c(),
            self.motor_temp_c(),
            self.inverter_temp_c(),
        ];
        // Rates from the surrogates (before any state changes: all read the same signals).
        let soc_rate = self.model(Slot::BatterySoc).map(|b| b.eval(&sig));
        let temp_rates = [
            self.model(Slot::BatteryThermal).map(|b| b.eval(&sig)),
            self.model(Slot::MotorThermal).map(|b| b.eval(&sig)),
            self.model(Slot::InverterThermal).map(|b| b.eval(&sig)),
        ];
        if dt > 0.0 {
            self.battery.step_current(e.current_a, dt);
            if let Some(r) = soc_rate {
                self.soc += r * dt;
            }
            let heats = [battery_heat, e.motor_loss_w, e.inverter_loss_w];
            let nodes = [
                &mut self.battery_th,
                &mut self.motor_th,
                &mut self.inverter_th,
            ];
            for (k, node) in nodes.into_iter().enumerate() {
                match temp_rates[k] {
                    Some(r) => self.temp_c[k] += r * dt,
                    None => node.step(heats[k], vc, air, dt),
                }
            }
            let tb = self.battery_temp_c();
            self.battery.set_temp_c(tb);
            let (_, p_mc) = self.motor.envelope(PowerSettingKind::MaxContinuous);
            if op.shaft.shaft_power_w > p_mc * (1.0 + 1e-9) {
                self.above_mc_s += dt;
            } else {
                self.above_mc_s = 0.0;
            }
            self.window.push(dt, e.current_a);
            sig.set(Signal::SocRatePerS, (self.soc() - soc0) / dt);
            let temps1 = [
                self.battery_temp_c(),
                self.motor_temp_c(),
                self.inverter_temp_c(),
            ];
            for (k, s) in [
                Signal::BatteryTempRateCPerS,
                Signal::MotorTempRateCPerS,
                Signal::InverterTempRateCPerS,
            ]
            .into_iter()
            .enumerate()
            {
                sig.set(s, (temps1[k] - temps0[k]) / dt);
            }
        }
        let sample = PowertrainSample {
            throttle_applied: op.throttle,
            thrust_n: op.shaft.thrust_n,
            torque_nm: op.shaft.torque_nm,
            rpm: op.shaft.omega_rad_s * 30.0 / std::f64::consts::PI,
            shaft_power_w: op.shaft.shaft_power_w,
            motor_loss_w: e.motor_loss_w,
            inverter_loss_w: e.inverter_loss_w,
            battery_power_w: e.current_a * e.voltage_v,
            battery_current_a: e.current_a,
            battery_voltage_v: e.voltage_v,
            battery_heat_w: battery_heat,
            soc: self.soc(),
            battery_temp_c: self.battery_temp_c(),
            motor_temp_c: self.motor_temp_c(),
            inverter_temp_c: self.inverter_temp_c(),
            above_max_continuous_s: self.above_mc_s,
            depleted: op.depleted || (self.model(Slot::BatterySoc).is_some() && self.soc <= 0.0),
            power_limited: op.power_limited,
        };
        (sample, sig)
    }
}

impl Propulsion for SurrogateChain {
    fn thrust_torque(&self, throttle: f64, tas_mps: f64, rho_kg_m3: f64) -> (f64, f64) {
        let (thr, v, rho) = Self::sanitize(throttle, tas_mps, rho_kg_m3);
        let mut sig = SignalValues::default();
        if self.model(Slot::Propeller).is_some() {
            let (alt, air) = self.air_for_rho(rho_kg_m3);
            sig = self.condition(thr, v, alt, &air);
        }
        let s = self.shaft_for_throttle(thr, v, rho, &mut sig);
        (s.thrust_n, s.torque_nm)
    }
}

impl FixedWingPowertrain for SurrogateChain {
    fn throttle_for(&self, setting: PowerSetting, tas_mps: f64, rho_kg_m3: f64) -> f64 {
        let q_max = self.motor.torque_limit_nm();
        match setting {
            PowerSetting::Idle => 0.0,
            PowerSetting::Takeoff => 1.0,
            PowerSetting::MaxContinuous => {
                let (q_mc, p_mc) = self.motor.envelope(PowerSettingKind::MaxContinuous);
                let (_, v, rho) = Self::sanitize(0.0, tas_mps, rho_kg_m3);
                let mut sig = SignalValues::default();
                if self.model(Slot::Propeller).is_some() {
                    let (alt, air) = self.air_for_rho(rho_kg_m3);
                    sig = self.condition(q_mc / q_max, v, alt, &air);
                }
                let w = self.omega_for_torque(q_mc, v, rho, &mut sig);
                let q = if q_mc * w <= p_mc {
                    q_mc
                } else if self.model(Slot::Propeller).is_some() {
                    self.torque_for_power(p_mc, q_mc, v, rho, &mut sig)
                } else {
                    p_mc / self.prop.omega_for_power(p_mc, v, rho)
                };
                // The rated continuous speed caps it too (as the physics chain).
                let w_mc = self.motor.max_continuous_speed_rad_s();
                let q = if self.model(Slot::Propeller).is_none() {
                    q.min(self.prop.point(w_mc, v, rho).torque_nm.max(0.0))
                } else if self.omega_for_torque(q, v, rho, &mut sig) > w_mc {
                    let (mut lo, mut hi) = (0.0, q);
                    for _ in 0..50 {
                        let m = 0.5 * (lo + hi);
                        if self.omega_for_torque(m, v, rho, &mut sig) > w_mc {
                            hi = m;
                        } else {
                            lo = m;
                        }
                    }
                    lo
                } else {
                    q
                };
                (q / q_max).clamp(0.0, 1.0)
            }
        }
    }
    fn throttle_for_battery_power(
        &self,
        battery_power_w: f64,
        tas_mps: f64,
        rho_kg_m3: f64,
    ) -> f64 {
        if battery_power_w.is_nan() || battery_power_w <= 0.0 {
            return 0.0;
        }
        let (_, v, rho) = Self::sanitize(0.0, tas_mps, rho_kg_m3);
        let (alt, air) = self.air_for_rho(rho_kg_m3);
        let power = |thr: f64| {
            let mut sig = self.condition(thr, v, alt, &air);
            let op = self.op_point(thr, v, rho, &mut sig);
            (
                op.elec.current_a * op.elec.voltage_v,
                op.depleted || op.power_limited,
                op.throttle,
            )
        };
        let (p_full, _, thr_full) = power(1.0);
        if p_full <= battery_power_w {
            return thr_full;
        }
        let (mut lo, mut hi) = (0.0, 1.0);
        for _ in 0..50 {
            let m = 0.5 * (lo + hi);
            let (pm, limited, _) = power(m);
            if pm < battery_power_w && !limited {
                lo = m;
            } else {
                hi = m;
            }
        }
        0.5 * (lo + hi)
    }
    fn step(&mut self, throttle: f64, tas_mps: f64, air: &AirState, dt_s: f64) -> PowertrainSample {
        self.step_signals(throttle, tas_mps, air, dt_s).0
    }
    fn available_energy_kwh(&self, power_w: f64) -> f64 {
        self.battery.available_energy_j(power_w) / 3.6e6
    }
    fn limits(&self) -> Vec<(String, f64)> {
        [&self.battery_th, &self.motor_th, &self.inverter_th]
            .iter()
            .map(|c| (c.name().to_owned(), c.limit_c()))
            .collect()
    }
}

#[cfg(test)]
#[path = "surrogate_chain_tests.rs"]
mod tests;
