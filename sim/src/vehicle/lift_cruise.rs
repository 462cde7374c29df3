//! The coupled lift+cruise eVTOL (SPEC §3): airframe + nine blade-element rotors + per-rotor
//! drives (motor, speed controller, inverter, thermal network) + battery pack + FCS, all at a
//! fixed 0.0018 s step, in the airwake of a rooftop vertiport (the buildings' baked airwake
//! tables, [`env::AirwakeWind`]; the steady wind where a scene has none), with rapier3d contact
//! ([`crate::vehicle::contact`]).
//!
//! A scene may fly several fault strategies side by side from the same initial state (one
//! [`craft::Craft`] each, recorded under `strategy/<name>/…`); the step order of each is
//! documented in [`craft`]. Scenes with `[evtol.design_mission]` build the quasi-steady design
//! mission of [`crate::mission::evtol_calc`] instead.

pub mod bench;
pub mod craft;
pub mod env;
pub mod fault_study;
pub mod metrics;
pub mod models;
pub mod trim;

use crate::airframe::lift_cruise::{LiftCruiseAirframe, LiftCruiseAsset, N_ROTORS, PUSHER};
use crate::airframe::rotor::{InflowModel, Rotor, RotorOperating};
use crate::atmosphere::Atmosphere;
use crate::control::fcs::{Fcs, FcsGains, Guidance};
use crate::recorder::{BoxShape, MemoryRecorder, Recorder};
use crate::rigid_body::{MassProperties, RigidBodyState};
use crate::runner::{Outcome, Simulation, Step};
use crate::scenario::evtol::{EvtolMission, FaultStrategy};
use crate::scenario::{EventAction, LoadedScene};
use crate::time::Clock;
use crate::vehicle::contact::{AircraftShape, BuildingBox, ContactWorld, FlatGround, GroundHeight};
use craft::{Craft, Fault, Shared};
use env::{AirwakeWind, PackModel, RotorDriveModel, SteadyWind, WindField};
use nalgebra::{Rotation3, Vector3};
use std::sync::Arc;

/// The reference study's step, s.
pub const DEFAULT_DT_S: f64 = 0.0018;

#[derive(Debug, thiserror::Error)]
pub enum LiftCruiseError {
    #[error(transparent)]
    Scene(#[from] crate::scenario::SceneError),
    #[error(transparent)]
    Asset(#[from] crate::assets::AssetError),
    #[error(transparent)]
    Airframe(#[from] crate::airframe::lift_cruise::AirframeError),
    #[error("{file}: {source}")]
    Trim {
        file: String,
        source: trim::TrimError,
    },
    #[error("{file}: field `{field}`: {message}")]
    Invalid {
        file: String,
        field: String,
        message: String,
    },
    #[error("{0}")]
    Model(String),
}

impl From<crate::powertrain::lift_motor::DriveError> for LiftCruiseError {
    fn from(e: crate::powertrain::lift_motor::DriveError) -> Self {
        LiftCruiseError::Model(e.to_string())
    }
}

/// The drives and pack of one craft (the powertrain models, or test doubles in tests).
pub struct Components {
    pub drives: Vec<Box<dyn RotorDriveModel>>,
    pub pack: Box<dyn PackModel>,
    /// Initial bus voltage, V.
    pub bus_voltage_v: f64,
}

/// Makes the components for one craft: `(asset, asset file, initial rpm per rotor, scene,
/// ambient air temperature at the start point °C)`.
pub type ComponentFactory<'a> = dyn Fn(
        &LiftCruiseAsset,
        &std::path::Path,
        &[f64; N_ROTORS],
        &LoadedScene,
        f64,
    ) -> Result<Components, LiftCruiseError>
    + 'a;

/// The environment a scene is flown in.
pub struct Environment {
    pub wind: Box<dyn WindField>,
    pub ground: Arc<dyn GroundHeight>,
}

/// A built coupled lift+cruise scene.
pub struct LiftCruiseSim {
    pub airframe: LiftCruiseAirframe,
    pub crafts: Vec<Craft>,
    pub wind: Box<dyn WindField>,
    pub atmosphere: Atmosphere,
    pub buildings: Vec<BuildingBox>,
    /// The scene's terrain for the clearance metrics (none: the metrics say nothing was checked).
    terrain: crate::vehicle::terrain_view::TerrainView,
    dt_s: f64,
    duration_s: f64,
    max_time_s: f64,
    output_every: u64,
    inertia_diag: Vector3<f64>,
    station_enu: [f64; 3],
    start_enu: [f64; 3],
}

/// Load the aircraft asset of a scene.
pub fn load_asset(
    loaded: &LoadedScene,
) -> Result<(LiftCruiseAsset, std::path::PathBuf), LiftCruiseError> {
    let path = loaded.resolve(&loaded.scene.aircraft.asset);
    let asset: LiftCruiseAsset = crate::assets::load_toml(&path)?;
    Ok((asset, path))
}

/// Scene buildings as boxes in the local ENU frame.
pub fn scene_buildings(loaded: &LoadedScene, ground: &dyn GroundHeight) -> Vec<BuildingBox> {
    loaded
        .scene
        .buildings
        .iter()
        .map(|b| {
            let base = b
                .base_alt_msl_m
                .or_else(|| ground.height_msl_m(b.east_m, b.north_m))
                .unwrap_or(0.0);
            BuildingBox {
                name: b.name.clone(),
                center_enu_m: Vector3::new(b.east_m, b.north_m, base + 0.5 * b.height_m),
                half_size_m: Vector3::new(0.5 * b.length_m, 0.5 * b.width_m, 0.5 * b.height_m),
                yaw_rad: (90.0 - b.heading_deg).to_radians(),
            }
        })
        .collect()
}

/// Build the coupled scene with explicit environment and component factory (the tests' entry
/// point; [`build`] supplies the real models).
pub fn build_with(
    loaded: &LoadedScene,
    env: Environment,
    make: &ComponentFactory,
) -> Result<LiftCruiseSim, LiftCruiseError> {
    let file = loaded.path.display().to_string();
    let invalid = |field: &str, message: String| LiftCruiseError::Invalid {
        file: file.clone(),
        field: field.into(),
        message,
    };
    let scene = &loaded.scene;
    let mission: &EvtolMission = scene.evtol.as_ref().ok_or_else(|| {
        invalid(
            "evtol",
            "a lift+cruise scene needs an `[evtol]` section".into(),
        )
    })?;
    mission.validate(scene, &loaded.path)?;
    let (asset, asset_path) = load_asset(loaded)?;
    let airframe = LiftCruiseAirframe::new(asset, &asset_path.display().to_string())?;
    let a = &airframe.asset;
    let mass_kg = scene.aircraft.mass_kg.unwrap_or(a.mass.mass_kg);
    // Inertia scales with mass (same mass distribution) when the mass is overridden, as for
    // every class.
    let mass = MassProperties::new(
        a.mass.mass_kg,
        a.mass.ixx_kg_m2,
        a.mass.iyy_kg_m2,
        a.mass.izz_kg_m2,
        a.mass.ixz_kg_m2,
    )
    .scaled_to_mass(mass_kg);
    let atmosphere = Atmosphere::with_delta(scene.atmosphere.isa_delta_c);
    // faults
    let mut faults = vec![];
    for (i, e) in scene.events.iter().enumerate() {
        match &e.action {
            EventAction::MotorTorqueLimit { motor, fraction } => {
                if *motor < 1 || *motor as usize > N_ROTORS {
                    return Err(invalid(
                        &format!("events[{i}].action.motor"),
                        format!(
                            "rotor {motor} does not exist: the lift+cruise has rotors 1–8 (lift) and 9 (pusher)"
                        ),
                    ));
                }
                faults.push(Fault {
                    rotor: *motor as usize - 1,
                    fraction: *fraction,
                    at_s: e.at_s,
                });
            }
        }
    }
    faults.sort_by(|x, y| x.at_s.total_cmp(&y.at_s));
    let buildings = scene_buildings(loaded, env.ground.as_ref());
    let start = mission.start.as_ref().expect("validated");
    let hover = mission.hover.as_ref().expect("validated");
    let shape = AircraftShape {
        gear_points_body_m: a
            .gear
            .points_m
            .iter()
            .map(|p| Vector3::new(p[0], p[1], p[2]))
            .collect(),
        fuselage_half_size_m: Vector3::from(a.gear.fuselage_half_size_m),
        rotor_discs: airframe
            .installs
            .iter()
            .map(|r| {
                (
                    r.pos_body_m,
                    r.frame.axis_body,
                    if r.index as usize - 1 == PUSHER {
                        a.pusher.radius_m
                    } else {
                        a.lift_rotor.radius_m
                    },
                )
            })
            .collect(),
        stiffness_n_per_m: a.gear.stiffness_n_per_m,
        damping_n_s_per_m: a.gear.damping_n_s_per_m,
        friction_coefficient: 0.6,
        max_touchdown_speed_mps: a.gear.max_touchdown_speed_mps,
    };
    let contact = ContactWorld::new(buildings.clone(), env.ground.clone(), shape);
    // initial condition
    let (start_e, start_n, start_h, speed, climb) = if hover.start_in_hover {
        (hover.east_m, hover.north_m, hover.radar_alt_m, 0.0, 0.0)
    } else {
        (
            start.east_m,
            start.north_m,
            start.height_agl_m,
            crate::units::kt_to_mps(start.ground_speed_kt),
            crate::units::fpm_to_mps(start.climb_rate_fpm),
        )
    };
    let alt0 = contact.surface_below_msl_m(start_e, start_n) + start_h;
    let hover_alt = contact.surface_below_msl_m(hover.east_m, hover.north_m) + hover.radar_alt_m;
    let course = (hover.east_m - start.east_m).atan2(hover.north_m - start.north_m);
    let heading = start
        .heading_deg
        .map(f64::to_radians)
        .unwrap_or(if hover.start_in_hover { 0.0 } else { course });
    let mut body = RigidBodyState::zero();
    body.pos_ned_m = Vector3::new(start_n, start_e, -alt0);
    body.euler_rad = Vector3::new(0.0, 0.0, heading);
    let v_ned = Vector3::new(speed * course.cos(), speed * course.sin(), -climb);
    let body_from_ned = Rotation3::from_euler_angles(0.0, 0.0, heading).inverse();
    body.vel_body_mps = body_from_ned * v_ned;
    // wind at the CG and the hubs for the trim
    let pos_enu = [start_e, start_n, alt0];
    // Ambient at the start point (its altitude MSL: the roof, not sea level) for the default
    // component temperatures, as for every class (SPEC §2).
    let start_ambient_c = atmosphere.oat_c(alt0);
    let w_at = |p: [f64; 3]| -> Result<Vector3<f64>, LiftCruiseError> {
        let w = env.wind.wind_enu_mps(p, 0.0).ok_or_else(|| {
            invalid(
                "evtol.start",
                format!(
                    "the start point (east {:.1}, north {:.1}, {:.1} m MSL) is outside the {}",
                    p[0],
                    p[1],
                    p[2],
                    env.wind.describe()
                ),
            )
        })?;
        Ok(body_from_ned * Vector3::new(w[1], w[0], -w[2]))
    };
    let w_cg = w_at(pos_enu)?;
    let ned_from_body = body_from_ned.inverse();
    let mut hub_offsets = [Vector3::zeros(); N_ROTORS];
    for (i, inst) in airframe.installs.iter().enumerate() {
        let p = body.pos_ned_m + ned_from_body * inst.pos_body_m;
        hub_offsets[i] = w_at([p.y, p.x, -p.z])? - w_cg;
    }
    let rho = atmosphere.at(alt0).density_kg_m3;
    let v_air = body.vel_body_mps - w_cg;
    let trim = trim::trim_rotor_borne(
        &airframe,
        mass_kg,
        rho,
        v_air,
        &hub_offsets,
        "the start condition",
    )
    .map_err(|source| LiftCruiseError::Trim {
        file: file.clone(),
        source,
    })?;
    let inflow = mission.inflow.unwrap_or(InflowModel::PittPeters);
    let guidance = Guidance {
        start_ne_m: [start.north_m, start.east_m],
        station_ne_m: [hover.north_m, hover.east_m],
        approach_speed_mps: crate::units::kt_to_mps(start.ground_speed_kt),
        climb_rate_mps: crate::units::fpm_to_mps(start.climb_rate_fpm).max(0.5),
        hover_alt_msl_m: hover_alt,
        hover_radar_alt_m: hover.radar_alt_m,
        heading_rad: heading,
    };
    let fault_time = faults.first().map(|f| f.at_s);
    let duration = mission.duration_s.unwrap_or(25.0);
    let ref_time = fault_time.unwrap_or(mission.reference_time_s.unwrap_or(duration / 2.0));
    let mut crafts = vec![];
    for strategy in mission.strategies_or_default() {
        let mut rotors = vec![];
        for (i, inst) in airframe.installs.iter().enumerate() {
            let blade = if i == PUSHER {
                a.pusher.clone()
            } else {
                a.lift_rotor.clone()
            };
            let mut r = Rotor::new(blade, inflow).map_err(|e| invalid(e.field, e.message))?;
            let op = RotorOperating {
                omega_rad_s: trim.omega_rad_s[i],
                collective_rad: trim.collective_rad[i],
                hub_vel_air_body_mps: v_air - hub_offsets[i],
                rho_kg_m3: rho,
            };
            r.settle_inflow(&op, &inst.frame);
            rotors.push(r);
        }
        let mut comps = make(a, &asset_path, &trim.omega_rad_s, loaded, start_ambient_c)?;
        for (d, l) in comps.drives.iter_mut().zip(trim.loads.iter()) {
            d.preload_torque(l.torque_nm);
        }
        if comps.drives.len() != N_ROTORS {
            return Err(LiftCruiseError::Model(format!(
                "expected {N_ROTORS} drives, got {}",
                comps.drives.len()
            )));
        }
        let initial_soc = comps.pack.soc();
        let mut fcs = Fcs::new(
            FcsGains::default(),
            guidance,
            trim.lift_rotor_thrust_n,
            trim.pusher_thrust_n,
            mass_kg,
        );
        if hover.start_in_hover {
            fcs.engage_hover_hold();
        }
        let mut track = metrics::Trackers::new(ref_time, fault_time, initial_soc);
        if hover.start_in_hover {
            track.on_mode_change(0.0, fcs.mode);
        }
        let mut craft = Craft::new(
            strategy,
            body,
            mass,
            rotors,
            comps.drives,
            comps.pack,
            fcs,
            contact.clone(),
            &airframe,
            trim.collective_rad,
            faults.clone(),
            mission.collective_time_constant_s.unwrap_or(0.05),
            comps.bus_voltage_v,
            track,
        );
        craft.fault_basis = mission.fault_basis.unwrap_or_default();
        crafts.push(craft);
    }
    let dt_s = scene.sim.dt_s.unwrap_or(DEFAULT_DT_S);
    let output_hz = scene.sim.output_hz.unwrap_or(20.0);
    Ok(LiftCruiseSim {
        inertia_diag: mass.inertia_kg_m2.diagonal(),
        airframe,
        crafts,
        wind: env.wind,
        atmosphere,
        buildings,
        terrain: crate::vehicle::terrain_view::TerrainView::for_scene(loaded)
            .map_err(LiftCruiseError::Model)?,
        dt_s,
        duration_s: duration,
        max_time_s: scene.sim.max_time_s.unwrap_or(duration).min(duration),
        output_every: ((1.0 / (output_hz * dt_s)).round() as u64).max(1),
        station_enu: [hover.east_m, hover.north_m, hover_alt],
        start_enu: pos_enu,
    })
}

/// The environment of a scene from its own data: the scene's terrain (flat at 0 m MSL without
/// one), and the wind: the buildings' airwake tables (attached to their buildings, scaled and
/// turned to the scene wind: [`AirwakeWind`]) where the scene has any, else its steady wind.
pub fn scene_environment(loaded: &LoadedScene) -> Result<Environment, LiftCruiseError> {
    let ground: Arc<dyn GroundHeight> =
        match crate::vehicle::contact::SceneTerrain::for_scene(loaded).map_err(|e| {
            LiftCruiseError::Model(format!("{}: terrain: {e}", loaded.path.display()))
        })? {
            Some(t) => Arc::new(t),
            None => Arc::new(FlatGround(0.0)),
        };
    let g0 = ground.height_msl_m(0.0, 0.0).unwrap_or(0.0);
    let wakes = scene_airwakes(loaded, ground.as_ref())?;
    let wind: Box<dyn WindField> = if wakes.is_empty() {
        Box::new(SteadyWind {
            config: loaded.scene.wind,
            ground_msl_m: g0,
        })
    } else {
        Box::new(AirwakeWind { wakes })
    };
    Ok(Environment { wind, ground })
}

/// The airwake tables of the scene's buildings, loaded (validated), attached to their building
/// (base altitude from the scene or the terrain under it, as for the contact boxes) and scaled
/// to the scene wind. Errors name the scene file and `buildings[i].airwake`.
pub fn scene_airwakes(
    loaded: &LoadedScene,
    ground: &dyn GroundHeight,
) -> Result<Vec<(String, crate::airwake::AttachedAirwake)>, LiftCruiseError> {
    let mut out = vec![];
    for (i, b) in loaded.scene.buildings.iter().enumerate() {
        let Some(att) = &b.airwake else { continue };
        let bad = |message: String| LiftCruiseError::Invalid {
            file: loaded.path.display().to_string(),
            field: format!("buildings[{i}].airwake"),
            message,
        };
        let path = loaded.resolve(&att.table);
        let base = b
            .base_alt_msl_m
            .or_else(|| ground.height_msl_m(b.east_m, b.north_m))
            .unwrap_or(0.0);
        // the base table and its nested ones are read in parallel (inflating and converting
        // tens of MB is most of a lift+cruise scene's start-up)
        let paths: Vec<std::path::PathBuf> = std::iter::once(path.clone())
            .chain(att.nested.iter().map(|n| loaded.resolve(n)))
            .collect();
        let tables: Vec<_> = {
            use rayon::prelude::*;
            paths
                .par_iter()
                .map(|p| crate::airwake::AirwakeTable::load(p))
                .collect()
        };
        let mut tables = tables.into_iter();
        let table = tables
            .next()
            .expect("the base table was read")
            .map_err(|e| bad(e.to_string()))?;
        let mut nested = Vec::with_capacity(att.nested.len());
        for (k, t) in tables.enumerate() {
            let t = t.map_err(|e| LiftCruiseError::Invalid {
                file: loaded.path.display().to_string(),
                field: format!("buildings[{i}].airwake.nested[{k}]"),
                message: e.to_string(),
            })?;
            nested.push((paths[k + 1].display().to_string(), t));
        }
        let wake = crate::airwake::AttachedAirwake::new(table, b, &loaded.scene.wind)
            .map_err(|e| bad(e.to_string()))?
            .with_nested(nested, &path.display().to_string())
            .map_err(|e| bad(e.to_string()))?
            .with_base_alt_msl_m(base);
        out.push((b.name.clone(), wake));
    }
    Ok(out)
}

impl From<LiftCruiseError> for crate::vehicle::BuildError {
    fn from(e: LiftCruiseError) -> Self {
        match e {
            LiftCruiseError::Asset(a) => crate::vehicle::BuildError::Asset(a),
            LiftCruiseError::Invalid {
                file,
                field,
                message,
            } => crate::vehicle::BuildError::Scene {
                file,
                field,
                message,
            },
            other => crate::vehicle::BuildError::Other(other.to_string()),
        }
    }
}

/// Build a lift+cruise scene with the project's models (the vehicle dispatch calls this for
/// `kind = "lift_cruise"`): the design mission, or the coupled run.
pub fn build(loaded: &LoadedScene) -> Result<Box<dyn Simulation>, crate::vehicle::BuildError> {
    Ok(build_lift_cruise(loaded)?)
}

fn build_lift_cruise(loaded: &LoadedScene) -> Result<Box<dyn Simulation>, LiftCruiseError> {
    if let Some(m) = &loaded.scene.evtol
        && m.design_mission.is_some()
    {
        m.validate(&loaded.scene, &loaded.path)?;
        return Ok(Box::new(
            crate::mission::evtol_calc::DesignMissionSim::build(loaded)?,
        ));
    }
    let env = scene_environment(loaded)?;
    Ok(Box::new(build_with(loaded, env, &models::components)?))
}

impl Simulation for LiftCruiseSim {
    fn dt_s(&self) -> f64 {
        self.dt_s
    }
    fn step(&mut self, clock: &Clock) -> Step {
        let t = clock.t_s();
        let dt = self.dt_s;
        let (crafts, sh) = {
            let sh = Shared {
                airframe: &self.airframe,
                wind: self.wind.as_ref(),
                atmosphere: self.atmosphere,
                inertia_diag: self.inertia_diag,
            };
            (&mut self.crafts, sh)
        };
        for c in crafts.iter_mut() {
            c.step(&sh, t, dt);
        }
        let t_end = (clock.tick + 1) as f64 * dt;
        let all_ended = self.crafts.iter().all(|c| c.ended.is_some());
        if all_ended || t_end >= self.duration_s - 1e-9 {
            let o = self.crafts[0]
                .ended
                .clone()
                .unwrap_or(Outcome::Completed { t_s: t_end });
            return Step::End(o);
        }
        Step::Continue
    }
    fn record(&self, rec: &mut dyn Recorder) {
        for c in &self.crafts {
            c.record(rec, &self.airframe);
        }
    }
    fn take_events(&mut self) -> Vec<crate::events::Event> {
        let mut out: Vec<crate::events::Event> = self
            .crafts
            .iter_mut()
            .flat_map(|c| c.log.take_events())
            .collect();
        out.sort_by(|a, b| a.t_s.total_cmp(&b.t_s));
        out
    }
    fn record_static(&self, rec: &mut dyn Recorder) {
        if !rec.wants_geometry() {
            return;
        }
        let boxes: Vec<BoxShape> = self
            .buildings
            .iter()
            .map(|b| BoxShape {
                center_enu_m: [b.center_enu_m.x, b.center_enu_m.y, b.center_enu_m.z],
                half_size_m: [b.half_size_m.x, b.half_size_m.y, b.half_size_m.z],
                yaw_rad: b.yaw_rad,
                color_rgba: [150, 150, 160, 255],
            })
            .collect();
        if !boxes.is_empty() {
            rec.static_boxes("world/buildings", &boxes);
        }
        rec.static_points(
            "world/hover_station",
            &[self.station_enu],
            &["hover station".into()],
            [255, 200, 0, 255],
        );
        rec.static_line_strip(
            "world/planned_path",
            &[self.start_enu, self.station_enu],
            [0, 200, 255, 255],
        );
        if let Some(mut mesh) = self.wind_slice_mesh() {
            // translucent, so the roof and the approach show through it (issue 13); hide it
            // with the entity's eye in the viewer
            for c in &mut mesh.colors_rgba {
                c[3] = (u16::from(c[3]) * 110 / 255) as u8;
            }
            rec.static_mesh("world/airwake/slice", &mesh);
        }
    }
    fn metrics(
        &self,
        _series: &MemoryRecorder,
        outcome: &Outcome,
    ) -> serde_json::Map<String, serde_json::Value> {
        let mut per = serde_json::Map::new();
        let mut top = serde_json::Map::new();
        for (k, c) in self.crafts.iter().enumerate() {
            let o = c.ended.clone().unwrap_or_else(|| outcome.clone());
            let mut m = c.track.to_json(&o);
            let (common, _) = c.log.common(
                &self.terrain,
                c.track.flight_time_s,
                c.pack.soc(),
                c.pack.available_energy_kwh(),
            );
            m.extend(common.into_map());
            if k == 0 {
                top = m.clone();
                top.insert("strategy".into(), serde_json::json!(c.strategy.name()));
            }
            per.insert(c.strategy.name().into(), serde_json::Value::Object(m));
        }
        top.insert("strategies".into(), serde_json::Value::Object(per));
        top.remove("outcome");
        top
    }
    fn max_time_s(&self) -> f64 {
        self.max_time_s + self.dt_s
    }
    fn layout(&self) -> Option<crate::recorder::layout::Layout> {
        use crate::recorder::layout::{Layout, flight_layout};
        let prefixes: Vec<&str> = self.crafts.iter().map(|c| c.prefix.as_str()).collect();
        // one column per strategy, the same rows: the strategies side by side on one quantity
        let per_strategy = |title: &str, leaf: &dyn Fn(&str) -> Vec<String>| Layout::Row {
            children: prefixes
                .iter()
                .map(|p| Layout::Plot {
                    name: format!("{}: {title}", p.trim_start_matches("strategy/")),
                    series: leaf(p),
                })
                .collect(),
            shares: Vec::new(),
        };
        let rotors = |quantity: &'static str| {
            move |p: &str| -> Vec<String> {
                (1..=crate::airframe::lift_cruise::N_ROTORS)
                    .map(|n| format!("{p}/{}", quantity.replace("{n}", &n.to_string())))
                    .collect()
            }
        };
        let craft = |leaves: &'static [&'static str]| {
            move |p: &str| -> Vec<String> { leaves.iter().map(|l| format!("{p}/{l}")).collect() }
        };
        let col = |children: Vec<Layout>| Layout::Column {
            children,
            shares: Vec::new(),
        };
        Some(flight_layout(vec![
            (
                "Rotors",
                col(vec![
                    per_strategy("rotor power (kW)", &rotors("rotor/{n}/power_kw")),
                    per_strategy(
                        "winding temperature (°C)",
                        &rotors("motor/{n}/winding_temp_c"),
                    ),
                    per_strategy("motor torque (N·m)", &rotors("motor/{n}/torque_nm")),
                ]),
            ),
            (
                "Aircraft",
                col(vec![
                    per_strategy(
                        "height above roof or ground (m)",
                        &craft(&["aircraft/radar_alt_m"]),
                    ),
                    per_strategy(
                        "attitude (deg)",
                        &craft(&["aircraft/roll_deg", "aircraft/pitch_deg"]),
                    ),
                    per_strategy("heading (deg)", &craft(&["aircraft/heading_deg"])),
                    per_strategy(
                        "ground speed and climb (m/s)",
                        &craft(&["aircraft/ground_speed_mps", "aircraft/climb_rate_mps"]),
                    ),
                ]),
            ),
            (
                "Control margins",
                col(vec![
                    per_strategy("roll margin (N·m)", &craft(&["control/roll/margin_nm"])),
                    per_strategy("pitch margin (N·m)", &craft(&["control/pitch/margin_nm"])),
                    per_strategy("yaw margin (N·m)", &craft(&["control/yaw/margin_nm"])),
                ]),
            ),
            (
                "Energy",
                col(vec![
                    per_strategy("pack power (kW)", &craft(&["battery/power_kw"])),
                    per_strategy("state of charge", &craft(&["battery/soc"])),
                    per_strategy("pack voltage (V)", &craft(&["battery/voltage_v"])),
                ]),
            ),
        ]))
    }
    fn output_every_ticks(&self) -> u64 {
        self.output_every
    }
}

impl LiftCruiseSim {
    /// A horizontal slice of the wind field through the hover station for display (coloured by
    /// speed), sampled from the wind field itself.
    pub fn wind_slice_mesh(&self) -> Option<crate::recorder::Mesh> {
        let (n, half) = (24usize, 60.0);
        let z = self.station_enu[2];
        let mut m = crate::recorder::Mesh::default();
        let mut any = false;
        for j in 0..=n {
            for i in 0..=n {
                let e = self.station_enu[0] - half + 2.0 * half * i as f64 / n as f64;
                let no = self.station_enu[1] - half + 2.0 * half * j as f64 / n as f64;
                let w = self.wind.wind_enu_mps([e, no, z], 0.0);
                any |= w.is_some();
                let s = w
                    .map(|w| (w[0] * w[0] + w[1] * w[1] + w[2] * w[2]).sqrt())
                    .unwrap_or(0.0);
                let c = (s / 10.0).clamp(0.0, 1.0);
                m.positions_enu_m.push([e as f32, no as f32, z as f32]);
                m.colors_rgba.push([
                    (255.0 * c) as u8,
                    80,
                    (255.0 * (1.0 - c)) as u8,
                    if w.is_some() { 160 } else { 0 },
                ]);
            }
        }
        for j in 0..n {
            for i in 0..n {
                let a = (j * (n + 1) + i) as u32;
                let b = a + 1;
                let c = a + (n + 1) as u32;
                let d = c + 1;
                m.triangles.push([a, b, d]);
                m.triangles.push([a, d, c]);
            }
        }
        any.then_some(m)
    }
}

/// Which strategy names a scene flies (for docs and the CLI).
pub fn strategy_names(m: &EvtolMission) -> Vec<&'static str> {
    m.strategies_or_default()
        .iter()
        .map(FaultStrategy::name)
        .collect()
}
