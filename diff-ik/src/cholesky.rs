//! In-place dense Cholesky factorization `H = L Lᵀ` of a small symmetric positive-definite
//! matrix stored by rows in a preallocated slice, and the matching solve. No allocation.
//!
//! Rows have a stride `ld ≥ n` (`H_ij` at `i·ld + j`, as LAPACK's leading dimension); only the
//! lower triangle is read, the entries past the diagonal are never read.

/// `Σ_k u_k v_k` over the shorter of the two, in order.
#[inline(always)]
fn dot(u: &[f64], v: &[f64]) -> f64 {
    u.iter().zip(v).fold(0.0, |s, (a, b)| s + a * b)
}

/// Factors the `n×n` matrix at the top of `a` (rows of stride `ld ≥ n`) in place (lower
/// triangle read and overwritten with `L`), writes the reciprocals `1/L_jj` into `inv_diag`
/// for [`solve_upper`], and solves `L y = b` for the right-hand side `b` held in row `n` of
/// `a` (its first `n` entries, overwritten with `y`). Returns `false` if a pivot is not
/// positive and finite (the matrix is not numerically SPD), or if `ld < n`, `a` holds fewer
/// than `(n + 1)·ld` entries or `inv_diag` fewer than `n`.
///
/// Column by column (the Cholesky–Crout order): `L_jj = √(a_jj − Σ_{k<j} L_jk²)`, then
/// `L_ij = (a_ij − Σ_{k<j} L_ik L_jk) / L_jj` for `i > j`. Rows are borrowed as slices so that
/// the inner sums run without index checks. For row `n` the same step is the forward
/// substitution `y_j = (b_j − Σ_{k<j} L_jk y_k) / L_jj`: taken with the other rows of each
/// column, it runs beside the pivots' chain of square roots and divisions instead of after it.
pub(crate) fn factor(a: &mut [f64], n: usize, ld: usize, inv_diag: &mut [f64]) -> bool {
    if ld < n || a.len() < (n + 1) * ld || inv_diag.len() < n {
        return false;
    }
    for (j, inv_j) in inv_diag.iter_mut().enumerate().take(n) {
        let (_, rest) = a.split_at_mut(j * ld);
        let (row_j, below) = rest.split_at_mut(ld);
        let (lj, tail_j) = row_j.split_at_mut(j);
        let d = tail_j[0] - dot(lj, lj);
        if !(d > 0.0 && d.is_finite()) {
            return false;
        }
        let d = d.sqrt();
        tail_j[0] = d;
        let inv = 1.0 / d;
        *inv_j = inv;
        for row_i in below.chunks_exact_mut(ld).take(n - j) {
            let (li, tail_i) = row_i.split_at_mut(j);
            tail_i[0] = (tail_i[0] - dot(li, lj)) * inv;
        }
    }
    true
}

/// Solves `Lᵀ x = y` in place (`y` becomes `x`) with the factor and the reciprocals of its
/// diagonal written by [`factor`]: with [`factor`]'s `y`, `x` solves `L Lᵀ x = b`.
///
/// Column by column: once `x_j = y_j / L_jj` is known, it is removed from every earlier entry
/// (`y_i −= L_ji x_j`, `i < j`). Each unknown then waits on one update after the previous
/// one, a chain of dependent operations about `n` long, bound by latency, not arithmetic;
/// each unknown multiplies by the reciprocal `1/L_jj` rather than divides, a division taking
/// several times a multiplication's latency. (A substitution by rows, which subtracts the
/// newest unknown first, chains all `n²/2` of its operations.)
pub(crate) fn solve_upper(l: &[f64], n: usize, ld: usize, inv_diag: &[f64], y: &mut [f64]) {
    for j in (0..n).rev() {
        let row = &l[j * ld..j * ld + j];
        let x = y[j] * inv_diag[j];
        y[j] = x;
        for (yi, &lji) in y.iter_mut().zip(&row[..j]) {
            *yi -= lji * x;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reconstructs_and_solves() {
        let n = 5;
        let mut m = vec![0.0; n * n];
        for i in 0..n {
            for j in 0..n {
                let (fi, fj) = (i as f64, j as f64);
                m[i * n + j] = 1.0 / (1.0 + fi + fj) + if i == j { 1.0 } else { 0.0 };
            }
        }
        let x: Vec<f64> = (0..n).map(|i| i as f64 - 1.5).collect();
        let b: Vec<f64> = (0..n)
            .map(|i| (0..n).map(|j| m[i * n + j] * x[j]).sum())
            .collect();
        // Padded rows, the right-hand side in row n; the entries past the diagonal are not
        // read.
        let ld = 8;
        let mut l = vec![f64::NAN; (n + 1) * ld];
        for i in 0..n {
            l[i * ld..i * ld + i + 1].copy_from_slice(&m[i * n..i * n + i + 1]);
        }
        l[n * ld..n * ld + n].copy_from_slice(&b);
        let mut inv = vec![0.0; n];
        assert!(factor(&mut l, n, ld, &mut inv));
        let mut y = l[n * ld..n * ld + n].to_vec();
        solve_upper(&l, n, ld, &inv, &mut y);
        for i in 0..n {
            assert!((y[i] - x[i]).abs() < 1e-12);
        }
        let mut bad = vec![1.0, 2.0, 2.0, 1.0, 0.0, 0.0];
        assert!(!factor(&mut bad, 2, 2, &mut inv));
        let mut padded = vec![0.0; (n + 1) * n];
        padded[..n * n].copy_from_slice(&m);
        assert!(factor(&mut padded.clone(), n, n, &mut inv));
        assert!(!factor(&mut padded.clone(), n, n, &mut [0.0; 2]));
        assert!(!factor(&mut padded.clone(), n, n - 1, &mut inv));
        assert!(
            !factor(&mut m.clone(), n, n, &mut inv),
            "no row for the right-hand side"
        );
    }
}
