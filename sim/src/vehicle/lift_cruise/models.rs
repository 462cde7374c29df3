//! Adapters from the project's powertrain models to the interfaces the coupled vehicle steps
//! through ([`super::env`]), and the component factory that builds them from the asset's
//! `drives` file (`powertrain::lift_motor`, `powertrain::evtol_pack`).

use super::env::{DriveSample, PackModel, RotorDriveModel};
use crate::powertrain::evtol_pack::EvtolPack;
use crate::powertrain::lift_motor::RotorDrive;

/// `powertrain::lift_motor::RotorDrive` as a [`RotorDriveModel`].
#[derive(Debug)]
pub struct LiftMotorDrive(pub RotorDrive);

impl RotorDriveModel for LiftMotorDrive {
    fn set_rpm_command(&mut self, rpm: f64) {
        self.0.set_rpm_command(rpm);
    }
    fn set_torque_limit_fraction(&mut self, fraction: f64) {
        self.0.set_torque_limit_fraction(fraction);
    }
    fn torque_limit_nm(&self) -> f64 {
        self.0.rated_torque_nm() * self.0.torque_limit_fraction()
    }
    fn omega_rad_s(&self) -> f64 {
        self.0.omega_rad_s()
    }
    fn preload_torque(&mut self, torque_nm: f64) {
        self.0.preload_torque(torque_nm);
    }
    fn step(
        &mut self,
        aero_torque_nm: f64,
        bus_voltage_v: f64,
        coolant_temp_c: f64,
        airspeed_mps: f64,
        dt_s: f64,
    ) -> DriveSample {
        let o = self.0.step(
            aero_torque_nm,
            bus_voltage_v,
            coolant_temp_c,
            airspeed_mps,
            dt_s,
        );
        DriveSample {
            omega_rad_s: o.omega_rad_s,
            motor_torque_nm: o.motor_torque_nm,
            phase_current_a: o.phase_current_a,
            dc_current_a: o.dc_current_a,
            dc_power_w: o.dc_power_w,
            shaft_power_w: o.shaft_power_w,
            copper_loss_w: o.copper_loss_w,
            iron_loss_w: o.iron_loss_w,
            magnet_loss_w: o.magnet_loss_w,
            inverter_loss_w: o.inverter_loss_w,
            winding_temp_c: o.winding_temp_c,
            stator_temp_c: o.stator_temp_c,
            rotor_temp_c: o.rotor_temp_c,
            magnet_temp_c: o.magnet_temp_c,
            inverter_temp_c: o.inverter_temp_c,
            torque_limited: o.torque_limited,
        }
    }
}

/// `powertrain::evtol_pack::EvtolPack` as a [`PackModel`].
#[derive(Debug)]
pub struct Ncm811Pack {
    pub pack: EvtolPack,
    last_power_w: f64,
}

impl Ncm811Pack {
    pub fn new(pack: EvtolPack) -> Self {
        Self {
            pack,
            last_power_w: 0.0,
        }
    }
}

impl PackModel for Ncm811Pack {
    fn step(&mut self, current_a: f64, ambient_c: f64, dt_s: f64) {
        self.last_power_w = self.pack.terminal_voltage_v(current_a) * current_a;
        self.pack.step(current_a, ambient_c, dt_s);
    }
    fn terminal_voltage_v(&self, current_a: f64) -> f64 {
        self.pack.terminal_voltage_v(current_a)
    }
    fn soc(&self) -> f64 {
        self.pack.soc()
    }
    fn temp_c(&self) -> f64 {
        self.pack.temp_c()
    }
    fn available_energy_kwh(&self) -> f64 {
        self.pack.available_energy_kwh(self.last_power_w.max(1.0))
    }
    fn exhausted(&self) -> bool {
        self.pack.soc() <= 0.0 || self.pack.terminal_voltage_v(0.0) <= self.pack.cutoff_voltage_v()
    }
}

/// The real components for one craft: eight lift drives, the pusher drive and the NCM811 pack,
/// from the asset's drives file, at the scene's initial temperatures, SOC and SOH (SPEC
/// defaults: battery at the ambient of the start point, motor that + 10 °C).
pub fn components(
    asset: &crate::airframe::lift_cruise::LiftCruiseAsset,
    asset_path: &std::path::Path,
    omega_rad_s: &[f64; crate::airframe::lift_cruise::N_ROTORS],
    loaded: &crate::scenario::LoadedScene,
    ambient: f64,
) -> Result<super::Components, super::LiftCruiseError> {
    use crate::powertrain::lift_motor::LiftCruiseDrives;
    let path = crate::assets::resolve_relative(asset_path, std::path::Path::new(&asset.drives));
    let d = LiftCruiseDrives::load(&path)?;
    let scene = &loaded.scene;
    let motor_c = scene
        .aircraft
        .motor
        .initial_temp_c
        .unwrap_or(ambient + 10.0);
    let batt_c = scene.aircraft.battery.initial_temp_c.unwrap_or(ambient);
    let err = |what: &str, e: String| {
        super::LiftCruiseError::Model(format!("{}: {what}: {e}", path.display()))
    };
    let mut drives: Vec<Box<dyn RotorDriveModel>> = vec![];
    for (i, w) in omega_rad_s.iter().enumerate() {
        let p = if i == crate::airframe::lift_cruise::PUSHER {
            &d.pusher
        } else {
            &d.lift
        };
        let drive = RotorDrive::new(p, motor_c, crate::units::rad_s_to_rpm(*w))
            .map_err(|e| err("drive", e.to_string()))?;
        drives.push(Box::new(LiftMotorDrive(drive)));
    }
    let pack = EvtolPack::new(
        &d.pack,
        scene.aircraft.battery.initial_soc,
        scene.aircraft.battery.soh,
        batt_c,
    )
    .map_err(|e| err("pack", e.to_string()))?;
    let v0 = pack.terminal_voltage_v(0.0);
    Ok(super::Components {
        drives,
        pack: Box::new(Ncm811Pack::new(pack)),
        bus_voltage_v: v0,
    })
}
