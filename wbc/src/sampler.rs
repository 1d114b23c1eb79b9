//! The reference at the control rate: a [`TrackingReference`] at any time `t` from a plan on the
//! planning grid (100 Hz), for the 1 kHz controller.
//!
//! Both planners (the optimizer and the learned planner) produce a [`CentroidalTrajectory`], a
//! [`WholeBodyTrajectory`] on the same grid and a [`ContactPlan`]; [`PlanSampler`] serves
//! either. At construction it evaluates, per grid sample `i`, the base orientation of `q_i` and
//! the foot positions `FK(q_i)`; [`PlanSampler::sample`] then interpolates on the interval
//! `[t_i, t_{i+1})`, `s = (t − t_i)/dt`, without allocating:
//!
//! | field | value at `t` |
//! |---|---|
//! | CoM, `l`, `k` | linear: `(1 − s) x_i + s x_{i+1}` |
//! | wrench | `W_{i+1}`: the wrench that drives the plan's momentum across `[t_i, t_{i+1}]` (semi-implicit dynamics of eq. 2c, see `CentroidalTrajectory`) |
//! | base orientation | slerp of the orientations of `q_i`, `q_{i+1}` (shorter arc) |
//! | foot position | linear between `FK(q_i)` and `FK(q_{i+1})` |
//! | foot velocity | `(FK(q_{i+1}) − FK(q_i)) / dt`, consistent with the positions (the rows of `v` are not used: their timing convention is the planner's) |
//! | contact flag | the contact plan's at `t` (phases are half-open, `[start, end)`) |
//!
//! Before the first sample the reference is sample 0; from the last sample on it holds the last
//! sample (wrench included) at zero foot velocity. Feet are in the order of the foot frames
//! given at construction (the controller's order); plan effectors are matched by name, and a
//! foot the plan does not name is never in contact.

use centroidal_dynamics::validate::{check_dimension, check_finite};
use centroidal_dynamics::{
    CentroidalState, CentroidalTrajectory, ContactPlan, FootReference, GRID_TOLERANCE,
    TrackingReference, WholeBodyTrajectory, Wrench,
};
use nalgebra::{UnitQuaternion, Vector3};
use solo12_model::{Data, FrameId, Model, forward_kinematics};

use crate::controller::{WholeBodyController, base_orientation};
use crate::error::WbcError;

/// A plan resampled at any time (see the [module docs](self)).
#[derive(Clone, Debug, PartialEq)]
pub struct PlanSampler {
    t0: f64,
    dt: f64,
    states: Vec<CentroidalState>,
    wrenches: Vec<Wrench>,
    orientations: Vec<UnitQuaternion<f64>>,
    /// `feet` positions per sample, sample-major.
    positions: Vec<Vector3<f64>>,
    feet: usize,
    plan: ContactPlan,
    effector: Vec<Option<usize>>,
}

impl PlanSampler {
    /// A sampler of the plan `(centroidal, whole_body, contacts)` for the feet `feet` of
    /// `model`, named `foot_names` (matched against the plan's effectors).
    ///
    /// # Errors
    /// [`WbcError::GridMismatch`] if the two trajectories differ in `t0`, `dt` (beyond 1e-9 s)
    /// or length; [`WbcError::DimensionMismatch`] if the whole-body rows do not fit the model
    /// or `foot_names` does not match `feet`; [`WbcError::UnknownName`] if a plan effector
    /// is not a foot; [`WbcError::Model`] for a frame or configuration the model rejects.
    pub fn new(
        model: &Model,
        feet: &[FrameId],
        foot_names: &[String],
        centroidal: &CentroidalTrajectory,
        whole_body: &WholeBodyTrajectory,
        contacts: &ContactPlan,
    ) -> Result<Self, WbcError> {
        if (centroidal.t0() - whole_body.t0()).abs() > 1e-9
            || (centroidal.dt() - whole_body.dt()).abs() > 1e-9
            || centroidal.len() != whole_body.len()
        {
            return Err(WbcError::GridMismatch {
                centroidal_t0: centroidal.t0(),
                centroidal_dt: centroidal.dt(),
                centroidal_len: centroidal.len(),
                whole_body_t0: whole_body.t0(),
                whole_body_dt: whole_body.dt(),
                whole_body_len: whole_body.len(),
            });
        }
        check_dimension("whole-body nq", model.nq(), whole_body.nq())?;
        check_dimension("whole-body nv", model.nv(), whole_body.nv())?;
        check_dimension("foot names", feet.len(), foot_names.len())?;
        for name in contacts.names() {
            if !foot_names.iter().any(|f| f == name) {
                return Err(WbcError::UnknownName {
                    kind: "effector".to_owned(),
                    name: name.to_owned(),
                });
            }
        }
        let effector = foot_names
            .iter()
            .map(|f| contacts.effector_index(f).ok())
            .collect();
        let mut data = Data::new(model);
        let n = whole_body.len();
        let mut orientations = Vec::with_capacity(n);
        let mut positions = Vec::with_capacity(n * feet.len());
        for q in whole_body.positions() {
            orientations.push(base_orientation(q));
            let kin = forward_kinematics(model, &mut data, q)?;
            for &f in feet {
                positions.push(kin.frame_placement(f)?.translation);
            }
        }
        Ok(Self {
            t0: centroidal.t0(),
            dt: centroidal.dt(),
            states: centroidal.states().to_vec(),
            wrenches: centroidal.wrenches().to_vec(),
            orientations,
            positions,
            feet: feet.len(),
            plan: contacts.clone(),
            effector,
        })
    }

    /// A sampler for `controller`'s model and feet.
    ///
    /// # Errors
    /// As [`new`](Self::new).
    pub fn for_controller(
        controller: &WholeBodyController,
        centroidal: &CentroidalTrajectory,
        whole_body: &WholeBodyTrajectory,
        contacts: &ContactPlan,
    ) -> Result<Self, WbcError> {
        Self::new(
            controller.model(),
            controller.feet(),
            controller.foot_names(),
            centroidal,
            whole_body,
            contacts,
        )
    }

    /// Time of the first sample (s).
    #[must_use]
    pub fn start_time(&self) -> f64 {
        self.t0
    }

    /// Time of the last sample (s).
    #[must_use]
    pub fn end_time(&self) -> f64 {
        self.t0 + (self.states.len() - 1) as f64 * self.dt
    }

    /// The plan's grid step (s).
    #[must_use]
    pub fn dt(&self) -> f64 {
        self.dt
    }

    /// The contact plan.
    #[must_use]
    pub fn contact_plan(&self) -> &ContactPlan {
        &self.plan
    }

    /// Number of feet of every sample.
    #[must_use]
    pub fn feet(&self) -> usize {
        self.feet
    }

    /// The reference at `t`, allocated (see [`sample`](Self::sample) for the loop).
    ///
    /// # Errors
    /// As [`sample`](Self::sample).
    pub fn reference(&self, t: f64) -> Result<TrackingReference, WbcError> {
        let mut out = self.empty_reference();
        self.sample(t, &mut out)?;
        Ok(out)
    }

    /// A reference with the right number of feet, to be filled by [`sample`](Self::sample).
    #[must_use]
    pub fn empty_reference(&self) -> TrackingReference {
        TrackingReference {
            time: self.t0,
            com: Vector3::zeros(),
            linear_momentum: Vector3::zeros(),
            angular_momentum: Vector3::zeros(),
            base_orientation: UnitQuaternion::identity(),
            wrench: Wrench::zero(),
            feet: vec![
                FootReference {
                    position: Vector3::zeros(),
                    velocity: Vector3::zeros(),
                    in_contact: false,
                };
                self.feet
            ],
        }
    }

    /// Writes the reference at `t` into `out`. Allocates nothing.
    ///
    /// # Errors
    /// [`WbcError::NonFinite`] if `t` is not finite; [`WbcError::DimensionMismatch`] if
    /// `out.feet` does not have one entry per foot (make it with
    /// [`empty_reference`](Self::empty_reference)).
    pub fn sample(&self, t: f64, out: &mut TrackingReference) -> Result<(), WbcError> {
        check_finite("sample time", &[t])?;
        check_dimension("reference feet", self.feet, out.feet.len())?;
        let last = self.states.len() - 1;
        // Grid position, snapped as `TimeGrid::floor_index` does: a time within
        // `GRID_TOLERANCE` steps before a sample counts as that sample (`i·dt` rounds).
        let u = (t - self.t0) / self.dt + GRID_TOLERANCE;
        // (i, s, moving): interval [t_i, t_{i+1}) at fraction s; `moving` false at the ends.
        let (i, s, moving) = if u < 0.0 {
            (0, 0.0, false)
        } else if u >= last as f64 {
            (last, 0.0, false)
        } else {
            let i = (u.floor() as usize).min(last - 1);
            (i, (u - GRID_TOLERANCE - i as f64).clamp(0.0, 1.0), true)
        };
        let j = (i + 1).min(last);
        let (a, b) = (&self.states[i], &self.states[j]);
        out.time = t;
        out.com = a.com.lerp(&b.com, s);
        out.linear_momentum = a.linear_momentum.lerp(&b.linear_momentum, s);
        out.angular_momentum = a.angular_momentum.lerp(&b.angular_momentum, s);
        out.wrench = if moving {
            self.wrenches[j]
        } else {
            self.wrenches[i]
        };
        let (qa, mut qb) = (self.orientations[i], self.orientations[j]);
        if qa.coords.dot(&qb.coords) < 0.0 {
            qb = UnitQuaternion::new_unchecked(-qb.into_inner());
        }
        out.base_orientation = qa.try_slerp(&qb, s, 1e-12).unwrap_or(qa);
        for (f, foot) in out.feet.iter_mut().enumerate() {
            let pa = self.positions[i * self.feet + f];
            let pb = self.positions[j * self.feet + f];
            foot.position = pa.lerp(&pb, s);
            foot.velocity = if moving {
                (pb - pa) / self.dt
            } else {
                Vector3::zeros()
            };
            foot.in_contact = self.effector[f].is_some_and(|e| self.plan.is_in_contact(e, t));
        }
        Ok(())
    }
}
