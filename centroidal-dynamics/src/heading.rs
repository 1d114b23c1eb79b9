//! The heading of a turning motion over time: the base yaw a plan turns through, as a
//! continuous piecewise-linear function of time.
//!
//! A gait plan that turns records its heading `ψ(t)` (rad, about world z): the gait
//! generators put a knot `(T_k, ψ_k)` at the start of each cycle or jump and one at the last
//! touchdown, so the base turns at a constant rate over each cycle. Everything placed relative
//! to the robot's heading follows it: the reach limits' hip offsets turn by
//! [`HeadingProfile::turn_at`] (the rotation since the start), and a kinematics solver's base
//! orientation reference is `R_z(ψ(t))`.

use nalgebra::{Rotation3, Vector3};
use serde::{Deserialize, Serialize};

use crate::{CentroidalError, check};

/// One knot of a [`HeadingProfile`]: the heading `yaw` (rad) at `time` (s).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct HeadingKnot {
    /// Time (s).
    pub time: f64,
    /// Heading: yaw about world z (rad).
    pub yaw: f64,
}

/// A continuous piecewise-linear heading `ψ(t)` through knots `(t_j, ψ_j)` with strictly
/// increasing times: linear between knots, constant before the first and after the last.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "Vec<HeadingKnot>", into = "Vec<HeadingKnot>")]
pub struct HeadingProfile {
    knots: Vec<HeadingKnot>,
}

impl HeadingProfile {
    /// The constant heading `yaw` (rad).
    ///
    /// # Errors
    /// [`CentroidalError::NonFinite`] for a non-finite `yaw`.
    pub fn constant(yaw: f64) -> Result<Self, CentroidalError> {
        Self::new(vec![HeadingKnot { time: 0.0, yaw }])
    }

    /// The heading through `knots`.
    ///
    /// # Errors
    /// [`CentroidalError::Empty`] without knots, [`CentroidalError::NonFinite`] for a
    /// non-finite time or yaw, [`CentroidalError::InvalidInterval`] for two knots whose times
    /// do not strictly increase.
    pub fn new(knots: Vec<HeadingKnot>) -> Result<Self, CentroidalError> {
        if knots.is_empty() {
            return Err(CentroidalError::Empty {
                what: "heading knots".to_owned(),
            });
        }
        for (j, k) in knots.iter().enumerate() {
            check::finite(k.time, || format!("heading knot {j}, time"))?;
            check::finite(k.yaw, || format!("heading knot {j}, yaw"))?;
        }
        if let Some(w) = knots.windows(2).find(|w| w[1].time <= w[0].time) {
            return Err(CentroidalError::InvalidInterval {
                what: "heading knots".to_owned(),
                start: w[0].time,
                end: w[1].time,
            });
        }
        Ok(Self { knots })
    }

    /// The knots, in time order.
    #[must_use]
    pub fn knots(&self) -> &[HeadingKnot] {
        &self.knots
    }

    /// The heading `ψ(t)` (rad): linear between the knots around `t`, the first knot's yaw
    /// before it and the last one's after it.
    #[must_use]
    pub fn yaw_at(&self, t: f64) -> f64 {
        let after = self.knots.partition_point(|k| k.time <= t);
        match (
            after.checked_sub(1).map(|j| self.knots[j]),
            self.knots.get(after),
        ) {
            (None, Some(first)) => first.yaw,
            (Some(last), None) => last.yaw,
            (Some(a), Some(b)) => a.yaw + (b.yaw - a.yaw) * (t - a.time) / (b.time - a.time),
            (None, None) => unreachable!("a heading profile has at least one knot"),
        }
    }

    /// The heading at the start: the first knot's yaw (rad).
    #[must_use]
    pub fn initial_yaw(&self) -> f64 {
        self.knots[0].yaw
    }

    /// The heading at the end: the last knot's yaw (rad).
    #[must_use]
    pub fn final_yaw(&self) -> f64 {
        self.knots[self.knots.len() - 1].yaw
    }

    /// The turn since the start, `ψ(t) − ψ(t_0)` (rad).
    #[must_use]
    pub fn turn_at(&self, t: f64) -> f64 {
        self.yaw_at(t) - self.initial_yaw()
    }

    /// `R_z(ψ(t) − ψ(t_0))` applied to `v` (world axes): a vector fixed in the robot's frame
    /// at the start (e.g. a hip offset on world axes), turned with the heading to `t`. The
    /// identity, exactly, where the heading has not turned.
    #[must_use]
    pub fn turn_vector(&self, t: f64, v: &Vector3<f64>) -> Vector3<f64> {
        let turn = self.turn_at(t);
        if turn == 0.0 {
            *v
        } else {
            Rotation3::from_axis_angle(&Vector3::z_axis(), turn) * v
        }
    }

    /// Whether every knot has the same yaw: the heading never changes.
    #[must_use]
    pub fn is_constant(&self) -> bool {
        self.knots.iter().all(|k| k.yaw == self.initial_yaw())
    }
}

impl TryFrom<Vec<HeadingKnot>> for HeadingProfile {
    type Error = CentroidalError;
    fn try_from(knots: Vec<HeadingKnot>) -> Result<Self, Self::Error> {
        Self::new(knots)
    }
}

impl From<HeadingProfile> for Vec<HeadingKnot> {
    fn from(h: HeadingProfile) -> Self {
        h.knots
    }
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;

    fn knot(time: f64, yaw: f64) -> HeadingKnot {
        HeadingKnot { time, yaw }
    }

    #[test]
    fn the_heading_is_linear_between_knots_and_constant_outside() {
        let h = HeadingProfile::new(vec![knot(1.0, 0.5), knot(2.0, 1.5), knot(4.0, 0.5)]).unwrap();
        assert_eq!(h.yaw_at(0.0), 0.5);
        assert_eq!(h.yaw_at(1.0), 0.5);
        assert!((h.yaw_at(1.25) - 0.75).abs() < 1e-15);
        assert_eq!(h.yaw_at(2.0), 1.5);
        assert!((h.yaw_at(3.0) - 1.0).abs() < 1e-15);
        assert_eq!(h.yaw_at(9.0), 0.5);
        assert!((h.turn_at(3.0) - 0.5).abs() < 1e-15);
        assert!(!h.is_constant());
        assert!(HeadingProfile::constant(0.3).unwrap().is_constant());
    }

    #[test]
    fn a_vector_turns_with_the_heading() {
        let h = HeadingProfile::new(vec![
            knot(0.0, 0.2),
            knot(1.0, 0.2 + std::f64::consts::FRAC_PI_2),
        ])
        .unwrap();
        let v = Vector3::new(1.0, 0.0, 0.5);
        assert_eq!(h.turn_vector(0.0, &v), v);
        assert!((h.turn_vector(1.0, &v) - Vector3::new(0.0, 1.0, 0.5)).norm() < 1e-15);
    }

    #[test]
    fn bad_knots_are_refused() {
        assert!(matches!(
            HeadingProfile::new(Vec::new()),
            Err(CentroidalError::Empty { .. })
        ));
        assert!(matches!(
            HeadingProfile::new(vec![knot(0.0, f64::NAN)]),
            Err(CentroidalError::NonFinite { .. })
        ));
        assert!(matches!(
            HeadingProfile::new(vec![knot(1.0, 0.0), knot(1.0, 0.1)]),
            Err(CentroidalError::InvalidInterval { .. })
        ));
    }

    #[test]
    fn a_heading_round_trips_through_json_and_refuses_bad_json() {
        let h = HeadingProfile::new(vec![knot(0.0, 0.1), knot(0.4, 0.3)]).unwrap();
        let json = serde_json::to_string(&h).unwrap();
        assert_eq!(serde_json::from_str::<HeadingProfile>(&json).unwrap(), h);
        let bad = r#"[{"time":1.0,"yaw":0.0},{"time":0.5,"yaw":0.0}]"#;
        assert!(serde_json::from_str::<HeadingProfile>(bad).is_err());
    }
}
