//! The motion descriptions of the paper's §IV: training and test sets of static walks and
//! jumps, each cycle or jump in its own random direction; and those of the gaits run: trots,
//! paces, bounds and gait sequences that also turn.
//!
//! Directions are drawn uniformly in `[-π, π)` from a ChaCha8 stream seeded per set, so the
//! training and test sets never share a motion and every set is the same for the same seed.
//! The gaits run's families ([`Family::GAITS`]) turn by an angle drawn uniformly in
//! `[-max_turn, max_turn]` ([`MotionCounts::max_turn`]) over each cycle or jump, from a second
//! stream of the same seed, so their directions are those of straight motions; the paper's
//! walks and jumps keep their heading, as in the paper.

use std::f64::consts::PI;

use centroidal_dynamics::gait::{
    FootPairing, Gait, GaitPlan, GaitSegment, GroundPose, Jump, JumpSettings, StaticWalk,
    TwoBeatGait, WalkSettings, plan_sequence,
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
    /// Travel direction of each cycle or jump, in the heading frame at its start (rad).
    pub directions: Vec<f64>,
    /// Turn of each cycle or jump (rad, counter-clockwise), or none (empty): straight.
    pub turns: Vec<f64>,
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
#[derive(Clone, Copy, Debug, PartialEq)]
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
    /// The largest turn of a cycle or jump of the gaits families ([`Family::GAITS`]; rad, at
    /// most [`MAX_TURN`](centroidal_dynamics::gait::MAX_TURN)): each turns by an angle drawn
    /// uniformly in `[-max_turn, max_turn]`. 0: straight. The paper's walks and jumps never
    /// turn.
    pub max_turn: f64,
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
            max_turn: 0.0,
        }
    }

    /// The gaits run's counts: as the paper's, with training motions of
    /// [`GAITS_TRAINING_CYCLES`] cycles (a two-beat cycle lasts a fifth of a walk cycle) and no
    /// marathon; straight (`reproduce --gaits --max-turn` sets the turns). A transition's
    /// composition is fixed ([`Generators::transition`]).
    pub fn gaits() -> Self {
        Self {
            training_cycles: GAITS_TRAINING_CYCLES,
            marathon_cycles: 0,
            ..Self::paper()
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
            max_turn: 0.0,
        }
    }
}

/// The gait generators of every family, on a robot's nominal footholds.
#[derive(Clone, Debug)]
pub struct Generators {
    walk: StaticWalk,
    jump: Jump,
    /// Trot, pace and bound, in [`FootPairing::ALL`]'s order.
    two_beat: [TwoBeatGait; 3],
}

impl Generators {
    /// The gaits of `robot`: its robot file's `[walk]`, `[jump]`, `[trot]`, `[pace]` and
    /// `[bound]` on its nominal footholds ([`Robot::footholds`]).
    ///
    /// # Errors
    /// [`ExperimentError::Stage`] if the footholds or the settings are rejected.
    pub fn for_robot(robot: &Robot) -> Result<Self, ExperimentError> {
        Self::new(robot, robot.walk_settings(), robot.jump_settings())
    }

    /// The gaits of `robot` on its nominal footholds, with `walk` and `jump` for its static
    /// walk and jump (the two-beat gaits are its robot file's).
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
        let two_beat = |pairing| {
            TwoBeatGait::new(robot.two_beat_settings(pairing), footholds.clone()).map_err(gen_err)
        };
        Ok(Self {
            two_beat: [
                two_beat(FootPairing::Trot)?,
                two_beat(FootPairing::Pace)?,
                two_beat(FootPairing::Bound)?,
            ],
            walk: StaticWalk::new(walk, footholds.clone()).map_err(gen_err)?,
            jump: Jump::new(jump, footholds).map_err(gen_err)?,
        })
    }

    /// The two-beat generator of `pairing`.
    pub fn two_beat(&self, pairing: FootPairing) -> &TwoBeatGait {
        match pairing {
            FootPairing::Trot => &self.two_beat[0],
            FootPairing::Pace => &self.two_beat[1],
            FootPairing::Bound => &self.two_beat[2],
        }
    }

    /// The generator of a single-gait family (`None` for [`Family::Transition`]).
    pub fn gait(&self, family: Family) -> Option<Gait> {
        Some(match family {
            Family::Walk => Gait::StaticWalk(self.walk.clone()),
            Family::Jump => Gait::Jump(self.jump.clone()),
            Family::Trot => Gait::TwoBeat(self.two_beat(FootPairing::Trot).clone()),
            Family::Pace => Gait::TwoBeat(self.two_beat(FootPairing::Pace).clone()),
            Family::Bound => Gait::TwoBeat(self.two_beat(FootPairing::Bound).clone()),
            Family::Transition => return None,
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
        self.turning_motion_at(name, family, directions, Vec::new(), start)
    }

    /// [`Generators::motion_at`] turning by `turns[k]` (rad) over cycle or jump `k` (none if
    /// empty).
    ///
    /// # Errors
    /// [`ExperimentError::Stage`] if the generator rejects the directions, the turns or the
    /// pose.
    pub fn turning_motion_at(
        &self,
        name: String,
        family: Family,
        directions: Vec<f64>,
        turns: Vec<f64>,
        start: &GroundPose,
    ) -> Result<Motion, ExperimentError> {
        let Some(generator) = self.gait(family) else {
            return Err(ExperimentError::InvalidOption {
                name: "family",
                reason: format!(
                    "{name}: a transition is a sequence of gaits (Generators::transition)"
                ),
            });
        };
        let gait = generator
            .plan_turning(start, &directions, &turns)
            .map_err(|e| ExperimentError::stage("generating", name.clone(), e))?;
        Ok(Motion {
            name,
            family,
            directions,
            turns,
            gait,
        })
    }

    /// `count` motions of `cycles` random directions each, named `<prefix>-NN` (for
    /// [`Family::Transition`], sequences of [`TRANSITION_GAITS`] in random order, see
    /// [`Generators::transition`]).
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
        self.turning_set(prefix, family, count, cycles, seed, 0.0)
    }

    /// [`Generators::random_set`] whose motions of the gaits families ([`Family::GAITS`]) turn
    /// by an angle drawn uniformly in `[-max_turn, max_turn]` (rad) over each cycle or jump,
    /// from the second stream of `seed` (so their directions are those of straight motions).
    ///
    /// # Errors
    /// As [`Generators::motion`]; [`ExperimentError::Stage`] for a `max_turn` beyond
    /// [`MAX_TURN`](centroidal_dynamics::gait::MAX_TURN).
    pub fn turning_set(
        &self,
        prefix: &str,
        family: Family,
        count: usize,
        cycles: usize,
        seed: u64,
        max_turn: f64,
    ) -> Result<Vec<Motion>, ExperimentError> {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let mut turning = turn_stream(family, seed, max_turn);
        (0..count)
            .map(|i| {
                let name = format!("{prefix}-{i:02}");
                if family == Family::Transition {
                    return self.transition(name, &mut rng, turning.as_mut());
                }
                let directions = (0..cycles).map(|_| rng.random_range(-PI..PI)).collect();
                let turns = draw_turns(turning.as_mut(), cycles);
                let start = GroundPose::origin();
                self.turning_motion_at(name, family, directions, turns, &start)
            })
            .collect()
    }

    /// A gait sequence of every family of [`TRANSITION_GAITS`] once, in an order drawn from
    /// `rng`: [`TRANSITION_TWO_BEAT_CYCLES`] cycles of a two-beat gait, one walk cycle, one
    /// jump, each cycle or jump in its own random direction and, with a `turning` stream, its
    /// own random turn.
    ///
    /// # Errors
    /// [`ExperimentError::Stage`] if the generators reject the sequence.
    pub fn transition(
        &self,
        name: String,
        rng: &mut ChaCha8Rng,
        mut turning: Option<&mut TurnStream>,
    ) -> Result<Motion, ExperimentError> {
        let mut order = TRANSITION_GAITS;
        for k in (1..order.len()).rev() {
            order.swap(k, rng.random_range(0..=k));
        }
        let mut segments = Vec::with_capacity(order.len());
        let mut directions = Vec::new();
        let mut all_turns = Vec::new();
        for family in order {
            let cycles = match family {
                Family::Walk | Family::Jump => 1,
                _ => TRANSITION_TWO_BEAT_CYCLES,
            };
            let of: Vec<f64> = (0..cycles).map(|_| rng.random_range(-PI..PI)).collect();
            directions.extend_from_slice(&of);
            let turns = draw_turns(turning.as_deref_mut(), cycles);
            all_turns.extend_from_slice(&turns);
            if let Some(gait) = self.gait(family) {
                segments.push(GaitSegment {
                    turns,
                    ..GaitSegment::straight(gait, of)
                });
            }
        }
        let gait = plan_sequence(&GroundPose::origin(), &segments)
            .map_err(|e| ExperimentError::stage("generating", name.clone(), e))?;
        Ok(Motion {
            name,
            family: Family::Transition,
            directions,
            turns: all_turns,
            gait,
        })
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
        self.turning_set(
            &prefix,
            family,
            counts.training,
            counts.training_cycles,
            stream(family, false, seed),
            counts.max_turn,
        )
    }

    /// The held-out test motions: `counts.test` of each of `families`, and the marathon walk
    /// if walks are among them.
    ///
    /// # Errors
    /// As [`Generators::motion`].
    pub fn test(
        &self,
        counts: &MotionCounts,
        seed: u64,
        families: &[Family],
    ) -> Result<Vec<Motion>, ExperimentError> {
        let mut motions = Vec::new();
        for &family in families {
            motions.extend(self.turning_set(
                family.name(),
                family,
                counts.test,
                counts.test_cycles,
                stream(family, true, seed),
                counts.max_turn,
            )?);
        }
        if counts.marathon_cycles > 0 && families.contains(&Family::Walk) {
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

/// Cycles of a gaits run's training motion ([`MotionCounts::gaits`]).
pub const GAITS_TRAINING_CYCLES: usize = 6;

/// The gaits of a transition sequence ([`Generators::transition`]), each once.
pub const TRANSITION_GAITS: [Family; 5] = [
    Family::Walk,
    Family::Trot,
    Family::Pace,
    Family::Bound,
    Family::Jump,
];

/// Cycles of each two-beat segment of a transition sequence.
pub const TRANSITION_TWO_BEAT_CYCLES: usize = 3;

/// A stream of turns: its generator and the largest turn (rad).
pub struct TurnStream {
    rng: ChaCha8Rng,
    max_turn: f64,
}

/// The stream of turns of a set of `family` drawn with `seed` (the directions' seed): its
/// second ChaCha8 stream; `None` for the paper's families, which do not turn, and for
/// `max_turn = 0`.
fn turn_stream(family: Family, seed: u64, max_turn: f64) -> Option<TurnStream> {
    (Family::GAITS.contains(&family) && max_turn != 0.0).then(|| {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        rng.set_stream(1);
        TurnStream { rng, max_turn }
    })
}

/// `cycles` turns drawn uniformly in `[-max_turn, max_turn]` from `stream`, none without a
/// stream.
fn draw_turns(stream: Option<&mut TurnStream>, cycles: usize) -> Vec<f64> {
    stream.map_or_else(Vec::new, |s| {
        (0..cycles)
            .map(|_| s.rng.random_range(-s.max_turn..=s.max_turn))
            .collect()
    })
}

/// The seed of the random stream of `family`'s training or test set for `seed`; the paper's
/// families keep streams apart from those of the gaits run.
fn stream(family: Family, test: bool, seed: u64) -> u64 {
    let set = u64::from(test);
    match family {
        Family::Walk => seed.wrapping_mul(4).wrapping_add(2 * set),
        Family::Jump => seed.wrapping_mul(4).wrapping_add(1 + 2 * set),
        _ => {
            let index = Family::GAITS.iter().position(|&f| f == family).unwrap_or(0) as u64;
            seed.wrapping_mul(16)
                .wrapping_add(1 << 44)
                .wrapping_add(2 * index + set)
        }
    }
}
