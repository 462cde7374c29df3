//! Fast steady longitudinal performance for the calibration fit: the same airframe coefficients
//! and the same electric chain as [`super::steady`], but the longitudinal equations alone
//! (lift, drag, thrust along the body axis, pitching moment zero with the elevator, no sideslip,
//! no pitch rate) solved by a few fixed-point sweeps instead of the full 9-unknown trim. It is
//! what the Nelder–Mead fit evaluates thousands of times; the validation report always uses the
//! full trim, so any difference between the two shows there.

use super::steady::SteadyModel;
use crate::atmosphere::{AirState, tas_from_cas};
use crate::powertrain::electric_chain::{ElectricChain, PowerSettingKind};
use crate::units::{G0_MPS2, kt_to_mps};

/// A solved steady point: flight-path angle, thrust, battery power, shaft speed.
#[derive(Debug, Clone, Copy)]
pub struct PmPoint {
    pub gamma_rad: f64,
    pub thrust_n: f64,
    pub battery_power_w: f64,
    pub rpm: f64,
}

/// Angle of attack, elevator and drag coefficient for a lift coefficient with the pitching
/// moment trimmed by the elevator (q = 0): CL = CL0 + CLα·α + CLδe·δe, 0 = Cm0 + Cmα·α + Cmδe·δe.
fn trimmed_cd(m: &SteadyModel, cl: f64) -> (f64, f64) {
    let a = &m.airframe.aero;
    let det = a.cl_alpha * a.cm_de - a.cl_de * a.cm_alpha;
    let alpha = ((cl - a.cl0) * a.cm_de + a.cl_de * a.cm0) / det;
    let de = (-a.cl_alpha * a.cm0 - a.cm_alpha * (cl - a.cl0)) / det;
    (alpha, a.cd0 + a.k_induced * cl * cl + a.cd_de * de.abs())
}

/// Flight-path angle at a throttle (thrust from the chain), by fixed-point on γ and α.
fn gamma_at_throttle(
    m: &SteadyModel,
    chain: &ElectricChain,
    throttle: f64,
    tas: f64,
    air: &AirState,
) -> PmPoint {
    let w = m.mass_kg * G0_MPS2;
    let qs = 0.5 * air.density_kg_m3 * tas * tas * m.airframe.geometry.wing_area_m2;
    let s = chain.shaft_point_unlimited(throttle, tas, air.density_kg_m3);
    let (mut gamma, mut alpha) = (0.0f64, 0.0f64);
    for _ in 0..8 {
        let cl = (w * gamma.cos() - s.thrust_n * alpha.sin()) / qs;
        let (a, cd) = trimmed_cd(m, cl);
        alpha = a;
        let sin_g = ((s.thrust_n * alpha.cos() - qs * cd) / w).clamp(-0.99, 0.99);
        gamma = sin_g.asin();
    }
    let o = chain.operating_point(throttle, tas, air.density_kg_m3);
    PmPoint {
        gamma_rad: gamma,
        thrust_n: s.thrust_n,
        battery_power_w: o.battery_power_w,
        rpm: o.rpm,
    }
}

/// Steady climb at a calibrated airspeed and battery-side power (capped as in
/// [`SteadyModel::climb`]): rate of climb m/s and rpm.
pub fn climb(
    m: &SteadyModel,
    cas_mps: f64,
    battery_power_w: f64,
    air: &AirState,
) -> Option<(f64, f64)> {
    let chain = m.chain(air).ok()?;
    let tas = tas_from_cas(cas_mps, air);
    let rho = air.density_kg_m3;
    let thr = chain
        .throttle_for_battery_power(battery_power_w, tas, rho)
        .min(chain.throttle_for_setting(PowerSettingKind::MaxContinuous, tas, rho));
    let p = gamma_at_throttle(m, &chain, thr, tas, air);
    Some((tas * p.gamma_rad.sin(), p.rpm))
}

/// Battery power of level flight at a calibrated airspeed.
fn level_power(
    m: &SteadyModel,
    chain: &ElectricChain,
    cas_mps: f64,
    air: &AirState,
) -> Option<(f64, f64)> {
    let tas = tas_from_cas(cas_mps, air);
    let w = m.mass_kg * G0_MPS2;
    let qs = 0.5 * air.density_kg_m3 * tas * tas * m.airframe.geometry.wing_area_m2;
    let (mut t, mut alpha) = (0.0f64, 0.0f64);
    for _ in 0..8 {
        let cl = (w - t * alpha.sin()) / qs;
        let (a, cd) = trimmed_cd(m, cl);
        alpha = a;
        t = qs * cd / alpha.cos();
    }
    let thr = chain.throttle_for_thrust(t, tas, air.density_kg_m3)?;
    let o = chain.operating_point(thr, tas, air.density_kg_m3);
    Some((o.battery_power_w, o.rpm))
}

/// Level flight at a battery-side power on the front side of the power curve: (KCAS, rpm).
/// A 2-kt scan from 45 KCAS brackets the first crossing above the minimum-power speed, then
/// bisection (as [`SteadyModel::level_for_power`]).
pub fn level_for_power(
    m: &SteadyModel,
    battery_power_w: f64,
    air: &AirState,
) -> Option<(f64, f64)> {
    let chain = m.chain(air).ok()?;
    let f =
        |kt: f64| level_power(m, &chain, kt_to_mps(kt), air).map(|(p, r)| (p - battery_power_w, r));
    let mut below_seen = false;
    let mut prev = 45.0;
    let mut kt = 45.0;
    let mut top = None;
    while kt <= 160.0 {
        match f(kt) {
            Some((d, _)) if d < 0.0 => below_seen = true,
            Some(_) | None if below_seen => {
                top = Some(kt);
                break;
            }
            _ => {}
        }
        prev = kt;
        kt += 2.0;
    }
    let (mut lo, mut hi) = (prev, top?);
    for _ in 0..16 {
        let mid = 0.5 * (lo + hi);
        match f(mid) {
            Some((d, _)) if d < 0.0 => lo = mid,
            _ => hi = mid,
        }
    }
    let v = 0.5 * (lo + hi);
    f(v).map(|(_, rpm)| (v, rpm))
}

/// Power-off glide ratio at a calibrated airspeed.
pub fn glide_ratio(m: &SteadyModel, cas_mps: f64, air: &AirState) -> Option<f64> {
    let chain = m.chain(air).ok()?;
    let tas = tas_from_cas(cas_mps, air);
    let p = gamma_at_throttle(m, &chain, 0.0, tas, air);
    Some(-1.0 / p.gamma_rad.tan())
}
