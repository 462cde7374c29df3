//! Route planning from the editor: the Plan tab plans between two airports of the open scene
//! with the simulator's planner, draws the candidates with their estimates, and *Use route N*
//! makes the candidate the document's route in one undo step.

mod common;

use common::*;
use egui_kittest::kittest::Queryable;
use std::path::Path;
use voltwake_sim::scenario::Segment;
use voltwake_studio::StudioApp;

fn kvny_ktoa() -> std::path::PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../scenes/kvny_ktoa.toml")
        .canonicalize()
        .unwrap()
}

/// Step the app until `done` (a worker thread finished), at most `secs`.
fn wait_for(
    h: &mut egui_kittest::Harness<'_, StudioApp>,
    secs: f64,
    done: impl Fn(&StudioApp) -> bool,
) {
    let t0 = std::time::Instant::now();
    while t0.elapsed().as_secs_f64() < secs {
        h.step();
        if done(h.state()) {
            break;
        }
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
    settle(h);
}

#[test]
fn plan_tab_plans_kvny_ktoa_and_the_route_is_taken_in_one_undo_step() {
    let dir = tempfile::tempdir().unwrap();
    let scene = kvny_ktoa();
    let mut o = options(dir.path());
    o.scene = Some(scene.clone());
    let mut h = harness(o);
    h.get_by_label("Plan").click();
    settle(&mut h);
    // the route's start airport and the first other airport are preselected
    assert_eq!(h.state().planner.from, "KVNY");
    h.state_mut().planner.to = "KTOA".into();
    settle(&mut h);
    h.get_by_label("▶ Plan").click();
    wait_for(&mut h, 120.0, |a| {
        !a.planner.is_running() && (a.planner.view.is_some() || a.planner.error.is_some())
    });
    assert_eq!(h.state().planner.error, None);
    let view = h.state().planner.view.clone().expect("a plan");
    assert!(!view.lines.is_empty());
    // the same planner as the CLI: the first candidate is the best by its estimate and lands
    // above the reserve
    let best = &view.result.routes[0].estimate;
    assert!(best.landing_soc > 0.30);
    assert!(
        h.query_by_label_contains("Route 1: landing SOC").is_some(),
        "the candidate list shows the estimates"
    );
    let before = h.state().doc.scene.clone();
    h.get_by_label("Use route 1").click();
    settle(&mut h);
    let doc = &h.state().doc;
    let route = doc.scene.route.as_ref().unwrap();
    assert_ne!(Some(route), before.route.as_ref());
    match route.segments.last().unwrap() {
        Segment::Cruise { to, .. } => assert_eq!(to.as_deref(), Some("KTOA")),
        s => panic!("the route ends with {s:?}"),
    }
    assert!(
        doc.scene
            .waypoints
            .iter()
            .any(|w| w.name.starts_with("PLAN1_"))
            || route.segments.len() <= 4
    );
    assert_eq!(doc.undo_label(), Some("use planned route"));
    h.state_mut().undo();
    settle(&mut h);
    assert_eq!(h.state().doc.scene, before);
}

#[test]
fn reach_from_a_moment_of_the_last_run_is_drawn_and_listed() {
    let dir = tempfile::tempdir().unwrap();
    let scene = kvny_ktoa();
    let mut o = options(dir.path());
    o.scene = Some(scene.clone());
    let mut h = harness(o);
    // the run's report, as the Run button leaves it (the simulator's runner on the same file)
    let loaded = voltwake_sim::scenario::load_scene(&scene).unwrap();
    let mut sim = voltwake_sim::vehicle::build(&loaded).unwrap();
    let report = voltwake_sim::runner::run(sim.as_mut(), None, None);
    let frame = voltwake_studio::map_view::frame_of(&loaded.scene);
    h.state_mut().results = Some(voltwake_studio::results::ResultsView::new(
        report.clone(),
        Vec::new(),
        &frame,
    ));
    h.get_by_label("Plan").click();
    settle(&mut h);
    h.state_mut().planner.reach_t_s = 600.0;
    settle(&mut h);
    h.get_by_label("▶ Reach").click();
    wait_for(&mut h, 60.0, |a| {
        !a.planner.reach_running() && (a.planner.reach.is_some() || a.planner.reach_error.is_some())
    });
    assert_eq!(h.state().planner.reach_error, None);
    let r = h.state().planner.reach.clone().expect("a reach");
    // the state is the run's at that time
    let s = voltwake_studio::plan_panel::run_state_at(&report, 600.0).unwrap();
    assert_eq!(r.state, s);
    assert_eq!(r.airports.len(), loaded.scene.airports.len());
    assert_eq!(h.state().planner.reach_layers().len(), 2);
    assert!(h.query_by_label_contains("KTOA: ").is_some());
}
