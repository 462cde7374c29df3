//! Local grid, clearance, impact and display tests against analytic surfaces (planes, a cone)
//! whose answers are worked out here independently of the code.

use super::*;
use crate::frames::LocalFrame;

fn frame() -> LocalFrame {
    LocalFrame::new(34.2, -118.4)
}

/// Grid over east [e0, e0 + (nx−1)s] × north [n0, …] from a function.
fn grid(
    e0: f64,
    n0: f64,
    s: f64,
    nx: usize,
    ny: usize,
    f: impl Fn(f64, f64) -> f64,
) -> LocalTerrain {
    let mut hs = Vec::with_capacity(nx * ny);
    for r in 0..ny {
        for c in 0..nx {
            hs.push(f(e0 + c as f64 * s, n0 + r as f64 * s) as f32);
        }
    }
    LocalTerrain::from_grid(frame(), (e0, n0), s, nx, ny, hs).unwrap()
}

fn lcg(seed: &mut u64) -> f64 {
    *seed = seed
        .wrapping_mul(6364136223846793005)
        .wrapping_add(1442695040888963407);
    (*seed >> 11) as f64 / (1u64 << 53) as f64
}

#[test]
fn bilinear_is_exact_for_bilinear_functions() {
    // a + b·e + c·n + d·e·n is reproduced exactly by bilinear interpolation.
    let f = |e: f64, n: f64| 100.0 + 0.1 * e - 0.05 * n + 1e-5 * e * n;
    let t = grid(-500.0, -300.0, 25.0, 41, 33, f);
    let mut seed = 7;
    for _ in 0..1000 {
        let e = -500.0 + 1000.0 * lcg(&mut seed);
        let n = -300.0 + 800.0 * lcg(&mut seed);
        let got = t.height_msl_m(e, n).unwrap();
        assert!(
            (got - f(e, n)).abs() < 1e-3,
            "({e},{n}) {got} vs {}",
            f(e, n)
        );
    }
    assert!(t.height_msl_m(-500.1, 0.0).is_none());
    assert!(t.height_msl_m(0.0, 500.1).is_none());
    assert!(t.height_msl_m(500.0, 500.0).is_some()); // last node
    assert!(t.height_msl_m(f64::NAN, 0.0).is_none());
}

#[test]
fn clearance_over_a_plane() {
    // h = 100 + 0.02·e over [0, 1000]², 10 m spacing.
    let t = grid(0.0, 0.0, 10.0, 101, 101, |e, _| 100.0 + 0.02 * e);
    // Level at 200 m from e = 100 to 900: AGL = 100 − 0.02·e, least at the end (82 m).
    let r = t.clearance_along(&[[100.0, 500.0, 200.0], [900.0, 500.0, 200.0]]);
    assert!((r.min_agl_m.unwrap() - 82.0).abs() < 1e-3, "{r:?}");
    assert_eq!(r.min_agl_index, Some(1));
    assert!((r.min_agl_point_enu_m.unwrap()[0] - 900.0).abs() < 1e-6);
    assert!((r.total_length_m - 800.0).abs() < 1e-9);
    assert!((r.checked_fraction - 1.0).abs() < 1e-12);
    assert!(r.first_impact.is_none());
    // Descending from 200 m to 50 m over e = 100 → 900: 200 − 150t = 102 + 16t at t = 98/166.
    let a = [100.0, 500.0, 200.0];
    let b = [900.0, 500.0, 50.0];
    let r = t.clearance_along(&[a, b]);
    let imp = r.first_impact.expect("impact");
    let t_star = 98.0 / 166.0;
    assert!((imp.fraction - t_star).abs() < 1e-6, "{imp:?}");
    assert!((imp.point_enu_m[0] - (100.0 + 800.0 * t_star)).abs() < 1e-3);
    assert!((imp.point_enu_m[2] - (200.0 - 150.0 * t_star)).abs() < 1e-3);
    let len = (800.0f64.powi(2) + 150.0f64.powi(2)).sqrt();
    assert!((imp.distance_along_path_m - t_star * len).abs() < 1e-3);
    assert!(!imp.started_below);
    let k = 1.0 / (1.0 + 0.02f64 * 0.02).sqrt();
    assert!((imp.normal_enu[0] + 0.02 * k).abs() < 1e-4 && (imp.normal_enu[2] - k).abs() < 1e-4);
    assert!(r.min_agl_m.unwrap() < 0.0);
    // Half of a level path off the grid: half checked.
    let r = t.clearance_along(&[[-1000.0, 500.0, 500.0], [1000.0, 500.0, 500.0]]);
    assert!((r.checked_fraction - 0.5).abs() < 1e-9, "{r:?}");
    assert!((r.checked_length_m - 1000.0).abs() < 1e-6);
    assert!((r.min_agl_m.unwrap() - 380.0).abs() < 1e-3);
    // A path entirely off the grid checks nothing.
    let r = t.clearance_along(&[[2000.0, 0.0, 0.0], [3000.0, 0.0, 0.0]]);
    assert_eq!(
        (r.checked_fraction, r.min_agl_m, r.first_impact),
        (0.0, None, None)
    );
    // Degenerate paths.
    let r = t.clearance_along(&[]);
    assert_eq!(
        (r.checked_fraction, r.total_length_m, r.min_agl_m),
        (0.0, 0.0, None)
    );
    let r = t.clearance_along(&[[500.0, 500.0, 150.0]]);
    assert!((r.min_agl_m.unwrap() - 40.0).abs() < 1e-3 && r.checked_fraction == 1.0);
}

#[test]
fn no_data_is_never_ground() {
    // Plane at 100 m with a no-data band e ∈ [400, 600] (nodes); cells touching it are removed,
    // so data stops at e = 390 and resumes at e = 610.
    let t = grid(0.0, 0.0, 10.0, 101, 101, |e, _| {
        if (400.0..=600.0).contains(&e) {
            f64::NAN
        } else {
            100.0
        }
    });
    assert_eq!(t.nodata_nodes(), 21 * 101);
    assert!(t.height_msl_m(500.0, 500.0).is_none());
    let r = t.clearance_along(&[[100.0, 500.0, 200.0], [900.0, 500.0, 200.0]]);
    assert!((r.checked_length_m - (800.0 - 220.0)).abs() < 1e-6, "{r:?}");
    assert!((r.checked_fraction - 580.0 / 800.0).abs() < 1e-9);
    // Dive to 50 m inside the band (below the 100 m plane level, but there is no data there):
    // no impact in the band; the path is below the surface where data resumes at e = 610.
    let path = [
        [100.0, 500.0, 200.0],
        [450.0, 500.0, 150.0],
        [500.0, 500.0, 50.0],
        [900.0, 500.0, 50.0],
    ];
    let r = t.clearance_along(&path);
    let imp = r.first_impact.expect("impact");
    assert!(imp.started_below, "{imp:?}");
    assert_eq!(imp.segment_index, 2);
    assert!((imp.point_enu_m[0] - 610.0).abs() < 1e-6, "{imp:?}");
    assert!((imp.point_enu_m[2] - 50.0).abs() < 1e-9);
    // Minimum AGL is over the data only: −50 m from e = 610 on.
    assert!((r.min_agl_m.unwrap() + 50.0).abs() < 1e-3);
    // The height field has those cells removed: a vertical ray into the band finds nothing.
    assert!(t.surface_height_msl_m(500.0, 500.0).is_none());
    assert!((t.surface_height_msl_m(200.0, 500.0).unwrap() - 100.0).abs() < 1e-4);
}

#[test]
fn entering_the_grid_below_the_surface_and_ground_tolerance() {
    let t = grid(0.0, 0.0, 10.0, 101, 101, |_, _| 500.0);
    // From outside at 100 m into terrain 500 m high: impact at the grid edge (e = 0).
    let r = t.clearance_along(&[[-500.0, 500.0, 100.0], [500.0, 500.0, 100.0]]);
    let imp = r.first_impact.unwrap();
    assert!(
        imp.started_below && (imp.fraction - 0.5).abs() < 1e-9,
        "{imp:?}"
    );
    assert!((imp.distance_along_path_m - 500.0).abs() < 1e-6);
    // A path that starts 0.3 m below the surface: an impact at its start unless tolerated.
    let path = [[100.0, 100.0, 499.7], [900.0, 100.0, 600.0]];
    let r = t.clearance_along(&path);
    let imp = r.first_impact.unwrap();
    assert_eq!(
        (imp.segment_index, imp.fraction, imp.started_below),
        (0, 0.0, true)
    );
    let r = t.clearance_along_with_tolerance(&path, 0.5);
    assert!(r.first_impact.is_none(), "{r:?}");
    assert!((r.min_agl_m.unwrap() + 0.3).abs() < 1e-3);
}

#[test]
fn clearance_and_impact_on_a_cone() {
    // Cone h = 1000 − 0.6·r about the origin, grid [−1500, 1500]² at 10 m (apex on a node).
    let cone = |e: f64, n: f64| 1000.0 - 0.6 * (e * e + n * n).sqrt();
    let t = grid(-1500.0, -1500.0, 10.0, 301, 301, cone);
    // Level at 1100 m over the apex: least AGL 100 m, at the apex.
    let r = t.clearance_along(&[[-1000.0, 0.0, 1100.0], [1000.0, 0.0, 1100.0]]);
    assert!((r.min_agl_m.unwrap() - 100.0).abs() < 1e-3, "{r:?}");
    let p = r.min_agl_point_enu_m.unwrap();
    assert!(p[0].abs() < 1e-6 && p[1].abs() < 1e-6);
    // 200 m to the side: least AGL 1100 − (1000 − 120) = 220 m (grid line n = 200: exact).
    let r = t.clearance_along(&[[-1000.0, 200.0, 1100.0], [1000.0, 200.0, 1100.0]]);
    assert!((r.min_agl_m.unwrap() - 220.0).abs() < 1e-3);
    // Off the grid lines (n = 205): within the bilinear approximation of the cone.
    let r = t.clearance_along(&[[-1000.0, 205.0, 1100.0], [1000.0, 205.0, 1100.0]]);
    assert!((r.min_agl_m.unwrap() - 223.0).abs() < 0.1, "{r:?}");
    // Descent towards the flank: solve 900 − 400t = cone(−1500 + 1500t, 300) by bisection.
    let (a, b) = ([-1500.0, 300.0, 900.0], [0.0, 300.0, 500.0]);
    let g = |t: f64| (900.0 - 400.0 * t) - cone(-1500.0 + 1500.0 * t, 300.0);
    let (mut lo, mut hi) = (0.0, 1.0);
    assert!(g(lo) > 0.0 && g(hi) < 0.0);
    for _ in 0..100 {
        let m = 0.5 * (lo + hi);
        if g(m) > 0.0 { lo = m } else { hi = m }
    }
    let r = t.clearance_along(&[a, b]);
    let imp = r.first_impact.unwrap();
    let e_star = -1500.0 + 1500.0 * lo;
    assert!(
        (imp.point_enu_m[0] - e_star).abs() < 0.5,
        "{} vs {e_star}",
        imp.point_enu_m[0]
    );
    assert!((imp.point_enu_m[2] - (900.0 - 400.0 * lo)).abs() < 0.2);
    // The flank's normal points up and towards −e (away from the apex) and +n.
    let nrm = imp.normal_enu;
    assert!(nrm[2] > 0.8 && nrm[0] < 0.0 && nrm[1] > 0.0, "{nrm:?}");
}

#[test]
fn height_field_pose_places_nodes_in_enu() {
    let f = |e: f64, n: f64| 300.0 + 0.1 * e + 0.2 * n;
    let t = grid(1000.0, -2000.0, 30.0, 21, 11, f);
    let field = t.height_field();
    let pose = t.height_field_pose();
    // Field cell (0, 0) holds the north-west node (col 0, top row).
    let (tri, _) = field.triangles_at(0, 0);
    let tri = tri.unwrap();
    let corners = [tri.a, tri.b, tri.c];
    let nw = corners
        .iter()
        .map(|&v| pose * v)
        .min_by(|p, q| (p.x - p.y).total_cmp(&(q.x - q.y)))
        .unwrap();
    let (e, n) = (1000.0, -2000.0 + 10.0 * 30.0);
    assert!(
        (nw.x as f64 - e).abs() < 1e-2 && (nw.y as f64 - n).abs() < 1e-2,
        "{nw:?}"
    );
    assert!((nw.z as f64 - f(e, n)).abs() < 1e-2);
    // The triangulated surface equals the plane (a plane is triangulated exactly).
    let s = t.surface_height_msl_m(1234.5, -1800.25).unwrap();
    assert!((s - f(1234.5, -1800.25)).abs() < 1e-3);
}

#[test]
fn local_terrain_from_a_mosaic_and_budget() {
    // A geographic source linear in lat/lon around the frame origin.
    let (w, h) = (61usize, 61usize);
    let (lon0, lat0, step) = (-118.43, 34.23, 0.001);
    let fh = |lat: f64, lon: f64| 500.0 + 20_000.0 * (lon - lon0) - 10_000.0 * (lat - lat0);
    let mut hs = Vec::new();
    for r in 0..h {
        for c in 0..w {
            hs.push(fh(lat0 - r as f64 * step, lon0 + c as f64 * step) as f32);
        }
    }
    let raster = Raster::new(w, h, Crs::Wgs84Geographic, (lon0, lat0), (step, step), hs).unwrap();
    let info = SourceInfo {
        path: "synthetic".into(),
        format: SourceFormat::GeoTiff,
        encoding: "f32".into(),
        raster_type: RasterType::PixelIsPoint,
        georeferenced_from: "code".into(),
        void_cells: 0,
        filled_cells: 0,
        implausible_cells: 0,
    };
    let terrain = Terrain::from_sources(vec![Source::new(raster, info)]);
    let fr = frame();
    let t = LocalTerrain::build(&terrain, &fr, (-2000.0, 2000.0), (-2000.0, 2000.0), 50.0).unwrap();
    assert_eq!(t.size(), (81, 81));
    assert_eq!(t.nodata_nodes(), 0);
    let mut seed = 3;
    for _ in 0..200 {
        let (e, n) = (
            -2000.0 + 4000.0 * lcg(&mut seed),
            -2000.0 + 4000.0 * lcg(&mut seed),
        );
        let (lat, lon) = fr.latlon_from_en(e, n);
        let got = t.height_msl_m(e, n).unwrap();
        // The lat/lon → east/north map is affine to ~1e-6 over 2 km, so the local bilinear of a
        // lat/lon-linear field is within centimetres.
        assert!(
            (got - fh(lat, lon)).abs() < 0.05,
            "{got} vs {}",
            fh(lat, lon)
        );
    }
    // Outside the source: no data in the grid.
    let far =
        LocalTerrain::build(&terrain, &fr, (50_000.0, 51_000.0), (0.0, 1000.0), 100.0).unwrap();
    assert_eq!(far.nodata_nodes(), 11 * 11);
    let r = far.clearance_along(&[[50_100.0, 100.0, 1000.0], [50_900.0, 900.0, 1000.0]]);
    assert_eq!((r.checked_fraction, r.min_agl_m), (0.0, None));
    // Bounded memory and bad requests.
    for (er, nr, s, max) in [
        ((0.0, 100_000.0), (0.0, 100_000.0), 1.0, 1_000_000),
        ((0.0, 1000.0), (0.0, 1000.0), 0.0, 1_000_000),
        ((0.0, 1000.0), (0.0, 1000.0), f64::NAN, 1_000_000),
        ((1000.0, 0.0), (0.0, 1000.0), 10.0, 1_000_000),
        ((0.0, 1000.0), (0.0, 1000.0), 10.0, 100),
    ] {
        let e = LocalTerrain::build_with_max_cells(&terrain, &fr, er, nr, s, max).unwrap_err();
        assert!(matches!(e, TerrainError::Grid { .. }), "{e}");
    }
}

#[test]
fn display_mesh_respects_budget_and_no_data() {
    let t = grid(0.0, 0.0, 10.0, 101, 101, |e, n| {
        if (300.0..=400.0).contains(&e) && (300.0..=400.0).contains(&n) {
            f64::NAN
        } else {
            50.0 + e
        }
    });
    let full = t.display_mesh(usize::MAX);
    // 100×100 cells minus the 12×12 touching the 11×11 hole; all nodes with data are used.
    assert_eq!(full.triangles.len(), 2 * (100 * 100 - 12 * 12));
    assert_eq!(full.positions_enu_m.len(), 101 * 101 - 11 * 11);
    assert_eq!(full.colors_rgba.len(), full.positions_enu_m.len());
    for budget in [4usize, 100, 1000, 5000] {
        let m = t.display_mesh(budget);
        assert!(
            m.positions_enu_m.len() <= budget,
            "{budget}: {}",
            m.positions_enu_m.len()
        );
        assert_eq!(m.triangles.is_empty(), budget == 4, "{budget}"); // one cell, over the hole
        for tri in &m.triangles {
            let p: Vec<[f32; 3]> = tri.iter().map(|&i| m.positions_enu_m[i as usize]).collect();
            assert!(p.iter().flatten().all(|v| v.is_finite()));
            // No hole node inside the triangle's (decimated) cell.
            let lo = |k: usize| p.iter().map(|q| q[k]).fold(f32::INFINITY, f32::min);
            let hi = |k: usize| p.iter().map(|q| q[k]).fold(f32::NEG_INFINITY, f32::max);
            let overlaps = |k: usize| lo(k) <= 400.0 && hi(k) >= 300.0;
            assert!(
                !(overlaps(0) && overlaps(1)),
                "triangle over the hole: {p:?}"
            );
            // Counter-clockwise seen from above.
            let cross = (p[1][0] - p[0][0]) * (p[2][1] - p[0][1])
                - (p[1][1] - p[0][1]) * (p[2][0] - p[0][0]);
            assert!(cross > 0.0);
        }
    }
    assert!(t.display_mesh(3).triangles.is_empty());
    // Hypsometric ramp: sea blue, lowland green, high white.
    let sea = hypsometric_rgb(-5.0);
    let low = hypsometric_rgb(100.0);
    let high = hypsometric_rgb(5000.0);
    assert!(sea[2] > sea[1] && low[1] > low[0] && low[1] > low[2] && high == [250, 250, 250]);
}

#[test]
fn hillshade_by_horn_on_planes() {
    // Sun at azimuth 315°, altitude 45°: flat ground is lit by sin 45°; a 45° slope facing the
    // sun (aspect 315°, normal towards the sun) is fully lit; facing away (aspect 135°) is dark.
    let flat = hillshade_value(0.0, 0.0, 315.0, 45.0);
    assert!((flat - 45f64.to_radians().sin()).abs() < 1e-12);
    let g = 1.0 / 2f64.sqrt();
    // Facing NW: downhill towards −e, +n, so height rises towards +e, −n.
    assert!((hillshade_value(g, -g, 315.0, 45.0) - 1.0).abs() < 1e-12);
    assert!(hillshade_value(-g, g, 315.0, 45.0).abs() < 1e-12);
    let opts = HillshadeOptions {
        tint: false,
        ..HillshadeOptions::default()
    };
    for (f, want) in [
        (
            Box::new(|_: f64, _: f64| 100.0) as Box<dyn Fn(f64, f64) -> f64>,
            (255.0 * flat).round(),
        ),
        (Box::new(move |e: f64, n: f64| 1000.0 + g * (e - n)), 255.0),
        (Box::new(move |e: f64, n: f64| 1000.0 - g * (e - n)), 0.0),
    ] {
        let t = grid(0.0, 0.0, 10.0, 51, 51, f);
        let img = t.hillshade_rgba(20, 10, &opts);
        assert_eq!(img.len(), 20 * 10 * 4);
        for px in img.chunks(4) {
            assert!((px[0] as f64 - want).abs() <= 1.0, "{px:?} vs {want}");
            assert_eq!(px[3], 255);
        }
    }
    // No data is transparent.
    let t = grid(0.0, 0.0, 10.0, 11, 11, |e, _| {
        if e > 50.0 { f64::NAN } else { 10.0 }
    });
    let img = t.hillshade_rgba(10, 1, &HillshadeOptions::default());
    assert_eq!(&img[36..40], &[0, 0, 0, 0]);
    assert_eq!(img[3], 255);
}

#[test]
fn coverage_is_split_by_the_resolution_of_each_cell() {
    // 3×2 nodes 100 m apart; the two west columns from a 1″ source, the east column from a
    // 30″ one. A cell is as good as its coarsest node: cell 0 is 1″, cell 1 is 30″.
    let fine = Resolution {
        cell_m: 30.9,
        arcsec: Some(1.0),
    };
    let coarse = Resolution {
        cell_m: 926.6,
        arcsec: Some(30.0),
    };
    let hs = vec![0.0, 0.0, 100.0, 0.0, 0.0, 100.0];
    let g = LocalTerrain::from_grid(frame(), (0.0, 0.0), 100.0, 3, 2, hs)
        .unwrap()
        // Listed coarse first on purpose: kept finest first.
        .with_resolutions(vec![coarse, fine], vec![1, 1, 0, 1, 1, 0])
        .unwrap();
    assert_eq!(g.resolutions(), &[fine, coarse]);
    assert_eq!(g.node_resolution(2, 0), Some(coarse));
    assert_eq!(g.resolution_at(50.0, 50.0), Some(fine));
    assert_eq!(g.resolution_at(150.0, 50.0), Some(coarse));
    // Level at 500 m from east 0 to 200: half over each cell; the terrain rises to 100 m at
    // the east end, so the minimum (400 m) is over the 30″ cell.
    let r = g.clearance_along(&[[0.0, 50.0, 500.0], [200.0, 50.0, 500.0]]);
    assert_eq!(r.checked_fraction, 1.0);
    assert_eq!(r.checked_by_resolution.len(), 2);
    let (a, b) = (r.checked_by_resolution[0], r.checked_by_resolution[1]);
    assert_eq!((a.resolution, b.resolution), (Some(fine), Some(coarse)));
    assert!((a.fraction - 0.5).abs() < 1e-12 && (b.fraction - 0.5).abs() < 1e-12);
    assert!((a.length_m - 100.0).abs() < 1e-9 && (b.length_m - 100.0).abs() < 1e-9);
    assert!((r.min_agl_m.unwrap() - 400.0).abs() < 1e-9);
    assert_eq!(r.min_agl_resolution, Some(coarse));
    assert!((r.coarse_fraction() - 0.5).abs() < 1e-12);
    assert_eq!(r.unchecked_fraction(), 0.0);
    // Only over the west cell: all 1″, the minimum too.
    let r = g.clearance_along(&[[10.0, 50.0, 500.0], [90.0, 50.0, 500.0]]);
    assert_eq!(r.checked_by_resolution.len(), 1);
    assert_eq!(r.checked_by_resolution[0].resolution, Some(fine));
    assert_eq!(r.min_agl_resolution, Some(fine));
    // Half off the grid: 0.5 checked (all 30″), 0.5 unchecked.
    let r = g.clearance_along(&[[100.0, 50.0, 500.0], [300.0, 50.0, 500.0]]);
    assert!((r.checked_fraction - 0.5).abs() < 1e-12);
    assert!((r.unchecked_fraction() - 0.5).abs() < 1e-12);
    assert_eq!(r.checked_by_resolution.len(), 1);
    assert!((r.checked_by_resolution[0].fraction - 0.5).abs() < 1e-12);
    // A grid given without resolutions reports its coverage as of unknown resolution.
    let plain = grid(0.0, 0.0, 100.0, 3, 2, |_, _| 0.0);
    let r = plain.clearance_along(&[[0.0, 50.0, 500.0], [200.0, 50.0, 500.0]]);
    assert_eq!(r.checked_by_resolution.len(), 1);
    assert_eq!(r.checked_by_resolution[0].resolution, None);
    assert_eq!(r.checked_by_resolution[0].fraction, 1.0);
    assert_eq!(r.min_agl_resolution, None);
    // Bad resolution tables are refused.
    let g2 = grid(0.0, 0.0, 100.0, 3, 2, |_, _| 0.0);
    assert!(g2.clone().with_resolutions(vec![fine], vec![0; 5]).is_err());
    assert!(g2.with_resolutions(vec![fine], vec![1; 6]).is_err());
}

#[test]
fn a_route_over_a_fine_tile_and_a_coarse_grid_is_split_between_them() {
    // At the equator: a fine source (0.001°, 100 m) over lon −0.1..0 (footprint to +0.0005°,
    // i.e. 0.0005° × π/180 × 6,378,137 m = 55.7 m east of the origin) and a coarse source
    // (0.01°, 300 m) over lon/lat −1..1. A level route at 1000 m from east −4 km to +4 km on a
    // 50 m grid: nodes at 0 and 50 m read the fine tile, the node at 100 m the coarse one, so
    // cells up to 50 m are fine and the rest coarse: 4,050 m of 8,000 m fine.
    let src = |step: f64, (w, h): (usize, usize), (lon0, lat0): (f64, f64), z: f32| {
        let raster = Raster::new(
            w,
            h,
            Crs::Wgs84Geographic,
            (lon0, lat0),
            (step, step),
            vec![z; w * h],
        )
        .unwrap();
        let info = SourceInfo {
            path: "synthetic".into(),
            format: SourceFormat::GeoTiff,
            encoding: "f32".into(),
            raster_type: RasterType::PixelIsPoint,
            georeferenced_from: "code".into(),
            void_cells: 0,
            filled_cells: 0,
            implausible_cells: 0,
        };
        Source::new(raster, info)
    };
    let fine = src(0.001, (101, 101), (-0.1, 0.05), 100.0);
    let coarse = src(0.01, (201, 201), (-1.0, 1.0), 300.0);
    let fr = LocalFrame::new(0.0, 0.0);
    for sources in [
        vec![coarse.clone(), fine.clone()],
        vec![fine.clone(), coarse.clone()],
    ] {
        let terrain = Terrain::from_sources(sources);
        let g =
            LocalTerrain::build(&terrain, &fr, (-5000.0, 5000.0), (-1000.0, 1000.0), 50.0).unwrap();
        assert_eq!(g.resolutions().len(), 2);
        let r = g.clearance_along(&[[-4000.0, 0.0, 1000.0], [4000.0, 0.0, 1000.0]]);
        assert!((r.checked_fraction - 1.0).abs() < 1e-12);
        let (a, b) = (r.checked_by_resolution[0], r.checked_by_resolution[1]);
        assert!(!a.resolution.unwrap().is_coarse() && b.resolution.unwrap().is_coarse());
        assert!((a.fraction - 4050.0 / 8000.0).abs() < 1e-9, "{a:?}");
        assert!((b.fraction - 3950.0 / 8000.0).abs() < 1e-9, "{b:?}");
        // Over the coarse grid the route is 700 m up, over the fine tile 900 m.
        assert!((r.min_agl_m.unwrap() - 700.0).abs() < 1e-6);
        assert!(r.min_agl_resolution.unwrap().is_coarse());
    }
}
