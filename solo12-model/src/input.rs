//! The entry checks of the algorithms, on the shared checks of
//! [`centroidal_dynamics::validate`].

use centroidal_dynamics::validate::{check_dimension, check_finite};

use crate::error::ModelError;
use crate::model::{JointKind, Model};
use crate::spatial::Placement;

/// Checks an input vector: `expected` entries, every one finite.
pub(crate) fn check_vector(what: &str, x: &[f64], expected: usize) -> Result<(), ModelError> {
    check_dimension(what, expected, x.len())?;
    check_finite(what, x)?;
    Ok(())
}

/// Checks a configuration: size, finiteness, and a usable base quaternion.
pub(crate) fn check_configuration(model: &Model, q: &[f64]) -> Result<(), ModelError> {
    check_vector("q", q, model.nq)?;
    for joint in &model.joints {
        if joint.kind == JointKind::FreeFlyer {
            let quat = &q[joint.idx_q + 3..joint.idx_q + 7];
            let norm = quat.iter().map(|x| x * x).sum::<f64>().sqrt();
            // A norm that overflows (components near 1e154 and above) cannot be normalised.
            if !(norm >= 1e-6 && norm.is_finite()) {
                return Err(ModelError::DegenerateQuaternion { norm });
            }
        }
    }
    Ok(())
}

/// Whether every value is finite: a branch-free reduction that the compiler vectorises.
#[inline]
fn all_finite(x: &[f64]) -> bool {
    x.iter().fold(true, |ok, v| ok & v.is_finite())
}

/// Checks a result computed from finite input: every entry finite, or
/// [`ModelError::NonFiniteResult`] naming the result and its first non-finite entry.
#[inline]
pub(crate) fn check_result(what: &str, x: &[f64]) -> Result<(), ModelError> {
    if all_finite(x) {
        return Ok(());
    }
    Err(ModelError::NonFiniteResult {
        what: what.to_owned(),
        index: x.iter().position(|v| !v.is_finite()).unwrap_or(0),
    })
}

/// As [`check_result`] for placements: the index is that of the first non-finite placement.
pub(crate) fn check_placements(what: &str, placements: &[Placement]) -> Result<(), ModelError> {
    let finite =
        |p: &Placement| all_finite(p.rotation.as_slice()) & all_finite(p.translation.as_slice());
    if placements.iter().fold(true, |ok, p| ok & finite(p)) {
        return Ok(());
    }
    Err(ModelError::NonFiniteResult {
        what: what.to_owned(),
        index: placements.iter().position(|p| !finite(p)).unwrap_or(0),
    })
}
