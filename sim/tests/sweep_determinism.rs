//! Sweeps give the same results on 1 thread, on 2 threads and as 3 merged shards (byte-identical
//! `runs.csv` and `summary.json`), grid and Latin hypercube; and the results follow the physics
//! the way they must (a smaller battery ends a mission at a lower SOC).

use std::path::{Path, PathBuf};
use voltwake_sim::mission::sweep::{
    self, Design, RUNS_CSV, SUMMARY, Shard, SweepOptions, SweepSpec, parse_vary,
};
use voltwake_sim::runner::RunControl;
use voltwake_sim::scenario::fixtures::route_scene_toml;

fn repo() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("..")
}

/// A two-minute hop (climb then cruise) with no terrain: quick to run many times.
fn scene(dir: &Path) -> PathBuf {
    let text = route_scene_toml(
        "sweep test hop",
        &repo().join("assets/aircraft/velis_electro.toml"),
        2000.0,
        r#"[[route.segments]]
type = "climb"
airspeed_kias = 75.0
climb_rate_fpm = 300.0
to_alt_ft = 2500.0
heading_deg = 0.0
[[route.segments]]
type = "cruise"
airspeed_kias = 90.0
heading_deg = 0.0
duration_s = 60.0
"#,
    );
    let p = dir.join("hop.toml");
    std::fs::write(&p, text).unwrap();
    p
}

fn spec(scene: &Path, design: Design) -> SweepSpec {
    SweepSpec {
        scene: scene.to_path_buf(),
        variables: vec![
            // (colder, an aged pack is power-limited below the climb: a valid `ended` run, but
            // this test compares completed flights)
            parse_vary("atmosphere.isa_delta_c=0:30:3").unwrap(),
            parse_vary("aircraft.battery.soh=0.8:1.0:2").unwrap(),
        ],
        design,
        metric: "final_soc".into(),
    }
}

fn run(spec: &SweepSpec, out: &Path, threads: usize, shard: Option<Shard>) {
    let opts = SweepOptions {
        out_dir: out.to_path_buf(),
        threads: Some(threads),
        shard,
        plots: true,
    };
    let r = sweep::run_sweep(spec, &opts, &RunControl::default(), &|_| {}).unwrap();
    assert!(!r.interrupted);
}

fn read(p: PathBuf) -> String {
    std::fs::read_to_string(&p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

#[test]
fn one_thread_two_threads_and_three_merged_shards_agree() {
    let tmp = tempfile::tempdir().unwrap();
    let scene = scene(tmp.path());
    let s = spec(&scene, Design::Grid);
    let one = tmp.path().join("one");
    let two = tmp.path().join("two");
    run(&s, &one, 1, None);
    run(&s, &two, 2, None);
    let mut shards = Vec::new();
    for k in 0..3 {
        let d = tmp.path().join(format!("shard{k}"));
        run(&s, &d, 1, Some(Shard { index: k, count: 3 }));
        shards.push(d);
    }
    let merged = tmp.path().join("merged");
    let dirs: Vec<&Path> = shards.iter().map(|d| d.as_path()).collect();
    let summary = sweep::merge(&dirs, &merged, true).unwrap();
    assert_eq!(summary.missing, 0);
    assert_eq!(summary.runs_done, 6);

    let csv1 = read(one.join(RUNS_CSV));
    assert_eq!(csv1, read(two.join(RUNS_CSV)), "1 vs 2 threads");
    assert_eq!(
        csv1,
        read(merged.join(RUNS_CSV)),
        "1 thread vs merged shards"
    );
    assert_eq!(read(one.join(SUMMARY)), read(two.join(SUMMARY)));
    assert_eq!(read(one.join(SUMMARY)), read(merged.join(SUMMARY)));
    // Each shard holds its slice only: runs 0,3 / 1,4 / 2,5.
    let rows = |d: &Path| -> Vec<String> {
        read(d.join(RUNS_CSV))
            .lines()
            .skip(1)
            .map(|l| l.split(',').next().unwrap().to_owned())
            .collect()
    };
    assert_eq!(rows(&shards[1]), ["1", "4"]);

    // The grid: 3 × 2 runs, first variable slowest, all completed.
    let mut rdr = csv::Reader::from_reader(csv1.as_bytes());
    let h = rdr.headers().unwrap().clone();
    let col = |name: &str| h.iter().position(|c| c == name).unwrap();
    let (c_dt, c_soh, c_soc, c_status) = (
        col("atmosphere.isa_delta_c"),
        col("aircraft.battery.soh"),
        col("final_soc"),
        col("status"),
    );
    let recs: Vec<csv::StringRecord> = rdr.records().map(|r| r.unwrap()).collect();
    assert_eq!(recs.len(), 6);
    let f = |r: &csv::StringRecord, c: usize| r[c].parse::<f64>().unwrap();
    assert_eq!(f(&recs[0], c_dt), 0.0);
    assert_eq!(f(&recs[1], c_dt), 0.0);
    assert_eq!(f(&recs[2], c_dt), 15.0);
    assert_eq!(f(&recs[1], c_soh), 1.0);
    for r in &recs {
        assert_eq!(&r[c_status], "completed");
    }
    // Physics. Where both batteries fly the same flight (same flight time), they deliver the
    // same energy (the same shaft power and motor/inverter losses), and since SOC is relative
    // to the capacity at the state of health, the 80 % pack uses at least 1/0.8 as much SOC
    // (more: its higher resistance lowers the terminal voltage, so the same power needs more
    // charge).
    let (c_t, c_e) = (col("flight_time_s"), col("energy_used_kwh"));
    let mut same_flight = 0;
    for k in 0..3 {
        let (lo, hi) = (&recs[2 * k], &recs[2 * k + 1]);
        if (f(lo, c_t) - f(hi, c_t)).abs() > 1.0 {
            continue;
        }
        same_flight += 1;
        let ratio = (1.0 - f(lo, c_soc)) * 0.8 / (1.0 - f(hi, c_soc));
        assert!(ratio > 1.0, "{ratio}");
        assert!((f(lo, c_e) / f(hi, c_e) - 1.0).abs() < 0.01);
    }
    assert!(same_flight >= 2, "{csv1}");
    // Plots exist for each variable and are PNG files.
    for name in [
        "final_soc_vs_atmosphere.isa_delta_c.png",
        "final_soc_vs_aircraft.battery.soh.png",
    ] {
        let bytes = std::fs::read(merged.join(name)).unwrap();
        assert_eq!(&bytes[1..4], b"PNG", "{name}");
    }
}

#[test]
fn latin_hypercube_is_deterministic_across_threads() {
    let tmp = tempfile::tempdir().unwrap();
    let scene = scene(tmp.path());
    let s = spec(
        &scene,
        Design::Lhs {
            samples: 4,
            seed: 11,
        },
    );
    let a = tmp.path().join("a");
    let b = tmp.path().join("b");
    run(&s, &a, 1, None);
    run(&s, &b, 2, None);
    let csv = read(a.join(RUNS_CSV));
    assert_eq!(csv, read(b.join(RUNS_CSV)));
    assert_eq!(csv.lines().count(), 5);
}
