//! Static walk: one foot in swing at a time, one cycle = one step of every foot.

use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

use super::Footholds;
use super::build::{Builder, Common, Generator, grid_steps, in_range, plan_alone, positive};
use super::plan::{GaitKind, GaitPlan, GroundPose};
use crate::CentroidalError;

/// The longest step the static-walk generator accepts (m): each foot moves at most this far
/// per cycle. A foot lags up to one step behind the CoM, half a step either side of its
/// nominal foothold, so a robot walks with steps up to about its horizontal reach from under
/// the hip minus a margin; this bound keeps step lengths in the range of small and mid-size
/// quadrupeds (Solo12's reach: [`solo12`](super::solo12)). A robot with a shorter reach
/// chooses a shorter [`WalkSettings::step_length`].
pub const MAX_STEP_LENGTH: f64 = 0.15;

/// Settings of a static walk. Plain data; checked once by [`StaticWalk::new`].
///
/// A cycle is, for each foot in the footholds' swing order, an all-feet stance of
/// `stance_duration` then that foot's swing of `swing_duration`; after the last cycle all feet
/// stand for `final_stance`. Durations are whole multiples of `dt`. A field missing from a
/// file takes its default: the defaults are the walk of the paper's Solo12 experiments
/// ([`solo12::walk_settings`](super::solo12::walk_settings)), and another robot sets at least
/// its own `com_height`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct WalkSettings {
    /// How far each foot (and the CoM) moves per cycle, along the cycle's direction (m).
    /// Default 0.06, in `[0, MAX_STEP_LENGTH]`. Longer steps cover ground faster but move the
    /// feet further from under the hips and the CoM further between support triangles.
    pub step_length: f64,
    /// Swing apex height above the higher of lift-off and touchdown (m). Default 0.05,
    /// in `(0, 0.2]`. Higher clears more obstacles but asks more of the knees in a short swing.
    pub swing_height: f64,
    /// All-feet stance before each swing (s). Default 0.1. Longer gives the CoM more time to
    /// shift over the next support triangle (a more static walk) at the cost of speed.
    pub stance_duration: f64,
    /// Swing of one foot (s). Default 0.25. Shorter swings are faster but need larger foot
    /// accelerations.
    pub swing_duration: f64,
    /// All-feet stance after the last cycle (s). Default 0.1 (the paper's 14.1 s and 70.1 s
    /// totals). Longer lets the robot settle to rest.
    pub final_stance: f64,
    /// CoM height above the ground at the start and goal (m): the robot's standing CoM
    /// height. Default Solo12's, [`solo12::COM_HEIGHT`](super::solo12::COM_HEIGHT).
    pub com_height: f64,
    /// Coulomb friction coefficient of every contact. Default 0.5 (momentumopt's setting);
    /// higher allows larger tangential forces.
    pub friction: f64,
    /// Planning grid step (s). Default 0.01 ([`PLAN_DT`](super::PLAN_DT)).
    pub dt: f64,
}

impl Default for WalkSettings {
    /// The Solo12 preset, [`solo12::walk_settings`](super::solo12::walk_settings).
    fn default() -> Self {
        super::solo12::walk_settings()
    }
}

/// A static-walk generator: checked settings and footholds. Build plans of any number of
/// cycles with [`StaticWalk::plan`].
#[derive(Clone, Debug, PartialEq)]
pub struct StaticWalk {
    settings: WalkSettings,
    footholds: Footholds,
    common: Common,
    stance: usize,
    swing: usize,
    final_stance: usize,
}

impl StaticWalk {
    /// A generator with `settings` for a robot standing on `footholds`.
    ///
    /// # Errors
    /// [`CentroidalError::NonFinite`], or [`CentroidalError::OutOfRange`] for a time step that
    /// is not positive or a setting outside its documented range
    /// (durations not positive whole multiples of `dt`, a step longer than
    /// [`MAX_STEP_LENGTH`], …).
    pub fn new(settings: WalkSettings, footholds: Footholds) -> Result<Self, CentroidalError> {
        let s = settings;
        let common = Common::new(s.dt, s.com_height, s.friction)?;
        in_range("step_length", s.step_length, 0.0, MAX_STEP_LENGTH)?;
        positive("swing_height", s.swing_height)?;
        in_range("swing_height", s.swing_height, 0.0, 0.2)?;
        Ok(Self {
            stance: grid_steps("stance_duration", s.stance_duration, s.dt)?,
            swing: grid_steps("swing_duration", s.swing_duration, s.dt)?,
            final_stance: grid_steps("final_stance", s.final_stance, s.dt)?,
            settings,
            footholds,
            common,
        })
    }

    /// The settings.
    #[must_use]
    pub fn settings(&self) -> &WalkSettings {
        &self.settings
    }

    /// The footholds.
    #[must_use]
    pub fn footholds(&self) -> &Footholds {
        &self.footholds
    }

    fn cycle_steps(&self) -> usize {
        self.footholds.len() * (self.stance + self.swing)
    }

    /// Duration of one cycle (s): `n_feet · (stance + swing)`, 1.4 s with the defaults.
    #[must_use]
    pub fn cycle_duration(&self) -> f64 {
        self.cycle_steps() as f64 * self.common.dt
    }

    /// Duration of a walk of `cycles` cycles (s): `cycles · cycle + final_stance`.
    #[must_use]
    pub fn duration(&self, cycles: usize) -> f64 {
        // In f64: exact for any realistic count, and no overflow for absurd ones.
        (cycles as f64 * self.cycle_steps() as f64 + self.final_stance as f64) * self.common.dt
    }

    /// A walk of one cycle per entry of `directions` (rad, in the heading frame of `start`;
    /// see [`crate::gait`]), starting from the footholds placed at `start`.
    ///
    /// Each cycle `k` starts at `T_k = k · cycle` with every foot on the ground and moves every
    /// foot by the step vector `step_length · (cos(yaw + d_k), sin(yaw + d_k), 0)`. Its motion
    /// pattern covers `[T_k, T_{k+1})` (the last one until the end), with its frame at the
    /// centroid of the footholds at `T_k`, yaw = heading. One CoM via point per step at
    /// mid-swing: halfway between the centroid of all footholds and that of the supporting
    /// ones, at the CoM height.
    ///
    /// # Errors
    /// [`CentroidalError::Empty`] without directions, [`CentroidalError::NonFinite`] for a
    /// non-finite direction or start pose.
    pub fn plan(
        &self,
        start: &GroundPose,
        directions: &[f64],
    ) -> Result<GaitPlan, CentroidalError> {
        plan_alone(self, start, directions, &[])
    }

    /// As [`Self::plan`], turning by `turns[k]` (rad, counter-clockwise) over cycle `k`, one
    /// turn per direction or none (see [Turning](crate::gait#turning)).
    ///
    /// # Errors
    /// As [`Self::plan`]; [`CentroidalError::DimensionMismatch`] for a number of turns other
    /// than 0 or the number of directions, [`CentroidalError::OutOfRange`] for a turn beyond
    /// `±`[`MAX_TURN`](crate::gait::MAX_TURN).
    pub fn plan_turning(
        &self,
        start: &GroundPose,
        directions: &[f64],
        turns: &[f64],
    ) -> Result<GaitPlan, CentroidalError> {
        plan_alone(self, start, directions, turns)
    }
}

impl Generator for StaticWalk {
    fn footholds(&self) -> &Footholds {
        &self.footholds
    }

    fn common(&self) -> Common {
        self.common
    }

    fn kind(&self) -> GaitKind {
        GaitKind::StaticWalk
    }

    fn directions_name(&self) -> &'static str {
        "walk cycles"
    }

    fn swing_height(&self) -> f64 {
        self.settings.swing_height
    }

    fn final_stance_steps(&self) -> usize {
        self.final_stance
    }

    /// Appends one cycle per direction to `b` from grid step `from` (every foot on the
    /// ground there), returning the distance travelled (world, m). The builder's end is the
    /// last touchdown.
    fn append(
        &self,
        b: &mut Builder<'_>,
        from: usize,
        directions: &[f64],
        turns: &[f64],
    ) -> Result<Vector3<f64>, CentroidalError> {
        b.set_common(self.common)?;
        let lift_height = Vector3::new(0.0, 0.0, self.common.com_height);
        let n = self.footholds.len();
        let mut travelled = Vector3::zeros();
        let mut t = from;
        for (k, &direction) in directions.iter().enumerate() {
            let turn = turns.get(k).copied().unwrap_or(0.0);
            let step = b.begin_cycle(t, t, direction, turn, self.settings.step_length)?;
            for &e in self.footholds.swing_order() {
                let lift = t + self.stance;
                let touchdown = lift + self.swing;
                b.lift(e, lift)?;
                if n > 1 {
                    let all = b.centroid();
                    let support = (all * n as f64 - b.feet()[e]) / (n - 1) as f64;
                    b.via(lift + self.swing / 2, (all + support) * 0.5 + lift_height);
                }
                b.land(e, touchdown);
                t = touchdown;
            }
            travelled += step;
        }
        b.set_end(t);
        Ok(travelled)
    }
}
