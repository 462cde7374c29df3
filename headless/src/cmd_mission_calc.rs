//! `voltwake mission-calc VEHICLE --json OUT.json`: the lift+cruise mission calculator
//! (see `voltwake_sim::mission::evtol_calc`). Trims each mission element of the vehicle asset
//! and writes `{"elements": [{"name", "le_rotor_power_kw", "te_rotor_power_kw",
//! "pusher_power_kw", "duration_s", "energy_kwh"}], "drag_build_up": [{"name", "flat_plate_m2",
//! "source"}]}`; prints the table and the asset's forward-flight drag build-up.

use anyhow::Context;
use std::path::PathBuf;
use voltwake_sim::airframe::lift_cruise::{LiftCruiseAirframe, LiftCruiseAsset};
use voltwake_sim::atmosphere::Atmosphere;
use voltwake_sim::mission::evtol_calc::element_table;

#[derive(clap::Args, Debug)]
pub struct MissionCalcArgs {
    /// Lift+cruise aircraft asset, e.g. `assets/aircraft/lift_cruise.toml`.
    pub vehicle: PathBuf,
    /// Write the table as JSON here.
    #[arg(long)]
    pub json: Option<PathBuf>,
    /// Gross mass override, kg (default: the asset's).
    #[arg(long)]
    pub mass_kg: Option<f64>,
    /// ISA temperature deviation, °C.
    #[arg(long, default_value_t = 0.0)]
    pub isa_delta_c: f64,
}

pub fn run(args: &MissionCalcArgs) -> anyhow::Result<()> {
    let asset: LiftCruiseAsset = voltwake_sim::assets::load_toml(&args.vehicle)?;
    let af = LiftCruiseAirframe::new(asset, &args.vehicle.display().to_string())?;
    let mass = args.mass_kg.unwrap_or(af.asset.mass.mass_kg);
    if !(mass.is_finite() && mass > 0.0) {
        anyhow::bail!("--mass-kg must be a positive number, got {mass}");
    }
    let rows =
        element_table(&af, mass, &Atmosphere::with_delta(args.isa_delta_c)).with_context(|| {
            format!(
                "trimming the mission elements of {}",
                args.vehicle.display()
            )
        })?;
    println!(
        "{:<28} {:>10} {:>10} {:>10} {:>10} {:>10}",
        "element", "LE kW", "TE kW", "pusher kW", "time s", "energy kWh"
    );
    for r in &rows {
        println!(
            "{:<28} {:>10.1} {:>10.1} {:>10.1} {:>10.1} {:>10.2}",
            r.name,
            r.le_rotor_power_kw,
            r.te_rotor_power_kw,
            r.pusher_power_kw,
            r.duration_s,
            r.energy_kwh
        );
    }
    let build = af.parasite_build_up();
    println!("\nforward-flight parasite drag build-up (D/q):");
    for (name, f, _) in &build {
        println!("  {name:<56} {f:>8.4} m²");
    }
    println!(
        "  {:<56} {:>8.4} m²",
        "total",
        build.iter().map(|c| c.1).sum::<f64>()
    );
    if let Some(out) = &args.json {
        let drag: Vec<_> = build
            .iter()
            .map(|(name, f, source)| {
                serde_json::json!({ "name": name, "flat_plate_m2": f, "source": source })
            })
            .collect();
        let v = serde_json::json!({
            "vehicle": af.asset.name,
            "mass_kg": mass,
            "elements": rows,
            "drag_build_up": drag,
        });
        voltwake_sim::assets::write_atomic(out, serde_json::to_string_pretty(&v)?.as_bytes())
            .with_context(|| format!("writing {}", out.display()))?;
        println!("wrote {}", out.display());
    }
    Ok(())
}
