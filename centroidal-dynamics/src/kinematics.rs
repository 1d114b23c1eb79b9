//! The seam between the centroidal planners and a whole-body kinematics solver.
//!
//! The planners (the kino-dynamic optimizer and the learned planner) produce centroidal
//! quantities; a kinematics solver (for instance differential inverse kinematics) turns them
//! into generalized positions and velocities. The planners call it through these traits, so
//! they do not depend on any particular solver. [`KinematicsStep`] advances one planning step
//! (the learned planner's loop); [`TrajectoryKinematics`] tracks a whole centroidal trajectory
//! (the optimizer's kino-dynamic consensus loop).
//!
//! Conventions: `q` and `v` follow Pinocchio's free-flyer layout,
//! `q = [x, y, z, qx, qy, qz, qw, joints…]` and `v = [base linear velocity (base frame),
//! base angular velocity (base frame), joint rates…]`.

use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

use crate::{
    CentroidalState, CentroidalTrajectory, ContactPlan, HeadingProfile, WholeBodyTrajectory,
};

/// The centroidal quantities a kinematics step tracks at one instant of the planning grid.
///
/// All vectors are on world axes; momenta are about the centre of mass.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct CentroidalTarget {
    /// Time of the instant the step advances to (s).
    pub time: f64,
    /// Centre of mass position (m).
    pub com: Vector3<f64>,
    /// Linear momentum (kg·m/s).
    pub linear_momentum: Vector3<f64>,
    /// Angular momentum about the centre of mass (kg·m²/s).
    pub angular_momentum: Vector3<f64>,
}

/// How a kinematics step ended. The state it wrote is always finite.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[non_exhaustive]
pub enum KinematicsStatus {
    /// Every task was met to the solver's tolerance.
    Tracked,
    /// A task could not be met (unreachable or singular); the motion was damped and bounded.
    Damped,
}

/// One step of a stateful kinematics solver on the planning grid.
///
/// The solver knows the contact plan (which feet are planted where, which swing where) from its
/// construction; each call gives it the centroidal target of the next instant and the current
/// state, which it advances in place by one planning step.
pub trait KinematicsStep {
    /// The solver's error for bad input (wrong sizes, non-finite values).
    type Error: std::error::Error + Send + Sync + 'static;

    /// Number of generalized positions the solver expects.
    fn nq(&self) -> usize;

    /// Number of generalized velocities the solver expects.
    fn nv(&self) -> usize;

    /// Advances `q` and `v` in place by one planning step so that the robot tracks `target`
    /// at `target.time`.
    fn step(
        &mut self,
        target: &CentroidalTarget,
        q: &mut [f64],
        v: &mut [f64],
    ) -> Result<KinematicsStatus, Self::Error>;

    /// The target that the step to `time` from `(q, v)` steers towards whatever target it is
    /// given, if the solver fixes one itself: in a flight phase no contact wrench acts, and a
    /// solver may follow the centroidal dynamics there instead of its target. A planner need
    /// not predict a target for such a step. The default, `None`, is a solver that tracks the
    /// target it is given.
    ///
    /// # Errors
    /// As [`KinematicsStep::step`], for bad input.
    fn prescribed_target(
        &mut self,
        time: f64,
        q: &[f64],
        v: &[f64],
    ) -> Result<Option<CentroidalTarget>, Self::Error> {
        let _ = (time, q, v);
        Ok(None)
    }
}

/// The result of tracking a whole centroidal trajectory with a kinematics solver.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct TrackedMotion {
    /// The whole-body motion, on the reference's grid (same `t0`, `dt` and number of samples;
    /// sample 0 is the initial state `q0`, `v0`).
    pub whole_body: WholeBodyTrajectory,
    /// The centroidal state the whole-body motion achieves at each sample: CoM `com(q_i)` and
    /// momenta `A_g(q_i) v_i` (world axes, about the CoM). The optimizer's consensus terms pull
    /// its next centroidal solution towards these.
    pub achieved: Vec<CentroidalState>,
    /// [`KinematicsStatus::Tracked`] if every step was tracked, else
    /// [`KinematicsStatus::Damped`].
    pub status: KinematicsStatus,
}

/// A whole-trajectory kinematics solver, for the kino-dynamic consensus loop of the optimizer:
/// given a centroidal reference and the contact plan, it returns the whole-body motion that
/// tracks it, and the centroidal state that motion actually has.
///
/// Contract: the returned [`TrackedMotion::whole_body`] has `reference.len()` samples on the
/// grid of `reference`, and [`TrackedMotion::achieved`] has as many entries. Feet in contact
/// (per `contacts`, at each sample time `t_i`) stay at their contact positions; swing feet
/// move between them as the solver chooses.
pub trait TrajectoryKinematics {
    /// The solver's error for bad input (wrong sizes, non-finite values, unknown effectors).
    type Error: std::error::Error + Send + Sync + 'static;

    /// Number of generalized positions the solver expects.
    fn nq(&self) -> usize;

    /// Number of generalized velocities the solver expects.
    fn nv(&self) -> usize;

    /// Tracks `reference` (CoM, linear and angular momentum per sample) from the initial state
    /// `q0` (nq entries) and `v0` (nv entries) under the contact plan `contacts`.
    fn track(
        &mut self,
        reference: &CentroidalTrajectory,
        contacts: &ContactPlan,
        q0: &[f64],
        v0: &[f64],
    ) -> Result<TrackedMotion, Self::Error>;

    /// [`TrajectoryKinematics::track`] of a motion whose base turns with `heading` (rad about
    /// world z over time; see [`HeadingProfile`]): the solver's base orientation reference
    /// follows it. The default ignores the heading and calls
    /// [`track`](TrajectoryKinematics::track), which suits a solver without a base
    /// orientation reference.
    ///
    /// # Errors
    /// As [`TrajectoryKinematics::track`].
    fn track_turning(
        &mut self,
        reference: &CentroidalTrajectory,
        contacts: &ContactPlan,
        heading: &HeadingProfile,
        q0: &[f64],
        v0: &[f64],
    ) -> Result<TrackedMotion, Self::Error> {
        let _ = heading;
        self.track(reference, contacts, q0, v0)
    }

    /// The solver's feet at `q`, for checking them against a plan's first contacts before
    /// tracking it: each foot's effector name and position (world, m), and the height its
    /// targets sit above the plan's contact positions (the foot ball's radius for ground
    /// points). The default, `None`, is a solver that does not know where its feet are.
    ///
    /// # Errors
    /// As [`TrajectoryKinematics::track`], for bad input.
    fn initial_feet(&mut self, q: &[f64]) -> Result<Option<InitialFeet>, Self::Error> {
        let _ = q;
        Ok(None)
    }
}

/// Where a kinematics solver's feet are in a configuration ([`TrajectoryKinematics::initial_feet`]).
#[derive(Clone, Debug, PartialEq)]
pub struct InitialFeet {
    /// Per foot, its effector name and its position (world, m).
    pub feet: Vec<(String, Vector3<f64>)>,
    /// Height (world z, m) of the foot targets above the plan's contact positions.
    pub contact_height_offset: f64,
}
