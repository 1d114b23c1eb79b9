//! Numerical outcomes: the conic solver's status, the status of a dynamics pass and of the
//! consensus, and the time spent in each part.

use serde::{Deserialize, Serialize};

/// The conic solver's termination status (Clarabel's `SolverStatus`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[non_exhaustive]
pub enum ConicStatus {
    /// Not run.
    Unsolved,
    /// Solved to the requested accuracy.
    Solved,
    /// Solved to reduced accuracy.
    AlmostSolved,
    /// The subproblem is infeasible (a certificate was found).
    PrimalInfeasible,
    /// The subproblem is unbounded.
    DualInfeasible,
    /// Infeasible, to reduced accuracy.
    AlmostPrimalInfeasible,
    /// Unbounded, to reduced accuracy.
    AlmostDualInfeasible,
    /// The interior-point iteration limit was reached.
    MaxIterations,
    /// The time limit was reached.
    MaxTime,
    /// A numerical error stopped the solver.
    NumericalError,
    /// The solver stopped making progress.
    InsufficientProgress,
    /// A callback stopped the solver.
    CallbackTerminated,
}

impl ConicStatus {
    /// Whether the solution can be used as an iterate (solved, possibly to reduced accuracy).
    #[must_use]
    pub fn is_solved(self) -> bool {
        matches!(self, Self::Solved | Self::AlmostSolved)
    }
}

impl From<clarabel::solver::SolverStatus> for ConicStatus {
    fn from(s: clarabel::solver::SolverStatus) -> Self {
        use clarabel::solver::SolverStatus as S;
        match s {
            S::Unsolved => Self::Unsolved,
            S::Solved => Self::Solved,
            S::AlmostSolved => Self::AlmostSolved,
            S::PrimalInfeasible => Self::PrimalInfeasible,
            S::DualInfeasible => Self::DualInfeasible,
            S::AlmostPrimalInfeasible => Self::AlmostPrimalInfeasible,
            S::AlmostDualInfeasible => Self::AlmostDualInfeasible,
            S::MaxIterations => Self::MaxIterations,
            S::MaxTime => Self::MaxTime,
            S::NumericalError => Self::NumericalError,
            S::InsufficientProgress => Self::InsufficientProgress,
            S::CallbackTerminated => Self::CallbackTerminated,
        }
    }
}

/// How a dynamics pass (a sequence of convex subproblems) ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[non_exhaustive]
pub enum DynamicsStatus {
    /// The exact dynamics residual is within the tolerance and the last subproblem was solved.
    Converged,
    /// Every subproblem was solved, but the residual is still above the tolerance after the
    /// iteration limit.
    MaxIterations,
    /// A subproblem was not solved (infeasible, numerical failure…); the solution is the last
    /// solved iterate, or the initial guess if none was.
    SubproblemFailed {
        /// The conic solver's status on that subproblem.
        status: ConicStatus,
        /// Index of the subproblem in the pass (0 for the first).
        subproblem: usize,
    },
}

/// How the kino-dynamic consensus ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[non_exhaustive]
pub enum ConsensusStatus {
    /// The dynamics converged and the consensus residual is within its tolerances.
    Converged,
    /// The iteration limit was reached; the plan is the pair with the smallest consensus
    /// residual (relative to the tolerances) among those whose dynamics converged, or the last
    /// pair if none did.
    MaxIterations,
    /// A dynamics pass did not converge; the plan is the best pair so far (or that pass's best
    /// iterate and its kinematics if it was the first).
    DynamicsFailed(DynamicsStatus),
}

/// Wall time (s) spent in each part of an optimization.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Timings {
    /// Validation, layout, assembly of the conic problem and the solver's symbolic setup.
    pub setup: f64,
    /// Refilling the conic problem's data around each linearization point.
    pub update: f64,
    /// Conic solves.
    pub solve: f64,
    /// Kinematics passes.
    pub kinematics: f64,
    /// Residual checks (exact dynamics, constraints, consensus) and output conversion.
    pub residual: f64,
    /// Everything, end to end.
    pub total: f64,
}

impl std::ops::AddAssign for Timings {
    fn add_assign(&mut self, o: Self) {
        self.setup += o.setup;
        self.update += o.update;
        self.solve += o.solve;
        self.kinematics += o.kinematics;
        self.residual += o.residual;
        self.total += o.total;
    }
}
