//! Mutation fuzzing of every loader a user's file reaches (issue 14), on stable Rust: seeded
//! mutations (byte flips, inserts, deletions, duplicated and truncated ranges, numbers swapped
//! for hostile ones: 0, −1, 1e308, NaN, inf, 2^32, 2^62, huge integers) of the shipped scenes,
//! aircraft and component assets, a small airwake `.npz`, a GeoTIFF and an SRTM tile, a surrogate
//! model and a flight-log CSV. Every execution must return `Ok` or `Err`: a panic fails the test
//! with the input written under the target folder to replay. Executions per target:
//! `VOLTWAKE_FUZZ_EXECS` (default 60, the CI run); the long run is documented in `docs/limits.md`
//! (`VOLTWAKE_FUZZ_EXECS=5000 cargo test --release -p voltwake-sim --test fuzz_inputs -- --nocapture`).

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex};
use std::time::Instant;

fn repo() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("..")
}

fn execs() -> usize {
    std::env::var("VOLTWAKE_FUZZ_EXECS")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(60)
}

const HOSTILE_NUMBERS: [&str; 14] = [
    "0",
    "-1",
    "0.0",
    "-0.0",
    "1e308",
    "-1e308",
    "1.8e308",
    "nan",
    "inf",
    "-inf",
    "4294967296",
    "4611686018427387904",
    "99999999999999999999",
    "1e-320",
];

/// One mutation of `input` (text-aware when `text`: numbers are swapped for hostile ones).
fn mutate(rng: &mut ChaCha8Rng, input: &[u8], text: bool) -> Vec<u8> {
    let mut v = input.to_vec();
    let rounds = 1 + rng.random_range(0..3);
    for _ in 0..rounds {
        if v.is_empty() {
            v.push(b'0');
        }
        let n = v.len();
        match rng.random_range(0..if text { 8 } else { 6 }) {
            0 => {
                let i = rng.random_range(0..n);
                v[i] ^= 1 << rng.random_range(0..8);
            }
            1 => {
                let i = rng.random_range(0..=n);
                v.insert(i, rng.random());
            }
            2 => {
                let i = rng.random_range(0..n);
                let k = rng.random_range(1..=(n - i).min(64));
                v.drain(i..i + k);
            }
            3 => {
                let i = rng.random_range(0..n);
                let k = rng.random_range(1..=(n - i).min(256));
                let chunk = v[i..i + k].to_vec();
                let at = rng.random_range(0..=v.len());
                v.splice(at..at, chunk);
            }
            4 => v.truncate(rng.random_range(0..n)),
            5 => {
                // overwrite 8 bytes with an extreme integer (little-endian): sizes in headers
                let i = rng.random_range(0..n);
                let big: u64 = [u64::MAX, 1 << 62, 1 << 32, 0, 0xFFFF_FFFF][rng.random_range(0..5)];
                for (k, b) in big.to_le_bytes().iter().enumerate() {
                    if i + k < v.len() {
                        v[i + k] = *b;
                    }
                }
            }
            _ => {
                // replace one number token with a hostile number
                let s = String::from_utf8_lossy(&v).into_owned();
                let starts: Vec<usize> = s
                    .char_indices()
                    .filter(|(i, c)| {
                        c.is_ascii_digit()
                            && (*i == 0 || !s.as_bytes()[i - 1].is_ascii_alphanumeric())
                    })
                    .map(|(i, _)| i)
                    .collect();
                if starts.is_empty() {
                    continue;
                }
                let a = starts[rng.random_range(0..starts.len())];
                let b = s[a..]
                    .find(|c: char| {
                        !(c.is_ascii_alphanumeric() || c == '.' || c == '-' || c == '+')
                    })
                    .map_or(s.len(), |k| a + k);
                let h = HOSTILE_NUMBERS[rng.random_range(0..HOSTILE_NUMBERS.len())];
                v = format!("{}{h}{}", &s[..a], &s[b..]).into_bytes();
            }
        }
    }
    v
}

/// Reads a (mutated) input file the way the program does.
type Loader = Box<dyn Fn(&Path) -> Result<(), String>>;

struct Target {
    name: &'static str,
    seeds: Vec<Vec<u8>>,
    text: bool,
    /// Where the mutated input is written before `load` reads it.
    file: PathBuf,
    load: Loader,
}

#[derive(Default, Debug)]
struct Tally {
    execs: usize,
    ok: usize,
    err: usize,
    panics: Vec<String>,
    slowest_s: f64,
}

fn run_target(t: &Target, n: usize, seed: u64, crashes: &Path) -> Tally {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut tally = Tally::default();
    // every seed loads as it is: a mutation's error is then the mutation's
    for (i, s) in t.seeds.iter().enumerate() {
        std::fs::write(&t.file, s).unwrap();
        if let Err(e) = (t.load)(&t.file) {
            panic!("{}: seed {i} does not load unmutated: {e}", t.name);
        }
    }
    let last_panic: Arc<Mutex<String>> = Arc::default();
    let lp = last_panic.clone();
    let old_hook = std::panic::take_hook();
    std::panic::set_hook(Box::new(move |info| {
        *lp.lock().unwrap() = info.to_string();
    }));
    for k in 0..n {
        let seed_input = &t.seeds[k % t.seeds.len()];
        let input = mutate(&mut rng, seed_input, t.text);
        std::fs::write(&t.file, &input).unwrap();
        let t0 = Instant::now();
        let r = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| (t.load)(&t.file)));
        tally.slowest_s = tally.slowest_s.max(t0.elapsed().as_secs_f64());
        tally.execs += 1;
        match r {
            Ok(Ok(())) => tally.ok += 1,
            Ok(Err(_)) => tally.err += 1,
            Err(_) => {
                let keep = crashes.join(format!(
                    "{}-{k}.{}",
                    t.name,
                    t.file.extension().and_then(|e| e.to_str()).unwrap_or("bin")
                ));
                std::fs::create_dir_all(crashes).unwrap();
                std::fs::write(&keep, &input).unwrap();
                tally.panics.push(format!(
                    "{}: {} (input kept as {})",
                    t.name,
                    last_panic.lock().unwrap(),
                    keep.display()
                ));
            }
        }
    }
    std::panic::set_hook(old_hook);
    tally
}

fn read(p: &str) -> Vec<u8> {
    std::fs::read(repo().join(p)).unwrap()
}

fn targets(dir: &Path) -> Vec<Target> {
    use voltwake_sim::mission::surrogate::{FitOptions, SurrogateModel, fit_csv};
    let mut t = Vec::new();

    // Scenes: parsed, validated, built against the shipped assets (paths resolve from scenes/,
    // where the mutated text is said to live), preflighted (every segment trimmed) and
    // estimated against the work budget: what `voltwake validate` does.
    let scene_seeds: Vec<Vec<u8>> = [
        "scenes/local_training.toml",
        "scenes/quadrotor_30nm_1000m.toml",
        "scenes/uav_tilt_trirotor_isr.toml",
        "scenes/vertiport_building.toml",
        "scenes/egenius_record_2000km.toml",
        "scenes/sf_sj_design_mission.toml",
    ]
    .iter()
    .map(|p| read(p))
    .collect();
    let as_if = repo().join("scenes/fuzz.toml");
    t.push(Target {
        name: "scene",
        seeds: scene_seeds,
        text: true,
        file: dir.join("scene.toml"),
        load: Box::new(move |p| {
            let text = std::fs::read_to_string(p).map_err(|e| e.to_string())?;
            let loaded =
                voltwake_sim::scenario::load_scene_str(&text, &as_if).map_err(|e| e.to_string())?;
            let mut sim = voltwake_sim::vehicle::build(&loaded).map_err(|e| e.to_string())?;
            sim.preflight()?;
            let e = voltwake_sim::work_budget::estimate(sim.as_ref());
            voltwake_sim::work_budget::WorkBudget::default()
                .check(&e, false, true)
                .map_err(|e| e.to_string())
        }),
    });

    // Fixed-wing airframe and powertrain, beside a copy of the top-level asset.
    let fw = dir.join("fw");
    std::fs::create_dir_all(fw.join("velis_electro")).unwrap();
    std::fs::copy(
        repo().join("assets/aircraft/velis_electro.toml"),
        fw.join("velis_electro.toml"),
    )
    .unwrap();
    let components = format!("\"{}/", repo().join("assets/components").display());
    for part in ["airframe", "powertrain"] {
        // the copies name the shipped component files by absolute path
        let text = String::from_utf8(read(&format!("assets/aircraft/velis_electro/{part}.toml")))
            .unwrap()
            .replace("\"../../components/", &components);
        std::fs::write(fw.join(format!("velis_electro/{part}.toml")), text).unwrap();
    }
    for part in ["airframe", "powertrain"] {
        let name = if part == "airframe" {
            "fixed_wing_airframe"
        } else {
            "fixed_wing_powertrain"
        };
        // each target mutates its own copy of the asset folder
        let own = dir.join(format!("fw-{part}"));
        std::fs::create_dir_all(own.join("velis_electro")).unwrap();
        for f in [
            "velis_electro.toml",
            "velis_electro/airframe.toml",
            "velis_electro/powertrain.toml",
        ] {
            std::fs::copy(fw.join(f), own.join(f)).unwrap();
        }
        let top = own.join("velis_electro.toml");
        t.push(Target {
            name,
            seeds: vec![std::fs::read(fw.join(format!("velis_electro/{part}.toml"))).unwrap()],
            text: true,
            file: own.join(format!("velis_electro/{part}.toml")),
            load: Box::new(move |_| {
                voltwake_sim::validation::report::load_fixed_wing(&top)
                    .map(|_| ())
                    .map_err(|e| e.to_string())
            }),
        });
    }
    t.push(Target {
        name: "quadrotor_asset",
        seeds: vec![read("assets/aircraft/quadrotor_nasa_6pax.toml")],
        text: true,
        file: dir.join("quadrotor.toml"),
        load: Box::new(|p| {
            voltwake_sim::vehicle::quadrotor::asset::load_quadrotor_asset(p)
                .map(|_| ())
                .map_err(|e| e.to_string())
        }),
    });
    t.push(Target {
        name: "engine_asset",
        seeds: vec![
            read("assets/components/engine_si41_gasoline.toml"),
            read("assets/components/engine_ci37_diesel.toml"),
        ],
        text: true,
        file: dir.join("engine.toml"),
        load: Box::new(|p| {
            voltwake_sim::powertrain::engine::load_engine_asset(p)
                .map(|_| ())
                .map_err(|e| e.to_string())
        }),
    });
    t.push(Target {
        name: "cell_asset",
        seeds: vec![read("assets/components/battery_electrochem_18650.toml")],
        text: true,
        file: dir.join("cell.toml"),
        load: Box::new(|p| {
            voltwake_sim::powertrain::electrochem::load_cell_asset(p)
                .map(|_| ())
                .map_err(|e| e.to_string())
        }),
    });
    t.push(Target {
        name: "shepherd_asset",
        seeds: vec![read("assets/components/battery_shepherd_cgr18650da.toml")],
        text: true,
        file: dir.join("shepherd.toml"),
        load: Box::new(|p| {
            voltwake_sim::powertrain::shepherd::load_asset(p)
                .map(|_| ())
                .map_err(|e| e.to_string())
        }),
    });

    // A small airwake table (the hostile corpus's control) and its byte mutations.
    t.push(Target {
        name: "airwake_npz",
        seeds: vec![read("tests/data/hostile/npz_valid_small.npz")],
        text: false,
        file: dir.join("wake.npz"),
        load: Box::new(|p| {
            voltwake_sim::airwake::AirwakeTable::load(p)
                .map(|_| ())
                .map_err(|e| e.to_string())
        }),
    });

    // Terrain: a 40×30 GeoTIFF written here, and an SRTM 3″ tile of ramps.
    use voltwake_sim::terrain::{Crs, LoadOptions, Raster, RasterType, Source};
    let raster = Raster::new(
        40,
        30,
        Crs::Wgs84Geographic,
        (-118.5, 34.3),
        (1.0 / 3600.0, -1.0 / 3600.0),
        (0..1200).map(|i| 200.0 + (i % 40) as f32 * 3.0).collect(),
    )
    .unwrap();
    let tif = dir.join("seed.tif");
    voltwake_sim::terrain::geotiff_write::write_geotiff_i16(&tif, &raster, RasterType::PixelIsArea)
        .unwrap();
    t.push(Target {
        name: "geotiff",
        seeds: vec![std::fs::read(&tif).unwrap()],
        text: false,
        file: dir.join("dem.tif"),
        load: Box::new(|p| {
            Source::load(p, &LoadOptions::default())
                .map(|_| ())
                .map_err(|e| e.to_string())
        }),
    });
    let hgt: Vec<u8> = (0..1201 * 1201)
        .flat_map(|i: u32| ((i % 1201) as i16 * 2).to_be_bytes())
        .collect();
    t.push(Target {
        name: "srtm_hgt",
        seeds: vec![hgt],
        text: false,
        file: dir.join("N34W119.hgt"),
        load: Box::new(|p| {
            Source::load(p, &LoadOptions::default())
                .map(|_| ())
                .map_err(|e| e.to_string())
        }),
    });

    // A surrogate model fitted here, and the CSV it was fitted to.
    let csv: String = (0..80).fold(String::from("a,b,y\n"), |mut s, i| {
        let (a, b) = (i as f64 * 0.5, ((i * 7) % 13) as f64);
        s.push_str(&format!("{a},{b},{}\n", 3.0 + a - 0.2 * b + 0.05 * a * b));
        s
    });
    let csv_path = dir.join("seed.csv");
    std::fs::write(&csv_path, &csv).unwrap();
    let opts = FitOptions {
        inputs: vec!["a".into(), "b".into()],
        output: "y".into(),
        degree: 2,
        seed: 1,
        filters: Vec::new(),
        budget: Default::default(),
    };
    let model_path = dir.join("seed_model.json");
    fit_csv(&csv_path, &opts)
        .unwrap()
        .save(&model_path)
        .unwrap();
    t.push(Target {
        name: "surrogate_model",
        seeds: vec![std::fs::read(&model_path).unwrap()],
        text: true,
        file: dir.join("model.json"),
        load: Box::new(|p| {
            let m = SurrogateModel::load(p).map_err(|e| e.to_string())?;
            let x = vec![1.0; m.inputs.len()];
            let _ = m.predict(&x);
            Ok(())
        }),
    });
    t.push(Target {
        name: "fit_csv",
        seeds: vec![csv.into_bytes()],
        text: true,
        file: dir.join("logs.csv"),
        load: Box::new(move |p| fit_csv(p, &opts).map(|_| ()).map_err(|e| e.to_string())),
    });
    t
}

fn peak_rss_mib() -> f64 {
    std::fs::read_to_string("/proc/self/status")
        .ok()
        .and_then(|s| {
            s.lines()
                .find(|l| l.starts_with("VmHWM:"))
                .and_then(|l| l.split_whitespace().nth(1))
                .and_then(|k| k.parse::<f64>().ok())
        })
        .map_or(f64::NAN, |kib| kib / 1024.0)
}

#[test]
fn mutated_inputs_never_panic_any_loader() {
    let dir = tempfile::tempdir().unwrap();
    let crashes = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("fuzz-crashes");
    let n = execs();
    let t0 = Instant::now();
    let mut panics = Vec::new();
    let mut total = 0;
    for (i, t) in targets(dir.path()).iter().enumerate() {
        let tally = run_target(t, n, 0x5eed_0000 + i as u64, &crashes);
        println!(
            "{:<22} {:>6} executions: {:>5} ok, {:>5} errors, {} panics, slowest {:.3} s",
            t.name,
            tally.execs,
            tally.ok,
            tally.err,
            tally.panics.len(),
            tally.slowest_s
        );
        // mutation must reach both outcomes, or the target tests nothing
        assert!(tally.err > 0, "{}: no mutation was refused", t.name);
        total += tally.execs;
        panics.extend(tally.panics);
    }
    println!(
        "{total} executions in {:.1} s, peak memory {:.0} MiB",
        t0.elapsed().as_secs_f64(),
        peak_rss_mib()
    );
    assert!(panics.is_empty(), "{}", panics.join("\n"));
}
