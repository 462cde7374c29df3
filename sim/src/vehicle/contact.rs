//! Ground, rooftop and building contact for rotorcraft through rapier3d's collision pipeline
//! (broad phase + narrow phase, contact manifolds); the 6-DoF of the vehicle stays the
//! simulation's own (rapier does not integrate anything here).
//!
//! The rapier world holds parentless (fixed) colliders: one cuboid per building, a terrain
//! heightfield patch around the aircraft (resampled from the scene's terrain when the aircraft
//! has moved a quarter of the patch), and the aircraft's colliders — a small ball per skid end,
//! the fuselage box and a thin cylinder per rotor disc — moved to the aircraft's pose every tick
//! they are evaluated. The aircraft's colliders are in their own collision group (no
//! self-contacts) and enable fixed–fixed pairs; buildings and terrain never pair with each
//! other. Each evaluated tick runs `CollisionPipeline::step` and reads the contact manifolds:
//!
//! - skid balls touching a roof or the ground (penetration = −manifold distance, normal = the
//!   ball's manifold normal reversed) get a spring–damper normal force with viscous friction
//!   limited by a Coulomb coefficient, summed into a wrench about the CG: rooftop touchdown and
//!   resting (static deflection W/(n·k));
//! - a first touchdown faster than the gear's limit, or any penetration of the fuselage box or a
//!   rotor disc into a building or the terrain, ends the run as a crash naming what was hit.
//!
//! rapier/parry take glam `f32` types: positions are converted from the simulation's `f64` NED
//! state at this boundary into the scene's local ENU frame (origin at the scene origin, so `f32`
//! keeps millimetres within ±10 km). A cheap proximity test skips the pipeline when nothing is
//! within a few metres.

use crate::frames::enu_from_ned;
use crate::rigid_body::{RigidBodyState, Wrench};
use nalgebra::Vector3;
use rapier3d::parry::math::{Pose, Rot3, Vector};
use rapier3d::parry::utils::Array2;
use rapier3d::prelude::{
    ActiveCollisionTypes, BroadPhaseBvh, ColliderBuilder, ColliderHandle, ColliderSet,
    CollisionPipeline, Group, InteractionGroups, InteractionTestMode, IslandManager, NarrowPhase,
    RigidBodySet, SharedShape,
};

/// A building as a box in the local ENU frame.
#[derive(Debug, Clone)]
pub struct BuildingBox {
    pub name: String,
    pub center_enu_m: Vector3<f64>,
    pub half_size_m: Vector3<f64>,
    /// Rotation about up, rad (counter-clockwise from east).
    pub yaw_rad: f64,
}

impl BuildingBox {
    /// Is the horizontal point (east, north) inside the footprint?
    pub fn contains_en(&self, east: f64, north: f64) -> bool {
        let (dx, dy) = (east - self.center_enu_m.x, north - self.center_enu_m.y);
        let (s, c) = (-self.yaw_rad).sin_cos();
        let (lx, ly) = (c * dx - s * dy, s * dx + c * dy);
        lx.abs() <= self.half_size_m.x && ly.abs() <= self.half_size_m.y
    }
    pub fn roof_msl_m(&self) -> f64 {
        self.center_enu_m.z + self.half_size_m.z
    }
    /// Horizontal distance from a point to the footprint (0 inside), m.
    pub fn distance_en(&self, east: f64, north: f64) -> f64 {
        let (dx, dy) = (east - self.center_enu_m.x, north - self.center_enu_m.y);
        let (s, c) = (-self.yaw_rad).sin_cos();
        let (lx, ly) = (c * dx - s * dy, s * dx + c * dy);
        let ex = (lx.abs() - self.half_size_m.x).max(0.0);
        let ey = (ly.abs() - self.half_size_m.y).max(0.0);
        (ex * ex + ey * ey).sqrt()
    }
}

/// Terrain height under a point, m MSL (`None` where unknown).
pub trait GroundHeight: Send + Sync {
    fn height_msl_m(&self, east_m: f64, north_m: f64) -> Option<f64>;
}

/// Flat ground at one elevation.
#[derive(Debug, Clone, Copy)]
pub struct FlatGround(pub f64);
impl GroundHeight for FlatGround {
    fn height_msl_m(&self, _e: f64, _n: f64) -> Option<f64> {
        Some(self.0)
    }
}

/// The scene's digital elevation models (`terrain.sources`) in the local frame.
#[derive(Debug)]
pub struct SceneTerrain {
    pub terrain: crate::terrain::Terrain,
    pub frame: crate::frames::LocalFrame,
}

impl SceneTerrain {
    /// Load the scene's terrain sources (paths relative to the scene); `None` if it lists none.
    pub fn for_scene(
        loaded: &crate::scenario::LoadedScene,
    ) -> Result<Option<Self>, crate::terrain::TerrainError> {
        let src = &loaded.scene.terrain.sources;
        if src.is_empty() {
            return Ok(None);
        }
        let paths: Vec<std::path::PathBuf> = src.iter().map(|p| loaded.resolve(p)).collect();
        let terrain = crate::terrain::Terrain::load(&paths)?;
        let o = loaded.scene.origin;
        Ok(Some(Self {
            terrain,
            frame: crate::frames::LocalFrame::new(o.lat_deg, o.lon_deg),
        }))
    }
}

impl GroundHeight for SceneTerrain {
    fn height_msl_m(&self, east_m: f64, north_m: f64) -> Option<f64> {
        let (lat, lon) = self.frame.latlon_from_en(east_m, north_m);
        self.terrain.height_msl_m(lat, lon)
    }
}

/// The aircraft's contact geometry (body axes from the CG).
#[derive(Debug, Clone)]
pub struct AircraftShape {
    pub gear_points_body_m: Vec<Vector3<f64>>,
    pub fuselage_half_size_m: Vector3<f64>,
    /// (hub position, thrust axis, radius) of each rotor disc.
    pub rotor_discs: Vec<(Vector3<f64>, Vector3<f64>, f64)>,
    pub stiffness_n_per_m: f64,
    pub damping_n_s_per_m: f64,
    pub friction_coefficient: f64,
    pub max_touchdown_speed_mps: f64,
}

/// What the contact step found.
#[derive(Debug, Clone, PartialEq)]
pub enum ContactResult {
    Free,
    /// Skids on a surface: the contact wrench (body axes, about the CG) and the surface.
    Touching {
        wrench: Wrench,
        surface: String,
    },
    Crash {
        what: String,
    },
}

/// Radius of a skid-end ball, m. The ball's centre sits this far above the skid end (body −z),
/// so that its bottom is the skid end; large enough that the gear's largest deflection
/// (≈ v·√(m/4k) ≈ 0.17 m at the 3 m/s touchdown limit) never takes the centre through the
/// terrain heightfield's surface (a surface, not a solid).
const GEAR_BALL_RADIUS_M: f64 = 0.25;
/// Half thickness of a rotor-disc cylinder, m.
const DISC_HALF_THICKNESS_M: f64 = 0.05;
/// Terrain patch: cell size, m, and margin around the aircraft's reach, m.
const TERRAIN_CELL_M: f64 = 1.0;
const TERRAIN_MARGIN_M: f64 = 8.0;

/// What a world collider is (by index in `ContactWorld::world_what`).
#[derive(Debug, Clone)]
enum AircraftPart {
    Gear(usize),
    Fuselage,
    Disc(usize),
}

/// The rapier side: collider set, broad and narrow phases.
struct RapierWorld {
    bodies: RigidBodySet,
    colliders: ColliderSet,
    islands: IslandManager,
    broad: BroadPhaseBvh,
    narrow: NarrowPhase,
    pipeline: CollisionPipeline,
}

impl Clone for RapierWorld {
    fn clone(&self) -> Self {
        Self {
            bodies: self.bodies.clone(),
            colliders: self.colliders.clone(),
            islands: self.islands.clone(),
            broad: self.broad.clone(),
            narrow: self.narrow.clone(),
            // workspace only
            pipeline: CollisionPipeline::new(),
        }
    }
}

#[derive(Clone)]
pub struct ContactWorld {
    pub buildings: Vec<BuildingBox>,
    pub ground: std::sync::Arc<dyn GroundHeight>,
    pub shape: AircraftShape,
    rw: RapierWorld,
    /// Aircraft colliders and what they are.
    parts: Vec<(ColliderHandle, AircraftPart)>,
    /// Building colliders (same order as `buildings`).
    building_handles: Vec<ColliderHandle>,
    terrain: ColliderHandle,
    /// Centre of the present terrain patch (east, north), m; None before the first.
    terrain_center_en: Option<[f64; 2]>,
    terrain_half_m: f64,
    touched: bool,
    reach_m: f64,
    /// Pipeline steps run (diagnostics / benchmark).
    pub pipeline_steps: u64,
}

impl std::fmt::Debug for ContactWorld {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("ContactWorld")
            .field("buildings", &self.buildings.len())
            .field("touched", &self.touched)
            .field("pipeline_steps", &self.pipeline_steps)
            .finish()
    }
}

fn vec_f32(v: &Vector3<f64>) -> Vector {
    Vector::new(v.x as f32, v.y as f32, v.z as f32)
}

fn vec_f64(v: Vector) -> Vector3<f64> {
    Vector3::new(v.x as f64, v.y as f64, v.z as f64)
}

const AIRCRAFT_GROUP: Group = Group::GROUP_1;
const WORLD_GROUP: Group = Group::GROUP_2;

impl ContactWorld {
    pub fn new(
        buildings: Vec<BuildingBox>,
        ground: std::sync::Arc<dyn GroundHeight>,
        shape: AircraftShape,
    ) -> Self {
        let mut rw = RapierWorld {
            bodies: RigidBodySet::new(),
            colliders: ColliderSet::new(),
            islands: IslandManager::new(),
            broad: BroadPhaseBvh::new(),
            narrow: NarrowPhase::new(),
            pipeline: CollisionPipeline::new(),
        };
        let world_groups =
            InteractionGroups::new(WORLD_GROUP, AIRCRAFT_GROUP, InteractionTestMode::And);
        let ac_groups =
            InteractionGroups::new(AIRCRAFT_GROUP, WORLD_GROUP, InteractionTestMode::And);
        let building_handles = buildings
            .iter()
            .map(|b| {
                let pose = Pose::from_parts(
                    vec_f32(&b.center_enu_m),
                    Rot3::from_rotation_z(b.yaw_rad as f32),
                );
                let h = &b.half_size_m;
                rw.colliders.insert(
                    ColliderBuilder::cuboid(h.x as f32, h.y as f32, h.z as f32)
                        .position(pose)
                        .collision_groups(world_groups),
                )
            })
            .collect();
        let mut reach: f64 = shape.fuselage_half_size_m.norm();
        for p in &shape.gear_points_body_m {
            reach = reach.max(p.norm() + GEAR_BALL_RADIUS_M);
        }
        for (p, _, r) in &shape.rotor_discs {
            reach = reach.max(p.norm() + r);
        }
        // terrain patch (placed and sampled on first use), far away until then
        let terrain_half_m = reach + TERRAIN_MARGIN_M;
        let terrain = rw.colliders.insert(
            ColliderBuilder::heightfield(Array2::zeros(2, 2), Vector::new(1.0, 1.0, 1.0))
                .translation(Vector::new(0.0, 0.0, -1.0e6))
                .collision_groups(world_groups),
        );
        let ac = |b: ColliderBuilder| {
            b.collision_groups(ac_groups)
                .active_collision_types(ActiveCollisionTypes::all())
                .translation(Vector::new(0.0, 0.0, -2.0e6))
        };
        let mut parts = vec![];
        for i in 0..shape.gear_points_body_m.len() {
            let h = rw
                .colliders
                .insert(ac(ColliderBuilder::ball(GEAR_BALL_RADIUS_M as f32)));
            parts.push((h, AircraftPart::Gear(i)));
        }
        let f = &shape.fuselage_half_size_m;
        let h = rw.colliders.insert(ac(ColliderBuilder::cuboid(
            f.x as f32, f.y as f32, f.z as f32,
        )));
        parts.push((h, AircraftPart::Fuselage));
        for (k, (_, _, r)) in shape.rotor_discs.iter().enumerate() {
            let h = rw.colliders.insert(ac(ColliderBuilder::cylinder(
                DISC_HALF_THICKNESS_M as f32,
                *r as f32,
            )));
            parts.push((h, AircraftPart::Disc(k)));
        }
        Self {
            buildings,
            ground,
            shape,
            rw,
            parts,
            building_handles,
            terrain,
            terrain_center_en: None,
            terrain_half_m,
            touched: false,
            reach_m: reach,
            pipeline_steps: 0,
        }
    }

    /// Height of the highest surface (roof or terrain) under a point, m MSL.
    pub fn surface_below_msl_m(&self, east: f64, north: f64) -> f64 {
        let mut h = self.ground.height_msl_m(east, north).unwrap_or(0.0);
        for b in &self.buildings {
            if b.contains_en(east, north) {
                h = h.max(b.roof_msl_m());
            }
        }
        h
    }

    /// Resample the terrain heightfield patch around (east, north) if the aircraft has moved
    /// a quarter of the patch from its centre. The patch is a parry heightfield (heights along
    /// its local y) turned +90° about east so that local y is up, local z south.
    fn update_terrain_patch(&mut self, east: f64, north: f64) {
        if let Some(c) = self.terrain_center_en
            && (c[0] - east).abs() < 0.25 * self.terrain_half_m
            && (c[1] - north).abs() < 0.25 * self.terrain_half_m
        {
            return;
        }
        let n = ((2.0 * self.terrain_half_m / TERRAIN_CELL_M).ceil() as usize).max(1) + 1;
        let size = (n - 1) as f64 * TERRAIN_CELL_M;
        let base = self.ground.height_msl_m(east, north).unwrap_or(0.0);
        // rows i along local z = −north, columns j along local x = east
        let mut data = vec![0f32; n * n];
        for i in 0..n {
            let z = -0.5 * size + i as f64 * TERRAIN_CELL_M;
            for j in 0..n {
                let x = -0.5 * size + j as f64 * TERRAIN_CELL_M;
                let h = self.ground.height_msl_m(east + x, north - z).unwrap_or(0.0);
                // Array2 is column-major (nalgebra layout)
                data[i + j * n] = (h - base) as f32;
            }
        }
        let shape = SharedShape::heightfield(
            Array2::new(n, n, data),
            Vector::new(size as f32, 1.0, size as f32),
        );
        let pose = Pose::from_parts(
            Vector::new(east as f32, north as f32, base as f32),
            Rot3::from_rotation_x(std::f32::consts::FRAC_PI_2),
        );
        let co = &mut self.rw.colliders[self.terrain];
        co.set_shape(shape);
        co.set_position(pose);
        self.terrain_center_en = Some([east, north]);
    }

    /// What a world collider is, for messages.
    fn world_name(&self, h: ColliderHandle) -> String {
        if h == self.terrain {
            return "the ground".into();
        }
        match self.building_handles.iter().position(|b| *b == h) {
            Some(i) => format!("building `{}`", self.buildings[i].name),
            None => "an obstacle".into(),
        }
    }

    /// Contact forces or a crash for the present state (NED, body velocity inertial).
    pub fn evaluate(&mut self, x: &RigidBodyState) -> ContactResult {
        let pos_enu = enu_from_ned(&x.pos_ned_m);
        let margin = 2.0;
        // proximity: any building within reach, or the ground/roof below within reach
        let below = self.surface_below_msl_m(pos_enu.x, pos_enu.y);
        let near_building = self.buildings.iter().any(|b| {
            b.distance_en(pos_enu.x, pos_enu.y) < self.reach_m + margin
                && pos_enu.z < b.roof_msl_m() + self.reach_m + margin
        });
        let g_below = self
            .ground
            .height_msl_m(pos_enu.x, pos_enu.y)
            .unwrap_or(0.0);
        let near_terrain = pos_enu.z - g_below < self.reach_m + margin;
        let near_ground = pos_enu.z - below < self.reach_m + margin;
        if !near_building && !near_ground && !near_terrain {
            return ContactResult::Free;
        }
        if near_terrain {
            self.update_terrain_patch(pos_enu.x, pos_enu.y);
        }
        let ned_from_body = x.ned_from_body();
        let to_enu = |p_body: &Vector3<f64>| enu_from_ned(&(x.pos_ned_m + ned_from_body * p_body));
        // enu_from_body = enu_from_ned · ned_from_body
        let enu_from_body = {
            let e = nalgebra::Matrix3::new(0.0, 1.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, -1.0)
                * ned_from_body.matrix();
            nalgebra::UnitQuaternion::from_rotation_matrix(
                &nalgebra::Rotation3::from_matrix_unchecked(e),
            )
        };
        let q_enu = Rot3::from_xyzw(
            enu_from_body.i as f32,
            enu_from_body.j as f32,
            enu_from_body.k as f32,
            enu_from_body.w as f32,
        );
        // move the aircraft's colliders to the present pose
        for (h, part) in &self.parts {
            let pose = match part {
                AircraftPart::Gear(i) => {
                    let c = self.shape.gear_points_body_m[*i]
                        - Vector3::new(0.0, 0.0, GEAR_BALL_RADIUS_M);
                    Pose::from_translation(vec_f32(&to_enu(&c)))
                }
                AircraftPart::Fuselage => Pose::from_parts(vec_f32(&pos_enu), q_enu),
                AircraftPart::Disc(k) => {
                    let (hub, axis, _) = &self.shape.rotor_discs[*k];
                    let a_enu = enu_from_ned(&(ned_from_body * axis)).normalize();
                    Pose::from_parts(
                        vec_f32(&to_enu(hub)),
                        Rot3::from_rotation_arc(Vector::Y, vec_f32(&a_enu)),
                    )
                }
            };
            self.rw.colliders[*h].set_position(pose);
        }
        let rw = &mut self.rw;
        rw.pipeline.step(
            0.0,
            &mut rw.islands,
            &mut rw.broad,
            &mut rw.narrow,
            &mut rw.bodies,
            &mut rw.colliders,
            &(),
            &(),
        );
        self.pipeline_steps += 1;
        // --- read the manifolds ---
        let mut w = Wrench::default();
        let mut surface = String::new();
        let body_from_ned = ned_from_body.inverse();
        let mut max_sink: f64 = 0.0;
        for (h, part) in &self.parts {
            // deepest contact of this part: (depth, outward surface normal ENU, what)
            let mut hit: Option<(f64, Vector, ColliderHandle)> = None;
            for pair in self.rw.narrow.contact_pairs_with(*h) {
                let Some(rc) = pair.rigid() else {
                    continue;
                };
                let (other, mine_is_1) = if pair.collider1 == *h {
                    (pair.collider2, true)
                } else {
                    (pair.collider1, false)
                };
                for m in &rc.manifolds {
                    let n_local = if mine_is_1 { m.local_n1 } else { m.local_n2 };
                    for p in &m.points {
                        let depth = -(p.dist as f64);
                        if depth > 0.0 && hit.as_ref().is_none_or(|x| depth > x.0) {
                            hit = Some((depth, n_local, other));
                        }
                    }
                }
            }
            let Some((depth, n_local, other)) = hit else {
                continue;
            };
            match part {
                AircraftPart::Fuselage => {
                    return ContactResult::Crash {
                        what: format!("fuselage hit {}", self.world_name(other)),
                    };
                }
                AircraftPart::Disc(k) => {
                    return ContactResult::Crash {
                        what: if other == self.terrain {
                            format!("rotor {} struck the ground", k + 1)
                        } else {
                            format!("rotor {} struck {}", k + 1, self.world_name(other))
                        },
                    };
                }
                AircraftPart::Gear(i) => {
                    // the ball's pose has no rotation: its local normal is the world normal,
                    // pointing from the ball into the surface
                    let n = -vec_f64(n_local).normalize();
                    let pb = &self.shape.gear_points_body_m[*i];
                    let v_ned = ned_from_body * (x.vel_body_mps + x.omega_body_rad_s.cross(pb));
                    let v_enu = enu_from_ned(&v_ned);
                    let vn = v_enu.dot(&n);
                    max_sink = max_sink.max(-vn);
                    let fn_mag = (self.shape.stiffness_n_per_m * depth
                        - self.shape.damping_n_s_per_m * vn)
                        .max(0.0);
                    let vt = v_enu - n * vn;
                    let mut ft = -vt * self.shape.damping_n_s_per_m;
                    let ft_max = self.shape.friction_coefficient * fn_mag;
                    if ft.norm() > ft_max {
                        ft *= ft_max / ft.norm();
                    }
                    let f_enu = n * fn_mag + ft;
                    let f_ned = Vector3::new(f_enu.y, f_enu.x, -f_enu.z);
                    let f_body = body_from_ned * f_ned;
                    w.force_body_n += f_body;
                    w.moment_body_nm += pb.cross(&f_body);
                    surface = if other == self.terrain {
                        "ground".into()
                    } else {
                        match self.building_handles.iter().position(|b| *b == other) {
                            Some(k) => format!("roof of `{}`", self.buildings[k].name),
                            None => "obstacle".into(),
                        }
                    };
                }
            }
        }
        if surface.is_empty() {
            return ContactResult::Free;
        }
        if !self.touched {
            self.touched = true;
            if max_sink > self.shape.max_touchdown_speed_mps {
                return ContactResult::Crash {
                    what: format!(
                        "hard landing on the {surface}: {max_sink:.1} m/s sink rate > {:.1} m/s",
                        self.shape.max_touchdown_speed_mps
                    ),
                };
            }
        }
        ContactResult::Touching { wrench: w, surface }
    }
}

#[cfg(test)]
mod tests;
