//! The tracking reference: what a whole-body controller needs from a plan at one instant.

use nalgebra::{Quaternion, UnitQuaternion, Vector3};
use serde::{Deserialize, Serialize};

use crate::{CentroidalError, Wrench, check};

/// The reference of one foot (effector) at one instant.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct FootReference {
    /// Foot position (world, m).
    pub position: Vector3<f64>,
    /// Foot linear velocity (world, m/s).
    pub velocity: Vector3<f64>,
    /// Whether the foot is planned to be in contact.
    pub in_contact: bool,
}

/// The reference of a whole-body controller at one instant, all on world axes.
///
/// Fields are public so that a controller loop can update one value in place without
/// allocating; [`TrackingReference::validate`] checks it (deserialization always does).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "TrackingReferenceData")]
pub struct TrackingReference {
    /// Time (s).
    pub time: f64,
    /// CoM position `x_ref` (m).
    pub com: Vector3<f64>,
    /// Linear momentum `l_ref` (kg·m/s).
    pub linear_momentum: Vector3<f64>,
    /// Angular momentum `k_ref` about the CoM (kg·m²/s).
    pub angular_momentum: Vector3<f64>,
    /// Base orientation `q_b,ref` (world from base). Serialized as `[qx, qy, qz, qw]`.
    pub base_orientation: UnitQuaternion<f64>,
    /// Reference centroidal wrench `W_ref` about the CoM, gravity excluded (N, N·m).
    pub wrench: Wrench,
    /// Per-foot references, in contact-plan effector order.
    pub feet: Vec<FootReference>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct TrackingReferenceData {
    time: f64,
    com: Vector3<f64>,
    linear_momentum: Vector3<f64>,
    angular_momentum: Vector3<f64>,
    base_orientation: Quaternion<f64>,
    wrench: Wrench,
    feet: Vec<FootReference>,
}

impl TryFrom<TrackingReferenceData> for TrackingReference {
    type Error = CentroidalError;
    fn try_from(d: TrackingReferenceData) -> Result<Self, Self::Error> {
        let r = Self {
            time: d.time,
            com: d.com,
            linear_momentum: d.linear_momentum,
            angular_momentum: d.angular_momentum,
            base_orientation: check::unit_quaternion(d.base_orientation, || {
                "tracking reference, base orientation".to_owned()
            })?,
            wrench: d.wrench,
            feet: d.feet,
        };
        r.validate()?;
        Ok(r)
    }
}

crate::json::json_io!(TrackingReference, TrackingReferenceData);

impl TrackingReference {
    /// Checks that every value is finite.
    ///
    /// # Errors
    /// [`CentroidalError::NonFinite`].
    pub fn validate(&self) -> Result<(), CentroidalError> {
        check::finite(self.time, || "tracking reference, time".to_owned())?;
        check::finite3(&self.com, || "tracking reference, CoM".to_owned())?;
        check::finite3(&self.linear_momentum, || {
            "tracking reference, linear momentum".to_owned()
        })?;
        check::finite3(&self.angular_momentum, || {
            "tracking reference, angular momentum".to_owned()
        })?;
        check::finite_slice(self.base_orientation.coords.as_slice(), || {
            "tracking reference, base orientation".to_owned()
        })?;
        if !self.wrench.is_finite() {
            return Err(CentroidalError::NonFinite {
                what: "tracking reference, wrench".to_owned(),
                index: 0,
            });
        }
        for (j, f) in self.feet.iter().enumerate() {
            check::finite3(&f.position, || {
                format!("tracking reference, foot {j} position")
            })?;
            check::finite3(&f.velocity, || {
                format!("tracking reference, foot {j} velocity")
            })?;
        }
        Ok(())
    }
}
