//! The first checks of a new robot, in the order the workspace README's "Your robot" guide
//! runs them (`cargo run --release --example check_robot -- --robot my_robot.toml`):
//!
//! 1. the standing pose holds: the whole-body controller holds the robot file's standing pose
//!    on the ground for [`STANDING_SECONDS`] in the simulator without a fall;
//! 2. the optimizer's plans are feasible: a short static walk and a short jump converge, pass
//!    the optimizer's exact dynamics and constraint checks, and are tracked without a fall;
//! 3. the training losses fall: a network trained for a few epochs on those plans ends with a
//!    lower training loss than it started with.
//!
//! Each check reports its numbers; [`RobotCheck::failures`] says in words which failed.

use serde::Serialize;

use crate::error::ExperimentError;
use crate::learned;
use crate::original::{self, OptimizedMotion};
use crate::pipeline::Backend;
use crate::robot_setup::RobotSetup;
use crate::summary::Family;
use crate::track::track_plan;

/// How long the standing pose is held (s).
pub const STANDING_SECONDS: f64 = 3.0;

/// Largest dynamics residual of a feasible plan: the optimizer's own tolerance is far below it
/// (5e-7); a plan above it is not what the optimizer reports as converged.
pub const MAX_DYNAMICS_RESIDUAL: f64 = 1e-5;

/// The standing check.
#[derive(Clone, Debug, Serialize)]
pub struct StandingCheck {
    /// Seconds held (the whole [`STANDING_SECONDS`] unless the robot fell).
    pub seconds: f64,
    /// The fall, in words.
    pub fall: Option<String>,
    /// Largest CoM error from the standing pose's CoM (mm).
    pub max_com_error_mm: f64,
}

/// The check of one optimized and tracked motion.
#[derive(Clone, Debug, Serialize)]
pub struct PlanCheck {
    /// The motion's family.
    pub family: Family,
    /// The optimizer's status.
    pub status: String,
    /// Whether the consensus converged.
    pub converged: bool,
    /// Largest residual of the discrete centroidal dynamics.
    pub dynamics_residual: f64,
    /// Largest violation of the plan's constraints (friction cones, reach, CoP boxes).
    pub constraint_violation: f64,
    /// Wall time of the optimization (s).
    pub seconds: f64,
    /// The fall of the tracked plan, in words.
    pub fall: Option<String>,
    /// Mean CoM tracking error (mm).
    pub com_mean_mm: f64,
}

/// The training check.
#[derive(Clone, Debug, Serialize)]
pub struct TrainingCheck {
    /// Training samples.
    pub samples: usize,
    /// Epochs trained.
    pub epochs: usize,
    /// Training loss of the first and of the last epoch.
    pub train_loss: (f64, f64),
}

/// Every check of a robot.
#[derive(Clone, Debug, Serialize)]
pub struct RobotCheck {
    /// The robot's name.
    pub robot: String,
    /// Total mass (kg).
    pub mass_kg: f64,
    /// CoM height standing (m).
    pub standing_com_height_m: f64,
    /// The loader's warnings about the URDF, in words.
    pub warnings: Vec<String>,
    /// 1. The standing pose.
    pub standing: StandingCheck,
    /// 2. A walk and a jump.
    pub plans: Vec<PlanCheck>,
    /// 3. A short training.
    pub training: TrainingCheck,
}

impl RobotCheck {
    /// The checks that failed, in words (empty: every check passed).
    pub fn failures(&self) -> Vec<String> {
        let mut out = Vec::new();
        if let Some(fall) = &self.standing.fall {
            out.push(format!("standing: the robot fell ({fall})"));
        }
        for p in &self.plans {
            let name = p.family.name();
            if !p.converged {
                out.push(format!(
                    "{name}: the optimizer did not converge ({})",
                    p.status
                ));
            } else if p.dynamics_residual.is_nan() || p.dynamics_residual > MAX_DYNAMICS_RESIDUAL {
                out.push(format!(
                    "{name}: dynamics residual {:.1e} above {MAX_DYNAMICS_RESIDUAL:.0e}",
                    p.dynamics_residual
                ));
            }
            if let Some(fall) = &p.fall {
                out.push(format!("{name}: the tracked plan fell ({fall})"));
            }
        }
        let (first, last) = self.training.train_loss;
        // A NaN loss (no training) fails too.
        if last.is_nan() || first.is_nan() || last >= first {
            out.push(format!(
                "training: the loss did not fall ({first:.3e} to {last:.3e})"
            ));
        }
        out
    }
}

/// Runs the three checks on `setup` with the simulator `backend`.
///
/// # Errors
/// The first stage that fails outright (a robot whose plan is rejected, a simulator that
/// cannot be built); a check that runs and fails is reported in [`RobotCheck`] instead.
pub fn check_robot(setup: &RobotSetup, backend: Backend) -> Result<RobotCheck, ExperimentError> {
    let robot = setup.robot();
    let standing = check_standing(setup, backend)?;
    let mut plans = Vec::new();
    let mut dataset = learned::empty_dataset(setup)?;
    let mut motions = 0;
    for family in Family::PAPER {
        let motion = setup.generators().motion(
            format!("check-{}", family.name()),
            family,
            vec![0.0, 0.5],
        )?;
        let optimized = original::optimize(setup, &motion)?;
        plans.push(check_plan(setup, backend, family, &motion, &optimized)?);
        if optimized.summary.converged {
            learned::record(
                setup,
                &mut dataset,
                &motion,
                &optimized.whole_body,
                &optimized.centroidal,
            )?;
            motions += 1;
        }
    }
    let epochs = 4;
    let training = if dataset.is_empty() {
        TrainingCheck {
            samples: 0,
            epochs: 0,
            train_loss: (f64::NAN, f64::NAN),
        }
    } else {
        let (_, summary) = learned::train_family(
            Family::Walk,
            &dataset,
            motions,
            0,
            learned::TrainingChoices::epochs(epochs),
            false,
        )?;
        TrainingCheck {
            samples: summary.train_samples,
            epochs,
            train_loss: summary.train_loss,
        }
    };
    Ok(RobotCheck {
        robot: setup.name().to_owned(),
        mass_kg: robot.mass(),
        standing_com_height_m: robot.standing_com_height(),
        warnings: robot
            .model
            .warnings()
            .iter()
            .map(ToString::to_string)
            .collect(),
        standing,
        plans,
        training,
    })
}

/// Holds the standing pose, on the ground, for [`STANDING_SECONDS`].
fn check_standing(setup: &RobotSetup, backend: Backend) -> Result<StandingCheck, ExperimentError> {
    let name = "standing";
    let err = |e| ExperimentError::stage("standing", name, e);
    let mut ik = setup.ik(diff_ik::IkSettings::default(), name)?;
    let (q0, v0) = ik
        .at_rest_on_ground(setup.robot().foot_radius())
        .map_err(|e| ExperimentError::stage("standing", name, e))?;
    let mut wbc = setup.controller(name)?;
    let reference = wbc.hold_reference(&q0).map_err(err)?;
    let mut sim = setup.simulator(backend, name)?;
    sim.set_state(&q0, &v0)
        .map_err(|e| ExperimentError::stage("standing", name, e))?;
    let detector = setup.fall_detector();
    let ticks = (STANDING_SECONDS / sim.period()).round() as usize;
    let mut max_com_error: f64 = 0.0;
    for _ in 0..ticks {
        let command = wbc.tick(sim.q(), sim.v(), &reference).map_err(err)?;
        max_com_error = max_com_error.max(command.com_error.norm());
        sim.set_joint_torques(&command.torques)
            .map_err(|e| ExperimentError::stage("standing", name, e))?;
        sim.step();
        let body = sim.body_contact().map(|c| c.link);
        if let Some(fall) = detector.check_with_body_contact(sim.q(), body) {
            return Ok(StandingCheck {
                seconds: sim.time(),
                fall: Some(fall.to_string()),
                max_com_error_mm: max_com_error * 1e3,
            });
        }
    }
    Ok(StandingCheck {
        seconds: sim.time(),
        fall: None,
        max_com_error_mm: max_com_error * 1e3,
    })
}

/// The optimizer's numbers for one motion, and its plan tracked against the realized
/// reference.
fn check_plan(
    setup: &RobotSetup,
    backend: Backend,
    family: Family,
    motion: &crate::motions::Motion,
    optimized: &OptimizedMotion,
) -> Result<PlanCheck, ExperimentError> {
    let s = &optimized.summary;
    let (fall, com_mean_mm) = if s.converged {
        let mut wbc = setup.controller(&motion.name)?;
        let mut sim = setup.simulator(backend, &motion.name)?;
        let run = track_plan(
            sim.as_mut(),
            &mut wbc,
            setup.fall_detector(),
            &motion.name,
            &optimized.realized,
            &optimized.whole_body,
            motion.gait.contacts(),
        )?;
        let fall = run.summary.fall.as_ref().map(|f| f.cause.clone());
        (fall, run.summary.com_mean_mm)
    } else {
        (None, f64::NAN)
    };
    Ok(PlanCheck {
        family,
        status: s.status.clone(),
        converged: s.converged,
        dynamics_residual: s.dynamics_residual,
        constraint_violation: s.constraint_violation,
        seconds: optimized.seconds,
        fall,
        com_mean_mm,
    })
}
