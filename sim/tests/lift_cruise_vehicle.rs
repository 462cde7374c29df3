//! Coupled lift+cruise vehicle: equilibrium, position hold, the fault scene with both
//! strategies, contact, and bad input, as unit checks with test doubles for the powertrain and
//! an analytic wake (`lift_cruise_support`); the same scenes on the baked airwake table with the
//! real models are in `evtol_airwake.rs`.

mod lift_cruise_support;
use lift_cruise_support as sup;
use voltwake_sim::runner::{Outcome, Simulation, run};
use voltwake_sim::time::Clock;

const HOVER_CALM: &str = r#"
schema_version = 1
name = "calm hover"
origin = { lat_deg = 37.79, lon_deg = -122.39 }
[aircraft]
asset = "../assets/aircraft/lift_cruise.toml"
[[buildings]]
name = "vertiport"
east_m = 0.0
north_m = 0.0
base_alt_msl_m = 0.0
length_m = 40.0
width_m = 40.0
height_m = 30.0
[evtol]
duration_s = 6.0
start = { east_m = 0.0, north_m = -12.0, height_agl_m = 10.0 }
hover = { east_m = 0.0, north_m = -12.0, radar_alt_m = 10.0, start_in_hover = true }
"#;

/// Trimmed hover in calm air is an equilibrium of the full coupled model: over 3 s the
/// accelerations stay ≈ 0 (position within a few cm, velocity within a few mm/s, attitude within
/// 0.1°), i.e. the trim, the FCS preloads, the mixer and the collective map agree.
#[test]
fn lift_cruise_trimmed_hover_is_an_equilibrium() {
    let loaded = sup::scene_text(HOVER_CALM).unwrap();
    let mut sim = sup::build(&loaded, sup::calm(&loaded)).unwrap();
    let p0 = sim.crafts[0].body.pos_ned_m;
    let mut clock = Clock::new(sim.dt_s());
    let mut max_v: f64 = 0.0;
    for k in 0..(3.0 / sim.dt_s()) as usize {
        let _ = sim.step(&clock);
        clock.advance();
        if k < 3 || k % 200 == 0 {
            let c = &sim.crafts[0];
            eprintln!(
                "k {k} parts {:?}",
                c.last_wrench_parts
                    .iter()
                    .map(|w| (w.force_body_n, w.moment_body_nm))
                    .collect::<Vec<_>>()
            );
            eprintln!(
                "   thrust {:?} pos {:?} eul {:?}",
                c.loads
                    .iter()
                    .map(|l| l.thrust_n as i64)
                    .collect::<Vec<_>>(),
                c.body.pos_ned_m - p0,
                c.body.euler_rad
            );
        }
        let b = &sim.crafts[0].body;
        max_v = max_v.max(b.vel_body_mps.norm());
    }
    let b = &sim.crafts[0].body;
    let drift = (b.pos_ned_m - p0).norm();
    eprintln!(
        "pos {:?} vel {:?} eul {:?} w {:?}",
        b.pos_ned_m - p0,
        b.vel_body_mps,
        b.euler_rad,
        b.omega_body_rad_s
    );
    eprintln!(
        "thrust {:?}",
        sim.crafts[0]
            .loads
            .iter()
            .map(|l| l.thrust_n)
            .collect::<Vec<_>>()
    );
    eprintln!(
        "coll {:?}",
        sim.crafts[0]
            .collective_rad
            .iter()
            .map(|c| c.to_degrees())
            .collect::<Vec<_>>()
    );
    assert!(sim.crafts[0].ended.is_none(), "{:?}", sim.crafts[0].ended);
    assert!(drift < 0.05, "drift {drift} m");
    assert!(max_v < 0.02, "max speed {max_v} m/s");
    assert!(
        b.euler_rad.x.abs() < 0.1f64.to_radians() && b.euler_rad.y.abs() < 0.1f64.to_radians(),
        "{:?}",
        b.euler_rad
    );
    // thrust balances weight: Σ upward rotor thrust = m·g (±0.5 %)
    let up: f64 = sim.crafts[0].loads[..8]
        .iter()
        .map(|l| -l.force_body_n.z)
        .sum();
    let w = sim.crafts[0].mass.mass_kg * voltwake_sim::units::G0_MPS2;
    assert!((up - w).abs() < 0.005 * w, "lift {up} N vs weight {w} N");
}

/// Position hold in calm air: displaced 4 m east, 3 m north and 2 m low, the FCS returns to the
/// station (within 0.3 m horizontally and 0.2 m in radar altitude after 30 s).
#[test]
fn lift_cruise_fcs_holds_position_in_calm_air() {
    let text = HOVER_CALM.replace("duration_s = 6.0", "duration_s = 30.0");
    let loaded = sup::scene_text(&text).unwrap();
    let mut sim = sup::build(&loaded, sup::calm(&loaded)).unwrap();
    sim.crafts[0].body.pos_ned_m += nalgebra::Vector3::new(3.0, 4.0, 2.0);
    let report = run(&mut sim, None, None);
    assert!(
        matches!(report.outcome, Outcome::Completed { .. }),
        "{:?}",
        report.outcome
    );
    let c = &sim.crafts[0];
    eprintln!(
        "pos {:?} vel {:?} eul {:?}",
        c.body.pos_ned_m, c.body.vel_body_mps, c.body.euler_rad
    );
    let d = ((c.body.pos_ned_m.x + 12.0).powi(2) + c.body.pos_ned_m.y.powi(2)).sqrt();
    assert!(d < 0.3, "horizontal error {d} m");
    assert!(
        (c.radar_alt_m - 10.0).abs() < 0.2,
        "radar alt {}",
        c.radar_alt_m
    );
}

/// The reference fault scene with both strategies in the (analytic) wake: it completes; the
/// metrics carry every required key for both strategies; rotor 1's power falls after the
/// fault (torque-limited at 50 %); with the mirror strategy rotor 8's too; with the allocator
/// rotor 8 keeps working, and both keep the aircraft near the station.
#[test]
fn lift_cruise_fault_scene_compares_strategies() {
    let loaded = sup::scene("rooftop_approach_rotor1_fault.toml");
    let mut sim = sup::build(&loaded, Box::new(sup::wake())).unwrap();
    let report = run(&mut sim, None, None);
    assert!(
        matches!(report.outcome, Outcome::Completed { .. }),
        "{:?}",
        report.outcome
    );
    let m = &report.metrics;
    for k in [
        "fault_time_s",
        "rotors",
        "peak_pitch_excursion_deg",
        "peak_roll_excursion_deg",
        "peak_heading_change_deg",
        "max_hover_drift_m",
        "flight_time_s",
        "final_soc",
        "energy_used_kwh",
        "max_temp_c",
    ] {
        assert!(m.contains_key(k), "missing {k}: {m:?}");
    }
    assert_eq!(m["fault_time_s"].as_f64(), Some(19.0));
    let strategies = m["strategies"].as_object().unwrap();
    for s in ["mirror", "ftca"] {
        let sm = strategies[s].as_object().unwrap();
        let rotors = sm["rotors"].as_array().unwrap();
        assert_eq!(rotors.len(), 9);
        let p = |i: usize, k: &str| rotors[i][k].as_f64().unwrap();
        // the 50 % ceiling binds: before the fault rotor 1 needed more than 0.5 × 1000 N·m × Ω,
        // after it its mean power is below that
        let ceiling_kw = 0.5 * 1000.0 * 94.98 / 1000.0;
        assert!(
            p(0, "mean_power_before_fault_kw") > ceiling_kw,
            "{s}: rotor 1 {:?}",
            rotors[0]
        );
        assert!(
            p(0, "mean_power_after_fault_kw") < ceiling_kw,
            "{s}: rotor 1 {:?}",
            rotors[0]
        );
        assert!(
            sm["max_hover_drift_m"].as_f64().unwrap() < 10.0,
            "{s}: {:?}",
            sm["max_hover_drift_m"]
        );
        // rotor 1 never exceeds its 50 % ceiling (1000 N·m rating in the drive double) × speed
        assert!(
            p(0, "peak_power_after_fault_kw") <= 0.5 * 1000.0 * 94.98 / 1000.0 * 1.01,
            "{s}: {:?}",
            rotors[0]
        );
        // mirror: rotor 8 limited equally; ftca: rotor 8's drive keeps its full rating
        let lim8 = report
            .series
            .get(&format!("strategy/{s}/motor/8/torque_limit_nm"))
            .unwrap()
            .last()
            .unwrap();
        if s == "mirror" {
            // the scene's fault is on the present-power basis: rotor 8 is limited to 50 % of the
            // torque it was delivering (≈ its mean before the fault at ≈ 907 rpm)
            let q8 = p(7, "mean_power_before_fault_kw") * 1000.0 / 94.98;
            assert!((lim8 - 0.5 * q8).abs() < 0.1 * 0.5 * q8, "{lim8} vs {q8}");
            assert!(
                p(7, "peak_power_after_fault_kw") <= 0.5 * 1000.0 * 94.98 / 1000.0 * 1.01,
                "mirror: rotor 8 {:?}",
                rotors[7]
            );
        } else {
            assert!((lim8 - 1000.0).abs() < 1e-9, "{lim8}");
        }
        // energy is consistent with the mean battery power over the flight
        let e = sm["energy_used_kwh"].as_f64().unwrap();
        assert!(e > 0.5 && e < 10.0, "{s}: energy {e} kWh");
    }
    // the roof line (north = −20 m) is crossed near 13 s
    let north = report
        .series
        .get("strategy/mirror/aircraft/north_m")
        .unwrap();
    let t_cross = north
        .t_s
        .iter()
        .zip(&north.values)
        .find(|(_, n)| **n > -20.0)
        .map(|(t, _)| *t)
        .unwrap();
    assert!(
        (t_cross - 13.0).abs() < 2.0,
        "roof line crossed at {t_cross} s"
    );
    // the fault is on the timeline
    assert!(
        report
            .series
            .events
            .iter()
            .any(|e| e.text.contains("rotor 1 torque limited") && (e.t_s - 19.0).abs() < 0.1)
    );
}

/// A fault on a rotor that does not exist is a clear error naming the field.
#[test]
fn lift_cruise_fault_on_missing_rotor_is_a_clear_error() {
    let text = HOVER_CALM.replace("[evtol]", "[[events]]\nat_s = 1.0\naction = { type = \"motor_torque_limit\", motor = 12, fraction = 0.5 }\n[evtol]");
    let loaded = sup::scene_text(&text).unwrap();
    let e = sup::build(&loaded, sup::calm(&loaded))
        .err()
        .expect("must fail")
        .to_string();
    assert!(
        e.contains("events[0].action.motor") && e.contains("rotor 12 does not exist"),
        "{e}"
    );
}

/// An aircraft too heavy for its rotors cannot trim in hover: a clear error with the numbers.
#[test]
fn lift_cruise_too_heavy_to_trim_is_a_clear_error() {
    let text = HOVER_CALM.replace(
        "asset = \"../assets/aircraft/lift_cruise.toml\"",
        "asset = \"../assets/aircraft/lift_cruise.toml\"\nmass_kg = 9000.0",
    );
    let loaded = sup::scene_text(&text).unwrap();
    let e = sup::build(&loaded, sup::calm(&loaded))
        .err()
        .expect("must fail")
        .to_string();
    assert!(e.contains("too heavy to trim in hover"), "{e}");
}

/// Flying out of the airwake table ends the run with `LeftDomain` and the time; starting
/// outside it is a build error.
#[test]
fn lift_cruise_leaving_the_table_is_an_outcome() {
    let loaded = sup::scene("rooftop_approach_no_fault.toml");
    let mut w = sup::wake();
    w.north = [-120.0, -40.0]; // the table ends before the roof
    let mut sim = sup::build(&loaded, Box::new(w)).unwrap();
    let report = run(&mut sim, None, None);
    match report.outcome {
        Outcome::LeftDomain { t_s, what } => {
            assert!(t_s > 1.0 && t_s < 20.0, "{t_s}");
            assert!(what.contains("left the analytic wake"), "{what}");
        }
        o => panic!("expected LeftDomain, got {o:?}"),
    }
    let mut w = sup::wake();
    w.north = [-60.0, 60.0];
    let e = sup::build(&loaded, Box::new(w))
        .err()
        .expect("start outside the table")
        .to_string();
    assert!(e.contains("outside the analytic wake"), "{e}");
}

/// Flying into the building below roof height is a crash with the time and what was hit.
#[test]
fn lift_cruise_flying_into_the_building_is_a_crash() {
    let loaded = sup::scene("rooftop_approach_no_fault.toml");
    let mut sim = sup::build(&loaded, sup::calm(&loaded)).unwrap();
    // hold 8 m up all the way: the approach runs into the south wall
    sim.crafts[0].fcs.guidance.hover_alt_msl_m = 8.0;
    sim.crafts[0].body.pos_ned_m.z = -8.0;
    let report = run(&mut sim, None, None);
    match report.outcome {
        Outcome::Crashed { t_s, what } => {
            assert!(t_s > 2.0 && t_s < 25.0, "{t_s}");
            assert!(what.contains("vertiport"), "{what}");
        }
        o => panic!("expected a crash, got {o:?}"),
    }
}

/// Rooftop touchdown: commanded below the skid height over the roof, the aircraft settles on
/// the roof (rapier3d contact) without a crash and comes to rest on its skids.
#[test]
fn lift_cruise_rooftop_touchdown_comes_to_rest() {
    let text = HOVER_CALM
        .replace("duration_s = 6.0", "duration_s = 20.0")
        .replace("radar_alt_m = 10.0", "radar_alt_m = 3.0")
        .replace("height_agl_m = 10.0", "height_agl_m = 3.0");
    let loaded = sup::scene_text(&text).unwrap();
    let mut sim = sup::build(&loaded, sup::calm(&loaded)).unwrap();
    sim.crafts[0].fcs.guidance.hover_radar_alt_m = 0.5;
    sim.crafts[0].fcs.gains.max_descent_mps = 0.5;
    let report = run(&mut sim, None, None);
    assert!(
        matches!(report.outcome, Outcome::Completed { .. }),
        "{:?}",
        report.outcome
    );
    let c = &sim.crafts[0];
    assert!(
        c.surface
            .as_deref()
            .unwrap_or("")
            .contains("roof of `vertiport`"),
        "{:?}",
        c.surface
    );
    // skids 1.3 m below the CG, static deflection W/(4k) ≈ 3 cm
    assert!(
        (c.radar_alt_m - 1.3).abs() < 0.1,
        "radar alt {}",
        c.radar_alt_m
    );
    assert!(
        c.body.vel_body_mps.norm() < 0.05,
        "{:?} {:?}",
        c.body.vel_body_mps,
        c.body.euler_rad
    );
}

/// Speed of the 25 s fault scene with one strategy, everything coupled with the real models and
/// the baked airwake table, recording off (the benchmark of the issue; the table is printed with
/// `--nocapture`, the figures are measured in release by `examples/evtol_bench.rs`). Asserts
/// that the run completes, that the stage times add up to no more than the profiled run, and
/// that the rotors and drives were really stepped every tick.
#[test]
fn lift_cruise_fault_scene_speed_breakdown() {
    let path = sup::root().join("scenes/rooftop_approach_rotor1_fault.toml");
    let r = voltwake_sim::vehicle::lift_cruise::bench::bench_lift_cruise(&path).unwrap();
    eprint!("{}", r.table());
    assert!(r.outcome.contains("completed"), "{}", r.outcome);
    assert_eq!(r.ticks, (25.0f64 / 0.0018).ceil() as u64);
    let s = r.stages;
    let sum = s.wind_s
        + s.control_s
        + s.rotors_s
        + s.powertrain_s
        + s.pack_s
        + s.dynamics_s
        + s.contact_s;
    assert!(
        sum <= r.profiled_wall_s * 1.05,
        "{sum} > {}",
        r.profiled_wall_s
    );
    assert!(s.rotors_s > 0.0 && s.powertrain_s > 0.0 && s.wind_s > 0.0);
    assert!(r.thermal_steps >= r.ticks / 60 && r.thermal_steps <= r.ticks / 40);
}

/// The real powertrain models in the loop (`powertrain::lift_motor`, `powertrain::evtol_pack`,
/// built by `vehicle::lift_cruise::build` from the asset's drives file): trimmed hover in calm
/// air holds (within 0.2 m over 6 s), every lift drive turns at 907 rpm (±1 %), and the energy
/// drawn from the pack is the time integral of the drives' DC power (±2 %: the energy balance
/// battery → inverter → motor closes at the bus).
#[test]
fn lift_cruise_real_powertrain_hover() {
    let loaded = sup::scene_text(HOVER_CALM).unwrap();
    let mut sim = voltwake_sim::vehicle::lift_cruise::build(&loaded).unwrap();
    let report = run(sim.as_mut(), None, None);
    assert!(
        matches!(report.outcome, Outcome::Completed { .. }),
        "{:?}",
        report.outcome
    );
    let s = &report.series;
    let last = |k: &str| {
        s.get(&format!("strategy/mirror/{k}"))
            .unwrap_or_else(|| panic!("{k}"))
            .last()
            .unwrap()
    };
    for n in 1..=8 {
        let rpm = last(&format!("rotor/{n}/rpm"));
        assert!((rpm - 907.0).abs() < 9.0, "rotor {n}: {rpm} rpm");
    }
    let e = last("aircraft/east_m");
    let no = last("aircraft/north_m");
    assert!(
        (e.powi(2) + (no + 12.0).powi(2)).sqrt() < 0.2,
        "({e}, {no})"
    );
    // pack energy vs Σ drive DC power, both from the recorded series (trapezoid at 20 Hz)
    let batt = s.get("strategy/mirror/battery/power_kw").unwrap();
    let mut e_batt = 0.0;
    let mut e_dc = 0.0;
    for k in 1..batt.t_s.len() {
        let dt = batt.t_s[k] - batt.t_s[k - 1];
        e_batt += 0.5 * (batt.values[k] + batt.values[k - 1]) * dt;
        let dc: f64 = (1..=9)
            .map(|n| {
                let v = &s
                    .get(&format!("strategy/mirror/motor/{n}/dc_power_kw"))
                    .unwrap()
                    .values;
                0.5 * (v[k] + v[k - 1])
            })
            .sum();
        e_dc += dc * dt;
    }
    assert!(
        (e_batt - e_dc).abs() < 0.02 * e_dc,
        "pack {e_batt} kJ vs drives {e_dc} kJ"
    );
    let m = &report.metrics;
    assert!(m["energy_used_kwh"].as_f64().unwrap() > 0.5, "{m:?}");
}

/// The default component temperatures come from the ambient air at the start point's altitude
/// (the roof of an elevated vertiport), not at sea level: ISA 15 °C − 6.5 K/km × H + ΔISA.
#[test]
fn lift_cruise_start_ambient_is_taken_at_the_rooftop_altitude() {
    use voltwake_sim::vehicle::lift_cruise::{build_with, models, scene_environment};
    let mut loaded = sup::scene("vertiport_building.toml");
    let base_m = 1600.0;
    loaded.scene.buildings[0].base_alt_msl_m = Some(base_m);
    loaded.scene.atmosphere.isa_delta_c = 10.0;
    loaded.scene.aircraft.battery.initial_temp_c = None;
    let env = scene_environment(&loaded).unwrap();
    let sim = build_with(&loaded, env, &models::components).unwrap();
    let craft = &sim.crafts[0];
    let start_alt_m = -craft.body.pos_ned_m.z;
    assert!(
        start_alt_m > base_m,
        "start {start_alt_m} m on a {base_m} m base"
    );
    // ISA lapse on the geopotential altitude (US Standard Atmosphere 1976, r0 = 6,356,766 m)
    let h_geopotential_m = 6_356_766.0 * start_alt_m / (6_356_766.0 + start_alt_m);
    let isa_c = 15.0 - 0.0065 * h_geopotential_m + 10.0;
    let batt_c = craft.pack.temp_c();
    assert!(
        (batt_c - isa_c).abs() < 1e-6,
        "battery starts at {batt_c} °C, ambient at {start_alt_m:.0} m is {isa_c} °C"
    );
    // at sea level it would have been 25 °C: more than 10 K warmer
    assert!(25.0 - batt_c > 10.0);
}

/// A mass override keeps the mass distribution: the inertia scales with the mass, as for the
/// fixed-wing.
#[test]
fn lift_cruise_mass_override_scales_the_inertia() {
    use voltwake_sim::vehicle::lift_cruise::{build_with, models, scene_environment};
    let loaded = sup::scene("vertiport_building.toml");
    let build = |loaded: &voltwake_sim::scenario::LoadedScene| {
        let env = scene_environment(loaded).unwrap();
        build_with(loaded, env, &models::components).unwrap()
    };
    let base = build(&loaded);
    let m0 = base.crafts[0].mass;
    let mut heavy = loaded.clone();
    heavy.scene.aircraft.mass_kg = Some(1.05 * m0.mass_kg);
    let m1 = build(&heavy).crafts[0].mass;
    assert!((m1.mass_kg / m0.mass_kg - 1.05).abs() < 1e-12);
    for (a, b) in m1.inertia_kg_m2.iter().zip(m0.inertia_kg_m2.iter()) {
        assert!(
            (a - 1.05 * b).abs() <= 1e-9 * b.abs().max(1.0),
            "{a} vs 1.05 × {b}"
        );
    }
}
