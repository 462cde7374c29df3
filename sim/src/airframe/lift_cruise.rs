//! The lift+cruise airframe (SPEC §3): eight lift rotors on fore and aft pylons, a pusher, a wing,
//! a fuselage (flat-plate drag), horizontal and vertical tails, and where each rotor sits.
//!
//! Body axes: x forward, y right, z down, origin at the centre of gravity. Rotor numbering
//! (1-based, as in the vehicle description): 1–4 on the leading-edge pylons from left outboard
//! to right outboard, 5–8 on the trailing-edge pylons in the same order, 9 the pusher. Rotor 1 is
//! the left outboard leading-edge rotor; rotor 8 the right outboard trailing-edge rotor, its
//! diagonal mirror, turning the other way. The data come from the asset file
//! (`assets/aircraft/lift_cruise.toml`), every number sourced there.
//!
//! This module computes the wing, tail, fuselage and control-surface loads; the rotors are
//! [`crate::airframe::rotor::Rotor`]s placed by [`RotorInstall`] and evaluated by the vehicle
//! with the wind sampled at each hub.

use crate::airframe::rotor::{RotorFrame, RotorParams};
use crate::rigid_body::Wrench;
use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

/// Number of rotors: 8 lift + 1 pusher.
pub const N_ROTORS: usize = 9;
/// Number of lift rotors.
pub const N_LIFT: usize = 8;
/// Index (0-based) of the pusher.
pub const PUSHER: usize = 8;

/// The whole aircraft asset (`kind = "lift_cruise"`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LiftCruiseAsset {
    pub kind: String,
    pub name: String,
    /// Drive (motor + inverter + thermal) parameters, relative to this file.
    pub drives: String,
    /// Battery pack parameters, relative to this file (optional: the drives file may hold it).
    #[serde(default)]
    pub pack: Option<String>,
    pub mass: MassData,
    pub lift_rotor: RotorParams,
    pub pusher: RotorParams,
    /// Exactly nine installations, rotors 1–9 in order.
    pub rotors: Vec<RotorInstallSpec>,
    pub wing: WingData,
    pub htail: TailData,
    pub vtail: TailData,
    pub fuselage: FuselageData,
    /// Parasite drag build-up in forward flight of everything but the wing's and the tails' own
    /// profile drag (which their `cd0` carry): one named entry per component, with how it was
    /// derived. The airframe sums them into one flat plate at the CG.
    pub drag: Vec<DragComponent>,
    pub controls: ControlSurfaceData,
    pub gear: GearData,
    pub mission: MissionData,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MassData {
    pub mass_kg: f64,
    pub ixx_kg_m2: f64,
    pub iyy_kg_m2: f64,
    pub izz_kg_m2: f64,
    #[serde(default)]
    pub ixz_kg_m2: f64,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum RotorKind {
    Lift,
    Pusher,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RotorInstallSpec {
    pub index: u32,
    pub kind: RotorKind,
    /// Hub position from the CG, body axes, m.
    pub x_m: f64,
    pub y_m: f64,
    pub z_m: f64,
    /// Lift rotors: lateral cant of the thrust axis from vertical, deg (positive tilts thrust to +y).
    #[serde(default)]
    pub cant_deg: f64,
    /// +1: turns counter-clockwise seen from the thrust side (right-handed about the thrust
    /// axis); −1 clockwise.
    pub spin: i8,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WingData {
    pub area_m2: f64,
    pub span_m: f64,
    /// Aerodynamic centre from the CG, m.
    pub x_m: f64,
    pub z_m: f64,
    pub incidence_deg: f64,
    pub cl0: f64,
    pub cl_alpha_per_rad: f64,
    pub cl_max: f64,
    pub cd0: f64,
    /// How `cd0` was derived (shown in the drag build-up of the validation report).
    #[serde(default)]
    pub cd0_source: String,
    pub oswald: f64,
    /// How `oswald` was derived.
    #[serde(default)]
    pub oswald_source: String,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TailData {
    pub area_m2: f64,
    pub x_m: f64,
    pub z_m: f64,
    #[serde(default)]
    pub incidence_deg: f64,
    pub cl_alpha_per_rad: f64,
    pub cl_max: f64,
    pub cd0: f64,
    /// How `cd0` was derived.
    #[serde(default)]
    pub cd0_source: String,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FuselageData {
    /// Side and vertical flat-plate areas of the fuselage and booms, m² (the forward-flight
    /// parasite drag is the `[[drag]]` build-up).
    pub side_flat_plate_m2: f64,
    pub vertical_flat_plate_m2: f64,
}

/// One component of the forward-flight parasite drag build-up.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DragComponent {
    pub name: String,
    /// Equivalent flat-plate area D/q, m².
    pub flat_plate_m2: f64,
    /// How the value was obtained (citation, or the derivation with its inputs).
    pub source: String,
}

/// Drag of an equivalent flat plate `f` (m²) at density `rho` and speed `v`: `½ρV²·f`, N.
pub fn flat_plate_drag_n(flat_plate_m2: f64, rho_kg_m3: f64, speed_mps: f64) -> f64 {
    0.5 * rho_kg_m3 * speed_mps * speed_mps * flat_plate_m2
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ControlSurfaceData {
    /// Tail lift-coefficient change per rad of elevator / rudder.
    pub elevator_cl_per_rad: f64,
    pub rudder_cl_per_rad: f64,
    /// Wing rolling-moment coefficient per rad of aileron (about the CG, on q·S·b).
    pub aileron_cl_roll_per_rad: f64,
    pub max_deflection_deg: f64,
    /// Surfaces have no effect below this equivalent airspeed, kt …
    pub ineffective_below_keas: f64,
    /// … and full effect above this one (linear blend between).
    pub full_above_keas: f64,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GearData {
    /// Skid contact points from the CG, body axes, m ([x, y, z] each).
    pub points_m: Vec<[f64; 3]>,
    /// Contact stiffness per point, N/m, and damping per point, N·s/m.
    pub stiffness_n_per_m: f64,
    pub damping_n_s_per_m: f64,
    /// Touchdown faster than this (vertical) is a crash, m/s.
    pub max_touchdown_speed_mps: f64,
    /// Half-sizes of the fuselage box for collision checks, m.
    pub fuselage_half_size_m: [f64; 3],
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MissionData {
    /// Equivalent airspeed at and above which the lift rotors are stopped (wing-borne), kt.
    pub wingborne_above_keas: f64,
    /// Electrical drive efficiency (motor × inverter) used by the mission calculator.
    pub drive_efficiency: f64,
    /// Usable specific energy of the battery pack for sizing, Wh/kg.
    pub pack_specific_energy_wh_per_kg: f64,
    /// Usable fraction of the pack energy (SOC window, end-of-life margin).
    pub pack_usable_fraction: f64,
    /// Reserve: minutes of cruise at the reserve speed.
    pub reserve_cruise_min: f64,
    /// Installed pack mass of the reference vehicle, kg.
    pub reference_pack_mass_kg: f64,
}

/// A rotor placed on the airframe.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RotorInstall {
    pub index: u32,
    pub kind: RotorKind,
    pub pos_body_m: Vector3<f64>,
    pub frame: RotorFrame,
}

#[derive(Debug, thiserror::Error, PartialEq)]
#[error("{file}: field `{field}`: {message}")]
pub struct AirframeError {
    pub file: String,
    pub field: String,
    pub message: String,
}

/// Control-surface deflections, rad (positive: trailing edge down / rudder left → nose left…
/// sign conventions below).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct SurfaceDeflections {
    /// Elevator, positive trailing edge down (nose-down moment).
    pub elevator_rad: f64,
    /// Aileron, positive → positive (right-wing-down) rolling moment.
    pub aileron_rad: f64,
    /// Rudder, positive → positive (nose-right) yawing moment.
    pub rudder_rad: f64,
}

/// Air relative to each aerodynamic surface (body axes, velocity of the surface relative to
/// the air, m/s) and the air density.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AirframeAir {
    pub vel_air_body_mps: Vector3<f64>,
    pub omega_body_rad_s: Vector3<f64>,
    pub rho_kg_m3: f64,
}

/// The lift+cruise airframe without its rotors' aerodynamics.
#[derive(Debug, Clone)]
pub struct LiftCruiseAirframe {
    pub asset: LiftCruiseAsset,
    pub installs: Vec<RotorInstall>,
}

impl LiftCruiseAirframe {
    pub fn new(asset: LiftCruiseAsset, file: &str) -> Result<Self, AirframeError> {
        let err = |field: String, message: String| AirframeError {
            file: file.to_owned(),
            field,
            message,
        };
        if asset.kind != "lift_cruise" {
            return Err(err(
                "kind".into(),
                format!("expected `lift_cruise`, got `{}`", asset.kind),
            ));
        }
        asset
            .lift_rotor
            .validate()
            .map_err(|e| err(format!("lift_rotor.{}", e.field), e.message))?;
        asset
            .pusher
            .validate()
            .map_err(|e| err(format!("pusher.{}", e.field), e.message))?;
        for (name, rpm) in [
            ("lift_rotor.rpm", asset.lift_rotor.rpm),
            ("pusher.rpm", asset.pusher.rpm),
        ] {
            if !(rpm.is_finite() && rpm > 0.0) {
                return Err(err(name.into(), format!("must be positive, got {rpm}")));
            }
        }
        let m = &asset.mass;
        for (name, v) in [
            ("mass.mass_kg", m.mass_kg),
            ("mass.ixx_kg_m2", m.ixx_kg_m2),
            ("mass.iyy_kg_m2", m.iyy_kg_m2),
            ("mass.izz_kg_m2", m.izz_kg_m2),
            ("wing.area_m2", asset.wing.area_m2),
            ("wing.span_m", asset.wing.span_m),
            ("wing.oswald", asset.wing.oswald),
            ("mission.drive_efficiency", asset.mission.drive_efficiency),
            (
                "mission.pack_specific_energy_wh_per_kg",
                asset.mission.pack_specific_energy_wh_per_kg,
            ),
            (
                "mission.pack_usable_fraction",
                asset.mission.pack_usable_fraction,
            ),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return Err(err(
                    name.into(),
                    format!("must be a positive number, got {v}"),
                ));
            }
        }
        if asset.drag.is_empty() {
            return Err(err(
                "drag".into(),
                "list the parasite drag build-up as [[drag]] entries (at least the fuselage)"
                    .into(),
            ));
        }
        for (i, d) in asset.drag.iter().enumerate() {
            if d.name.trim().is_empty() {
                return Err(err(format!("drag[{i}].name"), "must not be empty".into()));
            }
            if asset.drag[..i].iter().any(|o| o.name == d.name) {
                return Err(err(
                    format!("drag[{i}].name"),
                    format!("`{}` is listed twice", d.name),
                ));
            }
            if !(d.flat_plate_m2.is_finite() && d.flat_plate_m2 >= 0.0) {
                return Err(err(
                    format!("drag[{i}].flat_plate_m2"),
                    format!("must be a number ≥ 0, got {}", d.flat_plate_m2),
                ));
            }
            if d.source.trim().is_empty() {
                return Err(err(
                    format!("drag[{i}].source"),
                    format!("say how `{}` was derived", d.name),
                ));
            }
        }
        if asset.rotors.len() != N_ROTORS {
            return Err(err(
                "rotors".into(),
                format!(
                    "the lift+cruise has {N_ROTORS} rotors (8 lift + pusher); the file lists {}",
                    asset.rotors.len()
                ),
            ));
        }
        let mut installs = Vec::with_capacity(N_ROTORS);
        for (i, r) in asset.rotors.iter().enumerate() {
            let f = |n: &str| format!("rotors[{i}].{n}");
            if r.index as usize != i + 1 {
                return Err(err(
                    f("index"),
                    format!(
                        "rotors must be listed 1…9 in order; found {} at position {}",
                        r.index,
                        i + 1
                    ),
                ));
            }
            let want = if i < N_LIFT {
                RotorKind::Lift
            } else {
                RotorKind::Pusher
            };
            if r.kind != want {
                return Err(err(
                    f("kind"),
                    "rotors 1–8 are lift rotors and 9 the pusher".into(),
                ));
            }
            if r.spin != 1 && r.spin != -1 {
                return Err(err(f("spin"), format!("must be +1 or −1, got {}", r.spin)));
            }
            if !r.cant_deg.is_finite() || r.cant_deg.abs() > 30.0 {
                return Err(err(
                    f("cant_deg"),
                    format!("{} is outside ±30°", r.cant_deg),
                ));
            }
            let axis = match r.kind {
                RotorKind::Lift => {
                    let c = r.cant_deg.to_radians();
                    Vector3::new(0.0, c.sin(), -c.cos())
                }
                RotorKind::Pusher => Vector3::new(1.0, 0.0, 0.0),
            };
            installs.push(RotorInstall {
                index: r.index,
                kind: r.kind,
                pos_body_m: Vector3::new(r.x_m, r.y_m, r.z_m),
                frame: RotorFrame {
                    axis_body: axis,
                    spin: r.spin as f64,
                },
            });
        }
        Ok(Self { asset, installs })
    }

    /// Control-surface effectiveness 0…1 from the equivalent airspeed (SPEC §3: the surfaces are
    /// ineffective below ≈ 40 kt EAS).
    pub fn surface_effectiveness(&self, eas_mps: f64) -> f64 {
        let c = &self.asset.controls;
        let lo = crate::units::kt_to_mps(c.ineffective_below_keas);
        let hi = crate::units::kt_to_mps(c.full_above_keas);
        ((eas_mps - lo) / (hi - lo).max(1e-6)).clamp(0.0, 1.0)
    }

    /// Wing, tails, fuselage and control-surface loads about the CG. `air.vel_air_body_mps` is
    /// the velocity of the CG relative to the local air.
    pub fn aero_wrench(&self, air: &AirframeAir, defl: &SurfaceDeflections) -> Wrench {
        let a = &self.asset;
        let rho = air.rho_kg_m3;
        let mut w = Wrench::default();
        let sigma = rho / crate::atmosphere::RHO0_KG_M3;
        let eas = air.vel_air_body_mps.norm() * sigma.sqrt();
        let eff = self.surface_effectiveness(eas);
        let max_d = a.controls.max_deflection_deg.to_radians();
        let de = defl.elevator_rad.clamp(-max_d, max_d) * eff;
        let da = defl.aileron_rad.clamp(-max_d, max_d) * eff;
        let dr = defl.rudder_rad.clamp(-max_d, max_d) * eff;

        let vel_at = |p: &Vector3<f64>| air.vel_air_body_mps + air.omega_body_rad_s.cross(p);
        // wing
        let ar = a.wing.span_m * a.wing.span_m / a.wing.area_m2;
        let pw = Vector3::new(a.wing.x_m, 0.0, a.wing.z_m);
        let vw = vel_at(&pw);
        let (fw, q_w) = lifting_surface_xz(
            &vw,
            rho,
            a.wing.area_m2,
            a.wing.incidence_deg.to_radians(),
            a.wing.cl0,
            a.wing.cl_alpha_per_rad,
            a.wing.cl_max,
            a.wing.cd0,
            1.0 / (std::f64::consts::PI * ar * a.wing.oswald),
            0.0,
        );
        w.force_body_n += fw;
        w.moment_body_nm += pw.cross(&fw);
        // ailerons: rolling moment on q·S·b
        w.moment_body_nm.x +=
            q_w * a.wing.area_m2 * a.wing.span_m * a.controls.aileron_cl_roll_per_rad * da;
        // horizontal tail (elevator positive trailing-edge down adds tail lift → nose down)
        let ph = Vector3::new(a.htail.x_m, 0.0, a.htail.z_m);
        let vh = vel_at(&ph);
        let (fh, _) = lifting_surface_xz(
            &vh,
            rho,
            a.htail.area_m2,
            a.htail.incidence_deg.to_radians(),
            0.0,
            a.htail.cl_alpha_per_rad,
            a.htail.cl_max,
            a.htail.cd0,
            0.0,
            a.controls.elevator_cl_per_rad * de,
        );
        w.force_body_n += fh;
        w.moment_body_nm += ph.cross(&fh);
        // vertical tail: a lifting surface in the x–y plane
        let pv = Vector3::new(a.vtail.x_m, 0.0, a.vtail.z_m);
        let vv = vel_at(&pv);
        // treat (u, v) like (u, w) of a horizontal surface: side force along −y for positive v;
        // rudder positive gives side force −y at the tail → nose right (x_tail < 0)
        let (fv_xz, _) = lifting_surface_xz(
            &Vector3::new(vv.x, 0.0, vv.y),
            rho,
            a.vtail.area_m2,
            0.0,
            0.0,
            a.vtail.cl_alpha_per_rad,
            a.vtail.cl_max,
            a.vtail.cd0,
            0.0,
            -a.controls.rudder_cl_per_rad * dr,
        );
        let fv = Vector3::new(fv_xz.x, fv_xz.z, 0.0);
        w.force_body_n += fv;
        w.moment_body_nm += pv.cross(&fv);
        // fuselage, booms and the rest (the drag build-up): anisotropic flat plate at the CG
        let v = air.vel_air_body_mps;
        let f = &a.fuselage;
        let half_rho = 0.5 * rho;
        w.force_body_n += Vector3::new(
            -half_rho * self.body_flat_plate_m2() * v.x * v.x.abs(),
            -half_rho * f.side_flat_plate_m2 * v.y * v.y.abs(),
            -half_rho * f.vertical_flat_plate_m2 * v.z * v.z.abs(),
        );
        w
    }

    /// Parasite drag area in forward flight of everything but the wing's and tails' own
    /// profile drag: the sum of the `[[drag]]` build-up, m².
    pub fn body_flat_plate_m2(&self) -> f64 {
        self.asset.drag.iter().map(|d| d.flat_plate_m2).sum()
    }

    /// The whole parasite build-up: the wing's and the tails' profile drag (`cd0·S`) and the
    /// `[[drag]]` components, as (name, D/q m², source).
    pub fn parasite_build_up(&self) -> Vec<(String, f64, String)> {
        let a = &self.asset;
        let mut out = vec![
            (
                "wing profile (wing.cd0 × S)".to_owned(),
                a.wing.cd0 * a.wing.area_m2,
                a.wing.cd0_source.clone(),
            ),
            (
                "horizontal tail profile (htail.cd0 × S)".to_owned(),
                a.htail.cd0 * a.htail.area_m2,
                a.htail.cd0_source.clone(),
            ),
            (
                "vertical tail profile (vtail.cd0 × S)".to_owned(),
                a.vtail.cd0 * a.vtail.area_m2,
                a.vtail.cd0_source.clone(),
            ),
        ];
        out.extend(
            a.drag
                .iter()
                .map(|d| (d.name.clone(), d.flat_plate_m2, d.source.clone())),
        );
        out
    }

    /// Total parasite D/q in forward flight (wing and tail profile + build-up), m².
    pub fn parasite_flat_plate_m2(&self) -> f64 {
        self.parasite_build_up().iter().map(|c| c.1).sum()
    }

    /// Induced drag of the wing at lift `lift_n` and dynamic pressure `q_pa` (Oswald `e`):
    /// `D_i = L²/(q·π·b²·e)`, N.
    pub fn induced_drag_n(&self, lift_n: f64, q_pa: f64) -> f64 {
        let w = &self.asset.wing;
        lift_n * lift_n / (q_pa * std::f64::consts::PI * w.span_m * w.span_m * w.oswald)
    }
}

/// Force of a lifting surface whose span is along body y, for the air velocity `v` of the
/// surface (components x and z used), with an attached-flow linear lift curve up to `cl_max`
/// and a flat-plate model beyond stall (`CL = sin 2α`, `CD = cd0 + 1.8·sin²α`), so it also
/// gives the vertical drag of the wing in hover. Returns the force (body) and the dynamic
/// pressure.
#[allow(clippy::too_many_arguments)]
pub fn lifting_surface_xz(
    v: &Vector3<f64>,
    rho: f64,
    area_m2: f64,
    incidence_rad: f64,
    cl0: f64,
    cl_alpha: f64,
    cl_max: f64,
    cd0: f64,
    k_induced: f64,
    delta_cl: f64,
) -> (Vector3<f64>, f64) {
    let vxz2 = v.x * v.x + v.z * v.z;
    if vxz2 < 1e-6 {
        return (Vector3::zeros(), 0.0);
    }
    let q = 0.5 * rho * vxz2;
    let alpha = v.z.atan2(v.x) + incidence_rad;
    // attached flow only for |α| < 90° and |CL| within its limit
    let cl_lin = cl0 + cl_alpha * alpha + delta_cl;
    let (cl, cd) = if alpha.abs() < std::f64::consts::FRAC_PI_2 && cl_lin.abs() <= cl_max {
        (cl_lin, cd0 + k_induced * cl_lin * cl_lin)
    } else {
        let s = alpha.sin();
        ((2.0 * alpha).sin() + 0.5 * delta_cl, cd0 + 1.8 * s * s)
    };
    let vmag = vxz2.sqrt();
    let (ux, uz) = (v.x / vmag, v.z / vmag);
    // drag along −v̂, lift perpendicular (rotated so that it is −z for flow from ahead)
    let lift_dir = Vector3::new(uz, 0.0, -ux);
    let drag_dir = Vector3::new(-ux, 0.0, -uz);
    ((lift_dir * cl + drag_dir * cd) * (q * area_m2), q)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A flat plate at 90° has no lift and a drag of 1.8·q·S (Hoerner 1965, normal flat plate
    /// CD ≈ 1.2–2.0); in attached flow the lift is q·S·(CL0 + a·α).
    #[test]
    fn lifting_surface_limits() {
        let (f, q) = lifting_surface_xz(
            &Vector3::new(0.0, 0.0, -10.0),
            1.225,
            2.0,
            0.0,
            0.0,
            5.0,
            1.4,
            0.01,
            0.0,
            0.0,
        );
        assert!((q - 61.25).abs() < 1e-9);
        assert!(f.x.abs() < 1e-9);
        assert!((f.z - (0.01 + 1.8) * q * 2.0).abs() < 1e-6, "{f:?}");
        let v = Vector3::new(40.0, 0.0, 40.0 * 0.05f64.tan());
        let (f, q) = lifting_surface_xz(&v, 1.225, 10.0, 0.0, 0.2, 5.0, 1.4, 0.0, 0.0, 0.0);
        let cl = 0.2 + 5.0 * 0.05;
        let lift = -f.z * 0.05f64.cos() + f.x * 0.05f64.sin();
        assert!(
            (lift - cl * q * 10.0).abs() < 1e-6 * lift,
            "{lift} vs {}",
            cl * q * 10.0
        );
    }

    fn asset() -> LiftCruiseAirframe {
        let p = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../assets/aircraft/lift_cruise.toml");
        let a: LiftCruiseAsset = crate::assets::load_toml(&p).unwrap();
        LiftCruiseAirframe::new(a, "lift_cruise.toml").unwrap()
    }

    /// A flat plate of 0.5 m² at 40 m/s in air of 1.225 kg/m³: D = ½·1.225·1600·0.5 = 490 N.
    #[test]
    fn flat_plate_drag_is_half_rho_v_squared_f() {
        assert!((flat_plate_drag_n(0.5, 1.225, 40.0) - 490.0).abs() < 1e-9);
        assert_eq!(flat_plate_drag_n(0.0, 1.225, 40.0), 0.0);
    }

    /// The airframe's body drag is the sum of the asset's `[[drag]]` entries, read here from the
    /// file's text independently of the asset types, and the x-force it adds at zero incidence is
    /// ½ρV²·Σf (difference between the airframe with and without the build-up).
    #[test]
    fn drag_build_up_sums_to_the_listed_components() {
        let af = asset();
        let text = std::fs::read_to_string(
            std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
                .join("../assets/aircraft/lift_cruise.toml"),
        )
        .unwrap();
        let v: toml::Table = toml::from_str(&text).unwrap();
        let entries = v["drag"].as_array().unwrap();
        assert!(entries.len() >= 5, "fuselage, booms, hubs, blades, gear, …");
        let sum: f64 = entries
            .iter()
            .map(|e| e["flat_plate_m2"].as_float().unwrap())
            .sum();
        assert!((af.body_flat_plate_m2() - sum).abs() < 1e-12);
        // the fuselage keeps its published figure, 1.67 ft²
        let fus = entries
            .iter()
            .find(|e| e["name"].as_str() == Some("fuselage"))
            .unwrap();
        assert!((fus["flat_plate_m2"].as_float().unwrap() - 1.67 * 0.3048f64.powi(2)).abs() < 1e-3);
        // the full parasite list adds the wing's and tails' cd0·S
        let a = &af.asset;
        let lifting = a.wing.cd0 * a.wing.area_m2
            + a.htail.cd0 * a.htail.area_m2
            + a.vtail.cd0 * a.vtail.area_m2;
        assert!((af.parasite_flat_plate_m2() - (sum + lifting)).abs() < 1e-12);
        // force: with and without the build-up, at 50 m/s along x (no body rates)
        let air = AirframeAir {
            vel_air_body_mps: Vector3::new(50.0, 0.0, 0.0),
            omega_body_rad_s: Vector3::zeros(),
            rho_kg_m3: 1.2,
        };
        let with = af.aero_wrench(&air, &SurfaceDeflections::default());
        let mut bare = af.clone();
        for d in &mut bare.asset.drag {
            d.flat_plate_m2 = 0.0;
        }
        let without = bare.aero_wrench(&air, &SurfaceDeflections::default());
        let d = without.force_body_n.x - with.force_body_n.x;
        let expect = 0.5 * 1.2 * 2500.0 * sum;
        assert!((d - expect).abs() < 1e-9 * expect, "{d} vs {expect}");
        assert!((with.force_body_n.z - without.force_body_n.z).abs() < 1e-9);
    }

    /// A build-up entry without a source, with a negative area or listed twice is refused with
    /// the file and the field named.
    #[test]
    fn drag_entries_are_checked() {
        let af = asset();
        let mut a = af.asset.clone();
        a.drag[1].source = " ".into();
        let e = LiftCruiseAirframe::new(a, "lc.toml").unwrap_err();
        assert_eq!(e.field, "drag[1].source");
        let mut a = af.asset.clone();
        a.drag[0].flat_plate_m2 = -0.1;
        let e = LiftCruiseAirframe::new(a, "lc.toml").unwrap_err();
        assert_eq!(e.field, "drag[0].flat_plate_m2");
        assert!(
            e.to_string()
                .starts_with("lc.toml: field `drag[0].flat_plate_m2`")
        );
        let mut a = af.asset.clone();
        a.drag[2].name = a.drag[0].name.clone();
        assert_eq!(
            LiftCruiseAirframe::new(a, "lc.toml").unwrap_err().field,
            "drag[2].name"
        );
    }

    /// The pusher's profile power at zero thrust from the blade-element model equals the closed
    /// form `P0 = σ·Cd0/8·ρA(ΩR)³·(1 − r0⁴)` for an untwisted blade at zero pitch (every section
    /// at α = 0, so cd = Cd0; Leishman 2006 eq. 2.39 integrated from the root cut-out); the
    /// asset's twisted pusher trimmed to zero thrust draws more (its sections work at ±α, cd2·α²).
    #[test]
    fn pusher_zero_thrust_profile_power_matches_closed_form() {
        use crate::airframe::rotor::{InflowModel, Rotor, RotorOperating};
        let af = asset();
        let rho = 1.225;
        let mut p = af.asset.pusher.clone();
        p.twist_deg = 0.0;
        let rotor = Rotor::new(p.clone(), InflowModel::Uniform).unwrap();
        let frame = af.installs[PUSHER].frame;
        let omega = p.rpm * std::f64::consts::TAU / 60.0;
        let op = RotorOperating {
            omega_rad_s: omega,
            collective_rad: 0.0,
            hub_vel_air_body_mps: Vector3::zeros(),
            rho_kg_m3: rho,
        };
        let l = rotor.loads_uniform(&op, &frame).0;
        let vt = omega * p.radius_m;
        let area = std::f64::consts::PI * p.radius_m.powi(2);
        let sigma = p.blades as f64 * p.chord_m / (std::f64::consts::PI * p.radius_m);
        let p0 = sigma * p.cd0 / 8.0 * rho * area * vt.powi(3) * (1.0 - p.root_cutout.powi(4));
        assert!(l.thrust_n.abs() < 1e-3, "{}", l.thrust_n);
        assert!(
            (l.power_w - p0).abs() < 1e-6 * p0,
            "BE {} W vs closed form {p0} W",
            l.power_w
        );
        // the real (twisted) pusher at the collective that zeroes its thrust
        let real = Rotor::new(af.asset.pusher.clone(), InflowModel::Uniform).unwrap();
        let thrust = |c: f64| {
            real.loads_uniform(
                &RotorOperating {
                    collective_rad: c,
                    ..op
                },
                &frame,
            )
            .0
        };
        let (mut lo, mut hi) = (-0.3, 0.3);
        for _ in 0..80 {
            let mid = 0.5 * (lo + hi);
            if thrust(mid).thrust_n > 0.0 {
                hi = mid;
            } else {
                lo = mid;
            }
        }
        let z = thrust(0.5 * (lo + hi));
        assert!(z.thrust_n.abs() < 1.0, "{}", z.thrust_n);
        let p0_real = p0; // same σ, Cd0, R, Ω, r0
        assert!(z.power_w > p0_real, "{} W ≤ {p0_real} W", z.power_w);
    }
}
