//! The `LᵀL` factorisation of a joint-space inertia matrix that keeps the kinematic tree's sparsity
//! (Featherstone, *Rigid Body Dynamics Algorithms*, 2008, §6.5).
//!
//! `M = Lᵀ L` with `L` lower triangular and `L_kj ≠ 0` only when coordinate `j` is `k` or one of
//! its ancestors in the expanded tree (a free-flyer's six coordinates form a chain; a 1-DoF joint's
//! parent is the last coordinate of its parent joint): factoring from the leaves up creates no
//! fill-in. The coordinates are in depth-first order, so the subtree of coordinate `j` is the
//! contiguous range `j..j + n_j`. The factorisation runs in Pinocchio's left-looking form
//! `M = U D Uᵀ` (`U` unit upper triangular, `U_ij ≠ 0` only for `i` an ancestor of `j`):
//!
//! ```text
//! for j from the last coordinate to the first, with s = j+1..j+n_j its proper subtree:
//!     D_j  = M_jj − U_j,s D_s U_j,sᵀ
//!     U_ij = (M_ij − U_i,s D_s U_j,sᵀ) / D_j      for every ancestor i of j
//! ```
//!
//! whose inner products run over contiguous rows; then `L = D^½ Uᵀ`. Each row of `L` is kept
//! densely over its coordinate's ancestors only (for Solo12, 7 to 9 entries per leg row instead of
//! 18). The ancestors of an ancestor are a tail of the coordinate's own list; the solves restricted
//! to one coordinate's support (itself and its ancestors) rest on that.

use nalgebra::DMatrix;

/// The factor `L` of `M = Lᵀ L`, row `k` stored over `[k, ancestors of k nearest first]`.
#[derive(Clone, Debug)]
pub(crate) struct TreeFactor {
    /// Row `k` of `L` is `values[start[k]..start[k + 1]]`: `L_kk`, then `L_k,a` for its ancestors.
    start: Vec<usize>,
    /// The ancestors of coordinate `k`, nearest first: `ancestors[start[k] - k..start[k + 1] - k - 1]`.
    ancestors: Vec<usize>,
    values: Vec<f64>,
    /// Size of each coordinate's subtree (itself included).
    subtree: Vec<usize>,
    /// `U`, row-major n × n (only entries between a coordinate and its descendants are used).
    u: Vec<f64>,
    /// `D`.
    d: Vec<f64>,
    /// `U_j,s ∘ D_s` of the current coordinate.
    tmp: Vec<f64>,
}

impl TreeFactor {
    /// A factor for the tree whose coordinate `k` has parent `parent[k]` (`None` for a root).
    /// Returns `None` unless the coordinates are in depth-first order (a parent before its
    /// children, every subtree a contiguous range).
    pub(crate) fn new(parent: &[Option<usize>]) -> Option<Self> {
        let n = parent.len();
        let mut start = Vec::with_capacity(n + 1);
        let mut ancestors = Vec::new();
        start.push(0);
        for k in 0..n {
            let mut a = parent[k];
            while let Some(p) = a {
                if p >= k || ancestors.len() > n * n {
                    return None;
                }
                ancestors.push(p);
                a = parent[p];
            }
            start.push(ancestors.len() + k + 1);
        }
        let mut subtree = vec![1; n];
        for k in (0..n).rev() {
            if let Some(p) = parent[k] {
                subtree[p] += subtree[k];
            }
        }
        let factor = Self {
            values: vec![0.0; start[n]],
            start,
            ancestors,
            subtree,
            u: vec![0.0; n * n],
            d: vec![0.0; n],
            tmp: vec![0.0; n],
        };
        // Depth-first: every coordinate of j's range descends from j.
        for j in 0..n {
            if j + factor.subtree[j] > n
                || (j + 1..j + factor.subtree[j]).any(|k| !factor.ancestors(k).contains(&j))
            {
                return None;
            }
        }
        Some(factor)
    }

    /// Number of coordinates.
    pub(crate) fn len(&self) -> usize {
        self.start.len() - 1
    }

    /// The ancestors of coordinate `k`, nearest first.
    #[inline]
    pub(crate) fn ancestors(&self, k: usize) -> &[usize] {
        &self.ancestors[self.start[k] - k..self.start[k + 1] - k - 1]
    }

    /// Factors the symmetric positive-definite `m` (only entries between a coordinate and its
    /// ancestors are read). Returns false if `m` is not positive definite (or not finite).
    pub(crate) fn factor(&mut self, m: &DMatrix<f64>) -> bool {
        let n = self.len();
        if m.nrows() != n || m.ncols() != n {
            return false;
        }
        // Symmetric: the column-major storage is also row-major.
        self.u.copy_from_slice(m.as_slice());
        for j in (0..n).rev() {
            let seg = j + 1..j + self.subtree[j];
            let len = seg.len();
            let uj = &self.u[j * n + seg.start..j * n + seg.end];
            let tmp = &mut self.tmp[..len];
            for ((t, u), d) in tmp.iter_mut().zip(uj).zip(&self.d[seg.clone()]) {
                *t = u * d;
            }
            let dj = self.u[j * n + j] - dot(uj, tmp);
            if !(dj.is_finite() && dj > 0.0) {
                return false;
            }
            self.d[j] = dj;
            let dinv = 1.0 / dj;
            let (s, e) = (self.start[j], self.start[j + 1]);
            for &i in &self.ancestors[s - j..e - j - 1] {
                let row = &self.u[i * n + seg.start..i * n + seg.end];
                let uij = (self.u[i * n + j] - dot(row, tmp)) * dinv;
                self.u[i * n + j] = uij;
            }
        }
        // L = D^½ Uᵀ, row k over [k, ancestors of k].
        for k in 0..n {
            let (s, e) = (self.start[k], self.start[k + 1]);
            let root = self.d[k].sqrt();
            self.values[s] = root;
            for (t, &a) in self.ancestors[s - k..e - k - 1].iter().enumerate() {
                self.values[s + 1 + t] = self.u[a * n + k] * root;
            }
        }
        true
    }

    /// Row `k` of `L` over `[k, ancestors of k]`.
    #[inline]
    fn row(&self, k: usize) -> &[f64] {
        &self.values[self.start[k]..self.start[k + 1]]
    }

    /// `x ← L⁻ᵀ x` (solves `Lᵀ y = x`), leaves to root.
    pub(crate) fn solve_lt(&self, x: &mut [f64]) {
        for i in (0..self.len()).rev() {
            let row = self.row(i);
            let yi = x[i] / row[0];
            x[i] = yi;
            for (&a, l) in self.ancestors(i).iter().zip(&row[1..]) {
                x[a] -= l * yi;
            }
        }
    }

    /// `x ← L⁻¹ x` (solves `L y = x`), root to leaves.
    pub(crate) fn solve_l(&self, x: &mut [f64]) {
        for i in 0..self.len() {
            let row = self.row(i);
            let mut s = x[i];
            for (&a, l) in self.ancestors(i).iter().zip(&row[1..]) {
                s -= l * x[a];
            }
            x[i] = s / row[0];
        }
    }

    /// `X ← L⁻ᵀ X` for three right-hand sides that vanish outside the support of coordinate `c`
    /// (`c` and its ancestors), given compactly over `[c, ancestors of c nearest first]` (one
    /// entry per support coordinate, holding the three sides); the result has the same support.
    pub(crate) fn solve_lt_support(&self, c: usize, x: &mut [[f64; 3]]) {
        let support = self.ancestors(c);
        for p in 0..x.len() {
            let i = if p == 0 { c } else { support[p - 1] };
            let row = self.row(i);
            let inv = 1.0 / row[0];
            let y = [x[p][0] * inv, x[p][1] * inv, x[p][2] * inv];
            x[p] = y;
            for (xa, l) in x[p + 1..].iter_mut().zip(&row[1..]) {
                xa[0] -= l * y[0];
                xa[1] -= l * y[1];
                xa[2] -= l * y[2];
            }
        }
    }
}

#[inline]
pub(crate) fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;

    /// A tree: a chain 0–1–2 with two branches (3, 4) and (5) on coordinate 2, and 6 on 0.
    fn tree() -> Vec<Option<usize>> {
        vec![None, Some(0), Some(1), Some(2), Some(3), Some(2), Some(0)]
    }

    /// A positive-definite matrix with the tree's sparsity pattern: `Lᵀ L` of a random factor.
    fn matrix(parent: &[Option<usize>]) -> DMatrix<f64> {
        let n = parent.len();
        let mut l = DMatrix::zeros(n, n);
        let mut x = 0.37_f64;
        let mut next = || {
            x = (x * 7.3 + 0.11).fract();
            x
        };
        for k in 0..n {
            l[(k, k)] = 1.0 + next();
            let mut a = parent[k];
            while let Some(p) = a {
                l[(k, p)] = next() - 0.5;
                a = parent[p];
            }
        }
        l.transpose() * l
    }

    #[test]
    fn solves_match_the_dense_inverse() {
        let parent = tree();
        let m = matrix(&parent);
        let mut f = TreeFactor::new(&parent).unwrap();
        assert!(f.factor(&m));
        let b: Vec<f64> = (0..parent.len()).map(|i| 0.3 * i as f64 - 1.0).collect();
        let mut x = b.clone();
        f.solve_lt(&mut x);
        f.solve_l(&mut x);
        let expected = m
            .clone()
            .cholesky()
            .unwrap()
            .solve(&DMatrix::from_column_slice(b.len(), 1, &b));
        for (xi, ei) in x.iter().zip(expected.iter()) {
            assert!((xi - ei).abs() < 1e-12, "{xi} vs {ei}");
        }
        // The restricted solve agrees with the full one on a vector supported by coordinate 4.
        let support = [4, 3, 2, 1, 0];
        let compact: Vec<[f64; 3]> = (0..support.len())
            .map(|p| [1.0 - 0.4 * p as f64, 0.1 * p as f64, 2.0])
            .collect();
        for side in 0..3 {
            let mut full = vec![0.0; parent.len()];
            for (p, &c) in support.iter().enumerate() {
                full[c] = compact[p][side];
            }
            f.solve_lt(&mut full);
            let mut z = compact.clone();
            f.solve_lt_support(4, &mut z);
            for (p, &c) in support.iter().enumerate() {
                assert!((full[c] - z[p][side]).abs() < 1e-14);
            }
            assert!(full[5].abs() < 1e-15 && full[6].abs() < 1e-15);
        }
    }

    #[test]
    fn rejects_an_indefinite_matrix() {
        let parent = tree();
        let mut m = matrix(&parent);
        m[(3, 3)] = -1.0;
        assert!(!TreeFactor::new(&parent).unwrap().factor(&m));
        let mut m = matrix(&parent);
        m[(0, 0)] = f64::NAN;
        assert!(!TreeFactor::new(&parent).unwrap().factor(&m));
    }

    #[test]
    fn rejects_an_order_that_is_not_depth_first() {
        // 2 is a child of 0 but sits after 1, another child of 0 whose subtree it splits.
        assert!(TreeFactor::new(&[None, Some(0), Some(0), Some(1)]).is_none());
        assert!(TreeFactor::new(&[None, Some(1)]).is_none());
    }
}
