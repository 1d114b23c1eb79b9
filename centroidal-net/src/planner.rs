//! The learned planner loop at 100 Hz (§III, Fig. 3 right).
//!
//! # Incremental features in the planner
//!
//! While the pattern stays the same, its frame does: a state's encoding (with its
//! roll-pitch-yaw trigonometry) does not change as it ages through the 10-step history, and
//! the window of step `i + 1` is that of step `i` shifted by one contact row. The planner
//! therefore keeps the encoded states (in the slots of its state ring) and the local contact
//! rows (row `r` in slot `r mod 101`); a step encodes the newest state and moves the newest
//! row into the frame, then standardises the history slots, in layout order, into the
//! network's input. On a pattern change, and after a reset, everything is encoded afresh.
//! The values are those of [`FeatureEncoder::encode`] bit for bit (the same functions on the
//! same inputs).
//!
//! # Online use
//!
//! In a control loop the planner plans from the measured state: before a step,
//! [`LearnedPlanner::observe`] replaces the newest state of the history (the one the last
//! step produced) with the measured one, and [`LearnedPlanner::set_state`] starts the
//! kinematics step from it; both only copy, and the cache encodes the newest state at every
//! step anyway. Footholds moved in the contact plan enter the features through
//! [`LearnedPlanner::update_contacts`], which rewrites the encoder's contact rows of the
//! phases that moved and the cached contact rows among them, so the next step stays
//! incremental (the bench `planner_online_update_contacts_then_predict` times a move and the
//! prediction after it).
//!
//! # The network's evaluation
//!
//! A step evaluates [`CentroidalNet::predict`] on these features, restructured for the
//! sliding window (module `windowed`): the history slots and the flag are standardised as
//! `predict` does, and the contact window, 1616 of Solo12's 1977 inputs and mostly repeated
//! samples, enters the first layer over runs of equal samples, two prefix sums per run. The
//! encoder finds the runs once, in its world-frame contact table. The prediction equals
//! `predict` on the encoded features to the rounding of the network's type.

use centroidal_dynamics::validate::check_dimension;
use std::sync::Arc;

use centroidal_dynamics::{
    CentroidalState, CentroidalTarget, CentroidalTrajectory, ContactPlan, KinematicsStatus,
    KinematicsStep, WholeBodyTrajectory, Wrench,
};
use nalgebra::{Isometry3, Vector3};

use crate::encoder::FeatureEncoder;
use crate::error::{NetError, check_finite_f64};
use crate::features::{
    CONTACT_ENTRIES, CentroidalSample, FeatureLayout, HISTORY_STEPS, LAST_PATTERN_FLAG, OUTPUT_DIM,
    WINDOW_SAMPLES, base_rotation, encode_state,
};
use crate::network::CentroidalNet;
use crate::scalar::Scalar;
use crate::windowed::{WindowedInput, WindowedPredict};

/// The planner's features of the current motion pattern, kept from one step to the next.
///
/// Within a pattern the frame is fixed, so a state's encoding does not change as it ages in
/// the history, and the contact window only gains one row per step: a step encodes the
/// newest state and moves the newest contact row into the frame, instead of 10 states (with
/// their roll-pitch-yaw trigonometry) and 101 rows. A new pattern (or a reset) encodes all.
#[derive(Clone, Debug)]
struct FeatureCache {
    /// Pattern (frame, last flag) the entries are encoded in and the step they are valid
    /// for; `None` after a reset.
    valid_for: Option<((Isometry3<f64>, bool), usize)>,
    /// Encoded states, slot `k` holding the state of the planner's ring slot `k`.
    history: Vec<f64>,
    /// Local contact-table rows, row `r` in slot `r mod WINDOW_SAMPLES`.
    window: Vec<f64>,
}

/// How a rollout went: a numerical outcome, not an error.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub struct RolloutStatus {
    /// Steps the kinematics step reported as [`KinematicsStatus::Damped`].
    pub damped_steps: usize,
    /// Steps whose target the kinematics step prescribed
    /// ([`KinematicsStep::prescribed_target`]), for which the network was not evaluated.
    pub prescribed_steps: usize,
}

/// The result of [`LearnedPlanner::plan`].
#[derive(Clone, Debug, PartialEq)]
pub struct LearnedPlan {
    /// Centroidal plan on `t0 + i·dt`, `i = 0..=N`: sample 0 is the given initial state,
    /// sample `i ≥ 1` the network's prediction for `t_i` (world axes), or the target the
    /// kinematics prescribed for that step. Wrench `i ≥ 1` is the predicted centroidal
    /// wrench for `t_i` (zero for a prescribed step); wrench 0 repeats wrench 1.
    pub centroidal: CentroidalTrajectory,
    /// Whole-body plan on the same grid: sample 0 is `(q0, v0)`, sample `i` what the
    /// kinematics step produced tracking prediction `i`.
    pub whole_body: WholeBodyTrajectory,
    /// The raw predictions in the pattern-local frames, one per step (for a prescribed step,
    /// the recorded state and wrench in that frame).
    pub local_predictions: Vec<[f64; OUTPUT_DIM]>,
    /// Numerical outcome.
    pub status: RolloutStatus,
}

/// The learned planner: network, encoder, and every buffer a rollout needs, allocated once.
///
/// Per step ([`LearnedPlanner::step`]): encode the last 10 states (a ring buffer), the contact
/// window and the flag in the current pattern's frame; predict; move the prediction to world
/// axes; call the kinematics step; record. No allocation after construction.
#[derive(Clone, Debug)]
pub struct LearnedPlanner<T: Scalar = f32> {
    /// The network, evaluated as the planner keeps its features (shared by clones).
    windowed: WindowedPredict<T>,
    encoder: FeatureEncoder,
    cache: FeatureCache,
    prediction: [f64; OUTPUT_DIM],
    /// Ring buffer of `HISTORY_STEPS` states, `nq` then `nv` each.
    ring_q: Vec<f64>,
    ring_v: Vec<f64>,
    head: usize,
    step: usize,
    q: Vec<f64>,
    v: Vec<f64>,
    states: Vec<CentroidalState>,
    wrenches: Vec<Wrench>,
    /// The whole-body samples `0..=N`, `nq` (and `nv`) entries each, back to back.
    qs: Vec<f64>,
    vs: Vec<f64>,
    local: Vec<[f64; OUTPUT_DIM]>,
    status: RolloutStatus,
}

impl<T: Scalar> LearnedPlanner<T> {
    /// A planner for `n_steps` steps of `dt` from `t0`. Checks that the network's widths match
    /// the layout (`layout.width()` inputs, 15 outputs) and its feature-layout version.
    pub fn new(net: CentroidalNet<T>, encoder: FeatureEncoder) -> Result<Self, NetError> {
        let l = *encoder.layout();
        if net.input_dim() != l.width() || net.output_dim() != OUTPUT_DIM {
            return Err(NetError::Incompatible {
                reason: format!(
                    "network {}→{}, layout needs {}→{OUTPUT_DIM}",
                    net.input_dim(),
                    net.output_dim(),
                    l.width()
                ),
            });
        }
        if net.feature_layout_version() != crate::FEATURE_LAYOUT_VERSION {
            return Err(NetError::FeatureVersionMismatch {
                found: net.feature_layout_version(),
                expected: crate::FEATURE_LAYOUT_VERSION,
            });
        }
        let mut planner = LearnedPlanner {
            windowed: WindowedPredict::new(Arc::new(net), &l)?,
            cache: FeatureCache {
                valid_for: None,
                history: vec![0.0; HISTORY_STEPS * l.step_dim()],
                window: vec![0.0; WINDOW_SAMPLES * l.n_effectors * CONTACT_ENTRIES],
            },
            prediction: [0.0; OUTPUT_DIM],
            ring_q: vec![0.0; HISTORY_STEPS * l.nq],
            ring_v: vec![0.0; HISTORY_STEPS * l.nv],
            head: 0,
            step: 0,
            q: vec![0.0; l.nq],
            v: vec![0.0; l.nv],
            states: Vec::new(),
            wrenches: Vec::new(),
            qs: Vec::new(),
            vs: Vec::new(),
            local: Vec::new(),
            status: RolloutStatus::default(),
            encoder,
        };
        planner.size_records();
        Ok(planner)
    }

    /// The same network planning another motion: `encoder` replaces the current one (its
    /// contact plan, patterns and grid), and the planner must be [`reset`](Self::reset)
    /// before stepping. The network's arrangement for planning is kept, which makes this far
    /// cheaper than [`LearnedPlanner::new`]; the recording buffers are resized to the new
    /// horizon (this allocates).
    ///
    /// # Errors
    /// [`NetError::Incompatible`] if `encoder`'s layout is not the current one's; the planner
    /// is then unchanged.
    pub fn retarget(&mut self, encoder: FeatureEncoder) -> Result<(), NetError> {
        if encoder.layout() != self.encoder.layout() {
            return Err(NetError::Incompatible {
                reason: format!(
                    "the planner's layout is {:?}, the encoder's {:?}",
                    self.encoder.layout(),
                    encoder.layout()
                ),
            });
        }
        self.encoder = encoder;
        self.cache.valid_for = None;
        self.states.clear();
        self.wrenches.clear();
        self.local.clear();
        self.step = 0;
        self.size_records();
        Ok(())
    }

    /// Sizes the (empty) records for the encoder's horizon.
    fn size_records(&mut self) {
        let l = *self.encoder.layout();
        let n = self.encoder.n_steps();
        self.states.reserve_exact(n + 1);
        self.wrenches.reserve_exact(n + 1);
        self.local.reserve_exact(n);
        self.qs.resize((n + 1) * l.nq, 0.0);
        self.vs.resize((n + 1) * l.nv, 0.0);
    }

    /// The encoder.
    pub fn encoder(&self) -> &FeatureEncoder {
        &self.encoder
    }

    /// Steps taken since [`LearnedPlanner::reset`].
    pub fn steps_taken(&self) -> usize {
        self.step
    }

    /// The current state `(q, v)`.
    pub fn state(&self) -> (&[f64], &[f64]) {
        (&self.q, &self.v)
    }

    /// Starts a rollout from `(q0, v0)` (world) and the initial centroidal state. The history
    /// before `t0` is `(q0, v0)` repeated, i.e. the robot is taken to have been at rest there.
    pub fn reset(
        &mut self,
        q0: &[f64],
        v0: &[f64],
        initial: &CentroidalState,
    ) -> Result<(), NetError> {
        let l = *self.encoder.layout();
        check_state(&l, ("q0", "v0"), q0, v0)?;
        if !initial.is_finite() {
            return Err(NetError::NonFinite {
                what: "initial centroidal state".into(),
                index: 0,
            });
        }
        for s in 0..HISTORY_STEPS {
            self.ring_q[s * l.nq..(s + 1) * l.nq].copy_from_slice(q0);
            self.ring_v[s * l.nv..(s + 1) * l.nv].copy_from_slice(v0);
        }
        self.head = 0;
        self.step = 0;
        self.cache.valid_for = None;
        self.q.copy_from_slice(q0);
        self.v.copy_from_slice(v0);
        self.qs[..l.nq].copy_from_slice(q0);
        self.vs[..l.nv].copy_from_slice(v0);
        self.states.clear();
        self.wrenches.clear();
        self.local.clear();
        // A clone's records have room for their length only: make room for the horizon (no
        // allocation when there is).
        self.size_records();
        self.states.push(*initial);
        self.wrenches.push(Wrench::zero());
        self.status = RolloutStatus::default();
        Ok(())
    }

    /// The measured state at the current step replaces the newest state of the network's
    /// history: the state the last step produced (or `q0` after a reset), which the next
    /// prediction encodes as the current step's (history slot 9 of the features); the older
    /// states stay. `q` (`nq`) and `v` (`nv`) follow Pinocchio's conventions (the base's
    /// velocity in the base frame), as the planner's own states. The state the next kinematics step starts from is
    /// [`LearnedPlanner::set_state`]'s, and the recorded whole-body plan keeps the states the
    /// steps produced. The feature cache encodes the newest state at every step, so the next
    /// prediction sees `(q, v)`. Allocation-free.
    ///
    /// # Errors
    /// [`NetError::DimensionMismatch`], [`NetError::NonFinite`], [`NetError::OutOfRange`] (a
    /// base quaternion of norm ≤ 1e-9), as for [`LearnedPlanner::reset`]; the planner is
    /// unchanged on error.
    pub fn observe(&mut self, q: &[f64], v: &[f64]) -> Result<(), NetError> {
        let l = *self.encoder.layout();
        check_state(&l, ("observed q", "observed v"), q, v)?;
        // The ring's head is the oldest state; the newest is the slot before it.
        let newest = (self.head + HISTORY_STEPS - 1) % HISTORY_STEPS;
        self.ring_q[newest * l.nq..(newest + 1) * l.nq].copy_from_slice(q);
        self.ring_v[newest * l.nv..(newest + 1) * l.nv].copy_from_slice(v);
        Ok(())
    }

    /// Sets the state `(q, v)` (Pinocchio's conventions) the next kinematics step starts
    /// from, and that [`KinematicsStep::prescribed_target`] is asked about, without touching
    /// the network's history ([`LearnedPlanner::observe`] does that) or the recorded plan.
    /// Allocation-free.
    ///
    /// # Errors
    /// As [`LearnedPlanner::observe`]; the planner is unchanged on error.
    pub fn set_state(&mut self, q: &[f64], v: &[f64]) -> Result<(), NetError> {
        let l = *self.encoder.layout();
        check_state(&l, ("state q", "state v"), q, v)?;
        self.q.copy_from_slice(q);
        self.v.copy_from_slice(v);
        Ok(())
    }

    /// Re-reads effector `effector`'s contacts from `plan`, a plan with the encoder's phase
    /// timing whose footholds may have moved ([`centroidal_dynamics::ContactPlan::move_contact`]),
    /// from the current step on: [`FeatureEncoder::update_contacts`]`(plan, effector,
    /// self.steps_taken())`. The feature cache's contact rows that the update rewrote are
    /// moved into the cache's frame again, so the prediction equals that of a planner built on
    /// `plan` with the same history, to the rounding of the network's type. Allocation-free.
    ///
    /// # Errors
    /// As [`FeatureEncoder::update_contacts`]; the planner is unchanged on error.
    pub fn update_contacts(&mut self, plan: &ContactPlan, effector: usize) -> Result<(), NetError> {
        let rewritten = self
            .encoder
            .update_contact_rows(plan, effector, self.step)?;
        let Some(((frame, _), at)) = self.cache.valid_for else {
            return Ok(());
        };
        // The cache holds rows `at..at + WINDOW_SAMPLES`, row `r` in slot `r mod WINDOW_SAMPLES`:
        // the rewritten ones among them are at most two runs of consecutive slots.
        let re = self.encoder.row_len();
        let mut rows = rewritten.start.max(at)..rewritten.end.min(at + WINDOW_SAMPLES);
        while !rows.is_empty() {
            let slot = rows.start % WINDOW_SAMPLES;
            let n = rows.len().min(WINDOW_SAMPLES - slot);
            let dst = &mut self.cache.window[slot * re..(slot + n) * re];
            if let Err(e) = self.encoder.contact_rows_local(&frame, rows.start, dst) {
                self.cache.valid_for = None;
                return Err(e);
            }
            rows.start += n;
        }
        Ok(())
    }

    /// Features and prediction at the current step (no kinematics): returns the prediction in
    /// the current pattern's local frame. Allocation-free. This is the planner's own per-step
    /// cost.
    ///
    /// The features are those of [`FeatureEncoder::encode`] (bit for bit), updated
    /// incrementally within a motion pattern, and the prediction is
    /// [`CentroidalNet::predict`] on them to the rounding of the network's type (the crate
    /// docs' section "The learned planner" says how it is evaluated). A prediction that is not
    /// finite is [`NetError::NonFinite`] with `what` = `"network output"`, as for `predict`.
    pub fn predict(&mut self) -> Result<&[f64; OUTPUT_DIM], NetError> {
        let last = self.refresh_features()?;
        let sd = self.encoder.layout().step_dim();
        let i = self.step;
        // The ring's slots `head..` are the oldest steps, then `..head`: two runs of whole
        // slots, each contiguous in the ring and in the input.
        let (newer, older) = self.cache.history.split_at(self.head * sd);
        let input = WindowedInput {
            history: [older, newer],
            flag: if last { LAST_PATTERN_FLAG } else { 0.0 },
            window: &self.cache.window,
            first_slot: i % WINDOW_SAMPLES,
            first_row: i,
            runs: self.encoder.all_runs(),
        };
        self.windowed.predict(&input, &mut self.prediction)?;
        Ok(&self.prediction)
    }

    /// Brings the encoded history and the local contact window up to the current step
    /// (incrementally within a pattern, afresh otherwise); returns the pattern's last-pattern
    /// flag.
    fn refresh_features(&mut self) -> Result<bool, NetError> {
        let l = *self.encoder.layout();
        let (nq, nv, sd) = (l.nq, l.nv, l.step_dim());
        let i = self.step;
        let Some(&pattern) = self.encoder.pattern(i) else {
            return Err(NetError::OutOfRange {
                what: "planning step".into(),
                value: i as f64,
                valid: format!("[0, {}] (the encoder's grid)", self.encoder.n_steps()),
            });
        };
        let (frame, last) = pattern;
        let re = self.encoder.row_len();
        let cache = &mut self.cache;
        let (rq, rv) = (&self.ring_q, &self.ring_v);
        let mut encode = |k: usize| {
            let out = &mut cache.history[k * sd..(k + 1) * sd];
            encode_state(
                &l,
                &frame,
                &rq[k * nq..(k + 1) * nq],
                &rv[k * nv..(k + 1) * nv],
                out,
            )?;
            check_finite_f64("features (encoded state)", out)
        };
        // The ring's head is the oldest state; the newest is the one the last step pushed.
        let newest = (self.head + HISTORY_STEPS - 1) % HISTORY_STEPS;
        let incremental = matches!(
            cache.valid_for,
            Some((p, at)) if p == pattern && (at == i || at + 1 == i)
        );
        cache.valid_for = None;
        if incremental {
            encode(newest)?;
        } else {
            for k in 0..HISTORY_STEPS {
                encode(k)?;
            }
        }
        let rows = if incremental {
            i + WINDOW_SAMPLES - 1..i + WINDOW_SAMPLES
        } else {
            i..i + WINDOW_SAMPLES
        };
        for r in rows {
            let slot = &mut cache.window[(r % WINDOW_SAMPLES) * re..][..re];
            self.encoder.contact_rows_local(&frame, r, slot)?;
            check_finite_f64("features (contact window)", slot)?;
        }
        cache.valid_for = Some((pattern, i));
        Ok(last)
    }

    /// One planning step: [`LearnedPlanner::predict`], then the kinematics step towards the
    /// prediction (world axes) at `t_{i+1}`, then record. Allocation-free.
    ///
    /// If the kinematics prescribes the step's target ([`KinematicsStep::prescribed_target`]:
    /// a flight phase that it follows ballistically), the network is not evaluated. The plan
    /// then records the prescribed state with a zero contact wrench, which is what the
    /// centroidal dynamics give with nothing in contact, and the features stay current for
    /// the next step.
    ///
    /// A prediction that is not finite stops the step before the kinematics step is called
    /// ([`NetError::NonFinite`] with `what` = `"network output"`); the planner stays at the
    /// step.
    pub fn step<K: KinematicsStep>(&mut self, kin: &mut K) -> Result<KinematicsStatus, NetError> {
        let i = self.step;
        self.check_can_step()?;
        let kinematics_error = |e: K::Error| NetError::Kinematics {
            step: i,
            source: Box::new(e),
        };
        let time = self.encoder.time(i + 1);
        let frame = self
            .encoder
            .pattern(i)
            .map_or(Isometry3::identity(), |p| p.0);
        let prescribed = kin
            .prescribed_target(time, &self.q, &self.v)
            .map_err(kinematics_error)?;
        let (target, world) = match prescribed {
            Some(target) => (target, self.follow_prescribed(&target, &frame)?),
            None => self.follow_prediction(time, &frame)?,
        };
        let status = kin
            .step(&target, &mut self.q, &mut self.v)
            .map_err(kinematics_error)?;
        if status != KinematicsStatus::Tracked {
            self.status.damped_steps += 1;
        }
        check_finite_f64("q after the kinematics step", &self.q)?;
        check_finite_f64("v after the kinematics step", &self.v)?;
        self.record(&world);
        Ok(status)
    }

    /// Errors unless a step can be taken: after a reset, within the horizon.
    fn check_can_step(&self) -> Result<(), NetError> {
        if self.step >= self.encoder.n_steps() {
            return Err(NetError::OutOfRange {
                what: "planning step (the horizon is exhausted)".into(),
                value: self.step as f64,
                valid: format!("< {} (the encoder's steps)", self.encoder.n_steps()),
            });
        }
        if self.states.is_empty() {
            return Err(NetError::InvalidSetting {
                what: "planner".into(),
                reason: "call reset before step".into(),
            });
        }
        Ok(())
    }

    /// A step whose target the kinematics prescribes (a flight phase, where no contact wrench
    /// acts): the network's prediction would not be used, so it is not evaluated. The features
    /// are kept current for the steps after it, and the plan records the prescribed state with
    /// a zero wrench (world axes).
    fn follow_prescribed(
        &mut self,
        target: &CentroidalTarget,
        frame: &Isometry3<f64>,
    ) -> Result<CentroidalSample, NetError> {
        let (c, l, k) = (target.com, target.linear_momentum, target.angular_momentum);
        check_finite_f64(
            "prescribed target of the kinematics step (time, CoM, momenta)",
            &[target.time, c.x, c.y, c.z, l.x, l.y, l.z, k.x, k.y, k.z],
        )?;
        self.refresh_features()?;
        let world = CentroidalSample {
            com: target.com,
            linear_momentum: target.linear_momentum,
            angular_momentum: target.angular_momentum,
            force: Vector3::zeros(),
            moment: Vector3::zeros(),
        };
        self.prediction = world.to_local(frame);
        self.status.prescribed_steps += 1;
        Ok(world)
    }

    /// A step towards the network's prediction: the kinematics target for `time` and the
    /// prediction, both in world axes.
    fn follow_prediction(
        &mut self,
        time: f64,
        frame: &Isometry3<f64>,
    ) -> Result<(CentroidalTarget, CentroidalSample), NetError> {
        self.predict()?;
        let world = CentroidalSample::from_local(&self.prediction, frame);
        let target = CentroidalTarget {
            time,
            com: world.com,
            linear_momentum: world.linear_momentum,
            angular_momentum: world.angular_momentum,
        };
        Ok((target, world))
    }

    /// Records the step's centroidal sample (world) and the state the kinematics reached, and
    /// pushes that state into the history ring.
    fn record(&mut self, world: &CentroidalSample) {
        let i = self.step;
        self.local.push(self.prediction);
        self.states.push(CentroidalState {
            com: world.com,
            linear_momentum: world.linear_momentum,
            angular_momentum: world.angular_momentum,
        });
        let wrench = Wrench {
            force: world.force,
            moment: world.moment,
        };
        if i == 0 {
            self.wrenches[0] = wrench;
        }
        self.wrenches.push(wrench);
        let (nq, nv) = (self.q.len(), self.v.len());
        self.qs[(i + 1) * nq..(i + 2) * nq].copy_from_slice(&self.q);
        self.vs[(i + 1) * nv..(i + 2) * nv].copy_from_slice(&self.v);
        // Overwrite the oldest state of the ring and advance its head.
        let h = self.head;
        self.ring_q[h * nq..(h + 1) * nq].copy_from_slice(&self.q);
        self.ring_v[h * nv..(h + 1) * nv].copy_from_slice(&self.v);
        self.head = (h + 1) % HISTORY_STEPS;
        self.step += 1;
    }

    /// Resets and runs all `N` steps, then returns the plans (which allocates once, at the end).
    pub fn plan<K: KinematicsStep>(
        &mut self,
        q0: &[f64],
        v0: &[f64],
        initial: &CentroidalState,
        kin: &mut K,
    ) -> Result<LearnedPlan, NetError> {
        let l = *self.encoder.layout();
        check_dimension("kinematics nq", l.nq, kin.nq())?;
        check_dimension("kinematics nv", l.nv, kin.nv())?;
        self.reset(q0, v0, initial)?;
        for _ in 0..self.encoder.n_steps() {
            self.step(kin)?;
        }
        self.finish()
    }

    /// The plans recorded since the last reset.
    pub fn finish(&self) -> Result<LearnedPlan, NetError> {
        let n = self.step;
        let l = self.encoder.layout();
        let invalid = |what: &'static str| {
            move |source| NetError::InvalidPlan {
                what: what.into(),
                source,
            }
        };
        let centroidal = CentroidalTrajectory::new(
            self.encoder.time(0),
            self.encoder.dt(),
            self.states.clone(),
            self.wrenches.clone(),
            None,
        )
        .map_err(invalid("centroidal plan"))?;
        let whole_body = WholeBodyTrajectory::from_flat(
            self.encoder.time(0),
            self.encoder.dt(),
            l.nq,
            l.nv,
            self.qs[..(n + 1) * l.nq].to_vec(),
            self.vs[..(n + 1) * l.nv].to_vec(),
        )
        .map_err(invalid("whole-body plan"))?;
        Ok(LearnedPlan {
            centroidal,
            whole_body,
            local_predictions: self.local.clone(),
            status: self.status,
        })
    }
}

/// Checks a state `(q, v)` of `layout`'s robot (names `what`): sizes, finiteness, and a base
/// quaternion that can be normalised.
fn check_state(
    layout: &FeatureLayout,
    (what_q, what_v): (&str, &str),
    q: &[f64],
    v: &[f64],
) -> Result<(), NetError> {
    check_dimension(what_q, layout.nq, q.len())?;
    check_dimension(what_v, layout.nv, v.len())?;
    check_finite_f64(what_q, q)?;
    check_finite_f64(what_v, v)?;
    base_rotation(q)?;
    Ok(())
}
