//! Calibration of a fixed-wing model to its reference file (`voltwake validate-model --fit`):
//! each parameter group is fitted to named rows, in this order, with the full model:
//!
//! 1. the inverter's switching-loss factor to the take-off chain efficiency (the middle of the
//!    band the evidence rows give: TCDS shaft rating over the indicated take-off power);
//! 2. the drag polar (CD0, K) and the propeller's CT(J) and CP(J) (quadratics) to
//!    the climb table, the level-flight table (KCAS gated; rpm weighted lightly, it pins CP) and
//!    the power-off glide ratio; the polar and the propeller are kept physical (CD0 0.015–0.06,
//!    Oswald factor 0.5–0.9, static CP ≥ 0.03, propeller efficiency ≤ 0.88, zero power between J = 0.85 and 1.45,
//!    zero thrust before zero power);
//! 3. the pack: cell capacity to the BMS energy per 100 % SOC, a scale on the cell's resistance
//!    tables and the resistance growth per unit SOH loss to the per-phase %SOC table (band
//!    centres, all simulated rows and SOH columns).
//!
//! Nelder–Mead (argmin) on the weighted squared errors; the result is printed for the asset
//! files (with the rows it was fitted to), not written: the engineer reviews it.

use super::battery_phases::{energy_per_100pct_soc_kwh, soc_used_pct};
use super::point_mass;
use super::reference::FixedWingReference;
use super::report::{PHASE_BATTERY_TEMP_C, PHASE_START_SOC};
use super::steady::SteadyModel;
use crate::atmosphere::Atmosphere;
use crate::powertrain::propeller::Propeller;
use crate::units::{ft_to_m, kt_to_mps, mps_to_fpm};

/// The level-flight table's rpm enters the fit with this weight (rpm per unit cost): it pins
/// CP(J) but is not gated (the handbook's rpm and power columns are not consistent with one
/// fixed-pitch propeller to better than ≈ 10 %).
const RPM_WEIGHT: f64 = 150.0;
/// Weights of a level-flight row and of the glide row against a climb row of the ISA column.
const LEVEL_WEIGHT: f64 = 2.0;
const GLIDE_WEIGHT: f64 = 1.0;
/// Weight of each BMS energy-per-SOC row against one per-phase cell.
const BMS_WEIGHT: f64 = 6.0;
/// Weight of the climb table's off-ISA columns against the ISA column.
const OFF_ISA_WEIGHT: f64 = 0.3;
use argmin::core::{CostFunction, Error as ArgminError, Executor, State};
use argmin::solver::neldermead::NelderMead;

/// One fitted parameter.
#[derive(Debug, Clone)]
pub struct Fitted {
    /// `file section.key`, e.g. `powertrain [propeller] ct`.
    pub parameter: String,
    pub value: String,
    pub fitted_to: String,
}

/// Result of a fit stage: parameters and the cost before and after.
#[derive(Debug, Clone)]
pub struct StageResult {
    pub stage: &'static str,
    pub fitted: Vec<Fitted>,
    pub cost_before: f64,
    pub cost_after: f64,
    pub evaluations: u64,
}

fn nelder_mead<F: Fn(&[f64]) -> f64>(
    f: &F,
    x0: &[f64],
    steps: &[f64],
    iters: u64,
) -> (Vec<f64>, f64, u64) {
    struct P<G>(G);
    impl<G: Fn(&[f64]) -> f64> CostFunction for P<G> {
        type Param = Vec<f64>;
        type Output = f64;
        fn cost(&self, x: &Self::Param) -> Result<f64, ArgminError> {
            Ok((self.0)(x))
        }
    }
    let mut simplex = vec![x0.to_vec()];
    for (i, s) in steps.iter().enumerate() {
        let mut v = x0.to_vec();
        v[i] += s;
        simplex.push(v);
    }
    let Ok(solver) = NelderMead::new(simplex).with_sd_tolerance(1e-7) else {
        return (x0.to_vec(), f(x0), 0);
    };
    match Executor::new(P(f), solver)
        .configure(|s| s.max_iters(iters))
        .run()
    {
        Ok(r) => {
            let st = r.state();
            let x = st.get_best_param().cloned().unwrap_or_else(|| x0.to_vec());
            let c = st.get_best_cost();
            (x, c, st.get_iter())
        }
        Err(_) => (x0.to_vec(), f(x0), 0),
    }
}

/// Nelder–Mead restarted from its best point with a fresh simplex (`rounds` times): a collapsed
/// simplex is the usual way NM stalls on a narrow valley.
fn nelder_mead_restarts<F: Fn(&[f64]) -> f64>(
    f: &F,
    x0: &[f64],
    steps: &[f64],
    iters: u64,
    rounds: usize,
) -> (Vec<f64>, f64, u64) {
    let (mut x, mut c, mut n) = (x0.to_vec(), f(x0), 0);
    for _ in 0..rounds {
        let (x1, c1, n1) = nelder_mead(f, &x, steps, iters);
        n += n1;
        if c1 < c {
            (x, c) = (x1, c1);
        }
    }
    (x, c, n)
}

/// Stage 1: the inverter's switching-loss factor for the take-off efficiency.
pub fn fit_chain(
    model: &mut SteadyModel,
    reference: &FixedWingReference,
) -> Result<StageResult, String> {
    let e = &reference.evidence;
    let band = e.takeoff_chain_efficiency();
    let target = 0.5 * (band[0] + band[1]);
    let sl = Atmosphere::isa().at(0.0);
    let eta = |m: &SteadyModel| {
        m.chain_efficiency(e.takeoff_shaft_power_w, e.takeoff_speed_rpm, &sl)
            .map(|r| r.0)
    };
    let before = eta(model)?;
    let (mut lo, mut hi) = (0.0, 3.0);
    let mut m = model.clone();
    for _ in 0..40 {
        let k = 0.5 * (lo + hi);
        m.chain_params.inverter.switching_loss_factor = k;
        if eta(&m)? > target {
            lo = k;
        } else {
            hi = k;
        }
    }
    let k = 0.5 * (lo + hi);
    model.chain_params.inverter.switching_loss_factor = k;
    let after = eta(model)?;
    Ok(StageResult {
        stage: "chain efficiency at take-off",
        fitted: vec![Fitted {
            parameter: "powertrain [inverter] switching_loss_factor".into(),
            value: format!("{k:.4}"),
            fitted_to: format!(
                "evidence: {:.1} kW shaft at {:.0} rpm for {:.0}–{:.0} kW indicated → η {:.3} (band middle)",
                e.takeoff_shaft_power_w / 1000.0,
                e.takeoff_speed_rpm,
                e.takeoff_indicated_power_w[0] / 1000.0,
                e.takeoff_indicated_power_w[1] / 1000.0,
                target
            ),
        }],
        cost_before: (before - target).abs(),
        cost_after: (after - target).abs(),
        evaluations: 40,
    })
}

fn set_aero(m: &mut SteadyModel, x: &[f64]) {
    m.airframe.aero.cd0 = x[0];
    m.airframe.aero.k_induced = x[1];
    m.chain_params.propeller.ct = [x[2], x[3], x[4]];
    m.chain_params.propeller.cp = [x[5], x[7], x[6]];
}

/// Penalty for an unphysical propeller (0 when physical).
fn propeller_penalty(m: &SteadyModel) -> f64 {
    let Ok(p) = Propeller::new(&m.chain_params.propeller) else {
        return 1e6;
    };
    let mut pen = 0.0;
    let cp0 = m.chain_params.propeller.cp[0];
    if cp0 < 0.03 {
        pen += 1e4 * (0.03 - cp0).powi(2) + 1.0;
    }
    let jp = p.j_zero_power();
    let jt = p.j_zero_thrust();
    if !(0.85..=1.45).contains(&jp) {
        pen += 1e3 * (jp - jp.clamp(0.85, 1.45)).powi(2) + 1.0;
    }
    if jt >= jp {
        pen += 1e3 * (jt - jp + 0.01).powi(2) + 1.0;
    }
    for k in 1..=20 {
        let j = 0.05 * k as f64;
        let eta = p.efficiency_at(j);
        if eta > 0.88 {
            pen += 1e4 * (eta - 0.88).powi(2);
        }
    }
    pen
}

/// Weighted squared error of the aerodynamic rows.
pub fn aero_cost(m: &SteadyModel, reference: &FixedWingReference) -> f64 {
    // A physical drag polar: CD0 of a clean light aircraft, Oswald factor 0.5–1.0 for the
    // aspect ratio (K = 1/(π·A·e)).
    let a = &m.airframe.aero;
    let g = &m.airframe.geometry;
    let aspect = g.span_m * g.span_m / g.wing_area_m2;
    let k_lo = 1.0 / (std::f64::consts::PI * aspect * 0.9);
    let k_hi = 1.0 / (std::f64::consts::PI * aspect * 0.5);
    if !(0.015..=0.06).contains(&a.cd0) || !(k_lo..=k_hi).contains(&a.k_induced) {
        return 1e6
            + 1e3
                * ((a.cd0 - a.cd0.clamp(0.015, 0.06)).abs()
                    + (a.k_induced - a.k_induced.clamp(k_lo, k_hi)).abs());
    }
    let pen = propeller_penalty(m);
    if pen >= 1e6 {
        return pen;
    }
    let mut c = pen;
    let t = &reference.climb;
    for row in &t.rows {
        for (k, &d) in t.isa_delta_c.iter().enumerate() {
            let air = Atmosphere::with_delta(d).at(ft_to_m(row.pressure_alt_ft));
            let r = row.rate_fpm[k];
            // The ISA column carries the altitude dependence; the off-ISA columns' temperature
            // dependence is weaker than any density-driven model gives (see the report), so they
            // weigh less and do not drag the polar off the ISA line.
            let w = if d == 0.0 { 1.0 } else { OFF_ISA_WEIGHT };
            c += match point_mass::climb(m, kt_to_mps(t.airspeed_kias), t.battery_power_w, &air) {
                Some((roc, _)) => w * ((mps_to_fpm(roc) / r - 1.0) / t.tolerance_rel).powi(2),
                None => 100.0,
            };
        }
    }
    let l = &reference.level;
    let air = Atmosphere::with_delta(l.isa_delta_c).at(ft_to_m(l.pressure_alt_ft));
    for row in &l.rows {
        c += match point_mass::level_for_power(m, row.battery_power_w, &air) {
            Some((v, rpm)) => {
                LEVEL_WEIGHT * ((v - row.kcas) / l.tolerance_kt).powi(2)
                    + ((rpm - row.rpm) / RPM_WEIGHT).powi(2)
            }
            None => 100.0,
        };
    }
    let g = &reference.glide;
    let sl = Atmosphere::isa().at(0.0);
    c += match point_mass::glide_ratio(m, kt_to_mps(g.airspeed_kias), &sl) {
        Some(ld) => GLIDE_WEIGHT * ((ld / g.lift_to_drag - 1.0) / g.tolerance_rel).powi(2),
        None => 100.0,
    };
    c
}

/// Stage 2: drag polar and propeller.
pub fn fit_aero(
    model: &mut SteadyModel,
    reference: &FixedWingReference,
    iters: u64,
) -> StageResult {
    let a = &model.airframe.aero;
    let p = &model.chain_params.propeller;
    // Start inside the physical bounds (the polar clamped into them).
    let aspect = model.airframe.geometry.span_m.powi(2) / model.airframe.geometry.wing_area_m2;
    let k_mid = 1.0 / (std::f64::consts::PI * aspect * 0.7);
    let x0 = vec![
        a.cd0.clamp(0.015, 0.06),
        if (k_mid * 0.7 / 0.9..=k_mid * 0.7 / 0.5).contains(&a.k_induced) {
            a.k_induced
        } else {
            k_mid
        },
        p.ct[0],
        p.ct[1],
        p.ct[2],
        p.cp[0],
        p.cp[2],
        p.cp[1],
    ];
    let before = aero_cost(model, reference);
    let base = model.clone();
    let f = |x: &[f64]| {
        let mut m = base.clone();
        set_aero(&mut m, x);
        aero_cost(&m, reference)
    };
    let steps: Vec<f64> = x0.iter().map(|v| 0.08 * v.abs().max(0.01)).collect();
    let (x, after, n) = nelder_mead_restarts(&f, &x0, &steps, iters, 4);
    set_aero(model, &x);
    let rows = format!(
        "climb table ({} rows × {} ISA deviations), level-flight table ({} rows: KCAS, rpm), glide {:.0}:1 at {:.0} KIAS",
        reference.climb.rows.len(),
        reference.climb.isa_delta_c.len(),
        reference.level.rows.len(),
        reference.glide.lift_to_drag,
        reference.glide.airspeed_kias
    );
    StageResult {
        stage: "drag polar and propeller",
        fitted: vec![
            Fitted {
                parameter: "airframe [aero] cd0".into(),
                value: format!("{:.5}", x[0]),
                fitted_to: rows.clone(),
            },
            Fitted {
                parameter: "airframe [aero] k_induced".into(),
                value: format!("{:.5}", x[1]),
                fitted_to: rows.clone(),
            },
            Fitted {
                parameter: "powertrain [propeller] ct".into(),
                value: format!("[{:.5}, {:.5}, {:.5}]", x[2], x[3], x[4]),
                fitted_to: rows.clone(),
            },
            Fitted {
                parameter: "powertrain [propeller] cp".into(),
                value: format!("[{:.5}, {:.5}, {:.5}]", x[5], x[7], x[6]),
                fitted_to: rows,
            },
        ],
        cost_before: before,
        cost_after: after,
        evaluations: n,
    }
}

fn set_battery(m: &mut SteadyModel, base: &SteadyModel, x: &[f64]) {
    if let (Some(cell), Some(b)) = (
        m.chain_params.battery.cell.as_mut(),
        base.chain_params.battery.cell.as_ref(),
    ) {
        cell.capacity_ah = x[0];
        for (r, r0) in cell.r0_ohm.iter_mut().zip(&b.r0_ohm) {
            *r = r0 * x[1];
        }
        for (r, r0) in cell.r1_ohm.iter_mut().zip(&b.r1_ohm) {
            *r = r0 * x[1];
        }
    }
    m.chain_params.battery.resistance_growth_per_soh_loss = x[2];
}

/// Weighted squared error of the battery rows.
pub fn battery_cost(m: &SteadyModel, reference: &FixedWingReference) -> f64 {
    let b = &reference.battery;
    let ph = &reference.phases;
    let e_new = b
        .energy_per_100pct_soc
        .first()
        .map(|r| r.energy_kwh)
        .unwrap_or(0.0);
    let p_train = reference
        .thermal
        .training_power_w(e_new, b.landing_reserve_soc);
    let mut c = 0.0;
    for r in &b.energy_per_100pct_soc {
        let soh = ph.soh_scale.spec_soh(r.bms_soh_pct);
        c += match energy_per_100pct_soc_kwh(
            &m.chain_params,
            soh,
            p_train,
            b.landing_reserve_soc,
            PHASE_BATTERY_TEMP_C,
        ) {
            // Measured on aircraft (BMS), where the handbook table is rounded and conservative.
            Ok(e) => BMS_WEIGHT * ((e / r.energy_kwh - 1.0) / b.tolerance_rel).powi(2),
            Err(_) => 100.0,
        };
    }
    for row in &ph.rows {
        let (Some(p), Some(d)) = (row.battery_power_w, row.duration_s) else {
            continue;
        };
        for (k, &h) in ph.handbook_soh_pct.iter().enumerate() {
            let [lo, hi] = row.band(k);
            let mid = 0.5 * (lo + hi);
            let half = 0.5 * (hi - lo) + ph.tolerance_points;
            // The gate is the band ±tolerance: the cost is the distance outside it, with a weak
            // pull towards the band's centre so the fit does not sit on an edge.
            let (lo_t, hi_t) = (lo - ph.tolerance_points, hi + ph.tolerance_points);
            c += match soc_used_pct(
                &m.chain_params,
                ph.soh_scale.spec_soh(h),
                p,
                d,
                PHASE_START_SOC,
                PHASE_BATTERY_TEMP_C,
            ) {
                Ok(s) => {
                    (4.0 * (s - s.clamp(lo_t, hi_t))).powi(2) + 0.05 * ((s - mid) / half).powi(2)
                }
                Err(_) => 100.0,
            };
        }
    }
    c
}

/// Stage 3: the pack.
pub fn fit_battery(
    model: &mut SteadyModel,
    reference: &FixedWingReference,
    iters: u64,
) -> Result<StageResult, String> {
    let cell = model
        .chain_params
        .battery
        .cell
        .as_ref()
        .ok_or("no cell parameters")?;
    let x0 = vec![
        cell.capacity_ah,
        1.0,
        model
            .chain_params
            .battery
            .resistance_growth_per_soh_loss
            .min(2.0),
    ];
    let before = battery_cost(model, reference);
    let base = model.clone();
    let f = |x: &[f64]| {
        if x[0] <= 0.0 || x[1] <= 0.01 || x[2] < 0.0 || x[2] > 10.0 {
            return 1e9;
        }
        let mut m = base.clone();
        set_battery(&mut m, &base, x);
        battery_cost(&m, reference)
    };
    let (x, after, n) = nelder_mead_restarts(&f, &x0, &[0.2, 0.2, 0.3], iters, 3);
    set_battery(model, &base, &x);
    let scale = base
        .chain_params
        .battery
        .cell_resistance_scale
        .unwrap_or(1.0)
        * x[1];
    model.chain_params.battery.cell_capacity_ah = Some(x[0]);
    model.chain_params.battery.cell_resistance_scale = Some(scale);
    let phases = "per-phase %SOC table (simulated rows × SOH columns, band centres)";
    Ok(StageResult {
        stage: "battery",
        fitted: vec![
            Fitted {
                parameter: "powertrain [battery] cell_capacity_ah".into(),
                value: format!("{:.4}", x[0]),
                fitted_to: format!(
                    "BMS energy per 100 % SOC ({} rows) and the {phases}",
                    reference.battery.energy_per_100pct_soc.len()
                ),
            },
            Fitted {
                parameter: "powertrain [battery] cell_resistance_scale".into(),
                value: format!("{scale:.4}"),
                fitted_to: phases.into(),
            },
            Fitted {
                parameter: "powertrain [battery] resistance_growth_per_soh_loss".into(),
                value: format!("{:.4}", x[2]),
                fitted_to: format!("{phases}: the SOH columns"),
            },
        ],
        cost_before: before,
        cost_after: after,
        evaluations: n,
    })
}
