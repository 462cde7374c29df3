//! How a recording of the hybrid-electric vehicle opens in the viewer: the tabs of plots beside the 3D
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
                    p("Altitude MSL (m)", &["hybrid/position/alt_msl_m"]),
                    p(
                        "Speeds (m/s)",
                        &["hybrid/flight/tas_mps", "hybrid/flight/ground_speed_mps"],
                    ),
                    p("Distance flown (m)", &["hybrid/flight/distance_m"]),
                    p("Mass (kg)", &["hybrid/flight/mass_kg"]),
                ],
            ),
        ),
        (
            "Energy",
            Layout::grid(
                2,
                vec![
                    p("Battery power (W)", &["hybrid/battery/power_w"]),
                    p("State of charge", &["hybrid/battery/soc"]),
                    p("Bus voltage (V)", &["hybrid/battery/voltage_v"]),
                    p("Fuel on board (kg)", &["hybrid/fuel/remaining_kg"]),
                    p("Fuel flow (g/h)", &["hybrid/fuel/flow_g_per_h"]),
                ],
            ),
        ),
        (
            "Powertrain",
            Layout::grid(
                2,
                vec![
                    p(
                        "Shaft power (W)",
                        &[
                            "hybrid/powertrain/shaft_power_w",
                            "hybrid/powertrain/motor_shaft_power_w",
                            "hybrid/powertrain/engine_power_w",
                        ],
                    ),
                    p(
                        "Bus power (W)",
                        &[
                            "hybrid/powertrain/generator_bus_power_w",
                            "hybrid/powertrain/battery_bus_power_w",
                        ],
                    ),
                    p(
                        "Engine speed (rpm)",
                        &["hybrid/powertrain/engine_speed_rpm"],
                    ),
                ],
            ),
        ),
    ])
}
