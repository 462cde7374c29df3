//! The validation of a fixed-wing model against its reference file: every row model beside
//! reference with its error and tolerance, and the Markdown report.

use super::ValidationError;
use super::battery_phases::{endurance_to_cutoff_s, energy_per_100pct_soc_kwh, soc_used_pct};
use super::reference::FixedWingReference;
use super::steady::SteadyModel;
use crate::airframe::fixed_wing::AirframeParams;
use crate::atmosphere::{AirState, Atmosphere, tas_from_cas};
use crate::powertrain::electric_chain::{ChainInit, ElectricChain, ElectricChainParams};
use crate::units::{ft_to_m, kt_to_mps, mps_to_fpm};
use crate::vehicle::fixed_wing::FixedWingAsset;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// Temperature of the pack in the per-phase and energy checks, °C (a mild day).
pub const PHASE_BATTERY_TEMP_C: f64 = 20.0;
/// Charge at the start of each handbook phase: early in a sortie (the table.s largest
/// phase, 10 min at 35 kW on its oldest pack, uses 66 %).
pub const PHASE_START_SOC: f64 = 0.9;

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Status {
    Pass,
    Fail,
    /// Outside its tolerance, and listed in the reference file's disagreements with its cause.
    Disagrees,
    /// Shown for information: no tolerance applies (say why in the note).
    Info,
}

impl Status {
    fn of(ok: bool) -> Self {
        if ok { Self::Pass } else { Self::Fail }
    }
    pub fn label(self) -> &'static str {
        match self {
            Self::Pass => "pass",
            Self::Fail => "**FAIL**",
            Self::Disagrees => "disagrees (known)",
            Self::Info => "info",
        }
    }
}

/// One comparison.
#[derive(Debug, Clone)]
pub struct Row {
    pub group: &'static str,
    pub condition: String,
    pub reference: String,
    pub model: String,
    pub error: String,
    pub tolerance: String,
    pub status: Status,
    pub note: String,
}

/// A climb-table cell: (pressure altitude ft, ISA deviation °C, reference fpm, model fpm).
#[derive(Debug, Clone, Copy)]
pub struct ClimbCell {
    pub pressure_alt_ft: f64,
    pub isa_delta_c: f64,
    pub reference_fpm: f64,
    pub model_fpm: Option<f64>,
    pub rpm: f64,
    pub battery_power_w: f64,
}

/// A level-flight row: (battery power W, reference KCAS, model KCAS, reference rpm, model rpm).
#[derive(Debug, Clone, Copy)]
pub struct LevelCell {
    pub battery_power_w: f64,
    pub reference_kcas: f64,
    pub model_kcas: Option<f64>,
    pub reference_rpm: f64,
    pub model_rpm: f64,
}

/// A per-phase cell: (row, SOH column): band and model.
#[derive(Debug, Clone)]
pub struct PhaseCell {
    pub phase: String,
    pub handbook_soh_pct: f64,
    pub spec_soh: f64,
    pub band_pct: [f64; 2],
    pub model_pct: Option<f64>,
}

/// The whole validation.
#[derive(Debug, Clone)]
pub struct Report {
    pub aircraft: String,
    pub asset: PathBuf,
    pub reference_path: PathBuf,
    /// How the model values were obtained, for the report's opening (empty: the fixed-wing
    /// text).
    pub method: String,
    pub rows: Vec<Row>,
    pub climb: Vec<ClimbCell>,
    pub level: Vec<LevelCell>,
    pub phases: Vec<PhaseCell>,
    /// Model power curve at the level table's condition: (KCAS, battery kW).
    pub power_curve: Vec<(f64, f64)>,
    /// Glide ratio against KCAS.
    pub glide_curve: Vec<(f64, f64)>,
}

impl Report {
    pub fn failures(&self) -> impl Iterator<Item = &Row> {
        self.rows.iter().filter(|r| r.status == Status::Fail)
    }
    pub fn count(&self, s: Status) -> usize {
        self.rows.iter().filter(|r| r.status == s).count()
    }
}

/// The reference file of an aircraft asset: `<asset dir>/<asset stem>/reference_performance.toml`.
pub fn default_reference_path(asset_path: &Path) -> PathBuf {
    let stem = asset_path
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    asset_path
        .parent()
        .unwrap_or(Path::new("."))
        .join(stem)
        .join("reference_performance.toml")
}

/// The airframe and powertrain of a `fixed_wing` asset.
pub fn load_fixed_wing(
    asset_path: &Path,
) -> Result<(AirframeParams, ElectricChainParams), ValidationError> {
    let asset: FixedWingAsset = crate::assets::load_toml(asset_path)?;
    if asset.kind != "fixed_wing" {
        return Err(ValidationError::Invalid {
            file: asset_path.display().to_string(),
            field: "kind".into(),
            message: format!(
                "`{}`: model validation is implemented for fixed_wing assets",
                asset.kind
            ),
        });
    }
    let resolve = |p: &Path| crate::assets::resolve_relative(asset_path, p);
    let airframe_path = resolve(&asset.airframe);
    let airframe: AirframeParams = crate::assets::load_toml(&airframe_path)?;
    airframe
        .validate()
        .map_err(|(field, message)| ValidationError::Invalid {
            file: airframe_path.display().to_string(),
            field,
            message,
        })?;
    let chain = ElectricChainParams::load(&resolve(&asset.powertrain))?;
    Ok((airframe, chain))
}

fn pct(x: f64) -> String {
    format!("{:+.1} %", 100.0 * x)
}

/// Validate a fixed-wing asset against a reference file.
pub fn validate_fixed_wing(
    asset_path: &Path,
    reference_path: &Path,
) -> Result<Report, ValidationError> {
    let reference = FixedWingReference::load(reference_path)?;
    let (airframe, chain) = load_fixed_wing(asset_path)?;
    let model = SteadyModel::new(airframe, chain, reference.mass_kg);
    let mut report = evaluate(&model, &reference);
    report.asset = asset_path.to_path_buf();
    report.reference_path = reference_path.to_path_buf();
    Ok(report)
}

/// Every check of `reference` on `model`.
pub fn evaluate(model: &SteadyModel, reference: &FixedWingReference) -> Report {
    let mut rows = Vec::new();
    let climb = climb_cells(model, reference);
    for c in &climb {
        let cond = format!(
            "{:.0} ft, ISA{:+.0}, {:.0} KIAS, {:.0} kW",
            c.pressure_alt_ft,
            c.isa_delta_c,
            reference.climb.airspeed_kias,
            reference.climb.battery_power_w / 1000.0
        );
        let tol = reference.climb.tolerance_rel;
        rows.push(match c.model_fpm {
            Some(m) => {
                let e = m / c.reference_fpm - 1.0;
                Row {
                    group: "climb",
                    condition: cond,
                    reference: format!("{:.0} fpm", c.reference_fpm),
                    model: format!("{m:.0} fpm"),
                    error: pct(e),
                    tolerance: format!("±{:.0} %", tol * 100.0),
                    status: Status::of(e.abs() <= tol),
                    note: format!(
                        "{:.0} rpm, {:.1} kW from the battery",
                        c.rpm,
                        c.battery_power_w / 1000.0
                    ),
                }
            }
            None => failed_row("climb", cond, format!("{:.0} fpm", c.reference_fpm)),
        });
    }
    let level = level_cells(model, reference);
    for c in &level {
        let cond = format!(
            "{:.0} kW, {:.0} ft ISA{:+.0}",
            c.battery_power_w / 1000.0,
            reference.level.pressure_alt_ft,
            reference.level.isa_delta_c
        );
        let tol = reference.level.tolerance_kt;
        rows.push(match c.model_kcas {
            Some(m) => {
                let e = m - c.reference_kcas;
                Row {
                    group: "level flight",
                    condition: cond,
                    reference: format!("{:.0} KCAS", c.reference_kcas),
                    model: format!("{m:.1} KCAS"),
                    error: format!("{e:+.1} kt"),
                    tolerance: format!("±{tol:.0} kt"),
                    status: Status::of(e.abs() <= tol),
                    note: format!(
                        "{:.0} rpm (handbook {:.0} rpm, not gated)",
                        c.model_rpm, c.reference_rpm
                    ),
                }
            }
            None => failed_row(
                "level flight",
                cond,
                format!("{:.0} KCAS", c.reference_kcas),
            ),
        });
    }
    let sl = Atmosphere::isa().at(0.0);
    let level_air = Atmosphere::with_delta(reference.level.isa_delta_c)
        .at(ft_to_m(reference.level.pressure_alt_ft));
    let st = &reference.static_thrust;
    let t = st.model_thrust_n(&model.chain_params.propeller);
    let e = t / st.thrust_n - 1.0;
    rows.push(Row {
        group: "propeller",
        condition: format!("static thrust at {:.0} N·m", st.torque_nm),
        reference: format!("{:.0} N", st.thrust_n),
        model: format!("{t:.0} N"),
        error: pct(e),
        tolerance: "—".into(),
        status: Status::Info,
        note:
            "2π·Q·CT(0)/(CP(0)·D); SPEC's study figure, not a handbook one: not fitted, not gated"
                .into(),
    });
    glide_rows(model, reference, &sl, &mut rows);
    chain_rows(model, reference, &sl, &mut rows);
    let phases = phase_cells(model, reference);
    phase_rows(reference, &phases, &mut rows);
    battery_rows(model, reference, &mut rows);
    thermal_rows(model, reference, &mut rows);
    let power_curve = (11..=28)
        .filter_map(|k| {
            let kt = 5.0 * k as f64;
            model
                .level_at(kt_to_mps(kt), &level_air)
                .ok()
                .map(|p| (kt, p.chain.battery_power_w / 1000.0))
        })
        .collect();
    for row in rows.iter_mut().filter(|r| r.status == Status::Fail) {
        if let Some(d) = reference.disagreement(row.group, &row.condition) {
            row.status = Status::Disagrees;
            row.note = format!("{}. Known disagreement: {}", row.note, d.cause);
        }
    }
    let glide_curve = (10..=22)
        .filter_map(|k| {
            let kt = 5.0 * k as f64;
            model
                .glide(kt_to_mps(kt), &sl)
                .ok()
                .map(|p| (kt, p.glide_ratio()))
        })
        .collect();
    Report {
        aircraft: reference.aircraft.clone(),
        asset: PathBuf::new(),
        reference_path: PathBuf::new(),
        method: String::new(),
        rows,
        climb,
        level,
        phases,
        power_curve,
        glide_curve,
    }
}

fn failed_row(group: &'static str, condition: String, reference: String) -> Row {
    Row {
        group,
        condition,
        reference,
        model: "—".into(),
        error: "—".into(),
        tolerance: "—".into(),
        status: Status::Fail,
        note: "the model cannot fly this condition".into(),
    }
}

/// The climb table flown with the model.
pub fn climb_cells(model: &SteadyModel, reference: &FixedWingReference) -> Vec<ClimbCell> {
    let t = &reference.climb;
    let mut out = Vec::new();
    for row in &t.rows {
        for (k, &d) in t.isa_delta_c.iter().enumerate() {
            let air = Atmosphere::with_delta(d).at(ft_to_m(row.pressure_alt_ft));
            let p = model.climb(kt_to_mps(t.airspeed_kias), t.battery_power_w, &air);
            out.push(ClimbCell {
                pressure_alt_ft: row.pressure_alt_ft,
                isa_delta_c: d,
                reference_fpm: row.rate_fpm[k],
                model_fpm: p.as_ref().ok().map(|p| mps_to_fpm(p.climb_rate_mps)),
                rpm: p.as_ref().map(|p| p.chain.rpm).unwrap_or(f64::NAN),
                battery_power_w: p
                    .as_ref()
                    .map(|p| p.chain.battery_power_w)
                    .unwrap_or(f64::NAN),
            });
        }
    }
    out
}

/// The level-flight table flown with the model.
pub fn level_cells(model: &SteadyModel, reference: &FixedWingReference) -> Vec<LevelCell> {
    let t = &reference.level;
    let air = Atmosphere::with_delta(t.isa_delta_c).at(ft_to_m(t.pressure_alt_ft));
    t.rows
        .iter()
        .map(|r| {
            let p = model.level_for_power_near(r.battery_power_w, &air, r.kcas);
            LevelCell {
                battery_power_w: r.battery_power_w,
                reference_kcas: r.kcas,
                model_kcas: p.as_ref().ok().map(|p| p.kcas()),
                reference_rpm: r.rpm,
                model_rpm: p.as_ref().map(|p| p.chain.rpm).unwrap_or(f64::NAN),
            }
        })
        .collect()
}

fn glide_rows(
    model: &SteadyModel,
    reference: &FixedWingReference,
    sl: &AirState,
    rows: &mut Vec<Row>,
) {
    let g = &reference.glide;
    let cond = format!("power off, {:.0} KIAS, sea level ISA", g.airspeed_kias);
    rows.push(match model.glide(kt_to_mps(g.airspeed_kias), sl) {
        Ok(p) => {
            let e = p.glide_ratio() / g.lift_to_drag - 1.0;
            Row {
                group: "glide",
                condition: cond,
                reference: format!("{:.0}:1", g.lift_to_drag),
                model: format!("{:.2}:1", p.glide_ratio()),
                error: pct(e),
                tolerance: format!("±{:.0} %", g.tolerance_rel * 100.0),
                status: Status::of(e.abs() <= g.tolerance_rel),
                note: format!("propeller windmilling at {:.0} rpm", p.chain.rpm),
            }
        }
        Err(_) => failed_row("glide", cond, format!("{:.0}:1", g.lift_to_drag)),
    });
    if let Ok(p) = model.best_glide(sl) {
        rows.push(Row {
            group: "glide",
            condition: "best-glide speed, sea level ISA".into(),
            reference: format!("{:.0} KIAS", g.airspeed_kias),
            model: format!("{:.1} KCAS at {:.2}:1", p.kcas(), p.glide_ratio()),
            error: format!("{:+.1} kt", p.kcas() - g.airspeed_kias),
            tolerance: "—".into(),
            status: Status::Info,
            note: "the source's best-glide speed is an application default, not checked against \
                   the POH; the 15:1 ratio at it is the gated row"
                .into(),
        });
    }
}

fn chain_rows(
    model: &SteadyModel,
    reference: &FixedWingReference,
    sl: &AirState,
    rows: &mut Vec<Row>,
) {
    let e = &reference.evidence;
    let band = e.takeoff_chain_efficiency();
    let cond = format!(
        "take-off rating {:.1} kW at {:.0} rpm",
        e.takeoff_shaft_power_w / 1000.0,
        e.takeoff_speed_rpm
    );
    rows.push(
        match model.chain_efficiency(e.takeoff_shaft_power_w, e.takeoff_speed_rpm, sl) {
            Ok((eta, ml, il, pb)) => Row {
                group: "chain",
                condition: cond,
                reference: format!("{:.3}–{:.3}", band[0], band[1]),
                model: format!("{eta:.3}"),
                error: if eta < band[0] {
                    format!("{:+.3}", eta - band[0])
                } else if eta > band[1] {
                    format!("{:+.3}", eta - band[1])
                } else {
                    "inside".into()
                },
                tolerance: "inside the band".into(),
                status: Status::of((band[0] - 1e-9..=band[1] + 1e-9).contains(&eta)),
                note: format!(
                    "battery {:.1} kW; motor loss {:.2} kW, inverter loss {:.2} kW",
                    pb / 1000.0,
                    ml / 1000.0,
                    il / 1000.0
                ),
            },
            Err(_) => failed_row("chain", cond, format!("{:.3}–{:.3}", band[0], band[1])),
        },
    );
    // Part-load efficiency along the level-flight table (information: not published).
    for c in level_cells(model, reference).iter().step_by(2) {
        let Some(kcas) = c.model_kcas else { continue };
        let air = Atmosphere::with_delta(reference.level.isa_delta_c)
            .at(ft_to_m(reference.level.pressure_alt_ft));
        if let Ok(p) = model.level_at(kt_to_mps(kcas), &air) {
            let o = &p.chain;
            let eta_m = o.shaft_power_w / (o.shaft_power_w + o.motor_loss_w);
            let eta_i = (o.shaft_power_w + o.motor_loss_w)
                / (o.shaft_power_w + o.motor_loss_w + o.inverter_loss_w);
            let eta_p = o.thrust_n * p.tas_mps / o.shaft_power_w;
            rows.push(Row {
                group: "chain",
                condition: format!(
                    "part load: level flight at {:.0} kW",
                    c.battery_power_w / 1000.0
                ),
                reference: "not published".into(),
                model: format!("motor {eta_m:.3}, inverter {eta_i:.3}, propeller {eta_p:.3}"),
                error: "—".into(),
                tolerance: "—".into(),
                status: Status::Info,
                note: format!(
                    "{:.1} kW shaft at {:.0} rpm, J = {:.3}",
                    o.shaft_power_w / 1000.0,
                    o.rpm,
                    p.tas_mps / (o.rpm / 60.0 * model.chain_params.propeller.diameter_m)
                ),
            });
        }
    }
}

/// The per-phase table flown with the battery model.
pub fn phase_cells(model: &SteadyModel, reference: &FixedWingReference) -> Vec<PhaseCell> {
    let t = &reference.phases;
    let mut out = Vec::new();
    for row in &t.rows {
        for (k, &h) in t.handbook_soh_pct.iter().enumerate() {
            let soh = t.soh_scale.spec_soh(h);
            let model_pct = match (row.battery_power_w, row.duration_s) {
                (Some(p), Some(d)) => soc_used_pct(
                    &model.chain_params,
                    soh,
                    p,
                    d,
                    PHASE_START_SOC,
                    PHASE_BATTERY_TEMP_C,
                )
                .ok(),
                _ => None,
            };
            out.push(PhaseCell {
                phase: row.name.clone(),
                handbook_soh_pct: h,
                spec_soh: soh,
                band_pct: row.band(k),
                model_pct,
            });
        }
    }
    out
}

fn phase_rows(reference: &FixedWingReference, cells: &[PhaseCell], rows: &mut Vec<Row>) {
    let tol = reference.phases.tolerance_points;
    for row in &reference.phases.rows {
        let simulated = row.battery_power_w.is_some();
        for c in cells.iter().filter(|c| c.phase == row.name) {
            let [lo, hi] = c.band_pct;
            let reference_s = if lo == hi {
                format!("{lo:.0} %")
            } else {
                format!("{lo:.0}–{hi:.0} %")
            };
            let condition = format!(
                "{}, handbook SOH {:.0} % (soh {:.2})",
                row.name, c.handbook_soh_pct, c.spec_soh
            );
            rows.push(match (simulated, c.model_pct) {
                (true, Some(m)) => {
                    let e = if m < lo {
                        m - lo
                    } else if m > hi {
                        m - hi
                    } else {
                        0.0
                    };
                    Row {
                        group: "phase %SOC",
                        condition,
                        reference: reference_s,
                        model: format!("{m:.1} %"),
                        error: if e == 0.0 {
                            "inside".into()
                        } else {
                            format!("{e:+.1} pt")
                        },
                        tolerance: format!("band ±{tol:.0} pt"),
                        status: Status::of(e.abs() <= tol),
                        note: format!(
                            "{:.0} kW for {:.0} s",
                            row.battery_power_w.unwrap_or(0.0) / 1000.0,
                            row.duration_s.unwrap_or(0.0)
                        ),
                    }
                }
                (true, None) => failed_row("phase %SOC", condition, reference_s),
                (false, _) => Row {
                    group: "phase %SOC",
                    condition,
                    reference: reference_s,
                    model: "—".into(),
                    error: "—".into(),
                    tolerance: "—".into(),
                    status: Status::Info,
                    note:
                        "the handbook gives no power profile for a traffic pattern: not simulated"
                            .into(),
                },
            });
        }
    }
}

fn battery_rows(model: &SteadyModel, reference: &FixedWingReference, rows: &mut Vec<Row>) {
    let b = &reference.battery;
    let e_new = b
        .energy_per_100pct_soc
        .first()
        .map(|r| r.energy_kwh)
        .unwrap_or(0.0);
    let p_train = reference
        .thermal
        .training_power_w(e_new, b.landing_reserve_soc);
    for r in &b.energy_per_100pct_soc {
        let soh = reference.phases.soh_scale.spec_soh(r.bms_soh_pct);
        let cond = format!(
            "BMS SOH {:.0} % (soh {soh:.2}), {:.1} kW (average of a training flight), {:.0} °C",
            r.bms_soh_pct,
            p_train / 1000.0,
            PHASE_BATTERY_TEMP_C
        );
        rows.push(
            match energy_per_100pct_soc_kwh(
                &model.chain_params,
                soh,
                p_train,
                b.landing_reserve_soc,
                PHASE_BATTERY_TEMP_C,
            ) {
                Ok(m) => {
                    let e = m / r.energy_kwh - 1.0;
                    Row {
                        group: "battery",
                        condition: format!("energy per 100 % SOC, {cond}"),
                        reference: format!("{:.2} kWh", r.energy_kwh),
                        model: format!("{m:.2} kWh"),
                        error: pct(e),
                        tolerance: format!("±{:.0} %", b.tolerance_rel * 100.0),
                        status: Status::of(e.abs() <= b.tolerance_rel),
                        note: r.note.clone(),
                    }
                }
                Err(_) => failed_row("battery", cond, format!("{:.2} kWh", r.energy_kwh)),
            },
        );
    }
    // Endurance to cut-off at the cruise rows' powers against what the per-phase table implies
    // (10 min per its %SOC: 100 → 0 %), new pack.
    for row in reference
        .phases
        .rows
        .iter()
        .filter(|r| r.duration_s == Some(600.0))
    {
        let Some(p) = row.battery_power_w else {
            continue;
        };
        let [lo, hi] = row.band(0);
        let (t_lo, t_hi) = (1000.0 / hi, 1000.0 / lo);
        if let Ok(t) = endurance_to_cutoff_s(&model.chain_params, 1.0, p, PHASE_BATTERY_TEMP_C) {
            rows.push(Row {
                group: "battery",
                condition: format!(
                    "endurance 100 % → cut-off at {:.0} kW, new pack",
                    p / 1000.0
                ),
                reference: format!("{t_lo:.0}–{t_hi:.0} min"),
                model: format!("{:.1} min", t / 60.0),
                error: "—".into(),
                tolerance: "—".into(),
                status: Status::Info,
                note: "reference derived from the per-phase table (100 % SOC / %SOC per 10 min); \
                       the model stops at the cut-off voltage"
                    .into(),
            });
        }
    }
}

fn thermal_rows(model: &SteadyModel, reference: &FixedWingReference, rows: &mut Vec<Row>) {
    let th = &reference.thermal;
    let b = &reference.battery;
    let e_new = b
        .energy_per_100pct_soc
        .first()
        .map(|r| r.energy_kwh)
        .unwrap_or(0.0);
    let p = th.training_power_w(e_new, b.landing_reserve_soc);
    let flight = |ambient_c: f64| -> Result<(f64, f64), String> {
        // A training flight at its average power and 80 KCAS at 1,500 ft, from full charge,
        // components starting at the SPEC defaults for the ambient air.
        let air = Atmosphere::with_delta(ambient_c - 15.0).at(ft_to_m(1500.0));
        let tas = tas_from_cas(kt_to_mps(80.0), &air);
        let init = ChainInit::from_ambient(air.temp_c(), 1.0, 1.0);
        let mut chain =
            ElectricChain::new(&model.chain_params, &init).map_err(|e| e.to_string())?;
        let t0 = chain.battery_temp_c();
        let dt = 1.0;
        let steps = (th.training_flight_min * 60.0 / dt) as usize;
        let mut soc_end = 1.0;
        for _ in 0..steps {
            let thr = chain.throttle_for_battery_power(p, tas, air.density_kg_m3);
            let o = chain.step(thr, tas, &air, dt);
            soc_end = o.soc;
        }
        Ok((
            chain.battery_temp_c() - t0,
            (1.0 - soc_end) / th.training_flight_min,
        ))
    };
    if let Ok((rise, _)) = flight(15.0) {
        rows.push(Row {
            group: "thermal",
            condition: format!(
                "cell temperature rise, {:.0}-min training flight at {:.1} kW, 15 °C day",
                th.training_flight_min,
                p / 1000.0
            ),
            reference: format!(
                "median {:.0} °C, max {:.0} °C ({} flights)",
                th.cell_temp_rise_median_c, th.cell_temp_rise_max_c, th.flights
            ),
            model: format!("{rise:.1} °C"),
            error: "—".into(),
            tolerance: format!("≤ {:.0} °C", th.cell_temp_rise_max_c),
            status: Status::of((0.0..=th.cell_temp_rise_max_c).contains(&rise)),
            note: "lumped pack node with the liquid loop (thermal.battery)".into(),
        });
    }
    let [cold, hot] = th.soc_per_min_same_between_c;
    if let (Ok((_, r_cold)), Ok((rise_hot, r_hot))) = (flight(cold), flight(hot)) {
        let d = r_hot / r_cold - 1.0;
        rows.push(Row {
            group: "thermal",
            condition: format!("%SOC per minute, {cold:.0} °C vs {hot:.1} °C day"),
            reference: "no statistical difference".into(),
            model: format!(
                "{:.3} vs {:.3} %/min ({})",
                100.0 * r_cold,
                100.0 * r_hot,
                pct(d)
            ),
            error: pct(d),
            tolerance: "±3 %".into(),
            status: Status::of(d.abs() <= 0.03),
            note: format!(
                "pack reaches {:.1} °C on the {hot:.1} °C day (never above {:.0} °C in {} flights)",
                hot + rise_hot,
                th.cell_temp_never_above_c,
                th.flights
            ),
        });
    }
}

/// The report as Markdown, with the plots' file names (relative to the report).
pub fn to_markdown(r: &Report, plots: &[(String, String)], sources: &[(String, String)]) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "# Model validation: {}\n", r.aircraft);
    if r.method.is_empty() {
        let _ = writeln!(
            s,
            "Generated by `voltwake validate-model {}` against `{}`. Every row is flown with the \
             full model (trimmed 6-DoF airframe with the complete electric chain; the \
             equivalent-circuit pack for the per-phase table). Do not edit by hand.\n",
            r.asset.display(),
            r.reference_path.display()
        );
    } else {
        let _ = writeln!(
            s,
            "Generated by `voltwake validate-model {}` against `{}`. {} Do not edit by hand.\n",
            r.asset.display(),
            r.reference_path.display(),
            r.method
        );
    }
    let _ = writeln!(
        s,
        "**{} rows pass, {} fail, {} disagree with a stated cause (listed in the reference \
         file), {} for information.**\n",
        r.count(Status::Pass),
        r.count(Status::Fail),
        r.count(Status::Disagrees),
        r.count(Status::Info)
    );
    let _ = writeln!(s, "## Sources\n");
    for (k, v) in sources {
        let _ = writeln!(s, "- `{k}`: {v}");
    }
    let _ = writeln!(s);
    let mut group = "";
    for row in &r.rows {
        if row.group != group {
            group = row.group;
            let _ = writeln!(s, "\n## {group}\n");
            let _ = writeln!(
                s,
                "| condition | reference | model | error | tolerance | status | note |\n|---|---|---|---|---|---|---|"
            );
        }
        let _ = writeln!(
            s,
            "| {} | {} | {} | {} | {} | {} | {} |",
            row.condition,
            row.reference,
            row.model,
            row.error,
            row.tolerance,
            row.status.label(),
            row.note
        );
    }
    if !plots.is_empty() {
        let _ = writeln!(s, "\n## Plots\n");
        for (file, caption) in plots {
            let _ = writeln!(s, "![{caption}]({file})\n");
        }
    }
    s
}
