//! The shipped scenes in the editor: every one opens without errors (fixed-wing routes, and the
//! lift+cruise, quadrotor and hybrid missions, which have no `[route]`), shows its mission on
//! the map, and the other vehicle classes run from the editor into the results panel. Also the
//! airwake slice heat map of a building with the shipped table.

mod common;

use common::*;
use egui_kittest::kittest::Queryable;
use std::path::{Path, PathBuf};
use voltwake_sim::runner::Outcome;
use voltwake_studio::StudioApp;
use voltwake_studio::state::Selection;

fn scenes_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../scenes")
        .canonicalize()
        .unwrap()
}

fn open(path: &Path, state_dir: &Path) -> egui_kittest::Harness<'static, StudioApp> {
    let mut o = options(state_dir);
    o.scene = Some(path.to_path_buf());
    harness(o)
}

fn wait_until(
    h: &mut egui_kittest::Harness<'_, StudioApp>,
    secs: f64,
    what: impl Fn(&StudioApp) -> bool,
) {
    let t0 = std::time::Instant::now();
    while t0.elapsed().as_secs_f64() < secs {
        h.step();
        if what(h.state()) {
            return;
        }
        std::thread::sleep(std::time::Duration::from_millis(10));
    }
    panic!("timed out after {secs} s");
}

#[test]
fn every_shipped_scene_opens_without_errors() {
    let dir = tempfile::tempdir().unwrap();
    let mut paths: Vec<PathBuf> = std::fs::read_dir(scenes_dir())
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .collect();
    paths.sort();
    assert!(paths.len() >= 10, "{paths:?}");
    for p in &paths {
        let mut h = open(p, dir.path());
        // No trim check (it runs the vehicle builder; the run test below does that).
        h.state_mut().check_trims = false;
        wait_until(&mut h, 60.0, |a| !a.terrain.is_loading());
        settle(&mut h);
        let a = h.state();
        let name = p.display();
        assert_eq!(a.error_modal, None, "{name}");
        assert_eq!(a.validation_problem(), None, "{name}");
        assert!(
            a.missing_files().is_empty(),
            "{name}: {:?}",
            a.missing_files()
        );
        assert_eq!(a.doc.path.as_deref(), Some(p.as_path()), "{name}");
        let s = &a.doc.scene;
        if s.route.is_none() && (s.evtol.is_some() || s.multirotor.is_some() || s.hybrid.is_some())
        {
            // The mission's points are on the map and the scene panel says what it is.
            let m = a.mission();
            assert!(!m.points.is_empty(), "{name}: {m:?}");
            assert!(h.query_by_label("Mission").is_some(), "{name}");
            assert!(h.query_by_label_contains(&m.title).is_some(), "{name}");
        }
        // The view fits the route (or mission): airports far from it may be off the map, but
        // some are drawn.
        if !s.airports.is_empty() && a.map.last_rect.is_positive() {
            assert!(
                s.airports.iter().any(|ap| h
                    .query_by_label(&format!("Map airport {}", ap.ident))
                    .is_some()),
                "{name}: no airport drawn"
            );
        }
        for b in &s.buildings {
            assert!(
                h.query_by_label(&format!("Map building {}", b.name))
                    .is_some(),
                "{name}: building {}",
                b.name
            );
        }
    }
}

/// One scene of each class that is not a fixed-wing route, run with the simulator's builder
/// and runner from the Run button to the results panel.
#[test]
fn other_vehicle_classes_run_from_the_editor() {
    let dir = tempfile::tempdir().unwrap();
    // Quadrotor, hybrid, and the lift+cruise rotor fault in the vertiport's wake (its baked
    // airwake table is sampled every tick).
    for (scene, metric) in [
        ("quadrotor_30nm_500m.toml", "energy"),
        ("egenius_max_range.toml", "fuel"),
        ("rooftop_approach_rotor1_fault.toml", "fault_time"),
    ] {
        let p = scenes_dir().join(scene);
        let mut h = open(&p, dir.path());
        h.state_mut().check_trims = false;
        h.state_mut().run.options.spawn_viewer = false;
        h.get_by_label("Run & record").click();
        settle(&mut h);
        h.get_by_label_contains("▶ Run").click();
        wait_until(&mut h, 120.0, |a| {
            a.results.is_some() || a.run.error.is_some()
        });
        settle(&mut h);
        assert_eq!(h.state().run.error, None, "{scene}");
        let r = h.state().results.as_ref().unwrap();
        assert!(
            matches!(r.report.outcome, Outcome::Completed { .. }),
            "{scene}: {:?}",
            r.report.outcome
        );
        // The flown path is on the map, and the metrics are listed.
        assert!(!r.flown.is_empty(), "{scene}: no flown path");
        assert!(
            r.metrics.iter().any(|(k, _)| k.contains(metric)),
            "{scene}: no `{metric}` metric in {:?}",
            r.metrics.iter().map(|m| &m.0).collect::<Vec<_>>()
        );
        let (k, _) = r.metrics.iter().find(|(k, _)| k.contains(metric)).unwrap();
        let k = k.clone();
        assert!(h.query_by_label(&k).is_some(), "{scene}: {k} shown");
    }
}

#[test]
fn airwake_slice_heat_map_of_the_shipped_table() {
    let dir = tempfile::tempdir().unwrap();
    let mut h = open(&scenes_dir().join("vertiport_building.toml"), dir.path());
    h.state_mut().check_trims = false;
    h.get_by_label("Map building vertiport").click();
    settle(&mut h);
    assert_eq!(h.state().selection, Selection::Building(0));
    wait_until(&mut h, 60.0, |a| a.airwake_preview.slice().is_some());
    settle(&mut h);
    let s = h.state().airwake_preview.slice().unwrap();
    assert_eq!(s.warning, None, "the table fits its own bake scene");
    assert!(s.image.width > 10 && s.image.height > 10);
    // 10 kt over the building: the colour scale tops out at a few m/s, not 0 (calm) or absurd.
    let top = s.image.speed_max_mps;
    assert!(top > 3.0 && top < 20.0, "{top}");
    assert!(h.query_by_label("Slice plane").is_some());
    let (w0, h0) = (s.image.width, s.image.height);
    // A vertical plane: the image spans the table's height.
    h.state_mut().airwake_preview.kind = voltwake_studio::airwake_source::PlaneKind::Along;
    settle(&mut h);
    let s = h.state().airwake_preview.slice().unwrap();
    assert!((s.v_range_m.1 - s.v_range_m.0) > 30.0, "{:?}", s.v_range_m);
    assert!((s.image.width, s.image.height) != (w0, h0));
}

#[test]
fn a_missing_airwake_table_says_what_is_missing() {
    let dir = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string(scenes_dir().join("vertiport_building.toml"))
        .unwrap()
        .replace("vertiport_10kt_n.npz", "no_such_table.npz");
    let p = dir.path().join("wake.toml");
    std::fs::write(&p, text).unwrap();
    let mut h = open(&p, dir.path());
    h.state_mut().check_trims = false;
    h.get_by_label("Map building vertiport").click();
    settle(&mut h);
    let want = "no_such_table.npz";
    assert!(
        h.state().missing_files().iter().any(|m| m.contains(want)),
        "{:?}",
        h.state().missing_files()
    );
    let problem = h
        .state()
        .airwake_preview
        .problem
        .clone()
        .unwrap_or_default();
    assert!(
        problem.contains("not found") && problem.contains(want),
        "{problem}"
    );
    assert!(
        h.query_by_label_contains("airwake table not found")
            .is_some()
    );
}
