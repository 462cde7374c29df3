//! Route planning from the editor: the Plan tab plans between two airports of the open scene
//! with the simulator's planner, draws the candidates with their estimates, and *Use route N*
//! makes the candidate the document's route in one undo step.

mod common;

use common::*;
use egui_kittest::kittest::Queryable;
use std::path::Path;
use voltwake_sim::scenario::Segment;

#[test]
fn plan_tab_plans_kvny_ktoa_and_the_route_is_taken_in_one_undo_step() {
    let dir = tempfile::tempdir().unwrap();
    let scene = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../scenes/kvny_ktoa.toml")
        .canonicalize()
        .unwrap();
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
    let t0 = std::time::Instant::now();
    while t0.elapsed().as_secs_f64() < 120.0 {
        h.step();
        let p = &h.state().planner;
        if !p.is_running() && (p.view.is_some() || p.error.is_some()) {
            break;
        }
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
    settle(&mut h);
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
