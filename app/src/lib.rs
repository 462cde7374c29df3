//! Voltwake Studio: the desktop scenario editor over `voltwake-sim`.
//!
//! Structure (egui/eframe lessons): the document ([`state::Document`], a scene and its undo
//! history) is separate from runtime resources (terrain textures, the run worker, autosave);
//! panels return [`commands::Command`]s that the app applies in one place
//! ([`app::StudioApp::apply`]), which is also where undo is fed. The editor computes no physics:
//! it validates with the simulator's scene checks and runs the simulator's runner.
//!
//! | module | holds |
//! |---|---|
//! | `app` | `StudioApp`: frame loop, panels layout, menus, modals |
//! | `state` | `Document` (scene + undo/redo + dirty flag), `Selection`, validation |
//! | `commands` | every edit as a `Command`, applied to a scene |
//! | `plan` | planned route geometry for the map and the profile (display only) |
//! | `map_view` | map: relief, route, waypoints, buildings, pan/zoom, tools |
//! | `mission_view` | `[evtol]`, `[multirotor]`, `[hybrid]` missions: points and legs on the map, summary |
//! | `profile_view` | vertical profile with terrain and clearance warnings |
//! | `inspector` | segment and waypoint inspectors |
//! | `scene_panel` | aircraft, initial conditions, atmosphere, wind, events, sim settings |
//! | `buildings` | building inspector, airwake attachment |
//! | `airwake_view` | airwake slice heat map (plane, offset, time, colour scale) |
//! | `run_panel` | background runs with progress/cancel, Rerun streaming |
//! | `results` | metrics, plots, exceedances |
//! | `sweep_panel` | parameter sweeps of the scene file and their plot |
//! | `autosave` | autosave and crash recovery |
//! | `file_dialog` | built-in open/save dialog |
//! | `screenshot`, `bench` | `--screenshot` and `--bench-frames` |
//! | `terrain_layer`, `terrain_source`, `airwake_source`, `sim_bridge` | adapters to the simulator |

pub mod airwake_source;
pub mod airwake_view;
pub mod app;
pub mod autosave;
pub mod bench;
pub mod buildings;
pub mod commands;
pub mod default_scene;
pub mod file_dialog;
pub mod inspector;
pub mod map_labels;
pub mod map_view;
pub mod markers;
pub mod mission_view;
pub mod plan;
pub mod plan_panel;
pub mod profile_view;
pub mod results;
pub mod run_panel;
pub mod scene_panel;
pub mod screenshot;
pub mod shortcuts;
pub mod sim_bridge;
pub mod state;
pub mod sweep_panel;
pub mod terrain_layer;
pub mod terrain_source;
pub mod widgets;

pub use app::{StartOptions, StudioApp};
