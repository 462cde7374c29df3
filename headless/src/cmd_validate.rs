//! `voltwake validate SCENE|DIR...`: parse, validate and build each scene (assets load, every
//! segment trims at its planned conditions, the run fits the default work budget) without
//! running it.

use anyhow::Result;
use std::path::PathBuf;
use voltwake_sim::work_budget::WorkBudget;

#[derive(clap::Args, Debug, Clone)]
pub struct ValidateArgs {
    /// Scene files or folders of scenes.
    #[arg(required = true)]
    pub paths: Vec<PathBuf>,
}

/// Returns the number of scenes that failed.
pub fn run(args: &ValidateArgs) -> Result<usize> {
    let scenes = crate::scenes::expand(&args.paths)?;
    let mut failed = 0;
    for p in &scenes {
        let result = voltwake_sim::scenario::load_scene(p)
            .map_err(anyhow::Error::from)
            .and_then(|l| {
                let mut sim = voltwake_sim::vehicle::build(&l).map_err(anyhow::Error::from)?;
                sim.preflight()
                    .map_err(|m| anyhow::anyhow!("{}: {m}", p.display()))?;
                // what `run` would refuse with its default budget (its flags raise it)
                let estimate = voltwake_sim::work_budget::estimate(sim.as_ref());
                WorkBudget::default()
                    .check(&estimate, false, true)
                    .map_err(|m| anyhow::anyhow!("{}: {m}", p.display()))
            });
        match result {
            Ok(()) => println!("ok      {}", p.display()),
            Err(e) => {
                failed += 1;
                println!("INVALID {e}");
            }
        }
    }
    Ok(failed)
}
