//! The centroidal trajectory: centroidal states, wrenches and contact forces on a uniform grid.

use serde::{Deserialize, Serialize};

use crate::{CentroidalError, CentroidalState, ContactForces, TimeGrid, Wrench, check};

/// A centroidal trajectory on the grid `t_i = t0 + i·dt`, `i = 0..len`.
///
/// - `states[i]`: the centroidal state at `t_i` (world axes);
/// - `wrenches[i]`: the centroidal wrench at `t_i`, about the CoM on world axes, gravity
///   excluded (`W_i = [Σ_e F_{e,i}; Σ_e κ_{e,i}]`, the reference wrench of a whole-body
///   controller);
/// - `forces` (optional): the contact variables of step `i`, which drive the transition from
///   sample `i - 1` to sample `i` (semi-implicit Euler, see [`crate::dynamics`]); row 0 is the
///   contact state at `t0` and enters only the wrench and the constraint checks.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "CentroidalTrajectoryData")]
pub struct CentroidalTrajectory {
    t0: f64,
    dt: f64,
    states: Vec<CentroidalState>,
    wrenches: Vec<Wrench>,
    forces: Option<ContactForces>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct CentroidalTrajectoryData {
    t0: f64,
    dt: f64,
    states: Vec<CentroidalState>,
    wrenches: Vec<Wrench>,
    forces: Option<ContactForces>,
}

impl TryFrom<CentroidalTrajectoryData> for CentroidalTrajectory {
    type Error = CentroidalError;
    fn try_from(d: CentroidalTrajectoryData) -> Result<Self, Self::Error> {
        Self::new(d.t0, d.dt, d.states, d.wrenches, d.forces)
    }
}

crate::json::json_io!(CentroidalTrajectory, CentroidalTrajectoryData);

impl CentroidalTrajectory {
    /// A trajectory starting at `t0` (s) with step `dt` (s, positive); `states` non-empty,
    /// `wrenches` and the rows of `forces` (if any) as many as `states`.
    ///
    /// # Errors
    /// [`CentroidalError::NonFinite`], [`CentroidalError::OutOfRange`],
    /// [`CentroidalError::Empty`], [`CentroidalError::DimensionMismatch`].
    pub fn new(
        t0: f64,
        dt: f64,
        states: Vec<CentroidalState>,
        wrenches: Vec<Wrench>,
        forces: Option<ContactForces>,
    ) -> Result<Self, CentroidalError> {
        TimeGrid::new(t0, dt)?;
        if states.is_empty() {
            return Err(CentroidalError::Empty {
                what: "centroidal trajectory".to_owned(),
            });
        }
        check::length(states.len(), wrenches.len(), || "wrenches".to_owned())?;
        if let Some(f) = &forces {
            check::length(states.len(), f.len(), || "contact forces".to_owned())?;
        }
        if let Some(i) = states.iter().position(|s| !s.is_finite()) {
            return Err(CentroidalError::NonFinite {
                what: "centroidal states".to_owned(),
                index: i,
            });
        }
        if let Some(i) = wrenches.iter().position(|w| !w.is_finite()) {
            return Err(CentroidalError::NonFinite {
                what: "wrenches".to_owned(),
                index: i,
            });
        }
        Ok(Self {
            t0,
            dt,
            states,
            wrenches,
            forces,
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

    /// Time of sample `i` (s).
    #[must_use]
    pub fn time(&self, i: usize) -> f64 {
        self.t0 + i as f64 * self.dt
    }

    /// Number of samples (at least 1).
    #[must_use]
    pub fn len(&self) -> usize {
        self.states.len()
    }

    /// Always `false`: a trajectory has at least one sample.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.states.is_empty()
    }

    /// Duration `(len - 1)·dt` (s).
    #[must_use]
    pub fn duration(&self) -> f64 {
        (self.states.len().saturating_sub(1)) as f64 * self.dt
    }

    /// The states.
    #[must_use]
    pub fn states(&self) -> &[CentroidalState] {
        &self.states
    }

    /// The wrenches.
    #[must_use]
    pub fn wrenches(&self) -> &[Wrench] {
        &self.wrenches
    }

    /// The contact forces, if the trajectory has them.
    #[must_use]
    pub fn forces(&self) -> Option<&ContactForces> {
        self.forces.as_ref()
    }

    /// The parts `(t0, dt, states, wrenches, forces)`, e.g. to edit and rebuild.
    #[must_use]
    pub fn into_parts(
        self,
    ) -> (
        f64,
        f64,
        Vec<CentroidalState>,
        Vec<Wrench>,
        Option<ContactForces>,
    ) {
        (self.t0, self.dt, self.states, self.wrenches, self.forces)
    }
}
