//! The validation of a lift+cruise model against its reference file
//! (`assets/aircraft/lift_cruise/reference_performance.toml`): the mission calculator
//! ([`crate::mission::evtol_calc::element_table`]) trims every mission element; the rows of the
//! reference study's Table 1 it was calibrated to are gated with their tolerances, every other
//! element is reported as a prediction, and the forward-flight drag build-up of the asset is
//! listed with its sources.

use super::ValidationError;
use super::report::{Report, Row, Status};
use crate::airframe::lift_cruise::{LiftCruiseAirframe, LiftCruiseAsset};
use crate::assets::load_toml;
use crate::atmosphere::Atmosphere;
use crate::mission::evtol_calc::{Condition, ElementPower, element_table, steady_power};
use crate::units::{ft_to_m, kt_to_mps};
use serde::Deserialize;
use std::collections::BTreeMap;
use std::path::Path;

/// The quantities of an element row a reference value can be given for.
pub const QUANTITIES: [&str; 3] = ["le_rotor_power_kw", "te_rotor_power_kw", "pusher_power_kw"];

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LiftCruiseReference {
    pub schema_version: u32,
    pub aircraft: String,
    /// Gross mass every row is given at, kg.
    pub mass_kg: f64,
    /// Source key → citation.
    pub sources: BTreeMap<String, String>,
    pub rows: Vec<ReferenceRow>,
    /// Gated rows the model is known not to meet, each with its measured cause: reported as
    /// disagreements and not counted as failures.
    #[serde(default)]
    pub disagreements: Vec<ElementDisagreement>,
}

/// A published value of one element.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ReferenceRow {
    /// Element name of the mission calculator (`hover`, `cruise_100kt`, …).
    pub element: String,
    /// One of [`QUANTITIES`].
    pub quantity: String,
    pub value: f64,
    pub source: String,
    /// Relative tolerance; without one the row is shown for information.
    #[serde(default)]
    pub tolerance_rel: Option<f64>,
    /// What was fitted to this row (the asset says the same beside the parameter).
    #[serde(default)]
    pub fitted: Option<String>,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ElementDisagreement {
    pub element: String,
    pub quantity: String,
    pub cause: String,
}

impl LiftCruiseReference {
    /// Read and check a reference file.
    pub fn load(path: &Path) -> Result<Self, ValidationError> {
        let r: Self = load_toml(path)?;
        r.check(path)?;
        Ok(r)
    }

    fn check(&self, path: &Path) -> Result<(), ValidationError> {
        let bad = |field: String, message: String| ValidationError::Invalid {
            file: path.display().to_string(),
            field,
            message,
        };
        if self.schema_version != 1 {
            return Err(bad(
                "schema_version".into(),
                format!("{} is not a known version (1)", self.schema_version),
            ));
        }
        if !(self.mass_kg.is_finite() && self.mass_kg > 0.0) {
            return Err(bad(
                "mass_kg".into(),
                format!("must be positive, got {}", self.mass_kg),
            ));
        }
        for (i, r) in self.rows.iter().enumerate() {
            let f = |n: &str| format!("rows[{i}].{n}");
            if !self.sources.contains_key(&r.source) {
                return Err(bad(
                    f("source"),
                    format!("source `{}` is not listed in [sources]", r.source),
                ));
            }
            if !QUANTITIES.contains(&r.quantity.as_str()) {
                return Err(bad(
                    f("quantity"),
                    format!("`{}` is not one of {}", r.quantity, QUANTITIES.join(", ")),
                ));
            }
            if !r.value.is_finite() {
                return Err(bad(f("value"), format!("{} is not a number", r.value)));
            }
            if let Some(t) = r.tolerance_rel
                && !(t.is_finite() && t > 0.0)
            {
                return Err(bad(f("tolerance_rel"), format!("{t} must be positive")));
            }
        }
        for (i, d) in self.disagreements.iter().enumerate() {
            if !self
                .rows
                .iter()
                .any(|r| r.element == d.element && r.quantity == d.quantity)
            {
                return Err(bad(
                    format!("disagreements[{i}]"),
                    format!(
                        "no row `{}` / `{}` in [[rows]] to disagree with",
                        d.element, d.quantity
                    ),
                ));
            }
        }
        Ok(())
    }

    fn disagreement(&self, element: &str, quantity: &str) -> Option<&ElementDisagreement> {
        self.disagreements
            .iter()
            .find(|d| d.element == element && d.quantity == quantity)
    }
}

/// Load a `lift_cruise` asset with its airframe checks.
pub fn load_lift_cruise(asset_path: &Path) -> Result<LiftCruiseAirframe, ValidationError> {
    let asset: LiftCruiseAsset = load_toml(asset_path)?;
    LiftCruiseAirframe::new(asset, &asset_path.display().to_string()).map_err(|e| {
        ValidationError::Invalid {
            file: e.file,
            field: e.field,
            message: e.message,
        }
    })
}

/// The value of a quantity of an element row, kW.
pub fn quantity_kw(e: &ElementPower, quantity: &str) -> f64 {
    match quantity {
        "le_rotor_power_kw" => e.le_rotor_power_kw,
        "te_rotor_power_kw" => e.te_rotor_power_kw,
        _ => e.pusher_power_kw,
    }
}

fn label(quantity: &str) -> &'static str {
    match quantity {
        "le_rotor_power_kw" => "per leading-edge lift rotor",
        "te_rotor_power_kw" => "per trailing-edge lift rotor",
        _ => "pusher",
    }
}

/// The pusher power at 100 kt (1,000 ft ISA) of the same model with the drag cut down to what
/// the reference's 68.7 kW implies: the fuselage's published flat plate and the wing's induced
/// drag at elliptic loading (e = 1), no wing, tail or other parasite drag. A diagnostic of the
/// cause of a cruise disagreement, kW.
pub fn pusher_kw_with_fuselage_and_ideal_induced_only(
    af: &LiftCruiseAirframe,
    mass_kg: f64,
) -> Option<f64> {
    let mut a = af.asset.clone();
    a.drag.retain(|d| d.name == "fuselage");
    a.wing.cd0 = 0.0;
    a.htail.cd0 = 0.0;
    a.vtail.cd0 = 0.0;
    a.wing.oswald = 1.0;
    let cut = LiftCruiseAirframe::new(a, "diagnostic").ok()?;
    let c = Condition {
        tas_mps: kt_to_mps(100.0),
        climb_mps: 0.0,
        alt_msl_m: ft_to_m(1000.0),
    };
    steady_power(&cut, mass_kg, &Atmosphere::isa(), &c, "diagnostic cruise")
        .ok()
        .map(|(p, _)| p[2] / 1000.0)
}

/// The element table and its comparison with the reference: the report rows and the table.
pub fn evaluate(
    af: &LiftCruiseAirframe,
    reference: &LiftCruiseReference,
) -> Result<(Report, Vec<ElementPower>), ValidationError> {
    let atm = Atmosphere::isa();
    let elements = element_table(af, reference.mass_kg, &atm)
        .map_err(|e| ValidationError::Other(format!("trimming the mission elements: {e}")))?;
    let mut rows = Vec::new();
    // calibration rows of the reference
    for r in &reference.rows {
        let cond = format!("{}: {}", r.element, label(&r.quantity));
        let Some(e) = elements.iter().find(|e| e.name == r.element) else {
            rows.push(Row {
                group: "calibration (reference Table 1)",
                condition: cond,
                reference: format!("{:.1} kW", r.value),
                model: "—".into(),
                error: "—".into(),
                tolerance: "—".into(),
                status: Status::Fail,
                note: format!("the mission calculator has no element `{}`", r.element),
            });
            continue;
        };
        let m = quantity_kw(e, &r.quantity);
        let err = if r.value.abs() > 1e-9 {
            m / r.value - 1.0
        } else {
            f64::NAN
        };
        let (status, tolerance) = match r.tolerance_rel {
            Some(t) => {
                let inside = if r.value.abs() > 1e-9 {
                    err.abs() <= t
                } else {
                    m.abs() <= 1e-6
                };
                let s = if inside {
                    Status::Pass
                } else if reference.disagreement(&r.element, &r.quantity).is_some() {
                    Status::Disagrees
                } else {
                    Status::Fail
                };
                (s, format!("±{:.0} %", t * 100.0))
            }
            None => (Status::Info, "—".into()),
        };
        let mut note = format!("source `{}`", r.source);
        if let Some(f) = &r.fitted {
            note.push_str(&format!("; fitted to this row: {f}"));
        }
        if status == Status::Disagrees
            && let Some(d) = reference.disagreement(&r.element, &r.quantity)
        {
            note.push_str(&format!("; {}", d.cause));
        }
        rows.push(Row {
            group: "calibration (reference Table 1)",
            condition: cond,
            reference: format!("{:.1} kW", r.value),
            model: format!("{m:.1} kW"),
            error: if err.is_finite() {
                format!("{:+.1} %", 100.0 * err)
            } else {
                "—".into()
            },
            tolerance,
            status,
            note,
        });
    }
    // predictions: every element quantity without a reference value
    for e in &elements {
        for q in QUANTITIES {
            if reference
                .rows
                .iter()
                .any(|r| r.element == e.name && r.quantity == q)
            {
                continue;
            }
            let m = quantity_kw(e, q);
            let stopped = q != "pusher_power_kw" && m == 0.0;
            rows.push(Row {
                group: "predictions (no reference value)",
                condition: format!("{}: {}", e.name, label(q)),
                reference: "—".into(),
                model: format!("{m:.1} kW"),
                error: "—".into(),
                tolerance: "—".into(),
                status: Status::Info,
                note: if stopped {
                    "wing-borne: lift rotors stopped".into()
                } else {
                    format!(
                        "element {:.0} s, {:.2} kWh from the battery",
                        e.duration_s, e.energy_kwh
                    )
                },
            });
        }
    }
    // the drag build-up
    let rho = atm.at(ft_to_m(1000.0)).density_kg_m3;
    let v = kt_to_mps(100.0);
    let q = 0.5 * rho * v * v;
    let build = af.parasite_build_up();
    let total: f64 = build.iter().map(|c| c.1).sum();
    for (name, f, src) in &build {
        rows.push(Row {
            group: "forward-flight drag build-up (D/q)",
            condition: name.clone(),
            reference: "—".into(),
            model: format!("{f:.4} m²"),
            error: "—".into(),
            tolerance: "—".into(),
            status: Status::Info,
            note: if src.is_empty() {
                "(no source given in the asset)".into()
            } else {
                src.clone()
            },
        });
    }
    let w = reference.mass_kg * crate::units::G0_MPS2;
    let di = af.induced_drag_n(w, q);
    rows.push(Row {
        group: "forward-flight drag build-up (D/q)",
        condition: "total parasite".into(),
        reference: "—".into(),
        model: format!("{total:.4} m²"),
        error: "—".into(),
        tolerance: "—".into(),
        status: Status::Info,
        note: format!(
            "sum of the rows above; at 100 kt, 1,000 ft ISA (q = {q:.0} Pa): {:.0} N",
            q * total
        ),
    });
    rows.push(Row {
        group: "forward-flight drag build-up (D/q)",
        condition: "wing induced at 100 kt, 1,000 ft (L = W)".into(),
        reference: "—".into(),
        model: format!("{:.4} m²", di / q),
        error: "—".into(),
        tolerance: "—".into(),
        status: Status::Info,
        note: format!(
            "D_i = W²/(q·π·b²·e) = {di:.0} N with e = {:.3} ({}); total drag {:.0} N, L/D = {:.1}",
            af.asset.wing.oswald,
            af.asset.wing.oswald_source,
            q * total + di,
            w / (q * total + di)
        ),
    });
    // diagnostic of the cruise row's cause
    if let Some(p) = pusher_kw_with_fuselage_and_ideal_induced_only(af, reference.mass_kg) {
        let r100 = reference
            .rows
            .iter()
            .find(|r| r.element == "cruise_100kt" && r.quantity == "pusher_power_kw");
        rows.push(Row {
            group: "diagnostic",
            condition: "cruise_100kt: pusher, drag cut to the fuselage's 0.155 m² + ideal induced (e = 1)".into(),
            reference: r100
                .map(|r| format!("{:.1} kW", r.value))
                .unwrap_or_else(|| "—".into()),
            model: format!("{p:.1} kW"),
            error: r100
                .map(|r| format!("{:+.1} %", 100.0 * (p / r.value - 1.0)))
                .unwrap_or_else(|| "—".into()),
            tolerance: "—".into(),
            status: Status::Info,
            note: "the same pusher and trim with no wing, tail, boom, hub, blade, gear or cooling drag: what the reference's cruise figure corresponds to".into(),
        });
    }
    let report = Report {
        aircraft: reference.aircraft.clone(),
        asset: Default::default(),
        reference_path: Default::default(),
        method: "Every element is trimmed by the mission calculator (`voltwake mission-calc`: \
                 blade-element/momentum rotors with uniform inflow, the airframe's wing, tails and \
                 drag build-up; rotor-borne below the wing-borne speed, lift rotors stopped above \
                 it), shaft power per rotor (ideal drives), ISA. The gated rows are the reference \
                 study's Table 1 rows the model was calibrated to; the parameters fitted to them \
                 are named in the note and in the asset; every other element is a prediction."
            .into(),
        rows,
        climb: vec![],
        level: vec![],
        phases: vec![],
        power_curve: vec![],
        glide_curve: vec![],
    };
    Ok((report, elements))
}
