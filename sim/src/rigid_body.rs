//! 6-DoF rigid body over a flat Earth (Stengel, *Flight Dynamics*, §3.2 equations of motion).
//!
//! Twelve named states — body velocity `[u v w]`, Earth position `[X Y Z]` (NED), body rates
//! `[p q r]`, Euler angles `[φ θ ψ]` (3-2-1) — no magic indices. The body moves relative to the
//! air mass; the wind is added to the ground displacement (`ṗ_ned = ned_from_body·v_air + wind`),
//! which is the reference study's model and the classic flat-Earth wind formulation.

use nalgebra::{Matrix3, Rotation3, Vector3};

/// Mass properties about the centre of gravity, body axes (x forward, y right, z down).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MassProperties {
    pub mass_kg: f64,
    /// Inertia tensor, kg·m² (Ixz enters with the usual sign convention: `I = [[Ixx,0,-Ixz],...]`).
    pub inertia_kg_m2: Matrix3<f64>,
    inertia_inv: Matrix3<f64>,
}

impl MassProperties {
    /// From principal-axis style inputs (Ixx, Iyy, Izz, Ixz), kg·m². `ixz` is the product of
    /// inertia ∫xz dm; the tensor holds −Ixz off the diagonal.
    pub fn new(mass_kg: f64, ixx: f64, iyy: f64, izz: f64, ixz: f64) -> Self {
        let inertia = Matrix3::new(ixx, 0.0, -ixz, 0.0, iyy, 0.0, -ixz, 0.0, izz);
        Self::from_tensor(mass_kg, inertia)
    }
    /// The same body at another mass with the same mass distribution: the inertia tensor scales
    /// with the mass (how every vehicle class applies a scene's `aircraft.mass_kg` override).
    pub fn scaled_to_mass(&self, mass_kg: f64) -> Self {
        Self::from_tensor(mass_kg, self.inertia_kg_m2 * (mass_kg / self.mass_kg))
    }
    pub fn from_tensor(mass_kg: f64, inertia_kg_m2: Matrix3<f64>) -> Self {
        let inertia_inv = inertia_kg_m2
            .try_inverse()
            .unwrap_or_else(Matrix3::identity);
        Self {
            mass_kg,
            inertia_kg_m2,
            inertia_inv,
        }
    }
    pub fn inertia_inv(&self) -> &Matrix3<f64> {
        &self.inertia_inv
    }
}

/// The twelve states.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RigidBodyState {
    /// Velocity of the body relative to the air mass, body axes `[u v w]`, m/s.
    pub vel_body_mps: Vector3<f64>,
    /// Position of the centre of gravity, local NED, m (`z = −alt_msl_m`).
    pub pos_ned_m: Vector3<f64>,
    /// Body angular rates `[p q r]`, rad/s.
    pub omega_body_rad_s: Vector3<f64>,
    /// Euler angles `[φ θ ψ]` (roll, pitch, yaw; 3-2-1 sequence), rad.
    pub euler_rad: Vector3<f64>,
}

/// Time derivative of [`RigidBodyState`] (same layout, per second).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RigidBodyDerivative {
    pub vel_body_dot: Vector3<f64>,
    pub pos_ned_dot: Vector3<f64>,
    pub omega_body_dot: Vector3<f64>,
    pub euler_dot: Vector3<f64>,
}

/// Sum of external forces and moments about the CG, body axes (gravity excluded; it is added here).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Wrench {
    pub force_body_n: Vector3<f64>,
    pub moment_body_nm: Vector3<f64>,
}

impl std::ops::Add for Wrench {
    type Output = Wrench;
    fn add(self, o: Wrench) -> Wrench {
        Wrench {
            force_body_n: self.force_body_n + o.force_body_n,
            moment_body_nm: self.moment_body_nm + o.moment_body_nm,
        }
    }
}
impl std::ops::AddAssign for Wrench {
    fn add_assign(&mut self, o: Wrench) {
        self.force_body_n += o.force_body_n;
        self.moment_body_nm += o.moment_body_nm;
    }
}

impl RigidBodyState {
    pub fn zero() -> Self {
        Self {
            vel_body_mps: Vector3::zeros(),
            pos_ned_m: Vector3::zeros(),
            omega_body_rad_s: Vector3::zeros(),
            euler_rad: Vector3::zeros(),
        }
    }
    /// Rotation taking body-axis vectors to NED: `v_ned = ned_from_body · v_body`.
    pub fn ned_from_body(&self) -> Rotation3<f64> {
        Rotation3::from_euler_angles(self.euler_rad.x, self.euler_rad.y, self.euler_rad.z)
    }
    pub fn alt_msl_m(&self) -> f64 {
        -self.pos_ned_m.z
    }
    /// Airspeed (true), m/s.
    pub fn tas_mps(&self) -> f64 {
        self.vel_body_mps.norm()
    }
    /// Angle of attack α = atan2(w, u), rad.
    pub fn alpha_rad(&self) -> f64 {
        self.vel_body_mps.z.atan2(self.vel_body_mps.x)
    }
    /// Sideslip β = asin(v / V), rad.
    pub fn beta_rad(&self) -> f64 {
        let v = self.tas_mps();
        if v < 1e-9 {
            0.0
        } else {
            (self.vel_body_mps.y / v).clamp(-1.0, 1.0).asin()
        }
    }
    pub fn is_finite(&self) -> bool {
        self.vel_body_mps.iter().all(|x| x.is_finite())
            && self.pos_ned_m.iter().all(|x| x.is_finite())
            && self.omega_body_rad_s.iter().all(|x| x.is_finite())
            && self.euler_rad.iter().all(|x| x.is_finite())
    }

    /// Stengel's flat-Earth equations: returns the state derivative for a wrench (gravity added
    /// here) and a steady wind (NED, m/s).
    pub fn derivative(
        &self,
        mass: &MassProperties,
        wrench: &Wrench,
        gravity_mps2: f64,
        wind_ned_mps: &Vector3<f64>,
    ) -> RigidBodyDerivative {
        let ned_from_body = self.ned_from_body();
        let body_from_ned = ned_from_body.inverse();
        let g_body = body_from_ned * Vector3::new(0.0, 0.0, gravity_mps2);
        let v = self.vel_body_mps;
        let w = self.omega_body_rad_s;
        let vel_body_dot = wrench.force_body_n / mass.mass_kg + g_body - w.cross(&v);
        let pos_ned_dot = ned_from_body * v + wind_ned_mps;
        let i = &mass.inertia_kg_m2;
        let omega_body_dot = mass.inertia_inv() * (wrench.moment_body_nm - w.cross(&(i * w)));
        let (phi, theta) = (self.euler_rad.x, self.euler_rad.y);
        let (sphi, cphi) = phi.sin_cos();
        let (ttheta, ctheta) = (theta.tan(), theta.cos());
        let euler_dot = Vector3::new(
            w.x + (w.y * sphi + w.z * cphi) * ttheta,
            w.y * cphi - w.z * sphi,
            (w.y * sphi + w.z * cphi) / ctheta,
        );
        RigidBodyDerivative {
            vel_body_dot,
            pos_ned_dot,
            omega_body_dot,
            euler_dot,
        }
    }

    /// `self + dt·d` (used by the integrators).
    pub fn advanced(&self, d: &RigidBodyDerivative, dt_s: f64) -> Self {
        Self {
            vel_body_mps: self.vel_body_mps + d.vel_body_dot * dt_s,
            pos_ned_m: self.pos_ned_m + d.pos_ned_dot * dt_s,
            omega_body_rad_s: self.omega_body_rad_s + d.omega_body_dot * dt_s,
            euler_rad: self.euler_rad + d.euler_dot * dt_s,
        }
    }

    /// Rotational kinetic energy ½ωᵀIω, J.
    pub fn rotational_energy_j(&self, mass: &MassProperties) -> f64 {
        0.5 * self
            .omega_body_rad_s
            .dot(&(mass.inertia_kg_m2 * self.omega_body_rad_s))
    }
    /// Angular momentum in NED, kg·m²/s.
    pub fn angular_momentum_ned(&self, mass: &MassProperties) -> Vector3<f64> {
        self.ned_from_body() * (mass.inertia_kg_m2 * self.omega_body_rad_s)
    }
}

impl RigidBodyDerivative {
    pub fn scaled_sum(parts: &[(&RigidBodyDerivative, f64)]) -> RigidBodyDerivative {
        let mut out = RigidBodyDerivative {
            vel_body_dot: Vector3::zeros(),
            pos_ned_dot: Vector3::zeros(),
            omega_body_dot: Vector3::zeros(),
            euler_dot: Vector3::zeros(),
        };
        for (d, k) in parts {
            out.vel_body_dot += d.vel_body_dot * *k;
            out.pos_ned_dot += d.pos_ned_dot * *k;
            out.omega_body_dot += d.omega_body_dot * *k;
            out.euler_dot += d.euler_dot * *k;
        }
        out
    }
}
