//! Scene parsing, error positions, overrides and the schema reference.

use super::*;
use std::path::Path;

const MINIMAL: &str = r#"schema_version = 1
name = "t"
[origin]
lat_deg = 34.0
lon_deg = -118.0
[aircraft]
asset = "a.toml"
"#;

fn parse(text: &str) -> Result<LoadedScene, SceneError> {
    load_scene_str(text, Path::new("scene.toml"))
}

#[test]
fn minimal_scene_gets_spec_defaults() {
    let s = parse(MINIMAL).unwrap().scene;
    assert_eq!(s.atmosphere.isa_delta_c, 0.0);
    assert_eq!(s.aircraft.battery.initial_soc, 1.0);
    assert_eq!(s.aircraft.battery.soh, 1.0);
    assert_eq!(s.aircraft.battery.initial_temp_c, None);
    assert_eq!(s.aircraft.motor.initial_temp_c, None);
}

#[test]
fn unknown_field_names_file_line_column_and_field() {
    let text = MINIMAL.replace("lon_deg = -118.0", "lon_deg = -118.0\nlatitude = 3.0");
    let e = parse(&text).unwrap_err();
    let msg = e.to_string();
    match e {
        SceneError::Parse {
            line,
            column,
            ref field,
            ..
        } => {
            assert_eq!(line, 6, "{msg}");
            assert_eq!(column, 1, "{msg}");
            assert_eq!(field, "origin.latitude", "{msg}");
        }
        other => panic!("{other}"),
    }
    assert!(
        msg.starts_with("scene.toml:6:1: field `origin.latitude`: unknown field `latitude`"),
        "{msg}"
    );
}

#[test]
fn wrong_type_names_the_field_and_position() {
    let text = MINIMAL.to_string() + "[aircraft.battery]\nsoh = \"high\"\n";
    let e = parse(&text).unwrap_err();
    let msg = e.to_string();
    assert!(
        msg.starts_with("scene.toml:9:7: field `aircraft.battery.soh`"),
        "{msg}"
    );
}

#[test]
fn syntax_error_has_position() {
    let text = MINIMAL.replace("name = \"t\"", "name = \"t");
    let msg = parse(&text).unwrap_err().to_string();
    assert!(msg.starts_with("scene.toml:2:"), "{msg}");
}

#[test]
fn out_of_range_values_name_the_field() {
    let text = MINIMAL.to_string() + "[aircraft.battery]\nsoh = 1.3\n";
    let msg = parse(&text).unwrap_err().to_string();
    assert_eq!(
        msg,
        "scene.toml: field `aircraft.battery.soh`: 1.3 is outside 0.05…1"
    );
    let text = MINIMAL.replace("schema_version = 1", "schema_version = 7");
    assert!(
        parse(&text)
            .unwrap_err()
            .to_string()
            .contains("schema version 1, the file has 7")
    );
}

#[test]
fn route_references_are_checked() {
    let text = MINIMAL.to_string()
        + r#"
[route]
start = { at = "NOWHERE" }
[[route.segments]]
type = "cruise"
airspeed_kias = 90.0
duration_s = 10.0
"#;
    let msg = parse(&text).unwrap_err().to_string();
    assert!(
        msg.contains("`route.start.at`") && msg.contains("NOWHERE"),
        "{msg}"
    );
}

#[test]
fn set_overrides_change_fields_and_are_type_checked() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("s.toml");
    std::fs::write(&p, MINIMAL).unwrap();
    let ov = |e: &str| parse_set(e).unwrap();
    let l = apply_overrides(
        &p,
        &[
            ov("atmosphere.isa_delta_c=25"),
            ov("aircraft.battery.soh=0.8"),
            ov("aircraft.motor.initial_temp_c=40"),
        ],
    )
    .unwrap();
    assert_eq!(l.scene.atmosphere.isa_delta_c, 25.0);
    assert_eq!(l.scene.aircraft.battery.soh, 0.8);
    assert_eq!(l.scene.aircraft.motor.initial_temp_c, Some(40.0));
    // integers are accepted where floats are expected
    let l = apply_overrides(&p, &[ov("aircraft.battery.initial_temp_c=35")]).unwrap();
    assert_eq!(l.scene.aircraft.battery.initial_temp_c, Some(35.0));
    // unknown path
    let msg = apply_overrides(&p, &[ov("atmosphere.isa_dt=3")])
        .unwrap_err()
        .to_string();
    assert!(
        msg.contains("atmosphere.isa_dt") || msg.contains("isa_dt"),
        "{msg}"
    );
    // wrong type
    let msg = apply_overrides(&p, &[ov("aircraft.battery.soh=abc")])
        .unwrap_err()
        .to_string();
    assert!(msg.contains("aircraft.battery.soh"), "{msg}");
    // out of range through an override
    let msg = apply_overrides(&p, &[ov("aircraft.battery.initial_soc=2")])
        .unwrap_err()
        .to_string();
    assert!(
        msg.contains("aircraft.battery.initial_soc") && msg.contains("outside"),
        "{msg}"
    );
    assert!(parse_set("no_equals_sign").is_err());
}

/// The field reference `docs/scene-schema.json` is generated from the types; this keeps it in
/// sync (regenerate with `voltwake schema --out docs/scene-schema.json`).
#[test]
fn schema_reference_is_in_sync() {
    let path = crate::test_support::repo_root().join("docs/scene-schema.json");
    let expected = serde_json::to_string_pretty(&json_schema()).unwrap() + "\n";
    let actual = std::fs::read_to_string(&path).unwrap_or_default();
    if actual != expected {
        if std::env::var_os("VOLTWAKE_BLESS").is_some() {
            crate::assets::write_atomic(&path, expected.as_bytes()).unwrap();
            return;
        }
        panic!(
            "{} is out of date: run `VOLTWAKE_BLESS=1 cargo test -p voltwake-sim schema_reference` or `voltwake schema --out docs/scene-schema.json`",
            path.display()
        );
    }
    for key in [
        "isa_delta_c",
        "initial_soc",
        "soh",
        "initial_temp_c",
        "segments",
        "buildings",
    ] {
        assert!(expected.contains(key), "schema lacks {key}");
    }
}

/// Every scene shipped in `scenes/` parses and validates.
#[test]
fn shipped_scenes_parse() {
    let dir = crate::test_support::repo_root().join("scenes");
    let mut n = 0;
    for e in std::fs::read_dir(&dir).unwrap() {
        let p = e.unwrap().path();
        if p.extension().is_some_and(|x| x == "toml") {
            load_scene(&p).unwrap_or_else(|e| panic!("{e}"));
            n += 1;
        }
    }
    assert!(n >= 5);
}

/// Issue 14: a start altitude no segment could reach (1e9 ft) is refused by `validate`, as the
/// segments' target altitudes are, instead of passing and failing to trim in `run`.
#[test]
fn start_altitude_beyond_the_ceiling_is_refused() {
    let seg = "[[route.segments]]\ntype = \"cruise\"\nairspeed_kias = 90.0\nduration_s = 10.0\n";
    let text = crate::scenario::fixtures::route_scene_toml("t", Path::new("a.toml"), 1e9, seg);
    let msg = parse(&text).unwrap_err().to_string();
    assert!(
        msg.contains("`route.start.alt_ft`") && msg.contains("outside -1000…60000"),
        "{msg}"
    );
    let ok = crate::scenario::fixtures::route_scene_toml("t", Path::new("a.toml"), 2000.0, seg);
    assert!(parse(&ok).is_ok());
}
