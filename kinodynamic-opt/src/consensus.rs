//! The kino-dynamic consensus: the centroidal dynamics and a whole-body kinematics solver
//! iterated until they agree.
//!
//! The kinematics is any [`TrajectoryKinematics`] (diff-ik implements it): it tracks the
//! centroidal plan from the initial configuration and returns the whole-body motion and the
//! centroidal state that motion has, `(com(q_t), A_g(q_t) v_t)`. The loop interleaves the
//! sequential convex approximation of the dynamics with the consensus, one dynamics subproblem
//! per kinematics pass:
//!
//! ```text
//! y ← subproblem(first-pass costs, linearized at the initial guess; coarse)
//! repeat:
//!     (q, v), h_kin ← kinematics(plan of y)
//!     stop if y is not coarse and
//!          exact dynamics residual of y <= dynamics_tolerance and
//!          max_t ‖x_t − com(q_t)‖, ‖l_t − (A_g v)_lin‖, ‖k_t − (A_g v)_ang‖ <= their tolerances
//!     y ← subproblem(consensus costs towards h_kin, linearized at y;
//!                    CoM held if the CoM and linear momentum agree, else free to follow)
//! ```
//!
//! The kinematics follows the dynamics' CoM and linear momentum closely (they are the targets of
//! its strongest task); what the dynamics must learn from it is the angular momentum that the
//! legs' motion makes, which the consensus terms pull the next subproblem towards. That
//! subproblem holds the CoM (see [`crate::dynamics`]), so its angular dynamics is exact and it
//! ends the dynamics' approximation at the same time. When the CoM or the linear momentum
//! disagree beyond their tolerances, the CoM is released (proximal weight
//! `warm_trust_region_weight`, growing) to follow the kinematics. The returned whole-body plan is
//! the kinematics of the returned centroidal plan, so the reported consensus residual is the one
//! between the two outputs.
//!
//! With [`SolverSettings::local_optimum`] set, trust-region steps follow the converged pair
//! (see [`crate::local_optimum`]); each accepted step is again a pair in consensus, with a
//! lower objective.

use std::time::Instant;

use centroidal_dynamics::validate::{check_dimension, check_finite};
use centroidal_dynamics::{
    CentroidalState, CentroidalTrajectory, ContactPlan, DynamicsResidual, HeadingProfile,
    KinematicsStatus, MotionPatterns, TrackedMotion, TrajectoryKinematics, WholeBodyTrajectory,
    Worst, Wrench,
};
use serde::{Deserialize, Serialize};

use crate::local_optimum::{Judge, LocalOptimumReport, LocalOptimumSettings, refine};
use crate::{
    ConsensusStatus, DynamicsOptimizer, DynamicsStatus, KinoError, MotionDescription,
    SolverSettings, Subproblem, Timings,
};

/// How far the dynamics and the kinematics disagree over a whole trajectory: the largest
/// Euclidean norm over the samples of each difference, and the sample where it occurs.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct ConsensusResidual {
    /// `max_t ‖x_dyn,t − com(q_t)‖` (m).
    pub com: Worst,
    /// `max_t ‖l_dyn,t − (A_g(q_t) v_t)_lin‖` (kg·m/s).
    pub linear_momentum: Worst,
    /// `max_t ‖k_dyn,t − (A_g(q_t) v_t)_ang‖` (kg·m²/s).
    pub angular_momentum: Worst,
}

impl ConsensusResidual {
    /// The residual between `dynamics` and `achieved` (one state per sample).
    #[must_use]
    pub fn between(dynamics: &[CentroidalState], achieved: &[CentroidalState]) -> Self {
        let mut r = Self::default();
        for (i, (d, a)) in dynamics.iter().zip(achieved).enumerate() {
            record(&mut r.com, (d.com - a.com).norm(), i);
            record(
                &mut r.linear_momentum,
                (d.linear_momentum - a.linear_momentum).norm(),
                i,
            );
            record(
                &mut r.angular_momentum,
                (d.angular_momentum - a.angular_momentum).norm(),
                i,
            );
        }
        r
    }

    /// The largest ratio of a residual to its tolerance in `settings` (at most 1: consensus).
    #[must_use]
    pub fn relative(&self, settings: &SolverSettings) -> f64 {
        let ratio = |w: &Worst, tol: f64| {
            if w.value.is_nan() {
                f64::INFINITY
            } else {
                w.value / tol
            }
        };
        ratio(&self.com, settings.consensus_com_tolerance)
            .max(ratio(
                &self.linear_momentum,
                settings.consensus_linear_momentum_tolerance,
            ))
            .max(ratio(
                &self.angular_momentum,
                settings.consensus_angular_momentum_tolerance,
            ))
    }
}

fn record(w: &mut Worst, value: f64, step: usize) {
    if value > w.value || (value.is_nan() && !w.value.is_nan()) {
        w.value = value;
        w.step = Some(step);
    }
}

/// One iteration of the consensus loop: a subproblem, then the kinematics of its plan.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct ConsensusIteration {
    /// The dynamics subproblem.
    pub subproblem: Subproblem,
    /// The consensus residual between its plan and the kinematics of it (`None` if no
    /// kinematics pass followed: the subproblem was not solved, or it is a trust-region step,
    /// or a restoration whose iterate the exact dynamics or the objective already rejected).
    pub consensus: Option<ConsensusResidual>,
    /// How the kinematics pass ended (`None` if none followed, as for `consensus`).
    pub kinematics: Option<KinematicsStatus>,
    /// Wall time of the kinematics pass (s).
    pub kinematics_time: f64,
}

/// A kino-dynamic plan: the centroidal plan and the whole-body plan that agrees with it, with
/// the motion description's contacts and patterns, statuses, residuals and timings.
///
/// Everything is on the grid `t_i = t_0 + i·dt`, `i = 0..=N`, world axes, SI units.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct KinodynamicPlan {
    /// The centroidal plan: `x, l, k` per sample, the contact forces (force, CoP, yaw torque
    /// of each effector in contact) and, per sample, the contact wrench sum about the CoM
    /// (gravity excluded), which a whole-body controller feeds forward.
    pub centroidal: CentroidalTrajectory,
    /// The whole-body plan `q, v` per sample: the kinematics of `centroidal`.
    pub whole_body: WholeBodyTrajectory,
    /// The contact plan (with the description's overrides applied).
    pub contact_plan: ContactPlan,
    /// The motion patterns of the description.
    pub motion_patterns: MotionPatterns,
    /// How the consensus ended.
    pub status: ConsensusStatus,
    /// How the last kinematics pass of the returned plan ended.
    pub kinematics_status: KinematicsStatus,
    /// The exact dynamics residual of `centroidal` (SI max-norm over the CoM, linear and
    /// angular momentum updates, cross products evaluated exactly).
    pub dynamics_residual: f64,
    /// Residuals and constraint violations of `centroidal` from the centroidal-dynamics checker.
    pub dynamics_check: DynamicsResidual,
    /// The objective of the kino-dynamic problem at the returned pair: the cost of eq. (2a)
    /// (every term of [`CostWeights`](crate::CostWeights), as in
    /// [`DynamicsSolution::objective`](crate::DynamicsSolution::objective)) of `centroidal`,
    /// with the consensus terms towards the centroidal state of `whole_body` (`com(q_t)`,
    /// `A_g(q_t) v_t`), the proximal term excluded. Two plans of one description compare by it.
    pub objective: f64,
    /// Conic solves in all: every subproblem of `iterations`, and one more each time a reach
    /// set grew.
    pub conic_solves: usize,
    /// What the trust-region steps to a local optimum did (`None` with the option off, or if
    /// the loop did not converge).
    pub local_optimum: Option<LocalOptimumReport>,
    /// The consensus residual between `centroidal` and `whole_body`.
    pub consensus_residual: ConsensusResidual,
    /// Every iteration of the loop.
    pub iterations: Vec<ConsensusIteration>,
    /// Time spent, end to end.
    pub timings: Timings,
}

impl KinodynamicPlan {
    /// The per-sample contact wrench sums about the CoM (gravity excluded; world axes, N and
    /// N·m): the reference wrench of a whole-body controller.
    #[must_use]
    pub fn reference_wrenches(&self) -> &[Wrench] {
        self.centroidal.wrenches()
    }

    /// Writes the plan as compact JSON.
    ///
    /// # Errors
    /// [`KinoError::Parse`] if serialization fails (it does not for plans built here).
    pub fn to_json(&self) -> Result<String, KinoError> {
        serde_json::to_string(self).map_err(|e| KinoError::Parse {
            format: "JSON",
            message: e.to_string(),
        })
    }

    /// Reads a plan from JSON; the trajectories are validated as by their constructors.
    ///
    /// # Errors
    /// [`KinoError::Parse`].
    pub fn from_json(text: &str) -> Result<Self, KinoError> {
        serde_json::from_str(text).map_err(|e| KinoError::Parse {
            format: "JSON",
            message: e.to_string(),
        })
    }
}

/// The kino-dynamic optimizer of one motion description.
#[derive(Debug)]
pub struct KinodynamicOptimizer {
    dynamics: DynamicsOptimizer,
    patterns: MotionPatterns,
    initial: CentroidalState,
}

/// A candidate output: a centroidal plan, its kinematics and their residuals.
struct Pair {
    centroidal: CentroidalTrajectory,
    check: DynamicsResidual,
    residual: f64,
    motion: TrackedMotion,
    consensus: ConsensusResidual,
    merit: f64,
    /// The objective, consensus terms towards `motion` included.
    objective: f64,
}

impl Pair {
    /// The pair of the dynamics' current iterate and its kinematics `motion`.
    fn of_current(
        dynamics: &mut DynamicsOptimizer,
        (centroidal, check, residual): (CentroidalTrajectory, DynamicsResidual, f64),
        motion: TrackedMotion,
        merit: f64,
    ) -> Self {
        let objective = dynamics.objective(Some(&motion.achieved));
        let consensus = ConsensusResidual::between(centroidal.states(), &motion.achieved);
        Self {
            centroidal,
            check,
            residual,
            motion,
            consensus,
            merit,
            objective,
        }
    }
}

/// Where every kinematics pass starts: the contact plan, the heading and the initial
/// configuration.
struct Start<'a> {
    plan: &'a ContactPlan,
    heading: Option<&'a HeadingProfile>,
    q0: &'a [f64],
    v0: &'a [f64],
}

impl Start<'_> {
    /// Tracks `reference` from the start, checking the [`TrajectoryKinematics`] contract.
    fn track<K: TrajectoryKinematics>(
        &self,
        kinematics: &mut K,
        reference: &CentroidalTrajectory,
    ) -> Result<TrackedMotion, KinoError> {
        track(
            kinematics,
            reference,
            self.plan,
            self.heading,
            self.q0,
            self.v0,
        )
    }
}

/// The consensus loop's state between its iterations.
struct Run {
    iterations: Vec<ConsensusIteration>,
    best: Option<Pair>,
    /// The kinematics' achieved states, which the next subproblem's consensus terms pull
    /// towards (`None` before the first kinematics pass).
    tracking: Option<Vec<CentroidalState>>,
    status: ConsensusStatus,
    /// Number of subproblems so far whose CoM was released to follow the kinematics.
    free_steps: i32,
    /// Whether the next subproblem's CoM follows the kinematics.
    follow: bool,
    local_optimum: Option<LocalOptimumReport>,
    timings: Timings,
}

impl Run {
    fn new(timings: Timings) -> Self {
        Self {
            iterations: Vec::new(),
            best: None,
            tracking: None,
            status: ConsensusStatus::MaxIterations,
            free_steps: 0,
            follow: false,
            local_optimum: None,
            timings,
        }
    }

    /// The proximal weight of the next subproblem: the dynamics pass's (the CoM held, exact
    /// angular dynamics) unless the CoM must follow the kinematics; then the warm weight,
    /// growing by `β` with every such subproblem.
    fn next_rho(&mut self, settings: &SolverSettings, dynamics: &DynamicsOptimizer) -> f64 {
        if self.follow {
            self.free_steps += 1;
            settings.warm_trust_region_weight
                * settings
                    .trust_region_growth
                    .powi((self.free_steps - 1).min(30))
        } else {
            dynamics.next_rho()
        }
    }
}

/// How far a pair is from agreement: the largest ratio of a residual (consensus or exact
/// dynamics) to its tolerance, at most 1 in consensus. A coarse iterate is only a
/// linearization point: any other pair is better.
fn merit(
    sub: &Subproblem,
    consensus: &ConsensusResidual,
    residual: f64,
    settings: &SolverSettings,
) -> f64 {
    if sub.coarse {
        f64::MAX
    } else {
        consensus
            .relative(settings)
            .max(residual / settings.dynamics_tolerance)
    }
}

fn kinematics_error(e: impl std::fmt::Display) -> KinoError {
    KinoError::Kinematics {
        message: e.to_string(),
    }
}

impl KinodynamicOptimizer {
    /// Validates `description` and sets the dynamics solver up.
    ///
    /// # Errors
    /// As [`DynamicsOptimizer::new`].
    pub fn new(description: &MotionDescription) -> Result<Self, KinoError> {
        Ok(Self {
            dynamics: DynamicsOptimizer::new(description)?,
            patterns: description.motion_patterns.clone(),
            initial: description.initial_state,
        })
    }

    /// The dynamics optimizer.
    #[must_use]
    pub fn dynamics(&self) -> &DynamicsOptimizer {
        &self.dynamics
    }

    /// [`DynamicsOptimizer::warm_start`]: the consensus's first dynamics subproblem is
    /// linearized around `plan`.
    ///
    /// # Errors
    /// As [`DynamicsOptimizer::warm_start`].
    pub fn warm_start(&mut self, plan: &CentroidalTrajectory) -> Result<(), KinoError> {
        self.dynamics.warm_start(plan)
    }

    /// Runs the consensus loop with `kinematics` from the configuration `q0`, `v0` (whose
    /// centroidal state must be the description's initial state, within the consensus
    /// tolerances): one dynamics subproblem, then the kinematics of its plan, until the two
    /// agree (see the [module docs](self)).
    ///
    /// # Errors
    /// [`KinoError::DimensionMismatch`] or [`KinoError::NonFinite`] for a mis-sized or
    /// non-finite `q0`/`v0`, or for a kinematics result that breaks the
    /// [`TrajectoryKinematics`] contract; [`KinoError::Kinematics`] for an error of the
    /// kinematics solver; [`KinoError::InitialFeetOffContacts`] for a foot of `q0` off the
    /// plan's first contacts ([`KinodynamicOptimizer::check_initial_feet`], for a kinematics
    /// solver that gives its feet, [`TrajectoryKinematics::initial_feet`]) and
    /// [`KinoError::InitialStateMismatch`] (both checked before any solve); and as
    /// [`DynamicsOptimizer::solve`].
    pub fn optimize<K: TrajectoryKinematics>(
        &mut self,
        kinematics: &mut K,
        q0: &[f64],
        v0: &[f64],
    ) -> Result<KinodynamicPlan, KinoError> {
        let start = Instant::now();
        // The feet first: a robot standing away from the plan's start is told so by foot,
        // before the centroidal state it then also misses.
        check_dimension("initial configuration q0", kinematics.nq(), q0.len())?;
        check_finite("initial configuration q0", q0)?;
        if let Some(feet) = kinematics.initial_feet(q0).map_err(kinematics_error)? {
            self.check_initial_feet(&feet.feet, feet.contact_height_offset)?;
        }
        self.check_initial(kinematics, q0, v0)?;
        let settings = *self.dynamics.settings();
        let plan = self.dynamics.contact_plan().clone();
        let heading = self.dynamics.heading().cloned();
        let from = Start {
            plan: &plan,
            heading: heading.as_ref(),
            q0,
            v0,
        };
        // The optimizer's setup (in `new`) counts towards this run.
        let mut run = Run::new(self.dynamics.take_timings());
        let setup_before = run.timings.setup;
        self.dynamics.reset()?;
        for j in 0..settings.max_consensus_iterations {
            let rho = run.next_rho(&settings, &self.dynamics);
            let sub = self.dynamics.subproblem(run.tracking.as_deref(), rho)?;
            if !sub.status.is_solved() {
                self.record_failure(&mut run, kinematics, &from, sub, j)?;
                break;
            }
            if self.record_solved(&mut run, kinematics, &from, sub, &settings)? {
                break;
            }
        }
        if let (ConsensusStatus::Converged, Some(options)) = (run.status, settings.local_optimum) {
            self.refine(&mut run, kinematics, &from, &options)?;
        }
        run.timings += self.dynamics.take_timings();
        run.timings.total = start.elapsed().as_secs_f64() + setup_before;
        self.plan_of(run, plan)
    }

    /// Records subproblem `j`, which was not solved and ends the loop. Without a better pair,
    /// the last iterate (or the initial guess) and its kinematics are the result.
    fn record_failure<K: TrajectoryKinematics>(
        &mut self,
        run: &mut Run,
        kinematics: &mut K,
        from: &Start<'_>,
        sub: Subproblem,
        j: usize,
    ) -> Result<(), KinoError> {
        run.status = ConsensusStatus::DynamicsFailed(DynamicsStatus::SubproblemFailed {
            status: sub.status,
            subproblem: j,
        });
        if run.best.is_none() {
            let current = self.dynamics.current()?;
            let t = Instant::now();
            let motion = from.track(kinematics, &current.0)?;
            run.timings.kinematics += t.elapsed().as_secs_f64();
            let pair = Pair::of_current(&mut self.dynamics, current, motion, f64::INFINITY);
            run.best = Some(pair);
        }
        run.iterations.push(ConsensusIteration {
            subproblem: sub,
            consensus: None,
            kinematics: None,
            kinematics_time: 0.0,
        });
        Ok(())
    }

    /// Records a solved subproblem: the kinematics of its plan, their consensus residual and
    /// the best pair so far. Returns whether the pair agrees (the loop ends); otherwise sets
    /// what the next subproblem tracks and whether its CoM follows the kinematics (when the
    /// CoM or the linear momentum disagree beyond their tolerances).
    fn record_solved<K: TrajectoryKinematics>(
        &mut self,
        run: &mut Run,
        kinematics: &mut K,
        from: &Start<'_>,
        sub: Subproblem,
        settings: &SolverSettings,
    ) -> Result<bool, KinoError> {
        let (centroidal, check, residual) = self.dynamics.current()?;
        let t = Instant::now();
        let motion = from.track(kinematics, &centroidal)?;
        let kinematics_time = t.elapsed().as_secs_f64();
        run.timings.kinematics += kinematics_time;
        let t = Instant::now();
        let consensus = ConsensusResidual::between(centroidal.states(), &motion.achieved);
        run.timings.residual += t.elapsed().as_secs_f64();
        run.iterations.push(ConsensusIteration {
            subproblem: sub,
            consensus: Some(consensus),
            kinematics: Some(motion.status),
            kinematics_time,
        });
        let merit = merit(&sub, &consensus, residual, settings);
        let achieved = motion.achieved.clone();
        if run.best.as_ref().is_none_or(|b| merit < b.merit) {
            let current = (centroidal, check, residual);
            run.best = Some(Pair::of_current(&mut self.dynamics, current, motion, merit));
        }
        if merit <= 1.0 {
            run.status = ConsensusStatus::Converged;
            return Ok(true);
        }
        run.follow = consensus.com.value > settings.consensus_com_tolerance
            || consensus.linear_momentum.value > settings.consensus_linear_momentum_tolerance;
        run.tracking = Some(achieved);
        Ok(false)
    }

    /// The plan of the loop's best pair.
    fn plan_of(&self, run: Run, contact_plan: ContactPlan) -> Result<KinodynamicPlan, KinoError> {
        // Unreachable for validated settings (at least one iteration always runs).
        let best = run.best.ok_or_else(|| KinoError::OutOfRange {
            what: "max_consensus_iterations".to_owned(),
            value: 0.0,
            valid: ">= 1".to_owned(),
        })?;
        Ok(KinodynamicPlan {
            objective: best.objective,
            conic_solves: run
                .iterations
                .iter()
                .map(|i| i.subproblem.conic_solves())
                .sum(),
            local_optimum: run.local_optimum,
            centroidal: best.centroidal,
            whole_body: best.motion.whole_body,
            contact_plan,
            motion_patterns: self.patterns.clone(),
            status: run.status,
            kinematics_status: best.motion.status,
            dynamics_residual: best.residual,
            dynamics_check: best.check,
            consensus_residual: best.consensus,
            iterations: run.iterations,
            timings: run.timings,
        })
    }

    /// The trust-region steps from the converged pair, the best pair so far (see
    /// [`crate::local_optimum`]).
    fn refine<K: TrajectoryKinematics>(
        &mut self,
        run: &mut Run,
        kinematics: &mut K,
        from: &Start<'_>,
        options: &LocalOptimumSettings,
    ) -> Result<(), KinoError> {
        let Some(best) = &run.best else {
            return Ok(());
        };
        let objective = best.objective;
        run.tracking = Some(best.motion.achieved.clone());
        let settings = *self.dynamics.settings();
        let mut judge = ConsensusJudge {
            run,
            kinematics,
            from,
            settings,
            candidate: None,
            kinematics_pass: None,
        };
        let report = refine(&mut self.dynamics, options, objective, &mut judge)?;
        run.local_optimum = Some(report);
        Ok(())
    }

    /// Checks `q0`, `v0` and that their centroidal state is the description's initial state,
    /// by tracking the one-sample trajectory of the initial state.
    fn check_initial<K: TrajectoryKinematics>(
        &self,
        kinematics: &mut K,
        q0: &[f64],
        v0: &[f64],
    ) -> Result<(), KinoError> {
        check_dimension("initial configuration q0", kinematics.nq(), q0.len())?;
        check_dimension("initial velocity v0", kinematics.nv(), v0.len())?;
        check_finite("initial configuration q0", q0)?;
        check_finite("initial velocity v0", v0)?;
        let grid = self.dynamics.grid();
        let one = CentroidalTrajectory::new(
            grid.t0(),
            grid.dt(),
            vec![self.initial],
            vec![Wrench::zero()],
            None,
        )?;
        let motion = track(kinematics, &one, self.dynamics.contact_plan(), None, q0, v0)?;
        let consensus = ConsensusResidual::between(&[self.initial], &motion.achieved);
        if consensus.relative(self.dynamics.settings()) > 1.0 {
            return Err(KinoError::InitialStateMismatch {
                com: consensus.com.value,
                linear_momentum: consensus.linear_momentum.value,
                angular_momentum: consensus.angular_momentum.value,
            });
        }
        Ok(())
    }
}

/// The trust-region steps of the consensus: a candidate is acceptable if it is in consensus
/// with its kinematics, and its objective holds the consensus terms towards that kinematics.
struct ConsensusJudge<'a, 'b, K> {
    run: &'a mut Run,
    kinematics: &'a mut K,
    from: &'a Start<'b>,
    settings: SolverSettings,
    /// The last assessed candidate in consensus.
    candidate: Option<Pair>,
    /// The last kinematics pass (consensus residual, status, time), for the record of its
    /// subproblem.
    kinematics_pass: Option<(ConsensusResidual, KinematicsStatus, f64)>,
}

impl<K: TrajectoryKinematics> Judge for ConsensusJudge<'_, '_, K> {
    fn targets(&self) -> Option<&[CentroidalState]> {
        self.run.tracking.as_deref()
    }

    fn record(&mut self, sub: Subproblem) {
        let pass = self.kinematics_pass.take();
        self.run.iterations.push(ConsensusIteration {
            subproblem: sub,
            consensus: pass.map(|p| p.0),
            kinematics: pass.map(|p| p.1),
            kinematics_time: pass.map_or(0.0, |p| p.2),
        });
    }

    fn assess(&mut self, dynamics: &mut DynamicsOptimizer) -> Result<Option<f64>, KinoError> {
        let current = dynamics.current()?;
        let t = Instant::now();
        let motion = self.from.track(self.kinematics, &current.0)?;
        let time = t.elapsed().as_secs_f64();
        self.run.timings.kinematics += time;
        let consensus = ConsensusResidual::between(current.0.states(), &motion.achieved);
        self.kinematics_pass = Some((consensus, motion.status, time));
        let merit = consensus
            .relative(&self.settings)
            .max(current.2 / self.settings.dynamics_tolerance);
        if merit > 1.0 {
            self.candidate = None;
            return Ok(None);
        }
        let pair = Pair::of_current(dynamics, current, motion, merit);
        let objective = pair.objective;
        self.candidate = Some(pair);
        Ok(Some(objective))
    }

    fn accept(&mut self) {
        if let Some(pair) = self.candidate.take() {
            self.run.tracking = Some(pair.motion.achieved.clone());
            self.run.best = Some(pair);
        }
    }
}

/// Tracks `reference` (turning with `heading`, if any) and checks the [`TrajectoryKinematics`]
/// contract: one whole-body sample and one finite achieved state per reference sample.
fn track<K: TrajectoryKinematics>(
    kinematics: &mut K,
    reference: &CentroidalTrajectory,
    plan: &ContactPlan,
    heading: Option<&HeadingProfile>,
    q0: &[f64],
    v0: &[f64],
) -> Result<TrackedMotion, KinoError> {
    let motion = match heading {
        None => kinematics.track(reference, plan, q0, v0),
        Some(h) => kinematics.track_turning(reference, plan, h, q0, v0),
    }
    .map_err(kinematics_error)?;
    check_dimension(
        "whole-body samples returned by the kinematics",
        reference.len(),
        motion.whole_body.len(),
    )?;
    check_dimension(
        "achieved states returned by the kinematics",
        reference.len(),
        motion.achieved.len(),
    )?;
    if let Some(index) = motion.achieved.iter().position(|s| !s.is_finite()) {
        return Err(KinoError::NonFinite {
            what: "achieved states returned by the kinematics".to_owned(),
            index,
        });
    }
    Ok(motion)
}

/// Validates `description` and runs the kino-dynamic consensus with `kinematics` from
/// `q0`, `v0`.
///
/// # Errors
/// As [`KinodynamicOptimizer::new`] and [`KinodynamicOptimizer::optimize`].
pub fn optimize_kinodynamic<K: TrajectoryKinematics>(
    description: &MotionDescription,
    kinematics: &mut K,
    q0: &[f64],
    v0: &[f64],
) -> Result<KinodynamicPlan, KinoError> {
    KinodynamicOptimizer::new(description)?.optimize(kinematics, q0, v0)
}
