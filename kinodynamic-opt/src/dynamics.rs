//! The centroidal dynamics optimizer: eq. (2a)–(2f) by sequential convex approximation of the
//! cross products, each subproblem a second-order-cone program solved by Clarabel.
//!
//! One *pass* solves the problem for fixed costs (the first pass; or a consensus pass with the
//! kinematics' achieved states as tracking targets):
//!
//! ```text
//! ȳ ← initial guess (first pass) or the previous pass's solution (consensus pass); ρ ← ρ₀
//! repeat (at most max_sca_iterations):
//!     linearize (p_e − x) × F around ȳ; add the proximal term ρ Σ_t ‖x_t − x̄_t‖²
//!     y ← SOCP solution;   r ← exact dynamics residual of y (cross products evaluated exactly)
//!     ȳ ← y; stop if r <= dynamics_tolerance;   ρ ← β ρ
//! ```
//!
//! The linearization error of one subproblem is `Δ g Σ_e (x_t − x̄_t) × (F̂_e − F̄_e)` per step:
//! second order in the step, so the exact residual falls quickly as the iterates settle, and
//! the growing proximal weight forces them to settle. Why this and not the difference-of-squares
//! relaxation of Ponton et al.: it adds no variable (the relaxation adds two 3-vectors and six
//! cones per contact and step, doubling the problem), the subproblem is always feasible once the
//! first is (the previous iterate with its angular momentum re-integrated satisfies every other
//! constraint, and the angular momentum appears only in costs), and every subproblem has the
//! same sparsity, so the solver's symbolic factorization is built once per optimizer and reused
//! by every subproblem of every pass (`update_P/q/A/b` with presolve and zero-dropping off).

use std::time::Instant;

use centroidal_dynamics::{
    CentroidalModel, CentroidalState, CentroidalTrajectory, ContactPlan, DynamicsResidual,
    ReachLimit, TimeGrid,
};
use serde::{Deserialize, Serialize};

use crate::conic::Conic;
use crate::iterate::{dynamics_residual, initial_guess, to_trajectory};
use crate::problem::Problem;
use crate::{ConicStatus, DynamicsStatus, KinoError, MotionDescription, Timings};

/// Distance below the reach limit (m) from which a contact's reach cone joins the subproblem.
pub const REACH_MARGIN: f64 = 0.01;

/// Steps on either side of a contact that comes near its reach limit whose reach cones join
/// with it.
pub const REACH_WINDOW: usize = 5;

/// One convex subproblem of a pass.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Subproblem {
    /// The conic solver's status.
    pub status: ConicStatus,
    /// Its interior-point iterations (of the last solve, if the reach set grew).
    pub conic_iterations: u32,
    /// The proximal weight `ρ` (m⁻²).
    pub trust_region_weight: f64,
    /// Exact dynamics residual of its solution (SI max-norm; NaN if not solved).
    pub dynamics_residual: f64,
    /// Reach cones in the subproblem (of the contacts and steps near their limit).
    pub reach_cones: usize,
    /// Times the reach set grew and the subproblem was set up and solved again.
    pub reach_rebuilds: usize,
    /// Wall time of the solves (s).
    pub solve_time: f64,
}

/// The result of a dynamics pass.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct DynamicsSolution {
    /// The centroidal plan: states `(x, l, k)` per sample, the contact forces (force, CoP, yaw
    /// torque per effector in contact) and the contact wrench sum about the CoM per sample
    /// (gravity excluded; the reference wrench of a whole-body controller). World axes, SI.
    pub trajectory: CentroidalTrajectory,
    /// How the pass ended.
    pub status: DynamicsStatus,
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
        mark_near_limit(&problem, &probe, &lin, &mut reach_set);
        let conic = Conic::new(&problem, &reach_set, &lin)?;
        Ok(Self {
            problem,
            conic,
            reach_set,
            lin,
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

    /// The settings.
    #[must_use]
    pub fn settings(&self) -> &crate::SolverSettings {
        &self.problem.settings
    }

    /// Number of decision variables and of constraint rows of the current subproblem.
    #[must_use]
    pub fn size(&self) -> (usize, usize) {
        (self.conic.layout.n, self.conic.layout.m)
    }

    /// The first pass: no tracking terms, linearized first around the initial guess, until the
    /// exact dynamics residual meets the tolerance.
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
    /// [`KinoError::Kinematics`] if `achieved` does not have one finite state per sample; and
    /// as [`Self::solve`].
    pub fn solve_tracking(
        &mut self,
        achieved: &[CentroidalState],
    ) -> Result<DynamicsSolution, KinoError> {
        self.check_tracking(achieved)?;
        self.pass(Some(achieved))
    }

    pub(crate) fn check_tracking(&self, achieved: &[CentroidalState]) -> Result<(), KinoError> {
        if achieved.len() != self.problem.steps + 1 {
            return Err(KinoError::Kinematics {
                message: format!(
                    "{} achieved states for {} samples",
                    achieved.len(),
                    self.problem.steps + 1
                ),
            });
        }
        if let Some(i) = achieved.iter().position(|s| !s.is_finite()) {
            return Err(KinoError::Kinematics {
                message: format!("achieved state {i} is not finite"),
            });
        }
        Ok(())
    }

    /// Whether the linearization point is a solved iterate.
    pub(crate) fn is_warm(&self) -> bool {
        self.solved
    }

    /// Back to the initial guess as the linearization point.
    pub(crate) fn reset(&mut self) -> Result<(), KinoError> {
        self.lin = initial_guess(&self.problem, &self.conic.layout);
        self.solved = false;
        let mut initial = vec![false; self.reach_set.len()];
        mark_near_limit(&self.problem, &self.conic.layout, &self.lin, &mut initial);
        if initial != self.reach_set {
            let t = Instant::now();
            self.reach_set = initial;
            self.conic = Conic::new(&self.problem, &self.reach_set, &self.lin)?;
            self.timings.setup += t.elapsed().as_secs_f64();
        }
        Ok(())
    }

    /// The time spent since the last call (setup included), and resets it.
    pub(crate) fn take_timings(&mut self) -> Timings {
        std::mem::take(&mut self.timings)
    }

    /// One subproblem around the current linearization point; its solution becomes the next
    /// linearization point if it was solved.
    ///
    /// From the initial guess (no solved iterate yet) the subproblem is *coarse*: looser conic
    /// tolerances, and reach cones only where the guess comes near a limit, since its solution
    /// serves only as the next linearization point; the reach set then grows with the contacts
    /// near their limit in that solution. Otherwise, while the solution violates a reach limit
    /// whose cone is not in the subproblem, the reach set grows and the subproblem is solved
    /// again.
    pub(crate) fn subproblem(
        &mut self,
        tracking: Option<&[CentroidalState]>,
        rho: f64,
    ) -> Result<Subproblem, KinoError> {
        let coarse = !self.solved;
        let s = self.problem.settings;
        if coarse {
            self.conic
                .set_tolerances(s.coarse_feasibility_tolerance, s.coarse_gap_tolerance)?;
        } else {
            self.conic
                .set_tolerances(s.conic_feasibility_tolerance, s.conic_gap_tolerance)?;
        }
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
            let reach_cones = self.reach_set.iter().filter(|&&r| r).count();
            let mut sub = Subproblem {
                status: solved.status,
                conic_iterations: solved.iterations,
                trust_region_weight: rho,
                dynamics_residual: f64::NAN,
                reach_cones,
                reach_rebuilds: rebuilds,
                solve_time,
            };
            if !solved.status.is_solved() {
                return Ok(sub);
            }
            let t = Instant::now();
            if coarse {
                self.lin.copy_from_slice(self.conic.solution());
                self.solved = true;
                sub.dynamics_residual =
                    dynamics_residual(&self.problem, &self.conic.layout, &self.lin);
                let mut near = vec![false; self.reach_set.len()];
                mark_near_limit(&self.problem, &self.conic.layout, &self.lin, &mut near);
                self.timings.residual += t.elapsed().as_secs_f64();
                if near != self.reach_set {
                    self.reach_set = near;
                    let t = Instant::now();
                    self.conic = Conic::new(&self.problem, &self.reach_set, &self.lin)?;
                    self.timings.setup += t.elapsed().as_secs_f64();
                }
                return Ok(sub);
            }
            let grew = grow_reach_set(
                &self.problem,
                &self.conic.layout,
                self.conic.solution(),
                &self.lin,
                &mut self.reach_set,
            );
            if grew {
                self.timings.residual += t.elapsed().as_secs_f64();
                let t = Instant::now();
                self.conic = Conic::new(&self.problem, &self.reach_set, &self.lin)?;
                self.conic
                    .set_tolerances(s.conic_feasibility_tolerance, s.conic_gap_tolerance)?;
                self.timings.setup += t.elapsed().as_secs_f64();
                rebuilds += 1;
                continue;
            }
            self.lin.copy_from_slice(self.conic.solution());
            self.solved = true;
            sub.dynamics_residual = dynamics_residual(&self.problem, &self.conic.layout, &self.lin);
            self.timings.residual += t.elapsed().as_secs_f64();
            return Ok(sub);
        }
    }

    /// The trajectory of the current linearization point and its checked residuals.
    pub(crate) fn current(
        &mut self,
    ) -> Result<(CentroidalTrajectory, DynamicsResidual), KinoError> {
        let t = Instant::now();
        let trajectory = to_trajectory(&self.problem, &self.conic.layout, &self.lin)?;
        let residual =
            self.problem
                .model
                .residual(&trajectory, &self.problem.plan, &self.problem.reach)?;
        self.timings.residual += t.elapsed().as_secs_f64();
        Ok((trajectory, residual))
    }

    /// The proximal weight of the next subproblem: `ρ₀` from the initial guess, then the warm
    /// weight, growing by `β` with each further subproblem (`warm_steps` of them so far).
    pub(crate) fn next_rho(&self, warm_steps: usize) -> f64 {
        let s = &self.problem.settings;
        if self.solved {
            s.warm_trust_region_weight * s.trust_region_growth.powi(warm_steps.min(30) as i32)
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
        let mut warm_steps = 0;
        for j in 0..settings.max_sca_iterations {
            let warm = self.solved;
            let rho = self.next_rho(warm_steps);
            let sub = self.subproblem(tracking, rho)?;
            warm_steps += usize::from(warm);
            subproblems.push(sub);
            if !sub.status.is_solved() {
                status = DynamicsStatus::SubproblemFailed {
                    status: sub.status,
                    subproblem: j,
                };
                break;
            }
            if sub.dynamics_residual <= settings.dynamics_tolerance {
                status = DynamicsStatus::Converged;
                break;
            }
        }
        let (trajectory, residual) = self.current()?;
        let mut timings = self.take_timings();
        timings.total = start.elapsed().as_secs_f64() + timings.setup;
        Ok(DynamicsSolution {
            trajectory,
            status,
            residual,
            subproblems,
            timings,
        })
    }
}

/// Distance of contact `k`'s hip point from its contact in the point `y`, minus its limit
/// (`None` without a limit).
fn reach_excess(p: &Problem, l: &crate::layout::Layout, y: &[f64], k: usize) -> Option<f64> {
    let c = &p.contacts[k];
    let (length, offset) = c.reach?;
    let i = step_of(p, k);
    let s = l.state[i];
    let x = nalgebra::Vector3::new(y[s], y[s + 1], y[s + 2]);
    Some((c.position - (x + offset)).norm() - length)
}

/// The step of contact `k`.
fn step_of(p: &Problem, k: usize) -> usize {
    p.offsets.partition_point(|&o| o <= k).saturating_sub(1)
}

/// Adds to the reach set every contact within [`REACH_MARGIN`] of its limit in `y`, with the
/// contacts of the same effector within [`REACH_WINDOW`] steps.
fn mark_near_limit(p: &Problem, l: &crate::layout::Layout, y: &[f64], set: &mut [bool]) {
    for k in 0..p.contacts.len() {
        if set[k] || reach_excess(p, l, y, k).is_none_or(|e| e <= -REACH_MARGIN) {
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

/// Whether the solution `y` violates a reach limit whose cone is not in the set; if so, adds
/// the contacts near their limit in `y` or in the linearization point `lin`.
fn grow_reach_set(
    p: &Problem,
    l: &crate::layout::Layout,
    y: &[f64],
    lin: &[f64],
    set: &mut [bool],
) -> bool {
    let violated =
        (0..p.contacts.len()).any(|k| !set[k] && reach_excess(p, l, y, k).is_some_and(|e| e > 0.0));
    if violated {
        mark_near_limit(p, l, y, set);
        mark_near_limit(p, l, lin, set);
    }
    violated
}

/// Validates `description` and runs the first dynamics pass (no kinematics).
///
/// # Errors
/// As [`DynamicsOptimizer::new`] and [`DynamicsOptimizer::solve`].
pub fn optimize_dynamics(description: &MotionDescription) -> Result<DynamicsSolution, KinoError> {
    DynamicsOptimizer::new(description)?.solve()
}
