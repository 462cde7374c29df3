//! Synthetic flight logs: a scene is flown with the physics chain (6-DoF, autopilot, propeller,
//! motor, inverter, equivalent-circuit battery, lumped thermal models) and every powertrain step
//! is tapped; rows are written at a log rate with one column per
//! [`Signal`](super::signals::Signal), optionally with seeded Gaussian sensor noise.
//!
//! The files say they are synthetic three times: the first comment line carries
//! [`super::SYNTHETIC_MARKER`], a `synthetic` column holds 1 in every row, and a model fitted on
//! them records `synthetic: true`.

use super::SurrogateError;
use super::signals::{ChargeWindow, Signal, SignalValues};
use crate::atmosphere::{AirState, cas_from_tas};
use crate::powertrain::battery::BatteryModel;
use crate::powertrain::electric_chain::ElectricChain;
use crate::runner::Outcome;
use crate::scenario::{LoadedScene, PowerSetting};
use crate::trim::Propulsion;
use crate::units::mps_to_kt;
use crate::vehicle::fixed_wing::{FixedWingPowertrain, PowertrainSample};
use rand::{Rng, SeedableRng};
use std::path::Path;
use std::sync::{Arc, Mutex};

/// Options of a synthetic log.
#[derive(Debug, Clone, PartialEq)]
pub struct SynthOptions {
    /// Rows per simulated second.
    pub rate_hz: f64,
    /// Sensor noise: Gaussian with σ = `noise` × (standard deviation of the column over the
    /// flight), independently per value; 0 = noiseless.
    pub noise: f64,
    pub noise_seed: u64,
}

impl Default for SynthOptions {
    fn default() -> Self {
        Self {
            rate_hz: 1.0,
            noise: 0.0,
            noise_seed: 0,
        }
    }
}

/// Rows of one or more flights.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct SynthLog {
    /// Time since the start of each flight, s.
    pub t_s: Vec<f64>,
    /// Index of the flight (scene) each row came from.
    pub flight: Vec<usize>,
    pub rows: Vec<SignalValues>,
    /// One line per flight: scene name, file and how the run ended.
    pub flights: Vec<String>,
    pub noise: f64,
    pub noise_seed: u64,
}

#[derive(Debug, Default)]
struct Tap {
    rows: Vec<(f64, SignalValues)>,
    every: u64,
    steps: u64,
    t_s: f64,
}

/// The physics chain with a tap on every step.
struct LoggingChain {
    inner: ElectricChain,
    window: ChargeWindow,
    tap: Arc<Mutex<Tap>>,
}

impl Propulsion for LoggingChain {
    fn thrust_torque(&self, throttle: f64, tas_mps: f64, rho_kg_m3: f64) -> (f64, f64) {
        self.inner.thrust_torque(throttle, tas_mps, rho_kg_m3)
    }
}

impl FixedWingPowertrain for LoggingChain {
    fn throttle_for(&self, setting: PowerSetting, tas_mps: f64, rho_kg_m3: f64) -> f64 {
        self.inner.throttle_for(setting, tas_mps, rho_kg_m3)
    }
    fn throttle_for_battery_power(
        &self,
        battery_power_w: f64,
        tas_mps: f64,
        rho_kg_m3: f64,
    ) -> f64 {
        self.inner
            .throttle_for_battery_power(battery_power_w, tas_mps, rho_kg_m3)
    }
    fn step(&mut self, throttle: f64, tas_mps: f64, air: &AirState, dt_s: f64) -> PowertrainSample {
        let soc0 = self.inner.battery().soc();
        let t0 = [
            self.inner.battery_temp_c(),
            self.inner.motor_temp_c(),
            self.inner.inverter_temp_c(),
        ];
        let avg = self.window.average_a();
        let o = ElectricChain::step(&mut self.inner, throttle, tas_mps, air, dt_s);
        if dt_s > 0.0 {
            self.window.push(dt_s, o.battery_current_a);
            let mut tap = self.tap.lock().unwrap_or_else(|p| p.into_inner());
            tap.steps += 1;
            tap.t_s += dt_s;
            if tap.steps.is_multiple_of(tap.every.max(1)) {
                let mut s = SignalValues::default();
                let v = tas_mps.max(0.0);
                let set = |s: &mut SignalValues, k: Signal, x: f64| s.set(k, x);
                set(&mut s, Signal::IasKt, mps_to_kt(cas_from_tas(v, air)));
                set(&mut s, Signal::TasMps, v);
                set(
                    &mut s,
                    Signal::AltM,
                    crate::powertrain::surrogate_chain::altitude_from_pressure_m(air.pressure_pa),
                );
                set(&mut s, Signal::OatC, air.temp_c());
                set(&mut s, Signal::RhoKgM3, air.density_kg_m3);
                set(&mut s, Signal::Throttle, o.throttle_applied);
                set(&mut s, Signal::Soc, soc0);
                set(&mut s, Signal::BatteryTempC, t0[0]);
                set(&mut s, Signal::MotorTempC, t0[1]);
                set(&mut s, Signal::InverterTempC, t0[2]);
                set(&mut s, Signal::AvgCurrent10sA, avg);
                set(&mut s, Signal::TorqueNm, o.torque_nm);
                set(&mut s, Signal::Rpm, o.rpm);
                set(&mut s, Signal::ShaftPowerW, o.shaft_power_w);
                set(&mut s, Signal::MotorCurrentA, o.battery_current_a);
                set(&mut s, Signal::MotorVoltageV, o.battery_voltage_v);
                set(&mut s, Signal::BatteryCurrentA, o.battery_current_a);
                set(&mut s, Signal::BatteryVoltageV, o.battery_voltage_v);
                set(&mut s, Signal::BatteryPowerW, o.battery_power_w);
                set(&mut s, Signal::MotorLossW, o.motor_loss_w);
                set(&mut s, Signal::InverterLossW, o.inverter_loss_w);
                set(&mut s, Signal::BatteryHeatW, o.battery_heat_w);
                set(
                    &mut s,
                    Signal::ThermalPowerW,
                    o.battery_heat_w + o.motor_loss_w + o.inverter_loss_w,
                );
                set(&mut s, Signal::CoolingSpeedMps, o.cooling_speed_mps);
                set(&mut s, Signal::SocRatePerS, (o.soc - soc0) / dt_s);
                set(
                    &mut s,
                    Signal::BatteryTempRateCPerS,
                    (o.battery_temp_c - t0[0]) / dt_s,
                );
                set(
                    &mut s,
                    Signal::MotorTempRateCPerS,
                    (o.motor_temp_c - t0[1]) / dt_s,
                );
                set(
                    &mut s,
                    Signal::InverterTempRateCPerS,
                    (o.inverter_temp_c - t0[2]) / dt_s,
                );
                let t = tap.t_s;
                tap.rows.push((t, s));
            }
        }
        PowertrainSample::from(&o)
    }
    fn available_energy_kwh(&self, power_w: f64) -> f64 {
        self.inner.available_energy_kwh(power_w)
    }
    fn limits(&self) -> Vec<(String, f64)> {
        FixedWingPowertrain::limits(&self.inner)
    }
}

/// Fly each scene with the physics chain and collect its log rows.
pub fn synth_logs(scenes: &[LoadedScene], opts: &SynthOptions) -> Result<SynthLog, SurrogateError> {
    if !(opts.rate_hz.is_finite() && opts.rate_hz > 0.0) {
        return Err(SurrogateError::BadOptions(format!(
            "log rate {} Hz: must be a positive number",
            opts.rate_hz
        )));
    }
    if !(opts.noise.is_finite() && opts.noise >= 0.0) {
        return Err(SurrogateError::BadOptions(format!(
            "noise {}: must be ≥ 0 (a fraction of each column's standard deviation)",
            opts.noise
        )));
    }
    let mut log = SynthLog {
        noise: opts.noise,
        noise_seed: opts.noise_seed,
        ..Default::default()
    };
    for (k, loaded) in scenes.iter().enumerate() {
        let tap = Arc::new(Mutex::new(Tap::default()));
        let tap2 = tap.clone();
        let rate = opts.rate_hz;
        let fail = |e: crate::vehicle::BuildError| SurrogateError::Csv {
            file: loaded.path.display().to_string(),
            message: e.to_string(),
        };
        let asset_path = loaded.resolve(&loaded.scene.aircraft.asset);
        let mut sim =
            crate::vehicle::fixed_wing::build_with(loaded, &asset_path, move |_, _, chain| {
                Ok(Box::new(LoggingChain {
                    inner: chain,
                    window: ChargeWindow::default(),
                    tap: tap2,
                }))
            })
            .map_err(fail)?;
        {
            let dt = crate::runner::Simulation::dt_s(&sim);
            let mut t = tap.lock().unwrap_or_else(|p| p.into_inner());
            t.every = ((1.0 / rate) / dt).round().max(1.0) as u64;
        }
        let report = crate::runner::run(&mut sim, None, None);
        if matches!(
            report.outcome,
            Outcome::Diverged { .. } | Outcome::Untrimmable { .. }
        ) {
            return Err(SurrogateError::Csv {
                file: loaded.path.display().to_string(),
                message: format!("the physics run failed: {}", report.outcome.describe()),
            });
        }
        let rows = std::mem::take(&mut tap.lock().unwrap_or_else(|p| p.into_inner()).rows);
        for (t, r) in rows {
            log.t_s.push(t);
            log.flight.push(k);
            log.rows.push(r);
        }
        log.flights.push(format!(
            "flight {k}: {} ({}), {}",
            loaded.scene.name,
            loaded.path.display(),
            report.outcome.describe()
        ));
    }
    if opts.noise > 0.0 {
        add_noise(&mut log, opts.noise, opts.noise_seed);
    }
    Ok(log)
}

/// Gaussian noise (Box–Muller on a seeded ChaCha stream), σ = `noise` × column standard deviation.
fn add_noise(log: &mut SynthLog, noise: f64, seed: u64) {
    let n = log.rows.len();
    if n < 2 {
        return;
    }
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    let sigma: Vec<f64> = Signal::ALL
        .iter()
        .map(|s| {
            let m = log.rows.iter().map(|r| r.get(*s)).sum::<f64>() / n as f64;
            let var = log
                .rows
                .iter()
                .map(|r| (r.get(*s) - m).powi(2))
                .sum::<f64>()
                / n as f64;
            noise * var.sqrt()
        })
        .collect();
    for r in &mut log.rows {
        for (k, s) in Signal::ALL.iter().enumerate() {
            let u1: f64 = 1.0 - rng.random::<f64>(); // (0, 1]
            let u2: f64 = rng.random::<f64>();
            let g = (-2.0 * u1.ln()).sqrt() * (2.0 * std::f64::consts::PI * u2).cos();
            r.set(*s, r.get(*s) + sigma[k] * g);
        }
    }
}

impl SynthLog {
    /// CSV text: the synthetic marker and provenance as comments, a header row, one row per
    /// sample (`t_s`, `flight`, `synthetic`, then every signal).
    pub fn to_csv(&self) -> String {
        let mut out = String::new();
        out.push_str(&format!(
            "# {} flight log: generated by voltwake from the physics models (not flight-test data)\n",
            super::SYNTHETIC_MARKER
        ));
        for f in &self.flights {
            out.push_str(&format!("# {f}\n"));
        }
        if self.noise > 0.0 {
            out.push_str(&format!(
                "# sensor noise: Gaussian, sigma = {} x column standard deviation, seed {}\n",
                self.noise, self.noise_seed
            ));
        } else {
            out.push_str("# sensor noise: none\n");
        }
        for s in Signal::ALL {
            out.push_str(&format!("# {}: {}\n", s.name(), s.description()));
        }
        let names: Vec<&str> = Signal::ALL.iter().map(|s| s.name()).collect();
        out.push_str(&format!("t_s,flight,synthetic,{}\n", names.join(",")));
        for ((t, f), r) in self.t_s.iter().zip(&self.flight).zip(&self.rows) {
            out.push_str(&format!("{t},{f},1"));
            for v in r.0 {
                out.push(',');
                out.push_str(&format!("{v}"));
            }
            out.push('\n');
        }
        out
    }

    /// Write the CSV atomically.
    pub fn write(&self, path: &Path) -> Result<(), SurrogateError> {
        crate::assets::write_atomic(path, self.to_csv().as_bytes()).map_err(|e| {
            SurrogateError::Csv {
                file: path.display().to_string(),
                message: e.to_string(),
            }
        })
    }
}
