//! Tests and calibration of the Velis electric chain against the public data of SPEC §2.
//!
//! Calibration drag: the SPEC parabolic polar `D = q·S·(CD0 + K·CL²)`, `CL = W/(q·S)`, with
//! MTOW 600 kg, S = 9.51 m², CD0 = 0.028, K = 0.07 (level flight, thrust = drag, no thrust
//! inclination).

use super::*;
use crate::atmosphere::{Atmosphere, tas_from_cas};
use crate::units::{G0_MPS2, kt_to_mps};
use std::f64::consts::PI;
use std::path::PathBuf;
use std::time::Instant;

const MTOW_KG: f64 = 600.0;
const S_M2: f64 = 9.51;
const CD0: f64 = 0.028;
const K_IND: f64 = 0.07;

fn velis_path() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("..")
        .join(VELIS_POWERTRAIN_ASSET)
}

fn velis_params() -> ElectricChainParams {
    ElectricChainParams::load(&velis_path()).unwrap()
}

fn velis(ambient_c: f64, soc: f64, soh: f64) -> ElectricChain {
    ElectricChain::new(
        &velis_params(),
        &ChainInit::from_ambient(ambient_c, soc, soh),
    )
    .unwrap()
}

/// Level-flight drag from the SPEC polar at a true airspeed, N.
fn drag_n(tas_mps: f64, rho: f64) -> f64 {
    let q = 0.5 * rho * tas_mps * tas_mps;
    let cl = MTOW_KG * G0_MPS2 / (q * S_M2);
    q * S_M2 * (CD0 + K_IND * cl * cl)
}

/// One level-flight point at a calibrated airspeed and altitude: the chain output after one
/// short step (state essentially unchanged).
fn level_point(chain: &ElectricChain, kcas: f64, alt_m: f64) -> (ChainOutput, f64) {
    let air = Atmosphere::isa().at(alt_m);
    let tas = tas_from_cas(kt_to_mps(kcas), &air);
    let thr = chain
        .throttle_for_thrust(drag_n(tas, air.density_kg_m3), tas, air.density_kg_m3)
        .unwrap();
    let mut c = chain.clone();
    (c.step(thr, tas, &air, 1e-3), tas)
}

#[test]
fn velis_asset_loads_and_rejects_bad_files() {
    let p = velis_params();
    assert_eq!(p.battery.cells_series, 96);
    assert!(p.battery.cell.as_ref().unwrap().name.contains("35E"));
    let cell_abs = velis_path()
        .parent()
        .unwrap()
        .join("../../components/cells/samsung_inr18650_35e.toml");
    let original = std::fs::read_to_string(velis_path()).unwrap();
    let text = original.replace(
        "\"../../components/cells/samsung_inr18650_35e.toml\"",
        &format!("{:?}", cell_abs.display().to_string()),
    );
    assert_ne!(text, original);
    let dir = tempfile::tempdir().unwrap();
    let write = |name: &str, body: &str| {
        let f = dir.path().join(name);
        std::fs::write(&f, body).unwrap();
        f
    };
    // unknown field → file, line, field
    let bad = write(
        "a.toml",
        &text.replace("[motor]\n", "[motor]\ntorque_limt_nm = 1.0\n"),
    );
    let e = ElectricChainParams::load(&bad).unwrap_err().to_string();
    assert!(e.contains("a.toml") && e.contains("torque_limt_nm"), "{e}");
    // invalid value → file and field
    let bad = write(
        "b.toml",
        &text.replace("cells_series = 96", "cells_series = 0"),
    );
    let e = ElectricChainParams::load(&bad).unwrap_err().to_string();
    assert!(e.contains("b.toml") && e.contains("cells_series"), "{e}");
    ElectricChainParams::load(&write("ok.toml", &text)).unwrap();
    // missing cell file (the relative path now points into the temp dir)
    let e = ElectricChainParams::load(&write("c.toml", &original))
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("samsung_inr18650_35e.toml") && e.contains("cannot read"),
        "{e}"
    );
}

/// Calibration 1 (SPEC §2 "cruise 90 KCAS at ≈ 35 kW", corroborated by Australian Flying's
/// "90 KCAS at 35 kW"): electrical power at the battery terminals in level flight at 90 KCAS,
/// MTOW, ISA sea level, new battery at 90 % SOC: 35 kW ± 10 % (an approximate figure; the gated
/// comparison with the POH level-flight table is `voltwake validate-model`). At 5,000 ft the
/// same KCAS needs more (higher TAS).
#[test]
fn calibration_cruise_90_kcas_35_kw() {
    let chain = velis(15.0, 0.9, 1.0);
    let (o, tas) = level_point(&chain, 90.0, 0.0);
    let eta_prop = o.thrust_n * tas / o.shaft_power_w;
    println!(
        "90 KCAS SL: TAS {tas:.2} m/s, thrust {:.0} N, {:.0} rpm, shaft {:.2} kW, motor loss {:.2} kW, \
         inverter loss {:.2} kW, DC {:.2} kW ({:.1} A at {:.1} V), η_prop {eta_prop:.3}",
        o.thrust_n,
        o.rpm,
        o.shaft_power_w / 1e3,
        o.motor_loss_w / 1e3,
        o.inverter_loss_w / 1e3,
        o.dc_power_w / 1e3,
        o.battery_current_a,
        o.battery_voltage_v
    );
    assert!(
        (o.dc_power_w - 35e3).abs() < 0.10 * 35e3,
        "{} W",
        o.dc_power_w
    );
    assert!(eta_prop > 0.7 && eta_prop <= 0.88, "{eta_prop}");
    let (o5, _) = level_point(&chain, 90.0, crate::units::ft_to_m(5000.0));
    println!(
        "90 KCAS 5000 ft: shaft {:.2} kW, DC {:.2} kW, {:.0} rpm",
        o5.shaft_power_w / 1e3,
        o5.dc_power_w / 1e3,
        o5.rpm
    );
    assert!(o5.dc_power_w > o.dc_power_w && o5.dc_power_w < 1.15 * o.dc_power_w);
}

/// Calibration 2: 57.6 kW at 2500 rpm at the 220 N·m take-off torque; maximum continuous (TCDS
/// 49.2 kW at 2350 rpm) in the 75 KIAS best-climb at SL, where the rated speed binds first. (SPEC's 1300 N equivalent static thrust is a
/// study figure the handbook-fitted propeller does not reproduce: shown, not gated, by
/// `voltwake validate-model`.)
#[test]
fn calibration_takeoff_and_max_continuous() {
    let chain = velis(15.0, 1.0, 1.0);
    let rho = Atmosphere::isa().at(0.0).density_kg_m3;
    // Static: torque-limited at 220 N·m.
    let s = chain.shaft_point(1.0, 0.0, rho);
    println!(
        "static, throttle 1: {:.0} N, {:.1} N·m, {:.0} rpm, {:.2} kW",
        s.thrust_n,
        s.torque_nm,
        s.omega_rad_s * 30.0 / PI,
        s.shaft_power_w / 1e3
    );
    assert!(s.thrust_n > 1000.0, "{} N", s.thrust_n);
    // Either the 220 N·m limit or the 2,500-rpm speed limit binds (the handbook-fitted fixed-pitch
    // propeller is light at J = 0: it reaches 2,500 rpm on less than 220 N·m).
    let at_torque_limit = (s.torque_nm - 220.0).abs() < 1e-9;
    let at_speed_limit = (s.omega_rad_s - 2500.0 * PI / 30.0).abs() < 1e-6 * 2500.0 * PI / 30.0;
    assert!(s.torque_nm <= 220.0 + 1e-9 && (at_torque_limit || at_speed_limit));
    // The airspeed at which 220 N·m turns the propeller at 2500 rpm (bisection).
    let w_to = 2500.0 * PI / 30.0;
    let (mut lo, mut hi) = (0.0, 80.0);
    for _ in 0..60 {
        let m = 0.5 * (lo + hi);
        if chain.propeller().omega_for_torque(220.0, m, rho) < w_to {
            lo = m;
        } else {
            hi = m;
        }
    }
    let s = chain.shaft_point(1.0, lo, rho);
    println!(
        "take-off power reached at {:.1} m/s ({:.0} KTAS): {:.3} kW at {:.1} rpm, {:.1} N·m, thrust {:.0} N",
        lo,
        lo / kt_to_mps(1.0),
        s.shaft_power_w / 1e3,
        s.omega_rad_s * 30.0 / PI,
        s.torque_nm,
        s.thrust_n
    );
    assert!((s.shaft_power_w - 57_600.0).abs() < 50.0);
    assert!((s.omega_rad_s - w_to).abs() < 1e-3 * w_to);
    assert!((25.0..55.0).contains(&lo), "{lo} m/s");
    // Faster: the fixed-pitch propeller unloads (CP falls with J) and the 2,500-rpm limit holds
    // it there, so the shaft power falls below the take-off rating.
    let s = chain.shaft_point(1.0, 55.0, rho);
    assert!((s.omega_rad_s - w_to).abs() < 1e-6 * w_to);
    assert!(s.shaft_power_w < 57_600.0 && s.torque_nm < 220.0);
    // Maximum continuous in the 75 KIAS climb.
    let tas = tas_from_cas(kt_to_mps(75.0), &Atmosphere::isa().at(0.0));
    let thr = chain.throttle_for_setting(PowerSettingKind::MaxContinuous, tas, rho);
    let s = chain.shaft_point(thr, tas, rho);
    let rpm = s.omega_rad_s * 30.0 / PI;
    println!(
        "MCP at 75 KIAS SL: throttle {thr:.3}, {:.2} kW at {rpm:.0} rpm, {:.1} N·m, thrust {:.0} N",
        s.shaft_power_w / 1e3,
        s.torque_nm,
        s.thrust_n
    );
    // Power, torque or the rated 2,350 rpm binds: the fitted fixed-pitch propeller reaches the
    // rated speed at 75 KIAS a little below 49.2 kW (≈ 48 kW).
    assert!(s.shaft_power_w <= 49_200.0 * (1.0 + 1e-9));
    let at_power_limit = (s.shaft_power_w - 49_200.0).abs() < 0.01 * 49_200.0;
    let at_rated_speed = (rpm - 2350.0).abs() < 0.5;
    assert!(at_power_limit || at_rated_speed, "{rpm} rpm");
    assert!(s.shaft_power_w > 0.95 * 49_200.0);
    assert!((rpm - 2350.0).abs() < 25.0);
    assert_eq!(
        chain.throttle_for_setting(PowerSettingKind::TakeOff, tas, rho),
        1.0
    );
}

/// Calibration 3 (SPEC "endurance ≈ 50 min plus VFR reserve"; minimum landing SOC 30 %).
/// Definition: level flight at the airspeed of minimum battery power (searched, ISA SL, MTOW,
/// new battery at 100 % SOC and 15 °C), from 100 % SOC (a) to the cut-off (end of usable
/// energy), (b) to the 30 % landing minimum. Published: 50 min + 10 min VFR reserve ≈ 60 min
/// to empty. Tolerance: (a) within 40–65 min. The delivered energy is the usable energy
/// (SPEC: 2 × 11.0 kWh = 22.0 kWh, ± 10 %), and the closed-form available energy at the
/// start predicts the simulated endurance within 15 % (below it: see the comment).
#[test]
fn calibration_endurance() {
    let chain = velis(15.0, 1.0, 1.0);
    let air = Atmosphere::isa().at(0.0);
    let rho = air.density_kg_m3;
    let dc_power = |v: f64| {
        let thr = chain.throttle_for_thrust(drag_n(v, rho), v, rho).unwrap();
        let mut c = chain.clone();
        (c.step(thr, v, &air, 1e-3).dc_power_w, thr)
    };
    let (mut v_best, mut p_best) = (0.0, f64::INFINITY);
    let mut v = 25.0;
    while v <= 45.0 {
        let (p, _) = dc_power(v);
        if p < p_best {
            (v_best, p_best) = (v, p);
        }
        v += 0.25;
    }
    let (_, thr) = dc_power(v_best);
    let predicted_h = chain.available_energy_kwh(p_best) * 1e3 / p_best;
    let mut c = chain.clone();
    let (mut t, dt, mut t30, mut e_j) = (0.0, 1.0, None, 0.0);
    let mut last = c.step(thr, v_best, &air, 0.0);
    while last.supply == SupplyStatus::Normal && t < 4.0 * 3600.0 {
        last = c.step(thr, v_best, &air, dt);
        if last.supply == SupplyStatus::Normal {
            e_j += last.dc_power_w * dt;
        }
        t += dt;
        if t30.is_none() && last.soc <= 0.30 {
            t30 = Some(t);
        }
    }
    let t30 = t30.unwrap_or(f64::NAN) / 60.0;
    println!(
        "endurance at {v_best:.2} m/s ({:.1} KEAS), {:.2} kW DC: to cut-off {:.1} min \
         (closed-form prediction {:.1} min), to 30 % SOC {t30:.1} min; delivered {:.2} kWh; \
         end: SOC {:.3}, battery {:.1} °C, motor {:.1} °C, inverter {:.1} °C",
        v_best / kt_to_mps(1.0),
        p_best / 1e3,
        t / 60.0,
        predicted_h * 60.0,
        e_j / 3.6e6,
        last.soc,
        last.battery_temp_c,
        last.motor_temp_c,
        last.inverter_temp_c
    );
    assert!((40.0..65.0).contains(&(t / 60.0)), "{} min", t / 60.0);
    // The pack delivers to cut-off at most what the BMS logs per 100 % SOC (new pack) and, the
    // cut-off leaving a few per cent, at least 85 % of it (reference_performance.toml [battery]).
    let reference = crate::validation::reference::FixedWingReference::load(
        &std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../assets/aircraft/velis_electro/reference_performance.toml"),
    )
    .unwrap();
    let e_bms = reference.battery.energy_per_100pct_soc[0].energy_kwh;
    let e_kwh = e_j / 3.6e6;
    assert!(
        e_kwh > 0.85 * e_bms && e_kwh < 1.02 * e_bms,
        "{e_kwh} kWh vs {e_bms} kWh"
    );
    // The closed form holds the present (15 °C) temperature; the pack warms in flight and its
    // resistance falls (Arrhenius), so the flight lasts longer than predicted at take-off.
    assert!(predicted_h * 3600.0 < t && predicted_h * 3600.0 > 0.85 * t);
    assert!(t30 > 20.0 && t30 < t / 60.0);
}

/// Conservation: in every step, battery terminal power V·I equals shaft power + motor loss +
/// inverter loss (to 1e-9), over a varied profile including overload and windmilling.
#[test]
fn energy_balance_closes_every_step() {
    let mut c = velis(20.0, 0.6, 0.85);
    let atm = Atmosphere::isa();
    let (mut e_batt, mut e_parts) = (0.0, 0.0);
    for k in 0..3000 {
        let thr = match k % 7 {
            0 => 0.0,
            1 => 1.0,
            _ => (k as f64 * 0.37).sin().abs(),
        };
        let tas = 10.0 + 45.0 * ((k as f64) * 0.013).cos().abs();
        let air = atm.at(3000.0 * ((k as f64) * 0.002).sin().abs());
        let o = c.step(thr, tas, &air, 0.5);
        let p_batt = o.battery_voltage_v * o.battery_current_a;
        let p_parts = o.shaft_power_w + o.motor_loss_w + o.inverter_loss_w;
        assert!(
            (p_batt - p_parts).abs() <= 1e-9 * p_parts.abs().max(1.0),
            "k={k}"
        );
        assert!((o.dc_power_w - p_parts).abs() <= 1e-9 * p_parts.abs().max(1.0));
        e_batt += p_batt * 0.5;
        e_parts += p_parts * 0.5;
    }
    assert!((e_batt - e_parts).abs() <= 1e-9 * e_parts);
}

/// A weak battery (low SOC, cold, aged) cannot deliver full throttle: the chain reduces the
/// torque to what the battery gives at its cut-off voltage, says so, and shaft_point (pure)
/// agrees with step. An empty battery gives nothing, never NaN.
#[test]
fn battery_limits_and_overload_never_nan() {
    let mut init = ChainInit::from_ambient(-20.0, 0.12, 0.7);
    init.battery_temp_c = -20.0;
    let mut c = ElectricChain::new(&velis_params(), &init).unwrap();
    let air = Atmosphere::with_delta(-35.0).at(0.0);
    let sp = c.shaft_point(1.0, 30.0, air.density_kg_m3);
    let o = c.step(1.0, 30.0, &air, 0.1);
    assert_eq!(o.supply, SupplyStatus::PowerLimited);
    assert!(o.throttle_applied < 1.0 && o.throttle_applied > 0.0);
    assert!((sp.torque_nm - o.torque_nm).abs() < 1e-12);
    assert!(
        o.battery_voltage_v >= 288.0 - 1e-6,
        "{}",
        o.battery_voltage_v
    );
    // run it flat
    let mut last = o;
    for _ in 0..20_000 {
        last = c.step(1.0, 30.0, &air, 1.0);
        if last.supply == SupplyStatus::Depleted {
            break;
        }
    }
    assert_eq!(last.supply, SupplyStatus::Depleted);
    assert_eq!(last.battery_current_a, 0.0);
    assert_eq!(c.available_energy_kwh(10e3), 0.0);
    let weird = [
        (f64::NAN, 30.0, 1.0),
        (5.0, f64::INFINITY, 0.1),
        (-1.0, -5.0, f64::NAN),
        (0.7, 1e4, 1e-3),
    ];
    let mut c = velis(15.0, 0.5, 1.0);
    for (thr, tas, dt) in weird {
        let o = c.step(thr, tas, &Atmosphere::isa().at(0.0), dt);
        let v = [
            o.thrust_n,
            o.torque_nm,
            o.rpm,
            o.shaft_power_w,
            o.dc_power_w,
            o.battery_current_a,
            o.battery_voltage_v,
            o.soc,
            o.battery_temp_c,
            o.motor_temp_c,
            o.inverter_temp_c,
        ];
        assert!(v.iter().all(|x| x.is_finite()), "{thr} {tas} {dt}: {o:?}");
        let s = c.shaft_point(thr, tas, 0.0);
        assert!(s.thrust_n.is_finite() && s.omega_rad_s.is_finite());
        assert!(c.available_energy_kwh(f64::NAN).is_finite());
    }
}

/// Limits, initial temperatures (SPEC defaults) and the take-off timer.
#[test]
fn limits_initial_state_and_takeoff_timer() {
    let mut c = velis(30.0, 1.0, 1.0);
    let l = c.limits();
    let names: Vec<_> = l.iter().map(|x| x.component).collect();
    assert_eq!(names, ["battery", "motor", "inverter"]);
    assert_eq!(
        l.iter().map(|x| x.limit_c).collect::<Vec<_>>(),
        [60.0, 120.0, 100.0]
    );
    assert_eq!(
        (c.battery_temp_c(), c.motor_temp_c(), c.inverter_temp_c()),
        (30.0, 40.0, 35.0)
    );
    let air = Atmosphere::with_delta(15.0).at(0.0);
    let mut o = c.step(1.0, 40.0, &air, 1.0);
    for _ in 0..89 {
        o = c.step(1.0, 40.0, &air, 1.0);
    }
    assert!((o.above_max_continuous_s - 90.0).abs() < 1e-9);
    let o = c.step(0.3, 40.0, &air, 1.0);
    assert_eq!(o.above_max_continuous_s, 0.0);
}

/// Thermal design checks of the assumed cooling sizes (not published for the Velis): at
/// maximum continuous power in a 75 KIAS sea-level climb on an ISA+25 day, 20 minutes from the
/// SPEC initial temperatures, the inverter stays below its 100 °C rating; the passively cooled
/// motor approaches its 120 °C limit (SPEC's limit-exceedance scenarios need it to be able to).
#[test]
fn hot_day_climb_temperatures() {
    let mut c = velis(40.0, 1.0, 1.0);
    let air = Atmosphere::with_delta(25.0).at(0.0);
    let tas = tas_from_cas(kt_to_mps(75.0), &air);
    let thr = c.throttle_for_setting(PowerSettingKind::MaxContinuous, tas, air.density_kg_m3);
    let mut o = c.step(thr, tas, &air, 0.0);
    let mut max_inv: f64 = 0.0;
    for _ in 0..1200 {
        o = c.step(thr, tas, &air, 1.0);
        max_inv = max_inv.max(o.inverter_temp_c);
    }
    println!(
        "MCP climb ISA+25, 20 min: shaft {:.1} kW, motor loss {:.2} kW, inverter loss {:.2} kW, \
         battery heat {:.2} kW; battery {:.1} °C, motor {:.1} °C, inverter {:.1} °C",
        o.shaft_power_w / 1e3,
        o.motor_loss_w / 1e3,
        o.inverter_loss_w / 1e3,
        o.battery_heat_w / 1e3,
        o.battery_temp_c,
        o.motor_temp_c,
        o.inverter_temp_c
    );
    assert!(max_inv < 100.0, "{max_inv}");
    assert!(o.motor_temp_c > 90.0, "{}", o.motor_temp_c);
    assert!(o.battery_temp_c < 60.0);
}

/// Per-call cost (targets: step < 1 µs, available energy < 20 µs). The machine is shared, so
/// each figure is the smallest mean over 100 short batches (a batch fits in one time slice);
/// asserted with a wide margin for CI, the measured figures printed.
#[test]
fn per_call_cost() {
    fn min_batch_ns(batches: usize, per: usize, mut f: impl FnMut(usize) -> f64) -> (f64, f64) {
        let mut best = f64::INFINITY;
        let mut acc = 0.0;
        for b in 0..batches {
            let t0 = Instant::now();
            for k in 0..per {
                acc += f(b * per + k);
            }
            best = best.min(t0.elapsed().as_nanos() as f64 / per as f64);
        }
        (best, acc)
    }
    let mut c = velis(15.0, 1.0, 1.0);
    let air = Atmosphere::isa().at(1000.0);
    let (step_ns, a1) = min_batch_ns(100, 1000, |k| {
        let thr = 0.3 + 0.4 * ((k % 100) as f64 / 100.0);
        c.step(thr, 45.0, &air, 0.01).dc_power_w
    });
    let c = velis(15.0, 1.0, 1.0);
    let (sp_ns, a2) = min_batch_ns(100, 1000, |k| {
        c.shaft_point(0.2 + (k % 50) as f64 / 100.0, 45.0, 1.1)
            .thrust_n
    });
    let (prop_ns, a3) = min_batch_ns(100, 1000, |k| {
        c.propeller()
            .omega_for_torque(50.0 + (k % 100) as f64, 45.0, 1.1)
    });
    let (ae_ns, a4) = min_batch_ns(100, 20, |k| c.available_energy_kwh(20e3 + k as f64));
    println!(
        "per call: step {step_ns:.0} ns, shaft_point {sp_ns:.0} ns, omega_for_torque {prop_ns:.1} ns, \
         available_energy {ae_ns:.0} ns"
    );
    assert!((a1 + a2 + a3 + a4).is_finite());
    assert!(step_ns < 5_000.0 && sp_ns < 5_000.0);
    assert!(prop_ns < 500.0);
    assert!(ae_ns < 100_000.0);
}
