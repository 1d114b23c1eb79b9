//! The learned planner as the tracking loop's reference source: every planning period it
//! replans the next step from the measured state, and the controller tracks the segment
//! between the state it started from and the state it reached.
//!
//! At each planning instant `t_i` (every `dt` = 10 ms, on the tick that reaches it), with the
//! measured state `(q̂, v̂)`:
//!
//! 1. the network's history takes `(q̂, v̂)` as its newest state
//!    ([`LearnedPlanner::observe`]);
//! 2. the kinematics step starts from the blend of the planner's own state `(q_p, v_p)` and
//!    the measured one, `q_s = q_p ⊕ α (q̂ ⊖ q_p)`, `v_s = v_p + β (v̂ − v_p)`
//!    ([`OnlineSettings::blend`] α, [`OnlineSettings::velocity_blend`] β; 1 starts from the
//!    measured state);
//! 3. the upcoming foothold of every foot in swing moves by the capture-point rule
//!    ([`crate::online::footholds`]) from the measured CoM velocity against the nominal
//!    one, in the planner's contact features and the IK's swing (the controller's segment
//!    reads only the plan's timing; [`OnlinePlanner::contacts`] reports the moved plan);
//! 4. the network predicts and the IK steps from `(q_s, v_s)` to `(q_{i+1}, v_{i+1})`;
//! 5. the reference until `t_{i+1}` is the segment from `(q_s, v_s)` to
//!    `(q_{i+1}, v_{i+1})` ([`wbc::SegmentSampler`]) with their centroidal states and the
//!    wrench that moves one to the other ([`CentroidalModel::wrench_between`]): the realized
//!    reference of the offline plans, one segment at a time.
//!
//! After the last step the reference holds the last state. Everything is allocated at
//! construction: a planning step allocates nothing.

use std::time::Instant;

use centroidal_dynamics::validate::check_dimension;
use centroidal_dynamics::{
    CentroidalModel, CentroidalTrajectory, ContactPlan, GRID_TOLERANCE, TrackingReference,
};
use centroidal_net::LearnedPlanner;
use diff_ik::PlanStepper;
use nalgebra::Vector3;
use solo12_model::{Model, quaternion_to_rpy};
use wbc::{ReferenceSource, SegmentSampler, WbcError};

use crate::online::cpu_clock::thread_cpu_seconds;
use crate::online::footholds::{ComMotion, Foothold, FootholdRule};

/// How the online planner uses the measured state.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct OnlineSettings {
    /// The blend α of the kinematics' start configuration between the planner's own (0) and
    /// the measured one (1).
    pub blend: f64,
    /// The blend of the kinematics' start velocity, likewise.
    pub velocity_blend: f64,
    /// Whether the network's history takes the measured states (else the planner's own).
    pub measured_history: bool,
    /// The foothold rule; `None` keeps the contact plan's footholds.
    pub footholds: Option<FootholdRule>,
}

/// Per planning step, what a run records (allocated once for the whole horizon).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct StepRecord {
    /// Wall time of each planning step (s): measurement, footholds, prediction, IK, segment.
    pub seconds: Vec<f64>,
    /// The planning thread's CPU time of each step (s), where the platform has a thread clock
    /// ([`thread_cpu_seconds`]; else empty): the step's wall time less the time the thread
    /// was preempted.
    pub cpu_seconds: Vec<f64>,
    /// Moves of a foothold by more than 0.1 mm (a swinging foot's foothold moves at every
    /// planning step its capture-point offset changes).
    pub footholds_moved: usize,
    /// Planning steps and feet for which the rule found no reachable and holdable foothold
    /// (the plan's is then used).
    pub footholds_infeasible: usize,
}

/// The learned planner replanning from the measured state (see the [module docs](self)).
pub struct OnlinePlanner {
    planner: LearnedPlanner<f32>,
    stepper: PlanStepper,
    segment: SegmentSampler,
    model: Model,
    dynamics: CentroidalModel,
    /// The contact plan as given (the nominal footholds the rule moves from).
    planned: ContactPlan,
    /// The contact plan with the moved footholds.
    contacts: ContactPlan,
    nominal: CentroidalTrajectory,
    /// Per plan effector, its hip's offset from the CoM (robot frame).
    hips: Vec<Vector3<f64>>,
    settings: OnlineSettings,
    /// Buffers of the blended start state and of a tangent vector.
    q_start: Vec<f64>,
    v_start: Vec<f64>,
    tangent: Vec<f64>,
    next_step_time: f64,
    record: StepRecord,
}

/// The loop's error for a planner's or kinematics' failure.
fn source_error(e: impl std::error::Error + Send + Sync + 'static) -> WbcError {
    WbcError::ReferenceSource(Box::new(e))
}

impl OnlinePlanner {
    /// An online planner of `planner` (reset to the motion's start) and `stepper` (the IK on
    /// the motion's contact plan `contacts`), serving `segment`'s reference; `nominal` is the
    /// nominal centroidal motion on the planner's grid (the foothold rule's nominal velocity),
    /// `hips` the hip offsets per plan effector.
    ///
    /// # Errors
    /// [`WbcError::DimensionMismatch`] if `hips` does not have one entry per effector or
    /// `nominal` one sample per planning instant; [`WbcError::OutOfRange`] if the segment's or
    /// the nominal plan's step is not the planner's; [`WbcError::Centroidal`] for a
    /// non-positive mass.
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        planner: LearnedPlanner<f32>,
        stepper: PlanStepper,
        segment: SegmentSampler,
        contacts: ContactPlan,
        nominal: CentroidalTrajectory,
        hips: Vec<Vector3<f64>>,
        settings: OnlineSettings,
    ) -> Result<Self, WbcError> {
        centroidal_dynamics::validate::check_dimension("hip offsets", contacts.len(), hips.len())?;
        let encoder = planner.encoder();
        check_dimension(
            "nominal plan's samples",
            encoder.n_steps() + 1,
            nominal.len(),
        )?;
        if (segment.dt() - encoder.dt()).abs() > 1e-12
            || (nominal.dt() - encoder.dt()).abs() > 1e-12
        {
            return Err(WbcError::OutOfRange {
                what: "segment and nominal plan's step".into(),
                value: segment.dt(),
                valid: format!("the planner's step, {} s", encoder.dt()),
            });
        }
        let model = stepper.ik().model().clone();
        let dynamics = CentroidalModel::new(model.total_mass())?;
        let (nq, nv) = (model.nq(), model.nv());
        let steps = planner.encoder().n_steps();
        Ok(Self {
            next_step_time: planner.encoder().time(planner.steps_taken()),
            planner,
            stepper,
            segment,
            model,
            dynamics,
            planned: contacts.clone(),
            contacts,
            nominal,
            hips,
            settings,
            q_start: vec![0.0; nq],
            v_start: vec![0.0; nv],
            tangent: vec![0.0; nv],
            record: StepRecord {
                seconds: Vec::with_capacity(steps),
                cpu_seconds: Vec::with_capacity(steps),
                ..StepRecord::default()
            },
        })
    }

    /// What the run recorded so far.
    #[must_use]
    pub fn record(&self) -> &StepRecord {
        &self.record
    }

    /// A reference buffer for [`ReferenceSource::reference`], one entry per foot.
    #[must_use]
    pub fn empty_reference(&self) -> TrackingReference {
        self.segment.empty_reference()
    }

    /// The contact plan with the footholds as moved so far.
    #[must_use]
    pub fn contacts(&self) -> &ContactPlan {
        &self.contacts
    }

    /// One planning step at `t_i` from the measured `(q, v)` (steps 1–5 of the module docs).
    fn replan(&mut self, q: &[f64], v: &[f64]) -> Result<(), WbcError> {
        let started = Instant::now();
        let cpu_started = thread_cpu_seconds();
        let i = self.planner.steps_taken();
        let t_i = self.planner.encoder().time(i);
        if self.settings.measured_history {
            self.planner.observe(q, v).map_err(source_error)?;
        }
        self.blend_start(q, v)?;
        self.planner
            .set_state(&self.q_start, &self.v_start)
            .map_err(source_error)?;
        if let Some(rule) = self.settings.footholds {
            self.adapt_footholds(&rule, t_i, q, v)?;
        }
        let ik = self.stepper.ik_mut();
        let a = ik
            .centroidal_state(&self.q_start, &self.v_start)
            .map_err(source_error)?;
        self.planner.step(&mut self.stepper).map_err(source_error)?;
        let (q_next, v_next) = self.planner.state();
        let b = self
            .stepper
            .ik_mut()
            .centroidal_state(q_next, v_next)
            .map_err(source_error)?;
        let wrench = self
            .dynamics
            .wrench_between(&a, &b, self.planner.encoder().dt());
        self.segment
            .set_segment(t_i, &self.q_start, &a, q_next, &b, &wrench)?;
        self.next_step_time = self.planner.encoder().time(i + 1);
        let cpu_ended = thread_cpu_seconds();
        let seconds = started.elapsed().as_secs_f64();
        let r = &mut self.record;
        if r.seconds.len() < r.seconds.capacity() {
            r.seconds.push(seconds);
        }
        if let (Some(from), Some(to)) = (cpu_started, cpu_ended)
            && r.cpu_seconds.len() < r.cpu_seconds.capacity()
        {
            r.cpu_seconds.push(to - from);
        }
        Ok(())
    }

    /// The kinematics' start state: the blend of the planner's state and the measured one.
    fn blend_start(&mut self, q: &[f64], v: &[f64]) -> Result<(), WbcError> {
        let (alpha, beta) = (self.settings.blend, self.settings.velocity_blend);
        let (q_p, v_p) = self.planner.state();
        solo12_model::difference(&self.model, q_p, q, &mut self.tangent)?;
        self.tangent.iter_mut().for_each(|x| *x *= alpha);
        solo12_model::integrate(&self.model, q_p, &self.tangent, &mut self.q_start)?;
        for ((s, &p), &m) in self.v_start.iter_mut().zip(v_p).zip(v) {
            *s = p + beta * (m - p);
        }
        Ok(())
    }

    /// Moves the upcoming foothold of every foot in swing at `t` by `rule`, from the measured
    /// CoM motion of `(q, v)` against the nominal one at `t`.
    fn adapt_footholds(
        &mut self,
        rule: &FootholdRule,
        t: f64,
        q: &[f64],
        v: &[f64],
    ) -> Result<(), WbcError> {
        let measured = self
            .stepper
            .ik_mut()
            .centroidal_state(q, v)
            .map_err(source_error)?;
        let m = self.dynamics.mass();
        let nominal = |k: usize| {
            let states = self.nominal.states();
            states[k.min(states.len() - 1)]
        };
        let i = self.planner.steps_taken();
        let dt = self.planner.encoder().dt();
        let mut com = ComMotion {
            position: measured.com,
            velocity: measured.linear_momentum / m,
            nominal_velocity: nominal(i).linear_momentum / m,
            yaw: quaternion_to_rpy([q[3], q[4], q[5], q[6]])?.z,
            touchdown_height: 0.0,
        };
        for e in 0..self.planned.len() {
            let Some(next) = self.planned.next_contact(e, t) else {
                continue;
            };
            if next.time_until <= rule.freeze_before_touchdown {
                continue;
            }
            let touchdown = i + (next.time_until / dt).round() as usize;
            com.touchdown_height = self.nominal.states()[touchdown.min(self.nominal.len() - 1)]
                .com
                .z;
            match rule.foothold(&com, &self.hips[e], &next.position, next.time_until) {
                Foothold::Moved(p) => self.move_foothold(e, next.phase, p)?,
                Foothold::Infeasible => {
                    self.record.footholds_infeasible += 1;
                    self.move_foothold(e, next.phase, next.position)?;
                }
            }
        }
        Ok(())
    }

    /// Moves phase `phase` of effector `e` to `p` in the loop's plan, the planner's contact
    /// features and the IK's swing, if it moves by more than 0.1 mm.
    fn move_foothold(&mut self, e: usize, phase: usize, p: Vector3<f64>) -> Result<(), WbcError> {
        let current = self
            .contacts
            .effector(e)
            .and_then(|c| c.phases().get(phase))
            .map(|ph| ph.position());
        if current.is_some_and(|c| (c - p).norm() <= 1e-4) {
            return Ok(());
        }
        self.contacts.move_contact(e, phase, p)?;
        self.planner
            .update_contacts(&self.contacts, e)
            .map_err(source_error)?;
        self.stepper
            .move_contact(e, phase, p)
            .map_err(source_error)?;
        self.record.footholds_moved += 1;
        Ok(())
    }
}

impl ReferenceSource for OnlinePlanner {
    fn reference(
        &mut self,
        time: f64,
        q: &[f64],
        v: &[f64],
        out: &mut TrackingReference,
    ) -> Result<(), WbcError> {
        let encoder = self.planner.encoder();
        let reached = time >= self.next_step_time - GRID_TOLERANCE * encoder.dt();
        if reached && self.planner.steps_taken() < encoder.n_steps() {
            self.replan(q, v)?;
        }
        self.segment.sample(time, out)
    }
}
