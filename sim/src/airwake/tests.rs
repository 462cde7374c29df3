//! Tests of the table format, loader validation, sampler and attachment. Expected values come
//! from closed forms (a linear field is reproduced exactly by trilinear interpolation; the
//! free stream of a turned, scaled wind is known) and from the documented error rules.

#![allow(clippy::needless_range_loop)] // index loops mirror the lattice formulas

use super::npz::{NpyArray, NpyData};
use super::*;
use crate::scenario::{AirwakeAttachment, Building, WindConfig, WindProfile};
use std::collections::BTreeMap;

fn linear_table(frames: usize) -> AirwakeTable {
    // v = (1 + 0.5x − 0.25y + 0.1z, −2 + 0.2x, 0.3z) on a 5×4×3 grid
    let dims = [5usize, 4, 3];
    let origin = [-2.0, -1.5, 0.0];
    let spacing = [1.0, 1.0, 2.0];
    let mut mean = Vec::new();
    for k in 0..dims[2] {
        for j in 0..dims[1] {
            for i in 0..dims[0] {
                let p = [
                    origin[0] + i as f64 * spacing[0],
                    origin[1] + j as f64 * spacing[1],
                    origin[2] + k as f64 * spacing[2],
                ];
                let v = lin(p);
                mean.extend(v.iter().map(|&x| x as f32));
            }
        }
    }
    let n = mean.len();
    let frames = (frames > 0).then(|| Frames {
        interval_s: 2.0,
        count: frames,
        uvw: (0..frames)
            .flat_map(|f| std::iter::repeat_n(f as f32, n))
            .collect(),
    });
    AirwakeTable {
        origin_m: origin,
        spacing_m: spacing,
        dims,
        building: TableBuilding {
            width_m: 2.0,
            length_m: 2.0,
            height_m: 1.0,
            east_m: 0.0,
            north_m: 0.0,
            base_alt_msl_m: 0.0,
            heading_deg: 0.0,
        },
        ref_wind: RefWind {
            speed_mps: 2.0,
            from_rel_deg: 0.0,
            ref_height_m: 0.0,
        },
        rms_uvw: vec![0.0; n],
        mean_uvw: mean,
        frames,
        provenance: "test".into(),
    }
}

fn lin(p: [f64; 3]) -> [f64; 3] {
    [
        1.0 + 0.5 * p[0] - 0.25 * p[1] + 0.1 * p[2],
        -2.0 + 0.2 * p[0],
        0.3 * p[2],
    ]
}

fn building(name: &str, w: f64, l: f64, h: f64, heading: f64) -> Building {
    Building {
        name: name.into(),
        east_m: 100.0,
        north_m: -50.0,
        base_alt_msl_m: Some(12.0),
        length_m: l,
        width_m: w,
        height_m: h,
        heading_deg: heading,
        airwake: Some(AirwakeAttachment {
            table: "x.npz".into(),
            scale_with_wind: true,
            nested: vec![],
        }),
    }
}

fn wind(kt: f64, from: f64) -> WindConfig {
    WindConfig {
        speed_kt: kt,
        from_deg: from,
        profile: WindProfile::Uniform,
    }
}

#[test]
fn trilinear_reproduces_a_linear_field_and_none_outside() {
    let t = linear_table(0);
    for p in [
        [0.3, 0.2, 1.7],
        [-2.0, -1.5, 0.0],
        [2.0, 1.5, 4.0],
        [1.99, -0.7, 3.3],
    ] {
        let v = t.sample_b(p, 0.0).unwrap();
        let e = lin(p);
        for c in 0..3 {
            assert!((v[c] - e[c]).abs() < 1e-5, "{p:?}: {v:?} vs {e:?}");
        }
    }
    assert!(t.sample_b([2.01, 0.0, 1.0], 0.0).is_none());
    assert!(t.sample_b([0.0, 0.0, -0.01], 0.0).is_none());
    assert!(t.sample_b([f64::NAN, 0.0, 1.0], 0.0).is_none());
}

#[test]
fn frames_interpolate_linearly_in_time_and_loop() {
    let t = linear_table(3); // frame f holds the value f everywhere, interval 2 s
    let p = [0.0, 0.0, 1.0];
    let at = |ts: f64| t.sample_b(p, ts).unwrap()[1];
    assert!((at(0.0) - 0.0).abs() < 1e-6);
    assert!((at(1.0) - 0.5).abs() < 1e-6);
    assert!((at(3.0) - 1.5).abs() < 1e-6);
    // between the last frame (2) and the first (0): 5 s is half way
    assert!((at(5.0) - 1.0).abs() < 1e-6);
    // period 6 s
    assert!((at(7.0) - at(1.0)).abs() < 1e-6);
    assert!((at(-5.0) - at(1.0)).abs() < 1e-6);
    assert_eq!(t.period_s(), Some(6.0));
}

#[test]
fn save_load_round_trip() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("t.npz");
    let t = linear_table(2);
    t.save(&path).unwrap();
    let back = AirwakeTable::load(&path).unwrap();
    assert_eq!(back, t);
    // no temporary file left beside it
    let names: Vec<_> = std::fs::read_dir(dir.path()).unwrap().collect();
    assert_eq!(names.len(), 1);
}

fn arrays() -> BTreeMap<String, NpyArray> {
    linear_table(0).to_arrays()
}

fn load_err(a: &BTreeMap<String, NpyArray>) -> String {
    AirwakeTable::from_arrays("bad.npz", a)
        .unwrap_err()
        .to_string()
}

#[test]
fn loader_rejects_mismatched_dims() {
    let mut a = arrays();
    a.insert("dims".into(), NpyArray::vec_i64(&[5, 4, 4]));
    let e = load_err(&a);
    assert!(
        e.contains("mean_uvw") && e.contains("does not match the header"),
        "{e}"
    );
    // data shorter than its declared shape
    let mut a = arrays();
    a.insert(
        "rms_uvw".into(),
        NpyArray::f32_nd(vec![3, 4, 5, 3], vec![0.0; 10]),
    );
    assert!(load_err(&a).contains("rms_uvw"));
}

#[test]
fn loader_rejects_nan_with_its_location() {
    let mut a = arrays();
    let mut v = linear_table(0).mean_uvw;
    // node (i, j, k) = (1, 2, 0), component 2
    v[3 * (1 + 5 * 2) + 2] = f32::NAN;
    a.insert("mean_uvw".into(), NpyArray::f32_nd(vec![3, 4, 5, 3], v));
    let e = load_err(&a);
    assert!(e.contains("NaN") && e.contains("(1, 2, 0)"), "{e}");
}

#[test]
fn loader_rejects_wrong_version_and_bad_spacing() {
    let mut a = arrays();
    a.insert("format_version".into(), NpyArray::scalar_i64(7));
    let e = load_err(&a);
    assert!(e.contains("version 7") && e.contains("version 1"), "{e}");
    for s in [0.0, -1.0] {
        let mut a = arrays();
        a.insert("spacing_m".into(), NpyArray::vec_f64(&[1.0, s, 2.0]));
        let e = load_err(&a);
        assert!(e.contains("spacing") && e.contains("along y"), "{e}");
    }
    let mut a = arrays();
    a.remove("ref_wind_speed_mps");
    assert!(load_err(&a).contains("ref_wind_speed_mps"));
    let mut a = arrays();
    a.insert(
        "kind".into(),
        NpyArray {
            shape: vec![],
            data: NpyData::Str(vec!["other".into()]),
        },
    );
    assert!(load_err(&a).contains("kind"));
}

#[test]
fn loader_reports_missing_file_and_non_zip() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("none.npz");
    assert!(
        AirwakeTable::load(&p)
            .unwrap_err()
            .to_string()
            .contains("none.npz")
    );
    std::fs::write(&p, b"not a zip").unwrap();
    assert!(
        AirwakeTable::load(&p)
            .unwrap_err()
            .to_string()
            .contains("not a valid")
    );
}

fn analytic_table() -> AirwakeTable {
    AnalyticWake::new(40.0, 40.0, 30.0, 5.0).to_table(4.0, 40.0, 60.0, 4)
}

#[test]
fn attached_far_field_is_the_scaled_scene_wind() {
    // 10 kt from north onto a heading-0 building: air moves south at 5.144 m/s
    let b = building("vp", 40.0, 40.0, 30.0, 0.0);
    let w = AttachedAirwake::new(analytic_table(), &b, &wind(10.0, 0.0)).unwrap();
    let u = crate::units::kt_to_mps(10.0);
    // upstream (north of the building), above the roof: free stream
    let p = [b.east_m + 0.0, b.north_m + 55.0, 12.0 + 50.0];
    let v = w.mean_wind_enu_mps(p).unwrap();
    assert!((v[0]).abs() < 1e-6 && (v[1] + u).abs() < 1e-5, "{v:?}");
    assert!((w.speed_scale() - u / 5.0).abs() < 1e-12);
    // inside the building: still air; below the base: outside the table
    assert_eq!(
        w.mean_wind_enu_mps([b.east_m, b.north_m, 12.0 + 10.0])
            .unwrap(),
        [0.0; 3]
    );
    assert!(w.wind_enu_mps([b.east_m, b.north_m, 11.0], 0.0).is_none());
    assert!(
        w.wind_enu_mps([b.east_m + 500.0, b.north_m, 30.0], 0.0)
            .is_none()
    );
}

#[test]
fn attached_turns_with_heading_and_square_symmetry() {
    let u = crate::units::kt_to_mps(10.0);
    // building turned to 90°, wind from 90°: same relative direction, air moves west
    let b = building("vp", 40.0, 40.0, 30.0, 90.0);
    let w = AttachedAirwake::new(analytic_table(), &b, &wind(10.0, 90.0)).unwrap();
    let up = [b.east_m + 55.0, b.north_m, 62.0]; // upwind = east
    let v = w.mean_wind_enu_mps(up).unwrap();
    assert!((v[0] + u).abs() < 1e-5 && v[1].abs() < 1e-5, "{v:?}");
    // the wake (reduced speed) lies downwind (west), not east
    let behind = w
        .mean_wind_enu_mps([b.east_m - 30.0, b.north_m, 12.0 + 15.0])
        .unwrap();
    let front = w
        .mean_wind_enu_mps([b.east_m + 30.0, b.north_m, 12.0 + 15.0])
        .unwrap();
    assert!(behind[0] > front[0] + 0.5 * u, "{behind:?} {front:?}");

    // square building, heading 0, wind from east: table turned by the 90° symmetry
    let b = building("vp", 40.0, 40.0, 30.0, 0.0);
    let w = AttachedAirwake::new(analytic_table(), &b, &wind(10.0, 90.0)).unwrap();
    let v = w
        .mean_wind_enu_mps([b.east_m + 55.0, b.north_m, 62.0])
        .unwrap();
    assert!((v[0] + u).abs() < 1e-5 && v[1].abs() < 1e-5, "{v:?}");
    assert_eq!(w.residual_direction_deg(), 0.0);

    // within tolerance: 6° off, the far field follows the scene direction exactly
    let w = AttachedAirwake::new(analytic_table(), &b, &wind(10.0, 6.0)).unwrap();
    let v = w
        .mean_wind_enu_mps([b.east_m, b.north_m + 55.0, 62.0])
        .unwrap();
    let to = (6.0f64 + 180.0).to_radians();
    assert!((v[0] - u * to.sin()).abs() < 1e-5 && (v[1] - u * to.cos()).abs() < 1e-5);
}

#[test]
fn attached_refuses_direction_and_building_mismatch() {
    // a rectangle has only the 180° symmetry: 90° off is refused
    let t = AnalyticWake::new(20.0, 40.0, 30.0, 5.0).to_table(4.0, 40.0, 60.0, 0);
    let b = building("long", 20.0, 40.0, 30.0, 0.0);
    let e = AttachedAirwake::new(t.clone(), &b, &wind(10.0, 90.0))
        .unwrap_err()
        .to_string();
    assert!(e.contains("tolerance") && e.contains("long"), "{e}");
    // 180° is fine for a rectangle
    assert!(AttachedAirwake::new(t.clone(), &b, &wind(10.0, 180.0)).is_ok());
    // building of another height
    let b2 = building("tall", 20.0, 40.0, 45.0, 0.0);
    let e = AttachedAirwake::new(t, &b2, &wind(10.0, 0.0))
        .unwrap_err()
        .to_string();
    assert!(e.contains("height_m") && e.contains("45"), "{e}");
}

#[test]
fn calm_wind_gives_still_air_and_unscaled_option() {
    let b = building("vp", 40.0, 40.0, 30.0, 0.0);
    let w = AttachedAirwake::new(analytic_table(), &b, &wind(0.0, 0.0)).unwrap();
    let v = w
        .wind_enu_mps([b.east_m, b.north_m + 55.0, 62.0], 3.0)
        .unwrap();
    assert_eq!(v, [0.0, 0.0, 0.0]);
    let mut b2 = b.clone();
    b2.airwake.as_mut().unwrap().scale_with_wind = false;
    let w = AttachedAirwake::new(analytic_table(), &b2, &wind(0.0, 45.0)).unwrap();
    let v = w
        .mean_wind_enu_mps([b.east_m, b.north_m + 55.0, 62.0])
        .unwrap();
    assert!((v[1] + 5.0).abs() < 1e-6);
}

#[test]
fn time_scales_inversely_with_wind_speed() {
    let t = analytic_table();
    let period = t.period_s().unwrap();
    let b = building("vp", 40.0, 40.0, 30.0, 0.0);
    // scene wind twice the table's: features pass twice as fast
    let w = AttachedAirwake::new(t, &b, &wind(2.0 * crate::units::mps_to_kt(5.0), 0.0)).unwrap();
    let p = [b.east_m + 5.0, b.north_m - 40.0, 12.0 + 20.0];
    let a = w.wind_enu_mps(p, 0.3).unwrap();
    let c = w.wind_enu_mps(p, 0.3 + period / 2.0).unwrap();
    let d = w.wind_enu_mps(p, 0.3 + period / 4.0).unwrap();
    for k in 0..3 {
        assert!((a[k] - c[k]).abs() < 1e-5);
    }
    assert!((a[0] - d[0]).abs() > 1e-3, "the wake must fluctuate");
}

#[test]
fn slices_cover_the_table_and_colour_by_speed() {
    let b = building("vp", 40.0, 40.0, 30.0, 30.0);
    let w = AttachedAirwake::new(analytic_table(), &b, &wind(10.0, 30.0)).unwrap();
    let m = w.slice_mesh(SlicePlane::Horizontal { height_m: 15.0 }, 0.0, None);
    let t = w.table();
    assert_eq!(m.positions_enu_m.len(), t.dims[0] * t.dims[1]);
    assert_eq!(m.colors_rgba.len(), m.positions_enu_m.len());
    assert_eq!(m.triangles.len(), 2 * (t.dims[0] - 1) * (t.dims[1] - 1));
    // all vertices at the slice altitude
    assert!(m.positions_enu_m.iter().all(|p| (p[2] - 27.0).abs() < 1e-4));
    let img = w.slice_image_rgba(SlicePlane::ConstX { x_m: 0.0 }, 0.0, Some(10.0));
    assert_eq!(img.rgba.len(), 4 * (img.width * img.height) as usize);
    assert_eq!(heat_rgba(0.0)[2], (0.75f32 * 255.0) as u8);
    assert_eq!(heat_rgba(1.0)[0], (0.85f32 * 255.0) as u8);
}

#[test]
fn shipped_vertiport_table_loads_and_matches_its_scene_wind() {
    // the baked reference table attached to its own scene: far upstream (north) above the
    // roof the air moves south at the scene's 10 kt
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let loaded = crate::scenario::load_scene(&dir.join("scenes/vertiport_building.toml")).unwrap();
    let b = &loaded.scene.buildings[0];
    let table = AirwakeTable::load(&loaded.resolve(&b.airwake.as_ref().unwrap().table)).unwrap();
    assert!(table.frames.is_some());
    let w = AttachedAirwake::new(table, b, &loaded.scene.wind).unwrap();
    let u = crate::units::kt_to_mps(10.0);
    let v = w.mean_wind_enu_mps([0.0, 75.0, 40.0]).unwrap();
    assert!((v[1] + u).abs() < 0.1 * u && v[0].abs() < 0.05 * u, "{v:?}");
    assert!(w.wind_enu_mps([0.0, 0.0, 45.0], 3.3).is_some());
    assert!(w.wind_enu_mps([0.0, 200.0, 45.0], 3.3).is_none());
}

/// A table of one constant velocity over a box (building 2 × 2 × 1 m, reference wind 2 m/s).
fn constant_table(lo: [f64; 3], spacing: f64, dims: [usize; 3], v: [f32; 3]) -> AirwakeTable {
    let mut t = linear_table(0);
    t.origin_m = lo;
    t.spacing_m = [spacing; 3];
    t.dims = dims;
    let n: usize = dims.iter().product();
    t.mean_uvw = (0..n).flat_map(|_| v).collect();
    t.rms_uvw = vec![0.1; 3 * n];
    t
}

fn nested_pair() -> AttachedAirwake {
    // base: 1 m spacing over [−10, 10]² × [0, 10], u = 1; fine: 0.25 m over [−2, 2]² × [2, 6],
    // u = 3; blend band = the base spacing, 1 m
    let base = constant_table([-10.0, -10.0, 0.0], 1.0, [21, 21, 11], [1.0, 0.0, 0.0]);
    let fine = constant_table([-2.0, -2.0, 2.0], 0.25, [17, 17, 17], [3.0, 0.0, 0.0]);
    let b = building("b", 2.0, 2.0, 1.0, 0.0);
    AttachedAirwake::with_options(base.into(), &b, &wind(0.0, 0.0), false, 10.0)
        .unwrap()
        .with_nested(vec![("fine.npz".into(), fine)], "base.npz")
        .unwrap()
}

#[test]
fn nested_table_wins_inside_and_blends_continuously_into_the_base() {
    let w = nested_pair();
    let at = |x: f64, z: f64| {
        w.wind_enu_mps(w.enu_from_building([x, 0.0, z]), 0.0)
            .unwrap()[0]
    };
    // deep inside the fine table (≥ 1 m from every face): the fine value
    assert!((at(0.0, 4.0) - 3.0).abs() < 1e-6);
    assert!((at(0.99, 4.0) - 3.0).abs() < 1e-6);
    // outside it: the base value
    assert!((at(2.5, 4.0) - 1.0).abs() < 1e-6);
    assert!((at(0.0, 7.0) - 1.0).abs() < 1e-6);
    // on its face: the base value (weight 0), so no jump when crossing the face
    assert!((at(2.0, 4.0) - 1.0).abs() < 1e-6);
    // half-way through the band (0.5 m inside): smoothstep(0.5) = 0.5 → the mean of the two
    assert!((at(1.5, 4.0) - 2.0).abs() < 1e-6);
    // monotonic and continuous across the band: steps of 1 cm change u by < 0.05 m/s
    let mut last = at(2.2, 4.0);
    for i in 0..=120 {
        let x = 2.2 - 0.01 * i as f64;
        let u = at(x, 4.0);
        assert!(
            u >= last - 1e-9 && (u - last).abs() < 0.05,
            "x = {x}: {last} → {u}"
        );
        last = u;
    }
    // the mean and RMS follow the same rule; contains() covers both tables
    let m = w
        .mean_wind_enu_mps(w.enu_from_building([0.0, 0.0, 4.0]))
        .unwrap();
    assert!((m[0] - 3.0).abs() < 1e-6);
    assert!(w.contains(w.enu_from_building([0.0, 0.0, 4.0])));
    assert!(!w.contains(w.enu_from_building([0.0, 0.0, 11.0])));
    assert_eq!(w.nested_tables().count(), 1);
}

#[test]
fn nested_tables_must_match_the_base_table() {
    let base = constant_table([-10.0, -10.0, 0.0], 1.0, [21, 21, 11], [1.0, 0.0, 0.0]);
    let b = building("b", 2.0, 2.0, 1.0, 0.0);
    let attach = |fine: AirwakeTable| {
        AttachedAirwake::with_options(base.clone().into(), &b, &wind(0.0, 0.0), false, 10.0)
            .unwrap()
            .with_nested(vec![("fine.npz".into(), fine)], "base.npz")
            .unwrap_err()
            .to_string()
    };
    let fine = || constant_table([-2.0, -2.0, 2.0], 0.25, [17, 17, 17], [3.0, 0.0, 0.0]);
    let mut t = fine();
    t.building.height_m = 1.5;
    let e = attach(t);
    assert!(
        e.contains("fine.npz") && e.contains("base.npz") && e.contains("building"),
        "{e}"
    );
    let mut t = fine();
    t.ref_wind.speed_mps = 3.0;
    assert!(attach(t).contains("reference wind"));
    let mut t = fine();
    t.ref_wind.from_rel_deg = 90.0;
    assert!(attach(t).contains("reference wind"));
    let mut t = fine();
    t.spacing_m = [1.0; 3];
    assert!(attach(t).contains("not finer"));
}

#[test]
fn float16_storage_round_trips_within_its_stated_bound() {
    let mut t = linear_table(3);
    // speeds up to ±40 m/s and tiny ones
    for (i, v) in t.mean_uvw.iter_mut().enumerate() {
        *v = ((i as f32) * 0.731).sin() * 40.0 + if i % 7 == 0 { 1e-6 } else { 0.0 };
    }
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("t16.npz");
    t.save_as(&p, Storage::F16).unwrap();
    let p32 = dir.path().join("t32.npz");
    t.save(&p32).unwrap();
    let back = AirwakeTable::load(&p).unwrap();
    let mut worst = 0f64;
    for (a, b) in t.mean_uvw.iter().zip(&back.mean_uvw) {
        let err = (*a as f64 - *b as f64).abs();
        assert!(err <= f16_error_bound_mps(*a as f64) * 1.0001, "{a} → {b}");
        worst = worst.max(err);
    }
    // the bound is tight (a 40 m/s component loses up to 2⁻¹¹·32 … 2⁻¹¹·40 m/s) and nonzero
    assert!(worst > 1e-3 && worst <= 40.0 * 2f64.powi(-11));
    let f0 = t.frames.as_ref().unwrap();
    let f1 = back.frames.as_ref().unwrap();
    assert_eq!(f0.count, f1.count);
    assert_eq!(f0.uvw, f1.uvw); // small integers are exact in binary16
    // half the bytes of the float32 file for the velocity fields (compressed, so roughly)
    let (s16, s32) = (
        std::fs::metadata(&p).unwrap().len(),
        std::fs::metadata(&p32).unwrap().len(),
    );
    assert!(s16 < s32, "{s16} vs {s32}");
    // a component float16 cannot hold is refused, naming the file
    t.mean_uvw[0] = 7.0e4;
    let e = t.save_as(&p, Storage::F16).unwrap_err().to_string();
    assert!(e.contains("t16.npz") && e.contains("float16"), "{e}");
}
