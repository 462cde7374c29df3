//! Terrain loaders on every real DEM in the shared data folder (`<shared>/data/terrain`, see its
//! README for provenance and the spot heights quoted below), and on the shipped copies in
//! `assets/terrain/`.
//!
//! The shared folder is found from `VOLTWAKE_SHARED_DIR`, else `<repo root>/../shared`; without it
//! the tests over it print "skipped: … not found (set VOLTWAKE_SHARED_DIR)" and pass.

use std::path::{Path, PathBuf};
use std::sync::OnceLock;
use std::time::Instant;

use voltwake_sim::frames::LocalFrame;
use voltwake_sim::terrain::{LoadOptions, LocalTerrain, Source, Terrain};

fn repo_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .expect("sim/ has a parent")
        .to_path_buf()
}

fn shared_terrain_dir() -> Option<PathBuf> {
    let shared = std::env::var_os("VOLTWAKE_SHARED_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| repo_root().join("..").join("shared"));
    let d = shared.join("data").join("terrain");
    if d.is_dir() {
        Some(d)
    } else {
        println!(
            "skipped: {} not found (set VOLTWAKE_SHARED_DIR)",
            d.display()
        );
        None
    }
}

macro_rules! shared_or_skip {
    () => {
        match shared_terrain_dir() {
            Some(d) => d,
            None => return,
        }
    };
}

/// The LA and SF sources, loaded once for all tests of this binary.
struct Shared {
    nasadem: Source,
    copernicus: Source,
    utm: Source,
    sf_w123: Source,
    sf_w122: Source,
}

fn shared() -> Option<&'static Shared> {
    static S: OnceLock<Option<Shared>> = OnceLock::new();
    S.get_or_init(|| {
        let d = shared_terrain_dir()?;
        let load = |p: &str| Source::load(&d.join(p), &LoadOptions::default()).unwrap();
        Some(Shared {
            nasadem: load("la/NASADEM_HGT_n34w119.tif"),
            copernicus: load("la/Copernicus_DSM_COG_10_N34_00_W119_00_DEM.tif"),
            utm: load("la/srtm_bigtujunga30m_utm11.tif"),
            sf_w123: load("sf/N37W123.hgt"),
            sf_w122: load("sf/N37W122.hgt"),
        })
    })
    .as_ref()
}

macro_rules! shared_sources_or_skip {
    () => {
        match shared() {
            Some(s) => s,
            None => {
                // Prints the "skipped: …" line for this test too.
                let _ = shared_terrain_dir();
                return;
            }
        }
    };
}

/// Every DEM file in the folder (recursively): `.tif`, `.tiff`, `.hgt`.
fn dem_files(dir: &Path, out: &mut Vec<PathBuf>) {
    let mut entries: Vec<_> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    entries.sort();
    for p in entries {
        if p.is_dir() {
            dem_files(&p, out);
        } else if matches!(
            p.extension()
                .and_then(|e| e.to_str())
                .map(|e| e.to_ascii_lowercase())
                .as_deref(),
            Some("tif" | "tiff" | "hgt")
        ) {
            out.push(p);
        }
    }
}

#[test]
fn every_shared_dem_loads() {
    let dir = shared_or_skip!();
    let mut files = Vec::new();
    dem_files(&dir, &mut files);
    assert_eq!(files.len(), 9, "{files:?}");
    // (file name, width, height, encoding fragment) from the README's table and the file headers.
    let expect = [
        (
            "NASADEM_HGT_n34w119.tif",
            3601,
            3601,
            "int16, strips, uncompressed",
        ),
        (
            "Copernicus_DSM_COG_10_N34_00_W119_00_DEM.tif",
            3600,
            3600,
            "float32, tiles 1024×1024, Deflate + predictor 3",
        ),
        (
            "srtm_bigtujunga30m_utm11.tif",
            1197,
            643,
            "int16, tiles 128×128, uncompressed",
        ),
        ("N37W122.hgt", 1201, 1201, "int16 big-endian"),
        ("N37W123.hgt", 1201, 1201, "int16 big-endian"),
        ("N37W123_raw_with_voids.hgt", 1201, 1201, "int16 big-endian"),
        ("N33W119.hgt", 3601, 3601, "int16 big-endian, 1″"),
        (
            "md30_gmted_gmt.tif",
            444,
            371,
            "float32, strips, uncompressed",
        ),
        (
            "glo30_cut_los_angeles_tile_0.tif",
            191,
            191,
            "float32, tiles 1024×1024, Deflate",
        ),
    ];
    for p in &files {
        let t0 = Instant::now();
        let s = Source::load(p, &LoadOptions::default()).unwrap_or_else(|e| panic!("{e}"));
        println!(
            "{} ({:.0} ms)",
            s.description(),
            t0.elapsed().as_secs_f64() * 1e3
        );
        let name = p.file_name().unwrap().to_str().unwrap();
        let (_, w, h, enc) = expect.iter().find(|e| e.0 == name).expect(name);
        assert_eq!((s.raster().width, s.raster().height), (*w, *h), "{name}");
        assert!(
            s.info().encoding.starts_with(enc),
            "{name}: {}",
            s.info().encoding
        );
    }
}

/// Height at a point that must have data.
fn h(s: &Source, lat: f64, lon: f64) -> f64 {
    s.height_msl_m(lat, lon)
        .unwrap_or_else(|| panic!("no data at {lat}, {lon} in {}", s.path().display()))
}

#[test]
fn la_spot_heights() {
    let s = shared_sources_or_skip!();
    // (name, lat, lon, README Copernicus spot height, published elevation, tolerances)
    // Coordinates: FAA airport reference points (KVNY 34°12′35″N 118°29′24″W, KWJF 34°44′28″N
    // 118°13′10″W). Published: KVNY 802 ft = 244 m, KWJF 2,351 ft = 717 m (FAA field
    // elevations: the highest point of the runways, so the ground at the reference point may be
    // lower by the runway gradient: ±20 m). The README's values are this DEM at these points
    // (±5 m).
    let spots = [
        ("KVNY", 34.20981, -118.48998, 236.0, 244.0),
        ("KWJF", 34.74108, -118.21944, 712.0, 717.0),
    ];
    for (name, lat, lon, readme_m, published_m) in spots {
        let c = h(&s.copernicus, lat, lon);
        let n = h(&s.nasadem, lat, lon);
        println!(
            "{name}: Copernicus {c:.1} m, NASADEM {n:.1} m (README {readme_m}, published {published_m})"
        );
        assert!((c - readme_m).abs() <= 5.0, "{name}: Copernicus {c}");
        assert!((c - published_m).abs() <= 20.0, "{name}: Copernicus {c}");
        assert!((n - published_m).abs() <= 20.0, "{name}: NASADEM {n}");
    }
    // Mount Wilson: the summit is 5,710 ft = 1,740 m (USGS). The DEMs' highest point within
    // ~1.5 km of the observatory (34.2256 N, 118.0572 W) must be that summit within the SRTM
    // absolute height error (16 m at 90 %, Rodríguez et al. 2006, for North America 12.6 m)
    // plus a margin: ±20 m; the
    // README's "≈ 1,704 m" is a point on the summit ridge, so the observatory's own ground lies
    // between 1,700 m and the summit.
    for src in [&s.copernicus, &s.nasadem] {
        let mut top = f64::MIN;
        for i in -30..=30 {
            for j in -30..=30 {
                let (lat, lon) = (34.2256 + i as f64 * 0.0005, -118.0572 + j as f64 * 0.0005);
                top = top.max(h(src, lat, lon));
            }
        }
        let obs = h(src, 34.2256, -118.0572);
        println!(
            "Mount Wilson ({}): top {top:.1} m, observatory {obs:.1} m",
            src.path().display()
        );
        assert!((top - 1740.0).abs() <= 20.0, "{top}");
        assert!(obs >= 1700.0 && obs <= top, "{obs}");
    }
}

#[test]
fn sf_spot_heights() {
    let s = shared_sources_or_skip!();
    let t = Terrain::from_sources(vec![s.sf_w123.clone(), s.sf_w122.clone()]);
    // (name, lat, lon, README height, published summit) — summits: Tamalpais East Peak 2,571 ft
    // = 784 m, Diablo 3,849 ft = 1,173 m, Hamilton 4,265 ft = 1,300 m (USGS/NGS); SFO 13 ft =
    // 4 m (FAA). A 3″ (90 m) grid is a little below sharp summits, so summits get ±30 m.
    let spots = [
        ("SFO", 37.6189, -122.3750, 3.0, 4.0, 4.0, 6.0),
        (
            "Mount Tamalpais",
            37.9236,
            -122.5965,
            772.0,
            784.0,
            15.0,
            30.0,
        ),
        (
            "Mount Diablo",
            37.8817,
            -121.9143,
            1159.0,
            1173.0,
            15.0,
            30.0,
        ),
        (
            "Mount Hamilton",
            37.3414,
            -121.6426,
            1277.0,
            1300.0,
            15.0,
            35.0,
        ),
    ];
    for (name, lat, lon, readme_m, published_m, tol_readme, tol_pub) in spots {
        let v = t.height_msl_m(lat, lon).unwrap();
        println!("{name}: {v:.1} m (README {readme_m}, published {published_m})");
        assert!((v - readme_m).abs() <= tol_readme, "{name}: {v}");
        assert!((v - published_m).abs() <= tol_pub, "{name}: {v}");
    }
}

#[test]
fn outside_coverage_is_no_data() {
    let s = shared_sources_or_skip!();
    let la = Terrain::from_sources(vec![s.nasadem.clone(), s.copernicus.clone(), s.utm.clone()]);
    // README: the LA tile holds nothing south of 34° N (Zamperini KTOA) or east of 118° W
    // (Brackett KPOC 34.0916 N 117.7817 W, Mount Baldy 34.2889 N 117.6462 W).
    for (name, lat, lon) in [
        ("KTOA", 33.80339, -118.33962),
        ("KPOC", 34.0916, -117.7817),
        ("Mount Baldy", 34.2889, -117.6462),
    ] {
        assert_eq!(la.height_msl_m(lat, lon), None, "{name}");
        assert!(!la.covers(lat, lon), "{name}");
        for src in la.sources() {
            assert_eq!(
                src.height_msl_m(lat, lon),
                None,
                "{name} in {}",
                src.path().display()
            );
        }
    }
    // Inside: El Monte KEMT (34.086 N 118.035 W) is covered.
    assert!(la.height_msl_m(34.086, -118.035).is_some());
    // Footprints: NASADEM samples on whole degrees with half a 1″ cell around; the UTM tile's
    // box matches the README's 34.235–34.405 N, 118.346–117.953 W.
    let b = s.nasadem.bounds();
    let half = 0.5 / 3600.0;
    assert!(
        (b.south_deg - (34.0 - half)).abs() < 1e-9 && (b.east_deg - (-118.0 + half)).abs() < 1e-9
    );
    // The UTM rectangle is turned by the grid convergence (≈ 0.6° at 118.1° W, 34.3° N), so its
    // top and bottom edges span ≈ 36 km × sin 0.6° ≈ 0.0034° of latitude; the enclosing box is
    // that much wider in latitude than the README's rounded extent.
    let u = s.utm.bounds();
    assert!(
        u.south_deg <= 34.235 && u.north_deg >= 34.405,
        "UTM bounds {u:?}"
    );
    assert!(
        34.235 - u.south_deg < 0.005 && u.north_deg - 34.405 < 0.005,
        "UTM bounds {u:?}"
    );
    assert!(
        (u.west_deg + 118.346).abs() < 0.001 && (u.east_deg + 117.953).abs() < 0.001,
        "{u:?}"
    );
}

#[test]
fn utm_tile_agrees_with_nasadem() {
    let s = shared_sources_or_skip!();
    // Both are SRTM-derived 1″ surfaces (the UTM tile resampled to 30 m): at 2,000 points spread
    // over the UTM tile they should agree to a few metres with no systematic offset. A
    // georeferencing error of one pixel (30 m) in this steep terrain would give a median
    // difference of tens of metres.
    let b = s.utm.bounds();
    let (mut diffs, mut n) = (Vec::new(), 0);
    for i in 0..50 {
        for j in 0..40 {
            let lat = b.south_deg + (b.north_deg - b.south_deg) * (i as f64 + 0.5) / 50.0;
            let lon = b.west_deg + (b.east_deg - b.west_deg) * (j as f64 + 0.5) / 40.0;
            if let (Some(u), Some(v)) = (
                s.utm.height_msl_m(lat, lon),
                s.nasadem.height_msl_m(lat, lon),
            ) {
                diffs.push(u - v);
                n += 1;
            }
        }
    }
    assert!(n > 1500, "{n} common points");
    let mean = diffs.iter().sum::<f64>() / n as f64;
    let mut abs: Vec<f64> = diffs.iter().map(|d| d.abs()).collect();
    abs.sort_by(f64::total_cmp);
    let (median, p95) = (abs[n / 2], abs[n * 95 / 100]);
    println!(
        "UTM − NASADEM over {n} points: mean {mean:.2} m, median |Δ| {median:.2} m, 95 % {p95:.2} m"
    );
    assert!(mean.abs() < 3.0 && median < 6.0 && p95 < 25.0);
}

#[test]
fn utm_world_file_agrees_with_its_geotiff_tags() {
    let dir = shared_or_skip!();
    // Copy the tile with its tie point and pixel scale tags renamed to private tags (65000,
    // 65001), so the loader must use the .tfw beside it.
    let tmp = tempfile::tempdir().unwrap();
    let mut b = std::fs::read(dir.join("la/srtm_bigtujunga30m_utm11.tif")).unwrap();
    assert_eq!(&b[..4], b"II*\0");
    let ifd = u32::from_le_bytes(b[4..8].try_into().unwrap()) as usize;
    let count = u16::from_le_bytes(b[ifd..ifd + 2].try_into().unwrap()) as usize;
    let mut renamed = 0;
    for k in 0..count {
        let at = ifd + 2 + 12 * k;
        let tag = u16::from_le_bytes(b[at..at + 2].try_into().unwrap());
        let new = match tag {
            33550 => 65000u16,
            33922 => 65001u16,
            _ => continue,
        };
        b[at..at + 2].copy_from_slice(&new.to_le_bytes());
        renamed += 1;
    }
    assert_eq!(renamed, 2);
    std::fs::write(tmp.path().join("t.tif"), &b).unwrap();
    std::fs::copy(
        dir.join("la/srtm_bigtujunga30m_utm11.tfw"),
        tmp.path().join("t.tfw"),
    )
    .unwrap();
    let wf = Source::load(&tmp.path().join("t.tif"), &LoadOptions::default()).unwrap();
    let s = shared_sources_or_skip!();
    assert_eq!(wf.info().georeferenced_from, "world file");
    let (a, t) = (wf.raster(), s.utm.raster());
    assert_eq!((a.x0, a.y0, a.dx, a.dy), (t.x0, t.y0, t.dx, t.dy));
    // Without the world file it has no georeferencing.
    std::fs::remove_file(tmp.path().join("t.tfw")).unwrap();
    let e = Source::load(&tmp.path().join("t.tif"), &LoadOptions::default()).unwrap_err();
    assert!(
        e.to_string().contains("t.tif") && e.to_string().contains("georeferencing"),
        "{e}"
    );
}

#[test]
fn void_file_has_192_voids_and_large_voids_stay_no_data() {
    let dir = shared_or_skip!();
    let path = dir.join("test/N37W123_raw_with_voids.hgt");
    // By default voids are no data, never heights.
    let raw = Source::load(&path, &LoadOptions::default()).unwrap();
    assert_eq!(raw.info().void_cells, 192);
    assert_eq!(raw.nodata_cells(), 192);
    // One of them: row 64, column 735 (3″ grid from 38° N, 123° W).
    let (lat, lon) = (38.0 - 64.0 / 1200.0, -123.0 + 735.0 / 1200.0);
    assert_eq!(raw.height_msl_m(lat, lon), None);
    // Filling on request (3 cells, for a single source): every void here is within 2 cells of
    // data, so all 192 are filled; the fills track the independently void-filled Viewfinder
    // tile of the same area (different source processing, so metres apart, not equal).
    let fill3 = LoadOptions {
        fill_voids_max_dist_cells: 3,
        ..LoadOptions::default()
    };
    let filled = Source::load(&path, &fill3).unwrap();
    assert_eq!(
        (filled.info().filled_cells, filled.nodata_cells()),
        (192, 0)
    );
    let vf = Source::load(&dir.join("sf/N37W123.hgt"), &LoadOptions::default()).unwrap();
    let (mut worst, mut sum) = (0.0f64, 0.0);
    for r in 0..1201 {
        for c in 0..1201 {
            if raw.raster().get(c, r).unwrap().is_nan() {
                let d = (filled.raster().get(c, r).unwrap() - vf.raster().get(c, r).unwrap()).abs()
                    as f64;
                worst = worst.max(d);
                sum += d;
            }
        }
    }
    println!(
        "void fills vs Viewfinder: mean |Δ| {:.1} m, worst {worst:.1} m",
        sum / 192.0
    );
    assert!(sum / 192.0 < 30.0 && worst < 150.0);
    // A large void (20×20 cells, centre 10 cells from data) stays no data as a whole.
    let tmp = tempfile::tempdir().unwrap();
    let mut b = std::fs::read(&path).unwrap();
    for r in 600..620 {
        for c in 200..220 {
            let i = 2 * (r * 1201 + c);
            b[i..i + 2].copy_from_slice(&i16::MIN.to_be_bytes());
        }
    }
    let big = tmp.path().join("N37W123.hgt");
    std::fs::write(&big, &b).unwrap();
    let s = Source::load(&big, &fill3).unwrap();
    assert_eq!(
        (s.info().void_cells, s.info().filled_cells, s.nodata_cells()),
        (592, 192, 400)
    );
    let (lat, lon) = (38.0 - 610.0 / 1200.0, -123.0 + 210.0 / 1200.0);
    assert_eq!(s.height_msl_m(lat, lon), None);
    let (lat, lon) = (38.0 - 600.0 / 1200.0, -123.0 + 200.0 / 1200.0); // its corner cell
    assert_eq!(s.height_msl_m(lat, lon), None);
    assert!(s.height_msl_m(38.0 - 598.0 / 1200.0, lon).is_some());
}

#[test]
fn sf_mosaic_is_continuous_across_the_122w_seam() {
    let s = shared_sources_or_skip!();
    // The tiles share the 122° W column; the mosaic must not step there.
    let t = Terrain::from_sources(vec![s.sf_w123.clone(), s.sf_w122.clone()]);
    let (mut worst_edge, mut worst_step) = (0.0f64, 0.0f64);
    for r in 0..1201 {
        let lat = 38.0 - r as f64 / 1200.0;
        let a = h(&s.sf_w123, lat, -122.0);
        let b = h(&s.sf_w122, lat, -122.0);
        worst_edge = worst_edge.max((a - b).abs());
        let eps = 1e-7; // ≈ 1 cm
        let (w, e) = (
            t.height_msl_m(lat, -122.0 - eps).unwrap(),
            t.height_msl_m(lat, -122.0 + eps).unwrap(),
        );
        worst_step = worst_step.max((w - e).abs());
    }
    println!("SF seam: edge columns differ by ≤ {worst_edge} m, mosaic step ≤ {worst_step:.3} m");
    assert!(worst_edge <= 1.0 && worst_step < 1.0);
    // East of the seam the mosaic answers from the second tile.
    assert_eq!(
        t.height_msl_m(37.5, -121.5),
        s.sf_w122.height_msl_m(37.5, -121.5)
    );
    assert!(t.height_msl_m(37.5, -120.9).is_none());
}

#[test]
fn copernicus_cut_tile() {
    let dir = shared_or_skip!();
    let s = shared_sources_or_skip!();
    let cut = Source::load(
        &dir.join("test/glo30_cut_los_angeles_tile_0.tif"),
        &LoadOptions::default(),
    )
    .unwrap();
    // 191 × 1″ south-east of (34° N, 118° W), PixelIsPoint.
    let b = cut.bounds();
    let half = 0.5 / 3600.0;
    assert!(
        (b.north_deg - (34.0 + half)).abs() < 1e-9 && (b.west_deg - (-118.0 - half)).abs() < 1e-9
    );
    assert!((b.south_deg - (34.0 - 190.5 / 3600.0)).abs() < 1e-9);
    // Puente Hills / Whittier (highest point ≈ 1,400 ft = 430 m): heights between sea level and
    // 500 m. It meets the LA NASADEM tile in one sample, (34° N, 118° W): a surface model
    // (trees, buildings) over a bare-earth one on a wooded hillside, within 20 m.
    let (lo, hi) = cut.raster().min_max_m().unwrap();
    println!("GLO-30 cut: {lo:.1}..{hi:.1} m");
    assert!(lo > 0.0 && hi < 500.0);
    let (c, n) = (h(&cut, 34.0, -118.0), h(&s.nasadem, 34.0, -118.0));
    println!("(34 N, 118 W): GLO-30 cut {c:.1} m, NASADEM {n:.1} m");
    assert!((c - n).abs() < 20.0, "{c} vs {n}");
}

/// On-CPU time of this thread (ns) from Linux's schedstat, to time queries on a shared,
/// loaded machine; `None` elsewhere.
fn thread_cpu_ns() -> Option<u64> {
    let s = std::fs::read_to_string("/proc/thread-self/schedstat").ok()?;
    s.split_whitespace().next()?.parse().ok()
}

/// "… M queries/s wall-clock, … M/s on-CPU" for `n` queries.
fn rate(n: usize, wall_s: f64, cpu_ns: Option<u64>) -> String {
    let wall = 1e-6 * n as f64 / wall_s;
    match cpu_ns {
        Some(c) if c > 0 => format!(
            "{wall:.1} M queries/s wall-clock, {:.1} M/s on-CPU",
            1e-6 * n as f64 / (c as f64 * 1e-9)
        ),
        _ => format!("{wall:.1} M queries/s wall-clock"),
    }
}

fn asset(p: &str) -> PathBuf {
    repo_root().join("assets/terrain").join(p)
}

#[test]
fn shipped_la_asset_agrees_with_the_original() {
    let (t0, c0) = (Instant::now(), thread_cpu_ns());
    let a = Terrain::load(&[asset("la/NASADEM_HGT_n34w119_3arcsec.tif")]).unwrap();
    let load_ms = t0.elapsed().as_secs_f64() * 1e3;
    let cpu = thread_cpu_ns()
        .zip(c0)
        .map(|(b, a)| format!(", {:.0} ms on-CPU", (b - a) as f64 * 1e-6))
        .unwrap_or_default();
    println!(
        "shipped LA asset: {} loaded in {load_ms:.0} ms wall-clock{cpu}",
        a.descriptions()[0]
    );
    let src = &a.sources()[0];
    assert_eq!((src.raster().width, src.raster().height), (1201, 1201));
    // Query throughput on the mosaic (lat/lon) and on a local grid (east/north).
    let mut seed = 1u64;
    let mut rnd = || {
        seed = seed
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (seed >> 11) as f64 / (1u64 << 53) as f64
    };
    let pts: Vec<(f64, f64)> = (0..1_000_000)
        .map(|_| (34.0 + rnd(), -119.0 + rnd()))
        .collect();
    let (t0, c0) = (Instant::now(), thread_cpu_ns());
    let sum: f64 = pts
        .iter()
        .filter_map(|&(la, lo)| a.height_msl_m(la, lo))
        .sum();
    let (dt, cpu) = (
        t0.elapsed().as_secs_f64(),
        thread_cpu_ns().zip(c0).map(|(b, a)| b - a),
    );
    println!(
        "Terrain::height_msl_m, random points: {} (checksum {sum:.0})",
        rate(pts.len(), dt, cpu)
    );
    let s = shared_sources_or_skip!();
    // At the kept samples (every 3rd 1″ sample) the copy is the original exactly.
    for r in (0..3601).step_by(37 * 3) {
        for c in (0..3601).step_by(41 * 3) {
            let o = s.nasadem.raster().get(c, r).unwrap();
            let k = src.raster().get(c / 3, r / 3).unwrap();
            assert_eq!(o, k, "sample ({c}, {r})");
        }
    }
    // Between them it is a 3″ bilinear surface: 20,000 random points compared with the 1″
    // original. Stated tolerance: median |Δ| ≤ 3 m, 99th percentile ≤ 30 m, worst ≤ 120 m (steep
    // San Gabriel canyons lose their detail at 90 m).
    let mut d: Vec<f64> = pts[..20_000]
        .iter()
        .map(|&(la, lo)| (h(src, la, lo) - h(&s.nasadem, la, lo)).abs())
        .collect();
    d.sort_by(f64::total_cmp);
    let (med, p99, worst) = (d[d.len() / 2], d[d.len() * 99 / 100], d[d.len() - 1]);
    println!("3″ asset vs 1″ NASADEM: median |Δ| {med:.2} m, 99 % {p99:.1} m, worst {worst:.1} m");
    assert!(med <= 3.0 && p99 <= 30.0 && worst <= 120.0);
}

#[test]
fn shipped_sf_assets_are_the_originals() {
    let dir = shared_or_skip!();
    for name in ["N37W122.hgt", "N37W123.hgt"] {
        let a = std::fs::read(asset("sf").join(name)).unwrap();
        let o = std::fs::read(dir.join("sf").join(name)).unwrap();
        assert!(a == o, "{name} differs from the shared original");
    }
}

#[test]
fn kvny_ktoa_route_coverage_and_clearance_on_the_shipped_asset() {
    let terrain = Terrain::load(&[asset("la/NASADEM_HGT_n34w119_3arcsec.tif")]).unwrap();
    let frame = LocalFrame::new(34.20981, -118.48998); // KVNY
    let t0 = Instant::now();
    let local = LocalTerrain::build(
        &terrain,
        &frame,
        (-30_000.0, 30_000.0),
        (-50_000.0, 10_000.0),
        90.0,
    )
    .unwrap();
    println!(
        "LocalTerrain 60 km × 60 km at 90 m ({}×{} nodes) built in {:.0} ms",
        local.size().0,
        local.size().1,
        t0.elapsed().as_secs_f64() * 1e3
    );
    // Straight KVNY → KTOA at 3,000 ft MSL (914 m): the part north of 34° N has data. Along the
    // chord that share is (34.20981 − 34)/(34.20981 − 33.80339) of its length, within the
    // curvature of a 47 km chord (< 0.1 %) and half a 90 m cell.
    let ktoa = frame.enu_from_geodetic(&voltwake_sim::frames::Geodetic::new(
        33.80339, -118.33962, 914.0,
    ));
    let path: Vec<[f64; 3]> = (0..=100)
        .map(|i| {
            let f = i as f64 / 100.0;
            [ktoa.x * f, ktoa.y * f, 914.0]
        })
        .collect();
    let r = local.clearance_along(&path);
    let want = (34.20981 - 34.0) / (34.20981 - 33.80339);
    println!(
        "KVNY→KTOA at 914 m: checked {:.4} (expected {want:.4}), min AGL {:?}",
        r.checked_fraction, r.min_agl_m
    );
    assert!((r.checked_fraction - want).abs() < 0.005, "{r:?}");
    // The Santa Monica Mountains on the way rise to ~500 m here: clear at 914 m, no impact.
    let agl = r.min_agl_m.unwrap();
    assert!(agl > 200.0 && agl < 914.0, "{agl}");
    assert!(r.first_impact.is_none());
    // From KVNY at 1,000 m MSL towards Mount Lukens (34.2688 N, 118.2384 W; 5,074 ft = 1,547 m,
    // USGS), which rises above that height: an impact where the ground reaches 1,000 m.
    let (le, ln) = frame.en_from_latlon(34.2688, -118.2384);
    let lukens: Vec<[f64; 3]> = (0..=50)
        .map(|i| [le * i as f64 / 50.0, ln * i as f64 / 50.0, 1000.0])
        .collect();
    let r = local.clearance_along(&lukens);
    let imp = r.first_impact.expect("Mount Lukens rises above 1,000 m");
    let (lat, lon) = frame.latlon_from_en(imp.point_enu_m[0], imp.point_enu_m[1]);
    let ground = terrain.height_msl_m(lat, lon).unwrap();
    println!(
        "towards Mount Lukens at 1,000 m: impact {:.0} m along, ground there {ground:.1} m",
        imp.distance_along_path_m
    );
    // The local 90 m grid's triangles against the asset's bilinear surface: within 15 m.
    assert!(
        (ground - 1000.0).abs() < 15.0,
        "terrain at the impact {ground}"
    );
    assert!(r.min_agl_m.unwrap() < 0.0);
    // Local-grid query throughput.
    let n = 2_000_000;
    let pts: Vec<(f64, f64)> = (0..n)
        .map(|i| {
            let f = i as f64 / n as f64;
            (
                -29_000.0 + 58_000.0 * f,
                -49_000.0 + 58_000.0 * (f * 7919.0).fract(),
            )
        })
        .collect();
    let (t0, c0) = (Instant::now(), thread_cpu_ns());
    let acc: f64 = pts
        .iter()
        .filter_map(|&(e, n)| local.height_msl_m(e, n))
        .sum();
    let (dt, cpu) = (
        t0.elapsed().as_secs_f64(),
        thread_cpu_ns().zip(c0).map(|(b, a)| b - a),
    );
    println!(
        "LocalTerrain::height_msl_m: {} (checksum {acc:.0})",
        rate(n, dt, cpu)
    );
    // The display products are sized as asked.
    let mesh = local.display_mesh(100_000);
    assert!(mesh.positions_enu_m.len() <= 100_000 && !mesh.triangles.is_empty());
    let img = local.hillshade_rgba(256, 256, &Default::default());
    assert_eq!(img.len(), 256 * 256 * 4);
}
