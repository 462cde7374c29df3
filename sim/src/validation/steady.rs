//! Steady-state performance of the fixed-wing model at a flight condition, flown with the full
//! model: the trimmed 6-DoF airframe ([`crate::trim`]) with the complete electric chain
//! (propeller, motor, inverter, battery at a stated state) as its propulsion. Used by the
//! validation against handbook tables and by the calibration fit.
//!
//! - climb at a battery-side power and airspeed: throttle from the chain (capped by the motor's
//!   maximum-continuous envelope, its rated speed included), flight-path angle from the trim;
//! - level flight at a battery-side power: the calibrated airspeed on the front side of the
//!   power curve at which the trimmed level flight draws that power;
//! - power-off glide: the trimmed glide at zero throttle (propeller windmilling) and its
//!   lift-to-drag ratio `−1/tan γ`; the best-glide speed maximises it.

use crate::airframe::fixed_wing::AirframeParams;
use crate::atmosphere::{AirState, cas_from_tas, tas_from_cas};
use crate::powertrain::electric_chain::{
    ChainInit, ChainOutput, ElectricChain, ElectricChainParams, PowerSettingKind,
};
use crate::rigid_body::MassProperties;
use crate::trim::{FixedWingPlant, Lateral, Longitudinal, TrimError, TrimPoint, TrimRequest, trim};
use crate::units::{G0_MPS2, kt_to_mps, mps_to_kt};

/// Battery state of the steady checks: mid-flight charge (between full and the 30 % landing
/// reserve) at full health.
pub const STEADY_BATTERY_SOC: f64 = 0.65;
/// Pack temperature of the steady checks, °C: the liquid-cooled packs sit inside the fuselage
/// and stay near their ground temperature in flight (public BMS data: +3 °C median per flight),
/// not at the outside air temperature aloft (−24 °C at 12,000 ft on an ISA−15 day). Motor and
/// inverter start at the SPEC defaults for the outside air.
pub const STEADY_BATTERY_TEMP_C: f64 = 20.0;

/// The aircraft for steady-state checks.
#[derive(Debug, Clone)]
pub struct SteadyModel {
    pub airframe: AirframeParams,
    pub chain_params: ElectricChainParams,
    pub mass_kg: f64,
}

/// A trimmed steady point with the chain's operating point.
#[derive(Debug, Clone, Copy)]
pub struct SteadyPoint {
    pub cas_mps: f64,
    pub tas_mps: f64,
    /// Rate of climb relative to the air, m/s (negative descending).
    pub climb_rate_mps: f64,
    pub gamma_rad: f64,
    pub trim: TrimPoint,
    pub chain: ChainOutput,
}

impl SteadyPoint {
    pub fn kcas(&self) -> f64 {
        mps_to_kt(self.cas_mps)
    }
    /// Lift-to-drag ratio of a glide, `−1/tan γ` (infinite in level flight).
    pub fn glide_ratio(&self) -> f64 {
        -1.0 / self.gamma_rad.tan()
    }
}

impl SteadyModel {
    pub fn new(airframe: AirframeParams, chain_params: ElectricChainParams, mass_kg: f64) -> Self {
        Self {
            airframe,
            chain_params,
            mass_kg,
        }
    }

    fn mass(&self) -> MassProperties {
        let m = &self.airframe.mass;
        let k = self.mass_kg / m.mass_kg;
        MassProperties::new(
            self.mass_kg,
            m.ixx_kg_m2 * k,
            m.iyy_kg_m2 * k,
            m.izz_kg_m2 * k,
            m.ixz_kg_m2 * k,
        )
    }

    /// The chain at the steady-check battery state in this air.
    pub fn chain(&self, air: &AirState) -> Result<ElectricChain, String> {
        let mut init = ChainInit::from_ambient(air.temp_c(), STEADY_BATTERY_SOC, 1.0);
        init.battery_temp_c = STEADY_BATTERY_TEMP_C;
        ElectricChain::new(&self.chain_params, &init).map_err(|e| e.to_string())
    }

    fn trim_with(
        &self,
        chain: &ElectricChain,
        tas_mps: f64,
        air: &AirState,
        longitudinal: Longitudinal,
        throttle_max: f64,
    ) -> Result<SteadyPoint, TrimError> {
        let mass = self.mass();
        let plant = FixedWingPlant {
            airframe: &self.airframe,
            mass: &mass,
            propulsion: chain,
            gravity_mps2: G0_MPS2,
        };
        let req = TrimRequest {
            tas_mps,
            rho_kg_m3: air.density_kg_m3,
            heading_rad: 0.0,
            longitudinal,
            lateral: Lateral::Straight,
            throttle_max,
        };
        let tp = trim(&plant, &req)?;
        let out = chain.operating_point(tp.controls.throttle, tas_mps, air.density_kg_m3);
        Ok(SteadyPoint {
            cas_mps: cas_from_tas(tas_mps, air),
            tas_mps,
            climb_rate_mps: tas_mps * tp.gamma_rad.sin(),
            gamma_rad: tp.gamma_rad,
            trim: tp,
            chain: out,
        })
    }

    /// Steady climb at a calibrated airspeed with the battery delivering `battery_power_w`
    /// (or less where the maximum-continuous envelope caps it first).
    pub fn climb(
        &self,
        cas_mps: f64,
        battery_power_w: f64,
        air: &AirState,
    ) -> Result<SteadyPoint, String> {
        let chain = self.chain(air)?;
        let tas = tas_from_cas(cas_mps, air);
        let rho = air.density_kg_m3;
        let thr = chain
            .throttle_for_battery_power(battery_power_w, tas, rho)
            .min(chain.throttle_for_setting(PowerSettingKind::MaxContinuous, tas, rho));
        self.trim_with(
            &chain,
            tas,
            air,
            Longitudinal::Throttle { throttle: thr },
            thr,
        )
        .map_err(|e| e.to_string())
    }

    /// Trimmed level flight at a calibrated airspeed (any throttle up to take-off).
    pub fn level_at(&self, cas_mps: f64, air: &AirState) -> Result<SteadyPoint, String> {
        let chain = self.chain(air)?;
        let tas = tas_from_cas(cas_mps, air);
        self.trim_with(
            &chain,
            tas,
            air,
            Longitudinal::FlightPath { gamma_rad: 0.0 },
            1.0,
        )
        .map_err(|e| e.to_string())
    }

    /// Level flight at a battery-side power, solved by the secant method from a guess (a few
    /// trims); falls back to [`SteadyModel::level_for_power`] when it does not settle on the
    /// front side of the power curve.
    pub fn level_for_power_near(
        &self,
        battery_power_w: f64,
        air: &AirState,
        guess_kcas: f64,
    ) -> Result<SteadyPoint, String> {
        let power = |kt: f64| {
            self.level_at(kt_to_mps(kt), air)
                .map(|p| p.chain.battery_power_w - battery_power_w)
        };
        let (mut x0, mut x1) = (guess_kcas, guess_kcas + 3.0);
        if let (Ok(mut f0), Ok(mut f1)) = (power(x0), power(x1)) {
            for _ in 0..10 {
                // Front side only: power rising with speed.
                if (f1 - f0) / (x1 - x0) <= 0.0 {
                    break;
                }
                let x2 = (x1 - f1 * (x1 - x0) / (f1 - f0)).clamp(40.0, 160.0);
                (x0, f0) = (x1, f1);
                x1 = x2;
                match power(x1) {
                    Ok(f) => f1 = f,
                    Err(_) => break,
                }
                if (x1 - x0).abs() < 0.02 {
                    let rising = power(x1 + 1.0).is_ok_and(|f| f > f1);
                    if rising {
                        return self.level_at(kt_to_mps(x1), air);
                    }
                    break;
                }
            }
        }
        self.level_for_power(battery_power_w, air)
    }

    /// Level flight at a battery-side power: the speed on the front side of the power curve.
    pub fn level_for_power(
        &self,
        battery_power_w: f64,
        air: &AirState,
    ) -> Result<SteadyPoint, String> {
        let power = |kt: f64| {
            self.level_at(kt_to_mps(kt), air)
                .map(|p| p.chain.battery_power_w)
        };
        // Minimum-power speed on a 5-kt scan, then bisection above it.
        let mut best = (f64::INFINITY, 0.0);
        let mut kt = 50.0;
        let mut top = None;
        while kt <= 140.0 {
            match power(kt) {
                Ok(p) => {
                    if p < best.0 {
                        best = (p, kt);
                    }
                    if p > battery_power_w && best.0 < battery_power_w {
                        top = Some(kt);
                        break;
                    }
                }
                Err(_) if best.0 < battery_power_w => {
                    top = Some(kt);
                    break;
                }
                Err(_) => {}
            }
            kt += 5.0;
        }
        if best.0 > battery_power_w {
            return Err(format!(
                "level flight needs at least {:.1} kW (at {:.0} KCAS), more than {:.1} kW",
                best.0 / 1000.0,
                best.1,
                battery_power_w / 1000.0
            ));
        }
        let Some(top) = top else {
            return Err(format!(
                "{:.1} kW holds level flight above 140 KCAS: outside the checked range",
                battery_power_w / 1000.0
            ));
        };
        let (mut lo, mut hi) = ((top - 5.0f64).max(best.1), top);
        for _ in 0..14 {
            let m = 0.5 * (lo + hi);
            match power(m) {
                Ok(p) if p < battery_power_w => lo = m,
                _ => hi = m,
            }
        }
        self.level_at(kt_to_mps(0.5 * (lo + hi)), air)
    }

    /// Power-off glide at a calibrated airspeed (zero throttle: the propeller windmills).
    pub fn glide(&self, cas_mps: f64, air: &AirState) -> Result<SteadyPoint, String> {
        let chain = self.chain(air)?;
        let tas = tas_from_cas(cas_mps, air);
        self.trim_with(
            &chain,
            tas,
            air,
            Longitudinal::Throttle { throttle: 0.0 },
            0.0,
        )
        .map_err(|e| e.to_string())
    }

    /// The best-glide speed and its glide ratio (golden-section search, 45–110 KCAS).
    pub fn best_glide(&self, air: &AirState) -> Result<SteadyPoint, String> {
        let ratio = |kt: f64| {
            self.glide(kt_to_mps(kt), air)
                .map(|p| p.glide_ratio())
                .unwrap_or(0.0)
        };
        let g = 0.5 * (5f64.sqrt() - 1.0);
        let (mut a, mut b) = (45.0, 110.0);
        let mut c = b - g * (b - a);
        let mut d = a + g * (b - a);
        let (mut fc, mut fd) = (ratio(c), ratio(d));
        for _ in 0..30 {
            if fc > fd {
                b = d;
                d = c;
                fd = fc;
                c = b - g * (b - a);
                fc = ratio(c);
            } else {
                a = c;
                c = d;
                fc = fd;
                d = a + g * (b - a);
                fd = ratio(d);
            }
        }
        self.glide(kt_to_mps(0.5 * (a + b)), air)
    }

    /// Efficiency of the chain (shaft power / battery power) at a shaft power and speed, with
    /// the losses: (efficiency, motor loss W, inverter loss W, battery power W).
    pub fn chain_efficiency(
        &self,
        shaft_power_w: f64,
        rpm: f64,
        air: &AirState,
    ) -> Result<(f64, f64, f64, f64), String> {
        let chain = self.chain(air)?;
        let omega = rpm * std::f64::consts::PI / 30.0;
        let (ml, il, pb) = chain
            .electrical_at_shaft(shaft_power_w / omega, omega)
            .ok_or_else(|| format!("the battery cannot deliver {shaft_power_w:.0} W shaft"))?;
        Ok((shaft_power_w / pb, ml, il, pb))
    }
}
