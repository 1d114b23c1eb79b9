//! The paper's "original" planner: the kino-dynamic optimizer (centroidal SOCP in consensus
//! with differential IK) on a motion, from the robot standing at the motion's start.

use std::time::Instant;

use centroidal_dynamics::{CentroidalTrajectory, WholeBodyTrajectory};
use diff_ik::DiffIk;
use kinodynamic_opt::{ConsensusStatus, KinodynamicOptimizer, MotionDescription, SolverSettings};
use nalgebra::Vector3;

use crate::error::ExperimentError;
use crate::motions::Motion;
use crate::robot_setup::RobotSetup;
use crate::summary::OptimizerSummary;

/// An optimized motion.
#[derive(Clone, Debug)]
pub struct OptimizedMotion {
    /// Centroidal plan (with contact forces; wrenches are the reference wrenches).
    pub centroidal: CentroidalTrajectory,
    /// Whole-body plan in consensus with it.
    pub whole_body: WholeBodyTrajectory,
    /// The centroidal motion the whole-body plan realizes ([`DiffIk::realized_centroidal`]).
    pub realized: CentroidalTrajectory,
    /// Status and residuals.
    pub summary: OptimizerSummary,
    /// Wall time of the whole kino-dynamic optimization and of the realized reference (s).
    pub seconds: f64,
}

/// What the optimizer starts a motion from: the robot's IK in the consensus settings, the robot
/// at rest in its default posture with the feet on the ground at the motion's start pose
/// ([`DiffIk::at_rest_on_ground_at`]), and its CoM's offset from the gait's nominal CoM.
#[derive(Clone, Debug)]
pub struct OptimizerStart {
    /// The consensus IK ([`RobotSetup::consensus_ik_settings`]).
    pub ik: DiffIk,
    /// Configuration.
    pub q0: Vec<f64>,
    /// Velocity (zero).
    pub v0: Vec<f64>,
    /// CoM of `(q0, v0)` minus the gait's nominal start CoM (m, world).
    pub offset: Vector3<f64>,
}

/// The optimizer's start for `motion` (see [`OptimizerStart`]).
///
/// # Errors
/// [`ExperimentError::Stage`] if the IK cannot be built or put on the ground.
pub fn optimizer_start(
    setup: &RobotSetup,
    motion: &Motion,
) -> Result<OptimizerStart, ExperimentError> {
    let err = |e| ExperimentError::stage("kinematics", motion.name.clone(), e);
    let mut ik = setup.ik(setup.consensus_ik_settings(motion), &motion.name)?;
    let (q0, v0) = ik
        .at_rest_on_ground_at(&motion.gait.start_pose(), setup.robot().foot_radius())
        .map_err(err)?;
    let start = ik.centroidal_state(&q0, &v0).map_err(err)?;
    Ok(OptimizerStart {
        offset: start.com - motion.gait.com_start(),
        ik,
        q0,
        v0,
    })
}

/// Optimizes `motion` with the robot's solver settings ([`RobotSetup::solver_settings`],
/// [`optimize_with`]).
///
/// # Errors
/// As [`optimize_with`].
pub fn optimize(setup: &RobotSetup, motion: &Motion) -> Result<OptimizedMotion, ExperimentError> {
    optimize_with(setup, motion, &setup.solver_settings())
}

/// Optimizes `motion` with `settings`, and computes the centroidal motion its whole-body plan
/// realizes; timed end to end, the description's construction included. A plan that did not
/// converge is returned with its status ([`OptimizerSummary::converged`] false): the caller
/// decides what to do with it.
///
/// # Errors
/// [`ExperimentError::Stage`] if the description is rejected or the optimization fails
/// outright.
pub fn optimize_with(
    setup: &RobotSetup,
    motion: &Motion,
    settings: &SolverSettings,
) -> Result<OptimizedMotion, ExperimentError> {
    optimize_from(
        setup,
        motion,
        settings,
        &mut optimizer_start(setup, motion)?,
    )
}

/// [`optimize_with`] from a prepared start (its IK is used and left in the plan's final
/// state): what the timing covers, from the motion description to the realized reference.
///
/// # Errors
/// As [`optimize_with`].
pub fn optimize_from(
    setup: &RobotSetup,
    motion: &Motion,
    settings: &SolverSettings,
    start: &mut OptimizerStart,
) -> Result<OptimizedMotion, ExperimentError> {
    optimize_adjusted(setup, motion, settings, start, |_| {}, None)
}

/// [`optimize_from`] with the motion's description changed by `adjust` before the optimizer
/// is built, and its first subproblem linearized around `warm_start` if given
/// ([`KinodynamicOptimizer::warm_start`]): for instance to continue a plan later, from
/// another state ([`crate::recovery`]).
///
/// # Errors
/// As [`optimize_with`], and [`ExperimentError::Stage`] for a warm start that does not fit
/// the description ([`KinodynamicOptimizer::warm_start`]).
pub fn optimize_adjusted(
    setup: &RobotSetup,
    motion: &Motion,
    settings: &SolverSettings,
    start: &mut OptimizerStart,
    adjust: impl FnOnce(&mut MotionDescription),
    warm_start: Option<&CentroidalTrajectory>,
) -> Result<OptimizedMotion, ExperimentError> {
    let err = |e| ExperimentError::stage("optimizing", motion.name.clone(), e);
    let started = Instant::now();
    let ik = &mut start.ik;
    let reach = setup.reach_limits(motion.gait.start_pose().yaw, motion)?;
    let mut description =
        MotionDescription::from_gait(&motion.gait, ik.model().total_mass(), reach, start.offset);
    description.settings = *settings;
    description.yaw_inertia = ik
        .yaw_inertia(&start.q0)
        .map_err(|e| ExperimentError::stage("optimizing", motion.name.clone(), e))?;
    adjust(&mut description);
    let mut optimizer = KinodynamicOptimizer::new(&description).map_err(err)?;
    if let Some(plan) = warm_start {
        optimizer.warm_start(plan).map_err(err)?;
    }
    let plan = optimizer.optimize(ik, &start.q0, &start.v0).map_err(err)?;
    let realized = ik
        .realized_centroidal(&plan.whole_body)
        .map_err(|e| ExperimentError::stage("optimizing", motion.name.clone(), e))?;
    let seconds = started.elapsed().as_secs_f64();
    let summary = OptimizerSummary {
        status: format!("{:?}", plan.status),
        converged: plan.status == ConsensusStatus::Converged,
        dynamics_residual: plan.dynamics_residual,
        constraint_violation: plan.dynamics_check.max_violation(),
        consensus_residual: plan
            .consensus_residual
            .relative(optimizer.dynamics().settings()),
        iterations: plan.iterations.len(),
        objective: plan.objective,
        subproblems: plan.conic_solves,
        local_optimum_stop: plan.local_optimum.as_ref().map(|r| format!("{:?}", r.stop)),
    };
    Ok(OptimizedMotion {
        centroidal: plan.centroidal,
        whole_body: plan.whole_body,
        realized,
        summary,
        seconds,
    })
}

/// The first whole-body sample of an optimized motion.
///
/// # Errors
/// [`ExperimentError::InvalidOption`] for an empty plan.
pub fn initial_robot_state(plan: &OptimizedMotion) -> Result<(&[f64], &[f64]), ExperimentError> {
    match (plan.whole_body.q(0), plan.whole_body.v(0)) {
        (Some(q), Some(v)) => Ok((q, v)),
        _ => Err(ExperimentError::InvalidOption {
            name: "plan",
            reason: "the whole-body plan is empty".into(),
        }),
    }
}
