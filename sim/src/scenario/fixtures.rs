//! Scene text for tests and examples (here so that the simulator's, the CLI's and the editor's
//! tests share one): a route from a sea-level airport `AAA` at 34° N 118° W with no terrain,
//! starting airborne and heading north.

use std::path::Path;

/// The scene's TOML: `aircraft` is the asset file (absolute, or relative to where the scene
/// will be written), `start_alt_ft` the altitude the route starts at, `segments` the route's
/// `[[route.segments]]` tables.
pub fn route_scene_toml(name: &str, aircraft: &Path, start_alt_ft: f64, segments: &str) -> String {
    format!(
        r#"schema_version = 1
name = "{name}"
[origin]
lat_deg = 34.0
lon_deg = -118.0
[aircraft]
asset = "{asset}"
[[airports]]
ident = "AAA"
lat_deg = 34.0
lon_deg = -118.0
elevation_ft = 0.0
[route]
start = {{ at = "AAA", alt_ft = {start_alt_ft:?}, heading_deg = 0.0 }}
{segments}"#,
        asset = aircraft.display(),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_fixture_is_a_valid_scene() {
        let text = route_scene_toml(
            "fixture",
            Path::new("velis.toml"),
            2000.0,
            "[[route.segments]]\ntype = \"cruise\"\nairspeed_kias = 90.0\nduration_s = 30.0\n",
        );
        let s: crate::scenario::Scene = toml::from_str(&text).unwrap();
        let r = s.route.unwrap();
        assert_eq!(r.start.alt_ft, Some(2000.0));
        assert_eq!(r.segments.len(), 1);
        assert_eq!(s.airports[0].ident, "AAA");
    }
}
