//! Per-column standardisation `x̂ = (x − μ) / σ`, fitted on the training set and stored with
//! the weights.

use serde::{Deserialize, Serialize};

use crate::error::NetError;

/// Columns whose standard deviation is below this are treated as constant: their σ is stored
/// as 1, so they map to `x − μ` (zero on the training set) instead of blowing up.
pub const MIN_STD: f64 = 1e-8;

/// Mean and standard deviation of every column.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Standardization {
    /// Column means μ.
    pub mean: Vec<f64>,
    /// Column standard deviations σ (population, `ddof = 0`), with σ < [`MIN_STD`] replaced by 1.
    pub std: Vec<f64>,
}

impl Standardization {
    /// The identity map on `d` columns (μ = 0, σ = 1).
    pub fn identity(d: usize) -> Self {
        Standardization {
            mean: vec![0.0; d],
            std: vec![1.0; d],
        }
    }

    /// Fits μ and σ over the rows `rows` of the row-major `n × d` matrix `data`, accumulated
    /// in `f64` in row order (deterministic).
    pub fn fit(data: &[f32], d: usize, rows: &[usize]) -> Result<Self, NetError> {
        if rows.is_empty() || d == 0 {
            return Err(NetError::DatasetTooSmall {
                reason: "cannot fit a standardisation on zero rows".into(),
            });
        }
        let n = data.len() / d;
        let mut mean = vec![0.0; d];
        for &r in rows {
            if r >= n {
                return Err(NetError::OutOfRange {
                    what: "standardisation row index".into(),
                    value: r as f64,
                    valid: format!("< {n} (the data's rows)"),
                });
            }
            for (m, &x) in mean.iter_mut().zip(&data[r * d..(r + 1) * d]) {
                *m += f64::from(x);
            }
        }
        let inv = 1.0 / rows.len() as f64;
        mean.iter_mut().for_each(|m| *m *= inv);
        let mut var = vec![0.0; d];
        for &r in rows {
            for ((v, &m), &x) in var.iter_mut().zip(&mean).zip(&data[r * d..(r + 1) * d]) {
                let e = f64::from(x) - m;
                *v += e * e;
            }
        }
        let std = var
            .into_iter()
            .map(|v| {
                let s = (v * inv).sqrt();
                if s < MIN_STD { 1.0 } else { s }
            })
            .collect();
        Ok(Standardization { mean, std })
    }

    /// Number of columns.
    pub fn dim(&self) -> usize {
        self.mean.len()
    }

    /// Checks lengths, finiteness and σ > 0.
    pub fn validate(&self, what: &'static str) -> Result<(), NetError> {
        if self.mean.len() != self.std.len() {
            return Err(NetError::DimensionMismatch {
                what: format!("{what} σ (beside its μ)"),
                expected: self.mean.len(),
                actual: self.std.len(),
            });
        }
        for (name, values) in [("μ", &self.mean), ("σ", &self.std)] {
            if let Some(index) = values.iter().position(|v| !v.is_finite()) {
                return Err(NetError::NonFinite {
                    what: format!("{what} {name}"),
                    index,
                });
            }
        }
        if let Some(i) = self.std.iter().position(|&s| s <= 0.0) {
            return Err(NetError::OutOfRange {
                what: format!("{what} σ[{i}]"),
                value: self.std[i],
                valid: "> 0".into(),
            });
        }
        Ok(())
    }
}
