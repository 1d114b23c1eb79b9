//! Dense Cholesky factorization `H + λI = L Lᵀ` of a small symmetric positive-definite matrix
//! stored by rows in a preallocated slice, written into a second slice, and the matching solve.
//! No allocation. `H` stays as it was, so a larger damping `λ` factors it again without
//! assembling it again.
//!
//! Rows have a stride `ld ≥ n` (`H_ij` at `i·ld + j`, as LAPACK's leading dimension); only the
//! lower triangle is read, the entries past the diagonal are never read or written.

/// `Σ_k u_k v_k` over the shorter of the two, in order.
#[inline(always)]
fn dot(u: &[f64], v: &[f64]) -> f64 {
    u.iter().zip(v).fold(0.0, |s, (a, b)| s + a * b)
}

/// Factors `H + λI` (`H` the `n×n` matrix at the top of `h`, rows of stride `ld ≥ n`, lower
/// triangle read) into `l` (lower triangle written with `L`), writes the reciprocals `1/L_jj`
/// into `inv_diag` for [`solve_upper`], and solves `L y = b` for the right-hand side `b` held
/// in row `n` of `h` (its first `n` entries), writing `y` into row `n` of `l`. `h` is only
/// read. Returns `false` if a pivot is not positive and finite (the matrix is not numerically
/// SPD), or if `ld < n`, `h` or `l` holds fewer than `(n + 1)·ld` entries or `inv_diag` fewer
/// than `n`.
///
/// Column by column (the Cholesky–Crout order): `L_jj = √(h_jj + λ − Σ_{k<j} L_jk²)`, then
/// `L_ij = (h_ij − Σ_{k<j} L_ik L_jk) / L_jj` for `i > j`. Rows are borrowed as slices so that
/// the inner sums run without index checks. For row `n` the same step is the forward
/// substitution `y_j = (b_j − Σ_{k<j} L_jk y_k) / L_jj`: taken with the other rows of each
/// column, it runs beside the pivots' chain of square roots and divisions instead of after it.
pub(crate) fn factor_damped(
    h: &[f64],
    lambda: f64,
    l: &mut [f64],
    n: usize,
    ld: usize,
    inv_diag: &mut [f64],
) -> bool {
    let size = (n + 1) * ld;
    if ld < n || h.len() < size || l.len() < size || inv_diag.len() < n {
        return false;
    }
    for (j, inv_j) in inv_diag.iter_mut().enumerate().take(n) {
        let (_, rest) = l.split_at_mut(j * ld);
        let (row_j, below) = rest.split_at_mut(ld);
        let (lj, tail_j) = row_j.split_at_mut(j);
        let d = (h[j * ld + j] + lambda) - dot(lj, lj);
        if !(d > 0.0 && d.is_finite()) {
            return false;
        }
        let d = d.sqrt();
        tail_j[0] = d;
        let inv = 1.0 / d;
        *inv_j = inv;
        let h_below = h[(j + 1) * ld..size].chunks_exact(ld);
        for (row_i, h_i) in below.chunks_exact_mut(ld).take(n - j).zip(h_below) {
            let (li, tail_i) = row_i.split_at_mut(j);
            tail_i[0] = (h_i[j] - dot(li, lj)) * inv;
        }
    }
    true
}

/// Solves `Lᵀ x = y` in place (`y` becomes `x`) with the factor and the reciprocals of its
/// diagonal written by [`factor_damped`]: with [`factor_damped`]'s `y`, `x` solves `L Lᵀ x = b`.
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
        let h = l.clone();
        let mut inv = vec![0.0; n];
        assert!(factor_damped(&h, 0.0, &mut l, n, ld, &mut inv));
        let mut y = l[n * ld..n * ld + n].to_vec();
        solve_upper(&l, n, ld, &inv, &mut y);
        for i in 0..n {
            assert!((y[i] - x[i]).abs() < 1e-12);
        }
        let mut out = vec![0.0; 6];
        let bad = [1.0, 2.0, 2.0, 1.0, 0.0, 0.0];
        assert!(!factor_damped(&bad, 0.0, &mut out, 2, 2, &mut inv));
        assert!(
            factor_damped(&bad, 3.5, &mut out, 2, 2, &mut inv),
            "damped into SPD"
        );
        let mut padded = vec![0.0; (n + 1) * n];
        padded[..n * n].copy_from_slice(&m);
        let mut out = padded.clone();
        assert!(factor_damped(&padded, 0.0, &mut out, n, n, &mut inv));
        assert!(!factor_damped(&padded, 0.0, &mut out, n, n, &mut [0.0; 2]));
        assert!(!factor_damped(&padded, 0.0, &mut out, n, n - 1, &mut inv));
        assert!(
            !factor_damped(&m, 0.0, &mut out, n, n, &mut inv),
            "no row for the right-hand side"
        );
        assert!(
            !factor_damped(&padded, 0.0, &mut out[..n * n], n, n, &mut inv),
            "no room for the factor's right-hand side"
        );
    }

    /// Factoring `H` with `λ` is factoring `H + λI` with none, bit for bit, and leaves `H`
    /// as it was: a retry with a larger `λ` needs no new assembly.
    #[test]
    fn damping_shifts_the_diagonal_and_keeps_the_matrix() {
        let (n, ld) = (7, 8);
        let mut h = vec![f64::NAN; (n + 1) * ld];
        for i in 0..=n {
            for j in 0..n.min(i + 1) {
                h[i * ld + j] = ((i * 7 + j * 3) as f64 * 0.41).sin();
            }
        }
        // Diagonally dominant, so SPD.
        for i in 0..n {
            h[i * ld + i] = n as f64;
        }
        let kept = h.clone();
        let lambda = 2.75;
        let mut shifted = h.clone();
        for i in 0..n {
            shifted[i * ld + i] += lambda;
        }
        let (mut a, mut b) = (vec![0.0; h.len()], vec![0.0; h.len()]);
        let (mut inv_a, mut inv_b) = (vec![0.0; n], vec![0.0; n]);
        assert!(factor_damped(&h, lambda, &mut a, n, ld, &mut inv_a));
        assert!(factor_damped(&shifted, 0.0, &mut b, n, ld, &mut inv_b));
        for i in 0..=n {
            for j in 0..n.min(i + 1) {
                assert_eq!(
                    a[i * ld + j].to_bits(),
                    b[i * ld + j].to_bits(),
                    "L[{i}][{j}]"
                );
            }
        }
        assert_eq!(inv_a, inv_b);
        assert!(h.iter().zip(&kept).all(|(x, y)| x.to_bits() == y.to_bits()));
    }
}
