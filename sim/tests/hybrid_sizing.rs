//! Hybrid sizing sweep on the SPEC §5 tilt tri-rotor ISR mission: 9 HF × 4 architectures.

mod hybrid_support;
use hybrid_support::*;
use voltwake_sim::mission::hybrid_sizing::{parse_hf_range, sweep};
use voltwake_sim::powertrain::hybrid::Architecture;

#[test]
fn sweep_sizes_every_architecture_and_hf() {
    let loaded = scene("uav_tilt_trirotor_isr.toml");
    let hfs = parse_hf_range("0.1:0.9:9").unwrap();
    assert_eq!(hfs.len(), 9);
    assert!((hfs[4] - 0.5).abs() < 1e-12);
    let (t0, c0) = (std::time::Instant::now(), process_cpu_s());
    let s = sweep(&loaded, &hfs, &double_factory).unwrap();
    let secs = t0.elapsed().as_secs_f64();
    // the sweep runs on rayon's pool: its CPU time summed over threads is what one core would
    // need (the machine is shared, so wall time says little)
    let cpu = match (c0, process_cpu_s()) {
        (Some(a), Some(b)) => b - a,
        _ => secs,
    };
    println!("sweep: {secs:.2} s wall, {cpu:.2} s CPU (all threads)");
    println!(
        "sweep of {} designs in {secs:.2} s; peak shaft power {:.2} kW",
        s.results.len(),
        s.peak_shaft_power_w * 1e-3
    );
    for r in &s.results {
        println!(
            "{:9} HF {:.2} (req {:.2}): EM {:5.2} kW ICE {:5.2} kW | prop {:5.2} kg fuel {:5.2} kg batt {:5.2} kg ({:2}P) | endurance {:5.2} h range {:6.0} km {} {}",
            r.architecture.name(),
            r.hf,
            r.hf_requested,
            r.motor_power_w * 1e-3,
            r.engine_power_w * 1e-3,
            r.propulsion_mass_kg,
            r.fuel_mass_kg,
            r.battery_mass_kg,
            r.battery_cells_parallel,
            r.endurance_s / 3600.0,
            r.range_m * 1e-3,
            if r.feasible { "ok" } else { "INFEASIBLE:" },
            r.note
        );
    }
    assert_eq!(s.results.len(), 36);
    // Its speed is a benchmark figure (printed above, BENCHMARKS.md), not a timed assertion: on
    // the shared 2-core machines even the CPU time moves with the load (5.09 s at load 3.4
    // against ≈ 3 s quiet).
    let sz = voltwake_sim::vehicle::hybrid::HybridAircraftAsset::load(
        &repo_root().join("assets/aircraft/uav_tilt_trirotor.toml"),
    )
    .unwrap()
    .sizing
    .unwrap();
    for r in &s.results {
        // the mass budget closes at the MTOM when a design is feasible
        if r.feasible {
            let total = sz.fixed_mass_kg
                + r.propulsion_mass_kg
                + r.battery_mass_kg
                + r.fuel_mass_kg
                + r.fuel_system_mass_kg;
            assert!((total - 25.0).abs() < 1e-6, "{total}");
        }
        // HF of the sized powertrain = the one asked for (series, parallel)
        match r.architecture {
            Architecture::Series | Architecture::Parallel => {
                assert!((r.hf - r.hf_requested).abs() < 1e-9)
            }
            Architecture::Electric => assert_eq!(r.hf, 1.0),
            Architecture::Gasoline => assert_eq!(r.hf, 0.0),
        }
    }
    // battery-electric cannot fly the 4 h loiter at 25 kg; some hybrid does
    let electric = s
        .results
        .iter()
        .find(|r| r.architecture == Architecture::Electric)
        .unwrap();
    assert!(!electric.feasible || electric.endurance_s < 4.0 * 3600.0);
    assert!(s.results.iter().any(|r| matches!(
        r.architecture,
        Architecture::Series | Architecture::Parallel
    ) && r.feasible
        && r.endurance_s > 4.0 * 3600.0));
}
