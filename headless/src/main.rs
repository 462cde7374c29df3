//! `voltwake`: run, validate, check, sweep and benchmark Voltwake scenes; fit surrogates; bake airwakes.

use anyhow::Result;
use clap::{Parser, Subcommand};
use voltwake_cli::{
    cmd_bake_airwake, cmd_bench, cmd_check, cmd_fault_study, cmd_fit, cmd_lbm_bench,
    cmd_mission_calc, cmd_plan_route, cmd_reach, cmd_run, cmd_size_hybrid, cmd_sweep,
    cmd_synth_logs, cmd_validate, cmd_validate_model,
};

#[derive(Parser, Debug)]
#[command(
    name = "voltwake",
    version,
    about = "Coupled flight / powertrain / thermal simulation of electric aircraft"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Run a scene: record to Rerun (.rrd, spawned or connected viewer), metrics JSON, CSV.
    Run(cmd_run::RunArgs),
    /// Check scenes without running them: schema, ranges, assets, trim of every segment.
    Validate(cmd_validate::ValidateArgs),
    /// Fly an aircraft's published reference conditions with the full model: model against
    /// reference, Markdown report with plots, non-zero exit when a row is out of tolerance.
    ValidateModel(cmd_validate_model::ValidateModelArgs),
    /// Run every scene with stored expectations and compare its metrics (regression check).
    Check(cmd_check::CheckArgs),
    /// Benchmark the default mission (real-time factor, .rrd write time; or --vs-jsbsim).
    Bench(cmd_bench::BenchArgs),
    /// Parameter sweep (grid or Latin hypercube) of a scene, in parallel: runs.csv, summary, plots.
    Sweep(cmd_sweep::SweepArgs),
    /// Join the shards of a sweep (`--shard K/N`) into one result.
    SweepMerge(cmd_sweep::SweepMergeArgs),
    /// Fit a polynomial response surface to flight-log columns (least squares, R² reported).
    Fit(cmd_fit::FitArgs),
    /// Write synthetic flight-log CSV from a scene flown with the physics models.
    SynthLogs(cmd_synth_logs::SynthLogsArgs),
    /// Bake an airwake table for a building of a scene with the lattice-Boltzmann solver.
    BakeAirwake(Box<cmd_bake_airwake::BakeAirwakeArgs>),
    /// Lattice-Boltzmann throughput (MLUPS) against the measured memory-bandwidth roofline.
    LbmBench(cmd_lbm_bench::LbmBenchArgs),
    /// Lift+cruise mission calculator: trimmed power per mission element, design-mission sizing.
    MissionCalc(cmd_mission_calc::MissionCalcArgs),
    /// Lift+cruise rotor-fault study: the scene as written, without the fault, without the
    /// building wake and in still air; margins, saturations, shares and the conclusion in words.
    FaultStudy(cmd_fault_study::FaultStudyArgs),
    /// Hybrid-electric sizing sweep over architectures and hybridisation factors.
    SizeHybrid(cmd_size_hybrid::SizeHybridArgs),
    /// Plan energy-aware routes between two airports over the terrain (fixed-wing): route
    /// scenes, each re-flown with the full simulation, compared with hand-drawn ones.
    PlanRoute(Box<cmd_plan_route::PlanRouteArgs>),
    /// Which airports are still reachable (by glide, with power, reserve kept) from a moment of
    /// a run, or along the whole run.
    Reach(cmd_reach::ReachArgs),
    /// Write the scene JSON Schema (the field reference).
    Schema {
        /// Output file (default: print to stdout).
        #[arg(long)]
        out: Option<std::path::PathBuf>,
    },
}

/// User errors (a bad scene, a missing file, a refused request) print their message and its
/// causes only, whatever `RUST_BACKTRACE` says: `main` returning the error would print anyhow's
/// Debug form, a stack trace included. Internal errors (panics) keep theirs.
fn main() -> std::process::ExitCode {
    match run_cli() {
        Ok(()) => std::process::ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {}", user_message(&e));
            std::process::ExitCode::FAILURE
        }
    }
}

/// The error and its causes, `: `-separated, leaving out a cause whose text the message
/// already holds (the library errors quote their source: "cannot read: No such file").
fn user_message(e: &anyhow::Error) -> String {
    let mut msg = e.to_string();
    for cause in e.chain().skip(1) {
        let c = cause.to_string();
        if !msg.contains(&c) {
            msg.push_str(": ");
            msg.push_str(&c);
        }
    }
    msg
}

fn run_cli() -> Result<()> {
    let cli = Cli::parse();
    match cli.command {
        Command::Run(a) => {
            let report = cmd_run::run_scene(&a)?;
            if !matches!(
                report.outcome,
                voltwake_sim::runner::Outcome::Completed { .. }
            ) {
                // The run itself worked (its outputs are written) but the mission was not flown
                // to the end: exit code 2, distinct from errors (1).
                eprintln!("mission not completed: {}", report.outcome.describe());
                std::process::exit(2);
            }
        }
        Command::Validate(a) => {
            let failed = cmd_validate::run(&a)?;
            if failed > 0 {
                anyhow::bail!("{failed} scene(s) invalid");
            }
        }
        Command::ValidateModel(a) => {
            let report = cmd_validate_model::run(&a)?;
            let failed = report.count(voltwake_sim::validation::report::Status::Fail);
            if failed > 0 {
                anyhow::bail!("{failed} reference row(s) outside their tolerance");
            }
        }
        Command::Check(a) => {
            let (_, failures) = cmd_check::run(&a)?;
            if failures > 0 {
                anyhow::bail!("{failures} value(s) out of tolerance");
            }
        }
        Command::Bench(a) => {
            cmd_bench::run(&a)?;
        }
        Command::Sweep(a) => cmd_sweep::run(&a)?,
        Command::SweepMerge(a) => cmd_sweep::run_merge(&a)?,
        Command::Fit(a) => {
            cmd_fit::run(&a)?;
        }
        Command::SynthLogs(a) => cmd_synth_logs::run(&a)?,
        Command::BakeAirwake(a) => cmd_bake_airwake::run(&a)?,
        Command::LbmBench(a) => cmd_lbm_bench::run(&a)?,
        Command::SizeHybrid(a) => cmd_size_hybrid::run(&a)?,
        Command::MissionCalc(a) => cmd_mission_calc::run(&a)?,
        Command::PlanRoute(a) => cmd_plan_route::run(&a)?,
        Command::Reach(a) => cmd_reach::run(&a)?,
        Command::FaultStudy(a) => {
            cmd_fault_study::run(&a)?;
        }
        Command::Schema { out } => {
            let text = serde_json::to_string_pretty(&voltwake_sim::scenario::json_schema())? + "\n";
            match out {
                Some(p) => voltwake_sim::assets::write_atomic(&p, text.as_bytes())
                    .map_err(|e| anyhow::anyhow!("cannot write {}: {e}", p.display()))?,
                None => print!("{text}"),
            }
        }
    }
    Ok(())
}
