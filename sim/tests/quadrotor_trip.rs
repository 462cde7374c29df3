//! Quadrotor trips (SPEC §4): the four 30 nmi scenes, the pack normalisation, bad input, speed.

use std::path::{Path, PathBuf};
use voltwake_sim::airframe::multirotor::MultirotorAero;
use voltwake_sim::mission::quadrotor_trip::study::{normalise_and_discharge, reference_packs};
use voltwake_sim::mission::quadrotor_trip::{Phase, plot::write_voltage_plot_png};
use voltwake_sim::powertrain::battery::{BatteryModel, PackTopology};
use voltwake_sim::powertrain::electrochem::{ElectrochemPack, load_cell_asset};
use voltwake_sim::runner::{Outcome, run};
use voltwake_sim::scenario::multirotor::{BatteryModelChoice, PowerNormalisation};
use voltwake_sim::scenario::{LoadedScene, load_scene};
use voltwake_sim::units::{G0_MPS2, ft_to_m};
use voltwake_sim::vehicle::quadrotor::{
    QuadrotorSim, asset::load_quadrotor_asset, build_quadrotor,
};

fn repo() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("..")
}

fn scene(alt: u32) -> LoadedScene {
    load_scene(&repo().join(format!("scenes/quadrotor_30nm_{alt}m.toml"))).expect("scene loads")
}

fn fly(loaded: &LoadedScene) -> (QuadrotorSim, voltwake_sim::runner::RunReport) {
    let mut sim = build_quadrotor(loaded).expect("builds");
    let report = run(&mut sim, None, None);
    (sim, report)
}

fn phase(metrics: &serde_json::Map<String, serde_json::Value>, name: &str) -> (f64, f64, f64) {
    let p = metrics["phases"]
        .as_array()
        .unwrap()
        .iter()
        .find(|p| p["name"] == name)
        .unwrap_or_else(|| panic!("phase {name}"));
    (
        p["duration_s"].as_f64().unwrap(),
        p["avg_power_kw"].as_f64().unwrap(),
        p["energy_kwh"].as_f64().unwrap(),
    )
}

/// All four scenes complete; phases are all flown in order, their durations and energies add
/// up to the totals, the vehicle lands on the KCCR pad, and the vertical segments take the
/// closed-form bang-bang time 2·√(15 m / 0.2 g).
#[test]
fn four_scenes_complete_with_consistent_phases() {
    let mut final_socs = vec![];
    for alt in [500, 1000, 2000, 3000] {
        let loaded = scene(alt);
        let (sim, r) = fly(&loaded);
        assert!(
            matches!(r.outcome, Outcome::Completed { .. }),
            "{alt}: {:?}",
            r.outcome
        );
        let m = &r.metrics;
        let names: Vec<&str> = sim.phase_log().iter().map(|(_, p)| p.name()).collect();
        assert_eq!(
            names,
            Phase::ALL.iter().map(|p| p.name()).collect::<Vec<_>>(),
            "{alt}"
        );
        let (mut dur, mut e) = (0.0, 0.0);
        for p in Phase::ALL {
            let (d, _, en) = phase(m, p.name());
            assert!(d > 0.0, "{alt} {}", p.name());
            dur += d;
            e += en;
        }
        let ft = m["flight_time_s"].as_f64().unwrap();
        assert!((dur - ft).abs() < 1e-6, "{alt}: {dur} vs {ft}");
        assert!((e - m["electric_energy_kwh"].as_f64().unwrap()).abs() < 1e-9);
        // the battery delivers the vehicle's energy scaled by the pack normalisation
        let scale = m["power_scale"].as_f64().unwrap();
        let battery = m["energy_used_kwh"].as_f64().unwrap();
        assert!(
            (battery - e * scale).abs() < 1e-6 * battery,
            "{alt}: {battery} vs {e} × {scale}"
        );
        let t_vert = 2.0 * (15.0 / (0.2 * G0_MPS2)).sqrt();
        let (d_to, _, _) = phase(m, "vertical_takeoff");
        let (d_ld, _, _) = phase(m, "vertical_landing");
        assert!(
            (d_to - t_vert).abs() <= 0.2 + 1e-9,
            "{alt}: take-off {d_to} vs {t_vert}"
        );
        assert!(
            (d_ld - t_vert).abs() <= 0.4 + 1e-9,
            "{alt}: landing {d_ld} vs {t_vert}"
        );
        let h_pad = ft_to_m(26.0);
        let h_end = m["final_alt_msl_m"].as_f64().unwrap();
        assert!((h_end - h_pad).abs() < 0.3, "{alt}: lands at {h_end} m");
        let d = m["route_distance_m"].as_f64().unwrap();
        let flown = m["distance_m"].as_f64().unwrap();
        assert_eq!(flown, m["distance_flown_m"].as_f64().unwrap());
        assert!((flown - d).abs() < 0.005 * d, "{alt}: flew {flown} of {d}");
        let soc = m["final_soc"].as_f64().unwrap();
        assert!(soc > 0.2 && soc < 0.95, "{alt}: {soc}");
        final_socs.push(soc);
        println!(
            "cruise {alt} m: {:.0} s, {:.1} kWh, final SOC {soc:.3}, V_br {:.1} m/s, V_climb {:.1} m/s; phases (s, kW, kWh): {}",
            ft,
            e,
            m["cruise_airspeed_mps"].as_f64().unwrap(),
            m["climb_airspeed_mps"].as_f64().unwrap(),
            Phase::ALL
                .iter()
                .map(|p| {
                    let (d, pw, en) = phase(m, p.name());
                    format!("{} {d:.0}/{pw:.0}/{en:.2}", p.name())
                })
                .collect::<Vec<_>>()
                .join(", ")
        );
    }
}

/// In the middle of the cruise the quasi-steady point mass flies the steady trim: its power
/// equals the closed-form level-flight power at the best-range speed (to 0.5 %).
#[test]
fn cruise_power_matches_steady_trim() {
    let (sim, r) = fly(&scene(1000));
    let p = r.series.get("power/electric_kw").unwrap();
    let ph = r.series.get("mission/phase").unwrap();
    let plan = sim.plan();
    let (t_c0, t_c1) = {
        let log = sim.phase_log();
        let i = log.iter().position(|(_, p)| *p == Phase::Cruise).unwrap();
        (log[i].0, log[i + 1].0)
    };
    let mid = 0.5 * (t_c0 + t_c1);
    let k = p.t_s.partition_point(|t| *t < mid);
    assert_eq!(ph.values[k], Phase::Cruise.index() as f64);
    let rho = voltwake_sim::atmosphere::Atmosphere::isa()
        .at(plan.cruise_alt_msl_m)
        .density_kg_m3;
    let steady = sim
        .aero
        .steady_power(rho, sim.mass_kg, plan.speeds.cruise_mps, 0.0)
        .total_w
        / sim.drive_efficiency
        / 1e3;
    assert!(
        (p.values[k] - steady).abs() < 0.005 * steady,
        "{} vs {steady}",
        p.values[k]
    );
}

/// The asset's numbers against the NASA Table 12 figures they were derived from or must
/// reproduce: FM 0.70 at the sizing condition, L/De = W·V/P ≈ 5.8 at 98 kt, the battery
/// energy 369 kWh of the 192S235P model-cell pack.
#[test]
fn asset_reproduces_reference_vehicle() {
    let path = repo().join("assets/aircraft/quadrotor_nasa_6pax.toml");
    let a = load_quadrotor_asset(&path).unwrap();
    let aero: MultirotorAero = a.aero();
    let m = a.mass.gross_mass_kg;
    let isa = voltwake_sim::atmosphere::Atmosphere::isa();
    // FM = ideal / actual hover power at 6,000 ft ISA, DGW
    let rho6 = isa.at(ft_to_m(6000.0)).density_kg_m3;
    let t = m * G0_MPS2;
    let ideal = t.powf(1.5) / (2.0 * rho6 * 4.0 * aero.disk_area_m2()).sqrt();
    let fm = ideal / aero.power(rho6, t, 0.0, 0.0).total_w;
    assert!((fm - 0.70).abs() < 1e-3, "FM {fm}");
    // L/De at 98 kt, 4,000 ft ISA (the TM mission's cruise altitude class)
    let rho4 = isa.at(ft_to_m(4000.0)).density_kg_m3;
    let v = 98.0 * 1852.0 / 3600.0;
    let p = aero.steady_power(rho4, m, v, 0.0).total_w;
    let l_de = t * v / p;
    assert!((l_de - 5.80).abs() < 0.5, "L/De {l_de}");
    println!("FM {fm:.3}, L/De at 98 kt 4000 ft {l_de:.2} (Table 12: 0.70, 5.80)");
    // battery energy of the pack
    let cell =
        load_cell_asset(&repo().join("assets/components/battery_electrochem_18650.toml")).unwrap();
    let pack = ElectrochemPack::new(cell.params, a.battery.topology, 1.0, 1.0).unwrap();
    let e_kwh = pack.nominal_voltage_v() * pack.capacity_ah() / 1e3;
    assert!((e_kwh - 369.4).abs() < 0.02 * 369.4, "{e_kwh} kWh");
}

/// The reference study's normalisation: with `cruise_c_rate` 0.6 on a 6S1P 22 A·h pack the
/// cruise draws ≈ 0.6 C (13.2 A) from it.
#[test]
fn normalised_scene_cruises_at_0_6_c() {
    let mut loaded = scene(1000);
    let mr = loaded.scene.multirotor.as_mut().unwrap();
    mr.battery.topology = Some(PackTopology {
        cells_series: 6,
        cells_parallel: 1,
        cell_capacity_scale: 22.0 / (7600.0 / 3600.0),
    });
    mr.power_normalisation = PowerNormalisation::CruiseCRate { c_rate: 0.6 };
    let (sim, r) = fly(&loaded);
    assert!(
        matches!(r.outcome, Outcome::Completed { .. }),
        "{:?}",
        r.outcome
    );
    assert!((sim.battery.model().capacity_ah() - 22.0).abs() < 1e-9);
    let i = r.series.get("battery/current_a").unwrap();
    let log = sim.phase_log();
    let k = log.iter().position(|(_, p)| *p == Phase::Cruise).unwrap();
    let mean = i.mean_between(log[k].0 + 30.0, log[k + 1].0).unwrap();
    let c = mean / 22.0;
    assert!((c - 0.6).abs() < 0.04, "cruise at {c:.3} C");
    println!(
        "6S1P 22 Ah normalised: power scale {:.3e}, cruise {c:.3} C, final SOC {:.3}",
        sim.power_scale, r.metrics["final_soc"]
    );
}

/// The study and its plot: both reference packs carry the same per-cell current history, so
/// the 10S50P voltage is 10/6 of the 6S1P one at every sample; the PNG is written.
#[test]
fn normalisation_study_and_plot() {
    let (sim, r) = fly(&scene(1000));
    assert!(matches!(r.outcome, Outcome::Completed { .. }));
    let cell = load_cell_asset(&repo().join("assets/components/battery_electrochem_18650.toml"))
        .unwrap()
        .params;
    let runs: Vec<_> = reference_packs(&cell)
        .into_iter()
        .map(|(label, topo)| {
            normalise_and_discharge(
                &label,
                sim.power_history(),
                sim.cruise_power_w,
                &cell,
                topo,
                0.6,
                5,
            )
            .unwrap()
        })
        .collect();
    assert_eq!(runs[0].voltage_v.len(), runs[1].voltage_v.len());
    for (a, b) in runs[0].voltage_v.iter().zip(&runs[1].voltage_v) {
        assert!((b / a - 10.0 / 6.0).abs() < 1e-9);
    }
    for run in &runs {
        assert!(run.eod_s.is_none(), "{}: EOD at {:?}", run.label, run.eod_s);
        assert!(run.final_soc > 0.3 && run.final_soc < 0.9);
        println!(
            "{}: scale {:.3e}, {:.1} A·h, cruise {:.2} A, final SOC {:.3}, V {:.2} → {:.2} V, {:.1} W·h",
            run.label,
            run.power_scale,
            run.capacity_ah,
            run.cruise_current_a,
            run.final_soc,
            run.voltage_v[0],
            run.voltage_v.last().unwrap(),
            run.energy_wh
        );
    }
    let phases: Vec<(f64, &str)> = sim
        .phase_log()
        .iter()
        .map(|(t, p)| (*t, p.name()))
        .collect();
    let out = Path::new(env!("CARGO_TARGET_TMPDIR")).join("quadrotor_pack_voltage.png");
    write_voltage_plot_png(&out, &runs, &phases).unwrap();
    let bytes = std::fs::read(&out).unwrap();
    assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n");
    assert!(bytes.len() > 10_000, "{} bytes", bytes.len());
    println!("voltage-over-time plot: {}", out.display());
}

/// A pack that cannot deliver the power ends the run with EnergyExhausted naming the phase
/// and the time, never a panic.
#[test]
fn weak_battery_reports_phase_and_time() {
    let mut loaded = scene(1000);
    loaded.scene.multirotor.as_mut().unwrap().battery.topology = Some(PackTopology::new(192, 20));
    let (_, r) = fly(&loaded);
    match &r.outcome {
        Outcome::EnergyExhausted { t_s, what } => {
            assert!(what.contains("phase `vertical_takeoff`"), "{what}");
            assert!(what.contains("cannot deliver"), "{what}");
            assert!(*t_s < 5.0);
            println!("{}", r.outcome.describe());
        }
        o => panic!("expected EnergyExhausted, got {o:?}"),
    }
    // the full pack, but charged to 20 % only: it runs down in flight
    let mut loaded = scene(3000);
    loaded.scene.aircraft.battery.initial_soc = 0.2;
    let (_, r) = fly(&loaded);
    match &r.outcome {
        Outcome::EnergyExhausted { t_s, what } => {
            assert!(what.contains("phase `"), "{what}");
            assert!(*t_s > 60.0, "{t_s}");
            println!("{}", r.outcome.describe());
        }
        o => panic!("expected EnergyExhausted, got {o:?}"),
    }
}

/// Bad scene fields are refused with the field named.
#[test]
fn bad_sections_are_refused() {
    let mut loaded = scene(500);
    loaded.scene.multirotor.as_mut().unwrap().to = "KXXX".into();
    let e = build_quadrotor(&loaded).unwrap_err().to_string();
    assert!(e.contains("multirotor.to"), "{e}");
    let mut loaded = scene(500);
    loaded.scene.multirotor.as_mut().unwrap().cruise_alt_msl_m = 100.0; // below the approach gate
    let e = build_quadrotor(&loaded).unwrap_err().to_string();
    assert!(e.contains("multirotor.cruise_alt_msl_m"), "{e}");
    let mut loaded = scene(500);
    let mr = loaded.scene.multirotor.as_mut().unwrap();
    mr.battery.model = BatteryModelChoice::Ecm;
    mr.battery.topology = Some(PackTopology {
        cells_series: 6,
        cells_parallel: 1,
        cell_capacity_scale: 6.0,
    });
    let e = build_quadrotor(&loaded).unwrap_err().to_string();
    assert!(e.contains("cell_capacity_scale"), "{e}");
    let mut loaded = scene(500);
    loaded
        .scene
        .multirotor
        .as_mut()
        .unwrap()
        .power_normalisation = PowerNormalisation::CruiseCRate { c_rate: -1.0 };
    let e = build_quadrotor(&loaded).unwrap_err().to_string();
    assert!(e.contains("c_rate"), "{e}");
}

/// The Shepherd and equivalent-circuit models fly the same trip; a headwind costs time and energy; runs repeat
/// bit for bit.
#[test]
fn other_battery_models_headwind_and_determinism() {
    let base = scene(1000);
    let (_, r0) = fly(&base);
    let (_, r0b) = fly(&base);
    assert_eq!(r0.metrics, r0b.metrics);
    let mut s = base.clone();
    s.scene.multirotor.as_mut().unwrap().battery.model = BatteryModelChoice::Shepherd;
    let (_, rs) = fly(&s);
    assert!(
        matches!(rs.outcome, Outcome::Completed { .. }),
        "{:?}",
        rs.outcome
    );
    let e0 = r0.metrics["electric_energy_kwh"].as_f64().unwrap();
    let es = rs.metrics["electric_energy_kwh"].as_f64().unwrap();
    assert!(
        (e0 - es).abs() < 1e-9 * e0,
        "the vehicle's energy does not depend on the pack model"
    );
    let mut c = base.clone();
    c.scene.multirotor.as_mut().unwrap().battery.model = BatteryModelChoice::Ecm;
    let (_, rc) = fly(&c);
    assert!(
        matches!(rc.outcome, Outcome::Completed { .. }),
        "{:?}",
        rc.outcome
    );
    assert!((rc.metrics["electric_energy_kwh"].as_f64().unwrap() - e0).abs() < 1e-9 * e0);
    println!(
        "final SOC: electrochem {:.3}, shepherd {:.3}, ecm {:.3}",
        r0.metrics["final_soc"].as_f64().unwrap(),
        rs.metrics["final_soc"].as_f64().unwrap(),
        rc.metrics["final_soc"].as_f64().unwrap()
    );
    let mut w = base.clone();
    // KSQL → KCCR is towards ≈ 18°: a wind from 18° is a headwind
    w.scene.wind.speed_kt = 20.0;
    w.scene.wind.from_deg = 18.0;
    let (_, rw) = fly(&w);
    assert!(
        matches!(rw.outcome, Outcome::Completed { .. }),
        "{:?}",
        rw.outcome
    );
    let tw = rw.metrics["flight_time_s"].as_f64().unwrap();
    let t0 = r0.metrics["flight_time_s"].as_f64().unwrap();
    assert!(tw > t0 * 1.1, "{tw} vs {t0}");
    assert!(rw.metrics["electric_energy_kwh"].as_f64().unwrap() > e0 * 1.05);
}

/// This thread's CPU time (user + system) on Linux, s; `None` elsewhere. Used so the benchmark
/// measures the work, not the waiting on a shared machine.
fn thread_cpu_s() -> Option<f64> {
    let s = std::fs::read_to_string("/proc/thread-self/stat").ok()?;
    let rest = s.get(s.rfind(')')? + 2..)?;
    let f: Vec<&str> = rest.split_whitespace().collect();
    let ticks = f.get(11)?.parse::<f64>().ok()? + f.get(12)?.parse::<f64>().ok()?;
    Some(ticks / 100.0) // USER_HZ = 100 on Linux
}

/// Ten repeated 30 nmi missions all complete; their cost is printed (build + run with in-memory
/// recording, CPU time from the thread's clock). The speed target (≤ 50 ms on one core) is a
/// benchmark (`voltwake bench --all`, BENCHMARKS.md), not asserted here.
#[test]
fn mission_speed() {
    let loaded = scene(1000);
    let n = 10;
    let c0 = thread_cpu_s();
    let t0 = std::time::Instant::now();
    for _ in 0..n {
        let mut sim = build_quadrotor(&loaded).unwrap();
        let r = run(&mut sim, None, None);
        assert!(matches!(r.outcome, Outcome::Completed { .. }));
    }
    let wall_ms = t0.elapsed().as_secs_f64() * 1e3 / n as f64;
    match (c0, thread_cpu_s()) {
        (Some(a), Some(b)) => {
            let cpu_ms = (b - a) * 1e3 / n as f64;
            println!(
                "30 nmi quadrotor mission: {cpu_ms:.1} ms CPU, {wall_ms:.1} ms wall (mean of {n})"
            );
        }
        _ => println!("30 nmi quadrotor mission: {wall_ms:.1} ms wall (mean of {n}; no CPU clock)"),
    }
}

/// The default vehicle pack's maximum power E²/(4R) (≈ 1.7 MW) is several times the largest
/// mission power (the 0.2 g take-off, ≈ 0.42 MW).
#[test]
fn vehicle_pack_has_power_margin() {
    let loaded = scene(500);
    let (sim, r) = fly(&loaded);
    let b = sim.battery.model();
    let fresh = build_quadrotor(&loaded).unwrap();
    let b0 = fresh.battery.model();
    let e = b0.open_circuit_voltage_v();
    let res = e - b0.terminal_voltage_v(1.0);
    let p_max = e * e / (4.0 * res);
    let p_mission = r.metrics["max_power_kw"].as_f64().unwrap() * 1e3;
    assert!(p_max > 3.0 * p_mission, "{p_max} vs {p_mission}");
    assert!(b.soc() < b0.soc());
}
