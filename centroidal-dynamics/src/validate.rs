//! Input checks shared by every crate of the workspace, so that the same failure has the same
//! name, the same fields and the same message wherever it is found.
//!
//! Each check returns an [`InputError`]; every crate's error type converts it into its own
//! variant of the same name (`DimensionMismatch`, `NonFinite`, `OutOfRange`), so a caller
//! matches one vocabulary across the crates.
//!
//! ```
//! use centroidal_dynamics::validate::{check_dimension, check_finite, check_range};
//! use centroidal_dynamics::InputError;
//!
//! assert!(check_dimension("q", 19, 19).is_ok());
//! assert_eq!(
//!     check_finite("v", &[0.0, f64::NAN]),
//!     Err(InputError::NonFinite { what: "v".into(), index: 1 })
//! );
//! assert!(check_range("friction", 0.8, 0.0, f64::INFINITY).is_ok());
//! ```

/// A bad input found by one of the checks of this module.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum InputError {
    /// A vector, matrix or list has the wrong size.
    #[error("{what} has size {actual}, expected {expected}")]
    DimensionMismatch {
        /// The input.
        what: String,
        /// The size it must have.
        expected: usize,
        /// The size it has.
        actual: usize,
    },
    /// An input holds NaN or an infinity.
    #[error("{what} is not finite at index {index}")]
    NonFinite {
        /// The input.
        what: String,
        /// The first non-finite entry (0 for a scalar).
        index: usize,
    },
    /// A value lies outside its valid range.
    #[error("{what} = {value} is outside its valid range ({valid})")]
    OutOfRange {
        /// The input.
        what: String,
        /// The value given.
        value: f64,
        /// The valid range, in words (`"> 0"`, `"[0, 1]"`).
        valid: String,
    },
}

/// Checks that an input of `actual` entries has the `expected` size.
pub fn check_dimension(what: &str, expected: usize, actual: usize) -> Result<(), InputError> {
    if expected == actual {
        Ok(())
    } else {
        Err(InputError::DimensionMismatch {
            what: what.to_owned(),
            expected,
            actual,
        })
    }
}

/// Checks that every value is finite; the error names the first entry that is not.
pub fn check_finite(what: &str, values: &[f64]) -> Result<(), InputError> {
    // A branch-free sum over the slice is the fast path; the position is searched only on failure.
    // `v - v` is 0 for a finite `v` and NaN for NaN or an infinity.
    #[allow(clippy::eq_op)]
    let all_finite = values.iter().fold(0.0_f64, |acc, v| acc + (v - v)) == 0.0;
    if all_finite {
        return Ok(());
    }
    let index = values.iter().position(|v| !v.is_finite()).unwrap_or(0);
    Err(InputError::NonFinite {
        what: what.to_owned(),
        index,
    })
}

/// Checks that `value` is finite and lies in `[min, max]` (either bound may be infinite).
pub fn check_range(what: &str, value: f64, min: f64, max: f64) -> Result<(), InputError> {
    if value.is_finite() && value >= min && value <= max {
        return Ok(());
    }
    if !value.is_finite() {
        return Err(InputError::NonFinite {
            what: what.to_owned(),
            index: 0,
        });
    }
    Err(InputError::OutOfRange {
        what: what.to_owned(),
        value,
        valid: describe_range(min, max),
    })
}

/// Checks that `value` is finite and strictly positive.
pub fn check_positive(what: &str, value: f64) -> Result<(), InputError> {
    if value.is_finite() && value > 0.0 {
        return Ok(());
    }
    if !value.is_finite() {
        return Err(InputError::NonFinite {
            what: what.to_owned(),
            index: 0,
        });
    }
    Err(InputError::OutOfRange {
        what: what.to_owned(),
        value,
        valid: "> 0".to_owned(),
    })
}

fn describe_range(min: f64, max: f64) -> String {
    match (min.is_finite(), max.is_finite()) {
        (true, true) => format!("[{min}, {max}]"),
        (true, false) => format!(">= {min}"),
        (false, true) => format!("<= {max}"),
        (false, false) => "any finite value".to_owned(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn dimension_mismatch_names_both_sizes() {
        let e = check_dimension("q", 19, 18).unwrap_err();
        assert_eq!(e.to_string(), "q has size 18, expected 19");
    }

    #[test]
    fn non_finite_names_the_first_bad_entry() {
        let e = check_finite("tau", &[1.0, 2.0, f64::INFINITY, f64::NAN]).unwrap_err();
        assert_eq!(
            e,
            InputError::NonFinite {
                what: "tau".into(),
                index: 2
            }
        );
        assert!(check_finite("empty", &[]).is_ok());
        assert!(check_finite("large", &[f64::MAX, -f64::MAX]).is_ok());
    }

    #[test]
    fn range_checks_bounds_and_finiteness() {
        assert!(check_range("mu", 0.0, 0.0, 1.0).is_ok());
        assert!(check_range("mu", 1.0, 0.0, 1.0).is_ok());
        let e = check_range("mu", 1.5, 0.0, 1.0).unwrap_err();
        assert_eq!(
            e.to_string(),
            "mu = 1.5 is outside its valid range ([0, 1])"
        );
        assert!(matches!(
            check_range("mu", f64::NAN, 0.0, 1.0),
            Err(InputError::NonFinite { .. })
        ));
        assert!(matches!(
            check_positive("dt", 0.0),
            Err(InputError::OutOfRange { .. })
        ));
        assert!(check_positive("dt", 1e-3).is_ok());
    }
}
