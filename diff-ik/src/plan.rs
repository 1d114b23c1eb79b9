//! Contact-plan-driven foot targets, the stateful plan stepper (the learned planner's
//! [`KinematicsStep`]) and whole-trajectory tracking (the optimizer's [`TrajectoryKinematics`]).
//!
//! Foot references from a [`ContactPlan`] at time `t` (world axes):
//! - in stance (a phase of the effector contains `t`): the phase's contact position
//!   (plus `contact_height_offset` in z);
//! - in swing: the [`SwingTrajectory`] from the previous phase's position (lift-off at its end;
//!   before the first phase, the foot's initial position at the start time) to the next
//!   phase's position (touchdown at its start), at `s = (t − t_lo) / (t_td − t_lo)`; after the
//!   last phase the foot holds its last contact position (swing weight);
//! - a foot whose frame the plan does not name is held at its initial position (stance).
//!
//! A step to `t_{i+1}` targets `p_ref(t_{i+1})` with velocity `(p_ref(t_{i+1}) − p_ref(t_i))/dt`.
//!
//! A foothold moved online ([`PlanStepper::move_contact`]) changes these references from the
//! next step on: a swing towards it retargets (the swing from its lift-off position to the
//! new touchdown, at the same `s`), and a stance on it targets the new position.

use centroidal_dynamics::validate::{check_dimension, check_finite};
use centroidal_dynamics::{
    CentroidalTarget, CentroidalTrajectory, ContactPhase, ContactPlan, HeadingProfile, InitialFeet,
    KinematicsStatus, KinematicsStep, TrackedMotion, TrajectoryKinematics, WholeBodyTrajectory,
};
use nalgebra::{UnitQuaternion, Vector3};
use solo12_model::quaternion_to_rpy;

use crate::error::IkError;
use crate::solver::DiffIk;
use crate::swing::SwingTrajectory;
use crate::targets::{FootTarget, StepReport, StepTargets};

/// The largest distance (m) between a foot in contact at the start of a plan and its contact
/// (raised by the contact height offset) that [`PlanStepper::new`] accepts in the initial
/// configuration: 1 cm, well above the fraction of a millimetre by which a robot standing on
/// its nominal footholds misses them, well below a step.
pub const INITIAL_FOOT_TOLERANCE: f64 = 0.01;

/// The first contact phase of effector `e` of `plan`, if it is active at `t`.
fn first_phase_at(plan: &ContactPlan, e: usize, t: f64) -> Option<&ContactPhase> {
    let contacts = plan.effector(e)?;
    (contacts.active_phase_index(t) == Some(0))
        .then(|| contacts.phases().first())
        .flatten()
}

/// Foot references of a contact plan for the feet of a [`DiffIk`].
#[derive(Clone, Debug, PartialEq)]
pub struct FootPlan {
    plan: ContactPlan,
    effector: Vec<Option<usize>>,
    initial: Vec<Vector3<f64>>,
    t_start: f64,
    apex: f64,
    offset: f64,
}

impl FootPlan {
    /// The references of `plan` for feet named `foot_names` starting at `initial_positions`
    /// (world, m) at time `t_start` (s).
    ///
    /// # Errors
    /// [`IkError::UnknownName`] (kind `"effector"`) if a plan effector is not a foot;
    /// [`IkError::DimensionMismatch`], [`IkError::NonFinite`].
    pub fn new(
        plan: ContactPlan,
        foot_names: &[String],
        initial_positions: &[Vector3<f64>],
        t_start: f64,
        apex_height: f64,
        contact_height_offset: f64,
    ) -> Result<Self, IkError> {
        check_dimension(
            "initial foot positions",
            foot_names.len(),
            initial_positions.len(),
        )?;
        if let Some(name) = plan
            .names()
            .find(|name| !foot_names.iter().any(|f| f == name))
        {
            return Err(IkError::UnknownName {
                kind: "effector".to_owned(),
                name: name.to_owned(),
            });
        }
        for (k, p) in initial_positions.iter().enumerate() {
            check_finite(&format!("initial position of foot {k}"), p.as_slice())?;
        }
        check_finite("start time", &[t_start])?;
        check_finite("swing_apex_height", &[apex_height])?;
        check_finite("contact_height_offset", &[contact_height_offset])?;
        let effector = foot_names
            .iter()
            .map(|f| plan.effector_index(f).ok())
            .collect();
        Ok(Self {
            plan,
            effector,
            initial: initial_positions.to_vec(),
            t_start,
            apex: apex_height,
            offset: contact_height_offset,
        })
    }

    /// The plan.
    #[must_use]
    pub fn plan(&self) -> &ContactPlan {
        &self.plan
    }

    /// Moves phase `phase` of plan effector `effector` to `position` (world, m), as
    /// [`ContactPlan::move_contact`] (timing, orientation, friction and CoP box stay): the
    /// references of [`FootPlan::reference`] follow the new foothold. Allocates nothing.
    ///
    /// # Errors
    /// [`IkError::OutOfRange`] for an effector or phase index out of range,
    /// [`IkError::NonFinite`] for a position that is not finite; the plan is unchanged on
    /// error.
    pub fn move_contact(
        &mut self,
        effector: usize,
        phase: usize,
        position: Vector3<f64>,
    ) -> Result<(), IkError> {
        self.plan
            .move_contact(effector, phase, position)
            .map_err(IkError::from_contact_input)
    }

    /// Checks that every foot on its first contact phase at the start time is there at its
    /// initial position: within [`INITIAL_FOOT_TOLERANCE`] of the contact position raised by
    /// the contact height offset (world z). A foot in a later phase at the start time (a
    /// stepper started within the plan) or in the air is not checked.
    ///
    /// # Errors
    /// [`IkError::InitialFeetOffContacts`] naming the first foot beyond it, and its distance.
    pub fn check_initial_feet(&self, foot_names: &[String]) -> Result<(), IkError> {
        let lift = Vector3::new(0.0, 0.0, self.offset);
        for (foot, (initial, effector)) in self.initial.iter().zip(&self.effector).enumerate() {
            let Some(phase) = effector.and_then(|e| first_phase_at(&self.plan, e, self.t_start))
            else {
                continue;
            };
            let distance = (initial - (phase.position() + lift)).norm();
            if distance > INITIAL_FOOT_TOLERANCE {
                let name = foot_names.get(foot).cloned().unwrap_or_default();
                return Err(IkError::InitialFeetOffContacts {
                    effector: name,
                    distance,
                });
            }
        }
        Ok(())
    }

    /// Reference position of foot `foot` at `t` (world, m) and whether it is in stance.
    /// `None` if `foot` is out of range.
    #[must_use]
    pub fn reference(&self, foot: usize, t: f64) -> Option<(Vector3<f64>, bool)> {
        let mut fresh = usize::MAX;
        self.reference_from(foot, t, &mut fresh)
    }

    /// [`FootPlan::reference`], searching the foot's phases from `cursor` (see
    /// [`EffectorContacts::around_from`](centroidal_dynamics::EffectorContacts::around_from)).
    fn reference_from(
        &self,
        foot: usize,
        t: f64,
        cursor: &mut usize,
    ) -> Option<(Vector3<f64>, bool)> {
        let initial = *self.initial.get(foot)?;
        let lift = Vector3::new(0.0, 0.0, self.offset);
        let Some(eff) = self.effector[foot].and_then(|e| self.plan.effector(e)) else {
            return Some((initial, true));
        };
        let around = eff.around_from(t, cursor);
        if let Some(phase) = around.active {
            return Some((phase.position() + lift, true));
        }
        let (p0, t0) = around
            .previous
            .map_or((initial, self.t_start), |p| (p.position() + lift, p.end()));
        let Some(next) = around.next else {
            return Some((p0, false));
        };
        let t1 = t + next.time_until;
        let s = if t1 - t0 > 0.0 {
            (t - t0) / (t1 - t0)
        } else {
            1.0
        };
        let swing = SwingTrajectory::new(p0, next.position + lift, self.apex);
        Some((swing.position(s), false))
    }

    /// Writes the foot targets of the step to `t_next` (see the module doc) into `out`.
    ///
    /// # Errors
    /// [`IkError::DimensionMismatch`] if `out` does not have one entry per foot.
    pub fn targets(&self, t_next: f64, dt: f64, out: &mut [FootTarget]) -> Result<(), IkError> {
        self.targets_and_flight(t_next, dt, None, None, None, out)
            .map(|_| ())
    }

    /// Whether no foot is in contact at `t_next − dt` nor at `t_next`: the robot is in
    /// flight over the step to `t_next`. A foot without an effector in the plan counts as in
    /// contact, as in [`FootPlan::reference`].
    #[must_use]
    pub fn in_flight(&self, t_next: f64, dt: f64) -> bool {
        self.effector.iter().all(|e| {
            e.and_then(|e| self.plan.effector(e)).is_some_and(|eff| {
                eff.active_phase(t_next - dt).is_none() && eff.active_phase(t_next).is_none()
            })
        })
    }

    /// [`FootPlan::targets`], and whether no foot is in contact at `t_next − dt` nor at
    /// `t_next` (the robot is in flight over the step), from the same foot references. The
    /// references at `t_next − dt` are `start`'s if given (those a previous call left in its
    /// `end`); those at `t_next` are written into `end` if given. The feet's phases are
    /// searched from `cursors` if given (one per foot, left at `t_next`'s phases).
    fn targets_and_flight(
        &self,
        t_next: f64,
        dt: f64,
        start: Option<&[Option<FootReference>]>,
        mut end: Option<&mut [Option<FootReference>]>,
        mut cursors: Option<&mut [usize]>,
        out: &mut [FootTarget],
    ) -> Result<bool, IkError> {
        let n = self.initial.len();
        let sizes = [
            Some(out.len()),
            start.map(<[_]>::len),
            end.as_deref().map(<[_]>::len),
            cursors.as_deref().map(<[_]>::len),
        ];
        if let Some(actual) = sizes.into_iter().flatten().find(|&len| len != n) {
            check_dimension("foot targets", n, actual)?;
        }
        let mut airborne = true;
        for (k, o) in out.iter_mut().enumerate() {
            let mut fresh = usize::MAX;
            let cursor = cursors.as_deref_mut().map_or(&mut fresh, |c| &mut c[k]);
            let r0 = match start {
                Some(s) => s[k],
                None => self.reference_from(k, t_next - dt, cursor),
            };
            let r1 = self.reference_from(k, t_next, cursor);
            if let Some(e) = end.as_deref_mut() {
                e[k] = r1;
            }
            if let (Some((p1, c1)), Some((p0, c0))) = (r1, r0) {
                *o = FootTarget {
                    position: p1,
                    velocity: (p1 - p0) / dt,
                    in_contact: c1,
                };
                airborne &= !c0 && !c1;
            } else {
                airborne = false;
            }
        }
        Ok(airborne)
    }
}

/// A foot's reference position (world, m) and whether it is in stance.
type FootReference = (Vector3<f64>, bool);

/// Two grid instants closer than this (s) are the same: a step's start is the previous
/// step's end to the rounding of `t0 + i·dt`.
const SAME_INSTANT: f64 = 1e-9;

/// The yaw-only orientation (zero roll and pitch) of the base of configuration `q`.
fn yaw_of(q: &[f64]) -> Result<UnitQuaternion<f64>, solo12_model::ModelError> {
    let yaw = quaternion_to_rpy([q[3], q[4], q[5], q[6]])?.z;
    Ok(UnitQuaternion::from_euler_angles(0.0, 0.0, yaw))
}

/// The learned planner's stepper: a [`DiffIk`] with the foot references of a contact plan and a
/// base orientation reference (by default the initial yaw, zero roll and pitch), which turns
/// with the plan's heading if it has one ([`PlanStepper::set_heading`]). Its
/// [`step`](KinematicsStep::step) allocates nothing.
#[derive(Clone, Debug)]
pub struct PlanStepper {
    ik: DiffIk,
    feet: FootPlan,
    orientation: UnitQuaternion<f64>,
    heading: Option<HeadingProfile>,
    targets: Vec<FootTarget>,
    /// The foot references at `references_at` (the last step's end), and a buffer for the
    /// next step's: consecutive steps on a grid share an instant.
    references: Vec<Option<FootReference>>,
    next_references: Vec<Option<FootReference>>,
    references_at: f64,
    /// Per foot, where the search of its phases starts (see [`FootPlan::reference_from`]).
    cursors: Vec<usize>,
    last: Option<StepReport>,
}

impl PlanStepper {
    /// A stepper following `plan` from the configuration `q0` at time `t_start`. The feet on
    /// their first contacts at `t_start` must be there at `q0` ([`FootPlan::check_initial_feet`]):
    /// the stance task would otherwise drag them there over the first steps.
    ///
    /// # Errors
    /// As [`FootPlan::new`] and [`DiffIk::foot_positions`];
    /// [`IkError::InitialFeetOffContacts`] for a foot off its first contact.
    pub fn new(ik: DiffIk, plan: ContactPlan, q0: &[f64], t_start: f64) -> Result<Self, IkError> {
        let stepper = Self::unchecked(ik, plan, q0, t_start)?;
        stepper.feet.check_initial_feet(stepper.ik.foot_names())?;
        Ok(stepper)
    }

    /// [`PlanStepper::new`] without the check of the initial feet.
    fn unchecked(
        mut ik: DiffIk,
        plan: ContactPlan,
        q0: &[f64],
        t_start: f64,
    ) -> Result<Self, IkError> {
        let mut initial = vec![Vector3::zeros(); ik.feet().len()];
        ik.foot_positions(q0, &mut initial)?;
        let s = *ik.settings();
        let feet = FootPlan::new(
            plan,
            ik.foot_names(),
            &initial,
            t_start,
            s.swing_apex_height,
            s.contact_height_offset,
        )?;
        let targets = vec![FootTarget::stance(Vector3::zeros()); initial.len()];
        Ok(Self {
            orientation: yaw_of(q0)?,
            heading: None,
            ik,
            feet,
            targets,
            references: vec![None; initial.len()],
            next_references: vec![None; initial.len()],
            references_at: f64::NAN,
            cursors: vec![usize::MAX; initial.len()],
            last: None,
        })
    }

    /// The solver.
    #[must_use]
    pub fn ik(&self) -> &DiffIk {
        &self.ik
    }

    /// The solver, for further use of its workspace (e.g.
    /// [`DiffIk::realized_centroidal`] of the plan this stepper made).
    pub fn ik_mut(&mut self) -> &mut DiffIk {
        &mut self.ik
    }

    /// The solver, taken back (for further use of its workspace).
    #[must_use]
    pub fn into_ik(self) -> DiffIk {
        self.ik
    }

    /// The foot references.
    #[must_use]
    pub fn foot_plan(&self) -> &FootPlan {
        &self.feet
    }

    /// The base orientation reference.
    #[must_use]
    pub fn base_orientation(&self) -> UnitQuaternion<f64> {
        self.orientation
    }

    /// Sets the base orientation reference (e.g. the active motion pattern's yaw).
    pub fn set_base_orientation(&mut self, orientation: UnitQuaternion<f64>) {
        self.orientation = orientation;
    }

    /// Turns the base orientation reference with `heading` (`None`: no turn): the step to `t`
    /// targets `R_z(ψ(t) − ψ(t_0)) R_ref` at `t` and the yaw rate `(ψ(t) − ψ(t − Δt))/Δt`,
    /// where `R_ref` is the [base orientation](Self::base_orientation) reference and `ψ(t_0)`
    /// the heading's initial yaw.
    pub fn set_heading(&mut self, heading: Option<HeadingProfile>) {
        self.heading = heading;
    }

    /// The base orientation and angular velocity references of the step to `time` (world).
    fn base_references(&self, time: f64, dt: f64) -> (UnitQuaternion<f64>, Vector3<f64>) {
        match &self.heading {
            None => (self.orientation, Vector3::zeros()),
            Some(h) => {
                let turn = UnitQuaternion::from_euler_angles(0.0, 0.0, h.turn_at(time));
                let rate = (h.yaw_at(time) - h.yaw_at(time - dt)) / dt;
                (turn * self.orientation, Vector3::new(0.0, 0.0, rate))
            }
        }
    }

    /// Moves phase `phase` of plan effector `effector` to `position` (world, m)
    /// ([`FootPlan::move_contact`]); the swing toward it retargets from the next step on. The
    /// foot references kept from the last step's end are dropped, so that the next step
    /// evaluates both ends of its reference velocity on the moved plan; the phase cursors stay
    /// valid (the timing is unchanged). Moving the phase a foot stands on moves its stance
    /// target, which the stance task then pulls the foot to. Allocation-free.
    ///
    /// # Errors
    /// As [`FootPlan::move_contact`]; the stepper is unchanged on error.
    pub fn move_contact(
        &mut self,
        effector: usize,
        phase: usize,
        position: Vector3<f64>,
    ) -> Result<(), IkError> {
        self.feet.move_contact(effector, phase, position)?;
        self.references_at = f64::NAN;
        Ok(())
    }

    /// The report of the last successful step.
    #[must_use]
    pub fn last_report(&self) -> Option<&StepReport> {
        self.last.as_ref()
    }

    /// One step to `target.time` with the plan's foot targets, returning the full report.
    ///
    /// # Errors
    /// As [`DiffIk::step`]; `q`, `v` untouched on error.
    pub fn step_with_report(
        &mut self,
        target: &CentroidalTarget,
        q: &mut [f64],
        v: &mut [f64],
    ) -> Result<StepReport, IkError> {
        check_finite("centroidal target time", &[target.time])?;
        let dt = self.ik.settings().dt;
        let shared = (target.time - dt - self.references_at).abs() <= SAME_INSTANT;
        let airborne = self.feet.targets_and_flight(
            target.time,
            dt,
            shared.then_some(&self.references[..]),
            Some(&mut self.next_references),
            Some(&mut self.cursors),
            &mut self.targets,
        )?;
        std::mem::swap(&mut self.references, &mut self.next_references);
        self.references_at = target.time;
        let ballistic = self.ik.settings().ballistic_flight && airborne;
        let (base_orientation, base_angular_velocity) = self.base_references(target.time, dt);
        let report = self.ik.step_with(
            &StepTargets {
                centroidal: *target,
                base_orientation,
                base_angular_velocity,
                feet: &self.targets,
            },
            ballistic,
            q,
            v,
        )?;
        self.last = Some(report);
        Ok(report)
    }

    /// Tracks a whole centroidal reference from `(q0, v0)` (see [`TrajectoryKinematics`]).
    ///
    /// # Errors
    /// [`IkError::TimeStepMismatch`], and as [`DiffIk::step`].
    pub fn track(
        &mut self,
        reference: &CentroidalTrajectory,
        q0: &[f64],
        v0: &[f64],
    ) -> Result<TrackedMotion, IkError> {
        let dt = self.ik.settings().dt;
        if (reference.dt() - dt).abs() > 1e-9 {
            return Err(IkError::TimeStepMismatch {
                reference: reference.dt(),
                solver: dt,
            });
        }
        let (mut q, mut v) = (q0.to_vec(), v0.to_vec());
        let n = reference.len();
        let (mut qs, mut vs) = (
            Vec::with_capacity(n * q.len()),
            Vec::with_capacity(n * v.len()),
        );
        qs.extend_from_slice(&q);
        vs.extend_from_slice(&v);
        // Each step reports the state it started from; only the last sample's is computed here.
        let mut achieved = Vec::with_capacity(reference.len());
        let mut status = KinematicsStatus::Tracked;
        for (i, st) in reference.states().iter().enumerate().skip(1) {
            let target = CentroidalTarget {
                time: reference.time(i),
                com: st.com,
                linear_momentum: st.linear_momentum,
                angular_momentum: st.angular_momentum,
            };
            let report = self.step_with_report(&target, &mut q, &mut v)?;
            if report.status != KinematicsStatus::Tracked {
                status = KinematicsStatus::Damped;
            }
            achieved.push(report.start);
            qs.extend_from_slice(&q);
            vs.extend_from_slice(&v);
        }
        achieved.push(self.ik.centroidal_state(&q, &v)?);
        let whole_body =
            WholeBodyTrajectory::from_flat(reference.t0(), dt, self.ik.nq(), self.ik.nv(), qs, vs)?;
        Ok(TrackedMotion {
            whole_body,
            achieved,
            status,
        })
    }
}

impl KinematicsStep for PlanStepper {
    type Error = IkError;

    fn nq(&self) -> usize {
        self.ik.nq()
    }

    fn nv(&self) -> usize {
        self.ik.nv()
    }

    fn step(
        &mut self,
        target: &CentroidalTarget,
        q: &mut [f64],
        v: &mut [f64],
    ) -> Result<KinematicsStatus, IkError> {
        self.step_with_report(target, q, v).map(|r| r.status)
    }

    /// In flight with [`IkSettings::ballistic_flight`](crate::IkSettings::ballistic_flight),
    /// the ballistic continuation of `(q, v)` ([`DiffIk::ballistic_target`]), which the step
    /// to `time` then tracks whatever its target; otherwise `None`.
    fn prescribed_target(
        &mut self,
        time: f64,
        q: &[f64],
        v: &[f64],
    ) -> Result<Option<CentroidalTarget>, IkError> {
        let dt = self.ik.settings().dt;
        check_finite("centroidal target time", &[time])?;
        // The foot references kept from the last step's end, at `time − dt`, answer at once
        // for a foot in contact there.
        let shared = (time - dt - self.references_at).abs() <= SAME_INSTANT;
        let grounded = shared && self.references.iter().any(|r| matches!(r, Some((_, true))));
        if self.ik.settings().ballistic_flight && !grounded && self.feet.in_flight(time, dt) {
            self.ik.ballistic_target(q, v, time).map(Some)
        } else {
            Ok(None)
        }
    }
}

impl TrajectoryKinematics for DiffIk {
    type Error = IkError;

    fn nq(&self) -> usize {
        DiffIk::nq(self)
    }

    fn nv(&self) -> usize {
        DiffIk::nv(self)
    }

    /// Runs a [`PlanStepper`] (a clone of this solver) over `reference`, with the base
    /// orientation reference at the initial yaw.
    fn track(
        &mut self,
        reference: &CentroidalTrajectory,
        contacts: &ContactPlan,
        q0: &[f64],
        v0: &[f64],
    ) -> Result<TrackedMotion, IkError> {
        track_plan(self, reference, contacts, None, q0, v0)
    }

    /// [`DiffIk::track`](TrajectoryKinematics::track) with the stepper's base orientation
    /// reference turning with `heading` ([`PlanStepper::set_heading`]).
    fn track_turning(
        &mut self,
        reference: &CentroidalTrajectory,
        contacts: &ContactPlan,
        heading: &HeadingProfile,
        q0: &[f64],
        v0: &[f64],
    ) -> Result<TrackedMotion, IkError> {
        track_plan(self, reference, contacts, Some(heading), q0, v0)
    }

    /// The foot frames at `q` ([`DiffIk::foot_positions`]) with their names, and the settings'
    /// [`contact_height_offset`](crate::IkSettings::contact_height_offset). Allocates.
    fn initial_feet(&mut self, q: &[f64]) -> Result<Option<InitialFeet>, IkError> {
        let mut positions = vec![Vector3::zeros(); self.feet().len()];
        self.foot_positions(q, &mut positions)?;
        Ok(Some(InitialFeet {
            feet: self.foot_names().iter().cloned().zip(positions).collect(),
            contact_height_offset: self.settings().contact_height_offset,
        }))
    }
}

/// Runs a whole centroidal plan into a whole-body plan: [`PlanStepper::track`] with `contacts`
/// and the base turning with `heading` (if any), starting from `(q0, v0)` at
/// `reference.t0()`. It does not check that the feet of `q0` are
/// on the first contacts (as [`PlanStepper::new`] does): the kino-dynamic optimizer that calls
/// it through [`TrajectoryKinematics`] checks the centroidal state of `q0` against its own
/// initial state first, and the robot's feet with its own check.
///
/// # Errors
/// As [`PlanStepper::new`] (but for the initial feet) and [`PlanStepper::track`].
pub fn track_plan(
    ik: &DiffIk,
    reference: &CentroidalTrajectory,
    contacts: &ContactPlan,
    heading: Option<&HeadingProfile>,
    q0: &[f64],
    v0: &[f64],
) -> Result<TrackedMotion, IkError> {
    let mut stepper = PlanStepper::unchecked(ik.clone(), contacts.clone(), q0, reference.t0())?;
    stepper.set_heading(heading.cloned());
    stepper.track(reference, q0, v0)
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;
    use crate::IkSettings;
    use centroidal_dynamics::EffectorContacts;

    /// Solo12 standing; FL (foot 0) swings over [0.3, 0.6) to a foothold 5 cm ahead, the other
    /// feet stand throughout.
    fn stepper() -> (PlanStepper, Vec<f64>) {
        let mut ik = DiffIk::solo12(IkSettings::default()).unwrap();
        let q0 = ik.default_posture().to_vec();
        let mut feet = vec![Vector3::zeros(); 4];
        ik.foot_positions(&q0, &mut feet).unwrap();
        let effectors = ik
            .foot_names()
            .iter()
            .zip(&feet)
            .enumerate()
            .map(|(k, (name, &p))| {
                let phases = if k == 0 {
                    vec![
                        ContactPhase::flat(0.0, 0.3, p, 0.8).unwrap(),
                        ContactPhase::flat(0.6, 2.0, p + Vector3::x() * 0.05, 0.8).unwrap(),
                    ]
                } else {
                    vec![ContactPhase::flat(0.0, 2.0, p, 0.8).unwrap()]
                };
                EffectorContacts::new(name.clone(), phases).unwrap()
            })
            .collect();
        let plan = ContactPlan::new(effectors).unwrap();
        (PlanStepper::new(ik, plan, &q0, 0.0).unwrap(), q0)
    }

    fn hold(t: f64, q: &[f64]) -> CentroidalTarget {
        CentroidalTarget {
            time: t,
            com: Vector3::new(q[0], q[1], 0.2),
            linear_momentum: Vector3::zeros(),
            angular_momentum: Vector3::zeros(),
        }
    }

    /// A heading turns the base orientation reference by `ψ(t) − ψ(t_0)` at the step's end,
    /// with the heading's rate over the step; a constant heading changes nothing.
    #[test]
    fn the_base_orientation_reference_turns_with_the_heading() {
        use centroidal_dynamics::HeadingKnot;
        let (mut stepper, q0) = stepper();
        let dt = stepper.ik().settings().dt;
        let run = |stepper: &mut PlanStepper| {
            let (mut q, mut v) = (q0.clone(), vec![0.0; stepper.ik().nv()]);
            for i in 1..=20 {
                stepper
                    .step(&hold(i as f64 * dt, &q0), &mut q, &mut v)
                    .unwrap();
            }
            q
        };
        let straight = run(&mut stepper.clone());
        let mut constant = stepper.clone();
        constant.set_heading(Some(HeadingProfile::constant(0.7).unwrap()));
        assert_eq!(run(&mut constant), straight);
        let knots = vec![
            HeadingKnot {
                time: 0.0,
                yaw: 0.7,
            },
            HeadingKnot {
                time: 1.0,
                yaw: 0.8,
            },
        ];
        stepper.set_heading(Some(HeadingProfile::new(knots).unwrap()));
        let (orientation, rate) = stepper.base_references(0.5, dt);
        let expected = UnitQuaternion::from_euler_angles(0.0, 0.0, 0.05) * yaw_of(&q0).unwrap();
        assert!(orientation.angle_to(&expected) < 1e-12);
        assert!((rate - Vector3::new(0.0, 0.0, 0.1)).norm() < 1e-9);
        assert_eq!(stepper.base_references(1.5, dt).1, Vector3::zeros());
    }

    /// Mid-swing, the touchdown moves: the next step's foot target and velocity are those of
    /// the swing from the lift-off position to the new touchdown, both ends of the velocity
    /// on the moved plan.
    #[test]
    fn a_moved_touchdown_retargets_the_swing_from_the_next_step() {
        let (mut stepper, q0) = stepper();
        let mut unmoved = stepper.clone();
        let (mut q, mut v) = (q0.clone(), vec![0.0; 18]);
        let (mut qu, mut vu) = (q0, vec![0.0; 18]);
        for i in 1..=45 {
            let t = i as f64 * 0.01;
            stepper
                .step_with_report(&hold(t, &q), &mut q, &mut v)
                .unwrap();
            unmoved
                .step_with_report(&hold(t, &qu), &mut qu, &mut vu)
                .unwrap();
        }
        let old = stepper.foot_plan().plan().effector(0).unwrap().phases()[1].position();
        let new = old + Vector3::new(0.03, 0.04, 0.01);
        stepper.move_contact(0, 1, new).unwrap();
        let t = 0.46;
        stepper
            .step_with_report(&hold(t, &q), &mut q, &mut v)
            .unwrap();
        unmoved
            .step_with_report(&hold(t, &qu), &mut qu, &mut vu)
            .unwrap();
        let lift_off = stepper.foot_plan().plan().effector(0).unwrap().phases()[0].position();
        let s = |t: f64| (t - 0.3) / (0.6 - 0.3);
        let swing = SwingTrajectory::new(lift_off, new, stepper.ik.settings().swing_apex_height);
        let target = stepper.targets[0];
        assert!((target.position - swing.position(s(t))).norm() < 1e-12);
        let velocity = (swing.position(s(t)) - swing.position(s(t - 0.01))) / 0.01;
        assert!((target.velocity - velocity).norm() < 1e-9, "{target:?}");
        assert!(!target.in_contact);
        // Towards the new touchdown, away from the old one.
        let before = unmoved.targets[0];
        assert!((target.position - new).norm() < (before.position - new).norm());
        assert!((target.position - old).norm() > (before.position - old).norm());
        // The other feet keep their targets.
        assert_eq!(stepper.targets[1..], unmoved.targets[1..]);
    }
}
