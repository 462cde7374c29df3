//! Lift+cruise mission calculator (SPEC §3): trims each mission element and tabulates steady
//! shaft power per leading-edge lift rotor, per trailing-edge lift rotor and for the pusher,
//! with the element's duration and battery energy; and the multi-leg design mission over
//! terrain that sizes the battery ([`DesignMissionSim`], a quasi-steady [`Simulation`]).
//!
//! Elements below the asset's wing-borne speed are trimmed rotor-borne (lift rotors carry the
//! weight at level attitude, the pusher the drag); at and above it wing-borne (lift rotors
//! stopped; pitch, pusher collective and elevator trimmed). Battery energy is shaft energy over
//! the drive efficiency of the asset.
//!
//! Standard element durations of the table (documented assumptions, the design mission uses its
//! own geometry): hover 60 s; vertical climbs/descent through 50 ft; forward climb and descent
//! through 950 ft (50 → 1,000 ft AGL); cruises over 25 nm.

use crate::airframe::lift_cruise::{LiftCruiseAirframe, N_LIFT, PUSHER};
use crate::atmosphere::Atmosphere;
use crate::units::{fpm_to_mps, ft_to_m, kt_to_mps, nmi_to_m};
use crate::vehicle::lift_cruise::trim::{TrimError, TrimResult, trim_rotor_borne, trim_wing_borne};
use nalgebra::Vector3;
use serde::Serialize;

/// One row of the element table.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ElementPower {
    pub name: String,
    pub le_rotor_power_kw: f64,
    pub te_rotor_power_kw: f64,
    pub pusher_power_kw: f64,
    pub duration_s: f64,
    pub energy_kwh: f64,
}

/// A steady flight condition.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Condition {
    /// True airspeed, m/s, and climb rate (up), m/s.
    pub tas_mps: f64,
    pub climb_mps: f64,
    pub alt_msl_m: f64,
}

/// Steady powers of a condition: (LE per rotor, TE per rotor, pusher), W, and the trim.
pub fn steady_power(
    af: &LiftCruiseAirframe,
    mass_kg: f64,
    atm: &Atmosphere,
    c: &Condition,
    what: &str,
) -> Result<([f64; 3], TrimResult), TrimError> {
    let air = atm.at(c.alt_msl_m);
    let rho = air.density_kg_m3;
    let eas = crate::atmosphere::eas_from_tas(c.tas_mps, &air);
    let wingborne = eas >= kt_to_mps(af.asset.mission.wingborne_above_keas);
    let trim = if wingborne {
        let gamma = (c.climb_mps / c.tas_mps.max(1e-6)).clamp(-1.0, 1.0).asin();
        trim_wing_borne(af, mass_kg, rho, c.tas_mps, gamma, what)?
    } else {
        let horiz = (c.tas_mps.powi(2) - c.climb_mps.powi(2)).max(0.0).sqrt();
        let v_air = Vector3::new(horiz, 0.0, -c.climb_mps);
        trim_rotor_borne(af, mass_kg, rho, v_air, &[Vector3::zeros(); 9], what)?
    };
    let (mut le, mut te, mut nle, mut nte) = (0.0, 0.0, 0, 0);
    for (i, inst) in af.installs.iter().enumerate().take(N_LIFT) {
        if inst.pos_body_m.x > 0.0 {
            le += trim.loads[i].power_w;
            nle += 1;
        } else {
            te += trim.loads[i].power_w;
            nte += 1;
        }
    }
    Ok((
        [
            le / nle.max(1) as f64,
            te / nte.max(1) as f64,
            trim.loads[PUSHER].power_w,
        ],
        trim,
    ))
}

/// Battery power of a condition, W (shaft power of all rotors over the drive efficiency).
pub fn battery_power_w(af: &LiftCruiseAirframe, p: &[f64; 3]) -> f64 {
    (4.0 * p[0] + 4.0 * p[1] + p[2]).max(0.0) / af.asset.mission.drive_efficiency
}

/// The standard element table at sea level (ISA+ΔT).
pub fn element_table(
    af: &LiftCruiseAirframe,
    mass_kg: f64,
    atm: &Atmosphere,
) -> Result<Vec<ElementPower>, TrimError> {
    let climb_h = ft_to_m(950.0);
    let vert_h = ft_to_m(50.0);
    let cruise_d = nmi_to_m(25.0);
    let rows: [(&str, f64, f64, f64, f64); 8] = [
        // name, TAS kt, climb fpm, mean altitude ft, duration s
        ("hover", 0.0, 0.0, 0.0, 60.0),
        (
            "vertical_climb_350fpm",
            0.0,
            350.0,
            25.0,
            vert_h / fpm_to_mps(350.0),
        ),
        (
            "vertical_climb_500fpm",
            0.0,
            500.0,
            25.0,
            vert_h / fpm_to_mps(500.0),
        ),
        (
            "forward_climb_80kt_200fpm",
            80.0,
            200.0,
            525.0,
            climb_h / fpm_to_mps(200.0),
        ),
        (
            "cruise_100kt",
            100.0,
            0.0,
            1000.0,
            cruise_d / kt_to_mps(100.0),
        ),
        (
            "cruise_120kt",
            120.0,
            0.0,
            1000.0,
            cruise_d / kt_to_mps(120.0),
        ),
        (
            "descent_80kt_200fpm",
            80.0,
            -200.0,
            525.0,
            climb_h / fpm_to_mps(200.0),
        ),
        (
            "vertical_descent_125fpm",
            0.0,
            -125.0,
            25.0,
            vert_h / fpm_to_mps(125.0),
        ),
    ];
    let mut out = vec![];
    for (name, kt, fpm, alt_ft, dur) in rows {
        let c = Condition {
            tas_mps: kt_to_mps(kt).max(fpm_to_mps(fpm).abs()),
            climb_mps: fpm_to_mps(fpm),
            alt_msl_m: ft_to_m(alt_ft),
        };
        let (p, _) = steady_power(af, mass_kg, atm, &c, name)?;
        out.push(ElementPower {
            name: name.into(),
            le_rotor_power_kw: p[0] / 1000.0,
            te_rotor_power_kw: p[1] / 1000.0,
            pusher_power_kw: p[2] / 1000.0,
            duration_s: dur,
            energy_kwh: battery_power_w(af, &p) * dur / 3.6e6,
        });
    }
    Ok(out)
}

pub use design::DesignMissionSim;

mod design {
    use super::*;
    use crate::recorder::{MemoryRecorder, Recorder};
    use crate::runner::{Outcome, Simulation, Step};
    use crate::scenario::LoadedScene;
    use crate::time::Clock;
    use crate::vehicle::contact::GroundHeight;
    use crate::vehicle::lift_cruise::{LiftCruiseError, load_asset};
    use serde_json::json;
    use std::sync::Arc;

    /// One phase of a leg.
    #[derive(Debug, Clone, Copy, PartialEq)]
    enum Phase {
        HoverDep,
        VertClimb,
        FwdClimb,
        Cruise,
        Descent,
        VertDescent,
        HoverArr,
    }

    #[derive(Debug, Clone)]
    struct Leg {
        from: String,
        to: String,
        from_en: [f64; 2],
        to_en: [f64; 2],
        distance_m: f64,
        from_ground_m: f64,
        to_ground_m: f64,
        energy_j: f64,
        duration_s: f64,
        min_agl_m: f64,
        max_agl_m: f64,
        cruise_alt_sum: f64,
        cruise_n: u64,
        terrain_checked: u64,
        terrain_missing: u64,
    }

    /// The quasi-steady design mission: at each step the element of the present phase is
    /// trimmed at the present altitude and speed and its battery power integrated.
    pub struct DesignMissionSim {
        af: LiftCruiseAirframe,
        mass_kg: f64,
        atm: Atmosphere,
        ground: Arc<dyn GroundHeight>,
        mission: crate::scenario::evtol::DesignMission,
        legs: Vec<Leg>,
        leg: usize,
        phase: Phase,
        phase_t: f64,
        along_m: f64,
        alt_msl_m: f64,
        power_w: f64,
        p_split: [f64; 3],
        energy_j: f64,
        elements: Vec<ElementPower>,
        failed: Option<String>,
        t_s: f64,
        /// The common metrics (distance, battery energy, path), per step.
        log: crate::metrics::FlightLog,
        terrain: crate::vehicle::terrain_view::TerrainView,
    }

    impl DesignMissionSim {
        /// With the scene's terrain (`terrain.sources`; flat at 0 m MSL without any).
        pub fn build(loaded: &LoadedScene) -> Result<Self, LiftCruiseError> {
            let env = crate::vehicle::lift_cruise::scene_environment(loaded)?;
            let mut sim = Self::build_with_ground(loaded, env.ground)?;
            sim.terrain = crate::vehicle::terrain_view::TerrainView::for_scene(loaded)
                .map_err(LiftCruiseError::Model)?;
            Ok(sim)
        }

        /// With an explicit terrain (the real DEM in the scenes; a synthetic one in tests).
        pub fn build_with_ground(
            loaded: &LoadedScene,
            ground: Arc<dyn GroundHeight>,
        ) -> Result<Self, LiftCruiseError> {
            let file = loaded.path.display().to_string();
            let scene = &loaded.scene;
            let m = scene
                .evtol
                .as_ref()
                .and_then(|e| e.design_mission.clone())
                .ok_or_else(|| LiftCruiseError::Invalid {
                    file: file.clone(),
                    field: "evtol.design_mission".into(),
                    message: "missing".into(),
                })?;
            let (asset, path) = load_asset(loaded)?;
            let af = LiftCruiseAirframe::new(asset, &path.display().to_string())?;
            let mass_kg = scene.aircraft.mass_kg.unwrap_or(af.asset.mass.mass_kg);
            let atm = Atmosphere::with_delta(scene.atmosphere.isa_delta_c);
            let frame = crate::frames::LocalFrame::new(scene.origin.lat_deg, scene.origin.lon_deg);
            let at = |n: &str| -> [f64; 2] {
                let (lat, lon) = scene
                    .airports
                    .iter()
                    .find(|a| a.ident == n)
                    .map(|a| (a.lat_deg, a.lon_deg))
                    .or_else(|| {
                        scene
                            .waypoints
                            .iter()
                            .find(|w| w.name == n)
                            .map(|w| (w.lat_deg, w.lon_deg))
                    })
                    .expect("validated");
                let (e, no) = frame.en_from_latlon(lat, lon);
                [e, no]
            };
            let legs = m
                .legs
                .iter()
                .map(|l| {
                    let (a, b) = (at(&l.from), at(&l.to));
                    let g = |p: [f64; 2]| ground.height_msl_m(p[0], p[1]).unwrap_or(0.0);
                    Leg {
                        from: l.from.clone(),
                        to: l.to.clone(),
                        from_en: a,
                        to_en: b,
                        distance_m: ((b[0] - a[0]).powi(2) + (b[1] - a[1]).powi(2)).sqrt(),
                        from_ground_m: g(a),
                        to_ground_m: g(b),
                        energy_j: 0.0,
                        duration_s: 0.0,
                        min_agl_m: f64::INFINITY,
                        max_agl_m: f64::NEG_INFINITY,
                        cruise_alt_sum: 0.0,
                        cruise_n: 0,
                        terrain_checked: 0,
                        terrain_missing: 0,
                    }
                })
                .collect::<Vec<_>>();
            let elements =
                element_table(&af, mass_kg, &atm).map_err(|source| LiftCruiseError::Trim {
                    file: file.clone(),
                    source,
                })?;
            let alt0 = legs[0].from_ground_m;
            let start = [legs[0].from_en[0], legs[0].from_en[1], alt0];
            Ok(Self {
                af,
                mass_kg,
                atm,
                ground,
                mission: m,
                legs,
                leg: 0,
                phase: Phase::HoverDep,
                phase_t: 0.0,
                along_m: 0.0,
                alt_msl_m: alt0,
                power_w: 0.0,
                p_split: [0.0; 3],
                energy_j: 0.0,
                elements,
                failed: None,
                t_s: 0.0,
                // a quasi-steady calculation: no temperatures
                log: crate::metrics::FlightLog::new(start, Vec::new(), &[]),
                terrain: crate::vehicle::terrain_view::TerrainView::none(),
            })
        }

        fn terrain_at(&mut self, along: f64) -> f64 {
            let l = &mut self.legs[self.leg];
            let f = (along / l.distance_m.max(1.0)).clamp(0.0, 1.0);
            let e = l.from_en[0] + f * (l.to_en[0] - l.from_en[0]);
            let n = l.from_en[1] + f * (l.to_en[1] - l.from_en[1]);
            l.terrain_checked += 1;
            match self.ground.height_msl_m(e, n) {
                Some(h) => h,
                None => {
                    l.terrain_missing += 1;
                    0.0
                }
            }
        }

        /// Advance the quasi-steady state by `dt`.
        /// Position along the present leg, local ENU, m.
        fn pos_enu_m(&self) -> [f64; 3] {
            let l = &self.legs[self.leg];
            let f = (self.along_m / l.distance_m.max(1.0)).clamp(0.0, 1.0);
            [
                l.from_en[0] + f * (l.to_en[0] - l.from_en[0]),
                l.from_en[1] + f * (l.to_en[1] - l.from_en[1]),
                self.alt_msl_m,
            ]
        }

        fn advance(&mut self, dt: f64) -> Result<bool, String> {
            let before = self.pos_enu_m();
            let m = self.mission.clone();
            let v80 = kt_to_mps(80.0);
            let vc = kt_to_mps(m.cruise_speed_kt);
            let trans = ft_to_m(m.transition_agl_ft);
            let (min_agl, max_agl) = (ft_to_m(m.cruise_min_agl_ft), ft_to_m(m.cruise_max_agl_ft));
            let target_agl = 0.5 * (min_agl + max_agl);
            let l = self.legs[self.leg].clone();
            // distance needed to descend from cruise to the transition height at 80 kt, −200 fpm
            let (cond, next): (Condition, bool) = match self.phase {
                Phase::HoverDep | Phase::HoverArr => {
                    let done = self.phase_t + dt >= m.hover_s;
                    (
                        Condition {
                            tas_mps: 0.0,
                            climb_mps: 0.0,
                            alt_msl_m: self.alt_msl_m,
                        },
                        done,
                    )
                }
                Phase::VertClimb => {
                    let c = fpm_to_mps(500.0);
                    self.alt_msl_m += c * dt;
                    (
                        Condition {
                            tas_mps: c,
                            climb_mps: c,
                            alt_msl_m: self.alt_msl_m,
                        },
                        self.alt_msl_m >= l.from_ground_m + trans,
                    )
                }
                Phase::FwdClimb => {
                    let c = fpm_to_mps(200.0);
                    self.alt_msl_m += c * dt;
                    self.along_m += v80 * dt;
                    let ground = self.terrain_at(self.along_m);
                    (
                        Condition {
                            tas_mps: v80,
                            climb_mps: c,
                            alt_msl_m: self.alt_msl_m,
                        },
                        self.alt_msl_m - ground >= min_agl,
                    )
                }
                Phase::Cruise => {
                    // terrain following inside the AGL band, ±200 fpm
                    self.along_m += vc * dt;
                    let ahead = self
                        .terrain_at(self.along_m + 1500.0)
                        .max(self.terrain_at(self.along_m));
                    let want = ahead + target_agl;
                    let rate = ((want - self.alt_msl_m) / 30.0)
                        .clamp(-fpm_to_mps(200.0), fpm_to_mps(200.0));
                    self.alt_msl_m += rate * dt;
                    let ground = self.terrain_at(self.along_m);
                    let agl = self.alt_msl_m - ground;
                    let lg = &mut self.legs[self.leg];
                    lg.min_agl_m = lg.min_agl_m.min(agl);
                    lg.max_agl_m = lg.max_agl_m.max(agl);
                    lg.cruise_alt_sum += self.alt_msl_m;
                    lg.cruise_n += 1;
                    let h_desc = self.alt_msl_m - (l.to_ground_m + trans);
                    let d_desc = h_desc / fpm_to_mps(200.0) * v80;
                    (
                        Condition {
                            tas_mps: vc,
                            climb_mps: rate,
                            alt_msl_m: self.alt_msl_m,
                        },
                        self.along_m + d_desc >= l.distance_m,
                    )
                }
                Phase::Descent => {
                    let c = fpm_to_mps(200.0);
                    self.alt_msl_m -= c * dt;
                    self.along_m += v80 * dt;
                    (
                        Condition {
                            tas_mps: v80,
                            climb_mps: -c,
                            alt_msl_m: self.alt_msl_m,
                        },
                        self.alt_msl_m <= l.to_ground_m + trans,
                    )
                }
                Phase::VertDescent => {
                    let c = fpm_to_mps(125.0);
                    self.alt_msl_m = (self.alt_msl_m - c * dt).max(l.to_ground_m);
                    (
                        Condition {
                            tas_mps: c,
                            climb_mps: -c,
                            alt_msl_m: self.alt_msl_m,
                        },
                        self.alt_msl_m <= l.to_ground_m + 1e-6,
                    )
                }
            };
            let (p, _) = steady_power(&self.af, self.mass_kg, &self.atm, &cond, "design mission")
                .map_err(|e| e.to_string())?;
            self.p_split = p;
            self.power_w = battery_power_w(&self.af, &p);
            self.energy_j += self.power_w * dt;
            self.legs[self.leg].energy_j += self.power_w * dt;
            self.legs[self.leg].duration_s += dt;
            let pos = self.pos_enu_m();
            self.log.step(&crate::metrics::StepSample {
                t_end_s: self.t_s,
                dt_s: dt,
                ground_step_m: (pos[0] - before[0]).hypot(pos[1] - before[1]),
                pos_enu_m: pos,
                battery_power_w: self.power_w,
                temps_c: &[],
            });
            self.phase_t += dt;
            if next {
                self.phase_t = 0.0;
                self.phase = match self.phase {
                    Phase::HoverDep => Phase::VertClimb,
                    Phase::VertClimb => Phase::FwdClimb,
                    Phase::FwdClimb => Phase::Cruise,
                    Phase::Cruise => Phase::Descent,
                    Phase::Descent => Phase::VertDescent,
                    Phase::VertDescent => Phase::HoverArr,
                    Phase::HoverArr => {
                        if self.leg + 1 >= self.legs.len() {
                            return Ok(true);
                        }
                        self.leg += 1;
                        self.along_m = 0.0;
                        self.alt_msl_m = self.legs[self.leg].from_ground_m;
                        Phase::HoverDep
                    }
                };
            }
            Ok(false)
        }

        fn reserve_energy_j(&self) -> f64 {
            let c = Condition {
                tas_mps: kt_to_mps(self.mission.cruise_speed_kt),
                climb_mps: 0.0,
                alt_msl_m: ft_to_m(self.mission.cruise_min_agl_ft),
            };
            steady_power(&self.af, self.mass_kg, &self.atm, &c, "reserve cruise")
                .map(|(p, _)| {
                    battery_power_w(&self.af, &p) * self.af.asset.mission.reserve_cruise_min * 60.0
                })
                .unwrap_or(f64::NAN)
        }
    }

    impl Simulation for DesignMissionSim {
        fn dt_s(&self) -> f64 {
            self.mission.step_s
        }
        fn step(&mut self, clock: &Clock) -> Step {
            self.t_s = (clock.tick + 1) as f64 * self.mission.step_s;
            match self.advance(self.mission.step_s) {
                Ok(true) => Step::End(Outcome::Completed { t_s: self.t_s }),
                Ok(false) => Step::Continue,
                Err(e) => {
                    self.failed = Some(e.clone());
                    Step::End(Outcome::Diverged {
                        t_s: self.t_s,
                        what: e,
                    })
                }
            }
        }
        fn record(&self, rec: &mut dyn Recorder) {
            rec.scalar("mission/alt_msl_m", self.alt_msl_m);
            rec.scalar("mission/battery_power_kw", self.power_w / 1000.0);
            rec.scalar("mission/le_rotor_power_kw", self.p_split[0] / 1000.0);
            rec.scalar("mission/te_rotor_power_kw", self.p_split[1] / 1000.0);
            rec.scalar("mission/pusher_power_kw", self.p_split[2] / 1000.0);
            rec.scalar("mission/energy_kwh", self.energy_j / 3.6e6);
            rec.scalar("mission/leg", (self.leg + 1) as f64);
        }
        fn record_static(&self, rec: &mut dyn Recorder) {
            for (i, l) in self.legs.iter().enumerate() {
                rec.static_line_strip(
                    &format!("world/design_mission/leg/{}", i + 1),
                    &[
                        [l.from_en[0], l.from_en[1], l.from_ground_m],
                        [l.to_en[0], l.to_en[1], l.to_ground_m],
                    ],
                    [0, 200, 255, 255],
                );
            }
        }
        fn metrics(
            &self,
            _s: &MemoryRecorder,
            _o: &Outcome,
        ) -> serde_json::Map<String, serde_json::Value> {
            let mi = &self.af.asset.mission;
            let reserve = self.reserve_energy_j();
            let legs: Vec<_> = self
                .legs
                .iter()
                .map(|l| {
                    json!({
                        "from": l.from, "to": l.to,
                        "distance_nm": l.distance_m / 1852.0,
                        "duration_s": l.duration_s,
                        "energy_kwh": l.energy_j / 3.6e6,
                        "cruise_mean_alt_msl_ft": if l.cruise_n > 0 { l.cruise_alt_sum / l.cruise_n as f64 / 0.3048 } else { f64::NAN },
                        "cruise_min_agl_ft": l.min_agl_m / 0.3048,
                        "cruise_max_agl_ft": l.max_agl_m / 0.3048,
                        "terrain_samples": l.terrain_checked,
                        "terrain_samples_without_data": l.terrain_missing,
                    })
                })
                .collect();
            let max_leg = self.legs.iter().map(|l| l.energy_j).fold(0.0, f64::max);
            let need_total = (self.energy_j + reserve) / mi.pack_usable_fraction;
            let need_leg = (max_leg + reserve) / mi.pack_usable_fraction;
            let ref_energy = mi.reference_pack_mass_kg * mi.pack_specific_energy_wh_per_kg * 3600.0;
            let final_soc = 1.0 - self.energy_j / ref_energy.max(1.0);
            let (common, _) = self.log.common(
                &self.terrain,
                self.t_s,
                final_soc,
                (ref_energy - self.energy_j).max(0.0) / 3.6e6,
            );
            let mut m = common.into_map();
            m.insert(
                "elements".into(),
                serde_json::to_value(&self.elements).unwrap_or_default(),
            );
            m.insert("legs".into(), json!(legs));
            m.insert("reserve_energy_kwh".into(), json!(reserve / 3.6e6));
            m.insert("required_pack_energy_kwh".into(), json!(need_total / 3.6e6));
            m.insert(
                "required_pack_mass_kg".into(),
                json!(need_total / 3600.0 / mi.pack_specific_energy_wh_per_kg),
            );
            m.insert(
                "required_pack_energy_per_leg_kwh".into(),
                json!(need_leg / 3.6e6),
            );
            m.insert(
                "required_pack_mass_per_leg_kg".into(),
                json!(need_leg / 3600.0 / mi.pack_specific_energy_wh_per_kg),
            );
            m.insert(
                "reference_pack_mass_kg".into(),
                json!(mi.reference_pack_mass_kg),
            );
            m.insert(
                "reference_pack_energy_kwh".into(),
                json!(ref_energy / 3.6e6),
            );
            m.insert(
                "reference_pack_covers_mission".into(),
                json!(ref_energy >= need_total),
            );
            m.insert(
                "reference_pack_covers_each_leg".into(),
                json!(ref_energy >= need_leg),
            );
            // `final_soc`: the state of charge the reference pack would end the mission at
            // (negative: it cannot)
            if let Some(e) = &self.failed {
                m.insert("error".into(), json!(e));
            }
            m
        }
        fn max_time_s(&self) -> f64 {
            12.0 * 3600.0
        }
        fn output_every_ticks(&self) -> u64 {
            1
        }
    }
}
