//! Recording of one craft's state (entity paths in `docs/entity-paths-lift-cruise.md`).

use super::Craft;
use crate::airframe::lift_cruise::{LiftCruiseAirframe, N_ROTORS};
use crate::frames::enu_from_ned;
use crate::recorder::Recorder;
use nalgebra::{Vector3, Vector4};

impl Craft {
    /// Log the present state under `strategy/<name>/…` (see docs/entity-paths-lift-cruise.md).
    pub fn record(&self, rec: &mut dyn Recorder, af: &LiftCruiseAirframe) {
        let p = &self.prefix;
        let enu = enu_from_ned(&self.body.pos_ned_m);
        let r = self.body.ned_from_body();
        let m = nalgebra::Matrix3::new(0.0, 1.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, -1.0) * r.matrix();
        let q = nalgebra::UnitQuaternion::from_rotation_matrix(
            &nalgebra::Rotation3::from_matrix_unchecked(m),
        );
        rec.pose(
            &format!("world/{p}/aircraft"),
            [enu.x, enu.y, enu.z],
            [q.i, q.j, q.k, q.w],
        );
        // spatial entities under `world/` (the ENU view coordinates), the trail a sibling of
        // the posed entity so the pose is not applied to it a second time
        rec.trail_point(&format!("world/{p}/aircraft_trail"), [enu.x, enu.y, enu.z]);
        let v_ned = r * self.body.vel_body_mps;
        let (cmd, fcs) = match &self.last_fcs {
            Some(o) => (true, *o),
            None => (
                false,
                crate::control::fcs::FcsOutput {
                    virtual_cmd: Vector4::zeros(),
                    pusher_thrust_n: 0.0,
                    elevator_rad: 0.0,
                    aileron_rad: 0.0,
                    rudder_rad: 0.0,
                    vel_cmd_ned_mps: Vector3::zeros(),
                    att_cmd_rad: Vector3::zeros(),
                },
            ),
        };
        let craft_vals = [
            enu.x,
            enu.y,
            enu.z,
            self.radar_alt_m,
            (v_ned.x.powi(2) + v_ned.y.powi(2)).sqrt(),
            -v_ned.z,
            self.body.euler_rad.x.to_degrees(),
            self.body.euler_rad.y.to_degrees(),
            crate::frames::wrap_360(self.body.euler_rad.z.to_degrees()),
            self.body.omega_body_rad_s.x.to_degrees(),
            self.body.omega_body_rad_s.y.to_degrees(),
            self.body.omega_body_rad_s.z.to_degrees(),
            self.pack.soc(),
            self.bus_voltage_v,
            self.pack_current_a,
            self.bus_voltage_v * self.pack_current_a / 1000.0,
            self.pack.temp_c(),
            self.fcs.mode.code(),
            fcs.vel_cmd_ned_mps.x,
            fcs.vel_cmd_ned_mps.y,
            -fcs.vel_cmd_ned_mps.z,
            fcs.att_cmd_rad.x.to_degrees(),
            fcs.virtual_cmd.x,
            fcs.virtual_cmd.y,
            fcs.virtual_cmd.z,
            fcs.virtual_cmd.w,
            fcs.pusher_thrust_n,
        ];
        for (k, v) in craft_vals.iter().enumerate() {
            if k >= CRAFT_SERIES_FCS_FROM && !cmd {
                break;
            }
            // the bus voltage, pack current and power come from the first step's drive
            // solution; before it they are the zeros the craft was built with
            if (CRAFT_SERIES_BUS_FROM..CRAFT_SERIES_BUS_FROM + 3).contains(&k) && !cmd {
                continue;
            }
            rec.scalar(&self.craft_paths[k], *v);
        }
        if let Some(auth) = &self.authority {
            for (axis, a) in auth.iter().enumerate() {
                let vals = [a.demand_nm, a.min_nm, a.max_nm, a.margin_nm()];
                for (j, v) in vals.iter().enumerate() {
                    rec.scalar(
                        &self.craft_paths[CRAFT_SERIES_MARGIN_FROM + 4 * axis + j],
                        *v,
                    );
                }
            }
        }
        // Rotor, motor and inverter values exist once the craft has stepped: before the first
        // tick they are the zeros the state was built with, not something the simulation
        // produced (issue 13: a 0.0 sample at t = 0 on every rotor series).
        for i in (0..N_ROTORS).filter(|_| cmd) {
            let l = &self.loads[i];
            let d = &self.drive[i];
            let vals = [
                l.thrust_n,
                l.torque_nm,
                crate::vehicle::lift_cruise::metrics::motor_power_w(d) / 1000.0,
                self.collective_rad[i].to_degrees(),
                crate::units::rad_s_to_rpm(d.omega_rad_s),
                l.lambda_induced,
                d.motor_torque_nm,
                self.drives[i].torque_limit_nm(),
                if d.torque_limited { 1.0 } else { 0.0 },
                d.phase_current_a,
                d.dc_current_a,
                d.dc_power_w / 1000.0,
                d.copper_loss_w,
                d.iron_loss_w,
                d.magnet_loss_w,
                d.winding_temp_c,
                d.stator_temp_c,
                d.rotor_temp_c,
                d.magnet_temp_c,
                d.inverter_loss_w,
                d.inverter_temp_c,
                l.torque_nm * d.omega_rad_s / 1000.0,
                if self.saturation[i].collective_stop {
                    1.0
                } else {
                    0.0
                },
                if self.saturation[i].collective_rate {
                    1.0
                } else {
                    0.0
                },
            ];
            for (k, v) in vals.iter().enumerate() {
                rec.scalar(&self.paths[i][k], *v);
            }
        }
        if cmd && rec.wants_geometry() {
            self.record_rotor_glyphs(rec, af);
        }
    }

    /// The nine rotors where they are on the aircraft (children of its pose, body axes): a disc
    /// of the rotor's radius at each hub, coloured by how hard its motor works (torque over its
    /// present ceiling: blue idle → red at the limit, so a faulted rotor and the one that
    /// saturates stand out), and a thrust arrow (1 m per kN).
    fn record_rotor_glyphs(&self, rec: &mut dyn Recorder, af: &LiftCruiseAirframe) {
        const THICKNESS_M: f64 = 0.03;
        const M_PER_N: f64 = 1e-3;
        let mut centers = Vec::with_capacity(N_ROTORS);
        let mut halves = Vec::with_capacity(N_ROTORS);
        let mut colors = Vec::with_capacity(N_ROTORS);
        let mut thrust = Vec::with_capacity(N_ROTORS);
        for (i, inst) in af.installs.iter().enumerate().take(N_ROTORS) {
            let radius_m = match inst.kind {
                crate::airframe::lift_cruise::RotorKind::Lift => af.asset.lift_rotor.radius_m,
                _ => af.asset.pusher.radius_m,
            };
            let axis = inst.frame.axis_body;
            // a flat disc across the thrust axis (lift rotors: about body z; the pusher: x)
            let half = if axis.z.abs() >= axis.x.abs() {
                [radius_m, radius_m, THICKNESS_M]
            } else {
                [THICKNESS_M, radius_m, radius_m]
            };
            let d = &self.drive[i];
            let limit = self.drives[i].torque_limit_nm();
            let load = if limit > 0.0 {
                (d.motor_torque_nm / limit).clamp(0.0, 1.0)
            } else {
                1.0
            };
            let mut c = crate::airwake::heat_rgba(load as f32);
            c[3] = 230;
            let p = inst.pos_body_m;
            centers.push([p.x, p.y, p.z]);
            halves.push(half);
            colors.push(c);
            let t = axis * self.loads[i].thrust_n * M_PER_N;
            thrust.push([t.x, t.y, t.z]);
        }
        let p = &self.prefix;
        rec.discs(
            &format!("world/{p}/aircraft/rotors"),
            &centers,
            &halves,
            &colors,
        );
        rec.arrows(
            &format!("world/{p}/aircraft/thrust"),
            &centers,
            &thrust,
            &colors,
        );
    }
}

/// Per-rotor series (`{n}` = rotor number), in the order [`Craft::record`] writes them.
pub const ROTOR_SERIES: [&str; 24] = [
    "rotor/{n}/thrust_n",
    "rotor/{n}/aero_torque_nm",
    "rotor/{n}/power_kw",
    "rotor/{n}/collective_deg",
    "rotor/{n}/rpm",
    "rotor/{n}/inflow_ratio",
    "motor/{n}/torque_nm",
    "motor/{n}/torque_limit_nm",
    "motor/{n}/torque_limited",
    "motor/{n}/phase_current_a",
    "motor/{n}/dc_current_a",
    "motor/{n}/dc_power_kw",
    "motor/{n}/copper_loss_w",
    "motor/{n}/iron_loss_w",
    "motor/{n}/magnet_loss_w",
    "motor/{n}/winding_temp_c",
    "motor/{n}/stator_temp_c",
    "motor/{n}/rotor_temp_c",
    "motor/{n}/magnet_temp_c",
    "inverter/{n}/loss_w",
    "inverter/{n}/temp_c",
    "rotor/{n}/aero_power_kw",
    "actuator/{n}/collective_stop",
    "actuator/{n}/collective_rate_limited",
];

/// Vehicle series, in the order [`Craft::record`] writes them.
pub const CRAFT_SERIES: [&str; 39] = [
    "aircraft/east_m",
    "aircraft/north_m",
    "aircraft/alt_msl_m",
    "aircraft/radar_alt_m",
    "aircraft/ground_speed_mps",
    "aircraft/climb_rate_mps",
    "aircraft/roll_deg",
    "aircraft/pitch_deg",
    "aircraft/heading_deg",
    "aircraft/p_deg_s",
    "aircraft/q_deg_s",
    "aircraft/r_deg_s",
    "battery/soc",
    "battery/voltage_v",
    "battery/current_a",
    "battery/power_kw",
    "battery/temp_c",
    "fcs/mode",
    "fcs/vel_cmd_north_mps",
    "fcs/vel_cmd_east_mps",
    "fcs/vel_cmd_up_mps",
    "fcs/roll_cmd_deg",
    "fcs/lift_cmd_n",
    "fcs/roll_moment_cmd_nm",
    "fcs/pitch_moment_cmd_nm",
    "fcs/yaw_moment_cmd_nm",
    "fcs/pusher_thrust_cmd_n",
    "control/roll/demand_nm",
    "control/roll/available_min_nm",
    "control/roll/available_max_nm",
    "control/roll/margin_nm",
    "control/pitch/demand_nm",
    "control/pitch/available_min_nm",
    "control/pitch/available_max_nm",
    "control/pitch/margin_nm",
    "control/yaw/demand_nm",
    "control/yaw/available_min_nm",
    "control/yaw/available_max_nm",
    "control/yaw/margin_nm",
];
/// Index in [`CRAFT_SERIES`] from which the control-margin series start.
const CRAFT_SERIES_MARGIN_FROM: usize = 27;
/// Index in [`CRAFT_SERIES`] from which the FCS command series start.
const CRAFT_SERIES_FCS_FROM: usize = 18;
/// Index of `battery/voltage_v`, followed by `current_a` and `power_kw`.
const CRAFT_SERIES_BUS_FROM: usize = 13;
