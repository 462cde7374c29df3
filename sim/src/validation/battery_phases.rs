//! Battery-side checks: the %SOC a flight phase uses at a constant battery-side power (the
//! handbook's per-phase table gives the power at the battery, so the battery model alone answers
//! it), and the energy the pack delivers per 100 % SOC (what a BMS logs).
//!
//! The pack is the equivalent-circuit model of the powertrain file ([`EcmBattery`]), stepped at
//! 1 s with the current that delivers the power at its terminals, at a constant temperature
//! (a phase lasts at most 10 min; the pack's temperature rise over a whole flight is a few kelvin,
//! see the thermal section of the report).

use crate::powertrain::battery::BatteryModel;
use crate::powertrain::battery_ecm::EcmBattery;
use crate::powertrain::electric_chain::ElectricChainParams;

/// Step of the phase integration, s.
const DT_S: f64 = 1.0;

fn pack(
    params: &ElectricChainParams,
    soh: f64,
    soc: f64,
    temp_c: f64,
) -> Result<EcmBattery, String> {
    let cell = params
        .battery
        .cell
        .as_ref()
        .ok_or("the powertrain has no cell parameters")?;
    EcmBattery::new(cell, &params.battery.pack(), soh, soc, temp_c).map_err(|e| e.to_string())
}

/// %SOC used by `duration_s` at a constant battery-side power, from `start_soc`.
pub fn soc_used_pct(
    params: &ElectricChainParams,
    soh: f64,
    battery_power_w: f64,
    duration_s: f64,
    start_soc: f64,
    temp_c: f64,
) -> Result<f64, String> {
    let mut b = pack(params, soh, start_soc, temp_c)?;
    let mut t = 0.0;
    while t < duration_s - 1e-9 {
        let dt = DT_S.min(duration_s - t);
        let i = b.current_for_power(battery_power_w).ok_or_else(|| {
            format!(
                "the pack cannot deliver {:.1} kW at SOC {:.1} % (SOH {soh:.2})",
                battery_power_w / 1000.0,
                b.soc() * 100.0
            )
        })?;
        b.step_current(i, dt);
        t += dt;
    }
    Ok((start_soc - b.soc()) * 100.0)
}

/// Energy delivered at the terminals per 100 % SOC when discharging at a constant power from
/// full to `end_soc`, kWh (what a BMS's energy-per-SOC figure measures).
pub fn energy_per_100pct_soc_kwh(
    params: &ElectricChainParams,
    soh: f64,
    battery_power_w: f64,
    end_soc: f64,
    temp_c: f64,
) -> Result<f64, String> {
    let mut b = pack(params, soh, 1.0, temp_c)?;
    let mut e_j = 0.0;
    while b.soc() > end_soc {
        let i = b
            .current_for_power(battery_power_w)
            .ok_or_else(|| format!("cut-off reached at SOC {:.1} %", b.soc() * 100.0))?;
        b.step_current(i, DT_S);
        e_j += battery_power_w * DT_S;
    }
    Ok(e_j / 3.6e6 / (1.0 - b.soc()))
}

/// Time from full to cut-off at a constant battery-side power, s.
pub fn endurance_to_cutoff_s(
    params: &ElectricChainParams,
    soh: f64,
    battery_power_w: f64,
    temp_c: f64,
) -> Result<f64, String> {
    let mut b = pack(params, soh, 1.0, temp_c)?;
    let mut t = 0.0;
    while let Some(i) = b.current_for_power(battery_power_w) {
        if b.terminal_voltage_v(i) < b.cutoff_voltage_v() || t > 86_400.0 {
            break;
        }
        b.step_current(i, DT_S);
        t += DT_S;
    }
    Ok(t)
}
