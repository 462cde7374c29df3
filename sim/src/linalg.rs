//! Dense linear algebra guarded against hostile input: nalgebra's plain `svd()` iterates until
//! convergence, and on a matrix holding ±inf or NaN it never converges (issue 14: an engine
//! `stroke_mm = 1e308` hung the Willans fit). Every least-squares fit in the crate decomposes
//! through [`svd_checked`], which refuses non-finite entries and bounds the iterations.

use nalgebra::{DMatrix, Dyn, SVD};

/// Iterations allowed per singular value; the Golub–Kahan sweeps of a well-posed matrix take a
/// handful each.
const ITERATIONS_PER_VALUE: usize = 200;

#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SvdError {
    #[error(
        "the least-squares matrix holds a non-finite value ({value}) at row {row}, column {column}"
    )]
    NonFinite {
        row: usize,
        column: usize,
        value: f64,
    },
    #[error("the singular value decomposition did not converge in {iterations} iterations")]
    NoConvergence { iterations: usize },
}

/// The thin SVD (U and Vᵀ computed) of a finite matrix, within a bounded number of iterations.
pub fn svd_checked(a: DMatrix<f64>) -> Result<SVD<f64, Dyn, Dyn>, SvdError> {
    for ((row, column), value) in (0..a.ncols())
        .flat_map(|c| (0..a.nrows()).map(move |r| (r, c)))
        .zip(a.iter())
    {
        if !value.is_finite() {
            return Err(SvdError::NonFinite {
                row,
                column,
                value: *value,
            });
        }
    }
    let iterations = ITERATIONS_PER_VALUE * a.nrows().min(a.ncols()).max(1);
    a.try_svd(true, true, f64::EPSILON, iterations)
        .ok_or(SvdError::NoConvergence { iterations })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn non_finite_entries_are_named_and_finite_matrices_decompose() {
        let mut a = DMatrix::<f64>::from_fn(6, 3, |i, j| (i + 2 * j) as f64 + 1.0 / (1 + i) as f64);
        let svd = svd_checked(a.clone()).unwrap();
        let back = svd.recompose().unwrap();
        assert!((back - &a).norm() < 1e-10 * a.norm());
        a[(4, 2)] = f64::INFINITY;
        assert_eq!(
            svd_checked(a.clone()).unwrap_err(),
            SvdError::NonFinite {
                row: 4,
                column: 2,
                value: f64::INFINITY
            }
        );
        a[(4, 2)] = f64::NAN;
        assert!(matches!(
            svd_checked(a).unwrap_err(),
            SvdError::NonFinite {
                row: 4,
                column: 2,
                ..
            }
        ));
    }
}
