//! Timeline of a coupled lift+cruise scene with the real models (airwake table, drives, pack):
//! roof-line crossing, hover capture, events, and the headline metrics per strategy.
//! `cargo run -p voltwake-sim --no-default-features --example evtol_timeline -- SCENE.toml
//! [--csv=OUT.csv] [gain=value ...]` where a gain is an `FcsGains` field among `approach_decel_mps2`,
//! `approach_decel_ff`, `capture_radius_m`, `capture_speed_mps`, `velocity_kp_per_s`,
//! `velocity_ki_per_s2`, `position_kp_per_s` (for tuning; scenes do not set them).

use voltwake_sim::vehicle::lift_cruise as lc;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut args = std::env::args().skip(1);
    let path = args
        .next()
        .ok_or("usage: evtol_timeline SCENE.toml [gain=value ...]")?;
    let loaded = voltwake_sim::scenario::load_scene(std::path::Path::new(&path))?;
    let env = lc::scene_environment(&loaded)?;
    let mut sim = lc::build_with(&loaded, env, &lc::models::components)?;
    let mut csv_path = None;
    for a in args {
        if let Some(p) = a.strip_prefix("--csv=") {
            csv_path = Some(p.to_string());
            continue;
        }
        let (k, v) = a.split_once('=').ok_or("gain=value")?;
        let v: f64 = v.parse()?;
        for c in sim.crafts.iter_mut() {
            let g = &mut c.fcs.gains;
            match k {
                "approach_decel_mps2" => g.approach_decel_mps2 = v,
                "approach_decel_ff" => g.approach_decel_ff = v,
                "capture_radius_m" => g.capture_radius_m = v,
                "capture_speed_mps" => g.capture_speed_mps = v,
                "velocity_kp_per_s" => g.velocity_kp_per_s = v,
                "velocity_ki_per_s2" => g.velocity_ki_per_s2 = v,
                "position_kp_per_s" => g.position_kp_per_s = v,
                _ => return Err(format!("unknown gain `{k}`").into()),
            }
        }
    }
    let mut csv = voltwake_sim::recorder::CsvRecorder::new();
    let report = if csv_path.is_some() {
        voltwake_sim::runner::run(&mut sim, Some(&mut csv), None)
    } else {
        voltwake_sim::runner::run(&mut sim, None, None)
    };
    if let Some(p) = &csv_path {
        csv.write_to(std::path::Path::new(p))?;
    }
    println!("outcome: {}", report.outcome.describe());
    let roof_north = sim
        .buildings
        .first()
        .map(|b| b.center_enu_m.y - b.half_size_m.y)
        .unwrap_or(f64::NAN);
    for c in &sim.crafts {
        let p = &c.prefix;
        let north = report.series.get(&format!("{p}/aircraft/north_m"));
        let cross = north.and_then(|n| {
            n.t_s
                .iter()
                .zip(&n.values)
                .find(|(_, v)| **v > roof_north)
                .map(|(t, _)| *t)
        });
        println!(
            "{p}: roof line (north {roof_north:.1} m) crossed at {:?} s",
            cross
        );
        for e in report
            .series
            .events
            .iter()
            .filter(|e| e.path.starts_with(&format!("{p}/")))
        {
            println!("  {:7.3} s  {:5} {}", e.t_s, e.level.name(), e.text);
        }
    }
    let m = &report.metrics;
    if let Some(st) = m.get("strategies").and_then(|s| s.as_object()) {
        for (name, sm) in st {
            let sm = sm.as_object().unwrap();
            let g = |k: &str| sm.get(k).and_then(|v| v.as_f64()).unwrap_or(f64::NAN);
            println!(
                "[{name}] fault {:.2} s, capture {:.2} s, drift {:.2} m, pitch {:.2}°, roll {:.2}°, heading {:.2}°, energy {:.3} kWh, final SOC {:.4}",
                g("fault_time_s"),
                g("hover_capture_s"),
                g("max_hover_drift_m"),
                g("peak_pitch_excursion_deg"),
                g("peak_roll_excursion_deg"),
                g("peak_heading_change_deg"),
                g("energy_used_kwh"),
                g("final_soc")
            );
            if let Some(r) = sm.get("rotors").and_then(|r| r.as_array()) {
                for x in r {
                    let f = |k: &str| x[k].as_f64().unwrap_or(f64::NAN);
                    println!(
                        "    rotor {}: before {:6.1} kW, after {:6.1} kW, peak after {:6.1} kW, winding {:5.1} °C",
                        x["index"],
                        f("mean_power_before_fault_kw"),
                        f("mean_power_after_fault_kw"),
                        f("peak_power_after_fault_kw"),
                        f("peak_winding_temp_c")
                    );
                }
            }
        }
    }
    Ok(())
}
