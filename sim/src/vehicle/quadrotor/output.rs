//! Recording and metrics of a quadrotor trip (entity paths in `docs/entity-paths-quadrotor.md`).

use super::QuadrotorSim;
use crate::frames::Geodetic;
use crate::mission::quadrotor_trip::Phase;
use crate::recorder::Recorder;
use crate::runner::Outcome;
use serde_json::{Map, Value, json};

fn enu(sim: &QuadrotorSim, lat_rad: f64, lon_rad: f64, alt_m: f64) -> [f64; 3] {
    let p = sim.frame.enu_from_geodetic(&Geodetic::new(
        lat_rad.to_degrees(),
        lon_rad.to_degrees(),
        alt_m,
    ));
    [p.x, p.y, p.z]
}

pub(super) fn record_static(sim: &QuadrotorSim, rec: &mut dyn Recorder) {
    if !rec.wants_geometry() {
        return;
    }
    if let Some(mesh) = sim.terrain.display_mesh(60_000) {
        rec.static_mesh("world/terrain", &mesh);
    }
    let plan = sim.plan();
    let pts: Vec<[f64; 3]> = plan
        .planned_points(200)
        .into_iter()
        .map(|(lat, lon, h)| enu(sim, lat, lon, h))
        .collect();
    rec.static_line_strip("world/route/planned", &pts, [255, 200, 0, 255]);
    let pads = [&plan.from, &plan.to];
    let pts: Vec<[f64; 3]> = pads
        .iter()
        .map(|v| enu(sim, v.lat_rad, v.lon_rad, v.elevation_msl_m))
        .collect();
    let labels: Vec<String> = pads.iter().map(|v| v.ident.clone()).collect();
    rec.static_points("world/vertiports", &pts, &labels, [0, 160, 255, 255]);
}

pub(super) fn record(sim: &QuadrotorSim, rec: &mut dyn Recorder) {
    let x = &sim.state;
    let o = &sim.out;
    let pos = enu(sim, x.lat_rad, x.lon_rad, x.alt_msl_m);
    // body FLU: yaw from east (ENU), pitch about the left axis (+ nose down), roll about forward
    let yaw = std::f64::consts::FRAC_PI_2 - o.heading_rad;
    let q = nalgebra::UnitQuaternion::from_euler_angles(o.bank_rad, o.pitch_rad, yaw);
    rec.pose("world/aircraft", pos, [q.i, q.j, q.k, q.w]);
    rec.trail_point("world/aircraft_trail", pos);
    let [ve, vn, vu] = x.vel_enu_mps;
    let (ground, from_terrain) = sim.ground_msl_m(x);
    let b = sim.battery.model();
    let phase = sim.guidance.phase();
    for (path, v) in [
        ("vehicle/lat_deg", x.lat_rad.to_degrees()),
        ("vehicle/lon_deg", x.lon_rad.to_degrees()),
        ("vehicle/alt_msl_m", x.alt_msl_m),
        ("vehicle/height_above_ground_m", x.alt_msl_m - ground),
        (
            "vehicle/ground_from_terrain",
            if from_terrain { 1.0 } else { 0.0 },
        ),
        ("vehicle/airspeed_mps", o.airspeed_mps),
        ("vehicle/ground_speed_mps", ve.hypot(vn)),
        ("vehicle/vertical_speed_mps", vu),
        ("vehicle/distance_flown_m", sim.log.distance_m()),
        ("vehicle/distance_to_go_m", o.to_go_m),
        ("control/thrust_n", o.thrust_n),
        ("control/tpp_pitch_deg", o.pitch_rad.to_degrees()),
        ("control/tpp_bank_deg", o.bank_rad.to_degrees()),
        (
            "control/heading_deg",
            o.heading_rad.to_degrees().rem_euclid(360.0),
        ),
        ("power/shaft_kw", o.power.total_w / 1e3),
        ("power/induced_kw", o.power.induced_w / 1e3),
        ("power/profile_kw", o.power.profile_w / 1e3),
        ("power/parasite_kw", o.power.parasite_w / 1e3),
        ("power/climb_kw", o.power.climb_w / 1e3),
        ("power/electric_kw", o.electric_w / 1e3),
        ("rotor/advance_ratio", o.power.mu),
        ("rotor/induced_velocity_mps", o.power.v_induced_mps),
        ("rotor/kappa", o.power.kappa),
        ("battery/power_kw", o.battery_w / 1e3),
        ("battery/current_a", o.current_a),
        ("battery/voltage_v", sim.battery.voltage_v(o.current_a)),
        ("battery/soc", b.soc()),
        ("battery/temp_c", b.temp_c()),
        ("mission/phase", phase.index() as f64),
    ] {
        rec.scalar(path, v);
    }
}

pub(super) fn metrics(sim: &QuadrotorSim, outcome: &Outcome) -> Map<String, Value> {
    let phases: Vec<Value> = Phase::ALL
        .iter()
        .map(|p| {
            let t = sim.phase_totals[p.index()];
            let avg = if t.duration_s > 0.0 {
                t.energy_j / t.duration_s / 1e3
            } else {
                0.0
            };
            json!({
                "name": p.name(),
                "avg_power_kw": avg,
                "duration_s": t.duration_s,
                "energy_kwh": t.energy_j / 3.6e6,
            })
        })
        .collect();
    // the vehicle's electrical energy (before the pack normalisation), the sum of the phases'
    let electric_kwh: f64 = sim.phase_totals.iter().map(|t| t.energy_j).sum::<f64>() / 3.6e6;
    let b = sim.battery.model();
    let plan = sim.plan();
    let cruise_battery_w = sim.cruise_power_w * sim.power_scale;
    let available_kwh = b.available_energy_j(cruise_battery_w) / 3.6e6;
    let pack = sim.topology;
    let entries: Vec<Value> = sim
        .phase_log
        .iter()
        .map(|(t, p)| json!({"t_s": t, "phase": p.name()}))
        .collect();
    let (common, _) = sim
        .log
        .common(&sim.terrain, sim.flight_time_s, b.soc(), available_kwh);
    let mut m = common.into_map();
    let kv: Vec<(&str, Value)> = vec![
        ("vehicle", json!(sim.asset.name)),
        ("phases", Value::Array(phases)),
        ("phase_entries", Value::Array(entries)),
        ("route_distance_m", json!(plan.distance_m)),
        ("distance_flown_m", json!(sim.log.distance_m())),
        ("from", json!(plan.from.ident)),
        ("to", json!(plan.to.ident)),
        ("cruise_alt_msl_m", json!(plan.cruise_alt_msl_m)),
        ("climb_airspeed_mps", json!(plan.speeds.climb_mps)),
        ("cruise_airspeed_mps", json!(plan.speeds.cruise_mps)),
        ("descent_airspeed_mps", json!(plan.speeds.descent_mps)),
        ("approach_airspeed_mps", json!(plan.speeds.approach_mps)),
        ("electric_energy_kwh", json!(electric_kwh)),
        ("max_power_kw", json!(sim.max_electric_w / 1e3)),
        ("cruise_power_kw", json!(sim.cruise_power_w / 1e3)),
        ("battery_model", json!(sim.battery_model.name())),
        (
            "battery_topology",
            json!({
                "cells_series": pack.cells_series,
                "cells_parallel": pack.cells_parallel,
                "cell_capacity_scale": pack.cell_capacity_scale,
            }),
        ),
        ("battery_capacity_ah", json!(b.capacity_ah())),
        ("power_scale", json!(sim.power_scale)),
        (
            "final_voltage_v",
            json!(sim.battery.voltage_v(sim.out.current_a)),
        ),
        ("min_voltage_v", json!(sim.min_voltage_v)),
        (
            "eod_reached",
            json!(matches!(outcome, Outcome::EnergyExhausted { .. })),
        ),
        ("final_alt_msl_m", json!(sim.state.alt_msl_m)),
    ];
    for (k, v) in kv {
        m.insert(k.into(), v);
    }
    m
}
