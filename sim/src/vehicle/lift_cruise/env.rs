//! Interfaces the coupled lift+cruise vehicle steps through: the per-rotor drive (motor, speed
//! controller, inverter, thermal network), the battery pack, and the wind field. The models
//! behind them live in `powertrain::lift_motor`, `powertrain::evtol_pack` and `airwake`; this
//! file holds the traits, their adapters, and the scene's steady wind.

use crate::scenario::WindConfig;

/// One sample of a rotor drive after a step.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct DriveSample {
    pub omega_rad_s: f64,
    pub motor_torque_nm: f64,
    pub phase_current_a: f64,
    pub dc_current_a: f64,
    pub dc_power_w: f64,
    pub shaft_power_w: f64,
    pub copper_loss_w: f64,
    pub iron_loss_w: f64,
    pub magnet_loss_w: f64,
    pub inverter_loss_w: f64,
    pub winding_temp_c: f64,
    pub stator_temp_c: f64,
    pub rotor_temp_c: f64,
    pub magnet_temp_c: f64,
    pub inverter_temp_c: f64,
    pub torque_limited: bool,
}

/// A speed-controlled rotor drive with shaft inertia and a torque limit.
pub trait RotorDriveModel: Send {
    fn set_rpm_command(&mut self, rpm: f64);
    /// Remaining torque fraction of the rating (1 healthy, 0.5 = a 50 % fault).
    fn set_torque_limit_fraction(&mut self, fraction: f64);
    /// Present torque ceiling, N·m (rating × fraction).
    fn torque_limit_nm(&self) -> f64;
    /// Shaft speed now, rad/s.
    fn omega_rad_s(&self) -> f64;
    /// Bumpless start: the drive produces `torque_nm` from the first tick (trim).
    fn preload_torque(&mut self, _torque_nm: f64) {}
    /// Advance by `dt_s` against the aerodynamic torque.
    fn step(
        &mut self,
        aero_torque_nm: f64,
        bus_voltage_v: f64,
        coolant_temp_c: f64,
        airspeed_mps: f64,
        dt_s: f64,
    ) -> DriveSample;
}

/// The battery pack on the common bus.
pub trait PackModel: Send {
    /// Advance by `dt_s` at a terminal current (A, > 0 discharge) with the ambient air temperature.
    fn step(&mut self, current_a: f64, ambient_c: f64, dt_s: f64);
    /// Terminal voltage at a current, V.
    fn terminal_voltage_v(&self, current_a: f64) -> f64;
    fn soc(&self) -> f64;
    fn temp_c(&self) -> f64;
    /// Energy still available at the terminals, kWh.
    fn available_energy_kwh(&self) -> f64;
    /// True when the pack is at cut-off.
    fn exhausted(&self) -> bool;
}

/// Wind at a point: `None` outside the region where it is defined (an airwake table).
pub trait WindField: Send + Sync {
    fn wind_enu_mps(&self, pos_enu_m: [f64; 3], t_s: f64) -> Option<[f64; 3]>;
    /// A description for "left the … " outcomes.
    fn describe(&self) -> String;
}

/// The scene's steady wind (the shared [`crate::wind::SteadyWind`] model, with its height
/// profile above `ground_msl_m`) as a wind field defined everywhere.
#[derive(Debug, Clone, Copy)]
pub struct SteadyWind {
    pub config: WindConfig,
    pub ground_msl_m: f64,
}

impl WindField for SteadyWind {
    fn wind_enu_mps(&self, pos_enu_m: [f64; 3], _t_s: f64) -> Option<[f64; 3]> {
        let w = crate::wind::SteadyWind::from_config(&self.config)
            .ned_mps(pos_enu_m[2] - self.ground_msl_m);
        Some([w.y, w.x, -w.z])
    }
    fn describe(&self) -> String {
        "steady wind".into()
    }
}

/// A wind field composed of a bounded one (airwake) inside and nothing outside: leaving it is
/// reported. (Kept as a type so the vehicle can hold `Box<dyn WindField>` for either.)
pub type BoxedWind = Box<dyn WindField>;

/// The scene's airwake tables, each attached to its building (placed at the building's pose,
/// scaled and turned to the scene wind: [`crate::airwake::AttachedAirwake`]), as one wind field.
///
/// Sampling is trilinear in space and linear in time between the table's frames, from the
/// finest nested table that holds the point (blended into the base table near its faces), every
/// tick at every point asked for (the CG and the nine hubs): one sample is two 8-node
/// trilinear blends of `f32` data (four in a blend band, < 0.2 µs), so sub-rating it would save
/// nothing measurable while aliasing the wake's eddies, which the rotors pass through in a
/// tenth of a second at the 0.5 m spacing of the fine tables.
///
/// A point inside several tables takes the first (scene order). A point outside every table is
/// `None`: the vehicle ends the run with `LeftDomain` and the time.
#[derive(Debug, Clone)]
pub struct AirwakeWind {
    pub wakes: Vec<(String, crate::airwake::AttachedAirwake)>,
}

impl WindField for AirwakeWind {
    #[inline]
    fn wind_enu_mps(&self, pos_enu_m: [f64; 3], t_s: f64) -> Option<[f64; 3]> {
        self.wakes
            .iter()
            .find_map(|(_, w)| w.wind_enu_mps(pos_enu_m, t_s))
    }
    fn describe(&self) -> String {
        let names: Vec<String> = self.wakes.iter().map(|(n, _)| format!("`{n}`")).collect();
        format!("airwake table of building {}", names.join(", "))
    }
}
