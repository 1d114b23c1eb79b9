//! Training data that covers recovery: the optimizer's plans from pushed states along the
//! nominal motions.
//!
//! A network trained on plans that start at rest sees only the states of its nominal motions;
//! online, after a push or its own drift, it is asked from states it never saw. For each
//! training motion, at [`RecoverySettings::starts`] instants drawn uniformly on the grid within
//! [`RecoverySettings::window`] of the motion, the nominal plan's state `(q_k, v_k)` is pushed
//! ([`pushed_velocity`]): the base gains a horizontal velocity `Δv` (world axes; direction
//! uniform, magnitude uniform in `[0, max_speed]`) and every foot keeps its velocity, the leg's
//! joint rates absorbing the push: a stance foot stays where friction holds it, and a foot in
//! swing keeps to its swing (the pushed plan retargets nothing). The optimizer then plans the
//! rest of the motion from `(q_k, v')` with the same contact plan, via points and goal
//! ([`optimize_pushed`]), from the optimizer's default guess or, with
//! [`RecoverySettings::warm_start`], from the nominal plan's tail
//! ([`kinodynamic_opt::KinodynamicOptimizer::warm_start`]). The samples are the nominal
//! plan's before instant `k` (recorded with it) and the new plan's from `k` on, their history
//! read across the push, so the network sees the push in its history and the optimizer's
//! answer to it as its target.

use centroidal_dynamics::{CentroidalTrajectory, ContactForces, WholeBodyTrajectory};
use centroidal_net::{Dataset, append_samples_from};
use diff_ik::DiffIk;
use kinodynamic_opt::{MotionDescription, SolverSettings};
use nalgebra::{DMatrix, DVector, Vector3};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

use crate::error::ExperimentError;
use crate::learned;
use crate::motions::Motion;
use crate::original::{OptimizedMotion, optimize_adjusted, optimizer_start};
use crate::robot_setup::RobotSetup;
use crate::summary::Family;

/// Which training motions are pushed, where and how hard.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RecoverySettings {
    /// The families whose training motions are pushed (the others' datasets are their
    /// nominal plans only).
    pub families: Vec<Family>,
    /// Pushed starts per training motion.
    pub starts: usize,
    /// Largest horizontal velocity a push gives the base (m/s).
    pub max_speed: f64,
    /// The part of each motion the push instants are drawn from, as fractions of its
    /// duration `(from, to)`, `0 <= from < to <= 1`.
    pub window: (f64, f64),
    /// Linearize each pushed plan's first subproblem around the nominal plan's tail instead
    /// of the optimizer's default guess. Warm-started, a restarted jump continues its own
    /// plan, which from the default guess it does not; a restarted walk, though, keeps closer
    /// to its plan from the default guess (the README's online section has the numbers).
    #[serde(default)]
    pub warm_start: bool,
}

impl Default for RecoverySettings {
    fn default() -> Self {
        Self {
            families: vec![Family::Walk],
            starts: 2,
            max_speed: 0.1,
            window: (0.1, 0.9),
            warm_start: false,
        }
    }
}

impl RecoverySettings {
    /// Checks the settings.
    ///
    /// # Errors
    /// [`ExperimentError::InvalidOption`] for no start, a speed that is not finite and
    /// positive, or a window outside `[0, 1]` or empty.
    pub fn validate(&self) -> Result<(), ExperimentError> {
        let invalid = |reason: String| {
            Err(ExperimentError::InvalidOption {
                name: "recovery-data",
                reason,
            })
        };
        let (from, to) = self.window;
        if self.families.is_empty() {
            invalid("no family to push".into())
        } else if self.starts == 0 {
            invalid("at least one pushed start per motion".into())
        } else if !(self.max_speed.is_finite() && self.max_speed > 0.0) {
            invalid(format!(
                "push speed {} is not finite and positive",
                self.max_speed
            ))
        } else if !(0.0 <= from && from < to && to <= 1.0) {
            invalid(format!(
                "window ({from}, {to}) is not within [0, 1] and non-empty"
            ))
        } else {
            Ok(())
        }
    }
}

/// One push: at grid step `step` the base gains `velocity` (world, m/s, horizontal).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Push {
    /// Grid step of the push.
    pub step: usize,
    /// The base's velocity change (world axes, m/s).
    pub velocity: Vector3<f64>,
}

/// What the pushed starts of a dataset gave.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct RecoveryCounts {
    /// Pushed starts tried.
    pub starts: usize,
    /// Of those, plans that converged and were recorded.
    pub recorded: usize,
    /// Samples they added.
    pub samples: usize,
}

impl std::ops::AddAssign for RecoveryCounts {
    fn add_assign(&mut self, other: Self) {
        self.starts += other.starts;
        self.recorded += other.recorded;
        self.samples += other.samples;
    }
}

/// The pushes of a motion of `samples` grid samples, drawn from `rng` (see
/// [`RecoverySettings`]): at samples from 1 to `samples − 2`, so that each pushed plan has a
/// step to plan.
pub fn draw_pushes(settings: &RecoverySettings, samples: usize, rng: &mut ChaCha8Rng) -> Vec<Push> {
    let (from, to) = settings.window;
    let first = ((from * samples as f64).ceil() as usize).max(1);
    let last = ((to * samples as f64).floor() as usize).min(samples.saturating_sub(2));
    (0..settings.starts)
        .filter_map(|_| {
            let step = (first <= last).then(|| rng.random_range(first..=last))?;
            let angle = rng.random_range(-std::f64::consts::PI..std::f64::consts::PI);
            let speed = rng.random_range(0.0..=settings.max_speed);
            Some(Push {
                step,
                velocity: Vector3::new(angle.cos(), angle.sin(), 0.0) * speed,
            })
        })
        .collect()
}

/// The velocity `v'` of the state `(q, v)` pushed by `dv` (world): the base's linear velocity
/// (base axes in `v`) gains `Rᵀ Δv`, and each foot keeps its velocity, its leg's joint rates
/// changing by the least-squares solution of `J_leg Δq̇ = −Δv` (`J_leg` the foot's linear
/// Jacobian, world axes, in the columns of the joints that move it). `None` if a leg cannot
/// absorb the push (a residual above 1e-6 m/s: a singular leg).
///
/// # Errors
/// [`ExperimentError::Stage`] for a state the IK rejects.
pub fn pushed_velocity(
    ik: &mut DiffIk,
    q: &[f64],
    v: &[f64],
    dv: &Vector3<f64>,
) -> Result<Option<Vec<f64>>, ExperimentError> {
    let lin = ik
        .linearize(q, v)
        .map_err(|e| ExperimentError::stage("recovery", "pushed state", e))?;
    let mut pushed = v.to_vec();
    let base = lin.base_rotation.transpose() * dv;
    for (p, b) in pushed.iter_mut().zip(base.iter()) {
        *p += b;
    }
    for jac in lin.foot_jacobians {
        let columns: Vec<usize> = (6..jac.ncols())
            .filter(|&c| jac.column(c).norm() > 1e-12)
            .collect();
        if columns.is_empty() {
            return Ok(None);
        }
        let leg = DMatrix::from_fn(3, columns.len(), |r, c| jac[(r, columns[c])]);
        let rhs = DVector::from_column_slice((-dv).as_slice());
        let Ok(rates) = leg.clone().svd(true, true).solve(&rhs, 1e-9) else {
            return Ok(None);
        };
        if (&leg * &rates - &rhs).norm() > 1e-6 {
            return Ok(None);
        }
        for (&c, r) in columns.iter().zip(rates.iter()) {
            pushed[c] += r;
        }
    }
    Ok(Some(pushed))
}

/// The optimizer's plan of the rest of `motion` from its nominal plan's state at `push.step`,
/// pushed ([`pushed_velocity`]); `None` if no leg configuration absorbs the push. The plan
/// starts at the push's instant and keeps the contact plan, the via points still ahead and
/// the goal; with `warm_start`, its first subproblem is linearized around the nominal plan's
/// tail.
///
/// # Errors
/// [`ExperimentError::Stage`] if the IK cannot be built or the optimization fails outright.
pub fn optimize_pushed(
    setup: &RobotSetup,
    motion: &Motion,
    nominal: &OptimizedMotion,
    push: &Push,
    settings: &SolverSettings,
    warm_start: bool,
) -> Result<Option<OptimizedMotion>, ExperimentError> {
    let err = |e| ExperimentError::stage("recovery", motion.name.clone(), e);
    let mut start = optimizer_start(setup, motion)?;
    let (Some(q), Some(v)) = (
        nominal.whole_body.q(push.step),
        nominal.whole_body.v(push.step),
    ) else {
        return Ok(None);
    };
    let Some(v) = pushed_velocity(&mut start.ik, q, v, &push.velocity)? else {
        return Ok(None);
    };
    let initial = start.ik.centroidal_state(q, &v).map_err(err)?;
    let t = nominal.whole_body.t0() + push.step as f64 * nominal.whole_body.dt();
    start.q0 = q.to_vec();
    start.v0 = v;
    let tail = move |d: &mut MotionDescription| {
        d.horizon -= t - d.start_time;
        d.start_time = t;
        d.initial_state = initial;
        // A via point at the start would only weigh the fixed initial state.
        d.via_points.retain(|p| p.time > t);
    };
    let warm = warm_start
        .then(|| tail_of(&nominal.centroidal, push.step))
        .transpose()
        .map_err(|e| ExperimentError::stage("recovery", motion.name.clone(), e))?;
    optimize_adjusted(setup, motion, settings, &mut start, tail, warm.as_ref()).map(Some)
}

/// Appends to `dataset` the samples of the pushed starts of `motion` (drawn with `seed`) whose
/// plans converge: the instants from each push on, their history read from the nominal plan
/// before the push and from the pushed plan after it. A pushed start the optimizer does not
/// solve (it fails outright or does not converge) is counted as tried and not recorded.
///
/// # Errors
/// [`ExperimentError::Stage`] if the motion's IK or encoder cannot be built, or the samples do
/// not fit the motion's grid.
pub fn record_pushed(
    setup: &RobotSetup,
    dataset: &mut Dataset,
    motion: &Motion,
    nominal: &OptimizedMotion,
    settings: &RecoverySettings,
    seed: u64,
) -> Result<RecoveryCounts, ExperimentError> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let pushes = draw_pushes(settings, nominal.whole_body.len(), &mut rng);
    let mut counts = RecoveryCounts {
        starts: pushes.len(),
        ..RecoveryCounts::default()
    };
    let encoder = learned::encoder(setup, motion)?;
    for push in &pushes {
        let plan = optimize_pushed(
            setup,
            motion,
            nominal,
            push,
            &setup.solver_settings(),
            settings.warm_start,
        );
        let Ok(Some(plan)) = plan.map(|p| p.filter(|p| p.summary.converged)) else {
            continue;
        };
        let (whole_body, centroidal) = joined(nominal, &plan, push.step)
            .map_err(|e| ExperimentError::stage("recovery", motion.name.clone(), e))?;
        let before = dataset.len();
        append_samples_from(dataset, &encoder, &whole_body, &centroidal, push.step)
            .map_err(|e| ExperimentError::stage("recovery", motion.name.clone(), e))?;
        counts.recorded += 1;
        counts.samples += dataset.len() - before;
    }
    Ok(counts)
}

/// The nominal plan's samples before `step` followed by `pushed`'s (which starts at `step`).
fn joined(
    nominal: &OptimizedMotion,
    pushed: &OptimizedMotion,
    step: usize,
) -> Result<(WholeBodyTrajectory, CentroidalTrajectory), centroidal_dynamics::CentroidalError> {
    let (a, b) = (&nominal.whole_body, &pushed.whole_body);
    let (nq, nv) = (a.nq(), a.nv());
    let mut q = a.positions_flat()[..step * nq].to_vec();
    q.extend_from_slice(b.positions_flat());
    let mut v = a.velocities_flat()[..step * nv].to_vec();
    v.extend_from_slice(b.velocities_flat());
    let whole_body = WholeBodyTrajectory::from_flat(a.t0(), a.dt(), nq, nv, q, v)?;
    let (c, d) = (&nominal.centroidal, &pushed.centroidal);
    let mut states = c.states()[..step].to_vec();
    states.extend_from_slice(d.states());
    let mut wrenches = c.wrenches()[..step].to_vec();
    wrenches.extend_from_slice(d.wrenches());
    let centroidal = CentroidalTrajectory::new(c.t0(), c.dt(), states, wrenches, None)?;
    Ok((whole_body, centroidal))
}

/// The samples of `plan` from `step` on (with their contact forces), starting at its time.
fn tail_of(
    plan: &CentroidalTrajectory,
    step: usize,
) -> Result<CentroidalTrajectory, centroidal_dynamics::CentroidalError> {
    let forces = plan
        .forces()
        .map(|f| {
            ContactForces::new(
                f.effectors().to_vec(),
                f.samples().get(step..).unwrap_or_default().to_vec(),
            )
        })
        .transpose()?;
    CentroidalTrajectory::new(
        plan.time(step),
        plan.dt(),
        plan.states().get(step..).unwrap_or_default().to_vec(),
        plan.wrenches().get(step..).unwrap_or_default().to_vec(),
        forces,
    )
}
