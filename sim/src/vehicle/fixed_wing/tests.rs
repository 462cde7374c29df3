//! Fixed-wing simulation tests: trims, step-size convergence, outcomes.

use super::*;
use crate::test_support::velis_airframe;

/// Powertrain double for guidance/mission tests: shaft power = throttle × 60 kW, propeller
/// efficiency 0.8, lossless 350 V battery of 22 kWh (coulomb counting). Not a physics model.
#[derive(Debug)]
struct SimpleChain {
    soc: f64,
}
impl Propulsion for SimpleChain {
    fn thrust_torque(&self, throttle: f64, tas_mps: f64, _rho: f64) -> (f64, f64) {
        let p = throttle * 60_000.0;
        (0.8 * p / tas_mps.max(20.0), p / 250.0)
    }
}
impl FixedWingPowertrain for SimpleChain {
    fn throttle_for(&self, setting: PowerSetting, _tas: f64, _rho: f64) -> f64 {
        match setting {
            PowerSetting::Idle => 0.0,
            PowerSetting::MaxContinuous => 0.85,
            PowerSetting::Takeoff => 1.0,
        }
    }
    fn throttle_for_battery_power(&self, battery_power_w: f64, _tas: f64, _rho: f64) -> f64 {
        (battery_power_w / 60_000.0).clamp(0.0, 1.0)
    }
    fn step(&mut self, throttle: f64, tas: f64, _air: &AirState, dt_s: f64) -> PowertrainSample {
        let p = throttle * 60_000.0;
        self.soc -= p * dt_s / (22.0 * 3.6e6);
        let (thrust, torque) = self.thrust_torque(throttle, tas, 1.0);
        PowertrainSample {
            throttle_applied: throttle,
            thrust_n: thrust,
            torque_nm: torque,
            rpm: 2000.0,
            shaft_power_w: p,
            battery_power_w: p,
            battery_current_a: p / 350.0,
            battery_voltage_v: 350.0,
            soc: self.soc,
            battery_temp_c: 20.0,
            motor_temp_c: 30.0,
            inverter_temp_c: 25.0,
            ..Default::default()
        }
    }
    fn available_energy_kwh(&self, _p: f64) -> f64 {
        self.soc * 22.0
    }
    fn limits(&self) -> Vec<(String, f64)> {
        vec![
            ("battery".into(), 60.0),
            ("motor".into(), 120.0),
            ("inverter".into(), 100.0),
        ]
    }
}

fn scene(route: &str, wind: &str) -> LoadedScene {
    let text = format!(
        r#"
schema_version = 1
name = "test"
[origin]
lat_deg = 34.0
lon_deg = -118.0
{wind}
[aircraft]
asset = "unused.toml"
[[airports]]
ident = "AAA"
lat_deg = 34.0
lon_deg = -118.0
elevation_ft = 0.0
[[airports]]
ident = "BBB"
lat_deg = 34.18
lon_deg = -118.0
elevation_ft = 0.0
{route}
"#
    );
    crate::scenario::load_scene_str(&text, std::path::Path::new("test.toml")).unwrap()
}

fn run(loaded: &LoadedScene) -> crate::runner::RunReport {
    let asset = FixedWingAsset {
        kind: "fixed_wing".into(),
        name: String::new(),
        airframe: "a".into(),
        powertrain: "p".into(),
        dt_s: 0.02,
    };
    let mut sim = FixedWingSim::new(
        loaded,
        &asset,
        velis_airframe(),
        Box::new(SimpleChain { soc: 1.0 }),
        TerrainView::none(),
    )
    .unwrap();
    crate::runner::run(&mut sim, None, None)
}

const ROUTE: &str = r#"
[route]
start = { at = "AAA", alt_ft = 1000.0 }
[[route.segments]]
type = "climb"
airspeed_kias = 75.0
climb_rate_fpm = 600.0
to_alt_ft = 4000.0
to = "BBB"
[[route.segments]]
type = "cruise"
airspeed_kias = 90.0
to = "BBB"
[[route.segments]]
type = "turn"
airspeed_kias = 90.0
bank_deg = 20.0
heading_change_deg = 180.0
[[route.segments]]
type = "descend"
airspeed_kias = 80.0
to_alt_ft = 2000.0
"#;

/// A climb–cruise–turn–descent mission flown through the full 6-DoF with the autopilot:
/// it reaches the fix (20 km north), the climb takes Δh/ROC, the turn reverses the heading,
/// the idle descent ends at the target altitude, and energy is only drawn with power on.
#[test]
fn flies_a_climb_cruise_turn_descent_mission() {
    let loaded = scene(ROUTE, "");
    let r = run(&loaded);
    assert!(
        matches!(r.outcome, Outcome::Completed { .. }),
        "{:?}",
        r.outcome
    );
    let seg = r.series.get("flight/segment").unwrap();
    let alt = r.series.get("flight/alt_msl_m").unwrap();
    // climb time ≈ 3000 ft / 600 fpm = 300 s (air-relative climb rate held)
    let t_climb_end = seg.t_s[seg.values.iter().position(|v| *v >= 1.0).unwrap()];
    assert!((t_climb_end - 300.0).abs() < 15.0, "{t_climb_end}");
    // cruise held the altitude
    let cruise: Vec<f64> = seg
        .values
        .iter()
        .zip(&alt.values)
        .filter(|(s, _)| **s == 1.0)
        .map(|(_, a)| *a)
        .collect();
    assert!(
        cruise.iter().all(|a| (a - 1219.2).abs() < 15.0),
        "cruise altitude"
    );
    // reached BBB: the turn starts within the capture radius of the fix
    let n = r.series.get("flight/north_m").unwrap();
    let i_turn = seg.values.iter().position(|v| *v >= 2.0).unwrap();
    let north_bbb = crate::frames::LocalFrame::new(34.0, -118.0)
        .en_from_latlon(34.18, -118.0)
        .1;
    assert!(
        (n.values[i_turn] - north_bbb).abs() < 200.0,
        "{} vs {north_bbb}",
        n.values[i_turn]
    );
    // the turn reversed the heading
    let hdg = r.series.get("flight/heading_deg").unwrap();
    let i_desc = seg.values.iter().position(|v| *v >= 3.0).unwrap();
    assert!(
        (hdg.values[i_desc] - 180.0).abs() < 3.0,
        "{}",
        hdg.values[i_desc]
    );
    assert!((alt.values.last().unwrap() - 609.6).abs() < 10.0);
    // idle descent draws no power
    let p = r.series.get("battery/power_kw").unwrap();
    let descent_power: f64 = seg
        .values
        .iter()
        .zip(&p.values)
        .filter(|(s, _)| **s == 3.0)
        .map(|(_, p)| *p)
        .fold(0.0, f64::max);
    assert!(descent_power < 1e-9);
    // energy used = ∫P dt (trapezoid on the 10 Hz samples vs the 50 Hz coulomb count)
    let soc_used = 1.0 - r.metrics["final_soc"].as_f64().unwrap();
    let e = r.metrics["energy_used_kwh"].as_f64().unwrap();
    assert!(
        (e - soc_used * 22.0).abs() / e < 0.01,
        "{e} vs {}",
        soc_used * 22.0
    );
}

/// Wind triangle mode: with a crosswind the track stays on the straight line to the fix
/// (heading offset by the WCA); in ground-offset mode the aircraft drifts and re-aims.
#[test]
fn wind_triangle_holds_the_track_and_ground_offset_drifts() {
    let route = |mode: &str| {
        format!(
            r#"
[route]
mode = "{mode}"
start = {{ at = "AAA", alt_ft = 3000.0, heading_deg = 0.0 }}
[[route.segments]]
type = "cruise"
airspeed_kias = 90.0
to = "BBB"
"#
        )
    };
    let wind = "[wind]\nspeed_kt = 20.0\nfrom_deg = 270.0";
    let tri = run(&scene(&route("wind_triangle"), wind));
    let off = run(&scene(&route("ground_offset"), wind));
    let max_e = |r: &crate::runner::RunReport| {
        r.series
            .get("flight/east_m")
            .unwrap()
            .values
            .iter()
            .fold(0.0f64, |m, v| m.max(v.abs()))
    };
    assert!(max_e(&tri) < 60.0, "track error {}", max_e(&tri));
    assert!(max_e(&off) > 300.0, "drift {}", max_e(&off));
    // WCA = asin(20/TAS): heading ≈ 360° − WCA (into a wind from the west → point left/west)
    let air = Atmosphere::isa().at(crate::units::ft_to_m(3000.0));
    let tas_kt = mps_to_kt(tas_from_cas(crate::units::kt_to_mps(90.0), &air));
    let wca = (20.0 / tas_kt).asin().to_degrees();
    let hdg = tri.series.get("flight/heading_deg").unwrap();
    let mid = hdg.values[hdg.values.len() / 2];
    assert!(
        (mid - (360.0 - wca)).abs() < 1.0,
        "{mid} vs {}",
        360.0 - wca
    );
}

/// An aircraft asset's own `dt_s` is checked as the scene's is (a zero step hung the run).
#[test]
fn asset_step_out_of_range_is_an_error_naming_the_file_and_field() {
    let dir = tempfile::tempdir().unwrap();
    let assets = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../assets/aircraft");
    for bad in ["0.0", "-0.05", "2.0", "nan"] {
        let asset = dir.path().join("velis_bad_dt.toml");
        std::fs::write(
            &asset,
            format!(
                "kind = \"fixed_wing\"\nairframe = \"{}\"\npowertrain = \"{}\"\ndt_s = {bad}\n",
                assets.join("velis_electro/airframe.toml").display(),
                assets.join("velis_electro/powertrain.toml").display()
            ),
        )
        .unwrap();
        let scene = format!(
            "schema_version = 1\nname = \"dt check\"\n[origin]\nlat_deg = 34.5\nlon_deg = -118.5\n\
             [aircraft]\nasset = \"{}\"\n[[airports]]\nident = \"TST\"\nlat_deg = 34.5\nlon_deg = -118.5\n\
             elevation_ft = 0.0\n[route]\nstart = {{ at = \"TST\", alt_ft = 1000.0, heading_deg = 90.0 }}\n\
             [[route.segments]]\ntype = \"cruise\"\nairspeed_kias = 90.0\nduration_s = 10.0\n",
            asset.display()
        );
        let scene_path = dir.path().join("dt.toml");
        let loaded = crate::scenario::load_scene_str(&scene, &scene_path).unwrap();
        let e = match crate::vehicle::build(&loaded) {
            Ok(_) => panic!("dt_s = {bad} was accepted"),
            Err(e) => e.to_string(),
        };
        assert!(
            e.contains("velis_bad_dt.toml") && e.contains("`dt_s`") && e.contains("outside"),
            "{bad}: {e}"
        );
    }
}
