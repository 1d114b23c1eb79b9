//! The whole-body trajectory: generalized positions and velocities on a uniform grid.

use serde::ser::{SerializeSeq, SerializeStruct};
use serde::{Deserialize, Serialize, Serializer};

use crate::{CentroidalError, TimeGrid, check};

/// Generalized positions `q_i` and velocities `v_i` at `t_i = t0 + i·dt`.
///
/// Rows follow Pinocchio's free-flyer layout: `q = [x, y, z, qx, qy, qz, qw, joints…]` (nq
/// entries) and `v = [base linear velocity (base frame), base angular velocity (base frame),
/// joint rates…]` (nv entries). This type does not know the robot: it checks sizes and
/// finiteness only.
///
/// The rows are stored one after the other in one buffer per quantity (a planner writes a
/// plan of a thousand samples with two allocations, not two thousand); the JSON form keeps
/// one array per row.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(try_from = "WholeBodyTrajectoryData")]
pub struct WholeBodyTrajectory {
    t0: f64,
    dt: f64,
    nq: usize,
    nv: usize,
    len: usize,
    q: Vec<f64>,
    v: Vec<f64>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct WholeBodyTrajectoryData {
    t0: f64,
    dt: f64,
    nq: usize,
    nv: usize,
    q: Vec<Vec<f64>>,
    v: Vec<Vec<f64>>,
}

impl TryFrom<WholeBodyTrajectoryData> for WholeBodyTrajectory {
    type Error = CentroidalError;
    fn try_from(d: WholeBodyTrajectoryData) -> Result<Self, Self::Error> {
        Self::new(d.t0, d.dt, d.nq, d.nv, d.q, d.v)
    }
}

/// The `len` rows of `width` values that `data` holds end to end.
fn rows(
    data: &[f64],
    width: usize,
    len: usize,
) -> impl ExactSizeIterator<Item = &[f64]> + DoubleEndedIterator + Clone {
    (0..len).map(move |i| &data[i * width..(i + 1) * width])
}

/// Rows serialized as a sequence of arrays.
struct Rows<I>(I);

impl<'a, I: ExactSizeIterator<Item = &'a [f64]> + Clone> Serialize for Rows<I> {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        let mut seq = serializer.serialize_seq(Some(self.0.len()))?;
        for row in self.0.clone() {
            seq.serialize_element(row)?;
        }
        seq.end()
    }
}

impl Serialize for WholeBodyTrajectory {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        let mut st = serializer.serialize_struct("WholeBodyTrajectory", 6)?;
        st.serialize_field("t0", &self.t0)?;
        st.serialize_field("dt", &self.dt)?;
        st.serialize_field("nq", &self.nq)?;
        st.serialize_field("nv", &self.nv)?;
        st.serialize_field("q", &Rows(self.positions()))?;
        st.serialize_field("v", &Rows(self.velocities()))?;
        st.end()
    }
}

crate::json::json_io!(WholeBodyTrajectory, WholeBodyTrajectoryData);

impl WholeBodyTrajectory {
    /// A trajectory of `q.len() == v.len() >= 1` samples, rows of `nq >= 1` and `nv` finite
    /// values.
    ///
    /// # Errors
    /// [`CentroidalError::NonFinite`], [`CentroidalError::OutOfRange`],
    /// [`CentroidalError::Empty`] (also for `nq = 0`), [`CentroidalError::DimensionMismatch`].
    pub fn new(
        t0: f64,
        dt: f64,
        nq: usize,
        nv: usize,
        q: Vec<Vec<f64>>,
        v: Vec<Vec<f64>>,
    ) -> Result<Self, CentroidalError> {
        check::length(q.len(), v.len(), || "velocity rows".to_owned())?;
        for (i, (qi, vi)) in q.iter().zip(&v).enumerate() {
            check::length(nq, qi.len(), || format!("q row {i}"))?;
            check::length(nv, vi.len(), || format!("v row {i}"))?;
        }
        Self::from_flat(t0, dt, nq, nv, q.concat(), v.concat())
    }

    /// A trajectory from its rows laid end to end: `q` holds `len` rows of `nq >= 1` values
    /// and `v` as many rows of `nv`, all finite, `len >= 1`.
    ///
    /// # Errors
    /// As [`WholeBodyTrajectory::new`].
    pub fn from_flat(
        t0: f64,
        dt: f64,
        nq: usize,
        nv: usize,
        q: Vec<f64>,
        v: Vec<f64>,
    ) -> Result<Self, CentroidalError> {
        TimeGrid::new(t0, dt)?;
        let len = q.len().checked_div(nq).unwrap_or(0);
        if len == 0 {
            return Err(CentroidalError::Empty {
                what: "whole-body trajectory (no position row of nq ≥ 1 entries)".to_owned(),
            });
        }
        check::length(len * nq, q.len(), || "positions (samples × nq)".to_owned())?;
        check::length(len * nv, v.len(), || "velocities (samples × nv)".to_owned())?;
        let this = Self {
            t0,
            dt,
            nq,
            nv,
            len,
            q,
            v,
        };
        for (i, (qi, vi)) in this.positions().zip(this.velocities()).enumerate() {
            check::finite_slice(qi, || format!("q row {i}"))?;
            check::finite_slice(vi, || format!("v row {i}"))?;
        }
        Ok(this)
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

    /// The time grid.
    #[must_use]
    pub fn grid(&self) -> TimeGrid {
        TimeGrid::from_valid(self.t0, self.dt)
    }

    /// Number of generalized positions.
    #[must_use]
    pub fn nq(&self) -> usize {
        self.nq
    }

    /// Number of generalized velocities.
    #[must_use]
    pub fn nv(&self) -> usize {
        self.nv
    }

    /// Number of samples (at least 1).
    #[must_use]
    pub fn len(&self) -> usize {
        self.len
    }

    /// Always `false`: a trajectory has at least one sample.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// `q_i`, if `i < len`.
    #[must_use]
    pub fn q(&self, i: usize) -> Option<&[f64]> {
        self.positions().nth(i)
    }

    /// `v_i`, if `i < len`.
    #[must_use]
    pub fn v(&self, i: usize) -> Option<&[f64]> {
        self.velocities().nth(i)
    }

    /// All position rows, in order.
    pub fn positions(&self) -> impl ExactSizeIterator<Item = &[f64]> + DoubleEndedIterator + Clone {
        rows(&self.q, self.nq, self.len)
    }

    /// All velocity rows, in order.
    pub fn velocities(
        &self,
    ) -> impl ExactSizeIterator<Item = &[f64]> + DoubleEndedIterator + Clone {
        rows(&self.v, self.nv, self.len)
    }

    /// The position rows end to end (`len · nq` values).
    #[must_use]
    pub fn positions_flat(&self) -> &[f64] {
        &self.q
    }

    /// The velocity rows end to end (`len · nv` values).
    #[must_use]
    pub fn velocities_flat(&self) -> &[f64] {
        &self.v
    }
}
