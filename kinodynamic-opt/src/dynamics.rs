//! The centroidal dynamics optimizer: eq. (2a)–(2f), the cross products `(p_e − x) × F` by
//! sequential convex approximation, each subproblem a second-order-cone program solved by
//! Clarabel.
//!
//! # The sequential convex approximation
//! Every subproblem linearizes the cross products around the last iterate `(x̄, F̄)`
//! (`r × F ≈ r̄ × F + r × F̄ − r̄ × F̄`, the error `(r − r̄) × (F − F̄)` dropped) and adds a proximal term
//! `ρ Σ_t ‖x_t − x̄_t‖²`, a soft trust region on the CoM. The linearization error per step is
//! `Δ g Σ_e (x_t − x̄_t) × (F̂_e − F̄_e)`: it vanishes when the CoM does not move. Hence the
//! schedule of a pass:
//!
//! ```text
//! 1. from the initial guess (or the warm start), ρ = ρ₀ (100): the CoM moves freely; coarse
//!    conic tolerances, since the solution is only the next linearization point;
//! 2. ρ = ρ_frozen (1e9): the CoM is held at the first solution (to ~1e-9 m), the cross
//!    products are linear in the forces, and the subproblem re-optimizes forces, CoPs,
//!    torques and momenta with exact dynamics;
//! stop as soon as the exact residual (cross products evaluated exactly) <= dynamics_tolerance.
//! ```
//!
//! Why a linearization and not the difference-of-squares relaxation of Ponton et al.: it adds no
//! variable (the relaxation adds two 3-vectors and six cones per contact and step, doubling the
//! solver's system), every subproblem after the first is feasible (the previous iterate with its
//! angular momentum re-integrated satisfies every constraint, the angular momentum appearing in
//! costs only), and the held-CoM subproblem reaches the exact dynamics in one step instead of a
//! shrinking sequence. Every subproblem has the same sparsity, so the solver's symbolic
//! factorization is built once and its data refilled in place (`update_P/q/A/b` with presolve
//! and zero-dropping off); the two subproblems of a ten-cycle walk take about a dozen
//! interior-point iterations in all.
//!
//! # Reach cones, generated where needed
//! The reach cones `‖p_e − (x_t + o_e)‖ <= L_e` are exact `SOC(4)` constraints, but most are far
//! from active (a walking robot's legs stay bent) and each costs four rows of the solver's
//! system; inactive cones also slow the interior-point method. So a subproblem holds the cones
//! of a *reach set*: the contacts within [`REACH_MARGIN`] of their limit in the initial guess,
//! then those whose limit the first solution exceeds, each with the contacts of the same foot
//! within [`REACH_WINDOW`] steps. Whenever a solution exceeds a limit whose cone is not in the
//! set (by more than [`REACH_TOLERANCE`]), the set grows with every contact near its limit and
//! the subproblem is set up and solved again. An accepted iterate therefore meets every reach
//! limit, exactly as if all cones were present.
//!
//! # To a local optimum
//! The schedule stops at the first exactly feasible iterate. With
//! [`SolverSettings::local_optimum`](crate::SolverSettings::local_optimum) set, trust-region
//! steps follow it until the objective stops decreasing ([`crate::local_optimum`] states the
//! scheme); each step is one more subproblem of this kind with the CoM free under a trust
//! region, then one with the CoM held that restores the exact dynamics.

use std::time::Instant;

use centroidal_dynamics::validate::check_dimension;
use centroidal_dynamics::{
    CentroidalModel, CentroidalState, CentroidalTrajectory, ContactPlan, DynamicsResidual,
    HeadingProfile, ReachLimit, TimeGrid,
};
use serde::{Deserialize, Serialize};

use crate::conic::Conic;
use crate::iterate::{dynamics_residual, guess_from, initial_guess, objective, to_trajectory};
use crate::local_optimum::{Judge, LocalOptimumReport, refine};
use crate::problem::Problem;
use crate::{ConicStatus, DynamicsStatus, KinoError, MotionDescription, Timings};

/// Distance below the reach limit (m) from which a contact's reach cone joins the reach set.
pub const REACH_MARGIN: f64 = 0.01;

/// Steps on either side of a contact that joins the reach set whose cones join with it.
pub const REACH_WINDOW: usize = 5;

/// Excess over a reach limit (m) beyond which a solution is rejected and the reach set grows.
pub const REACH_TOLERANCE: f64 = 1e-9;

/// What a subproblem is for.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[non_exhaustive]
pub enum SubproblemRole {
    /// A subproblem of the schedule of a pass or of the consensus loop.
    #[default]
    Schedule,
    /// A trust-region step towards a local optimum: the CoM free within the trust region
    /// (see [`crate::local_optimum`]).
    TrustRegionStep,
    /// The restoration after a trust-region step: the CoM held, the dynamics exact again.
    Restoration {
        /// Whether its iterate was accepted (exact dynamics, a lower objective and, in the
        /// consensus, agreement with its kinematics).
        accepted: bool,
    },
}

/// One convex subproblem of a pass.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Subproblem {
    /// What it is for.
    #[serde(default)]
    pub role: SubproblemRole,
    /// The conic solver's status.
    pub status: ConicStatus,
    /// Its interior-point iterations (of the last solve, if the reach set grew).
    pub conic_iterations: u32,
    /// The proximal weight `ρ` (m⁻²).
    pub trust_region_weight: f64,
    /// Whether it was the coarse subproblem from the initial guess (looser conic tolerances;
    /// its solution is only a linearization point and never ends a pass).
    pub coarse: bool,
    /// Exact dynamics residual of its solution (SI max-norm), `None` if it was not solved.
    pub dynamics_residual: Option<f64>,
    /// Reach cones in the subproblem (of the contacts and steps near their limit).
    pub reach_cones: usize,
    /// Times the reach set grew and the subproblem was set up and solved again.
    pub reach_rebuilds: usize,
    /// Wall time of the solves (s).
    pub solve_time: f64,
}

impl Subproblem {
    /// Conic solves it took: one, and one more each time the reach set grew.
    #[must_use]
    pub fn conic_solves(&self) -> usize {
        1 + self.reach_rebuilds
    }
}

/// The result of a dynamics pass.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct DynamicsSolution {
    /// The centroidal plan: states `(x, l, k)` per sample, the contact forces (force, CoP, yaw
    /// torque per effector in contact) and the contact wrench sum about the CoM per sample
    /// (gravity excluded; the reference wrench of a whole-body controller). World axes, SI.
    /// Sample 0's forces, which no update uses, hold the initial state: at rest, the weight
    /// with no moment about the CoM (see the crate docs, "Sample 0").
    pub trajectory: CentroidalTrajectory,
    /// How the pass ended.
    pub status: DynamicsStatus,
    /// The objective of the non-convex problem (2) at `trajectory`: the cost of eq. (2a),
    /// every term of [`CostWeights`](crate::CostWeights) — final CoM and momenta, running
    /// momenta and their rates, contact forces towards equal shares, force rates, CoPs, yaw
    /// torques, via points and, on a consensus pass ([`DynamicsOptimizer::solve_tracking`]),
    /// the consensus terms towards the given states — evaluated at the plan, which meets the
    /// exact dynamics (cross products exact) within `dynamics_tolerance`. The proximal
    /// (trust-region) term is excluded. Dimensionless: each weight carries the inverse units
    /// of its squared quantity.
    pub objective: f64,
    /// Conic solves in all: every subproblem, and one more each time a reach set grew.
    pub conic_solves: usize,
    /// What the trust-region steps to a local optimum did (`None` with the option off, or if
    /// the schedule did not converge).
    pub local_optimum: Option<LocalOptimumReport>,
    /// The residuals and constraint violations of `trajectory`, from
    /// [`CentroidalModel::residual`] (cross products exact).
    pub residual: DynamicsResidual,
    /// Every subproblem of the pass.
    pub subproblems: Vec<Subproblem>,
    /// Time spent (the optimizer's setup is counted once, in the first pass after `new`).
    pub timings: Timings,
}

/// The dynamics optimizer of one motion description: the validated problem, the conic
/// subproblem's fixed-pattern data and the solver workspace, built once and reused by every
/// subproblem of every pass (rebuilt only when the reach set grows).
pub struct DynamicsOptimizer {
    problem: Problem,
    conic: Conic,
    /// Per contact, whether its reach cone is in the subproblem.
    reach_set: Vec<bool>,
    /// The linearization point (the last accepted iterate).
    lin: Vec<f64>,
    /// Whether `lin` is a solved iterate (not the initial guess).
    solved: bool,
    /// A copy of `lin` that a rejected trust-region step goes back to.
    saved: Vec<f64>,
    /// The warm start that replaces the initial guess ([`DynamicsOptimizer::warm_start`]).
    warm: Option<Vec<f64>>,
    timings: Timings,
}

impl std::fmt::Debug for DynamicsOptimizer {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("DynamicsOptimizer")
            .field("steps", &self.problem.steps)
            .field("variables", &self.conic.layout.n)
            .field("rows", &self.conic.layout.m)
            .finish_non_exhaustive()
    }
}

impl DynamicsOptimizer {
    /// Validates `description` and sets the solver up (layout, sparsity patterns, symbolic
    /// factorization).
    ///
    /// # Errors
    /// Any [`KinoError`] of a bad description (see its variants); [`KinoError::Solver`] if the
    /// conic solver rejects the data (a bug, not a property of the input).
    pub fn new(description: &MotionDescription) -> Result<Self, KinoError> {
        let start = Instant::now();
        let problem = Problem::new(description)?;
        let mut reach_set = vec![false; problem.contacts.len()];
        let probe = crate::layout::Layout::new(&problem, &reach_set);
        let lin = initial_guess(&problem, &probe);
        mark(&problem, &probe, &lin, &mut reach_set, -REACH_MARGIN);
        let conic = Conic::new(&problem, &reach_set, &lin)?;
        Ok(Self {
            problem,
            conic,
            reach_set,
            saved: lin.clone(),
            lin,
            warm: None,
            solved: false,
            timings: Timings {
                setup: start.elapsed().as_secs_f64(),
                ..Timings::default()
            },
        })
    }

    /// The contact plan the problem uses (the description's, with its friction and CoP
    /// overrides applied).
    #[must_use]
    pub fn contact_plan(&self) -> &ContactPlan {
        &self.problem.plan
    }

    /// The heading the reach offsets turn with ([`MotionDescription::heading`](crate::MotionDescription::heading)).
    pub fn heading(&self) -> Option<&HeadingProfile> {
        self.problem.heading.as_ref()
    }

    /// The reach limits.
    #[must_use]
    pub fn reach_limits(&self) -> &[ReachLimit] {
        &self.problem.reach
    }

    /// The centroidal model (the mass).
    #[must_use]
    pub fn model(&self) -> &CentroidalModel {
        &self.problem.model
    }

    /// The planning grid.
    #[must_use]
    pub fn grid(&self) -> TimeGrid {
        self.problem.grid
    }

    /// Number of steps `N` (the trajectories have `N + 1` samples).
    #[must_use]
    pub fn steps(&self) -> usize {
        self.problem.steps
    }

    /// The settings (the description's).
    #[must_use]
    pub fn settings(&self) -> &crate::SolverSettings {
        &self.problem.settings
    }

    /// Number of decision variables and of constraint rows of the current subproblem.
    #[must_use]
    pub fn size(&self) -> (usize, usize) {
        (self.conic.layout.n, self.conic.layout.m)
    }

    /// The first pass: no tracking terms, linearized first around the initial guess (or the
    /// warm start, [`Self::warm_start`]), until the exact dynamics residual meets the tolerance.
    ///
    /// # Errors
    /// [`KinoError::Solver`] if the solver rejects a data update, [`KinoError::Centroidal`] if
    /// an iterate cannot form a trajectory; neither happens for validated input.
    pub fn solve(&mut self) -> Result<DynamicsSolution, KinoError> {
        self.reset()?;
        self.pass(None)
    }

    /// A consensus pass: the tracking terms pull the CoM and the momenta towards `achieved`
    /// (world axes, one state per sample, e.g. [`TrackedMotion::achieved`](centroidal_dynamics::TrackedMotion)),
    /// linearized first around the last iterate, until the exact dynamics residual meets the
    /// tolerance.
    ///
    /// # Errors
    /// [`KinoError::DimensionMismatch`] or [`KinoError::NonFinite`] if `achieved` does not
    /// have one finite state per sample; and
    /// as [`Self::solve`].
    pub fn solve_tracking(
        &mut self,
        achieved: &[CentroidalState],
    ) -> Result<DynamicsSolution, KinoError> {
        self.check_tracking(achieved)?;
        self.pass(Some(achieved))
    }

    pub(crate) fn check_tracking(&self, achieved: &[CentroidalState]) -> Result<(), KinoError> {
        check_dimension("achieved states", self.problem.steps + 1, achieved.len())?;
        if let Some(index) = achieved.iter().position(|s| !s.is_finite()) {
            return Err(KinoError::NonFinite {
                what: "achieved states".to_owned(),
                index,
            });
        }
        Ok(())
    }

    /// Linearizes the first subproblem of every later run around `plan` instead of the initial
    /// guess: a plan being continued from this problem's start (world coordinates, SI, on this
    /// problem's grid, with the contact forces of every effector), for instance the tail of
    /// an earlier plan when replanning from a pushed state. The CoM, angular momentum, forces,
    /// CoPs and torques come from `plan`; the first subproblem stays the coarse one with the
    /// CoM free under the trust region around it.
    ///
    /// # Errors
    /// [`KinoError::OutOfRange`] for another grid, [`KinoError::DimensionMismatch`] for
    /// another number of samples or no forces, [`KinoError::UnknownName`] for other effectors.
    pub fn warm_start(&mut self, plan: &CentroidalTrajectory) -> Result<(), KinoError> {
        self.warm = Some(guess_from(&self.problem, &self.conic.layout, plan)?);
        Ok(())
    }

    /// Back to the initial guess (or the warm start) as the linearization point.
    pub(crate) fn reset(&mut self) -> Result<(), KinoError> {
        self.lin = match &self.warm {
            Some(warm) => warm.clone(),
            None => initial_guess(&self.problem, &self.conic.layout),
        };
        self.solved = false;
        let mut initial = vec![false; self.reach_set.len()];
        mark(
            &self.problem,
            &self.conic.layout,
            &self.lin,
            &mut initial,
            -REACH_MARGIN,
        );
        if initial != self.reach_set {
            self.reach_set = initial;
            self.rebuild()?;
        }
        Ok(())
    }

    /// The time spent since the last call (setup included), and resets it.
    pub(crate) fn take_timings(&mut self) -> Timings {
        std::mem::take(&mut self.timings)
    }

    /// One subproblem around the current linearization point with proximal weight `rho`; its
    /// solution becomes the next linearization point if it was solved (see the
    /// [module docs](self) for the coarse first subproblem and the reach set).
    pub(crate) fn subproblem(
        &mut self,
        tracking: Option<&[CentroidalState]>,
        rho: f64,
    ) -> Result<Subproblem, KinoError> {
        let coarse = !self.solved;
        let s = self.problem.settings;
        let (feasibility, gap) = if coarse {
            (s.coarse_feasibility_tolerance, s.coarse_gap_tolerance)
        } else {
            (s.conic_feasibility_tolerance, s.conic_gap_tolerance)
        };
        self.conic.set_tolerances(feasibility, gap)?;
        let mut rebuilds = 0;
        let mut solve_time = 0.0;
        loop {
            let t = Instant::now();
            self.conic.update(&self.problem, &self.lin, tracking, rho)?;
            self.timings.update += t.elapsed().as_secs_f64();
            let t = Instant::now();
            let solved = self.conic.solve();
            let dt = t.elapsed().as_secs_f64();
            self.timings.solve += dt;
            solve_time += dt;
            let mut sub = Subproblem {
                role: SubproblemRole::Schedule,
                status: solved.status,
                conic_iterations: solved.iterations,
                trust_region_weight: rho,
                coarse,
                dynamics_residual: None,
                reach_cones: self.reach_set.iter().filter(|&&r| r).count(),
                reach_rebuilds: rebuilds,
                solve_time,
            };
            if !solved.status.is_solved() {
                return Ok(sub);
            }
            let t = Instant::now();
            let layout = &self.conic.layout;
            let y = self.conic.solution();
            let violated = exceeds_reach(&self.problem, layout, y, &self.reach_set);
            if coarse {
                // The reach set of the next subproblems: the limits this solution exceeds.
                let mut next = vec![false; self.reach_set.len()];
                mark(&self.problem, layout, y, &mut next, REACH_TOLERANCE);
                self.lin.copy_from_slice(y);
                self.solved = true;
                sub.dynamics_residual = Some(dynamics_residual(&self.problem, layout, &self.lin));
                self.timings.residual += t.elapsed().as_secs_f64();
                if next != self.reach_set {
                    self.reach_set = next;
                    self.rebuild()?;
                }
                return Ok(sub);
            }
            if violated {
                mark(&self.problem, layout, y, &mut self.reach_set, -REACH_MARGIN);
                mark(
                    &self.problem,
                    layout,
                    &self.lin,
                    &mut self.reach_set,
                    -REACH_MARGIN,
                );
                self.timings.residual += t.elapsed().as_secs_f64();
                self.rebuild()?;
                self.conic.set_tolerances(feasibility, gap)?;
                rebuilds += 1;
                continue;
            }
            self.lin.copy_from_slice(y);
            self.solved = true;
            sub.dynamics_residual = Some(dynamics_residual(&self.problem, layout, &self.lin));
            self.timings.residual += t.elapsed().as_secs_f64();
            return Ok(sub);
        }
    }

    /// Sets the subproblem up again for the current reach set.
    fn rebuild(&mut self) -> Result<(), KinoError> {
        let t = Instant::now();
        self.conic = Conic::new(&self.problem, &self.reach_set, &self.lin)?;
        self.timings.setup += t.elapsed().as_secs_f64();
        Ok(())
    }

    /// The trajectory of the current linearization point, its checked residuals and its exact
    /// dynamics residual.
    pub(crate) fn current(
        &mut self,
    ) -> Result<(CentroidalTrajectory, DynamicsResidual, f64), KinoError> {
        let t = Instant::now();
        let trajectory = to_trajectory(&self.problem, &self.conic.layout, &self.lin)?;
        let residual = self.problem.model.residual_with_heading(
            &trajectory,
            &self.problem.plan,
            &self.problem.reach,
            self.problem.heading.as_ref(),
        )?;
        let exact = dynamics_residual(&self.problem, &self.conic.layout, &self.lin);
        self.timings.residual += t.elapsed().as_secs_f64();
        Ok((trajectory, residual, exact))
    }

    /// Saves the current iterate (for [`Self::restore_iterate`]).
    pub(crate) fn save_iterate(&mut self) {
        self.saved.copy_from_slice(&self.lin);
    }

    /// Goes back to the iterate of the last [`Self::save_iterate`].
    pub(crate) fn restore_iterate(&mut self) {
        self.lin.copy_from_slice(&self.saved);
    }

    /// The objective of eq. (2a) at the current iterate, with the consensus terms towards
    /// `tracking` if given (see [`DynamicsSolution::objective`]).
    pub(crate) fn objective(&mut self, tracking: Option<&[CentroidalState]>) -> f64 {
        let t = Instant::now();
        let j = objective(&self.problem, &self.conic.layout, &self.lin, tracking);
        self.timings.residual += t.elapsed().as_secs_f64();
        j
    }

    /// The proximal weight of the next subproblem of a dynamics pass: `ρ₀` from the initial
    /// guess, then the frozen weight (the CoM held, the cross products exact).
    pub(crate) fn next_rho(&self) -> f64 {
        let s = &self.problem.settings;
        if self.solved {
            s.frozen_trust_region_weight
        } else {
            s.trust_region_weight
        }
    }

    fn pass(
        &mut self,
        tracking: Option<&[CentroidalState]>,
    ) -> Result<DynamicsSolution, KinoError> {
        let start = Instant::now();
        let settings = self.problem.settings;
        let mut subproblems = Vec::with_capacity(settings.max_sca_iterations);
        let mut status = DynamicsStatus::MaxIterations;
        for j in 0..settings.max_sca_iterations {
            let rho = self.next_rho();
            let sub = self.subproblem(tracking, rho)?;
            subproblems.push(sub);
            if !sub.status.is_solved() {
                status = DynamicsStatus::SubproblemFailed {
                    status: sub.status,
                    subproblem: j,
                };
                break;
            }
            if !sub.coarse
                && sub
                    .dynamics_residual
                    .is_some_and(|r| r <= settings.dynamics_tolerance)
            {
                status = DynamicsStatus::Converged;
                break;
            }
        }
        let mut local_optimum = None;
        if let (DynamicsStatus::Converged, Some(options)) = (status, settings.local_optimum) {
            let from = self.objective(tracking);
            let mut judge = PassJudge {
                tracking,
                subproblems: &mut subproblems,
            };
            local_optimum = Some(refine(self, &options, from, &mut judge)?);
        }
        let (trajectory, residual, _) = self.current()?;
        let objective = self.objective(tracking);
        let mut timings = self.take_timings();
        timings.total = start.elapsed().as_secs_f64() + timings.setup;
        Ok(DynamicsSolution {
            trajectory,
            status,
            objective,
            conic_solves: subproblems.iter().map(Subproblem::conic_solves).sum(),
            local_optimum,
            residual,
            subproblems,
            timings,
        })
    }
}

/// The trust-region steps of a dynamics pass: the objective with the pass's consensus
/// targets (if any), every exactly feasible candidate acceptable.
struct PassJudge<'a> {
    tracking: Option<&'a [CentroidalState]>,
    subproblems: &'a mut Vec<Subproblem>,
}

impl Judge for PassJudge<'_> {
    fn targets(&self) -> Option<&[CentroidalState]> {
        self.tracking
    }

    fn record(&mut self, sub: Subproblem) {
        self.subproblems.push(sub);
    }

    fn assess(&mut self, dynamics: &mut DynamicsOptimizer) -> Result<Option<f64>, KinoError> {
        Ok(Some(dynamics.objective(self.tracking)))
    }

    fn accept(&mut self) {}
}

/// Distance of contact `k`'s hip point from its contact in the point `y`, minus its limit
/// (`None` without a limit).
fn reach_excess(p: &Problem, l: &crate::layout::Layout, y: &[f64], k: usize) -> Option<f64> {
    let c = &p.contacts[k];
    let (length, offset) = c.reach?;
    let s = l.state[step_of(p, k)];
    let x = nalgebra::Vector3::new(y[s], y[s + 1], y[s + 2]);
    Some((c.position - (x + offset)).norm() - length)
}

/// The step of contact `k`.
fn step_of(p: &Problem, k: usize) -> usize {
    p.offsets.partition_point(|&o| o <= k).saturating_sub(1)
}

/// Adds to `set` every contact whose excess over its limit in `y` is above `threshold` (m), with
/// the contacts of the same effector within [`REACH_WINDOW`] steps.
fn mark(p: &Problem, l: &crate::layout::Layout, y: &[f64], set: &mut [bool], threshold: f64) {
    for k in 0..p.contacts.len() {
        if reach_excess(p, l, y, k).is_none_or(|e| e <= threshold) {
            continue;
        }
        let i = step_of(p, k);
        let e = p.contacts[k].effector;
        let lo = i.saturating_sub(REACH_WINDOW).max(1);
        let hi = (i + REACH_WINDOW).min(p.steps);
        for j in lo..=hi {
            if let Some(c) = l.contact_of(j, e) {
                set[c] = true;
            }
        }
    }
}

/// Whether `y` exceeds (by more than [`REACH_TOLERANCE`]) a limit whose cone is not in `set`.
fn exceeds_reach(p: &Problem, l: &crate::layout::Layout, y: &[f64], set: &[bool]) -> bool {
    (0..p.contacts.len())
        .any(|k| !set[k] && reach_excess(p, l, y, k).is_some_and(|e| e > REACH_TOLERANCE))
}

/// Validates `description` and runs the first dynamics pass (no kinematics).
///
/// # Errors
/// As [`DynamicsOptimizer::new`] and [`DynamicsOptimizer::solve`].
pub fn optimize_dynamics(description: &MotionDescription) -> Result<DynamicsSolution, KinoError> {
    DynamicsOptimizer::new(description)?.solve()
}
