//! The feature encoder (shared by dataset generation and the planner) and the learned planner
//! loop at 100 Hz (§III, Fig. 3 right).
//!
//! # Contact and pattern queries
//!
//! [`centroidal_dynamics::ContactPlan::next_contact`] answers "where and in how long is the
//! current or next contact" (time 0 while in contact), which is exactly the feature. Because a
//! query costs a binary search and the window has 101 × E samples per step, the encoder
//! evaluates it once per grid instant at construction (a table from `t0 − 50·dt` to
//! `t0 + (N + 50)·dt`, world frame); [`FeatureEncoder::encode`] then only transforms
//! 101 × E rows into the current pattern's frame. After an effector's last lift-off there is
//! no next contact: the encoder then uses the last contact's location and a time of 0 (a foot
//! that stays up).
//! Window samples before `t0` repeat the contacts at `t0` (the robot is taken to have stood
//! as at `t0`, consistent with the history padding).
//!
//! The current motion pattern at `t` is the one active at `t`; in a gap between patterns (or
//! before the first, after the last) it is the nearest pattern that started before `t` (or the
//! first pattern if none did).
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
//! # The contact window in the first layer
//!
//! The window is 1616 of Solo12's 1977 inputs, and most of it repeats: a foot's contact
//! location changes only at lift-off and touchdown, and its time until contact is zero in
//! contact and falls by `dt` per sample in swing. The planner therefore does not standardise
//! the window: it folds the standardisation into the first layer's weights and takes their
//! product with the window over runs of samples, two prefix sums per run (module
//! `window_runs`, which gives the equations). The encoder finds the runs once, in its
//! world-frame contact table. The prediction equals [`CentroidalNet::predict`] on the encoded
//! features to the rounding of the network's type; `tests/integration/planner.rs` checks both
//! over a rollout through every pattern.

use std::sync::Arc;

use centroidal_dynamics::{
    CentroidalState, CentroidalTarget, CentroidalTrajectory, ContactPlan, KinematicsStatus,
    KinematicsStep, MotionPatterns, WholeBodyTrajectory, Wrench,
};
use nalgebra::{Isometry3, Vector3};

use crate::error::{NetError, check_finite_f64, check_len};
use crate::features::{
    CONTACT_ENTRIES, CentroidalSample, FeatureLayout, HISTORY_STEPS, LAST_PATTERN_FLAG, OUTPUT_DIM,
    WINDOW_AHEAD, WINDOW_BACK, WINDOW_SAMPLES, encode_state,
};
use crate::network::CentroidalNet;
use crate::scalar::Scalar;
use crate::window_runs::{Run, WindowedNet, contact_runs};

/// Encodes the network input of §III-B for one contact plan and its motion patterns on a
/// fixed grid `t_i = t0 + i·dt`, `i = 0..=n_steps`.
#[derive(Clone, Debug)]
pub struct FeatureEncoder {
    layout: FeatureLayout,
    t0: f64,
    dt: f64,
    n_steps: usize,
    /// Row `r` = grid instant `r − WINDOW_BACK`: per effector `[x, y, z, time until]` (world).
    contacts: Vec<f64>,
    /// Per effector, the runs of rows of `contacts` with the same location and swing state.
    runs: Vec<Vec<Run>>,
    /// Per grid instant `0..=n_steps`: (pattern frame, last flag).
    frames: Vec<(Isometry3<f64>, bool)>,
}

impl FeatureEncoder {
    /// Precomputes the contact table and the pattern of every grid instant.
    pub fn new(
        layout: FeatureLayout,
        plan: &ContactPlan,
        patterns: &MotionPatterns,
        t0: f64,
        dt: f64,
        n_steps: usize,
    ) -> Result<Self, NetError> {
        check_len("contact plan effectors", plan.len(), layout.n_effectors)?;
        if patterns.is_empty() {
            return Err(NetError::InvalidSetting {
                name: "motion patterns",
                reason: "at least one motion pattern is required".into(),
            });
        }
        if !(t0.is_finite() && dt.is_finite() && dt > 0.0) {
            return Err(NetError::InvalidSetting {
                name: "time grid",
                reason: format!("t0 {t0}, dt {dt}"),
            });
        }
        let e_n = layout.n_effectors;
        let rows = n_steps + 1 + WINDOW_BACK + WINDOW_AHEAD;
        let mut contacts = vec![0.0; rows * e_n * CONTACT_ENTRIES];
        // The rows' times only grow: each effector's phases are searched from the last row's.
        let mut cursors = vec![0; e_n];
        for r in 0..rows {
            // Before t0 the robot is taken to have been standing as at t0.
            let t = t0 + (r as f64 - WINDOW_BACK as f64).max(0.0) * dt;
            for (e, cursor) in cursors.iter_mut().enumerate() {
                let row = &mut contacts[(r * e_n + e) * CONTACT_ENTRIES..][..CONTACT_ENTRIES];
                let next = plan.effector(e).and_then(|c| c.around_from(t, cursor).next);
                let (p, tu) = match next {
                    Some(nc) => (nc.position, nc.time_until),
                    None => match plan.effector(e).and_then(|c| c.phases().last()) {
                        Some(last) => (last.position(), 0.0),
                        None => (Vector3::zeros(), 0.0),
                    },
                };
                row[..3].copy_from_slice(p.as_slice());
                row[3] = tu;
            }
        }
        let list = patterns.patterns();
        let frames = (0..=n_steps)
            .map(|i| {
                let t = t0 + i as f64 * dt;
                let k = patterns.active_index(t).unwrap_or_else(|| {
                    list.iter()
                        .rposition(|p| p.start() <= t)
                        .unwrap_or_default()
                });
                let p = &list[k.min(list.len() - 1)];
                (p.frame().isometry(), p.is_last())
            })
            .collect();
        let runs = (0..e_n).map(|e| contact_runs(&contacts, e_n, e)).collect();
        Ok(FeatureEncoder {
            layout,
            t0,
            dt,
            n_steps,
            contacts,
            runs,
            frames,
        })
    }

    /// The layout.
    pub fn layout(&self) -> &FeatureLayout {
        &self.layout
    }

    /// Number of steps of the grid (instants `0..=n_steps`).
    pub fn n_steps(&self) -> usize {
        self.n_steps
    }

    /// Time of instant `i`.
    pub fn time(&self, i: usize) -> f64 {
        self.t0 + i as f64 * self.dt
    }

    /// The current pattern's frame (local → world) and last flag at instant `i`.
    pub fn pattern(&self, i: usize) -> Option<&(Isometry3<f64>, bool)> {
        self.frames.get(i)
    }

    /// Writes the input of instant `i` into `out` (`layout.width()` entries). `history(s)`
    /// returns `(q, v)` (world, Pinocchio layout) of step `i − 9 + s`, `s = 0..10`; the caller
    /// decides what precedes the start (the planner repeats the initial state).
    /// Allocation-free.
    pub fn encode<'h>(
        &self,
        i: usize,
        history: impl Fn(usize) -> (&'h [f64], &'h [f64]),
        out: &mut [f64],
    ) -> Result<(), NetError> {
        let l = &self.layout;
        check_len("features", out.len(), l.width())?;
        let Some(&(frame, last)) = self.frames.get(i) else {
            return Err(NetError::SizeMismatch {
                what: "step index (beyond the encoder's grid)",
                got: i,
                expected: self.n_steps,
            });
        };
        let sd = l.step_dim();
        for s in 0..HISTORY_STEPS {
            let (q, v) = history(s);
            encode_state(l, &frame, q, v, &mut out[s * sd..(s + 1) * sd])?;
        }
        let c0 = l.contact_columns().start;
        let block = WINDOW_SAMPLES * self.row_len();
        self.contact_rows_local(&frame, i, &mut out[c0..c0 + block])?;
        out[l.flag_column()] = if last { LAST_PATTERN_FLAG } else { 0.0 };
        Ok(())
    }
}

impl FeatureEncoder {
    /// Entries per contact-table row: `CONTACT_ENTRIES` per effector.
    fn row_len(&self) -> usize {
        self.layout.n_effectors * CONTACT_ENTRIES
    }

    /// The runs of effector `e`'s contact rows (empty for an effector the layout lacks).
    fn runs(&self, e: usize) -> &[Run] {
        self.runs.get(e).map_or(&[], Vec::as_slice)
    }

    /// Contact-table rows `first..first + dst.len() / row_len` (row `r` is grid instant
    /// `r − WINDOW_BACK`, so the window of instant `i` is rows `i..i + WINDOW_SAMPLES`) moved
    /// into `frame`: locations `Rᵀ (p − o)`, times unchanged.
    fn contact_rows_local(
        &self,
        frame: &Isometry3<f64>,
        first: usize,
        dst: &mut [f64],
    ) -> Result<(), NetError> {
        let start = first * self.row_len();
        let Some(src) = self.contacts.get(start..start + dst.len()) else {
            return Err(NetError::SizeMismatch {
                what: "contact-table rows",
                got: start + dst.len(),
                expected: self.contacts.len(),
            });
        };
        // Rᵀ and the origin once; then 9 multiply-adds per contact entry.
        let rt = frame.rotation.to_rotation_matrix().into_inner().transpose();
        let o = frame.translation.vector;
        for (dst, row) in dst
            .chunks_exact_mut(CONTACT_ENTRIES)
            .zip(src.chunks_exact(CONTACT_ENTRIES))
        {
            let d = [row[0] - o.x, row[1] - o.y, row[2] - o.z];
            for (k, dk) in dst.iter_mut().take(3).enumerate() {
                *dk = rt[(k, 0)] * d[0] + rt[(k, 1)] * d[1] + rt[(k, 2)] * d[2];
            }
            dst[3] = row[3];
        }
        Ok(())
    }
}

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
    /// The network, for its input and output standardisations (shared by clones).
    net: Arc<CentroidalNet<T>>,
    windowed: WindowedNet<T>,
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
            windowed: WindowedNet::new(&net, &l)?,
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
            net: Arc::new(net),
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
        check_len("q0", q0.len(), l.nq)?;
        check_len("v0", v0.len(), l.nv)?;
        check_finite_f64("q0", q0)?;
        check_finite_f64("v0", v0)?;
        crate::features::base_rotation(q0)?;
        if !initial.is_finite() {
            return Err(NetError::NonFinite {
                what: "initial centroidal state",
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
        self.states.push(*initial);
        self.wrenches.push(Wrench::zero());
        self.status = RolloutStatus::default();
        Ok(())
    }

    /// Features and prediction at the current step (no kinematics): returns the prediction in
    /// the current pattern's local frame. Allocation-free. This is the planner's own per-step
    /// cost.
    ///
    /// The features are those of [`FeatureEncoder::encode`] (bit for bit), updated
    /// incrementally within a motion pattern; the contact window enters the first layer over
    /// runs of equal samples (see the module docs).
    pub fn predict(&mut self) -> Result<&[f64; OUTPUT_DIM], NetError> {
        let last = self.refresh_features()?;
        let l = *self.encoder.layout();
        let sd = l.step_dim();
        let i = self.step;
        let cache = &self.cache;
        // Standardise the history and the flag into the dense input; the window goes to the
        // first layer as it is (module `window_runs`).
        let simd = self.windowed.arch();
        let net = &self.net;
        let x = self.windowed.dense_input_mut();
        // The ring's slots `head..` are the oldest steps, then `..head`: two runs of whole
        // slots, each contiguous in the ring and in the input.
        let (newer, older) = cache.history.split_at(self.head * sd);
        let split = older.len();
        net.standardize_input(simd, 0, older, &mut x[..split])?;
        net.standardize_input(simd, split, newer, &mut x[split..HISTORY_STEPS * sd])?;
        let flag = [if last { LAST_PATTERN_FLAG } else { 0.0 }];
        let (fc, c0) = (l.flag_column(), l.contact_columns().start);
        net.standardize_input(simd, fc, &flag, &mut x[c0..c0 + 1])?;
        let encoder = &self.encoder;
        let y = self
            .windowed
            .forward(&cache.window, i % WINDOW_SAMPLES, i, |e| encoder.runs(e))?;
        net.destandardize_output(y, &mut self.prediction)?;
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
            return Err(NetError::SizeMismatch {
                what: "step index (beyond the encoder's grid)",
                got: i,
                expected: self.encoder.n_steps(),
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
    pub fn step<K: KinematicsStep>(&mut self, kin: &mut K) -> Result<KinematicsStatus, NetError> {
        let i = self.step;
        if i >= self.encoder.n_steps() {
            return Err(NetError::SizeMismatch {
                what: "steps (the planner's horizon is exhausted)",
                got: i + 1,
                expected: self.encoder.n_steps(),
            });
        }
        if self.states.is_empty() {
            return Err(NetError::InvalidSetting {
                name: "planner",
                reason: "call reset before step".into(),
            });
        }
        let kinematics_error = |e: K::Error| NetError::Kinematics {
            step: i,
            source: Box::new(e),
        };
        let time = self.encoder.time(i + 1);
        let prescribed = kin
            .prescribed_target(time, &self.q, &self.v)
            .map_err(kinematics_error)?;
        let frame = match self.encoder.pattern(i) {
            Some(p) => p.0,
            None => Isometry3::identity(),
        };
        let (target, world) = match prescribed {
            // The kinematics follows the centroidal dynamics (a flight phase, where no contact
            // wrench acts): the network's prediction would not be used. The features are kept
            // current for the steps after it, and the plan records the prescribed state.
            Some(target) => {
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
                self.prediction = world.to_local(&frame);
                self.status.prescribed_steps += 1;
                (target, world)
            }
            None => {
                self.predict()?;
                let world = CentroidalSample::from_local(&self.prediction, &frame);
                let target = CentroidalTarget {
                    time,
                    com: world.com,
                    linear_momentum: world.linear_momentum,
                    angular_momentum: world.angular_momentum,
                };
                (target, world)
            }
        };
        let status = kin
            .step(&target, &mut self.q, &mut self.v)
            .map_err(kinematics_error)?;
        if status != KinematicsStatus::Tracked {
            self.status.damped_steps += 1;
        }
        check_finite_f64("q after the kinematics step", &self.q)?;
        check_finite_f64("v after the kinematics step", &self.v)?;
        // Record.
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
        // Push into the ring: overwrite the oldest, advance the head.
        let h = self.head;
        self.ring_q[h * nq..(h + 1) * nq].copy_from_slice(&self.q);
        self.ring_v[h * nv..(h + 1) * nv].copy_from_slice(&self.v);
        self.head = (h + 1) % HISTORY_STEPS;
        self.step += 1;
        Ok(status)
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
        check_len("kinematics nq", kin.nq(), l.nq)?;
        check_len("kinematics nv", kin.nv(), l.nv)?;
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
        let conv = |e: centroidal_dynamics::CentroidalError| NetError::Corrupt {
            reason: format!("recorded trajectory rejected: {e}"),
        };
        let centroidal = CentroidalTrajectory::new(
            self.encoder.time(0),
            self.encoder.dt,
            self.states.clone(),
            self.wrenches.clone(),
            None,
        )
        .map_err(conv)?;
        let whole_body = WholeBodyTrajectory::from_flat(
            self.encoder.time(0),
            self.encoder.dt,
            l.nq,
            l.nv,
            self.qs[..(n + 1) * l.nq].to_vec(),
            self.vs[..(n + 1) * l.nv].to_vec(),
        )
        .map_err(conv)?;
        Ok(LearnedPlan {
            centroidal,
            whole_body,
            local_predictions: self.local.clone(),
            status: self.status,
        })
    }
}

/// Builds training samples from an optimized motion: for every instant `i < N` of the
/// whole-body plan (on the encoder's grid), the input of instant `i` (history padded with
/// sample 0 before the start) and the target of instant `i + 1`, both in the pattern frame of
/// instant `i` — exactly what the planner sees and predicts.
pub fn append_samples(
    dataset: &mut crate::Dataset,
    encoder: &FeatureEncoder,
    whole_body: &WholeBodyTrajectory,
    centroidal: &CentroidalTrajectory,
) -> Result<(), NetError> {
    let n = whole_body
        .len()
        .min(centroidal.len())
        .min(encoder.n_steps() + 1);
    let mut x = vec![0.0; encoder.layout().width()];
    for i in 0..n.saturating_sub(1) {
        let hist = |s: usize| {
            let k = (i + s).saturating_sub(HISTORY_STEPS - 1);
            (
                whole_body.q(k).unwrap_or(&[]),
                whole_body.v(k).unwrap_or(&[]),
            )
        };
        encoder.encode(i, hist, &mut x)?;
        let frame = encoder.pattern(i).map_or(Isometry3::identity(), |p| p.0);
        let s = &centroidal.states()[i + 1];
        let w = &centroidal.wrenches()[i + 1];
        let y = CentroidalSample {
            com: s.com,
            linear_momentum: s.linear_momentum,
            angular_momentum: s.angular_momentum,
            force: w.force,
            moment: w.moment,
        }
        .to_local(&frame);
        dataset.push(&x, &y)?;
    }
    Ok(())
}
