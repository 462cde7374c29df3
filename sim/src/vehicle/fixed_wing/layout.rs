//! How a recording of the fixed-wing vehicle opens in the viewer: the tabs of plots beside the 3D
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
                        "Altitude MSL and above terrain (m)",
                        &["flight/alt_msl_m", "flight/alt_agl_m"],
                    ),
                    p("Airspeed (kt IAS) ", &["flight/kias"]),
                    p(
                        "Speeds (m/s)",
                        &["flight/tas_mps", "flight/ground_speed_mps"],
                    ),
                    p("Rate of climb (m/s)", &["flight/rate_of_climb_mps"]),
                    p(
                        "Attitude (deg)",
                        &["flight/pitch_deg", "flight/roll_deg", "flight/alpha_deg"],
                    ),
                    p("Heading (deg)", &["flight/heading_deg"]),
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
                        &["battery/power_kw", "powertrain/shaft_power_kw"],
                    ),
                    p("State of charge", &["battery/soc"]),
                    p("Pack voltage (V)", &["battery/voltage_v"]),
                    p("Pack current (A)", &["battery/current_a"]),
                    p("Available energy (kWh)", &["battery/available_energy_kwh"]),
                ],
            ),
        ),
        (
            "Thermal",
            p(
                "Temperatures (°C)",
                &[
                    "thermal/battery_temp_c",
                    "thermal/motor_temp_c",
                    "thermal/inverter_temp_c",
                ],
            ),
        ),
        (
            "Powertrain",
            Layout::grid(
                2,
                vec![
                    p("Throttle", &["powertrain/throttle"]),
                    p("Speed (rpm)", &["powertrain/rpm"]),
                    p("Torque (N·m)", &["powertrain/torque_nm"]),
                    p("Thrust (N)", &["powertrain/thrust_n"]),
                    p(
                        "Losses (W)",
                        &["powertrain/motor_loss_w", "powertrain/inverter_loss_w"],
                    ),
                    p(
                        "Above max continuous (s)",
                        &["powertrain/above_max_continuous_s"],
                    ),
                ],
            ),
        ),
    ])
}
