//! Polynomial response surfaces (SPEC §2 "Response-surface surrogates"): fit a quantity of the
//! powertrain (propeller rpm, motor current, bus voltage, SOC rate, wasted thermal power,
//! temperature-rise rates) from flight-log CSV by least squares, with a seeded 75/25
//! train/validation split and R² on both, save and load `model.json`, evaluate; and generate
//! synthetic flight logs from the physics models so the toolkit can be shown without flight data.
//!
//! | file | holds |
//! |---|---|
//! | `poly` | the monomial basis (all interactions up to the degree), evaluation, raw-coefficient expansion |
//! | `table` | reading the needed CSV columns with row/column errors, the synthetic marker |
//! | `fit` | split, standardisation, SVD least squares (nalgebra), R², singular-design report |
//! | `model` | `model.json` (serde), checks on load, clamped evaluation |
//! | `synth` | synthetic flight logs from a scene flown with the physics chain |
//! | `signals` | the names of the per-step quantities logs carry and surrogates may use |
//! | `slots` | which model may stand in for which chain component, checked when a scene is built |
//!
//! Using a model in place of a physics component is `crate::powertrain::surrogate_chain`.

mod fit;
mod model;
pub mod poly;
pub mod signals;
pub mod slots;
pub mod synth;
mod table;

pub use fit::{
    CmpOp, FitBudget, FitOptions, RCOND, RowFilter, TRAIN_FRACTION, fit, fit_work, r_squared,
    rows_needed, split_rows,
};
pub use model::{
    DataSource, FORMAT, InputRange, SplitInfo, Standardisation, SurrogateModel, VERSION,
};
pub use table::{LogTable, SYNTHETIC_MARKER, read_columns, read_columns_str};

/// Errors of fitting, reading logs and reading models. Each names the file and the column or
/// field concerned.
#[derive(Debug, thiserror::Error)]
pub enum SurrogateError {
    #[error("{file}: cannot read: {source}")]
    Io {
        file: String,
        source: std::io::Error,
    },
    #[error("{file}: {message}")]
    Csv { file: String, message: String },
    #[error("{file}: no column `{column}` (the columns are: {available})")]
    MissingColumn {
        file: String,
        column: String,
        available: String,
    },
    #[error("{file}: row {row} (line {line}), column `{column}`: `{value}` is not a finite number")]
    NotANumber {
        file: String,
        column: String,
        row: usize,
        line: u64,
        value: String,
    },
    #[error(
        "{file}: too few rows: a degree-{degree} surface in {inputs} input(s) has {terms} terms, so the 75/25 split needs at least {needed} rows ({terms} to train, 2 to validate); the file has {rows}"
    )]
    TooFewRows {
        file: String,
        rows: usize,
        needed: usize,
        terms: usize,
        degree: u32,
        inputs: usize,
    },
    #[error(
        "{file}: input column `{column}` is constant ({value}) in the training rows: it cannot be standardised and makes the design matrix singular; drop it from --inputs"
    )]
    ConstantInput {
        file: String,
        column: String,
        value: f64,
    },
    #[error(
        "{file}: output column `{column}` is constant ({value}) in the training rows: nothing to fit"
    )]
    ConstantOutput {
        file: String,
        column: String,
        value: f64,
    },
    #[error(
        "{file}: singular design matrix (rank {rank} < {terms} terms): the terms {dependent} are linearly dependent in the training rows (an input that is a function of the others, or too few distinct values for the degree)"
    )]
    Singular {
        file: String,
        rank: usize,
        terms: usize,
        dependent: String,
    },
    #[error("{file}: field `{field}`: {message}")]
    Model {
        file: String,
        field: String,
        message: String,
    },
    #[error("{0}")]
    BadOptions(String),
}

/// Read the columns a fit needs from a CSV file and fit.
pub fn fit_csv(
    path: &std::path::Path,
    opts: &FitOptions,
) -> Result<SurrogateModel, SurrogateError> {
    // The options (and the work they imply on the fewest rows) are checked before the log is
    // read, so a fit that cannot run does not read a gigabyte first.
    opts.check()?;
    let table = read_columns(path, &opts.columns())?;
    fit(&table, opts)
}
