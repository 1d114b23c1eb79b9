//! A dense, strictly convex quadratic program, solved by the dual active-set method of Goldfarb
//! and Idnani ("A numerically stable dual method for solving strictly convex quadratic
//! programs", Mathematical Programming 27, 1983) — the method of `quadprog` and `eiquadprog`.
//!
//! ```text
//! minimize   ½ xᵀ H x + gᵀ x                    H symmetric positive definite (n × n)
//! subject to a_iᵀ x  = b_i   for i < m_eq        (equalities first)
//!            a_iᵀ x >= b_i   for m_eq <= i < m
//! ```
//!
//! The optimum satisfies the KKT conditions `H x + g = Σ_i λ_i a_i`, `λ_i >= 0` and
//! `λ_i (a_iᵀ x − b_i) = 0` for the inequalities ([`DenseQp::multipliers`]).
//!
//! **Method.** With `H = L Lᵀ` (Cholesky) the solver starts at the unconstrained minimum
//! `x = −H⁻¹ g` and keeps `J = L⁻ᵀ Q` and an upper-triangular `R` with `Jᵀ N = [R; 0]`, `N` the
//! normals of the active set. It adds the equalities, then repeatedly the most violated
//! inequality `p`: the primal step `z = J₂ J₂ᵀ a_p` moves in the null space of the active
//! constraints, the dual step `r = R⁻¹ J₁ᵀ a_p` changes their multipliers; a full step makes
//! `p` active, a partial step drops the active inequality whose multiplier reaches zero first.
//! Every iterate is dual feasible, so the method ends at the optimum, or proves the constraints
//! infeasible when no step length makes `p` satisfiable (`z = 0` and no multiplier can
//! decrease). Active-set updates are `O(n²)`: a Householder reflection of `J`'s null-space
//! columns when a constraint enters, Givens rotations restoring `R`'s triangle when one leaves.
//!
//! **Why this method.** Strictly convex, small (n ≤ 12 for four feet), and always started from
//! the unconstrained optimum, it needs no warm start and no feasible starting point, and its
//! cost is a Cholesky factorization plus one rank update per active constraint: a few
//! microseconds where an interior-point method (Clarabel) spends tens. Buffers are allocated
//! once by [`DenseQp::new`]; [`DenseQp::solve`] allocates nothing.

use crate::error::WbcError;

/// The numerical outcome of [`DenseQp::solve`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[non_exhaustive]
pub enum QpStatus {
    /// The KKT conditions hold: `x` is the optimum.
    Optimal,
    /// The constraints admit no point: an equality dependent on the others is inconsistent, or
    /// a violated constraint cannot be satisfied together with the active ones.
    Infeasible,
    /// The active-set changes reached [`DenseQp::max_iterations`]; `x` is the last iterate.
    IterationLimit,
    /// `H` is not (numerically) positive definite.
    NotPositiveDefinite,
    /// The problem data contain NaN or infinity.
    NonFiniteData,
}

/// A dense strictly convex QP with its workspace (see the [module docs](self)).
#[derive(Clone, Debug)]
pub struct DenseQp {
    n_cap: usize,
    m_cap: usize,
    n: usize,
    m_eq: usize,
    m: usize,
    /// `H`, row-major `n × n`.
    h: Vec<f64>,
    g: Vec<f64>,
    /// Constraint normals `a_i`, row-major `m × n`.
    a: Vec<f64>,
    b: Vec<f64>,
    /// Cholesky factor `L` (row-major, lower).
    l: Vec<f64>,
    /// `J`, row-major `n × n` (rows are contiguous: `Jᵀ a` for a sparse `a` is a few AXPYs,
    /// and the Givens rotations of one update are applied row by row).
    j: Vec<f64>,
    /// Rotations `(c, s)` of the current update, by the index of the pair's first column.
    rot_c: Vec<f64>,
    rot_s: Vec<f64>,
    /// `R`, column-major `n × n`, upper triangular in its first `q` columns.
    r: Vec<f64>,
    x: Vec<f64>,
    d: Vec<f64>,
    z: Vec<f64>,
    dual_step: Vec<f64>,
    /// Multipliers of the active set, by position.
    u: Vec<f64>,
    /// Constraint index of each active position.
    active: Vec<usize>,
    is_active: Vec<bool>,
    lambda: Vec<f64>,
    /// `‖a_i‖` of every constraint, computed once per solve.
    norms: Vec<f64>,
    /// Per constraint, the indices of its non-zero entries (`nnz[i]` of them, stored from
    /// `i·n_cap`): the rows of contact problems have 2 to 12 of 12.
    pattern: Vec<usize>,
    nnz: Vec<usize>,
    q: usize,
    iterations: usize,
    max_iterations: usize,
}

/// Dot product of two equally long slices, with four partial sums (vectorizable; a single
/// running sum forces one addition after the other).
#[inline]
fn dot(a: &[f64], b: &[f64]) -> f64 {
    let n = a.len().min(b.len());
    let (a4, ar) = a[..n].as_chunks::<4>();
    let (b4, br) = b[..n].as_chunks::<4>();
    let mut acc = [0.0; 4];
    for (x, y) in a4.iter().zip(b4) {
        for k in 0..4 {
            acc[k] += x[k] * y[k];
        }
    }
    let tail: f64 = ar.iter().zip(br).map(|(x, y)| x * y).sum();
    (acc[0] + acc[2]) + (acc[1] + acc[3]) + tail
}

/// `y ← y + α x`.
#[inline]
fn axpy(alpha: f64, x: &[f64], y: &mut [f64]) {
    for (yi, xi) in y.iter_mut().zip(x) {
        *yi += alpha * xi;
    }
}

/// The Givens rotation `(c, s, h)` with `[c s; −s c] [a; b] = [h; 0]`, `h >= 0`. (`√(a² + b²)`
/// rather than `hypot`: the entries here are far from overflow, and `hypot` is a libm call.)
#[inline]
fn givens(a: f64, b: f64) -> (f64, f64, f64) {
    if b == 0.0 {
        return (1.0, 0.0, a);
    }
    let h = (a * a + b * b).sqrt();
    (a / h, b / h, h)
}

/// Applies `[c s; −s c]` to the pair `(row[k0], row[k0 + 1])`.
#[inline]
fn rotate_pair(row: &mut [f64], k0: usize, c: f64, s: f64) {
    if let [a, b, ..] = &mut row[k0..] {
        let (x, y) = (*a, *b);
        *a = c * x + s * y;
        *b = c * y - s * x;
    }
}

impl DenseQp {
    /// A solver for problems of up to `n_cap` variables and `m_cap` constraints. All buffers are
    /// allocated here.
    #[must_use]
    pub fn new(n_cap: usize, m_cap: usize) -> Self {
        Self {
            n_cap,
            m_cap,
            n: 0,
            m_eq: 0,
            m: 0,
            h: vec![0.0; n_cap * n_cap],
            g: vec![0.0; n_cap],
            a: vec![0.0; m_cap * n_cap],
            b: vec![0.0; m_cap],
            l: vec![0.0; n_cap * n_cap],
            j: vec![0.0; n_cap * n_cap],
            rot_c: vec![1.0; n_cap],
            rot_s: vec![0.0; n_cap],
            r: vec![0.0; n_cap * n_cap],
            x: vec![0.0; n_cap],
            d: vec![0.0; n_cap],
            z: vec![0.0; n_cap],
            dual_step: vec![0.0; n_cap],
            u: vec![0.0; n_cap],
            active: vec![0; n_cap],
            is_active: vec![false; m_cap],
            lambda: vec![0.0; m_cap],
            norms: vec![0.0; m_cap],
            pattern: vec![0; m_cap * n_cap],
            nnz: vec![0; m_cap],
            q: 0,
            iterations: 0,
            max_iterations: 20 + 10 * (n_cap + m_cap),
        }
    }

    /// Sets the problem's sizes (`n` variables, `m_eq` equalities, `m_in` inequalities) and
    /// zeroes its data: fill it through [`hessian_mut`](Self::hessian_mut),
    /// [`gradient_mut`](Self::gradient_mut), [`normals_mut`](Self::normals_mut) and
    /// [`bounds_mut`](Self::bounds_mut).
    ///
    /// # Errors
    /// [`WbcError::Capacity`] if `n` or `m_eq + m_in` exceed the capacity.
    pub fn resize(&mut self, n: usize, m_eq: usize, m_in: usize) -> Result<(), WbcError> {
        if n > self.n_cap {
            return Err(WbcError::Capacity {
                what: "QP variables".to_owned(),
                capacity: self.n_cap,
                actual: n,
            });
        }
        let m = m_eq + m_in;
        if m > self.m_cap {
            return Err(WbcError::Capacity {
                what: "QP constraints".to_owned(),
                capacity: self.m_cap,
                actual: m,
            });
        }
        self.n = n;
        self.m_eq = m_eq;
        self.m = m;
        self.h[..n * n].fill(0.0);
        self.g[..n].fill(0.0);
        self.a[..m * n].fill(0.0);
        self.b[..m].fill(0.0);
        self.x[..n].fill(0.0);
        self.lambda[..m].fill(0.0);
        self.q = 0;
        self.iterations = 0;
        Ok(())
    }

    /// Number of variables.
    #[must_use]
    pub fn n(&self) -> usize {
        self.n
    }

    /// Number of constraints (equalities first).
    #[must_use]
    pub fn m(&self) -> usize {
        self.m
    }

    /// Number of equality constraints.
    #[must_use]
    pub fn m_eq(&self) -> usize {
        self.m_eq
    }

    /// `H`, row-major `n × n` (only its lower triangle is read).
    pub fn hessian_mut(&mut self) -> &mut [f64] {
        &mut self.h[..self.n * self.n]
    }

    /// `g` (`n`).
    pub fn gradient_mut(&mut self) -> &mut [f64] {
        &mut self.g[..self.n]
    }

    /// The constraint normals `a_i`, row-major `m × n`, equalities first.
    pub fn normals_mut(&mut self) -> &mut [f64] {
        &mut self.a[..self.m * self.n]
    }

    /// The right-hand sides `b_i` (`m`).
    pub fn bounds_mut(&mut self) -> &mut [f64] {
        &mut self.b[..self.m]
    }

    /// `H` as set (row-major).
    #[must_use]
    pub fn hessian(&self) -> &[f64] {
        &self.h[..self.n * self.n]
    }

    /// `g` as set.
    #[must_use]
    pub fn gradient(&self) -> &[f64] {
        &self.g[..self.n]
    }

    /// The constraint normals as set (row-major `m × n`).
    #[must_use]
    pub fn normals(&self) -> &[f64] {
        &self.a[..self.m * self.n]
    }

    /// The right-hand sides as set.
    #[must_use]
    pub fn bounds(&self) -> &[f64] {
        &self.b[..self.m]
    }

    /// The solution (or last iterate) of the last [`solve`](Self::solve).
    #[must_use]
    pub fn solution(&self) -> &[f64] {
        &self.x[..self.n]
    }

    /// The multipliers `λ_i` of every constraint at the last solve (zero for inactive ones).
    #[must_use]
    pub fn multipliers(&self) -> &[f64] {
        &self.lambda[..self.m]
    }

    /// The indices of the constraints active at the last solve.
    #[must_use]
    pub fn active_set(&self) -> &[usize] {
        &self.active[..self.q]
    }

    /// Active-set changes (additions and drops) of the last solve.
    #[must_use]
    pub fn iterations(&self) -> usize {
        self.iterations
    }

    /// Bound on the active-set changes of one solve. Default `20 + 10 (n_cap + m_cap)`.
    #[must_use]
    pub fn max_iterations(&self) -> usize {
        self.max_iterations
    }

    /// Sets the bound on the active-set changes of one solve (at least 1).
    pub fn set_max_iterations(&mut self, max: usize) {
        self.max_iterations = max.max(1);
    }

    /// Solves the problem as set. Allocates nothing.
    pub fn solve(&mut self) -> QpStatus {
        let n = self.n;
        let m = self.m;
        self.q = 0;
        self.iterations = 0;
        self.lambda[..m].fill(0.0);
        self.is_active[..m].fill(false);
        let finite = self.h[..n * n]
            .iter()
            .chain(&self.g[..n])
            .chain(&self.a[..m * n])
            .chain(&self.b[..m])
            .all(|v| v.is_finite());
        if !finite {
            self.x[..n].fill(0.0);
            return QpStatus::NonFiniteData;
        }
        if !self.factor() {
            self.x[..n].fill(0.0);
            return QpStatus::NotPositiveDefinite;
        }
        for i in 0..m {
            let row = &self.a[i * n..i * n + n];
            let pattern = &mut self.pattern[i * self.n_cap..i * self.n_cap + n];
            let mut k = 0;
            let mut sq = 0.0;
            for (c, &v) in row.iter().enumerate() {
                if v != 0.0 {
                    pattern[k] = c;
                    k += 1;
                    sq += v * v;
                }
            }
            self.nnz[i] = k;
            self.norms[i] = sq.sqrt();
        }
        // Unconstrained minimum x = −J Jᵀ g: w = Jᵀ g = Σ_i g_i J_i (rows), x_i = −J_i · w.
        let w = &mut self.d[..n];
        w.fill(0.0);
        for (i, &gi) in self.g[..n].iter().enumerate() {
            if gi != 0.0 {
                axpy(gi, &self.j[i * n..i * n + n], w);
            }
        }
        for (i, xi) in self.x[..n].iter_mut().enumerate() {
            *xi = -dot(&self.j[i * n..i * n + n], &self.d[..n]);
        }
        let status = self.run();
        for k in 0..self.q {
            self.lambda[self.active[k]] = self.u[k];
        }
        status
    }

    /// Cholesky `H = L Lᵀ` and `J = L⁻ᵀ`; `false` if `H` is not positive definite. `H = I`
    /// (the exact allocation stage) is recognised and gives `J = I` directly.
    fn factor(&mut self) -> bool {
        let n = self.n;
        let j = &mut self.j[..n * n];
        let identity = self.h[..n * n].chunks_exact(n).enumerate().all(|(i, row)| {
            row.iter()
                .enumerate()
                .all(|(c, &v)| v == f64::from(u8::from(c == i)))
        });
        j.fill(0.0);
        if identity {
            for i in 0..n {
                j[i * n + i] = 1.0;
            }
            return true;
        }
        let scale = (0..n)
            .map(|i| self.h[i * n + i].abs())
            .fold(0.0_f64, f64::max)
            .max(f64::MIN_POSITIVE);
        let l = &mut self.l[..n * n];
        for i in 0..n {
            for k in 0..=i {
                let s = self.h[i * n + k] - dot(&l[i * n..i * n + k], &l[k * n..k * n + k]);
                if i == k {
                    if s <= 1e-14 * scale {
                        return false;
                    }
                    l[i * n + i] = s.sqrt();
                } else {
                    l[i * n + k] = s / l[k * n + k];
                }
            }
        }
        // J = L⁻ᵀ: the rows of X = L⁻¹ by forward substitution (X_i = (e_i − Σ_{k<i} L_ik X_k)
        // / L_ii, contiguous row updates), stored in J's buffer, then transposed in place.
        for i in 0..n {
            let (done, rest) = j.split_at_mut(i * n);
            let row = &mut rest[..n];
            row[i] = 1.0;
            for (k, prev) in done.chunks_exact(n).enumerate() {
                let lik = l[i * n + k];
                if lik != 0.0 {
                    axpy(-lik, &prev[..i], &mut row[..i]);
                }
            }
            let inv = 1.0 / l[i * n + i];
            for v in &mut row[..=i] {
                *v *= inv;
            }
        }
        for i in 0..n {
            for c in i + 1..n {
                j.swap(i * n + c, c * n + i);
            }
        }
        true
    }

    /// `d = Jᵀ a_p`, the primal step `z = J₂ d₂` and the dual step `r = R⁻¹ d₁`; returns
    /// `(‖d₂‖², ‖d‖²)` (`zᵀ a_p = ‖d₂‖²`).
    fn directions(&mut self, p: usize) -> (f64, f64) {
        let n = self.n;
        let q = self.q;
        let ap = &self.a[p * n..p * n + n];
        let pattern = &self.pattern[p * self.n_cap..p * self.n_cap + self.nnz[p]];
        let d = &mut self.d[..n];
        d.fill(0.0);
        for &i in pattern {
            axpy(ap[i], &self.j[i * n..i * n + n], d);
        }
        let total = dot(d, d);
        let null = dot(&d[q..], &d[q..]);
        for (i, zi) in self.z[..n].iter_mut().enumerate() {
            *zi = dot(&self.j[i * n + q..i * n + n], &d[q..]);
        }
        for i in (0..q).rev() {
            let mut s = d[i];
            for k in i + 1..q {
                s -= self.r[k * n + i] * self.dual_step[k];
            }
            self.dual_step[i] = s / self.r[i * n + i];
        }
        (null, total)
    }

    /// Makes constraint `p` active (needs [`directions`](Self::directions) for `p` and
    /// `‖d₂‖ > 0`), with multiplier `up`.
    fn add(&mut self, p: usize, up: f64) {
        let n = self.n;
        let q = self.q;
        // A Householder reflection P = I − β v vᵀ on coordinates q..n maps d[q..n] to
        // (α, 0, …, 0) with |α| = ‖d₂‖; then J ← J P, row by row (contiguous).
        let norm = dot(&self.d[q..n], &self.d[q..n]).sqrt();
        let alpha = if self.d[q] > 0.0 { -norm } else { norm };
        let v = &mut self.z[q..n]; // z is free again until the next `directions`
        v.copy_from_slice(&self.d[q..n]);
        v[0] -= alpha;
        let vv = dot(v, v);
        if vv > 0.0 {
            let beta = 2.0 / vv;
            for row in self.j[..n * n].chunks_exact_mut(n) {
                let tail = &mut row[q..];
                let w = beta * dot(tail, v);
                axpy(-w, v, tail);
            }
        }
        self.d[q] = alpha;
        for i in 0..=q {
            self.r[q * n + i] = self.d[i];
        }
        self.u[q] = up;
        self.active[q] = p;
        self.is_active[p] = true;
        self.q = q + 1;
    }

    /// Drops the active constraint at position `pos`.
    fn drop_at(&mut self, pos: usize) {
        let n = self.n;
        let q = self.q;
        self.is_active[self.active[pos]] = false;
        for col in pos..q - 1 {
            for i in 0..=col + 1 {
                self.r[col * n + i] = self.r[(col + 1) * n + i];
            }
            self.u[col] = self.u[col + 1];
            self.active[col] = self.active[col + 1];
        }
        // Restore R's triangle (rotations of rows k, k+1), then J ← J Gᵀ row by row.
        for k in pos..q - 1 {
            let (c, s, h) = givens(self.r[k * n + k], self.r[k * n + k + 1]);
            self.rot_c[k] = c;
            self.rot_s[k] = s;
            self.r[k * n + k] = h;
            self.r[k * n + k + 1] = 0.0;
            for col in k + 1..q - 1 {
                let (a, b) = (self.r[col * n + k], self.r[col * n + k + 1]);
                self.r[col * n + k] = c * a + s * b;
                self.r[col * n + k + 1] = c * b - s * a;
            }
        }
        if pos + 1 < q {
            for row in self.j[..n * n].chunks_exact_mut(n) {
                for k in pos..q - 1 {
                    rotate_pair(row, k, self.rot_c[k], self.rot_s[k]);
                }
            }
        }
        self.q = q - 1;
    }

    /// `a_pᵀ x − b_p`.
    fn residual(&self, p: usize) -> f64 {
        let n = self.n;
        let ap = &self.a[p * n..p * n + n];
        let x = &self.x[..n];
        let pattern = &self.pattern[p * self.n_cap..p * self.n_cap + self.nnz[p]];
        pattern.iter().map(|&i| ap[i] * x[i]).sum::<f64>() - self.b[p]
    }

    /// Feasibility tolerance of constraint `p` when `‖x‖ = x_norm`.
    fn tolerance(&self, p: usize, x_norm: f64) -> f64 {
        1e-10 * (1.0 + self.b[p].abs() + self.norms[p] * x_norm)
    }

    fn x_norm(&self) -> f64 {
        dot(&self.x[..self.n], &self.x[..self.n]).sqrt()
    }

    /// `x ← x + t z`, active multipliers `u ← u − t r`.
    fn take_step(&mut self, t: f64, primal: bool) {
        let n = self.n;
        if primal {
            for (xi, zi) in self.x[..n].iter_mut().zip(&self.z[..n]) {
                *xi += t * zi;
            }
        }
        for k in 0..self.q {
            self.u[k] -= t * self.dual_step[k];
        }
    }

    /// Goldfarb–Idnani's dual method: the equalities first, then, while an inequality is
    /// violated, the most violated one is added (dropping the active ones that block it).
    fn run(&mut self) -> QpStatus {
        if let Err(status) = self.add_equalities() {
            return status;
        }
        let q_eq = self.q;
        loop {
            let Some(p) = self.most_violated() else {
                return QpStatus::Optimal;
            };
            if let Err(status) = self.add_inequality(p, q_eq) {
                return status;
            }
        }
    }

    /// The equalities, each with a full step (of either sign); dependent ones must be
    /// consistent, else the problem is infeasible.
    fn add_equalities(&mut self) -> Result<(), QpStatus> {
        for p in 0..self.m_eq {
            let (null, total) = self.directions(p);
            let s = self.residual(p);
            if null <= 1e-20 * total.max(f64::MIN_POSITIVE) || total == 0.0 {
                if s.abs() <= self.tolerance(p, self.x_norm()) {
                    continue;
                }
                return Err(QpStatus::Infeasible);
            }
            let t = -s / null;
            self.take_step(t, true);
            self.add(p, t);
            self.iterations += 1;
        }
        Ok(())
    }

    /// The most violated inactive inequality, its residual scaled by its normal's length.
    fn most_violated(&self) -> Option<usize> {
        let x_norm = self.x_norm();
        let mut worst = None;
        let mut worst_value = 0.0;
        for p in self.m_eq..self.m {
            if self.is_active[p] {
                continue;
            }
            let s = self.residual(p);
            if s < -self.tolerance(p, x_norm) {
                let v = s / self.norms[p].max(f64::MIN_POSITIVE);
                if v < worst_value {
                    worst_value = v;
                    worst = Some(p);
                }
            }
        }
        worst
    }

    /// The partial step length: the first active inequality (from `q_eq` on) whose multiplier
    /// reaches zero along the dual step, and the step that takes it there.
    fn blocking_constraint(&self, q_eq: usize) -> (f64, Option<usize>) {
        let rmax = self.dual_step[..self.q]
            .iter()
            .fold(0.0_f64, |a, v| a.max(v.abs()));
        let mut t1 = f64::INFINITY;
        let mut blocking = None;
        for k in q_eq..self.q {
            let rk = self.dual_step[k];
            if rk > 1e-12 * rmax.max(1.0) {
                let ratio = self.u[k] / rk;
                if ratio < t1 {
                    t1 = ratio;
                    blocking = Some(k);
                }
            }
        }
        (t1, blocking)
    }

    /// Makes inequality `p` active: full steps when nothing blocks, else partial steps that
    /// drop the blocking constraint, until `p` is satisfied.
    fn add_inequality(&mut self, p: usize, q_eq: usize) -> Result<(), QpStatus> {
        let mut up = 0.0;
        loop {
            if self.iterations >= self.max_iterations {
                return Err(QpStatus::IterationLimit);
            }
            self.iterations += 1;
            let (null, total) = self.directions(p);
            let s = self.residual(p);
            let (t1, blocking) = self.blocking_constraint(q_eq);
            // Full step: makes p active.
            let has_primal = null > 1e-20 * total.max(f64::MIN_POSITIVE) && total > 0.0;
            let t2 = if has_primal {
                (-s / null).max(0.0)
            } else {
                f64::INFINITY
            };
            let t = t1.min(t2);
            if !t.is_finite() {
                return Err(QpStatus::Infeasible);
            }
            // Without a primal direction only the multipliers move.
            self.take_step(t, has_primal);
            up += t;
            if has_primal && t2 <= t1 {
                self.add(p, up);
                return Ok(());
            }
            if let Some(k) = blocking {
                self.drop_at(k);
            }
        }
    }
}
