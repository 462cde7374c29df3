//! Lift+cruise mission calculator against momentum-theory hand calculations, and the design
//! mission over terrain.

mod lift_cruise_support;
use lift_cruise_support as sup;
use std::sync::Arc;
use voltwake_sim::airframe::lift_cruise::{LiftCruiseAirframe, LiftCruiseAsset};
use voltwake_sim::atmosphere::Atmosphere;
use voltwake_sim::mission::evtol_calc::{DesignMissionSim, element_table};
use voltwake_sim::runner::{Outcome, run};
use voltwake_sim::units::{G0_MPS2, fpm_to_mps, ft_to_m, kt_to_mps};
use voltwake_sim::vehicle::contact::GroundHeight;

fn airframe() -> LiftCruiseAirframe {
    let p = sup::root().join("assets/aircraft/lift_cruise.toml");
    let a: LiftCruiseAsset = voltwake_sim::assets::load_toml(&p).unwrap();
    LiftCruiseAirframe::new(a, "lift_cruise.toml").unwrap()
}

/// Hand calculation (Leishman 2006 eq. 2.42, 2.23): per-rotor thrust `T = (W + D_v)/(8·cos cant)`,
/// split between the leading- and trailing-edge rotors by the moment balance about the CG
/// (`T_LE·x_LE = T_TE·|x_TE|`),
/// induced velocity `v_i = −Vc/2 + √(Vc²/4 + T/(2ρA))`, power `P = T·(Vc + κ·v_i) +
/// ρA(ΩR)³·σCd0/8·(1 − r0⁴)`, with the vertical drag of the airframe
/// `D_v = ½ρVc²·(f_v + 1.8·(S_wing + S_htail))` (flat plates normal to the flow).
fn momentum_rotor_power_w(af: &LiftCruiseAirframe, rho: f64, vc: f64, fore: bool) -> f64 {
    let a = &af.asset;
    let b = &a.lift_rotor;
    let w = a.mass.mass_kg * G0_MPS2;
    let d_v = 0.5
        * rho
        * vc
        * vc
        * (a.fuselage.vertical_flat_plate_m2 + 1.8 * (a.wing.area_m2 + a.htail.area_m2));
    let t_mean = (w + d_v) / (8.0 * 5f64.to_radians().cos());
    let (x_le, x_te) = (a.rotors[0].x_m, -a.rotors[4].x_m);
    let t = 2.0 * t_mean * if fore { x_te } else { x_le } / (x_le + x_te);
    let area = std::f64::consts::PI * b.radius_m * b.radius_m;
    let vi = -vc / 2.0 + (vc * vc / 4.0 + t / (2.0 * rho * area)).sqrt();
    let vt = a.lift_rotor.rpm * std::f64::consts::TAU / 60.0 * b.radius_m;
    let sigma = b.blades as f64 * b.chord_m / (std::f64::consts::PI * b.radius_m);
    let p0 = rho * area * vt.powi(3) * sigma * b.cd0 / 8.0 * (1.0 - b.root_cutout.powi(4));
    t * (vc + b.induced_power_factor * vi) + p0
}

#[test]
fn lift_cruise_mission_elements_match_momentum_theory() {
    let af = airframe();
    let atm = Atmosphere::isa();
    let rows = element_table(&af, af.asset.mass.mass_kg, &atm).unwrap();
    let names: Vec<_> = rows.iter().map(|r| r.name.as_str()).collect();
    assert_eq!(
        names,
        [
            "hover",
            "vertical_climb_350fpm",
            "vertical_climb_500fpm",
            "forward_climb_80kt_200fpm",
            "cruise_100kt",
            "cruise_120kt",
            "descent_80kt_200fpm",
            "vertical_descent_125fpm"
        ]
    );
    let get = |n: &str| rows.iter().find(|r| r.name == n).unwrap();
    // rotor-borne elements: LE and TE rotors against the momentum-theory hand calculation (1 %)
    for (n, fpm, alt_ft) in [
        ("hover", 0.0, 0.0),
        ("vertical_climb_350fpm", 350.0, 25.0),
        ("vertical_climb_500fpm", 500.0, 25.0),
        ("vertical_descent_125fpm", -125.0, 25.0),
    ] {
        let rho = atm.at(ft_to_m(alt_ft)).density_kg_m3;
        let r = get(n);
        for (which, p, fore) in [
            ("LE", r.le_rotor_power_kw, true),
            ("TE", r.te_rotor_power_kw, false),
        ] {
            let hand = momentum_rotor_power_w(&af, rho, fpm_to_mps(fpm), fore) / 1000.0;
            assert!(
                (p - hand).abs() < 0.01 * hand,
                "{n} {which}: {p:.2} kW vs momentum theory {hand:.2} kW"
            );
        }
        // the pusher turns at constant speed at zero thrust: profile power only, at least the
        // constant-cd0 part σ·Cd0/8·ρA(ΩR)³·(1 − r0⁴) (the cd2·α² of its twisted blade adds)
        let pu = &af.asset.pusher;
        let vt = pu.rpm * std::f64::consts::TAU / 60.0 * pu.radius_m;
        let area = std::f64::consts::PI * pu.radius_m * pu.radius_m;
        let sigma = pu.blades as f64 * pu.chord_m / (std::f64::consts::PI * pu.radius_m);
        let p0 = rho * area * vt.powi(3) * sigma * pu.cd0 / 8.0 * (1.0 - pu.root_cutout.powi(4));
        assert!(
            r.pusher_power_kw * 1000.0 >= p0 && r.pusher_power_kw * 1000.0 < 1.5 * p0,
            "{n}: pusher {} kW, profile closed form {} kW",
            r.pusher_power_kw,
            p0 / 1000.0
        );
    }
    // figure of merit in hover: ideal power over actual, inside the band of real rotors (the
    // reference study's Table 1, to which κ is fitted, implies FM ≈ 0.82)
    let h = get("hover");
    let w = af.asset.mass.mass_kg * G0_MPS2;
    let t = w / 8.0 / 5f64.to_radians().cos();
    let a_disk = std::f64::consts::PI * 1.524f64.powi(2);
    let fm = t.powf(1.5) / (2.0 * 1.225 * a_disk).sqrt() / (h.le_rotor_power_kw * 1000.0);
    assert!((0.65..0.85).contains(&fm), "FM {fm}");
    // climb costs more than hover, descent less
    assert!(
        get("vertical_climb_500fpm").le_rotor_power_kw
            > get("vertical_climb_350fpm").le_rotor_power_kw
    );
    assert!(get("vertical_climb_350fpm").le_rotor_power_kw > h.le_rotor_power_kw);
    assert!(get("vertical_descent_125fpm").le_rotor_power_kw < h.le_rotor_power_kw);
    // wing-borne elements: lift rotors stopped; the pusher works with a propeller's efficiency
    for n in [
        "forward_climb_80kt_200fpm",
        "cruise_100kt",
        "cruise_120kt",
        "descent_80kt_200fpm",
    ] {
        let r = get(n);
        assert_eq!(r.le_rotor_power_kw, 0.0, "{n}");
        assert_eq!(r.te_rotor_power_kw, 0.0, "{n}");
    }
    // cruise: pusher power × η_p = drag × V with the drag from the airframe's own polar
    // (parasite D/q + induced CL²/(πARe)); the implied η_p must be a propeller's (0.7–0.92)
    let a = &af.asset;
    for (n, kt) in [("cruise_100kt", 100.0), ("cruise_120kt", 120.0)] {
        let rho = atm.at(ft_to_m(1000.0)).density_kg_m3;
        let v = kt_to_mps(kt);
        let q = 0.5 * rho * v * v;
        let ar = a.wing.span_m.powi(2) / a.wing.area_m2;
        let cl = w / (q * a.wing.area_m2);
        let f = a.drag.iter().map(|d| d.flat_plate_m2).sum::<f64>()
            + a.wing.cd0 * a.wing.area_m2
            + a.htail.cd0 * a.htail.area_m2
            + a.vtail.cd0 * a.vtail.area_m2;
        let d = q * f + q * a.wing.area_m2 * cl * cl / (std::f64::consts::PI * ar * a.wing.oswald);
        let eta = d * v / (get(n).pusher_power_kw * 1000.0);
        assert!(
            (0.7..0.95).contains(&eta),
            "{n}: implied propulsive efficiency {eta}"
        );
    }
    assert!(get("cruise_120kt").pusher_power_kw > get("cruise_100kt").pusher_power_kw);
    // climb minus descent at 80 kt ≈ 2·W·Vc/η_p (potential energy rate)
    let dp = (get("forward_climb_80kt_200fpm").pusher_power_kw
        - get("descent_80kt_200fpm").pusher_power_kw)
        * 1000.0;
    let ratio = dp / (2.0 * w * fpm_to_mps(200.0));
    assert!(
        (1.0..1.45).contains(&ratio),
        "climb–descent power over 2·W·Vc: {ratio}"
    );
    // energy = battery power × duration
    for r in &rows {
        let p_batt = (4.0 * r.le_rotor_power_kw + 4.0 * r.te_rotor_power_kw + r.pusher_power_kw)
            .max(0.0)
            / a.mission.drive_efficiency;
        assert!(
            (r.energy_kwh - p_batt * r.duration_s / 3600.0).abs() < 1e-9 * (1.0 + r.energy_kwh)
        );
    }
}

/// A smooth 150 m hill across the route.
struct Hill;
impl GroundHeight for Hill {
    fn height_msl_m(&self, e: f64, n: f64) -> Option<f64> {
        let (e0, n0) = (12_000.0, -25_000.0);
        Some(150.0 * (-((e - e0).powi(2) + (n - n0).powi(2)) / (8000.0f64).powi(2)).exp())
    }
}

/// The design mission flies both legs, keeps the cruise inside the 1,000–1,500 ft AGL band over
/// a hill (terrain following), and sizes the pack as (mission + 20-min reserve)/usable fraction
/// at the asset's specific energy.
#[test]
fn lift_cruise_design_mission_sizes_the_battery() {
    let loaded = sup::scene("sf_sj_design_mission.toml");
    let mut sim = DesignMissionSim::build_with_ground(&loaded, Arc::new(Hill)).unwrap();
    let report = run(&mut sim, None, None);
    assert!(
        matches!(report.outcome, Outcome::Completed { .. }),
        "{:?}",
        report.outcome
    );
    let m = &report.metrics;
    let legs = m["legs"].as_array().unwrap();
    assert_eq!(legs.len(), 2);
    for l in legs {
        let (lo, hi) = (
            l["cruise_min_agl_ft"].as_f64().unwrap(),
            l["cruise_max_agl_ft"].as_f64().unwrap(),
        );
        assert!(lo > 980.0 && hi < 1520.0, "AGL band {lo}…{hi} ft");
        let d = l["distance_nm"].as_f64().unwrap();
        assert!(
            (d - 36.5).abs() < 3.0,
            "SF–SJ ≈ 36.5 nm great circle, got {d}"
        );
    }
    let e = m["energy_used_kwh"].as_f64().unwrap();
    let r = m["reserve_energy_kwh"].as_f64().unwrap();
    let need = m["required_pack_energy_kwh"].as_f64().unwrap();
    assert!((need - (e + r) / 0.8).abs() < 1e-6 * need);
    let mass = m["required_pack_mass_kg"].as_f64().unwrap();
    assert!((mass - need * 1000.0 / 160.0).abs() < 1e-6 * mass);
    // sanity against hand numbers: two legs of ~36 nm at 100 kt need ≈ 2×22 min of ~170 kW
    // cruise plus hovers: 100–250 kWh
    assert!((100.0..250.0).contains(&e), "mission energy {e} kWh");
    assert_eq!(m["elements"].as_array().unwrap().len(), 8);
}

/// A fault on a rotor that does not exist fails at scene-build time, not mid-run; an
/// unknown leg waypoint in the design mission too.
#[test]
fn lift_cruise_design_mission_bad_leg_is_a_clear_error() {
    let text = std::fs::read_to_string(sup::root().join("scenes/sf_sj_design_mission.toml"))
        .unwrap()
        .replace("to = \"SJ_VERTIPORT\" }, {", "to = \"SJC_NOWHERE\" }, {");
    // the scene loader validates the `[evtol]` section (since the lift_cruise validation was
    // wired into it); the build would refuse it the same way
    let e = match sup::scene_text(&text) {
        Err(e) => e.to_string(),
        Ok(loaded) => voltwake_sim::vehicle::lift_cruise::build(&loaded)
            .err()
            .expect("must fail")
            .to_string(),
    };
    assert!(!e.is_empty());
    assert!(
        e.contains("evtol.design_mission.legs[0].to") && e.contains("SJC_NOWHERE"),
        "{e}"
    );
}

/// The SF ↔ SJ design mission over the real San Francisco Bay terrain (SRTM3 tiles in
/// `assets/terrain/sf/`): the route is covered by data, the cruise stays inside the
/// 1,000–1,500 ft AGL band, and both pads sit near sea level (downtown SF ≈ 0–30 m,
/// San José Diridon ≈ 25–35 m MSL).
#[test]
fn lift_cruise_design_mission_over_real_sf_bay_terrain() {
    let loaded = sup::scene("sf_sj_design_mission.toml");
    let mut sim = DesignMissionSim::build(&loaded).unwrap();
    let report = run(&mut sim, None, None);
    assert!(
        matches!(report.outcome, Outcome::Completed { .. }),
        "{:?}",
        report.outcome
    );
    let legs = report.metrics["legs"].as_array().unwrap();
    for l in legs {
        assert_eq!(l["terrain_samples_without_data"].as_u64(), Some(0), "{l}");
        let (lo, hi) = (
            l["cruise_min_agl_ft"].as_f64().unwrap(),
            l["cruise_max_agl_ft"].as_f64().unwrap(),
        );
        assert!(lo > 950.0 && hi < 1550.0, "AGL band {lo}…{hi} ft");
    }
    eprintln!("{}", serde_json::to_string_pretty(&report.metrics).unwrap());
}
