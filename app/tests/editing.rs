//! Interaction tests of the editor: the real app in an egui_kittest harness, driven through
//! pointer/keyboard events and its accessibility tree.

mod common;

use common::*;
use egui::{Key, Modifiers};
use egui_kittest::kittest::Queryable;
use voltwake_sim::scenario::{Segment, load_scene};
use voltwake_studio::map_view::frame_of;
use voltwake_studio::state::Selection;

#[test]
fn add_move_delete_waypoint_with_undo_redo() {
    let dir = tempfile::tempdir().unwrap();
    let mut h = harness(options(dir.path()));
    assert!(h.state().doc.scene.waypoints.is_empty());

    // Add: pick the tool, click the map.
    h.get_by_label("Add waypoint").click();
    settle(&mut h);
    let map = h.get_by_label("Map").rect();
    let p = map.center() + egui::vec2(120.0, -80.0);
    // Where the click lands in local metres (the panels may re-layout after it).
    let (e, n) = h.state().map.to_en(h.state().map.last_rect, p);
    click_at(&mut h, p);
    let app = h.state();
    assert_eq!(app.doc.scene.waypoints.len(), 1, "one waypoint added");
    let w = &app.doc.scene.waypoints[0];
    let (lat, lon) = frame_of(&app.doc.scene).latlon_from_en(e, n);
    // Where it was clicked, within a point.
    let tol0 = app.map.m_per_pt * 1.5 / 111_000.0;
    assert!(
        (w.lat_deg - lat).abs() < tol0 && (w.lon_deg - lon).abs() < tol0,
        "{w:?} vs {lat},{lon}"
    );
    let (lat, lon) = (w.lat_deg, w.lon_deg);
    // It became a leg of the route, from the first airport.
    let r = app.doc.scene.route.as_ref().unwrap();
    assert_eq!(r.start.at, "KVNY");
    assert_eq!(r.segments.len(), 1);
    assert!(app.doc.is_dirty());

    // Move: select tool, drag the waypoint by (60, 40) points.
    h.get_by_label("Select / move").click();
    settle(&mut h);
    let wp = h.get_by_label("Map waypoint WP1").rect().center();
    let to = wp + egui::vec2(60.0, 40.0);
    drag(&mut h, wp, to);
    let app = h.state();
    let w = &app.doc.scene.waypoints[0];
    let (e, n) = app.map.to_en(app.map.last_rect, to);
    let (lat2, lon2) = frame_of(&app.doc.scene).latlon_from_en(e, n);
    // Within a point of where it was dropped (the grab offset from the centre is < 1 point).
    let tol = app.map.m_per_pt * 1.5 / 111_000.0;
    assert!(
        (w.lat_deg - lat2).abs() < tol && (w.lon_deg - lon2).abs() < tol,
        "{w:?} vs {lat2},{lon2}"
    );

    // Undo the move as one step (the whole drag), then redo it.
    h.key_press_modifiers(Modifiers::COMMAND, Key::Z);
    settle(&mut h);
    let w = &h.state().doc.scene.waypoints[0];
    assert!(
        (w.lat_deg - lat).abs() < 1e-9 && (w.lon_deg - lon).abs() < 1e-9,
        "undo restores"
    );
    h.key_press_modifiers(Modifiers::COMMAND | Modifiers::SHIFT, Key::Z);
    settle(&mut h);
    let w = &h.state().doc.scene.waypoints[0];
    assert!((w.lat_deg - lat2).abs() < tol, "redo re-applies");

    // Delete: select it, press Delete. The leg to it goes too.
    let wp = h.get_by_label("Map waypoint WP1").rect().center();
    click_at(&mut h, wp);
    assert_eq!(h.state().selection, Selection::Waypoint("WP1".into()));
    h.key_press(Key::Delete);
    settle(&mut h);
    let app = h.state();
    assert!(app.doc.scene.waypoints.is_empty());
    assert!(app.doc.scene.route.as_ref().unwrap().segments.is_empty());
    assert!(h.query_by_label("Map waypoint WP1").is_none());

    // Undo via the Edit menu brings it back.
    h.get_by_label("Edit").click();
    settle(&mut h);
    h.get_by_label_contains("Undo delete WP1").click();
    settle(&mut h);
    assert_eq!(h.state().doc.scene.waypoints.len(), 1);
}

#[test]
fn insert_waypoint_into_a_leg_from_the_context_menu() {
    let dir = tempfile::tempdir().unwrap();
    let scene = write_scene(dir.path());
    let mut opts = options(dir.path());
    opts.scene = Some(scene);
    let mut h = harness(opts);
    let a = h.get_by_label("Map waypoint WP1").rect().center();
    let b = h.get_by_label("Map waypoint WP2").rect().center();
    let mid = a + (b - a) * 0.5;
    h.hover_at(mid);
    h.step();
    h.event(egui::Event::PointerButton {
        pos: mid,
        button: egui::PointerButton::Secondary,
        pressed: true,
        modifiers: Modifiers::NONE,
    });
    h.step();
    h.event(egui::Event::PointerButton {
        pos: mid,
        button: egui::PointerButton::Secondary,
        pressed: false,
        modifiers: Modifiers::NONE,
    });
    settle(&mut h);
    h.get_by_label("Insert waypoint in segment 2").click();
    settle(&mut h);
    let r = h.state().doc.scene.route.clone().unwrap();
    let targets: Vec<_> = r
        .segments
        .iter()
        .map(|s| {
            voltwake_studio::commands::segment_target(s)
                .unwrap()
                .to_owned()
        })
        .collect();
    assert_eq!(targets, ["WP1", "WP3", "WP2"]);
}

#[test]
fn edit_a_segment_in_the_inspector_validates_as_you_type() {
    let dir = tempfile::tempdir().unwrap();
    let scene = write_scene(dir.path());
    let mut opts = options(dir.path());
    opts.scene = Some(scene.clone());
    let mut h = harness(opts);
    h.get_by_label_contains("2 cruise -> WP2").click();
    settle(&mut h);
    assert_eq!(h.state().selection, Selection::Segment(1));

    let field = h.get_by_label("Airspeed");
    field.focus();
    settle(&mut h);
    h.key_press_modifiers(Modifiers::COMMAND, Key::A);
    h.get_by_label("Airspeed").type_text("75");
    settle(&mut h);
    let seg = |h: &egui_kittest::Harness<'_, voltwake_studio::StudioApp>| {
        h.state().doc.scene.route.as_ref().unwrap().segments[1].clone()
    };
    assert_eq!(seg(&h).airspeed_kias(), 75.0);

    // Garbage and out-of-range input never reaches the document.
    h.key_press_modifiers(Modifiers::COMMAND, Key::A);
    h.get_by_label("Airspeed").type_text("abc");
    settle(&mut h);
    assert_eq!(seg(&h).airspeed_kias(), 75.0);
    assert!(h.query_by_label_contains("is not a number").is_some());
    h.key_press_modifiers(Modifiers::COMMAND, Key::A);
    h.get_by_label("Airspeed").type_text("5000");
    settle(&mut h);
    assert_eq!(seg(&h).airspeed_kias(), 75.0);
    assert!(h.query_by_label_contains("must be within").is_some());

    // Change the end condition to a distance; the simulator's validation accepts it.
    h.get_by_label("distance").click();
    settle(&mut h);
    match seg(&h) {
        Segment::Cruise {
            distance_nm, to, ..
        } => {
            assert!(distance_nm.is_some() && to.is_none());
        }
        other => panic!("{other:?}"),
    }
    assert_eq!(h.state().validation_problem(), None);

    // Typing into a field is one undo step per field.
    h.key_press(Key::Escape);
    h.remove_cursor();
    settle(&mut h);
    let app = h.state_mut();
    app.undo();
    assert!(matches!(seg(&h), Segment::Cruise { to: Some(_), .. }));
    h.state_mut().undo();
    assert_eq!(seg(&h).airspeed_kias(), 90.0);
}

#[test]
fn invalid_segment_is_marked_with_the_simulators_reason() {
    let dir = tempfile::tempdir().unwrap();
    let scene = write_scene(dir.path());
    let mut opts = options(dir.path());
    opts.scene = Some(scene);
    let mut h = harness(opts);
    // A climb with both a rate and a flight-path angle: the simulator's validation rejects it.
    let cmd = voltwake_studio::commands::Command::SetSegment {
        index: 0,
        segment: Segment::Climb {
            airspeed_kias: 70.0,
            to_alt_ft: 3000.0,
            climb_rate_fpm: Some(500.0),
            flight_path_deg: Some(3.0),
            power: None,
            power_kw: None,
            to: Some("WP1".into()),
            heading_deg: None,
        },
        field: "test",
    };
    h.state_mut().apply(cmd);
    settle(&mut h);
    let p = h.state().validation_problem().unwrap().to_owned();
    assert!(
        p.contains("route.segments[0]") && p.contains("exactly one"),
        "{p}"
    );
    h.get_by_label_contains("1 climb").click();
    settle(&mut h);
    assert!(
        h.query_all_by_label_contains("⚠ route.segments[0]")
            .next()
            .is_some()
    );
}

#[test]
fn save_and_open_round_trip_through_the_menus() {
    let dir = tempfile::tempdir().unwrap();
    let scene = write_scene(dir.path());
    let mut opts = options(dir.path());
    opts.scene = Some(scene);
    let mut h = harness(opts);
    h.state_mut()
        .apply(voltwake_studio::commands::Command::SetName("edited".into()));
    settle(&mut h);
    assert!(h.state().doc.is_dirty());

    let out = dir.path().join("saved.toml");
    h.get_by_label("File").click();
    settle(&mut h);
    h.get_by_label_contains("Save As").click();
    settle(&mut h);
    h.get_by_label("File name").focus();
    h.key_press_modifiers(Modifiers::COMMAND, Key::A);
    h.get_by_label("File name").type_text(out.to_str().unwrap());
    settle(&mut h);
    h.get_by_label("Save").click();
    settle(&mut h);
    assert!(out.is_file());
    assert!(!h.state().doc.is_dirty());
    let saved = load_scene(&out).unwrap();
    assert_eq!(
        saved.scene,
        h.state().doc.scene,
        "what is saved is what is edited"
    );

    // Change something, then open the saved file: the unsaved-changes prompt comes first.
    h.state_mut()
        .apply(voltwake_studio::commands::Command::SetName(
            "changed again".into(),
        ));
    settle(&mut h);
    h.key_press_modifiers(Modifiers::COMMAND, Key::O);
    settle(&mut h);
    assert!(h.query_by_label("Unsaved changes").is_some());
    h.get_by_label("Discard changes").click();
    settle(&mut h);
    h.get_by_label("File name").focus();
    h.get_by_label("File name").type_text(out.to_str().unwrap());
    settle(&mut h);
    h.get_by_label("Open").click();
    settle(&mut h);
    assert_eq!(h.state().doc.scene, saved.scene);
    assert_eq!(h.state().doc.scene.name, "edited");
    assert!(!h.state().doc.is_dirty());
}

#[test]
fn malformed_scene_shows_line_and_column_and_keeps_the_document() {
    let dir = tempfile::tempdir().unwrap();
    let scene = write_scene(dir.path());
    let bad = dir.path().join("bad.toml");
    std::fs::write(
        &bad,
        "schema_version = 1\nname = \"x\"\norigin = { lat_deg = 34.0, lon_deg = }\n",
    )
    .unwrap();
    let mut opts = options(dir.path());
    opts.scene = Some(scene);
    let mut h = harness(opts);
    let before = h.state().doc.scene.clone();
    h.state_mut().open_path(&bad);
    settle(&mut h);
    let err = h.state().error_modal.clone().unwrap();
    assert!(err.contains("bad.toml:3:"), "{err}");
    assert_eq!(h.state().doc.scene, before);
    assert!(h.query_by_label_contains("bad.toml:3:").is_some());
    h.get_by_label("OK").click();
    settle(&mut h);
    assert!(h.state().error_modal.is_none());
}

#[test]
fn missing_files_are_listed_and_the_rest_opens() {
    let dir = tempfile::tempdir().unwrap();
    let mut s = voltwake_studio::default_scene::empty_scene();
    s.terrain.sources = vec!["nowhere/tile.tif".into()];
    s.buildings
        .push(voltwake_studio::map_view::new_building(&s, 100.0, 50.0));
    s.buildings[0].airwake = Some(voltwake_sim::scenario::AirwakeAttachment {
        table: "nowhere/wake.vwk".into(),
        scale_with_wind: true,
        nested: vec![],
    });
    let p = dir.path().join("s.toml");
    std::fs::write(&p, toml::to_string_pretty(&s).unwrap()).unwrap();
    let mut opts = options(dir.path());
    opts.scene = Some(p);
    let mut h = harness(opts);
    for _ in 0..50 {
        h.step();
        if !h.state().terrain.is_loading() {
            break;
        }
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
    settle(&mut h);
    let missing = h.state().missing_files().join("\n");
    assert!(missing.contains("nowhere/tile.tif"), "{missing}");
    assert!(missing.contains("nowhere/wake.vwk"), "{missing}");
    assert!(missing.contains("velis_electro.toml"), "{missing}");
    // The rest of the scene is there.
    assert!(h.query_by_label("Map building B1").is_some());
    assert!(h.query_by_label("Map airport KVNY").is_some());
}

#[test]
fn building_place_move_rotate_and_size() {
    let dir = tempfile::tempdir().unwrap();
    let mut h = harness(options(dir.path()));
    h.get_by_label("Add building").click();
    settle(&mut h);
    let map = h.get_by_label("Map").rect();
    click_at(&mut h, map.center());
    assert_eq!(h.state().doc.scene.buildings.len(), 1);
    assert_eq!(h.state().selection, Selection::Building(0));
    for (label, text) in [("Heading", "45"), ("Length", "60"), ("Height", "42")] {
        h.get_by_label(label).focus();
        h.key_press_modifiers(Modifiers::COMMAND, Key::A);
        h.get_by_label(label).type_text(text);
        settle(&mut h);
    }
    let b = h.state().doc.scene.buildings[0].clone();
    assert_eq!((b.heading_deg, b.length_m, b.height_m), (45.0, 60.0, 42.0));
    h.key_press(Key::Escape);
    h.get_by_label("Select / move").click();
    settle(&mut h);
    let c = h.get_by_label("Map building B1").rect().center();
    let centre_before = (h.state().map.center_e_m, h.state().map.center_n_m);
    drag(&mut h, c, c + egui::vec2(0.0, -50.0));
    let app = h.state();
    let moved = &app.doc.scene.buildings[0];
    let dn = moved.north_m - b.north_m;
    assert_eq!(
        (app.map.center_e_m, app.map.center_n_m),
        centre_before,
        "the map did not pan"
    );
    assert!(
        (dn - 50.0 * app.map.m_per_pt).abs() < 1.5 * app.map.m_per_pt,
        "{dn} vs {}",
        50.0 * app.map.m_per_pt
    );
}

#[test]
fn unsaved_changes_prompt_on_quit() {
    let dir = tempfile::tempdir().unwrap();
    let mut h = harness(options(dir.path()));
    h.state_mut()
        .apply(voltwake_studio::commands::Command::SetName("work".into()));
    settle(&mut h);
    h.key_press_modifiers(Modifiers::COMMAND, Key::Q);
    settle(&mut h);
    assert!(h.query_by_label("Unsaved changes").is_some());
    assert!(!h.state().quit_requested);
    h.get_by_label("Cancel").click();
    settle(&mut h);
    assert!(h.query_by_label("Unsaved changes").is_none());
    assert!(!h.state().quit_requested);
    assert_eq!(h.state().doc.scene.name, "work");
}

#[test]
fn recovery_after_a_crash_is_offered_and_restores_the_work() {
    let dir = tempfile::tempdir().unwrap();
    // A recovery file left by a process that no longer runs.
    let rec = dir.path().join("recovery");
    std::fs::create_dir_all(&rec).unwrap();
    let mut s = voltwake_studio::default_scene::empty_scene();
    s.name = "lost work".into();
    std::fs::write(
        rec.join("session-4000000000.toml"),
        toml::to_string_pretty(&s).unwrap(),
    )
    .unwrap();
    std::fs::write(
        rec.join("session-4000000000.json"),
        r#"{"pid": 4000000000, "original_path": null, "name": "lost work"}"#,
    )
    .unwrap();
    let mut opts = options(dir.path());
    opts.offer_recovery = true;
    let mut h = harness(opts);
    assert!(h.query_by_label("Recover unsaved work?").is_some());
    h.get_by_label("Restore").click();
    settle(&mut h);
    assert_eq!(h.state().doc.scene.name, "lost work");
    assert!(h.state().doc.is_dirty(), "recovered work is unsaved");
    assert!(!rec.join("session-4000000000.toml").exists());
}

#[test]
fn keyboard_shortcuts_are_shown_in_the_menus() {
    let dir = tempfile::tempdir().unwrap();
    let mut h = harness(options(dir.path()));
    h.get_by_label("File").click();
    settle(&mut h);
    // egui formats the command modifier per platform ("Ctrl+S" on Linux).
    assert!(
        h.query_all_by_label_contains("Ctrl+S").next().is_some()
            || h.query_all_by_label_contains("⌘S").next().is_some()
    );
}
