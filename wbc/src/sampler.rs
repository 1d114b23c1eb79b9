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
//! sample (wrench included) at zero foot velocity. A time within `GRID_TOLERANCE` steps before a
//! sample counts as that sample, as in `TimeGrid::floor_index`. Feet are in the order of the
//! foot frames given at construction (the controller's order); plan effectors are matched by
//! name, and a foot the plan does not name is never in contact.
//!
//! [`SegmentSampler`](crate::SegmentSampler), the reference of a plan made online one step at a
//! time, is this table on a plan of two samples (`i = a`, `i + 1 = b`): both samplers call one
//! implementation of it.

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
    knots: Knots,
    contacts: FootContacts,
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
        let contacts = FootContacts::new(foot_names, contacts)?;
        let mut data = Data::new(model);
        let n = whole_body.len();
        let mut orientations = Vec::with_capacity(n);
        let nf = feet.len();
        let mut positions = vec![Vector3::zeros(); n * nf];
        for (i, q) in whole_body.positions().enumerate() {
            orientations.push(base_orientation(q));
            foot_positions(
                model,
                &mut data,
                feet,
                q,
                &mut positions[i * nf..(i + 1) * nf],
            )?;
        }
        let knots = Knots {
            t0: centroidal.t0(),
            dt: centroidal.dt(),
            states: centroidal.states().to_vec(),
            wrenches: centroidal.wrenches().to_vec(),
            orientations,
            positions,
            feet: feet.len(),
        };
        Ok(Self { knots, contacts })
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
        self.knots.t0
    }

    /// Time of the last sample (s).
    #[must_use]
    pub fn end_time(&self) -> f64 {
        self.knots.t0 + (self.knots.states.len() - 1) as f64 * self.knots.dt
    }

    /// The plan's grid step (s).
    #[must_use]
    pub fn dt(&self) -> f64 {
        self.knots.dt
    }

    /// The contact plan.
    #[must_use]
    pub fn contact_plan(&self) -> &ContactPlan {
        &self.contacts.plan
    }

    /// Number of feet of every sample.
    #[must_use]
    pub fn feet(&self) -> usize {
        self.knots.feet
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
        self.knots.empty_reference()
    }

    /// Writes the reference at `t` into `out` (the table of the [module docs](self)).
    /// Allocates nothing.
    ///
    /// # Errors
    /// [`WbcError::NonFinite`] if `t` is not finite; [`WbcError::DimensionMismatch`] if
    /// `out.feet` does not have one entry per foot (make it with
    /// [`empty_reference`](Self::empty_reference)).
    pub fn sample(&self, t: f64, out: &mut TrackingReference) -> Result<(), WbcError> {
        self.knots.sample(t, &self.contacts, out)
    }
}

/// The feet's contact flags from a contact plan: plan effectors matched to the feet by name.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct FootContacts {
    pub(crate) plan: ContactPlan,
    /// The plan effector of each foot (the controller's foot order), if the plan names it.
    effector: Vec<Option<usize>>,
}

impl FootContacts {
    /// The flags of `contacts` for the feet `foot_names`.
    ///
    /// # Errors
    /// [`WbcError::UnknownName`] if a plan effector is not a foot.
    pub(crate) fn new(foot_names: &[String], contacts: &ContactPlan) -> Result<Self, WbcError> {
        if let Some(name) = contacts
            .names()
            .find(|name| !foot_names.iter().any(|f| f == name))
        {
            return Err(WbcError::UnknownName {
                kind: "effector".to_owned(),
                name: name.to_owned(),
            });
        }
        let effector = foot_names
            .iter()
            .map(|f| contacts.effector_index(f).ok())
            .collect();
        Ok(Self {
            plan: contacts.clone(),
            effector,
        })
    }

    /// Whether foot `foot` is in contact at `t` (never, for a foot the plan does not name).
    fn in_contact(&self, foot: usize, t: f64) -> bool {
        self.effector[foot].is_some_and(|e| self.plan.is_in_contact(e, t))
    }
}

/// Plan samples on the uniform grid `t_i = t0 + i dt` as the table of the [module docs](self)
/// reads them: per sample the centroidal state, the wrench `W_i`, the base orientation and the
/// foot positions (world). At least one sample.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Knots {
    pub(crate) t0: f64,
    pub(crate) dt: f64,
    pub(crate) states: Vec<CentroidalState>,
    pub(crate) wrenches: Vec<Wrench>,
    pub(crate) orientations: Vec<UnitQuaternion<f64>>,
    /// `feet` positions per sample, sample-major.
    pub(crate) positions: Vec<Vector3<f64>>,
    pub(crate) feet: usize,
}

impl Knots {
    /// A reference with `feet` feet, its time `t0`.
    pub(crate) fn empty_reference(&self) -> TrackingReference {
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

    /// Writes the reference at `t` into `out`: the table of the [module docs](self), the one
    /// implementation of both samplers. Allocates nothing.
    ///
    /// # Errors
    /// [`WbcError::NonFinite`] (`t`), [`WbcError::DimensionMismatch`] (`out.feet`).
    pub(crate) fn sample(
        &self,
        t: f64,
        contacts: &FootContacts,
        out: &mut TrackingReference,
    ) -> Result<(), WbcError> {
        check_finite("sample time", &[t])?;
        check_dimension("reference feet", self.feet, out.feet.len())?;
        let (i, s, moving) = self.grid_position(t);
        let j = (i + 1).min(self.states.len() - 1);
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
            foot.in_contact = contacts.in_contact(f, t);
        }
        Ok(())
    }

    /// `(i, s, moving)`: `t` in the interval `[t_i, t_{i+1})` at fraction `s`, or a held end
    /// (`moving` false: sample 0 before the grid, the last sample from its time on). Snapped as
    /// `TimeGrid::floor_index` does: a time within `GRID_TOLERANCE` steps before a sample
    /// counts as that sample (`i·dt` rounds).
    fn grid_position(&self, t: f64) -> (usize, f64, bool) {
        let last = self.states.len() - 1;
        let u = (t - self.t0) / self.dt + GRID_TOLERANCE;
        if u < 0.0 {
            (0, 0.0, false)
        } else if u >= last as f64 {
            (last, 0.0, false)
        } else {
            let i = (u.floor() as usize).min(last - 1);
            (i, (u - GRID_TOLERANCE - i as f64).clamp(0.0, 1.0), true)
        }
    }
}

/// Writes the world positions of the frames `feet` at configuration `q` into `out` (one per
/// foot), by forward kinematics in `data`. Allocates nothing.
///
/// # Errors
/// [`WbcError::Model`] for a configuration or a frame the model rejects.
pub(crate) fn foot_positions(
    model: &Model,
    data: &mut Data,
    feet: &[FrameId],
    q: &[f64],
    out: &mut [Vector3<f64>],
) -> Result<(), WbcError> {
    let kin = forward_kinematics(model, data, q)?;
    for (&f, p) in feet.iter().zip(out.iter_mut()) {
        *p = kin.frame_placement(f)?.translation;
    }
    Ok(())
}
