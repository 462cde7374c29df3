//! `voltwake fit LOGS.csv --inputs a,b,c --output y --degree 2 --out model.json [--seed S]`:
//! fit a polynomial response surface (all interactions up to the degree, standardised inputs)
//! by least squares with a seeded 75/25 train/validation split, print R² on both, save the model.
//! `--where torque_nm>0` keeps only the rows satisfying a condition.

use anyhow::{Context, Result};
use std::path::PathBuf;
use voltwake_sim::mission::surrogate::{FitBudget, FitOptions, RowFilter, SurrogateModel, fit_csv};

#[derive(clap::Args, Debug, Clone)]
pub struct FitArgs {
    /// Flight-log CSV (a header row of column names; `#` comment lines allowed).
    pub logs: PathBuf,
    /// Input columns, comma-separated, e.g. `ias_kt,alt_m,oat_c,torque_nm`.
    #[arg(long, value_delimiter = ',', required = true)]
    pub inputs: Vec<String>,
    /// Output column, e.g. `rpm`.
    #[arg(long)]
    pub output: String,
    /// Polynomial degree (all interaction terms up to it).
    #[arg(long, default_value_t = 2)]
    pub degree: u32,
    /// Seed of the train/validation split.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Use only the rows where `COLUMN OP VALUE` holds (`>`, `>=`, `<`, `<=`, `==`, `!=`),
    /// e.g. `--where torque_nm>0` to leave out motor-off rows; repeat for several.
    #[arg(long = "where", value_name = "COLUMN>VALUE")]
    pub filters: Vec<String>,
    /// Work budget of the decomposition, 10⁹ floating-point operations (a fit over it is
    /// refused before it starts, with its estimate).
    #[arg(long, default_value_t = FitBudget::default().max_gflop)]
    pub max_gflop: f64,
    /// Memory budget of the least-squares matrices, MiB.
    #[arg(long, default_value_t = FitBudget::default().max_memory_bytes >> 20)]
    pub max_memory_mb: u64,
    /// Model file to write.
    #[arg(long, value_name = "model.json")]
    pub out: PathBuf,
    #[arg(long, short)]
    pub quiet: bool,
}

pub fn run(args: &FitArgs) -> Result<SurrogateModel> {
    let opts = FitOptions {
        inputs: args.inputs.iter().map(|s| s.trim().to_owned()).collect(),
        output: args.output.trim().to_owned(),
        degree: args.degree,
        seed: args.seed,
        filters: args
            .filters
            .iter()
            .map(|f| RowFilter::parse(f))
            .collect::<Result<_, _>>()?,
        budget: FitBudget {
            max_gflop: args.max_gflop,
            max_memory_bytes: args.max_memory_mb.saturating_mul(1 << 20),
        },
    };
    let model = fit_csv(&args.logs, &opts)?;
    model
        .save(&args.out)
        .with_context(|| format!("cannot write {}", args.out.display()))?;
    if !args.quiet {
        println!("{}", model.summary());
        println!(
            "  R² train      {:.6}  ({} rows)",
            model.r2_train, model.split.rows_train
        );
        println!(
            "  R² validation {:.6}  ({} rows)",
            model.r2_validation, model.split.rows_validation
        );
        if model.synthetic {
            println!("  note: fitted on SYNTHETIC logs (generated from the physics models)");
        }
        println!("  model written to {}", args.out.display());
    }
    Ok(model)
}
