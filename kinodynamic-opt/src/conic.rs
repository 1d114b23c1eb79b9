//! The conic subproblem with fixed sparsity: its data, refilled in place around each
//! linearization point, and the Clarabel solver that keeps its symbolic factorization.

use centroidal_dynamics::CentroidalState;
use clarabel::solver::{DefaultSettingsBuilder, DefaultSolver, IPSolver};

use crate::assemble::{CostInputs, emit_a, emit_p, fill_b, fill_q};
use crate::layout::Layout;
use crate::limits::{Count, MAX_MATRIX_ENTRIES, check_size};
use crate::problem::Problem;
use crate::sparse::{Pattern, refill};
use crate::{ConicStatus, KinoError};

/// The subproblem's layout, data and solver.
pub(crate) struct Conic {
    pub layout: Layout,
    a_slots: Vec<usize>,
    a_values: Vec<f64>,
    b: Vec<f64>,
    p_slots: Vec<usize>,
    p_values: Vec<f64>,
    q: Vec<f64>,
    solver: DefaultSolver<f64>,
}

/// The outcome of one solve.
pub(crate) struct Solved {
    pub status: ConicStatus,
    pub iterations: u32,
}

impl Conic {
    /// Lays the subproblem out (with the reach cones of `reach_set`), assembles it around
    /// `lin` with the costs of the first pass, and sets the solver up.
    pub fn new(p: &Problem, reach_set: &[bool], lin: &[f64]) -> Result<Self, KinoError> {
        let layout = Layout::new(p, reach_set);
        let inputs = CostInputs {
            rho: p.settings.trust_region_weight,
            center: lin,
            tracking: None,
        };
        let mut count = Count::default();
        emit_a(p, &layout, lin, &mut count);
        emit_p(p, &layout, &inputs, &mut count);
        check_size("number of matrix entries", count.0, MAX_MATRIX_ENTRIES)?;
        let mut pa = Pattern::default();
        emit_a(p, &layout, lin, &mut pa);
        let a = pa.finish(layout.m, layout.n);
        let mut pp = Pattern::default();
        emit_p(p, &layout, &inputs, &mut pp);
        let pm = pp.finish(layout.n, layout.n);
        let mut conic_a = a.matrix;
        let mut conic_p = pm.matrix;
        refill(&mut conic_a.nzval, &a.slots, |f| emit_a(p, &layout, lin, f));
        refill(&mut conic_p.nzval, &pm.slots, |f| {
            emit_p(p, &layout, &inputs, f)
        });
        let mut b = vec![0.0; layout.m];
        fill_b(p, &layout, lin, &mut b);
        let mut q = vec![0.0; layout.n];
        fill_q(p, &layout, &inputs, &mut q);
        let s = &p.settings;
        let settings = DefaultSettingsBuilder::default()
            .verbose(false)
            .presolve_enable(false)
            .input_sparse_dropzeros(false)
            .max_iter(s.max_conic_iterations)
            .tol_feas(s.conic_feasibility_tolerance)
            .tol_gap_abs(s.conic_gap_tolerance)
            .tol_gap_rel(s.conic_gap_tolerance)
            .build()
            .map_err(|e| KinoError::Solver {
                message: e.to_string(),
            })?;
        let solver = DefaultSolver::new(&conic_p, &q, &conic_a, &b, &layout.cones, settings)
            .map_err(|e| KinoError::Solver {
                message: e.to_string(),
            })?;
        Ok(Self {
            a_values: conic_a.nzval.clone(),
            a_slots: a.slots,
            b,
            p_values: conic_p.nzval.clone(),
            p_slots: pm.slots,
            q,
            solver,
            layout,
        })
    }

    /// Refills `P, q, A, b` around `lin` (proximal weight `rho`, tracking targets if any)
    /// without allocating, and hands them to the solver.
    pub fn update(
        &mut self,
        p: &Problem,
        lin: &[f64],
        tracking: Option<&[CentroidalState]>,
        rho: f64,
    ) -> Result<(), KinoError> {
        let l = &self.layout;
        let inputs = CostInputs {
            rho,
            center: lin,
            tracking,
        };
        refill(&mut self.a_values, &self.a_slots, |f| emit_a(p, l, lin, f));
        fill_b(p, l, lin, &mut self.b);
        refill(&mut self.p_values, &self.p_slots, |f| {
            emit_p(p, l, &inputs, f)
        });
        fill_q(p, l, &inputs, &mut self.q);
        self.solver
            .update_P(&self.p_values)
            .and_then(|()| self.solver.update_q(&self.q))
            .and_then(|()| self.solver.update_A(&self.a_values))
            .and_then(|()| self.solver.update_b(&self.b))
            .map_err(|e| KinoError::Solver {
                message: e.to_string(),
            })
    }

    /// Sets the conic tolerances (feasibility, gap) of the next solves.
    pub fn set_tolerances(&mut self, feasibility: f64, gap: f64) -> Result<(), KinoError> {
        let mut s = self.solver.settings().clone();
        s.tol_feas = feasibility;
        s.tol_gap_abs = gap;
        s.tol_gap_rel = gap;
        self.solver
            .update_settings(s)
            .map_err(|e| KinoError::Solver {
                message: e.to_string(),
            })
    }

    /// Solves the current data.
    pub fn solve(&mut self) -> Solved {
        self.solver.solve();
        let sol = &self.solver.solution;
        let mut status = ConicStatus::from(sol.status);
        if status.is_solved() && !sol.x.iter().all(|v| v.is_finite()) {
            status = ConicStatus::NumericalError;
        }
        Solved {
            status,
            iterations: sol.iterations,
        }
    }

    /// The primal solution of the last solve.
    pub fn solution(&self) -> &[f64] {
        &self.solver.solution.x
    }
}
