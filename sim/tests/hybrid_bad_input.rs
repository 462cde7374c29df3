//! Bad input: clear errors or reported outcomes, never a panic.

mod hybrid_support;
use hybrid_support::*;
use voltwake_sim::runner::{Outcome, run};
use voltwake_sim::vehicle::hybrid::{HybridSim, HybridSimConfig};

fn isr_text() -> String {
    std::fs::read_to_string(repo_root().join("scenes/uav_tilt_trirotor_isr.toml")).unwrap()
}

#[test]
fn hybridisation_factor_outside_0_1_is_refused() {
    let e = scene_str(&isr_text().replace("hf = 0.5", "hf = 1.4"))
        .unwrap_err()
        .to_string();
    assert!(e.contains("hybrid.hf") && e.contains("outside"), "{e}");
    let e = voltwake_sim::mission::hybrid_sizing::parse_hf_range("0.1:1.2:5")
        .unwrap_err()
        .to_string();
    assert!(e.contains("outside"), "{e}");
    assert!(voltwake_sim::powertrain::hybrid::check_hf(-0.1).is_err());
}

#[test]
fn negative_fuel_load_is_refused() {
    let e = scene_str(&isr_text().replace("fuel_load_kg = 4.0", "fuel_load_kg = -2.0"))
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("hybrid.fuel_load_kg") && e.contains("negative"),
        "{e}"
    );
    let loaded = scene("uav_tilt_trirotor_isr.toml");
    let cfg = HybridSimConfig {
        fuel_load_kg: Some(-1.0),
        ..Default::default()
    };
    let e = HybridSim::from_scene(&loaded, &double_factory, &cfg)
        .err()
        .unwrap()
        .to_string();
    assert!(e.contains("negative fuel load"), "{e}");
}

#[test]
fn missing_engine_data_is_refused() {
    let d = tempfile::tempdir().unwrap();
    let src = std::fs::read_to_string(repo_root().join("assets/aircraft/uav_tilt_trirotor.toml"))
        .unwrap();
    let start = src.find("[engine]").unwrap();
    let end = src.find("[fuel]").unwrap();
    let text = format!("{}{}", &src[..start], &src[end..]);
    let asset = d.path().join("no_engine.toml");
    std::fs::write(&asset, text).unwrap();
    let scene_text = isr_text().replace(
        "../assets/aircraft/uav_tilt_trirotor.toml",
        &asset.display().to_string(),
    );
    let loaded = scene_str(&scene_text).unwrap();
    let e = HybridSim::from_scene(&loaded, &double_factory, &HybridSimConfig::default())
        .err()
        .unwrap()
        .to_string();
    assert!(
        e.contains("missing engine data") && e.contains("engine"),
        "{e}"
    );
    // an engine file whose test points are missing
    let eng = d.path().join("engine_bad.toml");
    std::fs::write(&eng, "kind = \"engine\"\nname = \"x\"\nfuel = \"gasoline\"\ndisplacement_l = 0.1\nstroke_mm = 40.0\nstrokes = 4\n").unwrap();
    let text = src.replace(
        "../components/engine_si41_gasoline.toml",
        &eng.display().to_string(),
    );
    std::fs::write(&asset, text).unwrap();
    let e = HybridSim::from_scene(&loaded, &double_factory, &HybridSimConfig::default())
        .err()
        .unwrap()
        .to_string();
    assert!(e.contains("missing engine data"), "{e}");
}

#[test]
fn battery_that_cannot_deliver_reports_segment_and_time() {
    // all-electric with a single string of cells: it cannot lift 25 kg
    let loaded = scene("uav_tilt_trirotor_isr.toml");
    let asset = voltwake_sim::vehicle::hybrid::HybridAircraftAsset::load(
        &repo_root().join("assets/aircraft/uav_tilt_trirotor.toml"),
    )
    .unwrap();
    let mut b = asset.battery.unwrap();
    b.cells_parallel = 1;
    let cfg = HybridSimConfig {
        architecture: Some(voltwake_sim::powertrain::hybrid::Architecture::Electric),
        battery: Some(b),
        ..Default::default()
    };
    let mut sim = HybridSim::from_scene(&loaded, &double_factory, &cfg).unwrap();
    let r = run(&mut sim, None, None);
    match &r.outcome {
        Outcome::EnergyExhausted { t_s, what } => {
            println!("{what}");
            assert!(
                what.contains("vertical_takeoff")
                    && what.contains("t = ")
                    && what.contains("cannot deliver"),
                "{what}"
            );
            assert!(*t_s < 5.0);
        }
        o => panic!("expected EnergyExhausted, got {o:?}"),
    }
    // and a gasoline variant whose engine is too small to hover
    let cfg = HybridSimConfig {
        architecture: Some(voltwake_sim::powertrain::hybrid::Architecture::Gasoline),
        engine_max_power_w: Some(500.0),
        ..Default::default()
    };
    let mut sim = HybridSim::from_scene(&loaded, &double_factory, &cfg).unwrap();
    let r = run(&mut sim, None, None);
    assert!(
        matches!(&r.outcome, Outcome::EnergyExhausted { what, .. } if what.contains("engine")),
        "{:?}",
        r.outcome
    );
}

#[test]
fn wind_stronger_than_the_airspeed_is_reported() {
    let text = isr_text().replace("course_deg = 90.0\n\n[[hybrid.segments]]\nname = \"loiter_out\"", "course_deg = 90.0\nwind_from_deg = 0.0\nwind_speed_mps = 70.0\n\n[[hybrid.segments]]\nname = \"loiter_out\"");
    let loaded = scene_str(&text).unwrap();
    let mut sim =
        HybridSim::from_scene(&loaded, &double_factory, &HybridSimConfig::default()).unwrap();
    let r = run(&mut sim, None, None);
    assert!(
        matches!(&r.outcome, Outcome::Diverged { what, .. } if what.contains("dash_out") && what.contains("wind")),
        "{:?}",
        r.outcome
    );
}

#[test]
fn segment_field_errors_name_the_field() {
    let e = scene_str(&isr_text().replace(
        "duration_s = 30.0 # SPEC §5\n\n[[hybrid.segments]]\nname = \"transition_out\"",
        "duration_s = -3.0\n\n[[hybrid.segments]]\nname = \"transition_out\"",
    ))
    .unwrap_err()
    .to_string();
    assert!(e.contains("hybrid.segments[1].duration_s"), "{e}");
    let e = scene_str(&isr_text().replace(
        "reciprocal_of = \"loiter_out\"",
        "reciprocal_of = \"nowhere\"",
    ))
    .unwrap_err()
    .to_string();
    assert!(e.contains("reciprocal_of"), "{e}");
}

/// Issue 14: an engine `stroke_mm = 1e308` passed the positivity check and the Willans fit
/// looped forever on infinite piston speeds. Each implausible engine value is refused by field
/// name within a moment, and a fit handed non-finite test points refuses instead of iterating.
#[test]
fn implausible_engine_values_are_refused_by_field_without_hanging() {
    use voltwake_sim::powertrain::engine::{
        EngineGeometry, EngineTestPoint, fit_willans, load_engine_asset,
    };
    let d = tempfile::tempdir().unwrap();
    let src =
        std::fs::read_to_string(repo_root().join("assets/components/engine_si41_gasoline.toml"))
            .unwrap();
    assert!(
        load_engine_asset(&repo_root().join("assets/components/engine_si41_gasoline.toml")).is_ok()
    );
    for (from, to, field) in [
        ("stroke_mm = 77.0", "stroke_mm = 1e308", "stroke_mm"),
        (
            "displacement_l = 0.993",
            "displacement_l = 1e300",
            "displacement_l",
        ),
        ("stroke_mm = 77.0", "stroke_mm = 0.0", "stroke_mm"),
    ] {
        assert!(src.contains(from));
        let p = d.path().join("engine.toml");
        std::fs::write(&p, src.replacen(from, to, 1)).unwrap();
        let t0 = std::time::Instant::now();
        let e = load_engine_asset(&p).err().unwrap().to_string();
        assert!(
            e.contains(&format!("field `{field}`")) && e.contains("engine.toml"),
            "{e}"
        );
        assert!(t0.elapsed().as_secs_f64() < 2.0);
    }
    let geometry = EngineGeometry {
        displacement_m3: 1e-3,
        stroke_m: 1e305,
        revs_per_cycle: 2.0,
    };
    let points: Vec<EngineTestPoint> = (0..9)
        .map(|i| EngineTestPoint {
            speed_rad_s: 200.0 + 50.0 * (i / 3) as f64,
            torque_nm: 20.0 + 20.0 * (i % 3) as f64,
            fuel_kg_s: 1e-3 * (1 + i) as f64,
        })
        .collect();
    let e = fit_willans(&points, &geometry, 43e6)
        .unwrap_err()
        .to_string();
    assert!(e.contains("non-finite"), "{e}");
}
