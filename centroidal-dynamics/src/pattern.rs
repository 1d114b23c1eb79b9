//! Motion patterns: time intervals with a local frame and the last-pattern flag.
//!
//! A motion description is a sequence of motion patterns (a static-walk cycle, a jump). Each
//! has a local frame placed in the world; the learned planner expresses all its inputs and
//! outputs in the local frame of the pattern active at the current time, and receives a flag
//! telling whether this pattern is the last one before the robot stops.
//!
//! The active pattern at `t` follows the same half-open rule as contact phases:
//! `start - TIME_TOLERANCE <= t < end - TIME_TOLERANCE`.

use nalgebra::{Isometry3, Quaternion, Translation3, UnitQuaternion, Vector3};
use serde::{Deserialize, Serialize};

use crate::time::interval_contains;
use crate::{CentroidalError, CentroidalState, TIME_TOLERANCE, Wrench, check};

/// The placement of a local frame in the world: origin `p` (world, m) and orientation `R`
/// (world from local), so that a point maps as `p_world = R p_local + p`.
///
/// The rotation is a full 3-D rotation; patterns on flat ground use [`PatternFrame::from_yaw`]
/// (a rotation about the world z axis).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "PatternFrameData")]
pub struct PatternFrame {
    position: Vector3<f64>,
    rotation: UnitQuaternion<f64>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct PatternFrameData {
    position: Vector3<f64>,
    rotation: Quaternion<f64>,
}

impl TryFrom<PatternFrameData> for PatternFrame {
    type Error = CentroidalError;
    fn try_from(d: PatternFrameData) -> Result<Self, Self::Error> {
        Self::from_data(d, &|| "pattern frame".to_owned())
    }
}

impl PatternFrame {
    /// A frame with origin `position` (world, m) and orientation `rotation` (world from local).
    ///
    /// # Errors
    /// [`CentroidalError::NonFinite`].
    pub fn new(
        position: Vector3<f64>,
        rotation: UnitQuaternion<f64>,
    ) -> Result<Self, CentroidalError> {
        Self::from_data(
            PatternFrameData {
                position,
                rotation: rotation.into_inner(),
            },
            &|| "pattern frame".to_owned(),
        )
    }

    /// A frame with origin `position` (world, m) rotated by `yaw` (rad) about the world z axis.
    ///
    /// # Errors
    /// [`CentroidalError::NonFinite`].
    pub fn from_yaw(position: Vector3<f64>, yaw: f64) -> Result<Self, CentroidalError> {
        check::finite(yaw, || "pattern frame, yaw".to_owned())?;
        Self::new(
            position,
            UnitQuaternion::from_axis_angle(&Vector3::z_axis(), yaw),
        )
    }

    /// The world frame itself.
    #[must_use]
    pub fn identity() -> Self {
        Self {
            position: Vector3::zeros(),
            rotation: UnitQuaternion::identity(),
        }
    }

    fn from_data(d: PatternFrameData, what: &dyn Fn() -> String) -> Result<Self, CentroidalError> {
        check::finite3(&d.position, || format!("{}, position", what()))?;
        let rotation = check::unit_quaternion(d.rotation, || format!("{}, rotation", what()))?;
        Ok(Self {
            position: d.position,
            rotation,
        })
    }

    /// Origin of the frame (world, m).
    #[must_use]
    pub fn position(&self) -> Vector3<f64> {
        self.position
    }

    /// Orientation of the frame (world from local).
    #[must_use]
    pub fn rotation(&self) -> UnitQuaternion<f64> {
        self.rotation
    }

    /// Yaw of the frame's x axis about world z (rad, in (-π, π]).
    #[must_use]
    pub fn yaw(&self) -> f64 {
        let x = self.rotation * Vector3::x();
        x.y.atan2(x.x)
    }

    /// The placement as an isometry (world from local).
    #[must_use]
    pub fn isometry(&self) -> Isometry3<f64> {
        Isometry3::from_parts(Translation3::from(self.position), self.rotation)
    }

    /// A world point in local coordinates: `Rᵀ (p - origin)`.
    #[must_use]
    pub fn point_to_local(&self, p: &Vector3<f64>) -> Vector3<f64> {
        self.rotation.inverse_transform_vector(&(p - self.position))
    }

    /// A local point in world coordinates: `R p + origin`.
    #[must_use]
    pub fn point_to_world(&self, p: &Vector3<f64>) -> Vector3<f64> {
        self.rotation * p + self.position
    }

    /// A world vector (free: velocity, force, momentum) on local axes: `Rᵀ v`.
    #[must_use]
    pub fn vector_to_local(&self, v: &Vector3<f64>) -> Vector3<f64> {
        self.rotation.inverse_transform_vector(v)
    }

    /// A local vector on world axes: `R v`.
    #[must_use]
    pub fn vector_to_world(&self, v: &Vector3<f64>) -> Vector3<f64> {
        self.rotation * v
    }

    /// A rotation (world from body) as seen from the local frame: `Rᵀ R_body`.
    #[must_use]
    pub fn rotation_to_local(&self, r: &UnitQuaternion<f64>) -> UnitQuaternion<f64> {
        self.rotation.inverse() * r
    }

    /// A rotation (local from body) on world axes: `R R_body`.
    #[must_use]
    pub fn rotation_to_world(&self, r: &UnitQuaternion<f64>) -> UnitQuaternion<f64> {
        self.rotation * r
    }

    /// A centroidal state in the local frame: the CoM as a point, the momenta as vectors
    /// (the angular momentum stays about the CoM, so only its axes change).
    #[must_use]
    pub fn state_to_local(&self, s: &CentroidalState) -> CentroidalState {
        CentroidalState {
            com: self.point_to_local(&s.com),
            linear_momentum: self.vector_to_local(&s.linear_momentum),
            angular_momentum: self.vector_to_local(&s.angular_momentum),
        }
    }

    /// A local centroidal state in the world frame (inverse of [`Self::state_to_local`]).
    #[must_use]
    pub fn state_to_world(&self, s: &CentroidalState) -> CentroidalState {
        CentroidalState {
            com: self.point_to_world(&s.com),
            linear_momentum: self.vector_to_world(&s.linear_momentum),
            angular_momentum: self.vector_to_world(&s.angular_momentum),
        }
    }

    /// A wrench about the CoM on local axes. The reference point (the CoM) does not move, so
    /// force and moment are both rotated as vectors.
    #[must_use]
    pub fn wrench_to_local(&self, w: &Wrench) -> Wrench {
        Wrench {
            force: self.vector_to_local(&w.force),
            moment: self.vector_to_local(&w.moment),
        }
    }

    /// A wrench about the CoM on world axes (inverse of [`Self::wrench_to_local`]).
    #[must_use]
    pub fn wrench_to_world(&self, w: &Wrench) -> Wrench {
        Wrench {
            force: self.vector_to_world(&w.force),
            moment: self.vector_to_world(&w.moment),
        }
    }
}

/// One motion pattern: a time interval `[start, end)`, its local frame, and whether it is the
/// last pattern before the robot stops.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "MotionPatternData")]
pub struct MotionPattern {
    start: f64,
    end: f64,
    frame: PatternFrame,
    is_last: bool,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct MotionPatternData {
    start: f64,
    end: f64,
    frame: PatternFrameData,
    is_last: bool,
}

impl TryFrom<MotionPatternData> for MotionPattern {
    type Error = CentroidalError;
    fn try_from(d: MotionPatternData) -> Result<Self, Self::Error> {
        Self::from_data(d, &|| "motion pattern".to_owned())
    }
}

impl MotionPattern {
    /// A pattern over `[start, end)` (s) with local frame `frame`; `is_last` marks the last
    /// pattern before the robot stops.
    ///
    /// # Errors
    /// [`CentroidalError::NonFinite`], [`CentroidalError::InvalidInterval`].
    pub fn new(
        start: f64,
        end: f64,
        frame: PatternFrame,
        is_last: bool,
    ) -> Result<Self, CentroidalError> {
        check::interval(start, end, || "motion pattern".to_owned())?;
        Ok(Self {
            start,
            end,
            frame,
            is_last,
        })
    }

    fn from_data(d: MotionPatternData, what: &dyn Fn() -> String) -> Result<Self, CentroidalError> {
        check::interval(d.start, d.end, what)?;
        let frame = PatternFrame::from_data(d.frame, &|| format!("{}, frame", what()))?;
        Ok(Self {
            start: d.start,
            end: d.end,
            frame,
            is_last: d.is_last,
        })
    }

    /// Start time (s).
    #[must_use]
    pub fn start(&self) -> f64 {
        self.start
    }

    /// End time (s), excluded.
    #[must_use]
    pub fn end(&self) -> f64 {
        self.end
    }

    /// Whether the pattern is active at `t`.
    #[must_use]
    pub fn contains(&self, t: f64) -> bool {
        interval_contains(self.start, self.end, t)
    }

    /// The local frame.
    #[must_use]
    pub fn frame(&self) -> &PatternFrame {
        &self.frame
    }

    /// Whether this is the last pattern before the robot stops.
    #[must_use]
    pub fn is_last(&self) -> bool {
        self.is_last
    }
}

/// The motion patterns of a motion description, sorted by start time, non-overlapping (gaps
/// are allowed; no pattern is active in a gap).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "MotionPatternsData")]
pub struct MotionPatterns {
    patterns: Vec<MotionPattern>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct MotionPatternsData {
    patterns: Vec<MotionPatternData>,
}

impl TryFrom<MotionPatternsData> for MotionPatterns {
    type Error = CentroidalError;
    fn try_from(d: MotionPatternsData) -> Result<Self, Self::Error> {
        let patterns = d
            .patterns
            .into_iter()
            .enumerate()
            .map(|(k, p)| MotionPattern::from_data(p, &|| format!("motion pattern {k}")))
            .collect::<Result<Vec<_>, _>>()?;
        Self::new(patterns)
    }
}

crate::json::json_io!(MotionPatterns, MotionPatternsData);

impl MotionPatterns {
    /// The patterns, sorted by start time (stable), then checked for overlap.
    ///
    /// # Errors
    /// [`CentroidalError::OverlappingPatterns`].
    pub fn new(mut patterns: Vec<MotionPattern>) -> Result<Self, CentroidalError> {
        patterns.sort_by(|a, b| a.start.total_cmp(&b.start));
        for k in 1..patterns.len() {
            let (prev, next) = (&patterns[k - 1], &patterns[k]);
            if next.start < prev.end - TIME_TOLERANCE {
                return Err(CentroidalError::OverlappingPatterns {
                    first: k - 1,
                    second: k,
                    first_end: prev.end,
                    second_start: next.start,
                });
            }
        }
        Ok(Self { patterns })
    }

    /// The patterns, sorted by start time.
    #[must_use]
    pub fn patterns(&self) -> &[MotionPattern] {
        &self.patterns
    }

    /// Number of patterns.
    #[must_use]
    pub fn len(&self) -> usize {
        self.patterns.len()
    }

    /// Whether there is no pattern.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.patterns.is_empty()
    }

    /// Index of the pattern active at `t`, if any.
    #[must_use]
    pub fn active_index(&self, t: f64) -> Option<usize> {
        let k = self
            .patterns
            .partition_point(|p| t >= p.end - TIME_TOLERANCE);
        self.patterns.get(k).filter(|p| p.contains(t)).map(|_| k)
    }

    /// The pattern active at `t`, if any.
    #[must_use]
    pub fn active(&self, t: f64) -> Option<&MotionPattern> {
        self.active_index(t).and_then(|k| self.patterns.get(k))
    }
}
