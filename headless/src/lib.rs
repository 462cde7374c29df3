//! `voltwake` command-line tool: thin commands over `voltwake_sim`. Each `cmd_*` file holds one
//! subcommand (its clap arguments and its `run` function); `main.rs` only dispatches.

pub mod cmd_bake_airwake;
pub mod cmd_bench;
pub mod cmd_check;
pub mod cmd_fault_study;
pub mod cmd_fit;
pub mod cmd_lbm_bench;
pub mod cmd_mission_calc;
pub mod cmd_plan_route;
pub mod cmd_reach;
pub mod cmd_run;
pub mod cmd_size_hybrid;
pub mod cmd_sweep;
pub mod cmd_synth_logs;
pub mod cmd_validate;
pub mod cmd_validate_model;
pub mod interrupt;
pub mod report_files;
pub mod scenes;
