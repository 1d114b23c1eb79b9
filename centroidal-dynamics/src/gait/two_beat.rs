//! Two-beat gaits of a quadruped: trot, pace and bound. The feet move in two pairs; while one
//! pair swings, the other supports the body.

use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

use super::Footholds;
use super::build::{Builder, Common, Generator, grid_steps, in_range, plan_alone, positive};
use super::plan::{GaitKind, GaitPlan, GroundPose};
use crate::CentroidalError;

/// The longest stride a two-beat gait accepts (m): each foot moves at most this far per cycle.
/// A foot swings from half a stride behind its hip to half a stride ahead, so a robot strides
/// up to about twice its horizontal reach from under the hips, less a margin for the CoM's
/// sway; 0.3 m keeps Solo12 (0.22 m of reach, [`solo12`](super::solo12)) within its legs and
/// covers the strides of mid-size quadrupeds at a brisk trot. A robot with a shorter reach
/// chooses a shorter [`TwoBeatSettings::stride_length`].
pub const MAX_STRIDE_LENGTH: f64 = 0.3;

/// Which feet move together: the two pairs of a two-beat gait (Hildebrand's classification).
///
/// The pairs are found from the footholds' positions in the robot's ground frame: a foot is
/// *front* if its x is above the footholds' centroid and *left* if its y is.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum FootPairing {
    /// Diagonal pairs: front left with hind right, then front right with hind left.
    Trot,
    /// Lateral pairs: the left feet, then the right feet.
    Pace,
    /// Fore and aft pairs: the front feet, then the hind feet.
    Bound,
}

impl FootPairing {
    /// Every pairing, in the order trot, pace, bound.
    pub const ALL: [FootPairing; 3] = [FootPairing::Trot, FootPairing::Pace, FootPairing::Bound];

    /// Lower-case name: `trot`, `pace`, `bound`.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            FootPairing::Trot => "trot",
            FootPairing::Pace => "pace",
            FootPairing::Bound => "bound",
        }
    }

    /// The plan kind of a gait with this pairing.
    #[must_use]
    pub fn kind(self) -> GaitKind {
        match self {
            FootPairing::Trot => GaitKind::Trot,
            FootPairing::Pace => GaitKind::Pace,
            FootPairing::Bound => GaitKind::Bound,
        }
    }

    /// Whether a foot of quadrant (`front`, `left`) swings in the first beat of a cycle. The
    /// front left foot always does.
    fn first_beat(self, front: bool, left: bool) -> bool {
        match self {
            FootPairing::Trot => front == left,
            FootPairing::Pace => left,
            FootPairing::Bound => front,
        }
    }
}

/// Settings of a two-beat gait. Plain data; checked once by [`TwoBeatGait::new`].
///
/// A cycle is two beats; a beat is a four-feet stance of `stance_duration` (0 for none) then
/// one pair's swing of `swing_duration`. Before the first cycle all feet stand for
/// `initial_stance`, after the last one for `final_stance`. Durations are whole multiples of
/// `dt`. The speed is `stride_length / (2 (stance + swing))`. A field missing from a file takes
/// its default: the defaults are Solo12's trot at 0.5 m/s ([`solo12::trot_settings`](super::solo12::trot_settings)),
/// and another robot sets at least its own `com_height`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct TwoBeatSettings {
    /// Which feet move together. Default [`FootPairing::Trot`].
    pub pairing: FootPairing,
    /// How far each foot (and the CoM) moves per cycle, along the cycle's direction (m).
    /// Default 0.2, in `[0, MAX_STRIDE_LENGTH]`.
    pub stride_length: f64,
    /// Swing apex height above the higher of lift-off and touchdown (m). Default 0.05, in
    /// `(0, 0.2]`.
    pub swing_height: f64,
    /// Four-feet stance before each pair's swing (s). Default 0.1; 0 hands the weight from
    /// one pair to the other at once. Longer is steadier and slower.
    pub stance_duration: f64,
    /// Swing of one pair (s). Default 0.1. Shorter swings leave the body on a support line for
    /// less time but need larger foot accelerations.
    pub swing_duration: f64,
    /// Four-feet stance before the first cycle (s). Default 0.2: time to set the body in motion
    /// from rest or from another gait. It may be 0 when `stance_duration` is not.
    pub initial_stance: f64,
    /// Four-feet stance after the last cycle (s). Default 0.3: time to come to rest.
    pub final_stance: f64,
    /// CoM height above the ground at the start and goal (m). Default Solo12's,
    /// [`solo12::COM_HEIGHT`](super::solo12::COM_HEIGHT).
    pub com_height: f64,
    /// Coulomb friction coefficient of every contact. Default 0.5.
    pub friction: f64,
    /// Planning grid step (s). Default 0.01 ([`PLAN_DT`](super::PLAN_DT)).
    pub dt: f64,
}

impl Default for TwoBeatSettings {
    /// The Solo12 trot preset, [`solo12::trot_settings`](super::solo12::trot_settings).
    fn default() -> Self {
        super::solo12::trot_settings()
    }
}

/// A two-beat gait generator: checked settings, footholds and the two pairs. Build plans of
/// any number of cycles with [`TwoBeatGait::plan`].
#[derive(Clone, Debug, PartialEq)]
pub struct TwoBeatGait {
    settings: TwoBeatSettings,
    footholds: Footholds,
    common: Common,
    /// The effectors of the first and the second beat.
    beats: [Vec<usize>; 2],
    stance: usize,
    swing: usize,
    initial_stance: usize,
    final_stance: usize,
}

/// Grid steps of a duration that may be zero.
fn grid_steps_or_zero(what: &str, value: f64, dt: f64) -> Result<usize, CentroidalError> {
    if value == 0.0 {
        Ok(0)
    } else {
        grid_steps(what, value, dt)
    }
}

/// The two pairs of `pairing` among four footholds, one per quadrant around their centroid.
fn pairs(footholds: &Footholds, pairing: FootPairing) -> Result<[Vec<usize>; 2], CentroidalError> {
    let not_a_quadruped = || CentroidalError::OutOfRange {
        what: "two-beat gait, footholds".to_owned(),
        value: footholds.len() as f64,
        valid: "four feet, one in each quadrant around their centroid".to_owned(),
    };
    if footholds.len() != 4 {
        return Err(not_a_quadruped());
    }
    let c = footholds.centroid();
    let mut quadrants = [false; 4];
    let mut beats = [Vec::new(), Vec::new()];
    for (e, p) in footholds.positions().iter().enumerate() {
        let (front, left) = (p.x > c.x, p.y > c.y);
        let q = usize::from(front) * 2 + usize::from(left);
        if quadrants[q] {
            return Err(not_a_quadruped());
        }
        quadrants[q] = true;
        let beat = usize::from(!pairing.first_beat(front, left));
        beats[beat].push(e);
    }
    Ok(beats)
}

impl TwoBeatGait {
    /// A generator with `settings` for a quadruped standing on `footholds`.
    ///
    /// # Errors
    /// [`CentroidalError::NonFinite`], or [`CentroidalError::OutOfRange`] for a time step that
    /// is not positive, a setting outside its documented range (durations not whole multiples
    /// of `dt`, a stride longer than [`MAX_STRIDE_LENGTH`], …), or footholds that are not four
    /// feet, one in each quadrant around their centroid.
    pub fn new(settings: TwoBeatSettings, footholds: Footholds) -> Result<Self, CentroidalError> {
        let s = settings;
        let common = Common::new(s.dt, s.com_height, s.friction)?;
        in_range("stride_length", s.stride_length, 0.0, MAX_STRIDE_LENGTH)?;
        positive("swing_height", s.swing_height)?;
        in_range("swing_height", s.swing_height, 0.0, 0.2)?;
        in_range("stance_duration", s.stance_duration, 0.0, f64::MAX)?;
        in_range("initial_stance", s.initial_stance, 0.0, f64::MAX)?;
        if s.initial_stance == 0.0 && s.stance_duration == 0.0 {
            // The first pair would lift off at the step its stance begins.
            return Err(CentroidalError::OutOfRange {
                what: "initial_stance".to_owned(),
                value: 0.0,
                valid: "> 0 when stance_duration is 0 (a stance before the first swing)".to_owned(),
            });
        }
        Ok(Self {
            beats: pairs(&footholds, s.pairing)?,
            stance: grid_steps_or_zero("stance_duration", s.stance_duration, s.dt)?,
            swing: grid_steps("swing_duration", s.swing_duration, s.dt)?,
            initial_stance: grid_steps_or_zero("initial_stance", s.initial_stance, s.dt)?,
            final_stance: grid_steps("final_stance", s.final_stance, s.dt)?,
            settings,
            footholds,
            common,
        })
    }

    /// The settings.
    #[must_use]
    pub fn settings(&self) -> &TwoBeatSettings {
        &self.settings
    }

    /// The footholds.
    #[must_use]
    pub fn footholds(&self) -> &Footholds {
        &self.footholds
    }

    /// The effectors (indices into the footholds) of the first and the second beat.
    #[must_use]
    pub fn beats(&self) -> &[Vec<usize>; 2] {
        &self.beats
    }

    fn cycle_steps(&self) -> usize {
        2 * (self.stance + self.swing)
    }

    /// Duration of one cycle (s): `2 (stance + swing)`, 0.4 s with the defaults.
    #[must_use]
    pub fn cycle_duration(&self) -> f64 {
        self.cycle_steps() as f64 * self.common.dt
    }

    /// The travel speed (m/s): `stride_length / cycle`, 0.5 m/s with the defaults.
    #[must_use]
    pub fn speed(&self) -> f64 {
        self.settings.stride_length / self.cycle_duration()
    }

    /// Duration of a plan of `cycles` cycles (s): `initial + cycles · cycle + final`.
    #[must_use]
    pub fn duration(&self, cycles: usize) -> f64 {
        let steps = self.initial_stance as f64
            + cycles as f64 * self.cycle_steps() as f64
            + self.final_stance as f64;
        steps * self.common.dt
    }

    /// A plan of one cycle per entry of `directions` (rad, in the heading frame of `start`;
    /// see [`crate::gait`]), starting from the footholds placed at `start`.
    ///
    /// Cycle `k` starts at `T_k = initial + k · cycle`; in beat `b` (0, 1) the feet of that
    /// beat lift off at `T_k + b (stance + swing) + stance` and land a swing later, moved by
    /// the stride vector `stride_length · (cos(yaw + d_k), sin(yaw + d_k), 0)`. Motion pattern
    /// `k` covers `[T_k, T_{k+1})` (the first one from 0, the last one until the end), framed
    /// at the footholds' centroid at `T_k` with yaw = heading. One CoM via point per beat at
    /// mid-swing, at the CoM height above the mean of the footholds' centroids before and
    /// after the beat.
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

impl Generator for TwoBeatGait {
    fn footholds(&self) -> &Footholds {
        &self.footholds
    }

    fn common(&self) -> Common {
        self.common
    }

    fn kind(&self) -> GaitKind {
        self.settings.pairing.kind()
    }

    fn directions_name(&self) -> &'static str {
        "two-beat cycles"
    }

    fn swing_height(&self) -> f64 {
        self.settings.swing_height
    }

    fn final_stance_steps(&self) -> usize {
        self.final_stance
    }

    /// Appends the initial stance and one cycle per direction to `b` from grid step `from`
    /// (every foot on the ground there), returning the distance travelled (world, m). The
    /// builder's end is the last touchdown.
    fn append(
        &self,
        b: &mut Builder<'_>,
        from: usize,
        directions: &[f64],
        turns: &[f64],
    ) -> Result<Vector3<f64>, CentroidalError> {
        b.set_common(self.common)?;
        let height = Vector3::new(0.0, 0.0, self.common.com_height);
        let mut travelled = Vector3::zeros();
        let mut t = from + self.initial_stance;
        for (k, &direction) in directions.iter().enumerate() {
            let turn = turns.get(k).copied().unwrap_or(0.0);
            let pattern_start = if k == 0 { from } else { t };
            let stride = b.begin_cycle(
                pattern_start,
                t,
                direction,
                turn,
                self.settings.stride_length,
            )?;
            for beat in &self.beats {
                let lift = t + self.stance;
                let touchdown = lift + self.swing;
                let before = b.centroid();
                for &e in beat {
                    b.lift(e, lift)?;
                    b.land(e, touchdown);
                }
                b.via(
                    lift + self.swing / 2,
                    (before + b.centroid()) * 0.5 + height,
                );
                t = touchdown;
            }
            travelled += stride;
        }
        b.set_end(t);
        Ok(travelled)
    }
}
