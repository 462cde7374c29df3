//! The Los Angeles terrain mosaic shipped in `assets/terrain/` (1″ NASADEM N34 W119, 1″ SRTM1
//! N33 W119, 30″ GMTED2010 crop; see `assets/terrain/PROVENANCE.md`): field elevations against
//! published ones, which source answers where, and (when the shared data folder is present) each
//! shipped copy against its original.
//!
//! The shared folder is found from `VOLTWAKE_SHARED_DIR`, else `<repo root>/../shared`; without it
//! the comparisons with the originals print "skipped: … not found" and pass. Everything else
//! reads only `assets/`.

use std::path::{Path, PathBuf};

use voltwake_sim::terrain::{LoadOptions, Source, Terrain};

const NASADEM_1: &str = "la/NASADEM_HGT_n34w119_1arcsec.tif";
const SRTM1_N33: &str = "socal/SRTM1_N33W119_1arcsec.tif";
const GMTED_30: &str = "socal/GMTED2010_md30_socal_crop.tif";

fn repo_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .expect("sim/ has a parent")
        .to_path_buf()
}

fn asset(p: &str) -> PathBuf {
    repo_root().join("assets/terrain").join(p)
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

/// The mosaic as the LA scenes list it (finest first is the mosaic's own rule; listed here
/// coarse first on purpose).
fn mosaic() -> Terrain {
    Terrain::load(&[asset(GMTED_30), asset(SRTM1_N33), asset(NASADEM_1)]).unwrap()
}

fn ft_to_m(ft: f64) -> f64 {
    ft * 0.3048
}

#[test]
fn field_elevations_from_the_shipped_mosaic() {
    let t = mosaic();
    let labels: Vec<String> = t.sources().iter().map(|s| s.resolution().label()).collect();
    assert_eq!(labels, ["1″", "1″", "30″"], "{:?}", t.descriptions());
    // Published field elevations (FAA Airport Master Records, form 5010; the same values are in
    // the scenes' [[airports]]): KTOA Zamperini Field 103 ft (31.4 m) at 33.80339 N
    // 118.33962 W; KPOC Brackett Field 1,011 ft (308.2 m) at 34.09132 N 117.78218 W.
    //
    // Tolerances: a field elevation is the highest point of the landing surfaces, the DEM height
    // is at the reference point, and SRTM's absolute height error is 12.6 m at 90 % over North
    // America (Rodríguez et al. 2006, "A global assessment of the SRTM performance", PE&RS 72(3),
    // table 2): 12 m for the 1″ readings. GMTED2010's 30″ median product has an RMSE of about
    // 30 m against global control points (Danielson & Gesch 2011, USGS OFR 2011-1073, table 6),
    // less on flat ground: 30 m for KPOC, which only the 30″ grid covers (east of 118° W).
    let cases = [
        ("KTOA", 33.80339, -118.33962, 103.0, "1″", 12.0),
        ("KPOC", 34.09132, -117.78218, 1011.0, "30″", 30.0),
    ];
    for (id, lat, lon, elev_ft, res, tol_m) in cases {
        let (h, r) = t.sample_with_resolution(lat, lon).unwrap();
        let want = ft_to_m(elev_ft);
        println!(
            "{id}: {h:.1} m from the {} source (published {want:.1} m)",
            r.label()
        );
        assert_eq!(r.label(), res, "{id}");
        assert!((h - want).abs() <= tol_m, "{id}: {h:.1} m vs {want:.1} m");
    }
    // The water voids of N33W119 (7,670 in the original, shared README) stay no data in the
    // copy, and at each of them the mosaic answers from the 30″ grid.
    let srtm = Source::load(&asset(SRTM1_N33), &LoadOptions::default()).unwrap();
    let r = srtm.raster();
    let mut voids = 0;
    for row in 0..r.height {
        for col in 0..r.width {
            if r.get(col, row).is_some_and(f32::is_nan) {
                voids += 1;
                let (lon, lat) = (r.x0 + col as f64 * r.dx, r.y0 - row as f64 * r.dy);
                let (_, res) = t.sample_with_resolution(lat, lon).unwrap();
                assert_eq!(res.label(), "30″", "void at {lat:.5} N {lon:.5}");
            }
        }
    }
    assert_eq!(voids, 7670);
}

/// Sample-by-sample agreement of a copy with its original over the copy's extent: the copy's
/// sample (c, r) is the original's at the same position; returns (samples compared, largest
/// |Δ| m, voids in the original, voids in the copy).
fn compare(copy: &Source, orig: &Source) -> (usize, f64, usize, usize) {
    let (a, o) = (copy.raster(), orig.raster());
    // Offsets of the copy's first sample in the original's grid (whole samples).
    let (fc, fr) = o.col_row(a.x0, a.y0);
    assert!(
        (fc - fc.round()).abs() < 1e-6 && (fr - fr.round()).abs() < 1e-6,
        "{} is not on {}'s sample grid ({fc}, {fr})",
        copy.path().display(),
        orig.path().display()
    );
    assert!((a.dx - o.dx).abs() < 1e-12 && (a.dy - o.dy).abs() < 1e-12);
    let (c0, r0) = (fc.round() as usize, fr.round() as usize);
    let (mut n, mut worst, mut vo, mut va) = (0, 0.0f64, 0, 0);
    for r in 0..a.height {
        for c in 0..a.width {
            let k = a.get(c, r).unwrap();
            let v = o.get(c0 + c, r0 + r).unwrap();
            vo += usize::from(v.is_nan());
            va += usize::from(k.is_nan());
            assert_eq!(k.is_nan(), v.is_nan(), "void mismatch at ({c}, {r})");
            if !v.is_nan() {
                worst = worst.max((k - v).abs() as f64);
            }
            n += 1;
        }
    }
    (n, worst, vo, va)
}

#[test]
fn shipped_mosaic_copies_match_their_originals() {
    let Some(dir) = shared_terrain_dir() else {
        return;
    };
    let raw = LoadOptions::default(); // no void filling: voids are compared as voids
    for (copy, orig, exact) in [
        (NASADEM_1, "la/NASADEM_HGT_n34w119.tif", true),
        (SRTM1_N33, "socal/N33W119.hgt", true),
        (GMTED_30, "socal/md30_gmted_gmt.tif", false),
    ] {
        let a = Source::load(&asset(copy), &raw).unwrap();
        let o = Source::load(&dir.join(orig), &raw).unwrap();
        let (n, worst, vo, va) = compare(&a, &o);
        println!(
            "{copy} vs {orig}: {n} samples, largest |Δ| {worst} m, voids {va} (original {vo})"
        );
        // The 1″ copies are the integer originals, sample for sample; the GMTED crop is the
        // float32 original rounded to whole metres (|Δ| ≤ 0.5 m).
        if exact {
            assert_eq!(worst, 0.0, "{copy}");
        } else {
            assert!(worst <= 0.5, "{copy}: {worst} m");
        }
        if copy == SRTM1_N33 {
            // The whole tile, with its 7,670 voids kept as no data (shared README).
            assert_eq!((n, va), (3601 * 3601, 7670));
        }
    }
}
