//! The reference of a plan made online, one planning step at a time: [`SegmentSampler`].
//!
//! A planner run inside the control loop (the learned planner, every `dt` = 10 ms) gives the
//! next sample `b` of its plan, at `t_a + dt`, from the last one `a` at `t_a`; the controller
//! needs the reference at every 1 kHz tick in between. [`SegmentSampler`] is the table of
//! [`PlanSampler`](crate::PlanSampler) (see the [`sampler`](crate::sampler) module docs) on the
//! two-sample plan `(a, b)`: the same implementation, so a segment made of samples `i`, `i + 1`
//! of a plan gives, on `[t_i, t_{i+1})`, what `PlanSampler` gives on that plan.
//!
//! | `t` | reference |
//! |---|---|
//! | `t < t_a` | sample `a` at zero foot velocity, the segment's wrench |
//! | `t_a ≤ t < t_a + dt` | the interpolation of the table, `s = (t − t_a)/dt`, wrench `W_b` |
//! | `t ≥ t_a + dt` | sample `b` at zero foot velocity, wrench `W_b` |
//!
//! A time within `GRID_TOLERANCE` steps before `t_a` or `t_a + dt` counts as that sample. The
//! contact flags come from the contact plan given at construction, at `t`: only its phase
//! timing matters, so footholds moved online (`ContactPlan::move_contact`) change nothing here
//! (the foot positions are `FK(q_a)`, `FK(q_b)` of the planner's configurations).

use centroidal_dynamics::validate::{check_dimension, check_finite, check_positive};
use centroidal_dynamics::{CentroidalState, ContactPlan, TrackingReference, Wrench};
use nalgebra::{UnitQuaternion, Vector3};
use solo12_model::{Data, FrameId, Model};

use crate::controller::{WholeBodyController, base_orientation};
use crate::error::WbcError;
use crate::sampler::{FootContacts, Knots, foot_positions};

/// The controller's reference between two consecutive samples of a plan made online (one
/// planning step of `dt` at a time): the interpolation of [`PlanSampler`](crate::PlanSampler)
/// on the one segment `[t_a, t_a + dt]` (see the [module docs](self)). Allocation-free after
/// construction.
#[derive(Clone, Debug)]
pub struct SegmentSampler {
    model: Model,
    data: Data,
    feet: Vec<FrameId>,
    contacts: FootContacts,
    /// The two samples `a` (at `t_a`) and `b` (at `t_a + dt`).
    knots: Knots,
    /// `FK(q_a)`, `FK(q_b)` of the segment being set, swapped into `knots` once both succeed.
    staging: Vec<Vector3<f64>>,
    /// Whether a segment has been set.
    is_set: bool,
}

impl SegmentSampler {
    /// A sampler for `controller`'s model and feet, with the contact flags of `contacts`
    /// (plan effectors matched to the feet by name) and segments of `dt` seconds. It holds no
    /// segment until [`set_segment`](Self::set_segment).
    ///
    /// # Errors
    /// [`WbcError::NonFinite`], [`WbcError::OutOfRange`] if `dt` is not a finite positive
    /// time; [`WbcError::UnknownName`] if a plan effector is not a foot of the controller.
    pub fn new(
        controller: &WholeBodyController,
        contacts: &ContactPlan,
        dt: f64,
    ) -> Result<Self, WbcError> {
        check_positive("segment dt", dt)?;
        let model = controller.model().clone();
        let feet = controller.feet().to_vec();
        let contacts = FootContacts::new(controller.foot_names(), contacts)?;
        let rest = CentroidalState::at_rest(Vector3::zeros());
        let knots = Knots {
            t0: 0.0,
            dt,
            states: vec![rest; 2],
            wrenches: vec![Wrench::zero(); 2],
            orientations: vec![UnitQuaternion::identity(); 2],
            positions: vec![Vector3::zeros(); 2 * feet.len()],
            feet: feet.len(),
        };
        Ok(Self {
            data: Data::new(&model),
            model,
            staging: knots.positions.clone(),
            feet,
            contacts,
            knots,
            is_set: false,
        })
    }

    /// Sets the segment from sample `a` (time `t_a`, configuration `q_a`, centroidal state `a`)
    /// to sample `b` (`q_b`, `b`) at `t_a + dt`, driven by `wrench` (the wrench of sample `b`,
    /// as `PlanSampler`'s `W_{i+1}`). Evaluates the foot positions `FK(q_a)`, `FK(q_b)` (world)
    /// with the sampler's own workspace and the base orientations from the quaternions of
    /// `q_a`, `q_b`. Allocates nothing. On an error the sampler is unchanged.
    ///
    /// # Errors
    /// [`WbcError::DimensionMismatch`] if `q_a` or `q_b` does not have the model's `nq`;
    /// [`WbcError::NonFinite`] if `t_a`, `q_a`, `a`, `q_b`, `b` or `wrench` holds a NaN or an
    /// infinity (a state's index: `com` 0–2, `linear_momentum` 3–5, `angular_momentum` 6–8; a
    /// wrench's: force 0–2, moment 3–5); [`WbcError::Model`] for a configuration the model
    /// rejects (a degenerate quaternion, a base beyond the model's range).
    pub fn set_segment(
        &mut self,
        t_a: f64,
        q_a: &[f64],
        a: &CentroidalState,
        q_b: &[f64],
        b: &CentroidalState,
        wrench: &Wrench,
    ) -> Result<(), WbcError> {
        let nq = self.model.nq();
        check_dimension("q_a", nq, q_a.len())?;
        check_dimension("q_b", nq, q_b.len())?;
        check_finite("t_a", &[t_a])?;
        check_finite("q_a", q_a)?;
        check_finite("state a", &state_values(a))?;
        check_finite("q_b", q_b)?;
        check_finite("state b", &state_values(b))?;
        check_finite("wrench", &wrench_values(wrench))?;
        let nf = self.feet.len();
        let (fk_a, fk_b) = self.staging.split_at_mut(nf);
        foot_positions(&self.model, &mut self.data, &self.feet, q_a, fk_a)?;
        foot_positions(&self.model, &mut self.data, &self.feet, q_b, fk_b)?;
        std::mem::swap(&mut self.knots.positions, &mut self.staging);
        let knots = &mut self.knots;
        knots.t0 = t_a;
        knots.states.copy_from_slice(&[*a, *b]);
        knots.wrenches.copy_from_slice(&[*wrench, *wrench]);
        knots
            .orientations
            .copy_from_slice(&[base_orientation(q_a), base_orientation(q_b)]);
        self.is_set = true;
        Ok(())
    }

    /// A reference with the right number of feet (the controller's), to be filled by
    /// [`sample`](Self::sample).
    #[must_use]
    pub fn empty_reference(&self) -> TrackingReference {
        self.knots.empty_reference()
    }

    /// Writes the reference at `t` into `out`: the table of the [module docs](self), `t`
    /// clamped to the segment (`out.time` is `t`). Allocates nothing.
    ///
    /// # Errors
    /// [`WbcError::NoSegment`] before the first [`set_segment`](Self::set_segment);
    /// [`WbcError::NonFinite`] if `t` is not finite; [`WbcError::DimensionMismatch`] if
    /// `out.feet` does not have one entry per foot (make it with
    /// [`empty_reference`](Self::empty_reference)).
    pub fn sample(&self, t: f64, out: &mut TrackingReference) -> Result<(), WbcError> {
        if !self.is_set {
            return Err(WbcError::NoSegment);
        }
        self.knots.sample(t, &self.contacts, out)
    }

    /// Time `t_a` of the segment's first sample (s; 0 before the first segment).
    #[must_use]
    pub fn start_time(&self) -> f64 {
        self.knots.t0
    }

    /// Time `t_a + dt` of the segment's last sample (s).
    #[must_use]
    pub fn end_time(&self) -> f64 {
        self.knots.t0 + self.knots.dt
    }

    /// The segment's duration `dt` (s).
    #[must_use]
    pub fn dt(&self) -> f64 {
        self.knots.dt
    }

    /// Whether a segment has been set (sampling needs one).
    #[must_use]
    pub fn has_segment(&self) -> bool {
        self.is_set
    }

    /// The contact plan of the contact flags.
    #[must_use]
    pub fn contact_plan(&self) -> &ContactPlan {
        &self.contacts.plan
    }

    /// Number of feet of the reference.
    #[must_use]
    pub fn feet(&self) -> usize {
        self.feet.len()
    }
}

/// A centroidal state's values in the order of its error indices: `com`, `l`, `k`.
fn state_values(s: &CentroidalState) -> [f64; 9] {
    let (x, l, k) = (&s.com, &s.linear_momentum, &s.angular_momentum);
    [x.x, x.y, x.z, l.x, l.y, l.z, k.x, k.y, k.z]
}

/// A wrench's values in the order of its error indices: force, moment.
fn wrench_values(w: &Wrench) -> [f64; 6] {
    let (f, m) = (&w.force, &w.moment);
    [f.x, f.y, f.z, m.x, m.y, m.z]
}
