//! The entry checks of the algorithms, on the shared checks of
//! [`centroidal_dynamics::validate`].

use centroidal_dynamics::validate::{check_dimension, check_finite};

use crate::error::ModelError;
use crate::model::{JointKind, Model};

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
            if norm < 1e-6 {
                return Err(ModelError::DegenerateQuaternion { norm });
            }
        }
    }
    Ok(())
}
