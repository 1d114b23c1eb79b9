//! Sequential convex approximation to a local optimum: trust-region steps from the schedule's
//! iterate, an option of [`SolverSettings::local_optimum`](crate::SolverSettings).
//!
//! The schedule of a pass ([`crate::dynamics`]) stops at its first iterate whose exact dynamics
//! residual meets the tolerance: a feasible point of the non-convex problem (2), not
//! necessarily a local optimum of it. With the option on, the optimizer continues from that
//! iterate `y_0` with trust-region steps, in the manner of Ponton et al., until the objective
//! stops improving. With `J` the objective of eq. (2a) at an exactly feasible point (every term
//! of [`CostWeights`](crate::CostWeights), the proximal term excluded; see
//! [`DynamicsSolution::objective`](crate::DynamicsSolution::objective)), `r` the exact dynamics
//! residual, `ρ_f` the frozen weight, `ε` the relative tolerance and `β` the growth factor:
//!
//! ```text
//! ρ ← ρ_init
//! for k = 0, 1, …  (at most max_iterations steps):
//!   step:        ŷ  = argmin J(y) + ρ   Σ_t ‖x_t − x_k,t‖²   s.t. (2b)–(2f), the cross products
//!                                                            linearized at y_k
//!   stop if J(y_k) − J(ŷ) <= ε |J(y_k)|                     (the model predicts no decrease)
//!   restoration: y⁺ = argmin J(y) + ρ_f Σ_t ‖x_t − x̂_t‖²    s.t. the same, linearized at ŷ
//!                (the CoM held at x̂: the cross products are linear in the forces, so the
//!                dynamics is exact again)
//!   if ‖r(y⁺)‖∞ <= dynamics_tolerance and J(y⁺) < J(y_k):
//!        y_{k+1} = y⁺,  ρ ← max(ρ/β, ρ_init)                (accept)
//!        stop if J(y_k) − J(y⁺) <= ε |J(y⁺)|                (stationary)
//!   else y_{k+1} = y_k, ρ ← β ρ                             (reject: a tighter trust region)
//!        stop after max_rejections rejections in a row, or when ρ > ρ_f
//! ```
//!
//! Both subproblems are the pass's subproblem (the same conic data refilled in place, the same
//! reach set, grown when a solution exceeds a limit outside it), so every accepted iterate meets
//! the exact dynamics and every constraint (friction, CoP, reach) as the schedule's iterate
//! does, and `J` decreases monotonically. The cost `J` is exactly quadratic; only the dynamics
//! (the cross products) is approximated, which the restoration makes exact.
//!
//! In the kino-dynamic consensus ([`crate::consensus`]) the steps start from the converged
//! pair; `J` holds the consensus terms towards the kinematics of the candidate itself (so each
//! candidate costs a kinematics pass), the subproblems' consensus terms pull towards the
//! kinematics of `y_k`, and a candidate is accepted only if it is also in consensus with its
//! kinematics.
//!
//! The option does not change the status of a result: a plan is `Converged` when its dynamics
//! and consensus residuals are within their tolerances; [`LocalOptimumReport::stop`] says how
//! the steps ended.

use std::time::Instant;

use centroidal_dynamics::CentroidalState;
use centroidal_dynamics::validate::{check_finite, check_positive, check_range};
use serde::{Deserialize, Serialize};

use crate::dynamics::SubproblemRole;
use crate::{ConicStatus, DynamicsOptimizer, KinoError, Subproblem};

/// Settings of the trust-region steps to a local optimum (see the [module docs](self)).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct LocalOptimumSettings {
    /// `ε`: the steps stop when a step's model predicts, or an accepted step achieves, a
    /// decrease of at most `ε |J|`. Default 1e-4.
    pub relative_tolerance: f64,
    /// Largest number of trust-region steps (each a step and a restoration subproblem).
    /// Default 20.
    pub max_iterations: usize,
    /// `ρ_init`, the proximal weight of the first step (m⁻², on `Σ_t ‖x_t − x_k,t‖²`).
    /// Default 1: a loose trust region, since each step is followed by a restoration that
    /// makes the dynamics exact and by the acceptance test; on Solo12's walks and jumps it
    /// reaches a stationary point in a few steps where 1e3 takes tens. Larger takes shorter
    /// steps, each likelier to be accepted.
    pub initial_trust_region_weight: f64,
    /// `β > 1`: the weight grows by `β` after a rejected step and shrinks by `β` (not below
    /// `ρ_init`) after an accepted one. Default 10.
    pub trust_region_growth: f64,
    /// The steps stop after this many rejected steps in a row (each in a trust region `β`
    /// times tighter than the one before). Default 3.
    pub max_rejections: usize,
}

impl Default for LocalOptimumSettings {
    fn default() -> Self {
        Self {
            relative_tolerance: 1e-4,
            max_iterations: 20,
            initial_trust_region_weight: 1.0,
            trust_region_growth: 10.0,
            max_rejections: 3,
        }
    }
}

impl LocalOptimumSettings {
    /// Checks every field.
    ///
    /// # Errors
    /// [`KinoError::OutOfRange`] or [`KinoError::NonFinite`] naming the first bad field.
    pub fn validate(&self) -> Result<(), KinoError> {
        check_positive("local_optimum.relative_tolerance", self.relative_tolerance)?;
        for (name, value) in [
            ("local_optimum.max_iterations", self.max_iterations),
            ("local_optimum.max_rejections", self.max_rejections),
        ] {
            check_range(name, value as f64, 1.0, crate::MAX_ITERATIONS as f64)?;
        }
        check_positive(
            "local_optimum.initial_trust_region_weight",
            self.initial_trust_region_weight,
        )?;
        let growth = self.trust_region_growth;
        check_finite("local_optimum.trust_region_growth", &[growth])?;
        if growth <= 1.0 {
            return Err(KinoError::OutOfRange {
                what: "local_optimum.trust_region_growth".to_owned(),
                value: growth,
                valid: "> 1".to_owned(),
            });
        }
        Ok(())
    }
}

/// How the trust-region steps ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[non_exhaustive]
pub enum LocalOptimumStop {
    /// A step's model predicted, or an accepted step achieved, a relative decrease of at most
    /// the tolerance: a local optimum.
    Stationary,
    /// The step limit was reached.
    MaxIterations,
    /// `max_rejections` steps in a row were rejected, or the trust-region weight exceeded the
    /// frozen weight: no step within the trust region decreases the objective.
    Rejected,
    /// A step's subproblem was not solved; the result is the last accepted iterate.
    SubproblemFailed {
        /// The conic solver's status on that subproblem.
        status: ConicStatus,
    },
}

/// What the trust-region steps did.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct LocalOptimumReport {
    /// The objective of the schedule's iterate, where the steps started (the objective the
    /// result has with the option off).
    pub initial_objective: f64,
    /// Trust-region steps tried.
    pub steps: usize,
    /// Steps accepted.
    pub accepted: usize,
    /// How the steps ended.
    pub stop: LocalOptimumStop,
    /// The trust-region weight at the end (m⁻²).
    pub trust_region_weight: f64,
    /// Wall time of the steps (s), their kinematics passes included.
    pub time: f64,
}

/// What the trust-region steps ask of the loop that runs them.
pub(crate) trait Judge {
    /// The consensus targets of the next subproblem (`None` for a pass without them).
    fn targets(&self) -> Option<&[CentroidalState]>;
    /// Records a subproblem of the steps.
    fn record(&mut self, sub: Subproblem);
    /// The objective of the dynamics' current iterate, which meets the exact dynamics, or
    /// `None` if the candidate is not acceptable.
    fn assess(&mut self, dynamics: &mut DynamicsOptimizer) -> Result<Option<f64>, KinoError>;
    /// Makes the last assessed candidate the current iterate.
    fn accept(&mut self);
}

/// Runs the trust-region steps of the [module docs](self) from the dynamics' current iterate,
/// whose objective is `objective`; the dynamics ends at the last accepted iterate.
///
/// # Errors
/// As [`DynamicsOptimizer::solve`], and the errors of `judge`.
pub(crate) fn refine(
    dynamics: &mut DynamicsOptimizer,
    settings: &LocalOptimumSettings,
    objective: f64,
    judge: &mut impl Judge,
) -> Result<LocalOptimumReport, KinoError> {
    let start = Instant::now();
    let mut steps = Steps {
        settings,
        current: objective,
        rho: settings.initial_trust_region_weight,
        rejections: 0,
        report: LocalOptimumReport {
            initial_objective: objective,
            steps: 0,
            accepted: 0,
            stop: LocalOptimumStop::MaxIterations,
            trust_region_weight: settings.initial_trust_region_weight,
            time: 0.0,
        },
    };
    while steps.report.steps < settings.max_iterations {
        if let Some(stop) = steps.step(dynamics, judge)? {
            steps.report.stop = stop;
            break;
        }
    }
    steps.report.trust_region_weight = steps.rho;
    steps.report.time = start.elapsed().as_secs_f64();
    Ok(steps.report)
}

/// The state of the trust-region steps.
struct Steps<'a> {
    settings: &'a LocalOptimumSettings,
    /// `J(y_k)`.
    current: f64,
    rho: f64,
    /// Rejected steps in a row.
    rejections: usize,
    report: LocalOptimumReport,
}

impl Steps<'_> {
    /// One step and its restoration; `Some` if the steps stop.
    fn step(
        &mut self,
        dynamics: &mut DynamicsOptimizer,
        judge: &mut impl Judge,
    ) -> Result<Option<LocalOptimumStop>, KinoError> {
        let frozen = dynamics.settings().frozen_trust_region_weight;
        let tolerance = dynamics.settings().dynamics_tolerance;
        let epsilon = self.settings.relative_tolerance;
        if self.rho > frozen || self.rejections >= self.settings.max_rejections {
            return Ok(Some(LocalOptimumStop::Rejected));
        }
        self.report.steps += 1;
        dynamics.save_iterate();
        let mut step = dynamics.subproblem(judge.targets(), self.rho)?;
        step.role = SubproblemRole::TrustRegionStep;
        judge.record(step);
        if !step.status.is_solved() {
            dynamics.restore_iterate();
            let status = step.status;
            return Ok(Some(LocalOptimumStop::SubproblemFailed { status }));
        }
        // The decrease the step's model predicts: its cost at ŷ (the consensus targets of y_k,
        // the dynamics only linearized) against J(y_k).
        let predicted = self.current - dynamics.objective(judge.targets());
        if predicted <= epsilon * self.current.abs() {
            dynamics.restore_iterate();
            return Ok(Some(LocalOptimumStop::Stationary));
        }
        let mut restoration = dynamics.subproblem(judge.targets(), frozen)?;
        let exact = restoration.status.is_solved()
            && restoration
                .dynamics_residual
                .is_some_and(|r| r <= tolerance);
        let candidate = if exact { judge.assess(dynamics)? } else { None };
        let accepted = candidate.filter(|&j| j < self.current);
        restoration.role = SubproblemRole::Restoration {
            accepted: accepted.is_some(),
        };
        judge.record(restoration);
        let growth = self.settings.trust_region_growth;
        let Some(j) = accepted else {
            dynamics.restore_iterate();
            self.rejections += 1;
            self.rho *= growth;
            return Ok(None);
        };
        judge.accept();
        let decrease = self.current - j;
        self.current = j;
        self.report.accepted += 1;
        self.rejections = 0;
        self.rho = (self.rho / growth).max(self.settings.initial_trust_region_weight);
        Ok((decrease <= epsilon * j.abs()).then_some(LocalOptimumStop::Stationary))
    }
}
