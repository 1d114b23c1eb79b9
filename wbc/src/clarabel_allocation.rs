//! The allocation of eq. (4) on Clarabel (interior point), with the same two stages as
//! [`ForceAllocation`](crate::ForceAllocation): the cross-check of the dense solver in the tests
//! and its competitor in the bench (`benches/tick.rs`).
//!
//! One solver object per stage is built at construction for all feet and reused across calls
//! through Clarabel's data updates (presolve and zero dropping off, so the sparsity pattern is
//! fixed): a foot in swing keeps its columns with zero values (no wrench, vacuous friction rows
//! `0 >= −1`), and the cost `‖F‖²` then drives its force to zero.
//!
//! - exact stage: variables `F` (`3 n`); `min ½‖F‖²` s.t. `G F = W` (zero cone), friction
//!   pyramid (non-negative cone);
//! - relaxed stage: variables `[F; η]` (`3 n + 6`); `min ½(‖F‖² + ηᵀ D η)` s.t. `G F + η = W`,
//!   friction — eq. (4) with mim_control's quadratic slack.
//!
//! Clarabel's `solve` is not allocation-free; this type is not used by the controller.

use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettings, DefaultSettingsBuilder, DefaultSolver, IPSolver, SolverStatus, SupportedConeT,
};
use nalgebra::{Vector3, Vector6};

use crate::allocation::{AllocationStatus, check_foot_inputs};
use crate::dense_qp::QpStatus;
use crate::error::WbcError;
use crate::settings::AllocationSettings;

/// Column-wise sparsity of the constraint matrix of one stage, with the value of each entry
/// recomputed from the levers and contacts on every call.
#[derive(Clone, Copy, Debug)]
enum Entry {
    /// Row of `G`'s force part (`F` column): 1.
    Force,
    /// `[r]×` entry: `sign · r[component]`.
    Lever { component: usize, sign: f64 },
    /// Friction row: `−coeff` (Clarabel's `A x + s = b`, `s >= 0` means `−a·F >= 0 − …`).
    Pyramid { coeff: f64, scaled: bool },
    /// Slack `η` column: 1.
    Slack,
}

struct Stage {
    solver: DefaultSolver<f64>,
    /// Per nonzero of `A` (CSC order): the foot it belongs to (`None` for slack columns) and
    /// how to compute its value.
    entries: Vec<(Option<usize>, Entry)>,
    values: Vec<f64>,
    b: Vec<f64>,
}

/// Contact-force allocation on Clarabel (see the [module docs](self)).
pub struct ClarabelAllocation {
    settings: AllocationSettings,
    feet: usize,
    exact: Stage,
    relaxed: Stage,
    forces: Vec<Vector3<f64>>,
    slack: Vector6<f64>,
    status: AllocationStatus,
    iterations: u32,
}

impl std::fmt::Debug for ClarabelAllocation {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("ClarabelAllocation")
            .field("settings", &self.settings)
            .field("feet", &self.feet)
            .field("forces", &self.forces)
            .field("slack", &self.slack)
            .field("status", &self.status)
            .field("iterations", &self.iterations)
            .finish_non_exhaustive()
    }
}

fn solver_settings() -> Result<DefaultSettings<f64>, WbcError> {
    DefaultSettingsBuilder::default()
        .verbose(false)
        .presolve_enable(false)
        .input_sparse_dropzeros(false)
        .tol_gap_abs(1e-10)
        .tol_gap_rel(1e-10)
        .tol_feas(1e-10)
        .build()
        .map_err(|e| WbcError::InvalidSetting {
            what: "clarabel settings".to_owned(),
            reason: e.to_string(),
        })
}

/// `A`'s column pointers, row indices and, per entry, its foot (`None` for a slack) and value.
type Pattern = (Vec<usize>, Vec<usize>, Vec<(Option<usize>, Entry)>);

/// The sparsity pattern of `A` (CSC: column pointers, row indices) and what each entry holds:
/// per foot its three force columns (the wrench rows, then its four pyramid rows), then the six
/// slack columns when `with_slack`.
fn constraint_pattern(feet: usize, with_slack: bool) -> Pattern {
    let mut colptr = vec![0];
    let mut rowval = Vec::new();
    let mut entries = Vec::new();
    for i in 0..feet {
        let p = 6 + 4 * i;
        let lever = |component, sign| Entry::Lever { component, sign };
        let pyr = |coeff, scaled| Entry::Pyramid { coeff, scaled };
        let columns: [&[(usize, Entry)]; 3] = [
            &[
                (0, Entry::Force),
                (4, lever(2, 1.0)),
                (5, lever(1, -1.0)),
                (p, pyr(-1.0, false)),
                (p + 1, pyr(1.0, false)),
            ],
            &[
                (1, Entry::Force),
                (3, lever(2, -1.0)),
                (5, lever(0, 1.0)),
                (p + 2, pyr(-1.0, false)),
                (p + 3, pyr(1.0, false)),
            ],
            &[
                (2, Entry::Force),
                (3, lever(1, 1.0)),
                (4, lever(0, -1.0)),
                (p, pyr(1.0, true)),
                (p + 1, pyr(1.0, true)),
                (p + 2, pyr(1.0, true)),
                (p + 3, pyr(1.0, true)),
            ],
        ];
        for col in columns {
            for &(r, e) in col {
                rowval.push(r);
                entries.push((Some(i), e));
            }
            colptr.push(rowval.len());
        }
    }
    if with_slack {
        for k in 0..6 {
            rowval.push(k);
            entries.push((None, Entry::Slack));
            colptr.push(rowval.len());
        }
    }
    (colptr, rowval, entries)
}

impl Stage {
    fn new(feet: usize, with_slack: bool, slack_weights: [f64; 6]) -> Result<Self, WbcError> {
        let n = 3 * feet + if with_slack { 6 } else { 0 };
        let m = 6 + 4 * feet;
        let (colptr, rowval, entries) = constraint_pattern(feet, with_slack);
        let nnz = rowval.len();
        // Initial values: every foot in contact at a unit lever, so no value starts at zero.
        let values: Vec<f64> = entries
            .iter()
            .map(|(_, e)| entry_value(e, &Vector3::new(0.1, 0.1, -0.2), 0.5))
            .collect();
        let a = CscMatrix::new(m, n, colptr, rowval, values.clone());
        let mut pdiag = vec![1.0; n];
        if with_slack {
            pdiag[3 * feet..].copy_from_slice(&slack_weights);
        }
        let p = CscMatrix::new(n, n, (0..=n).collect(), (0..n).collect(), pdiag);
        let q = vec![0.0; n];
        let b = vec![0.0; m];
        let cones = [
            SupportedConeT::ZeroConeT(6),
            SupportedConeT::NonnegativeConeT(4 * feet),
        ];
        let solver =
            DefaultSolver::new(&p, &q, &a, &b, &cones, solver_settings()?).map_err(|e| {
                WbcError::InvalidSetting {
                    what: format!("clarabel problem ({nnz} nonzeros)"),
                    reason: e.to_string(),
                }
            })?;
        Ok(Self {
            solver,
            entries,
            values,
            b,
        })
    }

    /// Updates `A` and `b` for `wrench`, `levers`, `in_contact`, then solves.
    fn solve(
        &mut self,
        wrench: &Vector6<f64>,
        levers: &[Vector3<f64>],
        in_contact: &[bool],
        mu: f64,
    ) -> SolverStatus {
        for (v, (foot, e)) in self.values.iter_mut().zip(&self.entries) {
            *v = match foot {
                Some(i) if !in_contact[*i] => 0.0,
                Some(i) => entry_value(e, &levers[*i], mu),
                None => entry_value(e, &Vector3::zeros(), mu),
            };
        }
        self.b[..6].copy_from_slice(wrench.as_slice());
        for (i, &c) in in_contact.iter().enumerate() {
            let fill = if c { 0.0 } else { 1.0 };
            self.b[6 + 4 * i..10 + 4 * i].fill(fill);
        }
        if self.solver.update_A(&self.values).is_err() || self.solver.update_b(&self.b).is_err() {
            return SolverStatus::NumericalError;
        }
        self.solver.solve();
        self.solver.solution.status
    }
}

/// The value of one constraint entry for a foot at `lever` with pyramid coefficient `mu`.
fn entry_value(e: &Entry, lever: &Vector3<f64>, mu: f64) -> f64 {
    match *e {
        Entry::Force | Entry::Slack => 1.0,
        Entry::Lever { component, sign } => sign * lever[component],
        // The row `a·F >= 0` is written `−a·F + s = 0`, `s >= 0`.
        Entry::Pyramid { coeff, scaled } => -(if scaled { coeff * mu } else { coeff }),
    }
}

impl ClarabelAllocation {
    /// An allocation for `feet` feet (1 to [`crate::MAX_FEET`]).
    ///
    /// # Errors
    /// [`WbcError::OutOfRange`] for a foot count or a setting out of its range,
    /// [`WbcError::InvalidSetting`] if Clarabel rejects the problem.
    pub fn new(feet: usize, settings: AllocationSettings) -> Result<Self, WbcError> {
        crate::allocation::check_foot_count(feet)?;
        settings.validate()?;
        let (wf, wt) = (settings.force_slack_weight, settings.moment_slack_weight);
        let weights = [wf, wf, wf, wt, wt, wt];
        Ok(Self {
            settings,
            feet,
            exact: Stage::new(feet, false, weights)?,
            relaxed: Stage::new(feet, true, weights)?,
            forces: vec![Vector3::zeros(); feet],
            slack: Vector6::zeros(),
            status: AllocationStatus::NoContact,
            iterations: 0,
        })
    }

    /// The two-stage allocation of [`ForceAllocation::solve`](crate::ForceAllocation::solve),
    /// on Clarabel. The exact stage is taken as infeasible when Clarabel certifies primal
    /// infeasibility (or almost).
    ///
    /// # Errors
    /// [`WbcError::DimensionMismatch`] if `levers` or `in_contact` do not have one entry per
    /// foot.
    pub fn solve(
        &mut self,
        wrench: &Vector6<f64>,
        levers: &[Vector3<f64>],
        in_contact: &[bool],
    ) -> Result<AllocationStatus, WbcError> {
        check_foot_inputs(self.feet, levers, in_contact)?;
        if !in_contact.iter().any(|&c| c) {
            return Ok(self.give_up(wrench, AllocationStatus::NoContact));
        }
        let mu = self.settings.friction / std::f64::consts::SQRT_2;
        let exact = self.exact.solve(wrench, levers, in_contact, mu);
        self.iterations = self.exact.solver.solution.iterations;
        match exact {
            SolverStatus::Solved | SolverStatus::AlmostSolved => {
                self.read_forces(true, in_contact);
                self.slack = Vector6::zeros();
                self.status = AllocationStatus::Exact;
                Ok(self.status)
            }
            SolverStatus::PrimalInfeasible | SolverStatus::AlmostPrimalInfeasible => {
                self.solve_relaxed(wrench, levers, in_contact)
            }
            _ => Ok(self.give_up(wrench, AllocationStatus::Failed(QpStatus::IterationLimit))),
        }
    }

    /// The relaxed stage alone: eq. (4) with a quadratic slack (mim_control's formulation).
    ///
    /// # Errors
    /// As [`solve`](Self::solve).
    pub fn solve_relaxed(
        &mut self,
        wrench: &Vector6<f64>,
        levers: &[Vector3<f64>],
        in_contact: &[bool],
    ) -> Result<AllocationStatus, WbcError> {
        check_foot_inputs(self.feet, levers, in_contact)?;
        let mu = self.settings.friction / std::f64::consts::SQRT_2;
        let status = self.relaxed.solve(wrench, levers, in_contact, mu);
        self.iterations += self.relaxed.solver.solution.iterations;
        if matches!(status, SolverStatus::Solved | SolverStatus::AlmostSolved) {
            self.read_forces(false, in_contact);
            let x = &self.relaxed.solver.solution.x;
            let base = 3 * self.feet;
            self.slack = Vector6::from_iterator((0..6).map(|k| x[base + k]));
            self.status = AllocationStatus::Relaxed;
            Ok(self.status)
        } else {
            Ok(self.give_up(wrench, AllocationStatus::Failed(QpStatus::IterationLimit)))
        }
    }

    /// No forces, all of `wrench` in the slack, and `status`.
    fn give_up(&mut self, wrench: &Vector6<f64>, status: AllocationStatus) -> AllocationStatus {
        self.forces.fill(Vector3::zeros());
        self.slack = *wrench;
        self.status = status;
        status
    }

    fn read_forces(&mut self, exact: bool, in_contact: &[bool]) {
        let x = if exact {
            &self.exact.solver.solution.x
        } else {
            &self.relaxed.solver.solution.x
        };
        for (i, f) in self.forces.iter_mut().enumerate() {
            *f = if in_contact[i] {
                Vector3::new(x[3 * i], x[3 * i + 1], x[3 * i + 2])
            } else {
                Vector3::zeros()
            };
        }
    }

    /// The forces of the last solve, one per foot (world axes, N).
    #[must_use]
    pub fn forces(&self) -> &[Vector3<f64>] {
        &self.forces
    }

    /// The slack `η` of the last solve.
    #[must_use]
    pub fn slack(&self) -> &Vector6<f64> {
        &self.slack
    }

    /// The status of the last solve.
    #[must_use]
    pub fn status(&self) -> AllocationStatus {
        self.status
    }

    /// Interior-point iterations of the last solve (both stages).
    #[must_use]
    pub fn iterations(&self) -> u32 {
        self.iterations
    }
}
