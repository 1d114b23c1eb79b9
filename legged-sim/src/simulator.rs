//! The backend-independent interface of a floating-base robot simulator, and the plain-data types
//! it exchanges.

pub use centroidal_dynamics::TorqueClamp;
use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

use centroidal_dynamics::validate::{check_dimension, check_finite, check_positive, check_range};

use crate::body_contact::BodyContact;
use crate::error::SimError;

/// A simulator of a floating-base robot with foot–ground contact, stepped at the control period.
///
/// State conventions are the workspace's (Pinocchio's): `q = [x, y, z, qx, qy, qz, qw, joints…]`,
/// `v = [base linear velocity (base frame), base angular velocity (base frame), joint rates…]`.
/// Inputs are zero-order held: joint torques and base wrenches stay applied until replaced (a base
/// wrench for its duration). Every method that returns a [`SimError`] leaves the simulator
/// untouched.
pub trait Simulator {
    /// A short name of the backend (`"rust"`, `"mujoco"`).
    fn backend(&self) -> &'static str;
    /// The control period (s): the simulated time one [`Simulator::step`] advances.
    fn period(&self) -> f64;
    /// Simulated time since construction or the last [`Simulator::set_state`] (s).
    fn time(&self) -> f64;
    /// Number of configuration coordinates.
    fn nq(&self) -> usize;
    /// Number of velocity coordinates.
    fn nv(&self) -> usize;
    /// Sets the state (and the time to zero; contact forces and warm starts are reset). The
    /// quaternion must be unit to 1e-3; it is normalised.
    fn set_state(&mut self, q: &[f64], v: &[f64]) -> Result<(), SimError>;
    /// Sets the joint torques (`nv − 6` entries, v order), held until replaced. Each is clamped to
    /// the model's effort limit; the report says which were.
    fn set_joint_torques(&mut self, tau: &[f64]) -> Result<TorqueClamp, SimError>;
    /// Applies a wrench on the base for `wrench.duration` seconds of simulated time, replacing the
    /// previous one.
    fn apply_base_wrench(&mut self, wrench: &BaseWrench) -> Result<(), SimError>;
    /// Advances the simulation by one control period.
    fn step(&mut self) -> StepStatus;
    /// The configuration.
    fn q(&self) -> &[f64];
    /// The generalized velocity.
    fn v(&self) -> &[f64];
    /// Per foot (in the order given at construction), its contact state after the last step.
    fn contacts(&self) -> &[FootContact];
    /// The body other than a foot with the lowest link index that touches the ground after the
    /// last step, if any (see [`crate::body_contact`] for the checked geometry). Detection only:
    /// these bodies receive no contact force. Allocates nothing.
    fn body_contact(&self) -> Option<BodyContact>;
    /// The name of the link `link` (its index in the model's frames: the URDF link name), as
    /// reported by [`Simulator::body_contact`]; `None` for an index out of range.
    fn link_name(&self, link: usize) -> Option<&str>;
}

/// A wrench applied on the robot's base for a while: a world-frame force through the base frame's
/// origin and a world-frame torque.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct BaseWrench {
    /// Force on world axes (N), acting at the base frame's origin.
    pub force: Vector3<f64>,
    /// Torque on world axes (N·m).
    pub torque: Vector3<f64>,
    /// How long it acts (s), from the next step on; one control period applies it for one step.
    /// Zero removes the current wrench.
    pub duration: f64,
}

impl BaseWrench {
    /// A pure force (world frame) at the base origin for `duration` seconds.
    pub fn force(force: Vector3<f64>, duration: f64) -> Self {
        Self {
            force,
            torque: Vector3::zeros(),
            duration,
        }
    }

    pub(crate) fn check(&self) -> Result<(), SimError> {
        check_finite("wrench.force", self.force.as_slice())?;
        check_finite("wrench.torque", self.torque.as_slice())?;
        check_range("wrench.duration", self.duration, 0.0, f64::INFINITY)?;
        Ok(())
    }
}

/// The contact state of one foot.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct FootContact {
    /// Whether the ground pushed on the foot during the last step (mean normal force > 0).
    pub in_contact: bool,
    /// Mean contact force of the ground on the foot over the last step (N, world frame).
    pub force: Vector3<f64>,
    /// Centre of the foot sphere (m, world frame), at the current state.
    pub center: Vector3<f64>,
    /// Signed distance between the sphere and the ground (m): negative is penetration.
    pub gap: f64,
}

/// The numerical outcome of a step.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[non_exhaustive]
pub enum StepStatus {
    /// The step completed; the contact solver converged in every sub-step.
    Ok,
    /// The step completed, but the contact solver reached its iteration cap in a sub-step; its last
    /// iterate (feasible: inside the friction cones) was used.
    ContactIterationLimit,
    /// The state became non-finite or exceeded the speed bound: the step was undone, the state is
    /// the one before the step.
    Diverged,
}

/// Checks a state (sizes, finiteness, quaternion norm) and returns the quaternion norm.
pub(crate) fn check_state(q: &[f64], v: &[f64], nq: usize, nv: usize) -> Result<f64, SimError> {
    check_dimension("q", nq, q.len())?;
    check_dimension("v", nv, v.len())?;
    check_finite("q", q)?;
    check_finite("v", v)?;
    let norm = q[3..7].iter().map(|x| x * x).sum::<f64>().sqrt();
    check_range("base quaternion norm", norm, 1.0 - 1e-3, 1.0 + 1e-3)?;
    Ok(norm)
}

/// Checks joint torques (sizes, finiteness).
pub(crate) fn check_torques(tau: &[f64], n: usize) -> Result<(), SimError> {
    check_dimension("tau", n, tau.len())?;
    Ok(check_finite("tau", tau)?)
}

/// Largest number of sub-steps per control period of either backend. Each sub-step is a full
/// dynamics and contact solve, so a step's cost grows linearly with the count; at 1000 a 1 ms
/// period is integrated at 1 µs, far below what the first-order integration error needs (see
/// `tests/integration/free_flight.rs`), and a larger count only makes a step slower.
pub const MAX_SUBSTEPS: usize = 1000;

/// Checks the settings every backend has: the control period, the sub-step count (in
/// `[1, MAX_SUBSTEPS]`), the friction coefficient and the divergence speed bound.
pub(crate) fn validate_common(
    period: f64,
    substeps: usize,
    friction: f64,
    max_speed: f64,
) -> Result<(), SimError> {
    check_positive("period", period)?;
    check_range("substeps", substeps as f64, 1.0, MAX_SUBSTEPS as f64)?;
    check_range("friction", friction, 0.0, f64::INFINITY)?;
    check_positive("max_speed", max_speed)?;
    Ok(())
}
