//! One coupled lift+cruise vehicle flying one fault strategy. The step order (every 0.0018 s
//! tick) is the data flow of the whole model and reads top to bottom in [`Craft::step`]:
//!
//! 1. **events** — a fault limits a motor's torque (a fraction of its rating, or of the torque it
//!    was delivering: [`FaultBasis`]); the mirror strategy limits its mirror rotor equally.
//! 2. **sensors** — perfect state; radar altitude above the roof or ground beneath.
//! 3. **wind** — sampled every tick at the CG and at each of the nine hubs (the buildings'
//!    airwake tables, trilinear in space and linear in time, scaled to the scene wind; or the
//!    steady wind); outside the table the run ends (`LeftDomain`).
//! 4. **control** — FCS (guidance, holds, SAS) → mixer or allocator → thrust per rotor →
//!    collective command through each rotor's local linearisation (refreshed every
//!    `LIN_EVERY` ticks from the rotor model) → collective actuators (first-order lag, rate
//!    limit, stops). Every `MARGIN_EVERY` ticks the control margins: the roll, pitch and yaw
//!    moment the lift rotors could give inside their present thrust ranges (collective stops and
//!    motor torque ceilings) against what the FCS demands ([`crate::control::attainable`]).
//! 5. **rotors** — blade-element loads with the present inflow, collective and shaft speed;
//!    Pitt–Peters inflow advanced.
//! 6. **powertrain** — each drive steps against its rotor's aerodynamic torque on the present
//!    bus voltage (speed controller, shaft inertia, torque limit, inverter, motor thermal);
//!    the pack steps with the summed DC current; the new terminal voltage feeds the next tick.
//! 7. **Σ wrench → integrate** — rotor forces, hub moments, motor reaction torques, wing/tail/
//!    fuselage loads and contact forces (rapier3d collision pipeline, [`crate::vehicle::contact`])
//!    about the CG; RK4 of the rigid body.
//! 8. **checks** — crash (contact), divergence, battery exhaustion.

use super::env::{DriveSample, PackModel, RotorDriveModel, WindField};
use super::metrics::Trackers;
use crate::airframe::lift_cruise::{
    AirframeAir, LiftCruiseAirframe, N_LIFT, N_ROTORS, PUSHER, SurfaceDeflections,
};
use crate::airframe::rotor::{Rotor, RotorLoads, RotorOperating};
use crate::atmosphere::Atmosphere;
use crate::control::attainable::{AxisAuthority, moment_authority};
use crate::control::fcs::{Fcs, FcsInput, FcsOutput};
use crate::control::mixer::{ControlAllocator, FixedMixer, RotorEffect, Thrusts, effectiveness};
use crate::events::Level;
use crate::frames::enu_from_ned;
use crate::integrate::{Integrator, step_rigid_body};
use crate::metrics::{FlightLog, StepSample, TempChannel};
use crate::rigid_body::{MassProperties, RigidBodyState, Wrench};
use crate::runner::Outcome;
use crate::scenario::evtol::{FaultBasis, FaultStrategy};
use crate::vehicle::contact::{ContactResult, ContactWorld};
use nalgebra::{Vector3, Vector4};

/// Ticks between refreshes of the rotors' thrust/torque linearisation (≈ 54 ms; the FCS
/// integrators absorb the small mismatch in between).
pub const LIN_EVERY: u64 = 30;

/// Ticks between evaluations of the control margins (54 ms): the rotors' thrust ranges come
/// from the linearisation refreshed at the same rate, so evaluating more often would only
/// follow the demand between refreshes.
pub const MARGIN_EVERY: u64 = LIN_EVERY;

mod record;
mod saturation;
pub use record::{CRAFT_SERIES, ROTOR_SERIES};
pub use saturation::{ActuatorSaturation, SATURATION_GAP_S, actuator_name};
use saturation::{Episode, EpisodeChange};

/// Mirror rotor of each lift rotor (0-based): 1↔8, 2↔7, 3↔6, 4↔5.
pub fn mirror_of(rotor: usize) -> Option<usize> {
    (rotor < N_LIFT).then(|| N_LIFT - 1 - rotor)
}

/// A motor fault.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Fault {
    /// 0-based rotor index.
    pub rotor: usize,
    pub fraction: f64,
    pub at_s: f64,
}

/// Local linearisation of one rotor's thrust and torque in collective.
#[derive(Debug, Clone, Copy, Default)]
struct Lin {
    theta_ref: f64,
    t_ref: f64,
    q_ref: f64,
    dt_dtheta: f64,
    dq_dt: f64,
}

/// The components whose temperatures a craft reports under `max_temp_c`: the pack, and the
/// hottest winding, magnet and inverter of the nine drives. The asset declares no limits yet.
pub const TEMP_COMPONENTS: [&str; 4] = ["battery", "motor_winding", "motor_magnet", "inverter"];

pub struct Craft {
    pub strategy: FaultStrategy,
    pub prefix: String,
    pub body: RigidBodyState,
    pub mass: MassProperties,
    pub rotors: Vec<Rotor>,
    pub drives: Vec<Box<dyn RotorDriveModel>>,
    pub pack: Box<dyn PackModel>,
    pub fcs: Fcs,
    pub contact: ContactWorld,
    mixer: FixedMixer,
    allocator: ControlAllocator,
    pub collective_rad: [f64; N_ROTORS],
    collective_cmd: [f64; N_ROTORS],
    lin: [Lin; N_ROTORS],
    pub loads: [RotorLoads; N_ROTORS],
    pub drive: [DriveSample; N_ROTORS],
    pub bus_voltage_v: f64,
    pub pack_current_a: f64,
    pub faults: Vec<Fault>,
    pub active_fault: Option<Fault>,
    pub ended: Option<Outcome>,
    pub track: Trackers,
    /// The common metrics (distance, pack energy, temperatures, path), at every tick.
    pub log: FlightLog,
    pub last_fcs: Option<FcsOutput>,
    pub radar_alt_m: f64,
    pub surface: Option<String>,
    pub tau_collective_s: f64,
    pub rpm_lift: f64,
    pub rpm_pusher: f64,
    /// Where this craft's events go (`strategy/<name>/events`).
    events_path: String,
    t_now: f64,
    ticks: u64,
    /// Wall-clock-free per-stage work counters (evaluations), for the benchmark breakdown.
    pub counters: StageCounters,
    /// Contributions to the last tick's wrench (diagnostics): rotor forces and their moments,
    /// motor reaction torques, airframe aerodynamics, contact.
    pub last_wrench_parts: [Wrench; 4],
    /// Entity paths of the per-rotor series, built once: `paths[rotor][k]` for [`ROTOR_SERIES`].
    paths: Vec<Vec<String>>,
    /// Entity paths of the vehicle series, built once, for [`CRAFT_SERIES`].
    craft_paths: Vec<String>,
    /// Per-stage wall-clock times when `Some` (see [`StageTimes`]).
    pub profile: Option<StageTimes>,
    /// What a fault's fraction is a fraction of.
    pub fault_basis: FaultBasis,
    /// Each motor's torque averaged over ≈ [`TORQUE_MEAN_TAU_S`] (first-order), N·m: the
    /// "power it was delivering" of a [`FaultBasis::PresentPower`] fault.
    pub torque_mean_nm: [f64; N_ROTORS],
    /// Torque ceiling set on each drive, as a fraction of its rating.
    pub limit_fraction: [f64; N_ROTORS],
    /// Collective actuator rate limit per rotor, rad/s (infinite: none).
    pub collective_rate_max_rad_s: [f64; N_ROTORS],
    /// The limits that bound each actuator in the last tick.
    pub saturation: [ActuatorSaturation; N_ROTORS],
    episodes: [Episode; N_ROTORS],
    /// Roll, pitch and yaw authority of the lift rotors at the last margin evaluation.
    pub authority: Option<[AxisAuthority; 3]>,
}

/// Averaging time constant of [`Craft::torque_mean_nm`], s.
pub const TORQUE_MEAN_TAU_S: f64 = 0.5;

/// Wall-clock time per stage, s — only when profiling is switched on (benchmarks); never read by
/// the model, so results stay deterministic.
#[derive(Debug, Clone, Copy, Default)]
pub struct StageTimes {
    pub wind_s: f64,
    pub control_s: f64,
    pub rotors_s: f64,
    /// The nine drives (motor, speed controller, inverter, multi-rate thermal networks).
    pub powertrain_s: f64,
    /// The battery pack (cell model and its thermal mass).
    pub pack_s: f64,
    pub dynamics_s: f64,
    pub contact_s: f64,
}

/// Work done per stage (counts, not times: times are measured by the benchmark harness).
#[derive(Debug, Clone, Copy, Default)]
pub struct StageCounters {
    pub rotor_evals: u64,
    pub wind_samples: u64,
    pub drive_steps: u64,
    pub allocations: u64,
}

/// Everything shared by the crafts of one scene.
pub struct Shared<'a> {
    pub airframe: &'a LiftCruiseAirframe,
    pub wind: &'a dyn WindField,
    pub atmosphere: Atmosphere,
    pub inertia_diag: Vector3<f64>,
}

impl Craft {
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        strategy: FaultStrategy,
        body: RigidBodyState,
        mass: MassProperties,
        rotors: Vec<Rotor>,
        drives: Vec<Box<dyn RotorDriveModel>>,
        pack: Box<dyn PackModel>,
        fcs: Fcs,
        contact: ContactWorld,
        airframe: &LiftCruiseAirframe,
        collective_rad: [f64; N_ROTORS],
        faults: Vec<Fault>,
        tau_collective_s: f64,
        bus_voltage_v: f64,
        track: Trackers,
    ) -> Self {
        let effects = nominal_effects(airframe, 0.28);
        let b0 = effectiveness(&effects);
        let mixer =
            FixedMixer::new(&b0).expect("the lift rotor layout controls lift, roll, pitch and yaw");
        let rpm_lift = airframe.asset.lift_rotor.rpm;
        let rate = |d: Option<f64>| d.map_or(f64::INFINITY, f64::to_radians);
        let mut collective_rate_max_rad_s =
            [rate(airframe.asset.lift_rotor.collective_rate_max_deg_s); N_ROTORS];
        collective_rate_max_rad_s[PUSHER] = rate(airframe.asset.pusher.collective_rate_max_deg_s);
        let rpm_pusher = airframe.asset.pusher.rpm;
        let pack_temp_c = pack.temp_c();
        Self {
            prefix: format!("strategy/{}", strategy.name()),
            strategy,
            body,
            mass,
            rotors,
            drives,
            pack,
            fcs,
            contact,
            mixer,
            allocator: ControlAllocator::default(),
            collective_rad,
            collective_cmd: collective_rad,
            lin: [Lin::default(); N_ROTORS],
            loads: [RotorLoads::default(); N_ROTORS],
            drive: [DriveSample::default(); N_ROTORS],
            bus_voltage_v,
            pack_current_a: 0.0,
            faults,
            active_fault: None,
            ended: None,
            log: FlightLog::new(
                {
                    let p = enu_from_ned(&body.pos_ned_m);
                    [p.x, p.y, p.z]
                },
                TEMP_COMPONENTS
                    .iter()
                    .map(|c| TempChannel::new(*c, None))
                    .collect(),
                &[pack_temp_c],
            )
            .with_limits_path(&format!("strategy/{}/limits", strategy.name())),
            track,
            last_fcs: None,
            radar_alt_m: 0.0,
            surface: None,
            tau_collective_s,
            rpm_lift,
            rpm_pusher,
            events_path: format!("strategy/{}/events", strategy.name()),
            t_now: 0.0,
            ticks: 0,
            counters: StageCounters::default(),
            profile: None,
            paths: (1..=N_ROTORS)
                .map(|n| {
                    ROTOR_SERIES
                        .iter()
                        .map(|k| {
                            format!(
                                "strategy/{}/{}",
                                strategy.name(),
                                k.replace("{n}", &n.to_string())
                            )
                        })
                        .collect()
                })
                .collect(),
            craft_paths: CRAFT_SERIES
                .iter()
                .map(|k| format!("strategy/{}/{k}", strategy.name()))
                .collect(),
            last_wrench_parts: [Wrench::default(); 4],
            fault_basis: FaultBasis::Rating,
            torque_mean_nm: [0.0; N_ROTORS],
            limit_fraction: [1.0; N_ROTORS],
            collective_rate_max_rad_s,
            saturation: [ActuatorSaturation::default(); N_ROTORS],
            episodes: [Episode::default(); N_ROTORS],
            authority: None,
        }
    }

    fn hub_positions_enu(&self, af: &LiftCruiseAirframe) -> [[f64; 3]; N_ROTORS + 1] {
        let r = self.body.ned_from_body();
        let mut out = [[0.0; 3]; N_ROTORS + 1];
        let c = enu_from_ned(&self.body.pos_ned_m);
        out[0] = [c.x, c.y, c.z];
        for (i, inst) in af.installs.iter().enumerate() {
            let p = enu_from_ned(&(self.body.pos_ned_m + r * inst.pos_body_m));
            out[i + 1] = [p.x, p.y, p.z];
        }
        out
    }

    /// Air velocity relative to each point (CG, hubs), body axes.
    fn sample_air(
        &mut self,
        sh: &Shared,
        t_s: f64,
    ) -> Result<[Vector3<f64>; N_ROTORS + 1], Outcome> {
        let pts = self.hub_positions_enu(sh.airframe);
        let body_from_ned = self.body.ned_from_body().inverse();
        let mut out = [Vector3::zeros(); N_ROTORS + 1];
        for (k, p) in pts.iter().enumerate() {
            self.counters.wind_samples += 1;
            let Some(w) = sh.wind.wind_enu_mps(*p, t_s) else {
                return Err(Outcome::LeftDomain {
                    t_s,
                    what: format!(
                        "left the {} at east {:.1} m, north {:.1} m, {:.1} m MSL",
                        sh.wind.describe(),
                        p[0],
                        p[1],
                        p[2]
                    ),
                });
            };
            let w_ned = Vector3::new(w[1], w[0], -w[2]);
            let w_body = body_from_ned * w_ned;
            let r = if k == 0 {
                Vector3::zeros()
            } else {
                sh.airframe.installs[k - 1].pos_body_m
            };
            out[k] = self.body.vel_body_mps + self.body.omega_body_rad_s.cross(&r) - w_body;
        }
        Ok(out)
    }

    /// The fraction of its rating that limits `rotor` for a fault `fraction` on this craft's
    /// basis (rating, or the mean torque it was delivering).
    fn fault_fraction_of_rating(&self, rotor: usize, fraction: f64) -> f64 {
        match self.fault_basis {
            FaultBasis::Rating => fraction,
            FaultBasis::PresentPower => {
                let rating = self.drives[rotor].torque_limit_nm() / self.limit_fraction[rotor];
                if rating.is_finite() && rating > 0.0 {
                    (fraction * self.torque_mean_nm[rotor].max(0.0) / rating).clamp(0.0, 1.0)
                } else {
                    fraction
                }
            }
        }
    }

    fn limit_drive(&mut self, rotor: usize, fraction_of_rating: f64) {
        self.drives[rotor].set_torque_limit_fraction(fraction_of_rating);
        self.limit_fraction[rotor] = fraction_of_rating.max(1e-9);
    }

    fn apply_fault(&mut self, f: Fault) {
        let basis = match self.fault_basis {
            FaultBasis::Rating => "of its rating",
            FaultBasis::PresentPower => "of the power it was delivering",
        };
        let fr = self.fault_fraction_of_rating(f.rotor, f.fraction);
        self.limit_drive(f.rotor, fr);
        self.log.event(
            self.t_now,
            &self.events_path,
            Level::Warn,
            format!(
                "fault: rotor {} torque limited to {:.0} % {basis} ({:.0} N·m)",
                f.rotor + 1,
                f.fraction * 100.0,
                self.drives[f.rotor].torque_limit_nm()
            ),
        );
        if self.strategy == FaultStrategy::Mirror
            && let Some(m) = mirror_of(f.rotor)
        {
            let fm = self.fault_fraction_of_rating(m, f.fraction);
            self.limit_drive(m, fm);
            self.log.event(
                self.t_now,
                &self.events_path,
                Level::Info,
                format!(
                    "mitigation: mirror rotor {} limited equally to {:.0} % {basis} ({:.0} N·m)",
                    m + 1,
                    f.fraction * 100.0,
                    self.drives[m].torque_limit_nm()
                ),
            );
        }
        self.active_fault = Some(f);
    }

    fn refresh_linearisation(&mut self, sh: &Shared, air: &[Vector3<f64>; N_ROTORS + 1], rho: f64) {
        let d = 0.5f64.to_radians();
        for i in 0..N_ROTORS {
            let inst = &sh.airframe.installs[i];
            let omega = self.drives[i].omega_rad_s().max(1.0);
            let th = self.collective_rad[i];
            let op = |c: f64| RotorOperating {
                omega_rad_s: omega,
                collective_rad: c,
                hub_vel_air_body_mps: air[i + 1],
                rho_kg_m3: rho,
            };
            let (l0, _) = self.rotors[i].loads_uniform(&op(th), &inst.frame);
            let (l1, _) = self.rotors[i].loads_uniform(&op(th + d), &inst.frame);
            self.counters.rotor_evals += 2;
            let dt = ((l1.thrust_n - l0.thrust_n) / d).max(1.0);
            let dq = if (l1.thrust_n - l0.thrust_n).abs() > 1e-6 {
                (l1.torque_nm - l0.torque_nm) / (l1.thrust_n - l0.thrust_n)
            } else {
                0.0
            };
            self.lin[i] = Lin {
                theta_ref: th,
                t_ref: l0.thrust_n,
                q_ref: l0.torque_nm,
                dt_dtheta: dt,
                dq_dt: dq,
            };
        }
    }

    /// One tick. `t_s` is the time at the start of the tick.
    pub fn step(&mut self, sh: &Shared, t_s: f64, dt_s: f64) {
        if self.ended.is_some() {
            return;
        }
        let af = sh.airframe;
        self.t_now = t_s;
        // 1. events
        let due: Vec<Fault> = self
            .faults
            .iter()
            .copied()
            .filter(|f| f.at_s <= t_s && self.active_fault.is_none_or(|a| a != *f))
            .collect();
        for f in due {
            if self.active_fault != Some(f) {
                self.apply_fault(f);
            }
        }
        self.faults.retain(|f| f.at_s > t_s);
        // 2. sensors
        let pos_enu = enu_from_ned(&self.body.pos_ned_m);
        let below = self.contact.surface_below_msl_m(pos_enu.x, pos_enu.y);
        self.radar_alt_m = pos_enu.z - below;
        let air_state = sh.atmosphere.at(pos_enu.z);
        let rho = air_state.density_kg_m3;
        let ned_from_body = self.body.ned_from_body();
        let mut clk = self.profile.map(|_| std::time::Instant::now());
        let mut lap = |slot: fn(&mut StageTimes) -> &mut f64, prof: &mut Option<StageTimes>| {
            if let (Some(c), Some(p)) = (clk.as_mut(), prof.as_mut()) {
                let now = std::time::Instant::now();
                *slot(p) += (now - *c).as_secs_f64();
                *c = now;
            }
        };
        // 3. wind
        let air = match self.sample_air(sh, t_s) {
            Ok(a) => a,
            Err(o) => {
                self.ended = Some(o);
                return;
            }
        };
        lap(|p| &mut p.wind_s, &mut self.profile);
        // 4. control
        if self.ticks.is_multiple_of(LIN_EVERY) {
            self.refresh_linearisation(sh, &air, rho);
        }
        let input = FcsInput {
            pos_ned_m: self.body.pos_ned_m,
            vel_ned_mps: ned_from_body * self.body.vel_body_mps,
            euler_rad: self.body.euler_rad,
            omega_body_rad_s: self.body.omega_body_rad_s,
            radar_alt_m: self.radar_alt_m,
            mass_kg: self.mass.mass_kg,
            inertia_diag_kg_m2: sh.inertia_diag,
        };
        let (out, mode_changed) = self.fcs.update(&input, dt_s);
        if mode_changed {
            self.log.event(
                self.t_now,
                &self.events_path,
                Level::Info,
                format!("fcs mode: {}", self.fcs.mode.name()),
            );
            self.track.on_mode_change(t_s, self.fcs.mode);
        }
        self.allocate(af, &out);
        // pusher: thrust command through its linearisation
        {
            let l = self.lin[PUSHER];
            let b = &af.asset.pusher;
            let (cmin, cmax) = (
                b.collective_min_deg.to_radians(),
                b.collective_max_deg.to_radians(),
            );
            let raw = l.theta_ref + (out.pusher_thrust_n - l.t_ref) / l.dt_dtheta;
            self.saturation[PUSHER].collective_stop = raw <= cmin || raw >= cmax;
            self.collective_cmd[PUSHER] = raw.clamp(cmin, cmax);
        }
        let k = if self.tau_collective_s > 0.0 {
            1.0 - (-dt_s / self.tau_collective_s).exp()
        } else {
            1.0
        };
        for i in 0..N_ROTORS {
            let (pos, limited) = saturation::actuator_step(
                self.collective_rad[i],
                self.collective_cmd[i],
                k,
                self.collective_rate_max_rad_s[i] * dt_s,
            );
            self.collective_rad[i] = pos;
            self.saturation[i].collective_rate = limited;
        }
        self.last_fcs = Some(out);
        lap(|p| &mut p.control_s, &mut self.profile);
        // 5. rotors
        let mut wrench = Wrench::default();
        for i in 0..N_ROTORS {
            let inst = &af.installs[i];
            let op = RotorOperating {
                omega_rad_s: self.drives[i].omega_rad_s().max(0.0),
                collective_rad: self.collective_rad[i],
                hub_vel_air_body_mps: air[i + 1],
                rho_kg_m3: rho,
            };
            let l = self.rotors[i].advance(&op, &inst.frame, dt_s);
            self.counters.rotor_evals += 1;
            self.loads[i] = l;
        }
        lap(|p| &mut p.rotors_s, &mut self.profile);
        // 6. powertrain
        let airspeed = air[0].norm();
        let oat = air_state.temp_c();
        let mut i_total = 0.0;
        for i in 0..N_ROTORS {
            let rpm = if i == PUSHER {
                self.rpm_pusher
            } else {
                self.rpm_lift
            };
            self.drives[i].set_rpm_command(rpm);
            let s = self.drives[i].step(
                self.loads[i].torque_nm,
                self.bus_voltage_v,
                oat,
                airspeed,
                dt_s,
            );
            self.counters.drive_steps += 1;
            self.torque_mean_nm[i] = if self.ticks == 0 {
                s.motor_torque_nm
            } else {
                self.torque_mean_nm[i]
                    + (s.motor_torque_nm - self.torque_mean_nm[i]) * (dt_s / TORQUE_MEAN_TAU_S)
            };
            i_total += s.dc_current_a;
            self.saturation[i].torque = s.torque_limited;
            self.drive[i] = s;
        }
        self.log_saturation_episodes(t_s);
        lap(|p| &mut p.powertrain_s, &mut self.profile);
        self.pack.step(i_total, oat, dt_s);
        self.pack_current_a = i_total;
        self.bus_voltage_v = self.pack.terminal_voltage_v(i_total);
        lap(|p| &mut p.pack_s, &mut self.profile);
        // 7. Σ wrench
        let mut parts = [Wrench::default(); 4];
        for i in 0..N_ROTORS {
            let inst = &af.installs[i];
            let l = &self.loads[i];
            // rotor forces about the CG and aerodynamic hub moments
            parts[0].force_body_n += l.force_body_n;
            parts[0].moment_body_nm +=
                inst.pos_body_m.cross(&l.force_body_n) + l.hub_moment_body_nm;
            // the motor's reaction on the airframe
            parts[1].moment_body_nm -=
                inst.frame.axis_body * (inst.frame.spin * self.drive[i].motor_torque_nm);
        }
        let defl = SurfaceDeflections {
            elevator_rad: out.elevator_rad,
            aileron_rad: out.aileron_rad,
            rudder_rad: out.rudder_rad,
        };
        parts[2] = af.aero_wrench(
            &AirframeAir {
                vel_air_body_mps: air[0],
                omega_body_rad_s: self.body.omega_body_rad_s,
                rho_kg_m3: rho,
            },
            &defl,
        );
        wrench += parts[0] + parts[1] + parts[2];
        lap(|p| &mut p.dynamics_s, &mut self.profile);
        let contact = self.contact.evaluate(&self.body);
        lap(|p| &mut p.contact_s, &mut self.profile);
        match contact {
            ContactResult::Free => self.surface = None,
            ContactResult::Touching { wrench: w, surface } => {
                wrench += w;
                parts[3] = w;
                if self.surface.is_none() {
                    self.log.event(
                        self.t_now,
                        &self.events_path,
                        Level::Info,
                        format!("touchdown on the {surface}"),
                    );
                }
                self.surface = Some(surface);
            }
            ContactResult::Crash { what } => {
                self.ended = Some(Outcome::Crashed { t_s, what });
                return;
            }
        }
        self.last_wrench_parts = parts;
        let mass = self.mass;
        let g = crate::units::G0_MPS2;
        let pos_before_ned_m = self.body.pos_ned_m;
        self.body = step_rigid_body(Integrator::Rk4, &self.body, dt_s, |s| {
            s.derivative(&mass, &wrench, g, &Vector3::zeros())
        });
        lap(|p| &mut p.dynamics_s, &mut self.profile);
        self.ticks += 1;
        // 8. checks and tracking
        let t_end = t_s + dt_s;
        if !self.body.is_finite()
            || self.body.euler_rad.x.abs() > 1.4
            || self.body.euler_rad.y.abs() > 1.4
        {
            self.ended = Some(Outcome::Diverged {
                t_s: t_end,
                what: format!(
                    "attitude lost (roll {:.0}°, pitch {:.0}°)",
                    self.body.euler_rad.x.to_degrees(),
                    self.body.euler_rad.y.to_degrees()
                ),
            });
            return;
        }
        if self.pack.exhausted() {
            self.ended = Some(Outcome::EnergyExhausted {
                t_s: t_end,
                what: "battery pack at cut-off".into(),
            });
            return;
        }
        let pack_power_w = self.bus_voltage_v * i_total;
        self.track.update(
            t_s,
            dt_s,
            &self.body,
            &self.drive,
            pack_power_w,
            self.pack.as_ref(),
            self.fcs.guidance.station_ne_m,
        );
        let peak = |f: fn(&DriveSample) -> f64| self.drive.iter().map(f).fold(f64::NAN, f64::max);
        let temps_c = [
            self.pack.temp_c(),
            peak(|d| d.winding_temp_c),
            peak(|d| d.magnet_temp_c),
            peak(|d| d.inverter_temp_c),
        ];
        let pos = enu_from_ned(&self.body.pos_ned_m);
        self.log.step(&StepSample {
            t_end_s: t_end,
            dt_s,
            ground_step_m: (self.body.pos_ned_m - pos_before_ned_m).xy().norm(),
            pos_enu_m: [pos.x, pos.y, pos.z],
            battery_power_w: pack_power_w,
            temps_c: &temps_c,
        });
        self.track.update_limits(
            t_s,
            dt_s,
            &self.saturation,
            self.authority
                .filter(|_| (self.ticks - 1).is_multiple_of(MARGIN_EVERY)),
            MARGIN_EVERY as f64 * dt_s,
        );
    }

    /// Log the start and end of each actuator's saturation episodes (gaps shorter than
    /// [`SATURATION_GAP_S`] join an episode).
    fn log_saturation_episodes(&mut self, t_s: f64) {
        for i in 0..N_ROTORS {
            let sat = self.saturation[i];
            let e = &mut self.episodes[i];
            let Some(change) = e.update(sat.any(), t_s) else {
                continue;
            };
            let quiet = e.logged >= saturation::SATURATION_EVENTS_PER_ROTOR;
            let who = saturation::actuator_name(i);
            match change {
                EpisodeChange::Began if !quiet => self.log.event(
                    t_s,
                    &self.events_path,
                    Level::Warn,
                    format!("saturation: {who} at its {}", sat.describe()),
                ),
                EpisodeChange::Ended { at_s, duration_s } => {
                    e.logged += 1;
                    if !quiet {
                        self.log.event(
                            at_s,
                            &self.events_path,
                            Level::Info,
                            format!(
                                "saturation ended: {who} within its limits again after {duration_s:.2} s"
                            ),
                        );
                    }
                }
                EpisodeChange::Began => {}
            }
        }
    }

    /// Each lift rotor's thrust ceiling lowered to where its aerodynamic torque meets
    /// `fraction` × its drive's present torque limit (the rotor's linearisation).
    fn torque_capped(&self, t_min: &Thrusts, t_max: &Thrusts, fraction: f64) -> Thrusts {
        let mut out = *t_max;
        for i in 0..N_LIFT {
            let l = &self.lin[i];
            let q_lim = self.drives[i].torque_limit_nm();
            if l.dq_dt > 1e-6 && q_lim.is_finite() {
                let t_q = l.t_ref + (fraction * q_lim - l.q_ref) / l.dq_dt;
                out[i] = out[i].min(t_q).max(t_min[i]);
            }
        }
        out
    }

    fn allocate(&mut self, af: &LiftCruiseAirframe, out: &FcsOutput) {
        let lb = &af.asset.lift_rotor;
        let (cmin, cmax) = (
            lb.collective_min_deg.to_radians(),
            lb.collective_max_deg.to_radians(),
        );
        let mut t_min = Thrusts::zeros();
        let mut t_max = Thrusts::zeros();
        let mut effects: [RotorEffect; N_LIFT] = nominal_effects(af, 0.28);
        for i in 0..N_LIFT {
            let l = &self.lin[i];
            t_min[i] = l.t_ref + l.dt_dtheta * (cmin - l.theta_ref);
            t_max[i] = l.t_ref + l.dt_dtheta * (cmax - l.theta_ref);
            effects[i].dq_dt_m = l.dq_dt;
        }
        let v: Vector4<f64> = out.virtual_cmd;
        // what the rotors can physically give: collective stops and each motor's present torque
        // ceiling (linearised), whatever the strategy knows of it
        let t_cap = self.torque_capped(&t_min, &t_max, 1.0);
        let t = match self.strategy {
            FaultStrategy::Mirror => self.mixer.mix(&v, &t_min, &t_max),
            FaultStrategy::Ftca => {
                // fault-aware ceilings, 3 % short of each drive's torque limit
                t_max = self.torque_capped(&t_min, &t_max, 0.97);
                let b = effectiveness(&effects);
                let pref = Thrusts::repeat(v.x / N_LIFT as f64);
                self.counters.allocations += 1;
                self.allocator.allocate(&b, &v, &t_min, &t_max, &pref)
            }
        };
        for i in 0..N_LIFT {
            let l = &self.lin[i];
            let raw = l.theta_ref + (t[i] - l.t_ref) / l.dt_dtheta;
            let tol = 1e-9;
            self.saturation[i].collective_stop = raw <= cmin + tol || raw >= cmax - tol;
            self.collective_cmd[i] = raw.clamp(cmin, cmax);
        }
        if self.ticks.is_multiple_of(MARGIN_EVERY) {
            let b = effectiveness(&effects);
            let mut applied = t;
            for i in 0..N_LIFT {
                applied[i] = applied[i].clamp(t_min[i], t_cap[i]);
            }
            let held = b * applied;
            self.authority = moment_authority(&b, &t_min, &t_cap, &held, &v);
        }
    }
}

/// Nominal rotor effects (geometry; dQ/dT given) for the mixer.
pub fn nominal_effects(af: &LiftCruiseAirframe, dq_dt_m: f64) -> [RotorEffect; N_LIFT] {
    std::array::from_fn(|i| {
        let inst = &af.installs[i];
        RotorEffect {
            pos_body_m: inst.pos_body_m,
            axis_body: inst.frame.axis_body,
            spin: inst.frame.spin,
            dq_dt_m,
        }
    })
}
