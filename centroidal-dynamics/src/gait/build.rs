//! What the generators share: validation of settings on the grid, and the assembly of contact
//! phases and motion patterns in integer grid steps.

use nalgebra::Vector3;

use super::plan::{ComViaPoint, GaitKind, GaitPlan, GaitPlanParts, GroundPose};
use super::{Footholds, MAX_DURATION_STEPS};
use crate::validate::{check_positive, check_range};
use crate::{
    CentroidalError, ContactPhase, ContactPlan, EffectorContacts, GRID_TOLERANCE, HeadingKnot,
    HeadingProfile, MotionPattern, MotionPatterns, PatternFrame, TimeGrid, check,
};

fn invalid(what: &str, value: f64, valid: impl Into<String>) -> CentroidalError {
    CentroidalError::OutOfRange {
        what: what.to_owned(),
        value,
        valid: valid.into(),
    }
}

/// `value` finite and within `[lo, hi]`.
pub(crate) fn in_range(what: &str, value: f64, lo: f64, hi: f64) -> Result<(), CentroidalError> {
    Ok(check_range(what, value, lo, hi)?)
}

/// `value` finite and positive.
pub(crate) fn positive(what: &str, value: f64) -> Result<(), CentroidalError> {
    Ok(check_positive(what, value)?)
}

/// The number of grid steps of a duration: a positive whole multiple of `dt` (within
/// [`GRID_TOLERANCE`] steps), at most [`MAX_DURATION_STEPS`].
pub(crate) fn grid_steps(what: &str, value: f64, dt: f64) -> Result<usize, CentroidalError> {
    positive(what, value)?;
    let s = value / dt;
    let r = s.round();
    if !(1.0..=MAX_DURATION_STEPS as f64).contains(&r) {
        return Err(invalid(
            what,
            value,
            format!("between 1 and {MAX_DURATION_STEPS} grid steps of {dt} s"),
        ));
    }
    if (s - r).abs() > GRID_TOLERANCE {
        return Err(invalid(
            what,
            value,
            format!("a whole multiple of the grid step {dt} s"),
        ));
    }
    Ok(r as usize)
}

/// The settings every gait shares, checked: grid step, CoM height, friction.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Common {
    pub dt: f64,
    pub com_height: f64,
    pub friction: f64,
}

impl Common {
    pub fn new(dt: f64, com_height: f64, friction: f64) -> Result<Self, CentroidalError> {
        check::time_step(dt)?;
        positive("com_height", com_height)?;
        positive("friction", friction)?;
        Ok(Self {
            dt,
            com_height,
            friction,
        })
    }
}

/// The largest turn of one cycle or jump (rad): 30°.
pub const MAX_TURN: f64 = std::f64::consts::FRAC_PI_6;

/// Checks a sequence's inputs: a start pose, at least one finite direction, and either no
/// turns or one turn per direction, each within `±`[`MAX_TURN`].
pub(crate) fn check_sequence(
    start: &GroundPose,
    directions: &[f64],
    turns: &[f64],
    what: &str,
) -> Result<(), CentroidalError> {
    start.check()?;
    if directions.is_empty() {
        return Err(CentroidalError::Empty {
            what: what.to_owned(),
        });
    }
    for (k, d) in directions.iter().enumerate() {
        check::finite(*d, || format!("{what}, direction {k}"))?;
    }
    if !turns.is_empty() && turns.len() != directions.len() {
        return Err(CentroidalError::DimensionMismatch {
            what: format!("{what}, turns"),
            expected: directions.len(),
            actual: turns.len(),
        });
    }
    for (k, turn) in turns.iter().enumerate() {
        in_range(&format!("{what}, turn {k}"), *turn, -MAX_TURN, MAX_TURN)?;
    }
    Ok(())
}

/// What a gait generator gives the assembly of plans, alone ([`plan_alone`]) or in a
/// sequence ([`plan_sequence`](super::plan_sequence)).
pub(crate) trait Generator {
    /// The footholds.
    fn footholds(&self) -> &Footholds;
    /// The checked settings every gait shares.
    fn common(&self) -> Common;
    /// The kind of a plan of this gait alone.
    fn kind(&self) -> GaitKind;
    /// What the directions count, as errors name them (`walk cycles`, `jumps`, …).
    fn directions_name(&self) -> &'static str;
    /// The swing apex height (m).
    fn swing_height(&self) -> f64;
    /// The stance after the last cycle (grid steps).
    fn final_stance_steps(&self) -> usize;
    /// Appends one cycle or jump per direction to `b` from grid step `from` (every foot on
    /// the ground there), from the builder's pose, turning by `turns[k]` over cycle `k` (no
    /// turn for an empty `turns`), returning the distance travelled (world, m); the builder's
    /// end is the last touchdown.
    fn append(
        &self,
        b: &mut Builder<'_>,
        from: usize,
        directions: &[f64],
        turns: &[f64],
    ) -> Result<Vector3<f64>, CentroidalError>;
}

/// The plan of `gait` alone from `start`: its cycles appended from step 0, turning by `turns`
/// (none if empty), then its final stance; the goal is the start CoM moved by every cycle's
/// displacement.
pub(crate) fn plan_alone(
    gait: &impl Generator,
    start: &GroundPose,
    directions: &[f64],
    turns: &[f64],
) -> Result<GaitPlan, CentroidalError> {
    check_sequence(start, directions, turns, gait.directions_name())?;
    let mut b = Builder::new(gait.footholds(), gait.common(), start);
    let travelled = gait.append(&mut b, 0, directions, turns)?;
    let total = b.end() + gait.final_stance_steps();
    let goal = start.position + travelled + Vector3::new(0.0, 0.0, gait.common().com_height);
    b.finish(gait.kind(), total, *start, goal, gait.swing_height())
}

/// Accumulates contact phases and motion patterns, with times as integer grid steps.
pub(crate) struct Builder<'a> {
    footholds: &'a Footholds,
    common: Common,
    /// The robot's ground pose at the start of the current cycle or jump (before
    /// [`Builder::begin_cycle`]) or at its end (after it).
    pose: GroundPose,
    /// How each effector's foothold moves over the current cycle (world, m):
    /// `chord + (R_z(ψ_{k+1}) − R_z(ψ_k)) f_e`, exactly the chord without a turn.
    shifts: Vec<Vector3<f64>>,
    /// How the centroid of the footholds moves over the current cycle (world, m).
    centroid_shift: Vector3<f64>,
    /// The heading knots `(step, ψ)`, in increasing steps.
    heading: Vec<(usize, f64)>,
    /// Current contact position of each effector (world, ground point).
    feet: Vec<Vector3<f64>>,
    /// Grid step at which each effector's current stance began.
    stance_start: Vec<usize>,
    phases: Vec<Vec<ContactPhase>>,
    patterns: Vec<(usize, PatternFrame)>,
    via: Vec<ComViaPoint>,
    /// Grid step at which the appended motion ends (the last touchdown).
    end: usize,
    /// The CoM height of the first gait: the start CoM's.
    start_com_height: f64,
}

impl<'a> Builder<'a> {
    /// Every foot on its foothold at `start`, in stance from step 0.
    pub fn new(footholds: &'a Footholds, common: Common, start: &GroundPose) -> Self {
        let n = footholds.len();
        Self {
            footholds,
            common,
            pose: *start,
            shifts: vec![Vector3::zeros(); n],
            centroid_shift: Vector3::zeros(),
            heading: Vec::new(),
            feet: footholds
                .positions()
                .iter()
                .map(|p| start.to_world(p))
                .collect(),
            stance_start: vec![0; n],
            phases: vec![Vec::new(); n],
            patterns: Vec::new(),
            via: Vec::new(),
            end: 0,
            start_com_height: common.com_height,
        }
    }

    /// The settings of the gait appended next: its grid step must be the builder's.
    pub fn set_common(&mut self, common: Common) -> Result<(), CentroidalError> {
        if (common.dt - self.common.dt).abs() > f64::EPSILON * self.common.dt {
            return Err(invalid(
                "gait sequence, dt",
                common.dt,
                format!("the grid step of the first gait, {} s", self.common.dt),
            ));
        }
        self.common = common;
        Ok(())
    }

    /// The grid step at which the motion appended so far ends.
    pub fn end(&self) -> usize {
        self.end
    }

    /// Marks the end of the motion appended so far, with a heading knot there.
    pub fn set_end(&mut self, step: usize) {
        self.end = step;
        self.heading_knot(step);
    }

    /// A heading knot at `step` with the current heading, unless one is there already.
    fn heading_knot(&mut self, step: usize) {
        if self.heading.last().is_none_or(|(s, _)| *s < step) {
            self.heading.push((step, self.pose.yaw));
        }
    }

    /// Begins a cycle or jump that travels `length` (m) along `direction` (rad, in the
    /// heading frame, from the chord's heading) while turning by `turn` (rad,
    /// counter-clockwise about world z): its motion pattern from `pattern_step` (frame at the
    /// centroid of the footholds, yaw `ψ_k + Δψ/2`, the chord's heading), a heading knot
    /// `(heading_step, ψ_k)`, and the pose its feet land on, `o_{k+1} = o_k + c`,
    /// `ψ_{k+1} = ψ_k + Δψ`, with the chord `c = length · (cos(ψ_k + Δψ/2 + direction),
    /// sin(…), 0)`. Each foot then lands ([`Builder::land`]) on its foothold at the new pose.
    /// Returns the chord (world, m).
    pub fn begin_cycle(
        &mut self,
        pattern_step: usize,
        heading_step: usize,
        direction: f64,
        turn: f64,
        length: f64,
    ) -> Result<Vector3<f64>, CentroidalError> {
        self.begin_pattern(pattern_step, self.pose.yaw + turn * 0.5)?;
        self.heading_knot(heading_step);
        let chord = self.pose.travel(turn * 0.5 + direction) * length;
        let next = GroundPose {
            position: self.pose.position + chord,
            yaw: self.pose.yaw + turn,
        };
        let before = self.pose.rotation();
        let after = next.rotation();
        let shift = |p: &Vector3<f64>| {
            if turn == 0.0 {
                chord
            } else {
                chord + (after * p - before * p)
            }
        };
        let positions = self.footholds.positions();
        for (s, p) in self.shifts.iter_mut().zip(positions) {
            *s = shift(p);
        }
        let centroid = positions.iter().sum::<Vector3<f64>>() / positions.len() as f64;
        self.centroid_shift = shift(&centroid);
        self.pose = next;
        Ok(chord)
    }

    /// How the centroid of the footholds moves over the current cycle (world, m).
    pub fn centroid_shift(&self) -> Vector3<f64> {
        self.centroid_shift
    }

    fn time(&self, step: usize) -> f64 {
        step as f64 * self.common.dt
    }

    /// Current contact positions (world, m).
    pub fn feet(&self) -> &[Vector3<f64>] {
        &self.feet
    }

    /// The centroid of the current contact positions (world, m).
    pub fn centroid(&self) -> Vector3<f64> {
        self.feet.iter().sum::<Vector3<f64>>() / self.feet.len() as f64
    }

    /// Effector `e` lifts off at `step`: its stance since the last touchdown ends.
    pub fn lift(&mut self, e: usize, step: usize) -> Result<(), CentroidalError> {
        let phase = ContactPhase::flat(
            self.time(self.stance_start[e]),
            self.time(step),
            self.feet[e],
            self.common.friction,
        )?;
        self.phases[e].push(phase);
        Ok(())
    }

    /// Effector `e` touches down at `step` on its foothold at the pose of the current
    /// cycle's end ([`Builder::begin_cycle`]).
    pub fn land(&mut self, e: usize, step: usize) {
        self.feet[e] += self.shifts[e];
        self.stance_start[e] = step;
    }

    /// A motion pattern starts at `step`: frame at the current centroid, with yaw `yaw`.
    fn begin_pattern(&mut self, step: usize, yaw: f64) -> Result<(), CentroidalError> {
        let frame = PatternFrame::from_yaw(self.centroid(), yaw)?;
        self.patterns.push((step, frame));
        Ok(())
    }

    /// A CoM via point at `step` (world, m).
    pub fn via(&mut self, step: usize, position: Vector3<f64>) {
        self.via.push(ComViaPoint {
            time: self.time(step),
            position,
        });
    }

    /// Closes every stance at `total + 1` steps (so the last sample, at `total`, is in
    /// contact), the last pattern at `total`, and assembles the plan.
    pub fn finish(
        mut self,
        kind: GaitKind,
        total: usize,
        start: GroundPose,
        com_goal: Vector3<f64>,
        swing_height: f64,
    ) -> Result<GaitPlan, CentroidalError> {
        for e in 0..self.feet.len() {
            self.lift(e, total + 1)?;
        }
        let contacts = ContactPlan::new(
            self.footholds
                .names()
                .iter()
                .zip(std::mem::take(&mut self.phases))
                .map(|(n, p)| EffectorContacts::new(n.clone(), p))
                .collect::<Result<Vec<_>, _>>()?,
        )?;
        let count = self.patterns.len();
        let patterns = MotionPatterns::new(
            self.patterns
                .iter()
                .enumerate()
                .map(|(k, (begin, frame))| {
                    let end = self.patterns.get(k + 1).map_or(total, |(s, _)| *s);
                    MotionPattern::new(self.time(*begin), self.time(end), *frame, k + 1 == count)
                })
                .collect::<Result<Vec<_>, _>>()?,
        )?;
        let com_start = start.position + Vector3::new(0.0, 0.0, self.start_com_height);
        let heading = self.heading_profile()?;
        Ok(GaitPlan::from_parts(GaitPlanParts {
            kind,
            contacts,
            patterns,
            grid: TimeGrid::new(0.0, self.common.dt)?,
            duration: self.time(total),
            start,
            com_start,
            com_goal,
            com_via: self.via,
            swing_height,
            heading,
        }))
    }

    /// The heading through the knots, `None` if it never turns.
    fn heading_profile(&self) -> Result<Option<HeadingProfile>, CentroidalError> {
        let knots = self
            .heading
            .iter()
            .map(|&(step, yaw)| HeadingKnot {
                time: self.time(step),
                yaw,
            })
            .collect();
        let profile = HeadingProfile::new(knots)?;
        Ok((!profile.is_constant()).then_some(profile))
    }
}
