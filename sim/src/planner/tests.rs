//! Planner and reach checks with expectations decided independently of the search: the straight
//! line and the best-range speed over flat ground, a ridge that is cheaper to go around and one
//! that is cheaper to go over (by a hand estimate of each), a no-go area the route must avoid,
//! glide reach = height × glide ratio over flat ground, and the battery estimate against
//! charge counting.

use super::airspace::NoGoZone;
use super::performance::PerformanceTable;
use super::reach::{Field, Reach, ReachOptions, ReachState};
use super::terrain_need::{FnHeights, Heights};
use super::*;
use crate::atmosphere::Atmosphere;
use crate::frames::LocalFrame;
use crate::powertrain::electric_chain::{ChainInit, ElectricChain};
use crate::test_support::repo_root;
use crate::units::kt_to_mps;
use crate::validation::steady::SteadyModel;
use crate::wind::SteadyWind;

const LAT0: f64 = 34.0;
const LON0: f64 = -118.0;

fn model() -> (SteadyModel, BatteryEstimate) {
    let asset = repo_root().join("assets/aircraft/velis_electro.toml");
    let (af, chain) = crate::validation::report::load_fixed_wing(&asset).expect("velis asset");
    let mass = af.mass.mass_kg;
    let c = ElectricChain::new(&chain, &ChainInit::from_ambient(15.0, 1.0, 1.0)).expect("chain");
    let battery = BatteryEstimate::from_battery(c.battery(), 1.0);
    (SteadyModel::new(af, chain, mass), battery)
}

/// Inputs from A (the frame origin, sea level) to B at `to_en_m`, over `heights`.
fn inputs(
    to_en_m: (f64, f64),
    heights: Option<Box<dyn Heights>>,
    zones: Vec<NoGoZone>,
) -> PlanInputs {
    let frame = LocalFrame::new(LAT0, LON0);
    let (lat, lon) = frame.latlon_from_en(to_en_m.0, to_en_m.1);
    let (model, battery) = model();
    PlanInputs {
        env: SceneEnvironment {
            frame,
            model,
            climb: PlanOptions::default().climb,
            atmosphere: Atmosphere::with_delta(0.0),
            wind: SteadyWind::calm(),
            heights,
            zones,
            battery,
        },
        from: Endpoint {
            ident: "A".into(),
            lat_deg: LAT0,
            lon_deg: LON0,
            elevation_msl_m: 0.0,
        },
        to: Endpoint {
            ident: "B".into(),
            lat_deg: lat,
            lon_deg: lon,
            elevation_msl_m: 0.0,
        },
    }
}

/// Heights as a function of the local (east, north) position, m.
fn terrain(f: impl Fn(f64, f64) -> f64 + Sync + 'static) -> Option<Box<dyn Heights>> {
    let frame = LocalFrame::new(LAT0, LON0);
    Some(Box::new(FnHeights {
        f: move |lat: f64, lon: f64| {
            let (e, n) = frame.en_from_latlon(lat, lon);
            f(e, n)
        },
        step_m: 50.0,
    }))
}

fn one_route() -> PlanOptions {
    PlanOptions {
        routes: 1,
        ..PlanOptions::default()
    }
}

fn points(inputs: &PlanInputs, r: &PlannedRoute) -> Vec<(f64, f64)> {
    let mut p = vec![inputs.start_m()];
    p.extend(r.legs.iter().map(|l| l.to_m));
    p
}

#[test]
fn flat_ground_gives_the_straight_line_at_the_best_range_speed() {
    // B 60 km away on a bearing no lattice direction has (70°)
    let b = (
        60_000.0 * 70f64.to_radians().sin(),
        60_000.0 * 70f64.to_radians().cos(),
    );
    let inp = inputs(b, terrain(|_, _| 0.0), Vec::new());
    let res = plan(&inp, &one_route()).expect("a route over flat ground");
    let r = &res.routes[0];
    let pts = points(&inp, r);
    let length: f64 = pts
        .windows(2)
        .map(|w| (w[1].0 - w[0].0).hypot(w[1].1 - w[0].1))
        .sum();
    let straight = b.0.hypot(b.1);
    assert!(
        length < 1.01 * straight,
        "route {length:.0} m against the straight {straight:.0} m"
    );
    // every point within a cell of the line A–B
    for p in &pts {
        let off = (p.0 * b.1 - p.1 * b.0).abs() / straight;
        assert!(off < 2000.0, "point {p:?} is {off:.0} m off the line");
    }
    // the level legs fly the best-range speed: argmin of battery power / airspeed at their
    // altitude, found here by a 1-kt scan of the trimmed model (independent of the planner's
    // 5-kt candidate table)
    let level = r
        .legs
        .iter()
        .filter(|l| l.cruise_kcas.is_some())
        .max_by(|a, c| a.distance_m.total_cmp(&c.distance_m))
        .expect("a leg with a level part");
    let air = inp.env.atmosphere.at(level.to_alt_msl_m);
    let best = (55..=110)
        .filter_map(|kt| {
            let p = inp.env.model.level_at(kt_to_mps(kt as f64), &air).ok()?;
            Some((kt as f64, p.chain.battery_power_w / p.tas_mps))
        })
        .min_by(|a, c| a.1.total_cmp(&c.1))
        .expect("level points");
    let kcas = level.cruise_kcas.expect("a cruise speed");
    assert!(
        (kcas - best.0).abs() <= 3.5,
        "cruise {kcas} KCAS, best range {} KCAS",
        best.0
    );
    // the clearance holds: nothing below 1,000 ft over the flat ground outside the terminal areas
    assert!(r.estimate.min_clearance_margin_m >= 0.0);
    assert!(res.stats.evaluations > 10_000);
}

#[test]
fn a_tall_short_ridge_is_flown_around_and_a_low_long_one_over() {
    // A → B 60 km east. Hand estimate, tall short ridge (2,500 m high, 8 km along north, 1.5 km
    // thick, across the middle): going over needs ≈ 2,800 m of climb (≈ 600 kg · g · 2,800 m /
    // 0.6 ≈ 7.6 kWh before any descent recovers it); going around its end adds ≈ 2·√(30² +
    // 4.5²) − 60 ≈ 0.7 km of cruise (≈ 0.2 kWh). Around wins.
    let b = (60_000.0, 0.0);
    let tall = |e: f64, n: f64| {
        if (e - 30_000.0).abs() < 750.0 && n.abs() < 4000.0 {
            2500.0
        } else {
            0.0
        }
    };
    let inp = inputs(b, terrain(tall), Vec::new());
    let r = &plan(&inp, &one_route()).expect("a route").routes[0];
    assert!(
        r.estimate.max_alt_msl_m < 2500.0,
        "flew over the tall ridge at {:.0} m",
        r.estimate.max_alt_msl_m
    );
    // and it passes beyond the ridge's end where it crosses east 30 km
    let pts = points(&inp, r);
    let crossing = pts
        .windows(2)
        .find(|w| (w[0].0 - 30_000.0) * (w[1].0 - 30_000.0) <= 0.0)
        .map(|w| {
            let f = (30_000.0 - w[0].0) / (w[1].0 - w[0].0);
            w[0].1 + f * (w[1].1 - w[0].1)
        })
        .expect("the route crosses east 30 km");
    assert!(crossing.abs() > 4000.0, "crossed at north {crossing:.0} m");

    // Low long ridge (150 m high, 40 km along north): over costs a 500-ft step of climb (≈ 0.4
    // kWh, most of it glided back); around adds ≈ 2·√(30² + 20²) − 60 ≈ 12 km (≈ 3.5 kWh).
    // Over wins.
    let low = |e: f64, n: f64| {
        if (e - 30_000.0).abs() < 750.0 && n.abs() < 20_000.0 {
            150.0
        } else {
            0.0
        }
    };
    let inp = inputs(b, terrain(low), Vec::new());
    let r = &plan(&inp, &one_route()).expect("a route").routes[0];
    let pts = points(&inp, r);
    let lateral = pts.iter().map(|p| p.1.abs()).fold(0.0, f64::max);
    assert!(
        lateral < 10_000.0,
        "went around the low ridge ({lateral:.0} m off)"
    );
    assert!(
        r.estimate.max_alt_msl_m >= 150.0 + ft_to_m(1000.0) - 1.0,
        "over the ridge below the clearance: {:.0} m",
        r.estimate.max_alt_msl_m
    );

    // A wall across the whole planning area above the ceiling: infeasible, and terrain says why.
    let wall = |e: f64, _n: f64| {
        if (e - 30_000.0).abs() < 750.0 {
            5000.0
        } else {
            0.0
        }
    };
    let inp = inputs(b, terrain(wall), Vec::new());
    match plan(&inp, &one_route()) {
        Err(PlanError::Infeasible { constraint, .. }) => {
            assert_eq!(constraint, Constraint::TerrainClearance)
        }
        other => panic!("expected infeasible, got {other:?}"),
    }
}

#[test]
fn a_no_go_area_is_avoided_and_named_when_it_closes_the_way() {
    let b = (60_000.0, 0.0);
    let frame = LocalFrame::new(LAT0, LON0);
    let square = |name: &str, half_m: f64, ceiling_m: f64| NoGoZone {
        name: name.into(),
        vertices_m: vec![
            (30_000.0 - half_m, -half_m),
            (30_000.0 + half_m, -half_m),
            (30_000.0 + half_m, half_m),
            (30_000.0 - half_m, half_m),
        ],
        floor_msl_m: f64::NEG_INFINITY,
        ceiling_msl_m: ceiling_m,
    };
    let zone = square("R-1", 5000.0, f64::INFINITY);
    let inp = inputs(b, terrain(|_, _| 0.0), vec![zone.clone()]);
    let r = &plan(&inp, &one_route()).expect("a route").routes[0];
    let pts = points(&inp, r);
    for w in pts.windows(2) {
        assert!(
            !zone.touches_segment(w[0], w[1]),
            "leg {w:?} enters the zone"
        );
    }
    // the scene form converts to the same zone
    let area = crate::scenario::NoGoArea {
        name: "R-1".into(),
        points: zone
            .vertices_m
            .iter()
            .map(|v| {
                let (lat, lon) = frame.latlon_from_en(v.0, v.1);
                [lat, lon]
            })
            .collect(),
        floor_ft: None,
        ceiling_ft: None,
    };
    let z2 = NoGoZone::from_scene(&area, &frame);
    for (a, b) in z2.vertices_m.iter().zip(&zone.vertices_m) {
        assert!(
            (a.0 - b.0).abs() < 1.0 && (a.1 - b.1).abs() < 1.0,
            "{a:?} {b:?}"
        );
    }
    // a zone whose ceiling (1,500 ft) the route can overfly at the next level is not detoured
    let low = square("R-2", 5000.0, ft_to_m(1500.0));
    let inp = inputs(b, terrain(|_, _| 0.0), vec![low]);
    let r = &plan(&inp, &one_route()).expect("a route").routes[0];
    let lateral = points(&inp, r)
        .iter()
        .map(|p| p.1.abs())
        .fold(0.0, f64::max);
    assert!(
        lateral < 3000.0,
        "detoured a zone it could overfly ({lateral:.0} m)"
    );
    assert!(r.estimate.max_alt_msl_m > ft_to_m(1500.0));
    // a zone around the destination closes every route, and the error says so
    let mut ring = square("R-3", 4000.0, f64::INFINITY);
    for v in &mut ring.vertices_m {
        v.0 += 30_000.0;
    }
    let inp = inputs(b, terrain(|_, _| 0.0), vec![ring]);
    match plan(&inp, &one_route()) {
        Err(PlanError::Infeasible {
            constraint, reason, ..
        }) => {
            assert_eq!(constraint, Constraint::NoGoAreas);
            assert!(reason.contains("R-3"), "{reason}");
        }
        other => panic!("expected infeasible, got {other:?}"),
    }
}

#[test]
fn glide_reach_over_flat_ground_is_height_times_glide_ratio() {
    let (m, battery) = model();
    let atmosphere = Atmosphere::with_delta(0.0);
    let levels: Vec<f64> = (0..=10).map(|k| ft_to_m(1000.0 * k as f64)).collect();
    let schedule = PlanOptions::default().climb;
    let table = PerformanceTable::build(&m, &atmosphere, schedule, &levels);
    let wind = SteadyWind::calm();
    let flat = terrain(|_, _| 0.0);
    let fields = [
        Field {
            ident: "NEAR".into(),
            east_m: 15_000.0,
            north_m: 0.0,
            elevation_msl_m: 0.0,
        },
        Field {
            ident: "FAR".into(),
            east_m: 0.0,
            north_m: 40_000.0,
            elevation_msl_m: 0.0,
        },
    ];
    let opts = ReachOptions::default();
    let reach = Reach {
        perf: &table,
        wind: &wind,
        heights: flat.as_deref(),
        frame: LocalFrame::new(LAT0, LON0),
        battery: &battery,
        fields: &fields,
        opts,
    };
    let h = ft_to_m(5000.0);
    let s = ReachState {
        t_s: 0.0,
        east_m: 0.0,
        north_m: 0.0,
        alt_msl_m: h,
        soc: 0.9,
    };
    let t0 = std::time::Instant::now();
    let r = reach.from_state(&s);
    assert!(t0.elapsed().as_secs_f64() < 5.0);
    // the glide ratio of the trimmed model at that altitude, independently
    let gr = m
        .best_glide(&atmosphere.at(h))
        .expect("best glide")
        .glide_ratio();
    // published: 15:1 (application default, POH not checked; the model's known −4…−6 %)
    assert!((gr / 15.0 - 1.0).abs() < 0.07, "glide ratio {gr:.2}");
    let expected = (h - opts.glide_clearance_m) * gr;
    for p in &r.glide_footprint_m {
        let d = p.0.hypot(p.1);
        assert!(
            (d / expected - 1.0).abs() < 0.01,
            "glide radius {d:.0} m, expected {expected:.0} m"
        );
    }
    let near = &r.airports[0];
    let far = &r.airports[1];
    assert!(near.by_glide && !far.by_glide, "{near:?} {far:?}");
    // arriving margin = height left at the field − the arrival height, by the same ratio
    let left = h - 15_000.0 / gr - opts.glide_arrival_agl_m;
    assert!((near.glide_arrival_margin_m - left).abs() < 20.0);
    // powered: both within range with 60 points of charge above the reserve
    assert!(near.by_power && far.by_power);
    assert!(far.powered_arrival_soc < s.soc && far.powered_arrival_soc > opts.reserve_soc);
}

#[test]
fn the_battery_estimate_follows_charge_counting() {
    let (_, b) = model();
    // 20 kW for 10 min: ΔSOC ≈ P·t / (V·Q) with V between the open-circuit and the loaded
    // terminal voltage
    let (p, t) = (20_000.0, 600.0);
    let soc = b.soc_after_profile(&[(p, t)]);
    let v_ocv = b.pack.ocv_at(1.0);
    let lower = p * t / (v_ocv * b.pack.capacity_ah() * 3600.0);
    assert!(
        1.0 - soc > lower,
        "ΔSOC {} ≤ the no-loss bound {lower}",
        1.0 - soc
    );
    assert!(
        1.0 - soc < 1.1 * lower,
        "ΔSOC {} far above {lower}",
        1.0 - soc
    );
    // nothing drawn, nothing used
    assert_eq!(b.soc_after_profile(&[(0.0, 100.0)]), 1.0);
}
