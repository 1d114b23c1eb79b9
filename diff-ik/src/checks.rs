//! The checks of every input at the entry points: sizes, finiteness, quaternion norms, the
//! range of the targets. An input that fails one is reported before anything is computed or
//! written.

use centroidal_dynamics::validate::{check_dimension, check_finite};
use solo12_model::limits::MAX_POSITION;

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

/// Whether `scale · a` is a displacement beyond the world range the kinematic passes compute
/// in, `|scale · a| > MAX_POSITION` (m, [`solo12_model::limits::MAX_POSITION`]). A target is
/// checked as a position (`scale` 1), or as a velocity or momentum by the displacement it
/// makes over one step (`dt`, `dt / m`): with every term of a task error
/// `p_ref − dt v_ref − p(q)` within the range, the error and its norm are finite.
fn beyond_range(a: f64, scale: f64) -> bool {
    (a * scale).abs() > MAX_POSITION
}

/// The error of an entry `value` of `what` that is [`beyond_range`] at `scale`.
fn out_of_range(what: String, value: f64, scale: f64) -> IkError {
    IkError::OutOfRange {
        what,
        value,
        valid: format!("|x| <= {:e}", MAX_POSITION / scale),
    }
}

/// Checks that no entry of `x` is [`beyond_range`] at `scale`.
fn check_displacement(what: &str, x: &[f64], scale: f64) -> Result<(), IkError> {
    match x.iter().position(|&a| beyond_range(a, scale)) {
        None => Ok(()),
        Some(i) => Err(out_of_range(format!("{what}[{i}]"), x[i], scale)),
    }
}

/// Checks one `Vector3` per foot, finite (naming the first bad entry by `foot·3 + axis`) and
/// not [`beyond_range`] at `scale`.
fn check_foot_vectors<'a>(
    what: &str,
    vectors: impl Iterator<Item = &'a nalgebra::Vector3<f64>>,
    scale: f64,
) -> Result<(), IkError> {
    for (k, p) in vectors.enumerate() {
        if let Some(i) = p.iter().position(|a| !a.is_finite()) {
            return Err(IkError::NonFinite {
                what: format!("{what} (index foot·3 + axis)"),
                index: 3 * k + i,
            });
        }
        if let Some(i) = p.iter().position(|&a| beyond_range(a, scale)) {
            return Err(out_of_range(
                format!("{what} of foot {k}, axis {i}"),
                p[i],
                scale,
            ));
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
    /// normalized, the CoM and foot positions and the displacements of their velocities over
    /// a step within the world range of the model ([`check_displacement`]).
    pub(crate) fn check_targets(&self, t: &StepTargets<'_>) -> Result<(), IkError> {
        let c = &t.centroidal;
        let dt = self.settings.dt;
        check_finite("centroidal target time", &[c.time])?;
        check_finite("target CoM", c.com.as_slice())?;
        check_finite("target linear momentum", c.linear_momentum.as_slice())?;
        check_displacement("target CoM", c.com.as_slice(), 1.0)?;
        check_displacement(
            "target linear momentum",
            c.linear_momentum.as_slice(),
            dt / self.mass,
        )?;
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
        let feet = t.feet.iter();
        check_foot_vectors(
            "foot target position",
            feet.clone().map(|f| &f.position),
            1.0,
        )?;
        check_foot_vectors("foot target velocity", feet.map(|f| &f.velocity), dt)
    }
}
