//! Response-surface fitting: exact recovery of known polynomial coefficients from noiseless
//! data, the R² of a case with known noise, model files, and clear errors on bad logs.

use rand::{Rng, SeedableRng};
use voltwake_sim::mission::surrogate::{
    FitBudget, FitOptions, RowFilter, SurrogateModel, fit_csv, read_columns_str, rows_needed,
    split_rows,
};

fn opts(inputs: &[&str], output: &str, degree: u32) -> FitOptions {
    FitOptions {
        inputs: inputs.iter().map(|s| s.to_string()).collect(),
        output: output.into(),
        degree,
        seed: 3,
        filters: Vec::new(),
        budget: Default::default(),
    }
}

fn write(dir: &std::path::Path, name: &str, text: &str) -> std::path::PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

/// y = 3 + 2a − b + 0.5ab + 0.25a² − 0.1b² on a 9 × 7 grid of (a, b) in physical units far from
/// zero (so the standardisation matters): the fit in standardised inputs, expanded back to the
/// raw inputs, gives these coefficients; R² = 1 on both splits; predictions reproduce y.
#[test]
fn recovers_known_coefficients_from_noiseless_data() {
    let f = |a: f64, b: f64| 3.0 + 2.0 * a - b + 0.5 * a * b + 0.25 * a * a - 0.1 * b * b;
    let mut text = String::from("a,b,y\n");
    for i in 0..9 {
        for j in 0..7 {
            let (a, b) = (100.0 + 5.0 * i as f64, -20.0 + 3.0 * j as f64);
            text.push_str(&format!("{a},{b},{}\n", f(a, b)));
        }
    }
    let dir = tempfile::tempdir().unwrap();
    let p = write(dir.path(), "poly.csv", &text);
    let m = fit_csv(&p, &opts(&["a", "b"], "y", 2)).unwrap();
    assert_eq!(m.terms, ["1", "a", "b", "a^2", "a*b", "b^2"]);
    let expect = [3.0, 2.0, -1.0, 0.25, 0.5, -0.1];
    for (c, e) in m.raw_coefficients().iter().zip(expect) {
        // Rounding only (the raw constant is assembled from terms of order 1e4).
        assert!((c - e).abs() < 1e-7 * e.abs().max(1.0), "{c} vs {e}");
    }
    assert!(m.r2_train > 1.0 - 1e-12 && m.r2_validation > 1.0 - 1e-12);
    assert_eq!(m.data.rows, 63);
    assert_eq!(m.split.rows_train + m.split.rows_validation, 63);
    assert_eq!(m.split.rows_train, 48); // ceil(0.75 × 63)
    assert!(!m.synthetic);
    assert!((m.predict(&[112.0, -5.0]) - f(112.0, -5.0)).abs() < 1e-8);

    // Degree 3 in three inputs, scattered points.
    let g = |x: [f64; 3]| {
        1.0 - x[0] + 0.3 * x[1] * x[2] - 0.02 * x[0] * x[0] * x[2] + 0.01 * x[2].powi(3)
    };
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(5);
    let mut text = String::from("# SYNTHETIC test data\nx0,x1,x2,y\n");
    for _ in 0..200 {
        let x = [
            rng.random::<f64>() * 10.0,
            rng.random::<f64>() * 4.0 - 2.0,
            rng.random::<f64>() * 6.0,
        ];
        text.push_str(&format!("{},{},{},{}\n", x[0], x[1], x[2], g(x)));
    }
    let p = write(dir.path(), "cubic.csv", &text);
    let m = fit_csv(&p, &opts(&["x0", "x1", "x2"], "y", 3)).unwrap();
    assert_eq!(m.terms.len(), 20); // C(3 + 3, 3)
    assert!(m.synthetic, "the comment marker is recognised");
    let raw = m.raw_coefficients();
    let want = |name: &str| raw[m.terms.iter().position(|t| t == name).unwrap()];
    for (name, e) in [
        ("1", 1.0),
        ("x0", -1.0),
        ("x1*x2", 0.3),
        ("x0^2*x2", -0.02),
        ("x2^3", 0.01),
        ("x0*x1", 0.0),
        ("x1^3", 0.0),
    ] {
        assert!(
            (want(name) - e).abs() < 1e-8,
            "{name}: {} vs {e}",
            want(name)
        );
    }
}

/// y = a + ε, a ~ U(0, 1) (variance 1/12), ε ~ N(0, σ²) with σ² = 1/12: the expected
/// R² = var(a)/(var(a) + σ²) = 0.5 on both splits (4000 rows: sampling spread ≈ ±0.02).
#[test]
fn r_squared_of_a_known_noisy_case() {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(42);
    let sigma = (1.0f64 / 12.0).sqrt();
    let mut text = String::from("a,y\n");
    for _ in 0..4000 {
        let a: f64 = rng.random();
        let (u1, u2): (f64, f64) = (1.0 - rng.random::<f64>(), rng.random());
        let e = sigma * (-2.0 * u1.ln()).sqrt() * (2.0 * std::f64::consts::PI * u2).cos();
        text.push_str(&format!("{a},{}\n", a + e));
    }
    let dir = tempfile::tempdir().unwrap();
    let p = write(dir.path(), "noisy.csv", &text);
    let m = fit_csv(&p, &opts(&["a"], "y", 1)).unwrap();
    println!(
        "noisy case: R² train {:.4}, validation {:.4} (expected 0.5)",
        m.r2_train, m.r2_validation
    );
    assert!((m.r2_train - 0.5).abs() < 0.04, "{}", m.r2_train);
    assert!((m.r2_validation - 0.5).abs() < 0.06, "{}", m.r2_validation);
    // The slope is recovered within its standard error (σ/√(n·var a) ≈ 0.01).
    let slope = m.raw_coefficients()[1];
    assert!((slope - 1.0).abs() < 0.05, "{slope}");
    // The rmse estimates σ.
    assert!(
        (m.rmse_train - sigma).abs() < 0.02 * 3.0,
        "{}",
        m.rmse_train
    );
}

#[test]
fn the_split_is_seeded_75_25_and_disjoint() {
    let (tr, val) = split_rows(100, 9);
    assert_eq!((tr.len(), val.len()), (75, 25));
    let mut all: Vec<usize> = tr.iter().chain(&val).copied().collect();
    all.sort();
    assert_eq!(all, (0..100).collect::<Vec<_>>());
    assert_eq!(split_rows(100, 9), (tr.clone(), val));
    assert_ne!(split_rows(100, 10).0, tr);
}

#[test]
fn model_files_round_trip_and_are_checked() {
    let mut text = String::from("a,b,y\n");
    for i in 0..30 {
        let (a, b) = (i as f64, (i * 7 % 11) as f64);
        text.push_str(&format!("{a},{b},{}\n", 1.0 + a * b));
    }
    let dir = tempfile::tempdir().unwrap();
    let p = write(dir.path(), "d.csv", &text);
    let m = fit_csv(&p, &opts(&["a", "b"], "y", 2)).unwrap();
    let path = dir.path().join("model.json");
    m.save(&path).unwrap();
    let back = SurrogateModel::load(&path).unwrap();
    assert_eq!(back, m);
    assert_eq!(back.predict(&[3.0, 4.0]), m.predict(&[3.0, 4.0]));
    // Inputs are clamped to the range of the data (no extrapolation).
    assert_eq!(back.predict(&[100.0, 4.0]), back.predict(&[29.0, 4.0]));
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap();
    for key in [
        "inputs",
        "output",
        "degree",
        "standardisation",
        "coefficients",
        "r2_train",
        "r2_validation",
        "data",
        "synthetic",
    ] {
        assert!(json.get(key).is_some(), "{key}");
    }
    assert_eq!(json["data"]["file"], "d.csv");
    assert_eq!(json["data"]["rows"], 30);
    // A corrupted file names the field.
    let mut bad = json.clone();
    bad["coefficients"].as_array_mut().unwrap().pop();
    let e = SurrogateModel::from_json(&bad.to_string(), "m.json")
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("m.json") && e.contains("`coefficients`") && e.contains("5 values for 6 terms"),
        "{e}"
    );
    let mut bad = json.clone();
    bad["degree"] = "two".into();
    let e = SurrogateModel::from_json(&bad.to_string(), "m.json")
        .unwrap_err()
        .to_string();
    assert!(e.contains("degree"), "{e}");
    // An input range with min above max is refused at load (it would make the clamp panic).
    let mut bad = json.clone();
    let max0 = bad["input_range"]["max"][0].clone();
    bad["input_range"]["max"][0] = bad["input_range"]["min"][0].clone();
    bad["input_range"]["min"][0] = max0;
    let e = SurrogateModel::from_json(&bad.to_string(), "m.json")
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("m.json") && e.contains("`input_range`") && e.contains("is above max"),
        "{e}"
    );
}

#[test]
fn bad_logs_are_clear_errors() {
    let dir = tempfile::tempdir().unwrap();
    let good: String = (0..40).fold(String::from("a,b,c,y\n"), |mut s, i| {
        let (a, b) = (i as f64, ((i * 13) % 7) as f64);
        s.push_str(&format!("{a},{b},{},{}\n", 2.0 * a, a + b * b));
        s
    });
    let p = write(dir.path(), "logs.csv", &good);
    let err = |o: FitOptions| fit_csv(&p, &o).unwrap_err().to_string();

    // Missing column: named, with the columns there are.
    let e = err(opts(&["a", "rpm"], "y", 1));
    assert!(
        e.contains("logs.csv") && e.contains("no column `rpm`") && e.contains("a, b, c, y"),
        "{e}"
    );
    // Non-numeric value: column, data row and line.
    let mut text = good.clone();
    text = text.replacen("\n5,2,10,9\n", "\n5,five,10,9\n", 1);
    let q = write(dir.path(), "bad.csv", &text);
    let e = fit_csv(&q, &opts(&["a", "b"], "y", 1))
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("row 6 (line 7), column `b`: `five` is not a finite number"),
        "{e}"
    );
    // Too few rows for the degree: 3 inputs at degree 4 = C(7, 4) = 35 terms, which the 75 %
    // split of 40 rows (30) cannot hold; 46 rows give 35 + 11.
    let e = err(opts(&["a", "b", "c"], "y", 4));
    assert!(
        e.contains("too few rows")
            && e.contains("35 terms")
            && e.contains("at least 46 rows")
            && e.contains("the file has 40"),
        "{e}"
    );
    assert_eq!(rows_needed(35), 46);
    // Singular design: c = 2a exactly.
    let e = err(opts(&["a", "c"], "y", 1));
    assert!(
        e.contains("singular design matrix") && e.contains("a, c"),
        "{e}"
    );
    // A constant input.
    let text: String = (0..20).fold(String::from("a,k,y\n"), |mut s, i| {
        s.push_str(&format!("{i},7,{}\n", i * 2));
        s
    });
    let q = write(dir.path(), "const.csv", &text);
    let e = fit_csv(&q, &opts(&["a", "k"], "y", 1))
        .unwrap_err()
        .to_string();
    assert!(e.contains("input column `k` is constant (7)"), "{e}");
    // Bad options.
    assert!(err(opts(&[], "y", 1)).contains("at least one input"));
    assert!(err(opts(&["a", "a"], "y", 1)).contains("given twice"));
    assert!(err(opts(&["y"], "y", 1)).contains("both an input and the output"));
    assert!(err(opts(&["a"], "y", 0)).contains("degree 0"));
    // A filter that leaves too few rows says so.
    let mut o = opts(&["a", "b"], "y", 2);
    o.filters = vec![RowFilter::parse("a<5").unwrap()];
    let e = err(o);
    assert!(e.contains("rows with a<5") && e.contains("has 5"), "{e}");
    assert!(RowFilter::parse("a~5").is_err());
    // The table reader on its own: empty value.
    let e = read_columns_str("a,b\n1,\n", "x.csv", &["b".to_string()])
        .unwrap_err()
        .to_string();
    assert!(e.contains("row 1") && e.contains("column `b`"), "{e}");
}

/// Issue 14: 16 inputs at degree 6 asked for a 44.8 GB matrix and aborted; 10 inputs at
/// degree 5 on a long log ran past 600 s. The work (C(22, 6) = 74,613 terms: at least 74,613
/// training rows, so ≥ 8·(2·74,613² + 74,613²) bytes ≈ 124 GiB) is estimated from the options and
/// refused before the log is even opened; a fit within the budget runs; the flags are named.
#[test]
fn fits_over_the_work_budget_are_refused_before_reading_the_log() {
    let names: Vec<String> = (0..16).map(|i| format!("x{i}")).collect();
    let refs: Vec<&str> = names.iter().map(|s| s.as_str()).collect();
    let missing = std::path::Path::new("/nonexistent/logs.csv");
    let t0 = std::time::Instant::now();
    let e = fit_csv(missing, &opts(&refs, "y", 6))
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("74613 terms") && e.contains("GiB") && e.contains("--max-gflop"),
        "{e}"
    );
    assert!(t0.elapsed().as_secs_f64() < 1.0);
    let (gflop, bytes) = voltwake_sim::mission::surrogate::fit_work(100_000, 3003);
    // 4·1e5·3003² + 22·3003³ = 3.607e12 + 0.596e12 operations
    assert!((gflop - 4203.4).abs() < 1.0, "{gflop}");
    assert_eq!(bytes, 8 * (2 * 100_000 * 3003 + 3003 * 3003 + 100_000));

    // A small fit passes the default budget and fails a budget set below its own estimate.
    let dir = tempfile::tempdir().unwrap();
    let text: String = (0..60).fold(String::from("a,b,y\n"), |mut s, i| {
        let (a, b) = (i as f64, ((i * 7) % 11) as f64);
        s.push_str(&format!("{a},{b},{}\n", 1.0 + a - 0.5 * b + 0.1 * a * b));
        s
    });
    let p = write(dir.path(), "logs.csv", &text);
    assert!(fit_csv(&p, &opts(&["a", "b"], "y", 2)).is_ok());
    let mut tight = opts(&["a", "b"], "y", 2);
    // 6 terms: 5.6e-6 GFLOP on the fewest rows (6, passes), 1.12e-5 on the 45 training rows
    tight.budget = FitBudget {
        max_gflop: 8e-6,
        ..FitBudget::default()
    };
    let e = fit_csv(&p, &tight).unwrap_err().to_string();
    assert!(
        e.contains("6 terms") && e.contains("45 training rows"),
        "{e}"
    );
}
