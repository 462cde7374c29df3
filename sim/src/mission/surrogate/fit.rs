//! Least-squares fit of a response surface: seeded 75/25 train/validation split, inputs
//! standardised on the training rows, the full polynomial basis, and the normal problem solved by
//! nalgebra's SVD (which also gives the rank: a singular design is reported with the terms that
//! are linearly dependent). R² and RMSE on both splits.

use super::model::{DataSource, InputRange, SplitInfo, Standardisation, SurrogateModel};
use super::poly::{MAX_DEGREE, MAX_INPUTS, PolyBasis, term_count};
use super::{LogTable, SurrogateError};
use nalgebra::{DMatrix, DVector};
use rand::SeedableRng;
use rand::seq::SliceRandom;

/// Fraction of the rows used for training (the rest validates), as in the reference study.
pub const TRAIN_FRACTION: f64 = 0.75;
/// Singular values below this fraction of the largest make the design matrix singular.
pub const RCOND: f64 = 1e-10;

/// A row filter `column OP value` (`torque_nm>0`): only rows that satisfy every filter are used
/// (e.g. to leave out the motor-off rows, where the current is zero whatever the speed).
#[derive(Debug, Clone, PartialEq)]
pub struct RowFilter {
    pub column: String,
    pub op: CmpOp,
    pub value: f64,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CmpOp {
    Gt,
    Ge,
    Lt,
    Le,
    Eq,
    Ne,
}

impl RowFilter {
    /// Parse `column>value` (operators `>`, `>=`, `<`, `<=`, `==`, `!=`).
    pub fn parse(expr: &str) -> Result<Self, SurrogateError> {
        let ops = [
            (">=", CmpOp::Ge),
            ("<=", CmpOp::Le),
            ("==", CmpOp::Eq),
            ("!=", CmpOp::Ne),
            (">", CmpOp::Gt),
            ("<", CmpOp::Lt),
        ];
        for (tok, op) in ops {
            if let Some((c, v)) = expr.split_once(tok) {
                let value = v.trim().parse::<f64>().map_err(|_| {
                    SurrogateError::BadOptions(format!(
                        "--where {expr}: `{}` is not a number",
                        v.trim()
                    ))
                })?;
                let column = c.trim().to_owned();
                if column.is_empty() {
                    break;
                }
                return Ok(Self { column, op, value });
            }
        }
        Err(SurrogateError::BadOptions(format!(
            "--where {expr}: expected column>value (or >=, <, <=, ==, !=)"
        )))
    }
    pub fn keep(&self, x: f64) -> bool {
        match self.op {
            CmpOp::Gt => x > self.value,
            CmpOp::Ge => x >= self.value,
            CmpOp::Lt => x < self.value,
            CmpOp::Le => x <= self.value,
            CmpOp::Eq => x == self.value,
            CmpOp::Ne => x != self.value,
        }
    }
    pub fn describe(&self) -> String {
        let op = match self.op {
            CmpOp::Gt => ">",
            CmpOp::Ge => ">=",
            CmpOp::Lt => "<",
            CmpOp::Le => "<=",
            CmpOp::Eq => "==",
            CmpOp::Ne => "!=",
        };
        format!("{}{op}{}", self.column, self.value)
    }
}

/// What to fit.
#[derive(Debug, Clone, PartialEq)]
pub struct FitOptions {
    pub inputs: Vec<String>,
    pub output: String,
    pub degree: u32,
    /// Seed of the train/validation shuffle.
    pub seed: u64,
    /// Rows used: those satisfying every filter (all rows when empty).
    pub filters: Vec<RowFilter>,
    /// Work a fit may take; a fit over it is refused before anything is allocated.
    pub budget: FitBudget,
}

/// The work budget of a fit (issue 14: 16 inputs at degree 6 asked for a 44.8 GB matrix, 10
/// inputs at degree 5 on a long log ran past 600 s).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FitBudget {
    /// Floating-point operations of the decomposition, in 10⁹ (`--max-gflop`).
    pub max_gflop: f64,
    /// Memory of the least-squares matrices, bytes (`--max-memory-mb`).
    pub max_memory_bytes: u64,
}

impl Default for FitBudget {
    /// 200 GFLOP (a minute or two on one core of a laptop) and 2 GiB.
    fn default() -> Self {
        Self {
            max_gflop: 200.0,
            max_memory_bytes: 2 << 30,
        }
    }
}

/// The work of an SVD least-squares fit of `rows` × `terms`: (GFLOP, bytes). Thin
/// Golub–Kahan–Reinsch SVD with U and V: ≈ 4·m·n² + 22·n³ operations; the matrix, U (m × n),
/// Vᵀ (n × n) and the right-hand side in f64.
pub fn fit_work(rows: usize, terms: usize) -> (f64, u64) {
    let (m, n) = (rows as f64, terms as f64);
    let gflop = (4.0 * m * n * n + 22.0 * n * n * n) / 1e9;
    let bytes = 8.0 * (2.0 * m * n + n * n + m);
    (gflop, bytes.min(u64::MAX as f64) as u64)
}

impl FitBudget {
    /// Refuse a fit over the budget, with the figures and the flags that raise it.
    pub fn check(
        &self,
        rows: usize,
        terms: usize,
        degree: u32,
        inputs: usize,
    ) -> Result<(), SurrogateError> {
        let (gflop, bytes) = fit_work(rows, terms);
        if gflop <= self.max_gflop && bytes <= self.max_memory_bytes {
            return Ok(());
        }
        Err(SurrogateError::BadOptions(format!(
            "a degree-{degree} fit of {inputs} inputs has {terms} terms; on {rows} training rows it \
             takes ≈ {gflop:.0} GFLOP (budget {:.0}) and {} (budget {}): lower --degree, use fewer \
             inputs or rows (--where), or raise the budget with --max-gflop / --max-memory-mb",
            self.max_gflop,
            crate::input_file::human_bytes(bytes),
            crate::input_file::human_bytes(self.max_memory_bytes),
        )))
    }
}

impl FitOptions {
    /// Columns to read: the inputs, the output, then filter columns not among them.
    pub fn columns(&self) -> Vec<String> {
        let mut c = self.inputs.clone();
        c.push(self.output.clone());
        for f in &self.filters {
            if !c.contains(&f.column) {
                c.push(f.column.clone());
            }
        }
        c
    }

    pub(crate) fn check(&self) -> Result<(), SurrogateError> {
        let bad = |m: String| Err(SurrogateError::BadOptions(m));
        if self.inputs.is_empty() {
            return bad("give at least one input column".into());
        }
        if self.inputs.len() > MAX_INPUTS {
            return bad(format!(
                "{} inputs: at most {MAX_INPUTS} are supported",
                self.inputs.len()
            ));
        }
        for (i, n) in self.inputs.iter().enumerate() {
            if n.is_empty() {
                return bad("an input column name is empty".into());
            }
            if self.inputs[..i].contains(n) {
                return bad(format!("input `{n}` is given twice"));
            }
        }
        if self.output.is_empty() {
            return bad("give the output column".into());
        }
        if self.inputs.contains(&self.output) {
            return bad(format!("`{}` is both an input and the output", self.output));
        }
        if !(1..=MAX_DEGREE).contains(&self.degree) {
            return bad(format!("degree {}: must be 1…{MAX_DEGREE}", self.degree));
        }
        // Even on the fewest rows the terms need, before a log is read.
        let terms = term_count(self.inputs.len(), self.degree);
        self.budget.check(
            train_rows(rows_needed(terms)),
            terms,
            self.degree,
            self.inputs.len(),
        )
    }
}

/// Smallest number of rows for which the 75 % split holds `terms` training rows and at least
/// two validation rows.
pub fn rows_needed(terms: usize) -> usize {
    (terms..)
        .find(|&n| {
            let tr = train_rows(n);
            tr >= terms && n - tr >= 2
        })
        .unwrap_or(usize::MAX)
}

fn train_rows(n: usize) -> usize {
    ((n as f64) * TRAIN_FRACTION).ceil() as usize
}

/// Deterministic split of row indices: (training, validation).
pub fn split_rows(n: usize, seed: u64) -> (Vec<usize>, Vec<usize>) {
    let mut idx: Vec<usize> = (0..n).collect();
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    idx.shuffle(&mut rng);
    let tr = train_rows(n).min(n);
    let val = idx.split_off(tr);
    (idx, val)
}

/// R² = 1 − SS_res/SS_tot about the mean of `y`.
pub fn r_squared(y: &[f64], pred: &[f64]) -> f64 {
    let n = y.len() as f64;
    let mean = y.iter().sum::<f64>() / n;
    let ss_tot: f64 = y.iter().map(|v| (v - mean).powi(2)).sum();
    let ss_res: f64 = y.iter().zip(pred).map(|(a, b)| (a - b).powi(2)).sum();
    if ss_tot > 0.0 {
        1.0 - ss_res / ss_tot
    } else if ss_res == 0.0 {
        1.0
    } else {
        f64::NEG_INFINITY
    }
}

fn rmse(y: &[f64], pred: &[f64]) -> f64 {
    (y.iter()
        .zip(pred)
        .map(|(a, b)| (a - b).powi(2))
        .sum::<f64>()
        / y.len().max(1) as f64)
        .sqrt()
}

/// Fit a response surface to the columns of a log table (which must hold the inputs and the
/// output, e.g. read with `FitOptions::columns`).
pub fn fit(table: &LogTable, opts: &FitOptions) -> Result<SurrogateModel, SurrogateError> {
    opts.check()?;
    let col = |name: &str| {
        table
            .column(name)
            .ok_or_else(|| SurrogateError::MissingColumn {
                file: table.file_name.clone(),
                column: name.to_owned(),
                available: table.columns.join(", "),
            })
    };
    let filter_cols: Vec<&[f64]> = opts
        .filters
        .iter()
        .map(|f| col(&f.column))
        .collect::<Result<_, _>>()?;
    let keep: Vec<usize> = (0..table.rows())
        .filter(|&r| {
            opts.filters
                .iter()
                .zip(&filter_cols)
                .all(|(f, c)| f.keep(c[r]))
        })
        .collect();
    let select = |c: &[f64]| -> Vec<f64> { keep.iter().map(|&r| c[r]).collect() };
    let x_cols: Vec<Vec<f64>> = opts
        .inputs
        .iter()
        .map(|n| col(n).map(select))
        .collect::<Result<_, _>>()?;
    let xs: Vec<&[f64]> = x_cols.iter().map(|c| c.as_slice()).collect();
    let y_col = select(col(&opts.output)?);
    let y = y_col.as_slice();
    let n = y.len();
    let basis = PolyBasis::new(opts.inputs.len(), opts.degree);
    let terms = basis.len();
    debug_assert_eq!(terms, term_count(opts.inputs.len(), opts.degree));
    let needed = rows_needed(terms);
    if n < needed {
        return Err(SurrogateError::TooFewRows {
            file: if opts.filters.is_empty() {
                table.file_name.clone()
            } else {
                let f: Vec<String> = opts.filters.iter().map(|f| f.describe()).collect();
                format!("{} (rows with {})", table.file_name, f.join(" and "))
            },
            rows: n,
            needed,
            terms,
            degree: opts.degree,
            inputs: opts.inputs.len(),
        });
    }
    let (train, val) = split_rows(n, opts.seed);
    opts.budget
        .check(train.len(), terms, opts.degree, opts.inputs.len())?;

    // Standardisation on the training rows (sample standard deviation).
    let mut mean = Vec::with_capacity(xs.len());
    let mut std = Vec::with_capacity(xs.len());
    let mut lo = Vec::with_capacity(xs.len());
    let mut hi = Vec::with_capacity(xs.len());
    for (k, x) in xs.iter().enumerate() {
        let m = train.iter().map(|&r| x[r]).sum::<f64>() / train.len() as f64;
        let var = train.iter().map(|&r| (x[r] - m).powi(2)).sum::<f64>()
            / (train.len() as f64 - 1.0).max(1.0);
        let s = var.sqrt();
        if s.is_nan() || s <= 1e-12 * m.abs().max(1e-300) {
            return Err(SurrogateError::ConstantInput {
                file: table.file_name.clone(),
                column: opts.inputs[k].clone(),
                value: m,
            });
        }
        mean.push(m);
        std.push(s);
        lo.push(x.iter().copied().fold(f64::INFINITY, f64::min));
        hi.push(x.iter().copied().fold(f64::NEG_INFINITY, f64::max));
    }
    let standardise = |r: usize, z: &mut [f64]| {
        for (k, x) in xs.iter().enumerate() {
            z[k] = (x[r] - mean[k]) / std[k];
        }
    };

    let mut a = DMatrix::<f64>::zeros(train.len(), terms);
    let mut b = DVector::<f64>::zeros(train.len());
    let mut z = vec![0.0; xs.len()];
    let mut m = vec![0.0; terms];
    for (i, &r) in train.iter().enumerate() {
        standardise(r, &mut z);
        basis.monomials(&z, &mut m);
        for (j, v) in m.iter().enumerate() {
            a[(i, j)] = *v;
        }
        b[i] = y[r];
    }
    let y_train: Vec<f64> = train.iter().map(|&r| y[r]).collect();
    let y_mean = y_train.iter().sum::<f64>() / y_train.len() as f64;
    if y_train.iter().all(|v| *v == y_mean) {
        return Err(SurrogateError::ConstantOutput {
            file: table.file_name.clone(),
            column: opts.output.clone(),
            value: y_mean,
        });
    }

    let svd = crate::linalg::svd_checked(a)
        .map_err(|e| SurrogateError::BadOptions(format!("{}: {e}", table.file_name)))?;
    let sv = &svd.singular_values;
    let s_max = sv.iter().copied().fold(0.0, f64::max);
    let (k_min, s_min) = sv
        .iter()
        .copied()
        .enumerate()
        .fold(
            (0, f64::INFINITY),
            |acc, (k, s)| if s < acc.1 { (k, s) } else { acc },
        );
    let names = basis.term_names(&opts.inputs);
    if s_max.is_nan() || s_max <= 0.0 || s_min < RCOND * s_max {
        let rank = sv.iter().filter(|s| **s >= RCOND * s_max).count();
        let dependent = svd
            .v_t
            .as_ref()
            .map(|vt| {
                let row = vt.row(k_min);
                let big = row.iter().fold(0.0f64, |m, v| m.max(v.abs()));
                row.iter()
                    .enumerate()
                    .filter(|(_, v)| v.abs() > 0.1 * big)
                    .map(|(j, _)| names[j].clone())
                    .collect::<Vec<_>>()
            })
            .unwrap_or_default();
        return Err(SurrogateError::Singular {
            file: table.file_name.clone(),
            rank,
            terms,
            dependent: dependent.join(", "),
        });
    }
    let coef = svd
        .solve(&b, RCOND * s_max)
        .map_err(|e| SurrogateError::BadOptions(format!("least squares failed: {e}")))?;
    let coefficients: Vec<f64> = coef.iter().copied().collect();

    let predict = |rows: &[usize]| -> Vec<f64> {
        let mut z = vec![0.0; xs.len()];
        rows.iter()
            .map(|&r| {
                standardise(r, &mut z);
                basis.evaluate(&coefficients, &z)
            })
            .collect()
    };
    let p_train = predict(&train);
    let y_val: Vec<f64> = val.iter().map(|&r| y[r]).collect();
    let p_val = predict(&val);
    Ok(SurrogateModel {
        format: super::model::FORMAT.to_owned(),
        version: super::model::VERSION,
        inputs: opts.inputs.clone(),
        output: opts.output.clone(),
        degree: opts.degree,
        standardisation: Standardisation { mean, std },
        input_range: InputRange { min: lo, max: hi },
        terms: names,
        coefficients,
        r2_train: r_squared(&y_train, &p_train),
        r2_validation: r_squared(&y_val, &p_val),
        rmse_train: rmse(&y_train, &p_train),
        rmse_validation: rmse(&y_val, &p_val),
        split: SplitInfo {
            train_fraction: TRAIN_FRACTION,
            seed: opts.seed,
            rows_train: train.len(),
            rows_validation: val.len(),
        },
        data: DataSource {
            file: table.file_name.clone(),
            rows: table.rows(),
        },
        row_filter: opts.filters.iter().map(|f| f.describe()).collect(),
        synthetic: table.synthetic,
        basis: None,
    }
    .compiled())
}
