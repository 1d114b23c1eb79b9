//! The tasks' blocks of the normal equations `H = Σ_i w_i J_iᵀ J_i`, `g = Σ_i w_i J_iᵀ ẋ_i`
//! on SIMD vectors, for the tasks whose Jacobian rows are dense: the centroidal momentum
//! (`A_g`, six rows) and each foot (three rows, nonzero in the columns that move it).
//!
//! `H` is stored as [`crate::cholesky`] stores it: by rows of stride `ld`, lower triangle
//! used. A task with rows `J_r` (stored with the same stride and zero padding) adds
//! `Σ_r (w_r J_ra) J_r` to row `a`, in whole vectors from the row's start to the first vector
//! boundary past the diagonal: one fused multiply-add per task row and vector, and no scalar
//! tail. The entries past the diagonal it also covers are scratch. The centroidal block is
//! written first (it assigns, so `H` needs no clearing); a foot adds to the rows of its
//! columns only. In scalar form these sums took about half of the assembly.

use std::mem::size_of;

use nalgebra::Vector3;
use pulp::{Arch, Simd, WithSimd};

/// The centroidal task, to write into `h` (`n` rows of stride `ld`; the lower triangle and
/// `g` need not be cleared first): `a_rows` holds `A_g` by rows (6 rows of stride `ld`, zero
/// past column `n`), `w` the weight of each row, `desired` the desired momentum
/// `h_des = [l_des; k_des]`. `ld` is a multiple of 8; the sizes are the caller's to check.
pub(crate) struct MomentumBlock<'a> {
    pub(crate) h: &'a mut [f64],
    pub(crate) g: &'a mut [f64],
    pub(crate) a_rows: &'a [f64],
    pub(crate) w: [f64; 6],
    pub(crate) desired: [f64; 6],
    pub(crate) n: usize,
    pub(crate) ld: usize,
}

/// `f64` lanes per vector of the instruction set `S`.
fn lanes<S: Simd>() -> usize {
    (size_of::<S::f64s>() / size_of::<f64>()).max(1)
}

impl MomentumBlock<'_> {
    /// Writes `h` and `g`, on the instruction set `arch` stands for.
    pub(crate) fn write(self, arch: Arch) {
        arch.dispatch(self);
    }
}

impl WithSimd for MomentumBlock<'_> {
    type Output = ();

    #[inline(always)]
    fn with_simd<S: Simd>(self, simd: S) {
        let MomentumBlock {
            h,
            g,
            a_rows,
            w,
            desired,
            n,
            ld,
        } = self;
        let lanes = lanes::<S>();
        let row = |r: usize| &a_rows[r * ld..(r + 1) * ld];
        let (r0, r1, r2, r3, r4, r5) = (row(0), row(1), row(2), row(3), row(4), row(5));
        // No closure or array map touches a vector: they would not be compiled for the
        // instruction set `S` stands for, and each vector would cross a call.
        let (v0, v1, v2) = (
            S::as_simd_f64s(r0).0,
            S::as_simd_f64s(r1).0,
            S::as_simd_f64s(r2).0,
        );
        let (v3, v4, v5) = (
            S::as_simd_f64s(r3).0,
            S::as_simd_f64s(r4).0,
            S::as_simd_f64s(r5).0,
        );
        for (a, row) in h.chunks_exact_mut(ld).take(n).enumerate() {
            let c = [
                w[0] * r0[a],
                w[1] * r1[a],
                w[2] * r2[a],
                w[3] * r3[a],
                w[4] * r4[a],
                w[5] * r5[a],
            ];
            g[a] = c[0] * desired[0]
                + c[1] * desired[1]
                + c[2] * desired[2]
                + c[3] * desired[3]
                + c[4] * desired[4]
                + c[5] * desired[5];
            let (c0, c1, c2) = (
                simd.splat_f64s(c[0]),
                simd.splat_f64s(c[1]),
                simd.splat_f64s(c[2]),
            );
            let (c3, c4, c5) = (
                simd.splat_f64s(c[3]),
                simd.splat_f64s(c[4]),
                simd.splat_f64s(c[5]),
            );
            let (xs, _) = S::as_mut_simd_f64s(row);
            for (k, x) in xs.iter_mut().take(a / lanes + 1).enumerate() {
                let mut acc = simd.mul_f64s(c0, v0[k]);
                acc = simd.mul_add_e_f64s(c1, v1[k], acc);
                acc = simd.mul_add_e_f64s(c2, v2[k], acc);
                acc = simd.mul_add_e_f64s(c3, v3[k], acc);
                acc = simd.mul_add_e_f64s(c4, v4[k], acc);
                *x = simd.mul_add_e_f64s(c5, v5[k], acc);
            }
        }
    }
}

/// The feet's tasks, to add into `h` and `g` (written by [`MomentumBlock`] first): foot `k`
/// has the Jacobian rows `rows[3k·ld..(3k+3)·ld]` (its linear velocity, world frame, zero
/// outside `support[k]`), the columns `support[k]` that move it, and the desired velocity and
/// weight `tasks[k]`. `ld` is a multiple of 8; the sizes are the caller's to check.
pub(crate) struct FootBlocks<'a> {
    pub(crate) h: &'a mut [f64],
    pub(crate) g: &'a mut [f64],
    pub(crate) rows: &'a [f64],
    pub(crate) support: &'a [Vec<usize>],
    pub(crate) tasks: &'a [(Vector3<f64>, f64)],
    pub(crate) ld: usize,
}

impl FootBlocks<'_> {
    /// Adds the feet's terms into `h` and `g`, on the instruction set `arch` stands for.
    pub(crate) fn add(self, arch: Arch) {
        arch.dispatch(self);
    }
}

impl WithSimd for FootBlocks<'_> {
    type Output = ();

    #[inline(always)]
    fn with_simd<S: Simd>(self, simd: S) {
        let FootBlocks {
            h,
            g,
            rows,
            support,
            tasks,
            ld,
        } = self;
        let lanes = lanes::<S>();
        for ((jac, cols), (des, w)) in rows.chunks_exact(3 * ld).zip(support).zip(tasks) {
            let (j0, j1, j2) = (&jac[..ld], &jac[ld..2 * ld], &jac[2 * ld..]);
            let (v0, v1, v2) = (
                S::as_simd_f64s(j0).0,
                S::as_simd_f64s(j1).0,
                S::as_simd_f64s(j2).0,
            );
            for &a in cols {
                let c = [w * j0[a], w * j1[a], w * j2[a]];
                if c == [0.0; 3] {
                    continue;
                }
                g[a] += c[0] * des.x + c[1] * des.y + c[2] * des.z;
                let (c0, c1, c2) = (
                    simd.splat_f64s(c[0]),
                    simd.splat_f64s(c[1]),
                    simd.splat_f64s(c[2]),
                );
                let (xs, _) = S::as_mut_simd_f64s(&mut h[a * ld..(a + 1) * ld]);
                for (k, x) in xs.iter_mut().take(a / lanes + 1).enumerate() {
                    let mut acc = simd.mul_add_e_f64s(c0, v0[k], *x);
                    acc = simd.mul_add_e_f64s(c1, v1[k], acc);
                    *x = simd.mul_add_e_f64s(c2, v2[k], acc);
                }
            }
        }
    }
}
