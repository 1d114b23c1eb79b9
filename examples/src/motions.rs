//! The motion descriptions of the paper's §IV: training and test sets of static walks and
//! jumps, each cycle or jump in its own random direction.
//!
//! Directions are drawn uniformly in `[-π, π)` from a ChaCha8 stream seeded per set, so the
//! training and test sets never share a motion and every set is the same for the same seed.

use std::f64::consts::PI;

use centroidal_dynamics::gait::{
    GaitPlan, GroundPose, Jump, JumpSettings, StaticWalk, WalkSettings,
};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use solo12_model::Robot;

use crate::error::ExperimentError;
use crate::summary::Family;

/// One motion to plan.
#[derive(Clone, Debug, PartialEq)]
pub struct Motion {
    /// Unique name, e.g. `train-walk-07`, `walk-03`, `marathon`, `jump-05`.
    pub name: String,
    /// Motion family.
    pub family: Family,
    /// Travel direction of each cycle or jump, in the start heading frame (rad).
    pub directions: Vec<f64>,
    /// The contact plan, motion patterns and CoM hints.
    pub gait: GaitPlan,
}

impl Motion {
    /// Number of walk cycles or jumps.
    pub fn cycles(&self) -> usize {
        self.directions.len()
    }
}

/// How many motions of which length; the paper's values are [`MotionCounts::paper`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct MotionCounts {
    /// Training motions per family.
    pub training: usize,
    /// Walk cycles or jumps per training motion.
    pub training_cycles: usize,
    /// Test motions per family.
    pub test: usize,
    /// Walk cycles or jumps per test motion.
    pub test_cycles: usize,
    /// Cycles of the marathon walk (0: no marathon).
    pub marathon_cycles: usize,
}

impl MotionCounts {
    /// §IV: 60 training motions of 3 cycles, 8 test motions of 10, a 50-cycle marathon.
    pub fn paper() -> Self {
        Self {
            training: 60,
            training_cycles: 3,
            test: 8,
            test_cycles: 10,
            marathon_cycles: 50,
        }
    }

    /// A reduced set for a quick look: 12 training motions, 2 test motions of 4 cycles, a
    /// 10-cycle marathon.
    pub fn quick() -> Self {
        Self {
            training: 12,
            training_cycles: 3,
            test: 2,
            test_cycles: 4,
            marathon_cycles: 10,
        }
    }
}

/// The gait generators of both families, on a robot's nominal footholds.
#[derive(Clone, Debug)]
pub struct Generators {
    walk: StaticWalk,
    jump: Jump,
}

impl Generators {
    /// The static walk and jump of `robot`: its robot file's `[walk]` and `[jump]` on its
    /// nominal footholds ([`Robot::footholds`]).
    ///
    /// # Errors
    /// [`ExperimentError::Stage`] if the footholds or the settings are rejected.
    pub fn for_robot(robot: &Robot) -> Result<Self, ExperimentError> {
        Self::new(robot, robot.walk_settings(), robot.jump_settings())
    }

    /// The static walk and jump of `robot` on its nominal footholds with `walk` and `jump`.
    ///
    /// # Errors
    /// [`ExperimentError::Stage`] if the footholds or the settings are rejected.
    pub fn new(
        robot: &Robot,
        walk: WalkSettings,
        jump: JumpSettings,
    ) -> Result<Self, ExperimentError> {
        let gen_err = |e| ExperimentError::stage("generating", "gait settings", e);
        let footholds = robot
            .footholds()
            .map_err(|e| ExperimentError::stage("generating", "footholds", e))?;
        Ok(Self {
            walk: StaticWalk::new(walk, footholds.clone()).map_err(gen_err)?,
            jump: Jump::new(jump, footholds).map_err(gen_err)?,
        })
    }

    /// One motion of `family` starting at the world origin with heading 0 ([`Generators::motion_at`]).
    ///
    /// # Errors
    /// [`ExperimentError::Stage`] if the generator rejects the directions.
    pub fn motion(
        &self,
        name: String,
        family: Family,
        directions: Vec<f64>,
    ) -> Result<Motion, ExperimentError> {
        self.motion_at(name, family, directions, &GroundPose::origin())
    }

    /// One motion of `family` starting at the ground pose `start`: each cycle or jump in its
    /// direction (rad) of `directions`, relative to the start heading.
    ///
    /// # Errors
    /// [`ExperimentError::Stage`] if the generator rejects the directions or the pose.
    pub fn motion_at(
        &self,
        name: String,
        family: Family,
        directions: Vec<f64>,
        start: &GroundPose,
    ) -> Result<Motion, ExperimentError> {
        let gait = match family {
            Family::Walk => self.walk.plan(start, &directions),
            Family::Jump => self.jump.plan(start, &directions),
        }
        .map_err(|e| ExperimentError::stage("generating", name.clone(), e))?;
        Ok(Motion {
            name,
            family,
            directions,
            gait,
        })
    }

    /// `count` motions of `cycles` random directions each, named `<prefix>-NN`.
    ///
    /// # Errors
    /// As [`Generators::motion`].
    pub fn random_set(
        &self,
        prefix: &str,
        family: Family,
        count: usize,
        cycles: usize,
        seed: u64,
    ) -> Result<Vec<Motion>, ExperimentError> {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        (0..count)
            .map(|i| {
                let directions = (0..cycles).map(|_| rng.random_range(-PI..PI)).collect();
                self.motion(format!("{prefix}-{i:02}"), family, directions)
            })
            .collect()
    }

    /// The training motions of `family`.
    ///
    /// # Errors
    /// As [`Generators::motion`].
    pub fn training(
        &self,
        family: Family,
        counts: &MotionCounts,
        seed: u64,
    ) -> Result<Vec<Motion>, ExperimentError> {
        let prefix = format!("train-{}", family.name());
        let stream = seed.wrapping_mul(4).wrapping_add(family_index(family));
        self.random_set(
            &prefix,
            family,
            counts.training,
            counts.training_cycles,
            stream,
        )
    }

    /// The held-out test motions: `counts.test` of each family, and the marathon walk.
    ///
    /// # Errors
    /// As [`Generators::motion`].
    pub fn test(&self, counts: &MotionCounts, seed: u64) -> Result<Vec<Motion>, ExperimentError> {
        let mut motions = Vec::new();
        for family in Family::ALL {
            let stream = seed.wrapping_mul(4).wrapping_add(2 + family_index(family));
            motions.extend(self.random_set(
                family.name(),
                family,
                counts.test,
                counts.test_cycles,
                stream,
            )?);
        }
        if counts.marathon_cycles > 0 {
            let marathon = self.random_set(
                "marathon",
                Family::Walk,
                1,
                counts.marathon_cycles,
                seed.wrapping_mul(4).wrapping_add(1 << 40),
            )?;
            motions.extend(marathon.into_iter().map(|mut m| {
                m.name = "marathon".into();
                m
            }));
        }
        Ok(motions)
    }
}

fn family_index(family: Family) -> u64 {
    match family {
        Family::Walk => 0,
        Family::Jump => 1,
    }
}
