//! The memory layout of the step's dense linear algebra, and its SIMD kernels: the only module
//! of the crate that knows about strides, alignment and vector lanes.
//!
//! - **Rows of a padded stride.** The task Jacobians ([`TaskRows`]) and the normal equations
//!   ([`NormalEquations`]) are stored by rows of the stride [`stride`]`(nv)`: `nv` rounded up
//!   to a multiple of 8, so that every SIMD width of `f64` divides it, a row starts on a whole
//!   vector and its padding is zero (Jacobians) or scratch (`H`, never read).
//! - **Aligned to cache lines.** Each buffer starts on a 64-byte boundary, so with a stride of
//!   a multiple of 8 every row does too and no vector load or store crosses a cache line.
//! - **Lane blocks.** A task with rows `J_r` and weights `w_r` adds `Σ_r (w_r J_ra) J_r` to row
//!   `a` of `H`, in whole vectors from the row's start to the first vector boundary past the
//!   diagonal: one fused multiply-add per task row and vector and no scalar tail (the entries
//!   past the diagonal it also covers are scratch). The kernels are written once, generic over
//!   the instruction set (`pulp`), which is detected at run time: AVX2 + FMA where the CPU has
//!   them (Intel and AMD alike), scalar code otherwise.
//!
//! The kernels load and store `H` by whole, aligned vectors, and the factorization then reads
//! it by elements: a narrower load inside a wider store, which store forwarding serves on every
//! x86-64 core. The Jacobian rows are written by elements at linearization and read by vectors
//! only after the task velocities are computed, not straight after their stores.

use std::mem::size_of;

use nalgebra::{Matrix3xX, Matrix6xX, Vector3};
use pulp::{Arch, Simd, WithSimd};

use crate::cholesky;

/// Row stride of a matrix of `n` columns: `n` rounded up to a multiple of 8 (every SIMD width
/// of `f64`, in lanes, divides it).
fn stride(n: usize) -> usize {
    n.div_ceil(8) * 8
}

/// `f64`s per cache line.
const LINE: usize = 64 / size_of::<f64>();

/// A zeroed buffer of `f64`s that starts on a cache line (64 bytes), in safe code: a vector
/// with `LINE − 1` spare entries, used from its first entry on a cache line.
#[derive(Debug)]
struct AlignedBuffer {
    buf: Vec<f64>,
    len: usize,
}

impl AlignedBuffer {
    fn zeros(len: usize) -> Self {
        Self {
            buf: vec![0.0; len + LINE - 1],
            len,
        }
    }

    /// Where the entries start (found on each use, a few instructions: a moved or cloned
    /// vector may sit at another offset from a cache line).
    fn offset(&self) -> usize {
        self.buf.as_ptr().align_offset(64).min(LINE - 1)
    }

    fn as_slice(&self) -> &[f64] {
        let o = self.offset();
        &self.buf[o..o + self.len]
    }

    fn as_mut_slice(&mut self) -> &mut [f64] {
        let o = self.offset();
        &mut self.buf[o..o + self.len]
    }
}

impl Clone for AlignedBuffer {
    fn clone(&self) -> Self {
        let mut copy = Self::zeros(self.len);
        copy.as_mut_slice().copy_from_slice(self.as_slice());
        copy
    }
}

/// The task Jacobians by rows: `A_g` (rows 0..6: `l` then `k`, world axes, about the CoM), then
/// the linear Jacobian of each foot (three rows per foot, world axes, zero outside the columns
/// that move it).
#[derive(Clone, Debug)]
pub(crate) struct TaskRows {
    n: usize,
    ld: usize,
    buf: AlignedBuffer,
}

impl TaskRows {
    /// Zero Jacobians of `n` columns for the momentum and `feet` feet.
    pub(crate) fn new(n: usize, feet: usize) -> Self {
        let ld = stride(n);
        Self {
            n,
            ld,
            buf: AlignedBuffer::zeros((6 + 3 * feet) * ld),
        }
    }

    fn rows(&self) -> &[f64] {
        self.buf.as_slice()
    }

    fn rows_mut(&mut self) -> &mut [f64] {
        self.buf.as_mut_slice()
    }

    /// Row `r` (its `n` entries, then the padding).
    fn row(&self, r: usize) -> &[f64] {
        &self.rows()[r * self.ld..(r + 1) * self.ld]
    }

    /// Sets `A_g` (6×n).
    pub(crate) fn set_momentum(&mut self, ag: &Matrix6xX<f64>) {
        let ld = self.ld;
        let rows = self.rows_mut();
        for (c, col) in ag.column_iter().enumerate() {
            for (r, &a) in col.iter().enumerate() {
                rows[r * ld + c] = a;
            }
        }
    }

    /// Sets column `c` of the Jacobian of foot `foot`.
    pub(crate) fn set_foot_column(&mut self, foot: usize, c: usize, column: &Vector3<f64>) {
        let ld = self.ld;
        let first = (6 + 3 * foot) * ld + c;
        let rows = self.rows_mut();
        for (r, &a) in column.iter().enumerate() {
            rows[first + r * ld] = a;
        }
    }

    /// Copies `A_g` into `out` (6×n).
    pub(crate) fn momentum_into(&self, out: &mut Matrix6xX<f64>) {
        self.copy_into(0, out);
    }

    /// Copies the Jacobian of foot `foot` into `out` (3×n).
    pub(crate) fn foot_into(&self, foot: usize, out: &mut Matrix3xX<f64>) {
        self.copy_into(6 + 3 * foot, out);
    }

    fn copy_into<R: nalgebra::Dim>(
        &self,
        first: usize,
        out: &mut nalgebra::OMatrix<f64, R, nalgebra::Dyn>,
    ) where
        nalgebra::DefaultAllocator: nalgebra::allocator::Allocator<R, nalgebra::Dyn>,
    {
        for r in 0..out.nrows() {
            for (c, &a) in self.row(first + r)[..self.n].iter().enumerate() {
                out[(r, c)] = a;
            }
        }
    }
}

/// The normal equations `(H + λI) x = g` of an `n×n` symmetric positive-definite `H`,
/// assembled in place from task terms, then factored and solved with a damping `λ` (`H` by
/// rows, lower triangle used; `g` in row `n`, as [`cholesky::factor_damped`] takes them). The
/// factor has its own buffer, so `H` and `g` outlive a solve: another `λ` solves them again.
#[derive(Clone, Debug)]
pub(crate) struct NormalEquations {
    n: usize,
    ld: usize,
    buf: AlignedBuffer,
    /// `L` and `y` of the last factorization, laid out as `buf`.
    factor: AlignedBuffer,
    inv_diag: Vec<f64>,
    /// The SIMD instruction set of the kernels, detected once.
    arch: Arch,
}

impl NormalEquations {
    /// The workspace of `n×n` normal equations.
    pub(crate) fn new(n: usize) -> Self {
        let ld = stride(n);
        Self {
            n,
            ld,
            buf: AlignedBuffer::zeros((n + 1) * ld),
            factor: AlignedBuffer::zeros((n + 1) * ld),
            inv_diag: vec![0.0; n],
            arch: Arch::new(),
        }
    }

    /// `H` (rows `0..n`) and `g` (row `n`).
    fn h_and_g(&mut self) -> (&mut [f64], &mut [f64]) {
        let (n, ld) = (self.n, self.ld);
        let (h, g) = self.buf.as_mut_slice().split_at_mut(n * ld);
        (h, &mut g[..n])
    }

    /// Sets `H = Σ_r w_r a_r a_rᵀ` and `g = Σ_r w_r a_r d_r` over the six rows `a_r` of `A_g`
    /// in `rows`, with weights `weights` and the desired momentum `desired`. It writes every
    /// entry the solve reads: `H` needs no clearing.
    pub(crate) fn set_momentum_task(
        &mut self,
        rows: &TaskRows,
        weights: [f64; 6],
        desired: [f64; 6],
    ) {
        let (n, ld, arch) = (self.n, self.ld, self.arch);
        let (h, g) = self.h_and_g();
        arch.dispatch(RankUpdate::<6, _, true> {
            h,
            g,
            jacobian: &rows.rows()[..6 * ld],
            weights,
            desired,
            columns: 0..n,
            ld,
        });
    }

    /// Adds `w J_fᵀ J_f` to `H` and `w J_fᵀ d` to `g` for foot `foot` of `rows`, whose Jacobian
    /// `J_f` is zero outside the columns `support`.
    pub(crate) fn add_foot_task(
        &mut self,
        rows: &TaskRows,
        foot: usize,
        support: &[usize],
        weight: f64,
        desired: &Vector3<f64>,
    ) {
        let (ld, arch) = (self.ld, self.arch);
        let first = (6 + 3 * foot) * ld;
        let (h, g) = self.h_and_g();
        arch.dispatch(RankUpdate::<3, _, false> {
            h,
            g,
            jacobian: &rows.rows()[first..first + 3 * ld],
            weights: [weight; 3],
            desired: [desired.x, desired.y, desired.z],
            columns: support.iter().copied(),
            ld,
        });
    }

    /// Adds `weight` to `H_ii` and `rhs` to `g_i`.
    pub(crate) fn add_diagonal(&mut self, i: usize, weight: f64, rhs: f64) {
        let ld = self.ld;
        let (h, g) = self.h_and_g();
        h[i * ld + i] += weight;
        g[i] += rhs;
    }

    /// Factors `H + λI = L Lᵀ` (`λ` = `damping`) and solves `(H + λI) x = g` into `x`
    /// ([`cholesky::factor_damped`], [`cholesky::solve_upper`]); `false` (and `x` untouched)
    /// if `H + λI` is not numerically positive definite. `H` and `g` are left as assembled.
    pub(crate) fn factor_and_solve(&mut self, damping: f64, x: &mut [f64]) -> bool {
        let (n, ld) = (self.n, self.ld);
        let l = self.factor.as_mut_slice();
        if !cholesky::factor_damped(self.buf.as_slice(), damping, l, n, ld, &mut self.inv_diag) {
            return false;
        }
        x.copy_from_slice(&l[n * ld..n * ld + n]);
        cholesky::solve_upper(l, n, ld, &self.inv_diag, x);
        true
    }
}

/// `f64` lanes per vector of the instruction set `S`.
fn lanes<S: Simd>() -> usize {
    (size_of::<S::f64s>() / size_of::<f64>()).max(1)
}

/// The term of a task of `R` Jacobian rows (`jacobian`, `R` rows of stride `ld`) in the rows
/// `columns` of `H` and `g` (stride `ld`): for each `a` in `columns`, with `c_r = w_r J_ra`,
/// `H_a,0..=a (+)= Σ_r c_r J_r,0..=a` and `g_a (+)= Σ_r c_r d_r`; `ASSIGN` writes instead of
/// adding. Without `ASSIGN`, a row whose `c` is zero is skipped (it adds nothing).
struct RankUpdate<'a, const R: usize, I, const ASSIGN: bool> {
    h: &'a mut [f64],
    g: &'a mut [f64],
    jacobian: &'a [f64],
    weights: [f64; R],
    desired: [f64; R],
    columns: I,
    ld: usize,
}

impl<const R: usize, I: Iterator<Item = usize>, const ASSIGN: bool> WithSimd
    for RankUpdate<'_, R, I, ASSIGN>
{
    type Output = ();

    #[inline(always)]
    fn with_simd<S: Simd>(self, simd: S) {
        let RankUpdate {
            h,
            g,
            jacobian,
            weights,
            desired,
            columns,
            ld,
        } = self;
        let lanes = lanes::<S>();
        // Loops over `R`, not closures: they unroll in the instruction set's context.
        let mut rows: [&[f64]; R] = [&[]; R];
        let mut vectors: [&[S::f64s]; R] = [&[]; R];
        for r in 0..R {
            rows[r] = &jacobian[r * ld..(r + 1) * ld];
            vectors[r] = S::as_simd_f64s(rows[r]).0;
        }
        for a in columns {
            let mut c = [0.0; R];
            for r in 0..R {
                c[r] = weights[r] * rows[r][a];
            }
            if !ASSIGN && c == [0.0; R] {
                continue;
            }
            let mut rhs = c[0] * desired[0];
            for r in 1..R {
                rhs += c[r] * desired[r];
            }
            g[a] = if ASSIGN { rhs } else { g[a] + rhs };
            let mut splat = [simd.splat_f64s(0.0); R];
            for r in 0..R {
                splat[r] = simd.splat_f64s(c[r]);
            }
            let (xs, _) = S::as_mut_simd_f64s(&mut h[a * ld..(a + 1) * ld]);
            for (k, x) in xs.iter_mut().take(a / lanes + 1).enumerate() {
                let mut acc = if ASSIGN {
                    simd.mul_f64s(splat[0], vectors[0][k])
                } else {
                    simd.mul_add_e_f64s(splat[0], vectors[0][k], *x)
                };
                for r in 1..R {
                    acc = simd.mul_add_e_f64s(splat[r], vectors[r][k], acc);
                }
                *x = acc;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The kernels against the dense products they stand for.
    #[test]
    fn assembles_the_weighted_normal_equations() {
        let n = 11;
        let ag = Matrix6xX::from_fn(n, |r, c| ((r * n + c) as f64 * 0.37).sin());
        let mut foot = Matrix3xX::from_fn(n, |r, c| ((r * n + c) as f64 * 0.53).cos());
        let support = [0, 1, 2, 3, 4, 5, 8, 9];
        for c in (0..n).filter(|c| !support.contains(c)) {
            foot.column_mut(c).fill(0.0);
        }
        let mut rows = TaskRows::new(n, 2);
        rows.set_momentum(&ag);
        for &c in &support {
            rows.set_foot_column(1, c, &foot.column(c).into());
        }
        let (w, d) = (
            [1.0, 2.0, 3.0, 4.0, 5.0, 6.0],
            [0.5, -1.0, 0.25, 2.0, 0.0, 1.0],
        );
        let (wf, df) = (7.0, Vector3::new(0.1, 0.2, -0.3));
        let mut eq = NormalEquations::new(n);
        eq.set_momentum_task(&rows, w, d);
        eq.add_foot_task(&rows, 1, &support, wf, &df);
        for i in 0..n {
            eq.add_diagonal(i, 0.5, 0.5);
        }
        let wm = nalgebra::Matrix6::from_diagonal(&w.into());
        let dv = nalgebra::Vector6::from(d);
        let h = ag.transpose() * wm * &ag
            + foot.transpose() * &foot * wf
            + nalgebra::DMatrix::identity(n, n);
        let g = ag.transpose() * (wm * dv)
            + foot.transpose() * df * wf
            + nalgebra::DVector::from_element(n, 0.5);
        let mut x = vec![0.0; n];
        assert!(eq.factor_and_solve(0.5, &mut x));
        let x = nalgebra::DVector::from_vec(x);
        assert!((&h * x - &g).norm() < 1e-10);
        // The equations outlive the solve: a second damping solves them again.
        let mut x = vec![0.0; n];
        assert!(eq.factor_and_solve(2.5, &mut x));
        let x = nalgebra::DVector::from_vec(x);
        let shifted = h + nalgebra::DMatrix::identity(n, n) * 2.0;
        assert!((shifted * x - g).norm() < 1e-10);
        let mut back = Matrix6xX::zeros(n);
        rows.momentum_into(&mut back);
        assert_eq!(back, ag);
        let mut back = Matrix3xX::zeros(n);
        rows.foot_into(1, &mut back);
        assert_eq!(back, foot);
    }

    #[test]
    fn buffers_start_on_a_cache_line() {
        let mut rows = TaskRows::new(18, 4);
        rows.set_foot_column(3, 17, &Vector3::new(1.0, 2.0, 3.0));
        for copy in [rows.clone(), rows.clone().clone()] {
            assert_eq!(copy.rows().as_ptr().align_offset(64), 0);
            assert_eq!(copy.rows(), rows.rows());
        }
        let eq = NormalEquations::new(18).clone();
        assert_eq!(eq.buf.as_slice().as_ptr().align_offset(64), 0);
        assert_eq!(stride(18) % 8, 0);
    }
}
