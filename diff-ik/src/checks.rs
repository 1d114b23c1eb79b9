//! The checks of every input at the entry points: sizes, finiteness, quaternion norms. An
//! input that fails one is reported before anything is computed or written.

use centroidal_dynamics::validate::{check_dimension, check_finite};

use crate::error::IkError;
use crate::solver::DiffIk;
use crate::targets::StepTargets;

/// Checks that a quaternion `[x, y, z, w]` is finite and can be normalized.
pub(crate) fn check_quaternion(what: &str, x: &[f64]) -> Result<(), IkError> {
    check_finite(what, x)?;
    let norm = x.iter().map(|a| a * a).sum::<f64>().sqrt();
    if norm < 1e-6 {
        return Err(IkError::DegenerateQuaternion {
            what: what.to_owned(),
            norm,
        });
    }
    Ok(())
}

/// Checks one `Vector3` per foot, naming the first bad entry by `foot·3 + axis`.
fn check_foot_vectors<'a>(
    what: &str,
    vectors: impl Iterator<Item = &'a nalgebra::Vector3<f64>>,
) -> Result<(), IkError> {
    for (k, p) in vectors.enumerate() {
        if let Some(i) = p.iter().position(|a| !a.is_finite()) {
            return Err(IkError::NonFinite {
                what: format!("{what} (index foot·3 + axis)"),
                index: 3 * k + i,
            });
        }
    }
    Ok(())
}

impl DiffIk {
    /// Checks a configuration: nq entries, finite, a base quaternion that can be normalized.
    pub(crate) fn check_configuration(&self, q: &[f64]) -> Result<(), IkError> {
        check_dimension("q", self.nq, q.len())?;
        check_finite("q", q)?;
        check_quaternion("base quaternion of q", &q[3..7])
    }

    /// Checks a state: [`DiffIk::check_configuration`] and a finite velocity of nv entries.
    pub(crate) fn check_state(&self, q: &[f64], v: &[f64]) -> Result<(), IkError> {
        check_dimension("q", self.nq, q.len())?;
        check_dimension("v", self.nv, v.len())?;
        check_finite("q", q)?;
        check_quaternion("base quaternion of q", &q[3..7])?;
        Ok(check_finite("v", v)?)
    }

    /// Checks a step's targets: finite, one per foot, a base orientation that can be
    /// normalized.
    pub(crate) fn check_targets(&self, t: &StepTargets<'_>) -> Result<(), IkError> {
        let c = &t.centroidal;
        check_finite("centroidal target time", &[c.time])?;
        check_finite("target CoM", c.com.as_slice())?;
        check_finite("target linear momentum", c.linear_momentum.as_slice())?;
        check_finite("target angular momentum", c.angular_momentum.as_slice())?;
        check_quaternion(
            "target base orientation",
            t.base_orientation.as_ref().coords.as_slice(),
        )?;
        check_finite(
            "target base angular velocity",
            t.base_angular_velocity.as_slice(),
        )?;
        check_dimension("foot targets", self.feet.len(), t.feet.len())?;
        check_foot_vectors("foot target position", t.feet.iter().map(|f| &f.position))?;
        check_foot_vectors("foot target velocity", t.feet.iter().map(|f| &f.velocity))
    }
}
