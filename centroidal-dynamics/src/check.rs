//! Private validation helpers shared by the constructors and the JSON loaders: the shared
//! checks of [`crate::validate`] with names built only on failure, and the checks particular
//! to this crate's types (unit quaternions, time intervals).

use nalgebra::{Quaternion, UnitQuaternion, Vector2, Vector3};

use crate::validate::{check_dimension_with, check_finite_with, check_positive};
use crate::{CentroidalError, TIME_TOLERANCE};

/// How far from 1 the norm of a quaternion may be before it is rejected.
const QUATERNION_NORM_TOLERANCE: f64 = 1e-6;

pub(crate) fn finite(value: f64, what: impl FnOnce() -> String) -> Result<(), CentroidalError> {
    finite_slice(std::slice::from_ref(&value), what)
}

pub(crate) fn finite_slice(
    values: &[f64],
    what: impl FnOnce() -> String,
) -> Result<(), CentroidalError> {
    Ok(check_finite_with(values, what)?)
}

pub(crate) fn finite3(
    v: &Vector3<f64>,
    what: impl FnOnce() -> String,
) -> Result<(), CentroidalError> {
    finite_slice(v.as_slice(), what)
}

pub(crate) fn finite2(
    v: &Vector2<f64>,
    what: impl FnOnce() -> String,
) -> Result<(), CentroidalError> {
    finite_slice(v.as_slice(), what)
}

/// Accepts a quaternion whose norm is 1 within 1e-6. One within a few ulps is kept as is (so a
/// value written by this crate reads back bit for bit); otherwise it is normalized.
pub(crate) fn unit_quaternion(
    q: Quaternion<f64>,
    what: impl Fn() -> String,
) -> Result<UnitQuaternion<f64>, CentroidalError> {
    finite_slice(q.coords.as_slice(), &what)?;
    let norm = q.norm();
    if (norm - 1.0).abs() > QUATERNION_NORM_TOLERANCE {
        return Err(CentroidalError::NonUnitQuaternion { what: what(), norm });
    }
    if (norm - 1.0).abs() <= 4.0 * f64::EPSILON {
        Ok(UnitQuaternion::new_unchecked(q))
    } else {
        Ok(UnitQuaternion::new_normalize(q))
    }
}

/// A finite, non-empty, increasing interval `[start, end)`: `end > start + TIME_TOLERANCE`.
pub(crate) fn interval(
    start: f64,
    end: f64,
    what: impl Fn() -> String,
) -> Result<(), CentroidalError> {
    finite(start, || format!("{}, start", what()))?;
    finite(end, || format!("{}, end", what()))?;
    if end > start + TIME_TOLERANCE {
        Ok(())
    } else {
        Err(CentroidalError::InvalidInterval {
            what: what(),
            start,
            end,
        })
    }
}

/// A finite, positive value.
pub(crate) fn positive(value: f64, what: impl FnOnce() -> String) -> Result<(), CentroidalError> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Ok(check_positive(&what(), value)?)
    }
}

/// A finite, positive time step.
pub(crate) fn time_step(dt: f64) -> Result<(), CentroidalError> {
    positive(dt, || "time step".to_owned())
}

/// `found` entries where `expected` are required.
pub(crate) fn length(
    expected: usize,
    found: usize,
    what: impl FnOnce() -> String,
) -> Result<(), CentroidalError> {
    Ok(check_dimension_with(expected, found, what)?)
}
