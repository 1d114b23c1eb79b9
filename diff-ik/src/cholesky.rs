//! In-place dense Cholesky factorization `H = L Lᵀ` of a small symmetric positive-definite
//! matrix stored row-major in a preallocated slice, and the matching solve. No allocation.

/// `Σ_k u_k v_k` over the shorter of the two, in order.
#[inline(always)]
fn dot(u: &[f64], v: &[f64]) -> f64 {
    u.iter().zip(v).fold(0.0, |s, (a, b)| s + a * b)
}

/// Factors the `n×n` row-major `a` in place (lower triangle read and overwritten with `L`).
/// Returns `false` if a pivot is not positive and finite (the matrix is not numerically SPD),
/// or if `a` holds fewer than `n²` entries.
///
/// Column by column (the Cholesky–Crout order): `L_jj = √(a_jj − Σ_{k<j} L_jk²)`, then
/// `L_ij = (a_ij − Σ_{k<j} L_ik L_jk) / L_jj` for `i > j`. Rows are borrowed as slices so that
/// the inner sums run without index checks.
pub(crate) fn factor(a: &mut [f64], n: usize) -> bool {
    if a.len() < n * n {
        return false;
    }
    for j in 0..n {
        let (_, rest) = a.split_at_mut(j * n);
        let (row_j, below) = rest.split_at_mut(n);
        let (lj, tail_j) = row_j.split_at_mut(j);
        let d = tail_j[0] - dot(lj, lj);
        if !(d > 0.0 && d.is_finite()) {
            return false;
        }
        let d = d.sqrt();
        tail_j[0] = d;
        let inv = 1.0 / d;
        for row_i in below.chunks_exact_mut(n).take(n - j - 1) {
            let (li, tail_i) = row_i.split_at_mut(j);
            tail_i[0] = (tail_i[0] - dot(li, lj)) * inv;
        }
    }
    true
}

/// Solves `L Lᵀ x = b` in place (`b` becomes `x`) with the factor written by [`factor`].
///
/// Both substitutions go column by column: once `y_j = b_j / L_jj` is known, it is removed
/// from every later entry (`b_i −= L_ij y_j`, `i > j`), and once `x_j = y_j / L_jj` is, from
/// every earlier one (`y_i −= L_ji x_j`, `i < j`). Each unknown then waits on one update
/// after the previous one, a chain of dependent operations about `2n` long; the
/// substitutions are bound by that latency, not by arithmetic. (A backward substitution by
/// rows, which subtracts the newest unknown first, chains all `n²/2` of its operations.)
pub(crate) fn solve(l: &[f64], n: usize, b: &mut [f64]) {
    for j in 0..n {
        let y = b[j] / l[j * n + j];
        b[j] = y;
        for (i, bi) in b.iter_mut().enumerate().take(n).skip(j + 1) {
            *bi -= l[i * n + j] * y;
        }
    }
    for j in (0..n).rev() {
        let row = &l[j * n..j * n + j + 1];
        let x = b[j] / row[j];
        b[j] = x;
        for (bi, &lji) in b.iter_mut().zip(&row[..j]) {
            *bi -= lji * x;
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
        let mut b: Vec<f64> = (0..n)
            .map(|i| (0..n).map(|j| m[i * n + j] * x[j]).sum())
            .collect();
        let mut l = m.clone();
        assert!(factor(&mut l, n));
        solve(&l, n, &mut b);
        for i in 0..n {
            assert!((b[i] - x[i]).abs() < 1e-12);
        }
        let mut bad = vec![1.0, 2.0, 2.0, 1.0];
        assert!(!factor(&mut bad, 2));
    }
}
