//! Time conventions: half-open intervals with a snapping tolerance, and the uniform planning grid.
//!
//! Times are in seconds. An interval `[start, end)` contains `t` iff
//! `start - TIME_TOLERANCE <= t < end - TIME_TOLERANCE`: a time within [`TIME_TOLERANCE`] of a
//! boundary counts as the boundary itself. So `t = 0.1 + 0.2 = 0.30000000000000004` is inside
//! `[0.3, 0.5)` and outside `[0.1, 0.3)`, as it would be in exact arithmetic; two intervals that
//! touch (`end` of one = `start` of the next) never both contain a time.

use serde::{Deserialize, Serialize};

use crate::{CentroidalError, check};

/// Snapping tolerance of interval boundaries (s). See the [module docs](self).
pub const TIME_TOLERANCE: f64 = 1e-9;

/// Rounding tolerance of [`TimeGrid`] look-ups, as a fraction of the time step.
pub const GRID_TOLERANCE: f64 = 1e-6;

/// Whether the half-open interval `[start, end)` contains `t`, with boundaries snapped by
/// [`TIME_TOLERANCE`]: `start - TIME_TOLERANCE <= t < end - TIME_TOLERANCE`.
#[must_use]
pub fn interval_contains(start: f64, end: f64, t: f64) -> bool {
    t >= start - TIME_TOLERANCE && t < end - TIME_TOLERANCE
}

/// A uniform time grid: sample `i` is at `t_i = t0 + i·dt`.
///
/// Use it instead of `floor(t / dt)`, which is sensitive to rounding (`0.3 / 0.1 = 2.9999…`).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "TimeGridData")]
pub struct TimeGrid {
    t0: f64,
    dt: f64,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct TimeGridData {
    t0: f64,
    dt: f64,
}

impl TryFrom<TimeGridData> for TimeGrid {
    type Error = CentroidalError;
    fn try_from(d: TimeGridData) -> Result<Self, Self::Error> {
        Self::new(d.t0, d.dt)
    }
}

impl TimeGrid {
    /// A grid starting at `t0` (s, finite) with step `dt` (s, finite and positive).
    ///
    /// # Errors
    /// [`CentroidalError::NonFinite`] or [`CentroidalError::OutOfRange`].
    pub fn new(t0: f64, dt: f64) -> Result<Self, CentroidalError> {
        check::finite(t0, || "grid start time".to_owned())?;
        check::time_step(dt)?;
        Ok(Self { t0, dt })
    }

    /// Time of sample 0 (s).
    #[must_use]
    pub fn t0(&self) -> f64 {
        self.t0
    }

    /// Time step (s).
    #[must_use]
    pub fn dt(&self) -> f64 {
        self.dt
    }

    /// Time of sample `i`: `t0 + i·dt` (s).
    #[must_use]
    pub fn time(&self, i: usize) -> f64 {
        self.t0 + i as f64 * self.dt
    }

    /// The index `i` with `t_i = t`, if `t` lies on the grid: `s = (t - t0)/dt` is within
    /// [`GRID_TOLERANCE`] of a non-negative integer. `None` otherwise (off the grid, before
    /// `t0`, or not finite).
    #[must_use]
    pub fn index_at(&self, t: f64) -> Option<usize> {
        let s = (t - self.t0) / self.dt;
        let i = s.round();
        if s.is_finite() && i >= 0.0 && (s - i).abs() <= GRID_TOLERANCE && i < usize::MAX as f64 {
            Some(i as usize)
        } else {
            None
        }
    }

    /// The last sample at or before `t`: the largest `i` with `t_i <= t + GRID_TOLERANCE·dt`.
    /// `None` if `t` is before `t0` (beyond the tolerance) or not finite.
    #[must_use]
    pub fn floor_index(&self, t: f64) -> Option<usize> {
        let s = ((t - self.t0) / self.dt + GRID_TOLERANCE).floor();
        if s.is_finite() && s >= 0.0 && s < usize::MAX as f64 {
            Some(s as usize)
        } else {
            None
        }
    }

    /// The number of steps that span `duration` (s): `round(duration / dt)`, robust to rounding
    /// (`0.3 / 0.1` gives 3). `None` if `duration` is negative or not finite.
    #[must_use]
    pub fn steps_in(&self, duration: f64) -> Option<usize> {
        let s = (duration / self.dt).round();
        if s.is_finite() && s >= 0.0 && s < usize::MAX as f64 {
            Some(s as usize)
        } else {
            None
        }
    }
}

impl TimeGrid {
    /// A grid from values already validated by a containing type.
    pub(crate) fn from_valid(t0: f64, dt: f64) -> Self {
        Self { t0, dt }
    }
}
