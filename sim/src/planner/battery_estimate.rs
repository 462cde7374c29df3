//! The landing-charge estimate: a route's power profile through the scene's own pack (the same
//! equivalent circuit as the simulation, at its initial charge and temperature), and the
//! open-circuit energy between two charges (reach).

use crate::powertrain::battery::BatteryModel;
use crate::powertrain::battery_ecm::EcmBattery;

#[derive(Debug, Clone)]
pub struct BatteryEstimate {
    pub initial_soc: f64,
    pub pack: EcmBattery,
}

impl BatteryEstimate {
    pub fn from_battery(b: &EcmBattery, initial_soc: f64) -> Self {
        Self {
            initial_soc,
            pack: b.clone(),
        }
    }

    /// Open-circuit energy of one unit of SOC at `soc`, J.
    fn j_per_soc(&self, soc: f64) -> f64 {
        self.pack.ocv_at(soc.clamp(0.0, 1.0)) * self.pack.capacity_ah() * 3600.0
    }

    /// The charge after drawing each `(terminal power W, duration s)` in turn, stepped through
    /// the pack's equivalent circuit every second (polarisation and ohmic loss included;
    /// temperature held). Below zero once the pack cannot deliver the power: extrapolated
    /// from the open-circuit energy still asked for.
    pub fn soc_after_profile(&self, profile: &[(f64, f64)]) -> f64 {
        let mut b = self.pack.clone();
        let mut short_j = 0.0;
        for &(p, t) in profile {
            let mut left = t;
            while left > 0.0 {
                let dt = left.min(1.0);
                match b.current_for_power(p) {
                    Some(i) => b.step_current(i, dt),
                    None => short_j += p * dt,
                }
                left -= dt;
            }
        }
        b.soc() - short_j / self.j_per_soc(0.0).max(1.0)
    }

    /// Open-circuit energy between two charges (0 when `soc_to ≥ soc_from`), J.
    pub fn energy_between_j(&self, soc_from: f64, soc_to: f64) -> f64 {
        if soc_to >= soc_from {
            return 0.0;
        }
        let n = 200;
        let ds = (soc_from - soc_to) / n as f64;
        (0..n)
            .map(|i| self.j_per_soc(soc_to + (i as f64 + 0.5) * ds) * ds)
            .sum()
    }

    /// The charge after `energy_j` of open-circuit energy drawn from `soc_from` (below zero
    /// when more is asked than the pack holds).
    pub fn soc_after_energy(&self, soc_from: f64, energy_j: f64) -> f64 {
        let (mut s, mut need, ds) = (soc_from, energy_j.max(0.0), 1e-4);
        while need > 0.0 && s > 0.0 {
            let de = self.j_per_soc(s - 0.5 * ds) * ds;
            if de >= need {
                return s - ds * need / de;
            }
            need -= de;
            s -= ds;
        }
        s.max(0.0) - need / self.j_per_soc(0.0).max(1.0)
    }
}
