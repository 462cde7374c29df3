//! The route planner on the calibrated Velis model over the real terrain, against the
//! hand-drawn reference routes of the same trips flown with the full simulation (issue 16 §3):
//! the planned route must be at least as good under the objective, or the planner must show
//! that none meets the request; the planner's estimate is compared with the full run of every
//! route it returns; planning is deterministic; reachability from a state of a run.

use voltwake_cli::cmd_plan_route::{PlanRouteArgs, plan_and_compare};
use voltwake_sim::planner::{PlanInputs, PlanOptions, plan};
use voltwake_tests::scene_path;

fn args(from: &str, to: &str, scene: &str, compare: &[&str]) -> PlanRouteArgs {
    PlanRouteArgs {
        from: from.into(),
        to: to.into(),
        scene: Some(scene_path(scene)),
        aircraft: None,
        objective: "max_landing_soc".into(),
        min_clearance_ft: 1000.0,
        max_alt_ft: 12_000.0,
        reserve: 0.30,
        respect_limits: true,
        routes: 2,
        cell_m: 2000.0,
        compare: compare.iter().map(|s| scene_path(s)).collect(),
        out: None,
    }
}

#[test]
fn kvny_ktoa_planned_route_is_at_least_as_good_as_the_hand_drawn_one() {
    let dir = tempfile::tempdir().unwrap();
    let p = plan_and_compare(
        &args("KVNY", "KTOA", "kvny_ktoa", &["kvny_ktoa"]),
        dir.path(),
    )
    .expect("plan");
    let c = &p.comparison;
    assert!(c.infeasible.is_none());
    assert_eq!(c.planned_at_least_as_good, Some(true), "{:#?}", c.rows);
    let reference = c
        .rows
        .iter()
        .find(|r| !r.planned)
        .expect("the hand-drawn row");
    let best = c.rows.iter().find(|r| r.planned).expect("a planned row");
    assert!(best.rejected.is_none(), "{:?}", best.rejected);
    assert!(
        best.full_run.final_soc.unwrap() >= reference.full_run.final_soc.unwrap(),
        "planned {:?} vs hand-drawn {:?}",
        best.full_run.final_soc,
        reference.full_run.final_soc
    );
    // the estimate against the full run of every planned route
    for r in c.rows.iter().filter(|r| r.planned) {
        let e = r.estimate.expect("planned rows carry the estimate");
        let f = &r.full_run;
        assert!(f.completed, "{}: {:?}", r.name, f.outcome);
        assert!(
            (e.landing_soc - f.final_soc.unwrap()).abs() < 0.02,
            "{}: SOC {} vs {:?}",
            r.name,
            e.landing_soc,
            f.final_soc
        );
        assert!((e.energy_kwh / f.energy_used_kwh.unwrap() - 1.0).abs() < 0.03);
        assert!((e.flight_time_s / f.flight_time_s.unwrap() - 1.0).abs() < 0.03);
        // the full run kept its clearance where the planner asked for 1,000 ft (the minimum of
        // the whole run is the departure, 50 ft over the runway)
        assert!(f.min_agl_m.unwrap() > 10.0);
    }
    // the written scenes are ordinary scenes: they validate (trim of every segment included)
    for r in c.rows.iter().filter(|r| r.planned) {
        let l = voltwake_sim::scenario::load_scene(std::path::Path::new(&r.scene)).unwrap();
        let mut sim = voltwake_sim::vehicle::build(&l).unwrap();
        sim.preflight()
            .unwrap_or_else(|m| panic!("{}: {m}", r.scene));
    }
}

#[test]
fn kpoc_kwjf_no_route_keeps_the_reserve_but_the_planned_one_arrives() {
    let dir = tempfile::tempdir().unwrap();
    let p = plan_and_compare(
        &args(
            "KPOC",
            "KWJF",
            "kpoc_kwjf_direct",
            &["kpoc_kwjf_direct", "kpoc_kwjf_west"],
        ),
        dir.path(),
    )
    .expect("plan");
    let c = &p.comparison;
    let why = c
        .infeasible
        .as_deref()
        .expect("infeasible under the 30 % reserve");
    assert!(why.contains("reserve"), "{why}");
    // both hand-drawn routes run out of energy; the planned one lands
    for r in c.rows.iter().filter(|r| !r.planned) {
        assert!(!r.full_run.completed, "{} arrived", r.name);
    }
    let best = c.rows.iter().find(|r| r.planned).expect("a planned row");
    assert!(best.full_run.completed, "{:?}", best.full_run.outcome);
    // it lands with more charge than either hand-drawn route had left when it ran out, and
    // below the reserve, as the infeasibility says
    let soc = best.full_run.final_soc.unwrap();
    for r in c.rows.iter().filter(|r| !r.planned) {
        assert!(soc > r.full_run.final_soc.unwrap(), "{} kept more", r.name);
    }
    assert!(soc < 0.30);
    assert_eq!(c.planned_at_least_as_good, Some(true));
}

#[test]
fn planning_is_deterministic() {
    let loaded = voltwake_sim::scenario::load_scene(&scene_path("kvny_ktoa")).unwrap();
    let inputs = PlanInputs::from_scene(&loaded, None, "KVNY", "KTOA").unwrap();
    let climb = inputs.env.climb;
    let opts = PlanOptions {
        climb,
        ..PlanOptions::default()
    };
    let a = plan(&inputs, &opts).unwrap();
    let b = plan(&inputs, &opts).unwrap();
    assert_eq!(a.routes, b.routes);
    assert_eq!(a.stats.evaluations, b.stats.evaluations);
    // a different objective gives a different, faster route
    let t = plan(
        &inputs,
        &PlanOptions {
            objective: voltwake_sim::planner::Objective::MinTime,
            ..opts.clone()
        },
    )
    .unwrap();
    assert!(t.routes[0].estimate.flight_time_s < a.routes[0].estimate.flight_time_s);
    assert!(t.routes[0].estimate.energy_kwh > a.routes[0].estimate.energy_kwh);
}

#[test]
fn unknown_airports_and_bad_flags_are_clear_errors() {
    let dir = tempfile::tempdir().unwrap();
    let e = plan_and_compare(&args("KXYZ", "KTOA", "kvny_ktoa", &[]), dir.path())
        .err()
        .expect("an unknown airport");
    let msg = format!("{e:#}");
    assert!(msg.contains("KXYZ") && msg.contains("KVNY"), "{msg}");
    let mut a = args("KVNY", "KTOA", "kvny_ktoa", &[]);
    a.objective = "fastest".into();
    let msg = format!("{:#}", plan_and_compare(&a, dir.path()).err().unwrap());
    assert!(msg.contains("min_time"), "{msg}");
}

#[test]
fn reach_at_a_moment_writes_its_footprints_and_a_recording_layer() {
    let dir = tempfile::tempdir().unwrap();
    let (json, rrd) = (dir.path().join("reach.json"), dir.path().join("reach.rrd"));
    voltwake_cli::cmd_reach::run(&voltwake_cli::cmd_reach::ReachArgs {
        scene: Some(scene_path("kvny_ktoa")),
        at: Some(600.0),
        every: 30.0,
        reserve: 0.30,
        json: Some(json.clone()),
        save: Some(rrd.clone()),
    })
    .unwrap();
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    let r = &v["reach"];
    assert_eq!(r["airports"].as_array().unwrap().len(), 5);
    assert_eq!(v["glide_footprint_latlon"].as_array().unwrap().len(), 72);
    // 600 s into the commute, ≈ 3,800 ft over the basin: KTOA (21.6 km) is beyond a 14.4:1
    // glide from there (≈ 16.7 km at most) but within reach with power and the reserve kept
    let ktoa = r["airports"]
        .as_array()
        .unwrap()
        .iter()
        .find(|a| a["ident"] == "KTOA")
        .unwrap();
    let height = r["state"]["alt_msl_m"].as_f64().unwrap();
    let still_air_reach_m = height * r["glide_ratio"].as_f64().unwrap();
    assert!(ktoa["distance_m"].as_f64().unwrap() > still_air_reach_m);
    assert!(!ktoa["by_glide"].as_bool().unwrap());
    assert!(ktoa["by_power"].as_bool().unwrap());
    assert!(std::fs::metadata(&rrd).unwrap().len() > 0);
    if let Some(cli) = voltwake_tests::rerun_cli() {
        let out = std::process::Command::new(cli)
            .args(["rrd", "print"])
            .arg(&rrd)
            .output()
            .unwrap();
        let text = String::from_utf8_lossy(&out.stdout);
        assert!(
            text.contains("/world/reach/glide") && text.contains("/reach/airports"),
            "{text}"
        );
    }
}
