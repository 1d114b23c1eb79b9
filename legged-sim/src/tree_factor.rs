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

/// The length of the root chain every other coordinate descends from, for the floating-base fast
/// path: a free-flyer's six coordinates.
const BASE: usize = 6;
/// The base rows of `L` packed: row `c < BASE` at `c (c + 1) / 2`, over `[c, c − 1, …, 0]`.
const PACKED: usize = BASE * (BASE + 1) / 2;

/// The factor `L` of `M = Lᵀ L`, row `k` stored over `[k, ancestors of k nearest first]`.
///
/// When the first [`BASE`] coordinates form a chain from which every other coordinate descends (a
/// floating base), every other row ends with the same six base entries and the base rows form one
/// packed triangle: the updates the legs make to the base run on fixed-size arrays.
#[derive(Clone, Debug)]
pub(crate) struct TreeFactor {
    /// Whether the floating-base layout holds.
    floating: bool,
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
        let floating = n >= BASE
            && parent[0].is_none()
            && (1..BASE).all(|k| parent[k] == Some(k - 1))
            && (BASE..n).all(|k| {
                let a = &ancestors[start[k] - k..start[k + 1] - k - 1];
                a.len() >= BASE && a[a.len() - BASE..] == [5, 4, 3, 2, 1, 0]
            });
        let factor = Self {
            floating,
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
        if self.floating {
            self.gather(m);
            self.factor_floating()
        } else {
            self.factor_general(m)
        }
    }

    /// Row `k` of `M` over `[k, ancestors of k]` into the rows of `L` (a leg row's base part is
    /// `M[k, 5], …, M[k, 0]`).
    fn gather(&mut self, m: &DMatrix<f64>) {
        let n = self.len();
        // Symmetric: column k is row k.
        let ms = m.as_slice();
        for k in 0..n {
            let (s, e) = (self.start[k], self.start[k + 1]);
            let column = &ms[k * n..(k + 1) * n];
            let row = &mut self.values[s..e];
            row[0] = column[k];
            let ancestors = &self.ancestors[s - k..e - k - 1];
            if k >= BASE {
                let own = e - s - 1 - BASE;
                for (v, &a) in row[1..1 + own].iter_mut().zip(&ancestors[..own]) {
                    *v = column[a];
                }
                for (t, v) in row[1 + own..].iter_mut().enumerate() {
                    *v = column[BASE - 1 - t];
                }
            } else {
                for (v, &a) in row[1..].iter_mut().zip(ancestors) {
                    *v = column[a];
                }
            }
        }
    }

    /// Right-looking `LᵀL` from the leaves up for the floating-base layout. Each leg row `k`
    /// (its own ancestors, then the six base entries `l_b`) updates the rows of its own ancestors
    /// and the base triangle `H_b −= l_b l_bᵀ`; the base triangle is factored last. Rows with up to
    /// two own ancestors (every row of a three-joint leg) run on fixed-size arrays.
    fn factor_floating(&mut self) -> bool {
        let n = self.len();
        for k in (BASE..n).rev() {
            let own = self.start[k + 1] - self.start[k] - 1 - BASE;
            let ok = match own {
                0 => self.leg_row::<0>(k),
                1 => self.leg_row::<1>(k),
                2 => self.leg_row::<2>(k),
                _ => self.leg_row_any(k, own),
            };
            if !ok {
                return false;
            }
        }
        self.factor_chain()
    }

    /// The elimination of leg row `k` with `M` own ancestors.
    #[inline(always)]
    fn leg_row<const M: usize>(&mut self, k: usize) -> bool {
        let s = self.start[k];
        let (head, tail) = self.values.split_at_mut(s);
        let Some(row) = tail.get_mut(..1 + M + BASE) else {
            return false;
        };
        let d = row[0];
        if !(d.is_finite() && d > 0.0) {
            return false;
        }
        let d = d.sqrt();
        row[0] = d;
        let inv = 1.0 / d;
        let mut own = [0.0; M];
        let mut lb = [0.0; BASE];
        for (o, x) in own.iter_mut().zip(&mut row[1..1 + M]) {
            *x *= inv;
            *o = *x;
        }
        for (l, x) in lb.iter_mut().zip(&mut row[1 + M..]) {
            *x *= inv;
            *l = *x;
        }
        let ancestors = &self.ancestors[s - k..s - k + M];
        for idx in 0..M {
            let lki = own[idx];
            let si = self.start[ancestors[idx]];
            let Some(target) = head.get_mut(si..si + M - idx + BASE) else {
                return false;
            };
            for t in 0..M - idx {
                target[t] -= lki * own[idx + t];
            }
            for t in 0..BASE {
                target[M - idx + t] -= lki * lb[t];
            }
        }
        rank1_base(&mut head[..PACKED], &lb);
        true
    }

    /// [`TreeFactor::leg_row`] for any number of own ancestors.
    fn leg_row_any(&mut self, k: usize, own: usize) -> bool {
        let (s, e) = (self.start[k], self.start[k + 1]);
        let (head, tail) = self.values.split_at_mut(s);
        let row = &mut tail[..e - s];
        let d = row[0];
        if !(d.is_finite() && d > 0.0) {
            return false;
        }
        let d = d.sqrt();
        row[0] = d;
        let inv = 1.0 / d;
        for x in &mut row[1..] {
            *x *= inv;
        }
        let (own_part, base_part) = row[1..].split_at(own);
        let mut lb = [0.0; BASE];
        lb.copy_from_slice(base_part);
        for (idx, &i) in self.ancestors[s - k..s - k + own].iter().enumerate() {
            let lki = own_part[idx];
            let si = self.start[i];
            let target = &mut head[si..si + own - idx + BASE];
            let (t_own, t_base) = target.split_at_mut(own - idx);
            for (h, l) in t_own.iter_mut().zip(&own_part[idx..]) {
                *h -= lki * l;
            }
            for (h, l) in t_base.iter_mut().zip(&lb) {
                *h -= lki * l;
            }
        }
        rank1_base(&mut head[..PACKED], &lb);
        true
    }

    /// `LᵀL` of the base triangle (the chain `BASE − 1, …, 0`).
    fn factor_chain(&mut self) -> bool {
        let base = &mut self.values[..PACKED];
        let mut o = PACKED;
        for k in (0..BASE).rev() {
            o -= k + 1;
            let (head, row) = base.split_at_mut(o);
            let row = &mut row[..k + 1];
            let d = row[0];
            if !(d.is_finite() && d > 0.0) {
                return false;
            }
            let d = d.sqrt();
            row[0] = d;
            for x in &mut row[1..] {
                *x /= d;
            }
            // Ancestor c = k − 1 − idx has its row at c (c + 1) / 2 over [c, …, 0].
            for idx in 0..k {
                let c = k - 1 - idx;
                let lkc = row[1 + idx];
                let oc = c * (c + 1) / 2;
                for (h, l) in head[oc..oc + c + 1].iter_mut().zip(&row[1 + idx..]) {
                    *h -= lkc * l;
                }
            }
        }
        true
    }

    /// Pinocchio's left-looking `U D Uᵀ` for any tree, then `L = D^½ Uᵀ`.
    fn factor_general(&mut self, m: &DMatrix<f64>) -> bool {
        let n = self.len();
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
        let first = if self.floating {
            for i in (BASE..self.len()).rev() {
                let row = self.row(i);
                let own = row.len() - 1 - BASE;
                let yi = x[i] / row[0];
                x[i] = yi;
                for (&a, l) in self.ancestors(i)[..own].iter().zip(&row[1..]) {
                    x[a] -= l * yi;
                }
                for (t, l) in row[1 + own..].iter().enumerate() {
                    x[BASE - 1 - t] -= l * yi;
                }
            }
            BASE
        } else {
            self.len()
        };
        for i in (0..first).rev() {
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
            if self.floating && i >= BASE {
                let own = row.len() - 1 - BASE;
                for (&a, l) in self.ancestors(i)[..own].iter().zip(&row[1..]) {
                    s -= l * x[a];
                }
                for (t, l) in row[1 + own..].iter().enumerate() {
                    s -= l * x[BASE - 1 - t];
                }
            } else {
                for (&a, l) in self.ancestors(i).iter().zip(&row[1..]) {
                    s -= l * x[a];
                }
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
            let len = row.len() - 1;
            let inv = 1.0 / row[0];
            let (done, rest) = x.split_at_mut(p + 1);
            let xp = &mut done[p];
            let y = [xp[0] * inv, xp[1] * inv, xp[2] * inv];
            *xp = y;
            let (Some(rest), Some(l)) = (rest.get_mut(..len), row.get(1..1 + len)) else {
                return;
            };
            for t in 0..len {
                let lt = l[t];
                let xa = &mut rest[t];
                xa[0] -= lt * y[0];
                xa[1] -= lt * y[1];
                xa[2] -= lt * y[2];
            }
        }
    }
}

/// `H_b −= l_b l_bᵀ` on the packed base triangle; `lb[t]` belongs to base coordinate
/// `BASE − 1 − t`, and row `c` of the triangle is `[H_cc, H_c,c−1, …, H_c0]`.
#[inline(always)]
fn rank1_base(base: &mut [f64], lb: &[f64; BASE]) {
    let mut o = 0;
    for c in 0..BASE {
        let lc = lb[BASE - 1 - c];
        for s in 0..=c {
            base[o + s] -= lc * lb[BASE - 1 - (c - s)];
        }
        o += c + 1;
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

    /// A floating base (the chain 0–5) carrying a branching leg (6–9), a four-joint leg (10–13)
    /// and a one-joint leg (14).
    fn floating_tree() -> Vec<Option<usize>> {
        let mut parent = vec![None, Some(0), Some(1), Some(2), Some(3), Some(4)];
        parent.extend([Some(5), Some(6), Some(7), Some(6)]);
        parent.extend([Some(5), Some(10), Some(11), Some(12), Some(5)]);
        parent
    }

    /// The solves against nalgebra's dense Cholesky, and the restricted solve against the full one
    /// for the support of coordinate `c`.
    fn check_solves(parent: &[Option<usize>], c: usize) {
        let m = matrix(parent);
        let mut f = TreeFactor::new(parent).unwrap();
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
        let mut support = vec![c];
        support.extend_from_slice(f.ancestors(c));
        let compact: Vec<[f64; 3]> = (0..support.len())
            .map(|p| [1.0 - 0.4 * p as f64, 0.1 * p as f64, 2.0])
            .collect();
        for side in 0..3 {
            let mut full = vec![0.0; parent.len()];
            for (p, &k) in support.iter().enumerate() {
                full[k] = compact[p][side];
            }
            f.solve_lt(&mut full);
            let mut z = compact.clone();
            f.solve_lt_support(c, &mut z);
            for (k, value) in full.iter().enumerate() {
                match support.iter().position(|&s| s == k) {
                    Some(p) => assert!((value - z[p][side]).abs() < 1e-13),
                    None => assert!(value.abs() < 1e-15),
                }
            }
        }
    }

    #[test]
    fn solves_match_the_dense_inverse() {
        check_solves(&tree(), 4);
        let floating = floating_tree();
        assert!(TreeFactor::new(&floating).unwrap().floating);
        assert!(!TreeFactor::new(&tree()).unwrap().floating);
        for c in [8, 9, 13, 14, 3] {
            check_solves(&floating, c);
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
        let parent = floating_tree();
        for k in [0, 5, 8, 13] {
            let mut m = matrix(&parent);
            m[(k, k)] = -1.0;
            assert!(!TreeFactor::new(&parent).unwrap().factor(&m), "{k}");
        }
    }

    #[test]
    fn rejects_an_order_that_is_not_depth_first() {
        // 2 is a child of 0 but sits after 1, another child of 0 whose subtree it splits.
        assert!(TreeFactor::new(&[None, Some(0), Some(0), Some(1)]).is_none());
        assert!(TreeFactor::new(&[None, Some(1)]).is_none());
    }
}
