//! Contact forces: per step and per effector, a force, a centre of pressure and a yaw torque.

use nalgebra::{Vector2, Vector3};
use serde::{Deserialize, Serialize};

use crate::{CentroidalError, check};

/// The contact variables of one effector at one step, as in the paper's eq. (2c)–(2d).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct ContactForce {
    /// Contact force `F_e` exerted by the environment on the robot (world axes, N).
    pub force: Vector3<f64>,
    /// Centre of pressure `z_e` in the contact frame's x, y (m), relative to the contact
    /// position.
    pub cop: Vector2<f64>,
    /// Torque `τ_e` about the contact normal `R_e[:, z]` (N·m).
    pub torque: f64,
}

impl ContactForce {
    /// A pure force applied at the contact position (zero CoP, zero torque).
    #[must_use]
    pub fn from_force(force: Vector3<f64>) -> Self {
        Self {
            force,
            cop: Vector2::zeros(),
            torque: 0.0,
        }
    }

    /// Whether every component is finite.
    #[must_use]
    pub fn is_finite(&self) -> bool {
        self.force.iter().all(|v| v.is_finite())
            && self.cop.iter().all(|v| v.is_finite())
            && self.torque.is_finite()
    }
}

/// Contact forces of a trajectory: `samples[i][j]` is the contact of effector `effectors[j]`
/// at step `i`, `None` for no force (the effector is in swing, or carries nothing).
///
/// The effector names refer to a [`ContactPlan`](crate::ContactPlan); they need not list all
/// of its effectors (a missing one carries no force), nor in the same order.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "ContactForcesData")]
pub struct ContactForces {
    effectors: Vec<String>,
    samples: Vec<Vec<Option<ContactForce>>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct ContactForcesData {
    effectors: Vec<String>,
    samples: Vec<Vec<Option<ContactForce>>>,
}

impl TryFrom<ContactForcesData> for ContactForces {
    type Error = CentroidalError;
    fn try_from(d: ContactForcesData) -> Result<Self, Self::Error> {
        Self::new(d.effectors, d.samples)
    }
}

impl ContactForces {
    /// Forces for effectors `effectors` (unique names); every row of `samples` has one entry per
    /// effector.
    ///
    /// # Errors
    /// [`CentroidalError::DuplicateName`], [`CentroidalError::DimensionMismatch`],
    /// [`CentroidalError::NonFinite`].
    pub fn new(
        effectors: Vec<String>,
        samples: Vec<Vec<Option<ContactForce>>>,
    ) -> Result<Self, CentroidalError> {
        for (k, e) in effectors.iter().enumerate() {
            if effectors[..k].contains(e) {
                return Err(CentroidalError::duplicate_effector(e.clone()));
            }
        }
        for (i, row) in samples.iter().enumerate() {
            check::length(effectors.len(), row.len(), || {
                format!("contact forces, step {i}")
            })?;
            for (j, c) in row.iter().enumerate() {
                if c.is_some_and(|c| !c.is_finite()) {
                    return Err(CentroidalError::NonFinite {
                        what: format!("contact forces of {}, by step", effectors[j]),
                        index: i,
                    });
                }
            }
        }
        Ok(Self { effectors, samples })
    }

    /// The effector names, in column order.
    #[must_use]
    pub fn effectors(&self) -> &[String] {
        &self.effectors
    }

    /// The rows, one per step.
    #[must_use]
    pub fn samples(&self) -> &[Vec<Option<ContactForce>>] {
        &self.samples
    }

    /// Number of steps.
    #[must_use]
    pub fn len(&self) -> usize {
        self.samples.len()
    }

    /// Whether there is no step.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.samples.is_empty()
    }

    /// The contact of column `j` at step `i` (`None` if absent or out of range).
    #[must_use]
    pub fn get(&self, i: usize, j: usize) -> Option<&ContactForce> {
        self.samples
            .get(i)
            .and_then(|r| r.get(j))
            .and_then(Option::as_ref)
    }
}
