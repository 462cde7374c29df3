//! Test doubles for the lift+cruise integration tests (never shipped as models): an ideal
//! speed-controlled drive, an ideal battery, and an analytic building wake. The real models are
//! `powertrain::lift_motor`, `powertrain::evtol_pack` and `airwake`.
#![allow(dead_code)]

use std::path::Path;
use std::sync::Arc;
use voltwake_sim::airframe::lift_cruise::{LiftCruiseAsset, N_ROTORS};
use voltwake_sim::scenario::{LoadedScene, load_scene, load_scene_str};
use voltwake_sim::vehicle::contact::FlatGround;
use voltwake_sim::vehicle::lift_cruise::env::{DriveSample, PackModel, RotorDriveModel, WindField};
use voltwake_sim::vehicle::lift_cruise::{
    Components, Environment, LiftCruiseError, LiftCruiseSim, build_with,
};

/// Speed controller (PI on ω) + shaft inertia + torque ceiling; constant efficiency.
#[derive(Debug)]
pub struct IdealDriveDouble {
    pub omega: f64,
    pub omega_cmd: f64,
    pub inertia: f64,
    pub rated_torque: f64,
    pub fraction: f64,
    pub integ: f64,
    pub eta: f64,
}

impl RotorDriveModel for IdealDriveDouble {
    fn set_rpm_command(&mut self, rpm: f64) {
        self.omega_cmd = rpm * std::f64::consts::TAU / 60.0;
    }
    fn set_torque_limit_fraction(&mut self, f: f64) {
        self.fraction = f;
    }
    fn torque_limit_nm(&self) -> f64 {
        self.rated_torque * self.fraction
    }
    fn omega_rad_s(&self) -> f64 {
        self.omega
    }
    fn step(&mut self, aero: f64, v: f64, _c: f64, _a: f64, dt: f64) -> DriveSample {
        // PI speed loop, bandwidth 20 rad/s on the shaft inertia
        let e = self.omega_cmd - self.omega;
        let kp = 40.0 * self.inertia;
        let ki = 400.0 * self.inertia;
        let lim = self.torque_limit_nm();
        let raw = aero + kp * e + self.integ + ki * e * dt;
        let limited = raw > lim;
        if !limited {
            self.integ += ki * e * dt;
        }
        let tau = raw.clamp(-lim, lim);
        self.omega += (tau - aero) / self.inertia * dt;
        let shaft = tau * self.omega;
        let dc = shaft / self.eta;
        DriveSample {
            omega_rad_s: self.omega,
            motor_torque_nm: tau,
            dc_power_w: dc,
            dc_current_a: dc / v.max(1.0),
            shaft_power_w: shaft,
            winding_temp_c: 40.0,
            torque_limited: limited,
            ..Default::default()
        }
    }
}

#[derive(Debug)]
pub struct IdealPackDouble {
    pub energy_j: f64,
    pub capacity_j: f64,
    pub ocv: f64,
    pub r: f64,
}

impl PackModel for IdealPackDouble {
    fn step(&mut self, i: f64, _amb: f64, dt: f64) {
        self.energy_j -= self.terminal_voltage_v(i) * i * dt;
    }
    fn terminal_voltage_v(&self, i: f64) -> f64 {
        self.ocv - self.r * i
    }
    fn soc(&self) -> f64 {
        self.energy_j / self.capacity_j
    }
    fn temp_c(&self) -> f64 {
        25.0
    }
    fn available_energy_kwh(&self) -> f64 {
        self.energy_j / 3.6e6
    }
    fn exhausted(&self) -> bool {
        self.energy_j <= 0.0
    }
}

pub fn components(
    _a: &LiftCruiseAsset,
    _p: &Path,
    omega: &[f64; N_ROTORS],
    _s: &LoadedScene,
    _ambient_c: f64,
) -> Result<Components, LiftCruiseError> {
    let drives: Vec<Box<dyn RotorDriveModel>> = (0..N_ROTORS)
        .map(|i| {
            Box::new(IdealDriveDouble {
                omega: omega[i],
                omega_cmd: omega[i],
                inertia: if i == 8 { 8.0 } else { 15.0 },
                // lift: 1.65 × the ≈ 606 N·m hover torque, so a 50 % fault (500 N·m) really limits
                rated_torque: if i == 8 { 2500.0 } else { 1000.0 },
                fraction: 1.0,
                integ: 0.0,
                eta: 0.926,
            }) as Box<dyn RotorDriveModel>
        })
        .collect();
    Ok(Components {
        drives,
        pack: Box::new(IdealPackDouble {
            energy_j: 137.0 * 3.6e6,
            capacity_j: 137.0 * 3.6e6,
            ocv: 800.0,
            r: 0.05,
        }),
        bus_voltage_v: 800.0,
    })
}

/// Analytic wake of a 40 × 40 × 30 m block at the origin in a wind from the north: the free
/// stream, slowed in the lee (south) with a shear layer at roof height, bounded to a box so that
/// leaving it is reported (like a table).
#[derive(Debug, Clone)]
pub struct AnalyticWakeDouble {
    pub speed_mps: f64,
    /// Box of validity: [east min, east max], [north min, north max], top, m.
    pub east: [f64; 2],
    pub north: [f64; 2],
    pub top_m: f64,
}

impl WindField for AnalyticWakeDouble {
    fn wind_enu_mps(&self, p: [f64; 3], t: f64) -> Option<[f64; 3]> {
        if p[0] < self.east[0]
            || p[0] > self.east[1]
            || p[1] < self.north[0]
            || p[1] > self.north[1]
            || p[2] > self.top_m
            || p[2] < 0.0
        {
            return None;
        }
        // lee deficit behind (south of) the block, decaying downstream and above the roof
        let behind = (-p[1] - 20.0).max(0.0);
        let lateral = (-(p[0] / 25.0).powi(2)).exp();
        let vertical = 1.0 / (1.0 + ((p[2] - 30.0).max(0.0) / 8.0).powi(2));
        let deficit = 0.6
            * lateral
            * vertical
            * (-behind / 60.0).exp()
            * if p[1] < -20.0 { 1.0 } else { 0.0 };
        // small unsteady gust (deterministic)
        let gust = 0.3 * (0.9 * t + 0.05 * p[1]).sin();
        Some([
            0.2 * gust,
            -self.speed_mps * (1.0 - deficit) + gust,
            0.1 * gust,
        ])
    }
    fn describe(&self) -> String {
        "analytic wake test double".into()
    }
}

pub fn wake() -> AnalyticWakeDouble {
    AnalyticWakeDouble {
        speed_mps: 10.0 * 1852.0 / 3600.0,
        east: [-80.0, 80.0],
        north: [-120.0, 60.0],
        top_m: 90.0,
    }
}

pub fn root() -> std::path::PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

pub fn scene(name: &str) -> LoadedScene {
    load_scene(&root().join("scenes").join(name)).unwrap_or_else(|e| panic!("{e}"))
}

/// A scene text with `{ASSET}` replaced, loaded as if it sat in `scenes/`.
pub fn scene_text(text: &str) -> Result<LoadedScene, voltwake_sim::scenario::SceneError> {
    load_scene_str(text, &root().join("scenes").join("test_inline.toml"))
}

pub fn build(
    loaded: &LoadedScene,
    wind: Box<dyn WindField>,
) -> Result<LiftCruiseSim, LiftCruiseError> {
    build_with(
        loaded,
        Environment {
            wind,
            ground: Arc::new(FlatGround(0.0)),
        },
        &components,
    )
}

pub fn calm(loaded: &LoadedScene) -> Box<dyn WindField> {
    Box::new(voltwake_sim::vehicle::lift_cruise::env::SteadyWind {
        config: loaded.scene.wind,
        ground_msl_m: 0.0,
    })
}
