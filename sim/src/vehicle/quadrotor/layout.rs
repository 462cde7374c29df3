//! How a recording of the quadrotor vehicle opens in the viewer: the tabs of plots beside the 3D
//! scene and the events (`crate::recorder::layout`); every path is a recorded series (checked by
//! `tests/tests/recordings.rs`).

use crate::recorder::layout::{Layout, flight_layout};

pub(super) fn layout() -> Layout {
    let p = Layout::plot;
    flight_layout(vec![
        (
            "Flight",
            Layout::grid(
                2,
                vec![
                    p(
                        "Altitude MSL and above ground (m)",
                        &["vehicle/alt_msl_m", "vehicle/height_above_ground_m"],
                    ),
                    p(
                        "Speeds (m/s)",
                        &[
                            "vehicle/airspeed_mps",
                            "vehicle/ground_speed_mps",
                            "vehicle/vertical_speed_mps",
                        ],
                    ),
                    p(
                        "Distance (m)",
                        &["vehicle/distance_flown_m", "vehicle/distance_to_go_m"],
                    ),
                    p(
                        "Tip-path plane (deg)",
                        &["control/tpp_pitch_deg", "control/tpp_bank_deg"],
                    ),
                ],
            ),
        ),
        (
            "Energy",
            Layout::grid(
                2,
                vec![
                    p(
                        "Power (kW)",
                        &["power/electric_kw", "power/shaft_kw", "battery/power_kw"],
                    ),
                    p(
                        "Power breakdown (kW)",
                        &[
                            "power/induced_kw",
                            "power/profile_kw",
                            "power/parasite_kw",
                            "power/climb_kw",
                        ],
                    ),
                    p("State of charge", &["battery/soc"]),
                    p("Pack voltage (V)", &["battery/voltage_v"]),
                    p("Pack current (A)", &["battery/current_a"]),
                ],
            ),
        ),
        (
            "Thermal",
            p("Battery temperature (°C)", &["battery/temp_c"]),
        ),
        (
            "Rotor",
            Layout::grid(
                2,
                vec![
                    p("Thrust (N)", &["control/thrust_n"]),
                    p("Advance ratio", &["rotor/advance_ratio"]),
                    p("Induced velocity (m/s)", &["rotor/induced_velocity_mps"]),
                    p("Induced-power factor κ", &["rotor/kappa"]),
                ],
            ),
        ),
    ])
}
