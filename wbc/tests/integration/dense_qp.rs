//! The dense Goldfarb–Idnani solver on random strictly convex QPs: its solution satisfies the
//! KKT conditions (checked here from the problem data and the reported multipliers, not from
//! the solver's status), agrees with Clarabel, and infeasible or ill-posed problems are
//! reported as such.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettingsBuilder, DefaultSolver, IPSolver, SolverStatus, SupportedConeT,
};
use legged_wbc::{DenseQp, QpStatus, WbcError};
use nalgebra::{DMatrix, DVector};
use proptest::prelude::*;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// A QP in dense form: min ½xᵀHx + gᵀx, A_eq x = b_eq, A_in x >= b_in.
struct Problem {
    h: DMatrix<f64>,
    g: DVector<f64>,
    a: DMatrix<f64>,
    b: DVector<f64>,
    m_eq: usize,
}

/// A random feasible problem: `H = MᵀM + 0.1 I`, constraints through a random point with random
/// non-negative margins (half of the inequalities exactly active at that point).
fn random_problem(seed: u64, n: usize, m_eq: usize, m_in: usize) -> Problem {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut r = |s: f64| rng.random_range(-s..s);
    let m = DMatrix::from_fn(n, n, |_, _| r(1.0));
    let h = m.transpose() * &m + DMatrix::identity(n, n) * 0.1;
    let g = DVector::from_fn(n, |_, _| r(3.0));
    let a = DMatrix::from_fn(m_eq + m_in, n, |_, _| r(1.0));
    let x0 = DVector::from_fn(n, |_, _| r(1.0));
    let mut b = &a * &x0;
    for i in m_eq..m_eq + m_in {
        if i % 2 == 1 {
            b[i] -= r(1.0).abs();
        }
    }
    Problem { h, g, a, b, m_eq }
}

fn load(qp: &mut DenseQp, p: &Problem) {
    let n = p.h.nrows();
    let m = p.a.nrows();
    qp.resize(n, p.m_eq, m - p.m_eq).unwrap();
    for r in 0..n {
        for c in 0..n {
            qp.hessian_mut()[r * n + c] = p.h[(r, c)];
        }
    }
    qp.gradient_mut().copy_from_slice(p.g.as_slice());
    for r in 0..m {
        for c in 0..n {
            qp.normals_mut()[r * n + c] = p.a[(r, c)];
        }
    }
    qp.bounds_mut().copy_from_slice(p.b.as_slice());
}

/// Largest violation of the KKT conditions at `(x, λ)`: stationarity `Hx + g − Aᵀλ`, primal
/// feasibility, `λ >= 0` on inequalities, complementarity `λ_i (a_iᵀx − b_i)`.
fn kkt_violation(p: &Problem, x: &DVector<f64>, lambda: &DVector<f64>) -> f64 {
    let stationarity = (&p.h * x + &p.g - p.a.transpose() * lambda).amax();
    let s = &p.a * x - &p.b;
    let mut worst = stationarity;
    for i in 0..p.a.nrows() {
        if i < p.m_eq {
            worst = worst.max(s[i].abs());
        } else {
            worst = worst.max((-s[i]).max(0.0));
            worst = worst.max((-lambda[i]).max(0.0));
            worst = worst.max((lambda[i] * s[i]).abs());
        }
    }
    worst
}

fn clarabel_solve(p: &Problem) -> (SolverStatus, DVector<f64>) {
    let n = p.h.nrows();
    let m = p.a.nrows();
    let pm = csc(&p.h.upper_triangle());
    let am = csc(&(-&p.a));
    let b: Vec<f64> = (-&p.b).iter().copied().collect();
    let cones = [
        SupportedConeT::ZeroConeT(p.m_eq),
        SupportedConeT::NonnegativeConeT(m - p.m_eq),
    ];
    let settings = DefaultSettingsBuilder::default()
        .verbose(false)
        .tol_gap_abs(1e-11)
        .tol_gap_rel(1e-11)
        .tol_feas(1e-11)
        .build()
        .unwrap();
    let mut solver = DefaultSolver::new(&pm, p.g.as_slice(), &am, &b, &cones, settings).unwrap();
    solver.solve();
    (
        solver.solution.status,
        DVector::from_column_slice(&solver.solution.x[..n]),
    )
}

/// A dense matrix in CSC form (entries that are exactly zero left out).
fn csc(m: &DMatrix<f64>) -> CscMatrix<f64> {
    let mut colptr = vec![0];
    let (mut rowval, mut nzval) = (Vec::new(), Vec::new());
    for c in 0..m.ncols() {
        for r in 0..m.nrows() {
            if m[(r, c)] != 0.0 {
                rowval.push(r);
                nzval.push(m[(r, c)]);
            }
        }
        colptr.push(rowval.len());
    }
    CscMatrix::new(m.nrows(), m.ncols(), colptr, rowval, nzval)
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 200, rng_seed: proptest::test_runner::RngSeed::Fixed(7), ..ProptestConfig::default() })]

    /// The KKT conditions hold to 1e-8 and the solution agrees with Clarabel's to 1e-6.
    #[test]
    fn random_feasible_problems(seed in 0u64..u64::MAX, n in 1usize..13, m_eq in 0usize..4, m_in in 0usize..20) {
        let m_eq = m_eq.min(n - 1);
        let p = random_problem(seed, n, m_eq, m_in);
        let mut qp = DenseQp::new(12, 24);
        load(&mut qp, &p);
        let status = qp.solve();
        prop_assert_eq!(status, QpStatus::Optimal);
        let x = DVector::from_column_slice(qp.solution());
        let lambda = DVector::from_column_slice(qp.multipliers());
        let scale = 1.0 + x.amax() + lambda.amax();
        prop_assert!(kkt_violation(&p, &x, &lambda) <= 1e-8 * scale, "KKT violation {}", kkt_violation(&p, &x, &lambda));
        let (cs, xc) = clarabel_solve(&p);
        prop_assert_eq!(cs, SolverStatus::Solved);
        prop_assert!((&x - &xc).amax() <= 1e-6 * scale, "dense {x} clarabel {xc}");
    }
}

#[test]
fn unconstrained_minimum() {
    let mut qp = DenseQp::new(3, 0);
    qp.resize(3, 0, 0).unwrap();
    qp.hessian_mut()
        .copy_from_slice(&[4.0, 1.0, 0.0, 1.0, 3.0, 0.0, 0.0, 0.0, 2.0]);
    qp.gradient_mut().copy_from_slice(&[1.0, -2.0, 4.0]);
    assert_eq!(qp.solve(), QpStatus::Optimal);
    let h = nalgebra::Matrix3::new(4.0, 1.0, 0.0, 1.0, 3.0, 0.0, 0.0, 0.0, 2.0);
    let expected = -h.try_inverse().unwrap() * nalgebra::Vector3::new(1.0, -2.0, 4.0);
    for (a, b) in qp.solution().iter().zip(expected.iter()) {
        assert!((a - b).abs() < 1e-14);
    }
}

#[test]
fn contradicting_inequalities_are_infeasible() {
    // x >= 1 and −x >= 0.
    let mut qp = DenseQp::new(1, 2);
    qp.resize(1, 0, 2).unwrap();
    qp.hessian_mut()[0] = 1.0;
    qp.normals_mut().copy_from_slice(&[1.0, -1.0]);
    qp.bounds_mut().copy_from_slice(&[1.0, 0.0]);
    assert_eq!(qp.solve(), QpStatus::Infeasible);
}

#[test]
fn inequality_against_equality_is_infeasible() {
    // x + y = 0, x >= 1, y >= 0.
    let mut qp = DenseQp::new(2, 3);
    qp.resize(2, 1, 2).unwrap();
    qp.hessian_mut().copy_from_slice(&[1.0, 0.0, 0.0, 1.0]);
    qp.normals_mut()
        .copy_from_slice(&[1.0, 1.0, 1.0, 0.0, 0.0, 1.0]);
    qp.bounds_mut().copy_from_slice(&[0.0, 1.0, 0.0]);
    assert_eq!(qp.solve(), QpStatus::Infeasible);
}

#[test]
fn dependent_equalities() {
    // x + y = 1 twice (consistent): solved; then x + y = 1 and 2x + 2y = 3: infeasible.
    let mut qp = DenseQp::new(2, 2);
    qp.resize(2, 2, 0).unwrap();
    qp.hessian_mut().copy_from_slice(&[1.0, 0.0, 0.0, 1.0]);
    qp.normals_mut().copy_from_slice(&[1.0, 1.0, 2.0, 2.0]);
    qp.bounds_mut().copy_from_slice(&[1.0, 2.0]);
    assert_eq!(qp.solve(), QpStatus::Optimal);
    assert!((qp.solution()[0] - 0.5).abs() < 1e-14 && (qp.solution()[1] - 0.5).abs() < 1e-14);
    qp.bounds_mut()[1] = 3.0;
    assert_eq!(qp.solve(), QpStatus::Infeasible);
}

#[test]
fn degenerate_active_set_at_a_vertex() {
    // A cone apex: four constraints through the origin in 2-D, minimum pulled outside.
    let mut qp = DenseQp::new(2, 4);
    qp.resize(2, 0, 4).unwrap();
    qp.hessian_mut().copy_from_slice(&[1.0, 0.0, 0.0, 1.0]);
    qp.gradient_mut().copy_from_slice(&[0.0, 1.0]); // unconstrained minimum (0, −1)
    qp.normals_mut()
        .copy_from_slice(&[-1.0, 0.5, 1.0, 0.5, -1.0, 0.6, 1.0, 0.6]);
    assert_eq!(qp.solve(), QpStatus::Optimal);
    assert!(
        qp.solution().iter().all(|x| x.abs() < 1e-12),
        "{:?}",
        qp.solution()
    );
}

#[test]
fn ill_posed_data() {
    let mut qp = DenseQp::new(2, 1);
    qp.resize(2, 0, 1).unwrap();
    qp.hessian_mut().copy_from_slice(&[1.0, 2.0, 2.0, 1.0]); // indefinite
    assert_eq!(qp.solve(), QpStatus::NotPositiveDefinite);
    qp.hessian_mut().copy_from_slice(&[1.0, 0.0, 0.0, 1.0]);
    qp.gradient_mut()[0] = f64::NAN;
    assert_eq!(qp.solve(), QpStatus::NonFiniteData);
    assert!(qp.solution().iter().all(|x| x.is_finite()));
    assert!(matches!(
        qp.resize(3, 0, 0),
        Err(WbcError::Capacity {
            capacity: 2,
            actual: 3,
            ..
        })
    ));
    assert!(matches!(
        qp.resize(2, 1, 1),
        Err(WbcError::Capacity {
            capacity: 1,
            actual: 2,
            ..
        })
    ));
}

#[test]
fn iteration_limit_is_reported() {
    let p = random_problem(3, 10, 0, 20);
    let mut qp = DenseQp::new(10, 20);
    load(&mut qp, &p);
    assert_eq!(qp.solve(), QpStatus::Optimal);
    assert!(qp.iterations() > 1, "needs several active-set changes");
    qp.set_max_iterations(1);
    assert_eq!(qp.solve(), QpStatus::IterationLimit);
    assert!(qp.solution().iter().all(|x| x.is_finite()));
}
