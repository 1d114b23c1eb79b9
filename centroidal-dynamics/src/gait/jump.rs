//! Jumps: every foot takes off and lands together.

use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

use super::Footholds;
use super::build::{Builder, Common, Generator, grid_steps, in_range, plan_alone};
use super::plan::{GaitKind, GaitPlan, GroundPose};
use crate::{CentroidalError, GRAVITY};

/// The longest jump the generator accepts (m): a ballistic flight of 0.2 s covers 0.3 m at
/// 1.5 m/s, about the horizontal speed a quadruped's legs build up in a ground phase of a few
/// tenths of a second (Solo12's: [`solo12`](super::solo12)). A weaker robot chooses a
/// shorter [`JumpSettings::distance`].
pub const MAX_JUMP_DISTANCE: f64 = 0.3;

/// Settings of a sequence of jumps. Plain data; checked once by [`Jump::new`].
///
/// A jump is an all-feet ground phase of `ground_duration` (landing of the previous jump,
/// then push-off) followed by a flight of `flight_duration`; after the last landing all feet
/// stand for `final_stance`. Durations are whole multiples of `dt`. A field missing from a
/// file takes its default: the defaults are the jumps of the paper's Solo12 experiments
/// ([`solo12::jump_settings`](super::solo12::jump_settings)), and another robot sets at least
/// its own `com_height`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct JumpSettings {
    /// Horizontal distance of each jump, along its direction (m). Default 0.1, in
    /// `[0, MAX_JUMP_DISTANCE]` (0 jumps in place). Longer needs more horizontal push-off.
    pub distance: f64,
    /// Flight time (s). Default 0.2: a ballistic rise of `g T²/8 ≈ 0.05` m, lift-off speed
    /// `g T/2 ≈ 1` m/s. Longer flights need quadratically higher jumps (and a push-off that
    /// grows with the robot's weight).
    pub flight_duration: f64,
    /// All-feet ground phase before each take-off (s). Default 0.8. Longer leaves more time to
    /// absorb the landing and prepare the next push.
    pub ground_duration: f64,
    /// All-feet stance after the last landing (s). Default 1.0 (10 jumps: 11.0 s, the paper's
    /// jump tests). Longer lets the robot settle to rest.
    pub final_stance: f64,
    /// Foot apex height during flight, above the higher of take-off and landing points (m).
    /// Default 0.05, in `[0, 0.2]`: about the body's ballistic rise, so the legs keep their
    /// shape in the air.
    pub swing_height: f64,
    /// CoM height above the ground at the start and goal (m): the robot's standing CoM
    /// height. Default Solo12's, [`solo12::COM_HEIGHT`](super::solo12::COM_HEIGHT).
    pub com_height: f64,
    /// Coulomb friction coefficient of every contact. Default 0.5 (momentumopt's setting);
    /// higher allows larger tangential push-off forces.
    pub friction: f64,
    /// Planning grid step (s). Default 0.01 ([`PLAN_DT`](super::PLAN_DT)).
    pub dt: f64,
}

impl Default for JumpSettings {
    /// The Solo12 preset, [`solo12::jump_settings`](super::solo12::jump_settings).
    fn default() -> Self {
        super::solo12::jump_settings()
    }
}

/// A jump generator: checked settings and footholds. Build plans of any number of jumps with
/// [`Jump::plan`].
#[derive(Clone, Debug, PartialEq)]
pub struct Jump {
    settings: JumpSettings,
    footholds: Footholds,
    common: Common,
    ground: usize,
    flight: usize,
    final_stance: usize,
}

impl Jump {
    /// A generator with `settings` for a robot standing on `footholds`.
    ///
    /// # Errors
    /// [`CentroidalError::NonFinite`], or [`CentroidalError::OutOfRange`] for a time step that
    /// is not positive or a setting outside its documented range
    /// (durations not positive whole multiples of `dt`, a jump longer than
    /// [`MAX_JUMP_DISTANCE`], …).
    pub fn new(settings: JumpSettings, footholds: Footholds) -> Result<Self, CentroidalError> {
        let s = settings;
        let common = Common::new(s.dt, s.com_height, s.friction)?;
        in_range("distance", s.distance, 0.0, MAX_JUMP_DISTANCE)?;
        in_range("swing_height", s.swing_height, 0.0, 0.2)?;
        Ok(Self {
            ground: grid_steps("ground_duration", s.ground_duration, s.dt)?,
            flight: grid_steps("flight_duration", s.flight_duration, s.dt)?,
            final_stance: grid_steps("final_stance", s.final_stance, s.dt)?,
            settings,
            footholds,
            common,
        })
    }

    /// The settings.
    #[must_use]
    pub fn settings(&self) -> &JumpSettings {
        &self.settings
    }

    /// The footholds.
    #[must_use]
    pub fn footholds(&self) -> &Footholds {
        &self.footholds
    }

    /// Duration of one jump (s): `ground + flight`, 1.0 s with the defaults.
    #[must_use]
    pub fn jump_duration(&self) -> f64 {
        (self.ground + self.flight) as f64 * self.common.dt
    }

    /// Duration of `jumps` jumps (s): `jumps · (ground + flight) + final_stance`.
    #[must_use]
    pub fn duration(&self, jumps: usize) -> f64 {
        // In f64: exact for any realistic count, and no overflow for absurd ones.
        let period = (self.ground + self.flight) as f64;
        (jumps as f64 * period + self.final_stance as f64) * self.common.dt
    }

    /// One jump per entry of `directions` (rad, in the heading frame of `start`; see
    /// [`crate::gait`]), starting from the footholds placed at `start`.
    ///
    /// Jump `k` starts at `T_k = k · (ground + flight)`; every foot lifts off at
    /// `T_k + ground` and lands at `T_{k+1}`, moved by `distance · (cos(yaw + d_k),
    /// sin(yaw + d_k), 0)`. Its motion pattern covers `[T_k, T_{k+1})` (the last one until the
    /// end), with its frame at the centroid of the footholds at `T_k`, yaw = heading. One CoM
    /// via point per jump at mid-flight: above the midpoint of the take-off and landing
    /// centroids, at the CoM height plus the ballistic rise `g T²/8`.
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

impl Generator for Jump {
    fn footholds(&self) -> &Footholds {
        &self.footholds
    }

    fn common(&self) -> Common {
        self.common
    }

    fn kind(&self) -> GaitKind {
        GaitKind::Jump
    }

    fn directions_name(&self) -> &'static str {
        "jumps"
    }

    fn swing_height(&self) -> f64 {
        self.settings.swing_height
    }

    fn final_stance_steps(&self) -> usize {
        self.final_stance
    }

    /// Appends one jump per direction to `b` from grid step `from` (every foot on the ground
    /// there), returning the distance travelled (world, m). The builder's end is the last
    /// landing.
    fn append(
        &self,
        b: &mut Builder<'_>,
        from: usize,
        directions: &[f64],
        turns: &[f64],
    ) -> Result<Vector3<f64>, CentroidalError> {
        b.set_common(self.common)?;
        let flight = self.settings.flight_duration;
        let rise = -GRAVITY.z * flight * flight / 8.0;
        let height = Vector3::new(0.0, 0.0, self.common.com_height);
        let mut travelled = Vector3::zeros();
        let mut t = from;
        for (k, &direction) in directions.iter().enumerate() {
            let turn = turns.get(k).copied().unwrap_or(0.0);
            let hop = b.begin_cycle(t, t, direction, turn, self.settings.distance)?;
            let takeoff = t + self.ground;
            let landing = takeoff + self.flight;
            for e in 0..self.footholds.len() {
                b.lift(e, takeoff)?;
                b.land(e, landing);
            }
            let apex =
                b.centroid() - b.centroid_shift() * 0.5 + height + Vector3::new(0.0, 0.0, rise);
            b.via(takeoff + self.flight / 2, apex);
            travelled += hop;
            t = landing;
        }
        b.set_end(t);
        Ok(travelled)
    }
}
