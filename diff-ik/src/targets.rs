//! The inputs and the report of one step: the targets at `t_{i+1}` and what the step did.

use centroidal_dynamics::{CentroidalState, CentroidalTarget, KinematicsStatus};
use nalgebra::{UnitQuaternion, Vector3};

/// The target of one foot at the instant `t_{i+1}` a step advances to (world axes).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct FootTarget {
    /// Reference position of the foot frame at `t_{i+1}` (m).
    pub position: Vector3<f64>,
    /// Reference velocity over the step, `(p_ref(t_{i+1}) − p_ref(t_i)) / dt` (m/s); zero in
    /// stance. `position − dt·velocity` is the reference at `t_i` the feedback compares with.
    pub velocity: Vector3<f64>,
    /// Whether the foot is in stance (weight `w_stance`) or in swing (`w_swing`).
    pub in_contact: bool,
}

impl FootTarget {
    /// A planted foot at `position`.
    #[must_use]
    pub fn stance(position: Vector3<f64>) -> Self {
        Self {
            position,
            velocity: Vector3::zeros(),
            in_contact: true,
        }
    }

    /// A swinging foot at `position` moving with `velocity`.
    #[must_use]
    pub fn swing(position: Vector3<f64>, velocity: Vector3<f64>) -> Self {
        Self {
            position,
            velocity,
            in_contact: false,
        }
    }
}

/// Every target of one step: the centroidal target, the base orientation and the feet.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StepTargets<'a> {
    /// CoM, linear and angular momentum at `t_{i+1}` (world axes, about the CoM). The linear
    /// momentum is the semi-implicit one of eq. (2c): `x_{i+1} = x_i + dt l_{i+1} / m`.
    pub centroidal: CentroidalTarget,
    /// Reference base orientation at `t_{i+1}` (world from base).
    pub base_orientation: UnitQuaternion<f64>,
    /// Reference base angular velocity over the step (world axes, rad/s); zero to hold.
    pub base_angular_velocity: Vector3<f64>,
    /// One target per foot, in the solver's foot order.
    pub feet: &'a [FootTarget],
}

/// What one step did.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct StepReport {
    /// [`KinematicsStatus::Tracked`], or [`KinematicsStatus::Damped`] if a task velocity or the
    /// solution was bounded, the damping had to grow, or an error exceeded
    /// `tracking_tolerance`. A flag of this step, not a failure: the motion is finite and
    /// bounded either way (see the crate doc on why a converged consensus can carry `Damped`
    /// kinematics).
    pub status: KinematicsStatus,
    /// The damping `λ` of the accepted solution.
    pub damping: f64,
    /// Whether a desired task velocity or the solution velocity was clamped.
    pub clamped: bool,
    /// Largest foot position error `‖p_ref(t_i) − p_f(q_i)‖` at the start of the step (m).
    pub max_foot_error: f64,
    /// CoM error `‖x_ref(t_i) − c(q_i)‖` at the start of the step (m).
    pub com_error: f64,
    /// Base orientation error `‖log(R_ref(t_i) R(q_i)ᵀ)‖` at the start of the step (rad).
    pub orientation_error: f64,
    /// The centroidal state the step started from, `c(q_i)` and `A_g(q_i) v_i` (world axes,
    /// about the CoM): what [`DiffIk::centroidal_state`](crate::DiffIk::centroidal_state) gives at the step's input, computed
    /// anyway to linearize.
    pub start: CentroidalState,
}
