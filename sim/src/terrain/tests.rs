//! Loader tests on files built byte by byte ([`super::tiff_builder`]): every supported layout
//! decodes to the same heights; georeferencing conventions; hostile files give errors naming the
//! file, never panics.

use std::path::{Path, PathBuf};

use super::tiff_builder::{TagVal, TiffSpec};
use super::*;

fn write(dir: &Path, name: &str, bytes: &[u8]) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, bytes).unwrap();
    p
}

/// A 37×23 test grid with a mix of slopes and negative heights, exactly representable in every
/// sample type used (multiples of 0.25 within ±2000).
fn grid_values(w: usize, h: usize, integer: bool) -> Vec<f64> {
    let mut v = Vec::with_capacity(w * h);
    for r in 0..h {
        for c in 0..w {
            let base = 300.0 + 17.0 * c as f64 - 29.0 * r as f64 + ((c * r) % 7) as f64 * 3.0;
            v.push(if integer {
                base
            } else {
                base + 0.25 * ((c + r) % 4) as f64
            });
        }
    }
    v
}

fn load_one(p: &Path) -> Result<Source, TerrainError> {
    Source::load(p, &LoadOptions::default())
}

/// (name, bits, sample format, big endian, compression, predictor, tile size)
type Layout = (&'static str, u16, u16, bool, u16, u16, Option<(u32, u32)>);

#[test]
fn every_supported_layout_decodes_to_the_same_heights() {
    let dir = tempfile::tempdir().unwrap();
    let (w, h) = (37u32, 23u32);
    // (name, bits, format, big endian, compression, predictor, tile)
    let cases: &[Layout] = &[
        ("i16_strips_none_le", 16, 2, false, 1, 1, None),
        ("i16_strips_none_be", 16, 2, true, 1, 1, None),
        (
            "i16_tiles_deflate_pred2",
            16,
            2,
            false,
            8,
            2,
            Some((16, 16)),
        ),
        ("i16_strips_deflate_pred2_be", 16, 2, true, 8, 2, None),
        ("i32_strips_deflate", 32, 2, false, 8, 1, None),
        ("i32_tiles_pred2_be", 32, 2, true, 8, 2, Some((16, 32))),
        ("u16_tiles_none", 16, 1, false, 1, 1, Some((32, 16))),
        ("u16_strips_pred2", 16, 1, false, 8, 2, None),
        (
            "f32_tiles_deflate_pred3",
            32,
            3,
            false,
            8,
            3,
            Some((16, 16)),
        ),
        ("f32_strips_deflate_pred3_be", 32, 3, true, 8, 3, None),
        ("f32_strips_none", 32, 3, false, 1, 1, None),
        (
            "f64_tiles_deflate_pred3",
            64,
            3,
            false,
            8,
            3,
            Some((16, 16)),
        ),
        ("f64_strips_none_be", 64, 3, true, 1, 1, None),
    ];
    for &(name, bits, fmt, be, comp, pred, tile) in cases {
        let integer = fmt != 3;
        let mut vals = grid_values(w as usize, h as usize, integer);
        if fmt == 1 {
            for v in vals.iter_mut() {
                *v += 1000.0; // unsigned
            }
        }
        let mut spec = TiffSpec::geographic(w, h, vals.clone(), -118.5, 34.5, 0.001);
        spec.bits = bits;
        spec.sample_format = fmt;
        spec.big_endian = be;
        spec.compression = comp;
        spec.predictor = pred;
        spec.tile = tile;
        let p = write(dir.path(), &format!("{name}.tif"), &spec.build());
        let s = load_one(&p).unwrap_or_else(|e| panic!("{name}: {e}"));
        let r = s.raster();
        assert_eq!((r.width, r.height), (w as usize, h as usize), "{name}");
        for row in 0..h as usize {
            for col in 0..w as usize {
                let lat = 34.5 - row as f64 * 0.001;
                let lon = -118.5 + col as f64 * 0.001;
                let got = s.height_msl_m(lat, lon).unwrap();
                let want = vals[row * w as usize + col];
                assert!(
                    (got - want).abs() < 1e-3,
                    "{name} ({col},{row}): {got} vs {want}"
                );
            }
        }
        assert_eq!(s.info().void_cells, 0, "{name}");
    }
}

#[test]
fn pixel_is_area_and_pixel_is_point() {
    let dir = tempfile::tempdir().unwrap();
    let vals = grid_values(8, 6, true);
    let point = TiffSpec::geographic(8, 6, vals.clone(), 10.0, 50.0, 0.5);
    let mut area = point.clone();
    area.set_tag(
        34735,
        TagVal::Short(vec![
            1, 1, 0, 3, 1024, 0, 1, 2, 1025, 0, 1, 1, 2048, 0, 1, 4326,
        ]),
    );
    let sp = load_one(&write(dir.path(), "point.tif", &point.build())).unwrap();
    let sa = load_one(&write(dir.path(), "area.tif", &area.build())).unwrap();
    // PixelIsPoint: the tie point is the first sample's centre.
    assert_eq!((sp.raster().x0, sp.raster().y0), (10.0, 50.0));
    assert_eq!(sp.info().raster_type, RasterType::PixelIsPoint);
    // PixelIsArea: it is the outer corner; the first centre is half a pixel in.
    assert_eq!((sa.raster().x0, sa.raster().y0), (10.25, 49.75));
    assert_eq!(sa.info().raster_type, RasterType::PixelIsArea);
    // Footprints: pixel areas around the centres.
    let b = sa.bounds();
    assert_eq!(
        (b.west_deg, b.east_deg, b.south_deg, b.north_deg),
        (10.0, 14.0, 47.0, 50.0)
    );
    assert!(sa.height_msl_m(49.99, 10.01).is_some());
    assert!(sa.height_msl_m(50.01, 10.01).is_none());
}

#[test]
fn world_file_and_model_transformation() {
    let dir = tempfile::tempdir().unwrap();
    let vals = grid_values(8, 6, true);
    let mut spec = TiffSpec::geographic(8, 6, vals.clone(), 10.0, 50.0, 0.5);
    spec.remove_tag(33550);
    spec.remove_tag(33922);
    let p = write(dir.path(), "nogeo.tif", &spec.build());
    match load_one(&p) {
        Err(TerrainError::MissingGeoreference { path, detail }) => {
            assert_eq!(path, p);
            assert!(detail.contains("world file"), "{detail}");
        }
        other => panic!("{other:?}"),
    }
    // A world file gives the centre of the upper-left pixel.
    std::fs::write(
        dir.path().join("nogeo.tfw"),
        "0.5\n0\n0\n-0.5\n10.0\n50.0\n",
    )
    .unwrap();
    let s = load_one(&p).unwrap();
    assert_eq!(s.info().georeferenced_from, "world file");
    assert_eq!(
        (s.raster().x0, s.raster().y0, s.raster().dx, s.raster().dy),
        (10.0, 50.0, 0.5, 0.5)
    );
    // A world file with a rotation is refused.
    std::fs::write(
        dir.path().join("nogeo.tfw"),
        "0.5\n0.1\n0\n-0.5\n10.0\n50.0\n",
    )
    .unwrap();
    assert!(matches!(
        load_one(&p),
        Err(TerrainError::Unsupported { .. })
    ));
    std::fs::write(dir.path().join("nogeo.tfw"), "0.5\n0\n0\n").unwrap();
    assert!(matches!(load_one(&p), Err(TerrainError::Malformed { .. })));
    // ModelTransformation (PixelIsPoint): x = 0.5·i + 10, y = −0.5·j + 50.
    let mut mt = spec.clone();
    mt.set_tag(
        34264,
        TagVal::Double(vec![
            0.5, 0.0, 0.0, 10.0, 0.0, -0.5, 0.0, 50.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0,
        ]),
    );
    let s = load_one(&write(dir.path(), "mt.tif", &mt.build())).unwrap();
    assert_eq!(
        (s.raster().x0, s.raster().y0, s.raster().dx, s.raster().dy),
        (10.0, 50.0, 0.5, 0.5)
    );
    // GeoTIFF tags without a GeoKeyDirectory: the CRS is unknown.
    let mut nokeys = TiffSpec::geographic(8, 6, vals, 10.0, 50.0, 0.5);
    nokeys.remove_tag(34735);
    let p = write(dir.path(), "nokeys.tif", &nokeys.build());
    assert!(matches!(
        load_one(&p),
        Err(TerrainError::MissingGeoreference { .. })
    ));
}

#[test]
fn utm_geotiff_is_projected_with_the_utm_crate() {
    let dir = tempfile::tempdir().unwrap();
    // Plane in UTM 11N: h = 1000 + 0.01·(E − E0) − 0.02·(N0 − N), PixelIsArea tie at the corner.
    let (e0, n0, s) = (380_000.0, 3_800_000.0, 30.0);
    let (w, h) = (40usize, 30usize);
    let mut vals = Vec::new();
    for r in 0..h {
        for c in 0..w {
            vals.push(1000.0 + 0.01 * (c as f64 * s) - 0.02 * (r as f64 * s));
        }
    }
    let mut spec = TiffSpec::geographic(w as u32, h as u32, vals, 0.0, 0.0, 0.0);
    spec.sample_format = 3;
    spec.bits = 32;
    spec.set_tag(33550, TagVal::Double(vec![s, s, 0.0]));
    spec.set_tag(
        33922,
        TagVal::Double(vec![0.0, 0.0, 0.0, e0 - s / 2.0, n0 + s / 2.0, 0.0]),
    );
    spec.set_tag(
        34735,
        TagVal::Short(vec![
            1, 1, 0, 4, 1024, 0, 1, 1, 1025, 0, 1, 1, 3072, 0, 1, 32611, 3076, 0, 1, 9001,
        ]),
    );
    let src = load_one(&write(dir.path(), "utm.tif", &spec.build())).unwrap();
    assert_eq!(
        src.raster().crs,
        Crs::Utm {
            zone: 11,
            north: true
        }
    );
    assert_eq!((src.raster().x0, src.raster().y0), (e0, n0));
    // Query at the lat/lon of a known UTM point (inverse-projected): the plane value there.
    let crs = src.raster().crs;
    let (pe, pn) = (e0 + 333.3, n0 - 444.4);
    let (lat, lon) = crs.latlon_from_xy(pe, pn).unwrap();
    let got = src.height_msl_m(lat, lon).unwrap();
    let want = 1000.0 + 0.01 * 333.3 - 0.02 * 444.4;
    assert!((got - want).abs() < 1e-3, "{got} vs {want}");
    // Its geographic bounds enclose the projected footprint.
    let b = src.bounds();
    let (lat_c, lon_c) = crs
        .latlon_from_xy(e0 - s / 2.0 + 1.0, n0 + s / 2.0 - 1.0)
        .unwrap();
    assert!(b.contains(lat_c, lon_c));
    // Other projected CRSs are refused by name.
    spec.set_tag(
        34735,
        TagVal::Short(vec![1, 1, 0, 2, 1024, 0, 1, 1, 3072, 0, 1, 3857]),
    );
    match load_one(&write(dir.path(), "merc.tif", &spec.build())) {
        Err(TerrainError::Unsupported { what, .. }) => {
            assert!(what.contains("EPSG:3857"), "{what}")
        }
        other => panic!("{other:?}"),
    }
    spec.set_tag(
        34735,
        TagVal::Short(vec![1, 1, 0, 2, 1024, 0, 1, 2, 2048, 0, 1, 4269]),
    );
    match load_one(&write(dir.path(), "nad83.tif", &spec.build())) {
        Err(TerrainError::Unsupported { what, .. }) => {
            assert!(what.contains("EPSG:4269"), "{what}")
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn nodata_tag_voids_and_implausible_values() {
    let dir = tempfile::tempdir().unwrap();
    let mut vals = grid_values(10, 10, true);
    vals[0] = 32767.0; // GDAL_NODATA below
    vals[55] = -32768.0; // SRTM void
    let mut spec = TiffSpec::geographic(10, 10, vals.clone(), 0.0, 1.0, 0.1);
    spec.set_tag(42113, TagVal::Ascii("32767".into()));
    let opts = LoadOptions {
        fill_voids_max_dist_cells: 0,
        ..LoadOptions::default()
    };
    let p = write(dir.path(), "nd.tif", &spec.build());
    let s = Source::load(&p, &opts).unwrap();
    assert_eq!(s.info().void_cells, 2);
    assert!(s.height_msl_m(1.0, 0.0).is_none());
    assert!(s.height_msl_m(0.5, 0.5).is_none()); // (col 5, row 5)
    assert!(s.height_msl_m(0.5, 0.45).is_none()); // touches the void with weight
    assert!(s.height_msl_m(0.5, 0.3).is_some());
    // By default voids stay no data (never heights).
    let s = load_one(&p).unwrap();
    assert_eq!(
        (s.info().void_cells, s.info().filled_cells, s.nodata_cells()),
        (2, 0, 2)
    );
    assert!(s.height_msl_m(0.5, 0.5).is_none());
    // Asked to, a single source fills both single-cell voids (1 cell from data).
    let fill = LoadOptions {
        fill_voids_max_dist_cells: 3,
        ..LoadOptions::default()
    };
    let s = Source::load(&p, &fill).unwrap();
    assert_eq!(
        (s.info().void_cells, s.info().filled_cells, s.nodata_cells()),
        (2, 2, 0)
    );
    // Float NaN and implausible heights are no data.
    let mut f = TiffSpec::geographic(10, 10, vals, 0.0, 1.0, 0.1);
    f.bits = 32;
    f.sample_format = 3;
    f.samples[0] = f64::NAN;
    f.samples[1] = 1.0e30;
    f.samples[55] = 500.0;
    let s = Source::load(&write(dir.path(), "nan.tif", &f.build()), &opts).unwrap();
    assert_eq!((s.info().void_cells, s.info().implausible_cells), (2, 1));
    assert!(s.height_msl_m(1.0, 0.1).is_none());
    // A non-numeric GDAL_NODATA is malformed.
    spec.set_tag(42113, TagVal::Ascii("none".into()));
    assert!(matches!(
        load_one(&write(dir.path(), "ndbad.tif", &spec.build())),
        Err(TerrainError::Malformed { .. })
    ));
}

#[test]
fn hostile_files_are_errors_naming_the_file() {
    let dir = tempfile::tempdir().unwrap();
    let base = TiffSpec::geographic(40, 30, grid_values(40, 30, true), 0.0, 1.0, 0.01);
    let named = |r: Result<Source, TerrainError>, p: &Path| -> TerrainError {
        let e = r.expect_err("hostile file loaded");
        let msg = e.to_string();
        assert!(msg.contains(&p.display().to_string()), "{msg}");
        e
    };
    // Truncation anywhere (uncompressed and Deflate): always an error, never a panic.
    for comp in [1u16, 8] {
        let mut spec = base.clone();
        spec.compression = comp;
        let full = spec.build();
        // Every cut in the header, then every 17 bytes through the data and the IFD.
        for cut in (0..16).chain((16..full.len()).step_by(17)) {
            let p = write(dir.path(), "cut.tif", &full[..cut]);
            let _ = named(load_one(&p), &p);
        }
    }
    // Cutting the uncompressed image data is reported as a truncation.
    let full = base.build();
    let p = write(dir.path(), "half.tif", &full[..full.len() / 2]);
    let e = named(load_one(&p), &p);
    assert!(
        matches!(
            e,
            TerrainError::Truncated { .. } | TerrainError::Malformed { .. }
        ),
        "{e}"
    );
    // Corrupted bytes (deterministic pseudo-random flips) in an uncompressed int16 strip file
    // and a tiled float32 Deflate + predictor 3 file: Ok or Err, never a panic.
    let mut float = base.clone();
    float.bits = 32;
    float.sample_format = 3;
    float.compression = 8;
    float.predictor = 3;
    float.tile = Some((16, 16));
    let float_bytes = float.build();
    let mut seed = 0x2545_f491_4f6c_dd1du64;
    for i in 0..200 {
        let mut b = if i % 2 == 0 {
            full.clone()
        } else {
            float_bytes.clone()
        };
        for _ in 0..1 + i % 4 {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            let at = (seed % b.len() as u64) as usize;
            b[at] ^= (seed >> 32) as u8 | 1;
        }
        let p = write(dir.path(), "flip.tif", &b);
        let _ = load_one(&p);
    }
    // Corrupt header.
    let p = write(
        dir.path(),
        "hdr.tif",
        b"II*\0\xff\xff\xff\x7fgarbage-garbage",
    );
    let _ = named(load_one(&p), &p);
    // Absurd declared size: refused before reading, whatever the file really holds.
    for (dw, dh) in [(100_000, 100_000), (7_000, 7_000), (u32::MAX, 2)] {
        let mut spec = base.clone();
        spec.declared_size = Some((dw, dh));
        let p = write(dir.path(), "huge.tif", &spec.build());
        match load_one(&p) {
            Err(TerrainError::TooLarge { width, height, .. }) => {
                assert_eq!((width, height), (dw as u64, dh as u64))
            }
            Err(e) => assert!(e.to_string().contains("huge.tif"), "{e}"),
            Ok(_) => panic!("{dw}×{dh} loaded"),
        }
    }
    // Under the cell limit, but far more than the file holds: refused before decoding.
    for comp in [1u16, 8] {
        let mut spec = base.clone();
        spec.compression = comp;
        spec.declared_size = Some((4000, 4000));
        spec.rows_per_strip = 4000; // one strip, as a 4000-row image would have
        let p = write(dir.path(), "big_claim.tif", &spec.build());
        match load_one(&p) {
            Err(TerrainError::Truncated { detail, .. }) => {
                assert!(detail.contains("4000×4000"), "{detail}")
            }
            other => panic!("{other:?}"),
        }
    }
    let p = write(dir.path(), "small_budget.tif", &base.build());
    let tight = LoadOptions {
        max_cells: 1000,
        ..LoadOptions::default()
    };
    assert!(matches!(
        Source::load(&p, &tight),
        Err(TerrainError::TooLarge { cells: 1200, .. })
    ));
    // Unsupported sample types and layouts.
    let mut unsupported: Vec<(&str, TiffSpec)> = Vec::new();
    let mut s = base.clone();
    s.bits = 8;
    s.sample_format = 1;
    unsupported.push(("u8", s));
    let mut s = base.clone();
    s.bits = 64;
    s.sample_format = 2;
    unsupported.push(("i64", s));
    let mut s = base.clone();
    s.samples_per_pixel = 3;
    unsupported.push(("rgb", s));
    let mut s = base.clone();
    s.set_tag(259, TagVal::Short(vec![7]));
    unsupported.push(("jpeg", s));
    let mut s = base.clone();
    s.set_tag(33922, TagVal::Double(vec![0.0; 12]));
    unsupported.push(("two_tiepoints", s));
    for (name, spec) in unsupported {
        let p = write(dir.path(), &format!("{name}.tif"), &spec.build());
        let e = named(load_one(&p), &p);
        assert!(matches!(e, TerrainError::Unsupported { .. }), "{name}: {e}");
    }
    // An unknown predictor: the decoder calls it a format error.
    let mut s = base.clone();
    s.set_tag(317, TagVal::Short(vec![9]));
    let p = write(dir.path(), "predictor9.tif", &s.build());
    let e = named(load_one(&p), &p);
    assert!(
        matches!(
            e,
            TerrainError::Malformed { .. } | TerrainError::Unsupported { .. }
        ),
        "{e}"
    );
    // Only a reduced-resolution image (NewSubfileType bit 0) and nothing else.
    let mut s = base.clone();
    s.set_tag(254, TagVal::Long(vec![1]));
    let p = write(dir.path(), "overview_only.tif", &s.build());
    assert!(matches!(
        named(load_one(&p), &p),
        TerrainError::Malformed { .. }
    ));
    // Zero or negative pixel scale.
    let mut s = base.clone();
    s.set_tag(33550, TagVal::Double(vec![0.0, 0.01, 0.0]));
    let p = write(dir.path(), "zeroscale.tif", &s.build());
    assert!(matches!(
        named(load_one(&p), &p),
        TerrainError::Malformed { .. }
    ));
    // A 1×N image is no height grid.
    let s = TiffSpec::geographic(1, 5, vec![1.0; 5], 0.0, 1.0, 0.01);
    let p = write(dir.path(), "thin.tif", &s.build());
    let _ = named(load_one(&p), &p);
    // Missing, empty, not a TIFF, a directory.
    let p = dir.path().join("missing.tif");
    assert!(matches!(
        named(load_one(&p), &p),
        TerrainError::NotFound { .. }
    ));
    let p = write(dir.path(), "empty.tif", b"");
    assert!(matches!(
        named(load_one(&p), &p),
        TerrainError::Truncated { .. }
    ));
    let p = write(dir.path(), "text.tif", b"this is not a tiff at all");
    assert!(matches!(
        named(load_one(&p), &p),
        TerrainError::Unsupported { .. }
    ));
    let p = dir.path().to_path_buf();
    let _ = named(load_one(&p), &p);
}

#[test]
fn hostile_hgt_files() {
    let dir = tempfile::tempdir().unwrap();
    let p = write(dir.path(), "N10E010.hgt", &vec![0u8; 1000]);
    assert!(matches!(load_one(&p), Err(TerrainError::Truncated { .. })));
    let p = write(dir.path(), "N10E010b.hgt", &vec![0u8; 1201 * 1201 * 2 + 2]);
    assert!(matches!(load_one(&p), Err(TerrainError::Truncated { .. })));
    let p = write(dir.path(), "tile.hgt", &vec![0u8; 1201 * 1201 * 2]);
    match load_one(&p) {
        Err(e @ TerrainError::MissingGeoreference { .. }) => {
            assert!(e.to_string().contains("tile.hgt"))
        }
        other => panic!("{other:?}"),
    }
    // A valid all-void tile loads with no data anywhere.
    let mut b = Vec::with_capacity(1201 * 1201 * 2);
    for _ in 0..1201 * 1201 {
        b.extend_from_slice(&i16::MIN.to_be_bytes());
    }
    let s = load_one(&write(dir.path(), "S01W001.hgt", &b)).unwrap();
    assert_eq!(s.nodata_cells(), 1201 * 1201);
    assert!(s.height_msl_m(-0.5, -0.5).is_none());
    assert!(s.covers(-0.5, -0.5));
}

#[test]
fn mosaic_first_source_with_data_wins() {
    let dir = tempfile::tempdir().unwrap();
    // Source A: 100 m everywhere with a large void; source B: 200 m, bigger footprint.
    let mut a = vec![100.0; 20 * 20];
    for r in 5..15 {
        for c in 5..15 {
            a[r * 20 + c] = -32768.0;
        }
    }
    let pa = write(
        dir.path(),
        "a.tif",
        &TiffSpec::geographic(20, 20, a, 0.0, 1.0, 0.05).build(),
    );
    let pb = write(
        dir.path(),
        "b.tif",
        &TiffSpec::geographic(40, 40, vec![200.0; 1600], -0.5, 1.5, 0.05).build(),
    );
    let t = Terrain::load(&[pa, pb]).unwrap();
    assert_eq!(t.height_msl_m(0.9, 0.1), Some(100.0)); // A covers with data
    assert_eq!(t.height_msl_m(0.5, 0.5), Some(200.0)); // A's void: B answers
    assert_eq!(t.height_msl_m(1.4, -0.4), Some(200.0)); // only B
    assert_eq!(t.height_msl_m(5.0, 5.0), None); // nobody
    assert!(t.covers(0.5, 0.5) && !t.covers(5.0, 5.0));
    assert_eq!(t.descriptions().len(), 2);
    assert!(
        t.descriptions()[0].contains("a.tif"),
        "{}",
        t.descriptions()[0]
    );
    assert!(Terrain::empty().height_msl_m(0.5, 0.5).is_none());
    assert!(Terrain::empty().bounds().is_none());
    // A missing file fails the whole load, naming it.
    let e = Terrain::load(&[dir.path().join("nope.hgt")]).unwrap_err();
    assert!(e.to_string().contains("nope.hgt"));
}

/// A geographic source built in code: `w`×`h` samples from (`lon0`, `lat0`) (centre of the
/// north-west sample) at `step` degrees, all `height_m` except NaN voids where `void` says.
fn synthetic_source(
    name: &str,
    (w, h): (usize, usize),
    (lon0, lat0): (f64, f64),
    step: f64,
    height_m: f32,
    void: impl Fn(usize, usize) -> bool,
) -> Source {
    let mut hs = vec![height_m; w * h];
    for r in 0..h {
        for c in 0..w {
            if void(c, r) {
                hs[r * w + c] = f32::NAN;
            }
        }
    }
    let raster = Raster::new(w, h, Crs::Wgs84Geographic, (lon0, lat0), (step, step), hs).unwrap();
    let info = SourceInfo {
        path: PathBuf::from(name),
        format: SourceFormat::GeoTiff,
        encoding: "synthetic".into(),
        raster_type: RasterType::PixelIsPoint,
        georeferenced_from: "code".into(),
        void_cells: raster.nodata_count(),
        filled_cells: 0,
        implausible_cells: 0,
    };
    Source::new(raster, info)
}

#[test]
fn the_finest_source_with_data_wins_whatever_the_listing_order() {
    // Fine: 1″-like, 0.001° spacing, 100 m, lat 0–0.1, lon 0–0.1, with a void block at
    // 0.04–0.06° (samples 40..=60 in both directions). Coarse: 0.01°, 300 m, lat −1..1,
    // lon −1..1, no voids.
    let fine = synthetic_source("fine", (101, 101), (0.0, 0.1), 0.001, 100.0, |c, r| {
        (40..=60).contains(&c) && (40..=60).contains(&r)
    });
    let coarse = synthetic_source("coarse", (201, 201), (-1.0, 1.0), 0.01, 300.0, |_, _| false);
    assert!((fine.resolution().arcsec.unwrap() - 3.6).abs() < 1e-9);
    assert_eq!(coarse.resolution().label(), "36″");
    // 0.001° of latitude on the mean-radius sphere: 111.195 m.
    assert!((fine.resolution().cell_m - 111.195).abs() < 0.01);
    let orders = [
        Terrain::from_sources(vec![fine.clone(), coarse.clone()]),
        Terrain::from_sources(vec![coarse.clone(), fine.clone()]),
        {
            let mut t = Terrain::empty();
            t.push(coarse.clone());
            t.push(fine.clone());
            t
        },
    ];
    for t in &orders {
        assert_eq!(t.sources()[0].path(), Path::new("fine"));
        // Fine data: the fine height.
        assert_eq!(t.sample(0.02, 0.02), Some((100.0, 0)));
        assert_eq!(t.height_msl_m(0.09, 0.01), Some(100.0));
        // In the fine tile's void (and where a void sample carries weight): the coarse height.
        assert_eq!(t.sample(0.05, 0.05), Some((300.0, 1)));
        assert_eq!(t.height_msl_m(0.0395, 0.05), Some(300.0));
        // Outside the fine footprint: the coarse one.
        assert_eq!(t.height_msl_m(0.5, 0.5), Some(300.0));
        assert_eq!(t.height_msl_m(-0.5, -0.5), Some(300.0));
        let (_, r) = t.sample_with_resolution(0.05, 0.05).unwrap();
        assert!(r.is_coarse());
        // Outside both: no data.
        assert_eq!(t.sample(3.0, 3.0), None);
    }
}

#[test]
fn a_mosaic_refuses_void_filling_and_loads_finest_first() {
    let dir = tempfile::tempdir().unwrap();
    // Coarse listed first; fine has a void in the middle.
    let mut fv = vec![100.0; 20 * 20];
    fv[10 * 20 + 10] = -32768.0;
    let pf = write(
        dir.path(),
        "fine.tif",
        &TiffSpec::geographic(20, 20, fv, 0.0, 1.0, 0.01).build(),
    );
    let pc = write(
        dir.path(),
        "coarse.tif",
        &TiffSpec::geographic(10, 10, vec![300.0; 100], -0.5, 1.5, 0.2).build(),
    );
    let t = Terrain::load(&[pc.clone(), pf.clone()]).unwrap();
    assert!(t.sources()[0].path().ends_with("fine.tif"));
    assert_eq!(t.sources()[0].nodata_cells(), 1);
    // The void sample itself (col 10, row 10 → lon 0.10, lat 0.90): the coarse height.
    assert_eq!(t.height_msl_m(0.90, 0.10), Some(300.0));
    assert_eq!(t.height_msl_m(0.95, 0.05), Some(100.0));
    let fill = LoadOptions {
        fill_voids_max_dist_cells: 3,
        ..LoadOptions::default()
    };
    let e = Terrain::load_with(&[pc, pf.clone()], &fill).unwrap_err();
    assert!(matches!(e, TerrainError::Mosaic { .. }), "{e}");
    assert!(e.to_string().contains("void filling"), "{e}");
    // One file may still be filled on request.
    let one = Terrain::load_with(&[pf], &fill).unwrap();
    assert_eq!(one.height_msl_m(0.90, 0.10), Some(100.0));
}

#[test]
fn written_geotiff_round_trips() {
    let dir = tempfile::tempdir().unwrap();
    let (w, h) = (50usize, 40usize);
    let mut hs: Vec<f32> = grid_values(w, h, true).iter().map(|&v| v as f32).collect();
    hs[7] = f32::NAN;
    for (crs, origin, step) in [
        (Crs::Wgs84Geographic, (-119.0, 35.0), 1.0 / 1200.0),
        (
            Crs::Utm {
                zone: 11,
                north: true,
            },
            (380_000.0, 3_800_000.0),
            90.0,
        ),
    ] {
        let r = Raster::new(w, h, crs, origin, (step, step), hs.clone()).unwrap();
        for rt in [RasterType::PixelIsPoint, RasterType::PixelIsArea] {
            let p = dir.path().join("w.tif");
            geotiff_write::write_geotiff_i16(&p, &r, rt).unwrap();
            let opts = LoadOptions {
                fill_voids_max_dist_cells: 0,
                ..LoadOptions::default()
            };
            let s = Source::load(&p, &opts).unwrap();
            let q = s.raster();
            assert_eq!(q.crs, crs);
            assert_eq!(s.info().raster_type, rt);
            assert!((q.x0 - r.x0).abs() < 1e-9 && (q.y0 - r.y0).abs() < 1e-9);
            assert_eq!((q.dx, q.dy), (r.dx, r.dy));
            assert_eq!(s.info().void_cells, 1);
            for (a, b) in q.heights_m().iter().zip(r.heights_m()) {
                assert!(a == b || (a.is_nan() && b.is_nan()));
            }
            assert!(
                s.info().encoding.contains("Deflate + predictor 2"),
                "{}",
                s.info().encoding
            );
        }
    }
}
