//! Gait transitions: one motion that chains gaits, e.g. walk → trot → bound → jump → trot.

use nalgebra::Vector3;

use super::build::{Builder, Generator, check_sequence, plan_alone};
use super::plan::{GaitKind, GaitPlan, GroundPose};
use super::{Footholds, Jump, StaticWalk, TwoBeatGait};
use crate::CentroidalError;

/// Any of the gait generators.
#[derive(Clone, Debug, PartialEq)]
pub enum Gait {
    /// A static walk.
    StaticWalk(StaticWalk),
    /// Jumps.
    Jump(Jump),
    /// A trot, pace or bound.
    TwoBeat(TwoBeatGait),
}

impl Gait {
    /// The generator behind the variant.
    fn generator(&self) -> &dyn Generator {
        match self {
            Gait::StaticWalk(g) => g,
            Gait::Jump(g) => g,
            Gait::TwoBeat(g) => g,
        }
    }

    /// The plan kind this generator builds alone.
    #[must_use]
    pub fn kind(&self) -> GaitKind {
        self.generator().kind()
    }

    /// The footholds.
    #[must_use]
    pub fn footholds(&self) -> &Footholds {
        self.generator().footholds()
    }

    /// A plan of this gait alone, one cycle or jump per entry of `directions` (as the
    /// generator's own `plan`).
    ///
    /// # Errors
    /// As the generator's `plan`.
    pub fn plan(
        &self,
        start: &GroundPose,
        directions: &[f64],
    ) -> Result<GaitPlan, CentroidalError> {
        match self {
            Gait::StaticWalk(g) => g.plan(start, directions),
            Gait::Jump(g) => g.plan(start, directions),
            Gait::TwoBeat(g) => g.plan(start, directions),
        }
    }

    /// As [`Gait::plan`], turning by `turns[k]` over cycle or jump `k` (as the generator's own
    /// `plan_turning`).
    ///
    /// # Errors
    /// As the generator's `plan_turning`.
    pub fn plan_turning(
        &self,
        start: &GroundPose,
        directions: &[f64],
        turns: &[f64],
    ) -> Result<GaitPlan, CentroidalError> {
        match self {
            Gait::StaticWalk(g) => plan_alone(g, start, directions, turns),
            Gait::Jump(g) => plan_alone(g, start, directions, turns),
            Gait::TwoBeat(g) => plan_alone(g, start, directions, turns),
        }
    }
}

/// One part of a gait sequence: a gait, the direction of each of its cycles or jumps (rad, in
/// the heading frame; see [`crate::gait`]) and their turns.
#[derive(Clone, Debug, PartialEq)]
pub struct GaitSegment {
    /// The generator.
    pub gait: Gait,
    /// One direction per cycle or jump.
    pub directions: Vec<f64>,
    /// One turn per cycle or jump (rad, counter-clockwise), or none (empty): straight.
    pub turns: Vec<f64>,
}

impl GaitSegment {
    /// A segment of `gait` that does not turn.
    #[must_use]
    pub fn straight(gait: Gait, directions: Vec<f64>) -> Self {
        Self {
            gait,
            directions,
            turns: Vec::new(),
        }
    }
}

/// One motion of consecutive gaits from `start`: segment `s + 1` begins at the last
/// touchdown of segment `s` (every foot on the ground; its own leading stance, if it has one,
/// comes first), the last segment's final stance ends the motion. Each cycle or jump keeps
/// its own motion pattern and CoM via points, as in a plan of its gait alone, and a
/// sequence of one segment is that gait's plan except for its kind,
/// [`GaitKind::Sequence`]. The plan's swing apex height is the highest of the segments'.
///
/// # Errors
/// [`CentroidalError::Empty`] without segments or a segment without directions,
/// [`CentroidalError::NonFinite`] for a non-finite direction or start pose,
/// [`CentroidalError::OutOfRange`] for segments on other footholds or another grid step than
/// the first one's.
pub fn plan_sequence(
    start: &GroundPose,
    segments: &[GaitSegment],
) -> Result<GaitPlan, CentroidalError> {
    let (Some(first), Some(last)) = (segments.first(), segments.last()) else {
        return Err(CentroidalError::Empty {
            what: "gait sequence".to_owned(),
        });
    };
    let footholds = first.gait.footholds();
    let mut swing_height: f64 = 0.0;
    for (k, s) in segments.iter().enumerate() {
        let what = format!("gait sequence, segment {k}");
        check_sequence(start, &s.directions, &s.turns, &what)?;
        if s.gait.footholds() != footholds {
            return Err(CentroidalError::OutOfRange {
                what: format!("gait sequence, segment {k}, footholds"),
                value: k as f64,
                valid: "the footholds of the first segment".to_owned(),
            });
        }
        swing_height = swing_height.max(s.gait.generator().swing_height());
    }
    let first = first.gait.generator();
    let mut b = Builder::new(first.footholds(), first.common(), start);
    let mut travelled = Vector3::zeros();
    for s in segments {
        let from = b.end();
        travelled += s
            .gait
            .generator()
            .append(&mut b, from, &s.directions, &s.turns)?;
    }
    let last = last.gait.generator();
    let total = b.end() + last.final_stance_steps();
    let goal = start.position + travelled + Vector3::new(0.0, 0.0, last.common().com_height);
    b.finish(GaitKind::Sequence, total, *start, goal, swing_height)
}
