//! Tracking metrics of the paper's Fig. 3 and a fall detector.
//!
//! A fall is what a user would call one: the base low or tipped over (the pose rules of
//! [`FallDetector::check`]), a body other than a foot on the ground (a knee, a hip, the base:
//! [`FallDetector::check_with_body_contact`], fed by the simulator's contact detection), or a
//! simulation that diverged ([`Fall::Diverged`], reported by the tracking loop).
//!
//! The paper reports, per motion, "the distance error for the center of mass (COM) and the
//! base orientation", their mean and their maximum over time. Here, per control tick:
//! - CoM error `‖x_ref − x‖` (m), world frame;
//! - base orientation error `‖log(R_ref Rᵀ)‖` (rad), the angle between the two orientations.
//!
//! [`TrackingMetrics`] accumulates them (mean and max always; the time series too, up to a
//! capacity reserved at construction, so that recording never allocates in the loop).

use nalgebra::{UnitQuaternion, Vector3};
use serde::{Deserialize, Serialize};

use crate::controller::{Command, ControlStatus};
use crate::so3::tilt;

/// The errors of one tick.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct TrackingSample {
    /// Time (s).
    pub time: f64,
    /// `‖x_ref − x‖` (m).
    pub com_error: f64,
    /// `‖log(R_ref Rᵀ)‖` (rad).
    pub orientation_error: f64,
}

/// Mean and maximum of the errors over a run.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct TrackingSummary {
    /// Number of ticks accumulated.
    pub ticks: usize,
    /// Mean CoM error (m).
    pub mean_com_error: f64,
    /// Largest CoM error (m).
    pub max_com_error: f64,
    /// Mean base orientation error (rad).
    pub mean_orientation_error: f64,
    /// Largest base orientation error (rad).
    pub max_orientation_error: f64,
}

/// Accumulates [`TrackingSample`]s (see the [module docs](self)).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct TrackingMetrics {
    summary: TrackingSummary,
    com_sum: f64,
    orientation_sum: f64,
    samples: Vec<TrackingSample>,
    capacity: usize,
}

impl TrackingMetrics {
    /// An accumulator of the mean and maximum only (no time series).
    #[must_use]
    pub fn new() -> Self {
        Self::default()
    }

    /// An accumulator that also records the first `capacity` samples, reserved here.
    #[must_use]
    pub fn with_series(capacity: usize) -> Self {
        Self {
            samples: Vec::with_capacity(capacity),
            capacity,
            ..Self::default()
        }
    }

    /// Adds the errors of one tick: `com_error = x_ref − x` (m) and `orientation_error =
    /// log(R_ref Rᵀ)` (rad), as in [`Command`]. Non-finite errors are skipped (they come from a
    /// tick that had no valid measurement).
    pub fn push(&mut self, time: f64, com_error: &Vector3<f64>, orientation_error: &Vector3<f64>) {
        let (c, o) = (com_error.norm(), orientation_error.norm());
        if !(c.is_finite() && o.is_finite()) {
            return;
        }
        let s = &mut self.summary;
        s.ticks += 1;
        self.com_sum += c;
        self.orientation_sum += o;
        s.max_com_error = s.max_com_error.max(c);
        s.max_orientation_error = s.max_orientation_error.max(o);
        s.mean_com_error = self.com_sum / s.ticks as f64;
        s.mean_orientation_error = self.orientation_sum / s.ticks as f64;
        if self.samples.len() < self.capacity {
            self.samples.push(TrackingSample {
                time,
                com_error: c,
                orientation_error: o,
            });
        }
    }

    /// Adds the errors of a tick's [`Command`], unless the tick had no valid measurement or
    /// reference.
    pub fn push_command(&mut self, time: f64, command: &Command) {
        if matches!(
            command.status,
            ControlStatus::Ok | ControlStatus::AllocationFailed
        ) {
            self.push(time, &command.com_error, &command.orientation_error);
        }
    }

    /// Mean and maximum so far.
    #[must_use]
    pub fn summary(&self) -> TrackingSummary {
        self.summary
    }

    /// The recorded time series.
    #[must_use]
    pub fn samples(&self) -> &[TrackingSample] {
        &self.samples
    }
}

/// Why a robot is considered fallen.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[non_exhaustive]
pub enum Fall {
    /// The base frame's origin is below the height threshold (m).
    BaseTooLow {
        /// Base height (m).
        height: f64,
    },
    /// The base is tilted beyond the threshold (rad): angle between its z axis and the world's.
    Tilted {
        /// Tilt (rad).
        tilt: f64,
    },
    /// The state is not finite.
    NonFinite,
    /// A body other than a foot touches the ground (a knee, a hip, the base).
    BodyContact {
        /// The body's link: its index in the model's frames (the URDF link), named by the
        /// simulator (`legged_sim::Simulator::link_name`).
        link: usize,
    },
    /// The simulation diverged: the simulator undid the step (`legged_sim::StepStatus::Diverged`).
    Diverged,
}

impl std::fmt::Display for Fall {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Fall::BaseTooLow { height } => write!(f, "base too low ({height:.3} m)"),
            Fall::Tilted { tilt } => write!(f, "base tilted {tilt:.2} rad"),
            Fall::NonFinite => write!(f, "non-finite state"),
            Fall::BodyContact { link } => write!(f, "link {link} touches the ground"),
            Fall::Diverged => write!(f, "simulation diverged"),
        }
    }
}

/// A fall detector for flat ground at `z = 0`: the base pose, and the ground contact of bodies
/// other than the feet.
///
/// Defaults for Solo12: fallen when the base frame's origin is below 0.10 m (standing height
/// 0.22 m; the body touches the ground near 0.05 m, jumps crouch to ~0.15 m), its z axis is
/// tilted more than 1.0 rad (57°) from the vertical (static walks and jumps stay within a few
/// degrees), or a body other than a foot touches the ground — a collapse onto the knees keeps
/// the base above 0.10 m and level, and only this rule sees it.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct FallDetector {
    /// Base height threshold (m). Default 0.10.
    pub min_base_height: f64,
    /// Tilt threshold (rad). Default 1.0.
    pub max_tilt: f64,
    /// Whether a body other than a foot on the ground is a fall
    /// ([`FallDetector::check_with_body_contact`]). Default true.
    pub body_contact: bool,
}

impl Default for FallDetector {
    fn default() -> Self {
        Self {
            min_base_height: 0.10,
            max_tilt: 1.0,
            body_contact: true,
        }
    }
}

impl FallDetector {
    /// Whether the configuration `q` is fallen by the pose rules ([`FallDetector::check`]) or,
    /// with [`FallDetector::body_contact`] on, because the body of link `body_on_ground` (a
    /// simulator's `body_contact`) touches the ground; the pose rules are checked first.
    #[must_use]
    pub fn check_with_body_contact(
        &self,
        q: &[f64],
        body_on_ground: Option<usize>,
    ) -> Option<Fall> {
        self.check(q).or_else(|| {
            body_on_ground
                .filter(|_| self.body_contact)
                .map(|link| Fall::BodyContact { link })
        })
    }

    /// Whether the configuration `q` (`[x, y, z, qx, qy, qz, qw, …]`) is fallen by the pose
    /// rules (base height, tilt), and why.
    /// A `q` shorter than 7 or with a zero quaternion counts as [`Fall::NonFinite`].
    #[must_use]
    pub fn check(&self, q: &[f64]) -> Option<Fall> {
        let Some(base) = q.get(..7) else {
            return Some(Fall::NonFinite);
        };
        let norm = base[3..7].iter().map(|x| x * x).sum::<f64>().sqrt();
        if !(base.iter().all(|x| x.is_finite()) && norm > 1e-6) {
            return Some(Fall::NonFinite);
        }
        if base[2] < self.min_base_height {
            return Some(Fall::BaseTooLow { height: base[2] });
        }
        let r = UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(
            base[6], base[3], base[4], base[5],
        ));
        let t = tilt(&r);
        if t > self.max_tilt {
            return Some(Fall::Tilted { tilt: t });
        }
        None
    }
}
