//! The whole-body trajectory: generalized positions and velocities on a uniform grid.

use serde::{Deserialize, Serialize};

use crate::{CentroidalError, TimeGrid, check};

/// Generalized positions `q_i` and velocities `v_i` at `t_i = t0 + i·dt`.
///
/// Rows follow Pinocchio's free-flyer layout: `q = [x, y, z, qx, qy, qz, qw, joints…]` (nq
/// entries) and `v = [base linear velocity (base frame), base angular velocity (base frame),
/// joint rates…]` (nv entries). This type does not know the robot: it checks sizes and
/// finiteness only.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "WholeBodyTrajectoryData")]
pub struct WholeBodyTrajectory {
    t0: f64,
    dt: f64,
    nq: usize,
    nv: usize,
    q: Vec<Vec<f64>>,
    v: Vec<Vec<f64>>,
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

crate::json::json_io!(WholeBodyTrajectory, WholeBodyTrajectoryData);

impl WholeBodyTrajectory {
    /// A trajectory of `q.len() == v.len() >= 1` samples, rows of `nq` and `nv` finite values.
    ///
    /// # Errors
    /// [`CentroidalError::NonFinite`], [`CentroidalError::NonPositiveTimeStep`],
    /// [`CentroidalError::Empty`], [`CentroidalError::LengthMismatch`].
    pub fn new(
        t0: f64,
        dt: f64,
        nq: usize,
        nv: usize,
        q: Vec<Vec<f64>>,
        v: Vec<Vec<f64>>,
    ) -> Result<Self, CentroidalError> {
        TimeGrid::new(t0, dt)?;
        if q.is_empty() {
            return Err(CentroidalError::Empty {
                what: "whole-body trajectory".to_owned(),
            });
        }
        check::length(q.len(), v.len(), || "velocity rows".to_owned())?;
        for (i, (qi, vi)) in q.iter().zip(&v).enumerate() {
            check::length(nq, qi.len(), || format!("q row {i}"))?;
            check::length(nv, vi.len(), || format!("v row {i}"))?;
            check::finite_slice(qi, || format!("q row {i}"))?;
            check::finite_slice(vi, || format!("v row {i}"))?;
        }
        Ok(Self {
            t0,
            dt,
            nq,
            nv,
            q,
            v,
        })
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
        self.q.len()
    }

    /// Always `false`: a trajectory has at least one sample.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.q.is_empty()
    }

    /// `q_i`, if `i < len`.
    #[must_use]
    pub fn q(&self, i: usize) -> Option<&[f64]> {
        self.q.get(i).map(Vec::as_slice)
    }

    /// `v_i`, if `i < len`.
    #[must_use]
    pub fn v(&self, i: usize) -> Option<&[f64]> {
        self.v.get(i).map(Vec::as_slice)
    }

    /// All position rows.
    #[must_use]
    pub fn positions(&self) -> &[Vec<f64>] {
        &self.q
    }

    /// All velocity rows.
    #[must_use]
    pub fn velocities(&self) -> &[Vec<f64>] {
        &self.v
    }
}
