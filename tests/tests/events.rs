//! Events through one mechanism (`sim/src/events.rs`): every vehicle class pushes its events
//! during the step and the runner logs them at the time they happened, with their level, whatever
//! the output rate; the run's outcome is an event too.

use voltwake_sim::events::{Event, Level};
use voltwake_sim::runner::RunReport;
use voltwake_tests::run_scene;

fn on<'a>(r: &'a RunReport, path: &str) -> Vec<&'a Event> {
    r.series.events.iter().filter(|e| e.path == path).collect()
}

#[test]
fn hybrid_segment_events_appear_at_each_segment_end() {
    let r = run_scene("egenius_record_2000km", &[]);
    let segs = r.metrics["segments"].as_array().unwrap();
    let ev = on(&r, "hybrid/segment");
    assert_eq!(ev.len(), segs.len(), "{ev:?}");
    for (e, s) in ev.iter().zip(segs) {
        let name = s["name"].as_str().unwrap();
        let end = s["start_s"].as_f64().unwrap() + s["duration_s"].as_f64().unwrap();
        assert!(
            e.text.starts_with(&format!("end {name}")),
            "{e:?} vs {name}"
        );
        assert!(
            (e.t_s - end).abs() < 1e-6,
            "{name}: event at {} s, ends at {end} s",
            e.t_s
        );
        assert_eq!(e.level, Level::Info);
    }
}

#[test]
fn quadrotor_phase_events_are_at_the_phase_entry_whatever_the_output_rate() {
    for hz in ["0.1", "5"] {
        let r = run_scene("quadrotor_30nm_1000m", &[&format!("sim.output_hz={hz}")]);
        let entries = r.metrics["phase_entries"].as_array().unwrap();
        let ev = on(&r, "mission/phase");
        assert_eq!(ev.len(), entries.len(), "{hz} Hz");
        for (e, p) in ev.iter().zip(entries) {
            assert_eq!(e.text, p["phase"].as_str().unwrap());
            assert_eq!(e.t_s, p["t_s"].as_f64().unwrap(), "{hz} Hz: {}", e.text);
            assert_eq!(e.level, Level::Info);
        }
    }
}

#[test]
fn fixed_wing_logs_each_segment_start_and_the_outcome() {
    let r = run_scene("kvny_ktoa", &[]);
    let segs = r.metrics["segments"].as_array().unwrap();
    let mut flown: Vec<u64> = segs
        .iter()
        .filter(|s| s["flown"].as_bool() == Some(true))
        .map(|s| s["segment"].as_u64().unwrap())
        .collect();
    flown.dedup();
    let ev = on(&r, "route/events");
    // every segment after the first begins once, in order
    assert_eq!(ev.len(), flown.len() - 1, "{ev:?}");
    for (e, s) in ev.iter().zip(&flown[1..]) {
        assert!(e.text.starts_with(&format!("route.segments[{s}]")), "{e:?}");
        assert_eq!(e.level, Level::Info);
    }
    assert!(ev.windows(2).all(|w| w[0].t_s < w[1].t_s));
    let out = on(&r, "run/outcome");
    assert_eq!(out.len(), 1);
    assert_eq!(out[0].level, Level::Info);
    assert_eq!(out[0].t_s, r.outcome.t_s());
    assert!(out[0].text.starts_with("completed"), "{:?}", out[0]);
}

#[test]
fn lift_cruise_fault_is_a_warning_and_mode_changes_are_info() {
    let r = run_scene("rooftop_approach_rotor1_fault", &[]);
    for strategy in ["mirror", "ftca"] {
        let ev = on(&r, &format!("strategy/{strategy}/events"));
        let fault: Vec<_> = ev.iter().filter(|e| e.text.starts_with("fault:")).collect();
        assert_eq!(fault.len(), 1, "{strategy}: {ev:?}");
        assert_eq!(fault[0].level, Level::Warn);
        assert!(
            ev.iter()
                .filter(|e| e.text.starts_with("fcs mode:"))
                .all(|e| e.level == Level::Info)
        );
        assert!(
            ev.iter().any(|e| e.text.starts_with("fcs mode:")),
            "{strategy}"
        );
    }
    // a run that ends on a physical limit is at least a warning
    let r = run_scene("kvny_ktoa", &["aircraft.battery.initial_soc=0.2"]);
    let out = on(&r, "run/outcome");
    assert_eq!(out.len(), 1);
    assert!(out[0].level >= Level::Warn, "{:?} {:?}", r.outcome, out[0]);
}
