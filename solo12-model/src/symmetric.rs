//! Symmetric 3×3 matrices (the rotational inertias and the diagonal blocks of articulated
//! inertias) stored by their six distinct entries, with the few products the inertia propagation
//! needs written out: half the arithmetic of a full 3×3 product, and no generic loops.

use nalgebra::{Matrix3, Vector3};

use crate::joint::CoordinateAxis;

/// A symmetric 3×3 matrix `[[xx, xy, xz], [xy, yy, yz], [xz, yz, zz]]`.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(crate) struct Sym3 {
    /// Entries in the order `xx, yy, zz, xy, xz, yz`.
    e: [f64; 6],
}

/// Position in `Sym3::e` of entry `(i, j)`.
#[inline(always)]
const fn at(i: usize, j: usize) -> usize {
    if i == j {
        i
    } else {
        // (0, 1) → 3, (0, 2) → 4, (1, 2) → 5.
        i + j + 2
    }
}

impl Sym3 {
    /// From the entries `xx, yy, zz, xy, xz, yz`.
    #[inline(always)]
    pub(crate) fn new(e: [f64; 6]) -> Self {
        Self { e }
    }

    /// `d 1`.
    #[inline(always)]
    pub(crate) fn diagonal(d: f64) -> Self {
        Self {
            e: [d, d, d, 0.0, 0.0, 0.0],
        }
    }

    /// The upper triangle of `m` (assumed symmetric).
    #[inline]
    pub(crate) fn from_upper(m: &Matrix3<f64>) -> Self {
        Self {
            e: [
                m[(0, 0)],
                m[(1, 1)],
                m[(2, 2)],
                m[(0, 1)],
                m[(0, 2)],
                m[(1, 2)],
            ],
        }
    }

    /// Entry `(i, j)`.
    #[inline(always)]
    pub(crate) fn get(&self, i: usize, j: usize) -> f64 {
        self.e[at(i, j)]
    }

    /// The full matrix.
    #[inline]
    pub(crate) fn matrix(&self) -> Matrix3<f64> {
        let [xx, yy, zz, xy, xz, yz] = self.e;
        Matrix3::new(xx, xy, xz, xy, yy, yz, xz, yz, zz)
    }

    /// `S v`.
    #[inline(always)]
    pub(crate) fn mul(&self, v: &Vector3<f64>) -> Vector3<f64> {
        let [xx, yy, zz, xy, xz, yz] = self.e;
        Vector3::new(
            xx * v.x + xy * v.y + xz * v.z,
            xy * v.x + yy * v.y + yz * v.z,
            xz * v.x + yz * v.y + zz * v.z,
        )
    }

    /// Column (= row) `A`.
    #[inline(always)]
    pub(crate) fn column<A: CoordinateAxis>(&self) -> Vector3<f64> {
        let a = A::INDEX;
        Vector3::new(self.get(a, 0), self.get(a, 1), self.get(a, 2))
    }

    /// The matrix whose only non-zero entries are the `(p, q)` block normal to axis `A`.
    #[inline(always)]
    pub(crate) fn plane<A: CoordinateAxis>(pp: f64, qq: f64, pq: f64) -> Self {
        let (p, q) = ((A::INDEX + 1) % 3, (A::INDEX + 2) % 3);
        let mut e = [0.0; 6];
        e[at(p, p)] = pp;
        e[at(q, q)] = qq;
        e[at(p, q)] = pq;
        Self { e }
    }

    /// `S (x e_p + y e_q)`: columns `p` and `q` (those normal to axis `A`) combined.
    #[inline(always)]
    pub(crate) fn column_p_q<A: CoordinateAxis>(&self, x: f64, y: f64) -> Vector3<f64> {
        let (p, q) = ((A::INDEX + 1) % 3, (A::INDEX + 2) % 3);
        Vector3::new(
            self.get(0, p) * x + self.get(0, q) * y,
            self.get(1, p) * x + self.get(1, q) * y,
            self.get(2, p) * x + self.get(2, q) * y,
        )
    }

    /// [`Sym3::conjugate_axis`] of a matrix from [`Sym3::plane`] (only its plane block turns).
    #[inline(always)]
    pub(crate) fn conjugate_plane<A: CoordinateAxis>(&self, s: f64, c: f64) -> Self {
        let (p, q) = ((A::INDEX + 1) % 3, (A::INDEX + 2) % 3);
        let (pp, qq, pq) = (self.get(p, p), self.get(q, q), self.get(p, q));
        let (cc, ss, cs) = (c * c, s * s, c * s);
        let cross = 2.0 * cs * pq;
        Self::plane::<A>(
            cc * pp - cross + ss * qq,
            ss * pp + cross + cc * qq,
            cs * (pp - qq) + (cc - ss) * pq,
        )
    }

    /// `S − s u uᵀ`.
    #[inline(always)]
    pub(crate) fn minus_outer(&self, u: &Vector3<f64>, s: f64) -> Self {
        let w = u * s;
        let [xx, yy, zz, xy, xz, yz] = self.e;
        Self {
            e: [
                xx - w.x * u.x,
                yy - w.y * u.y,
                zz - w.z * u.z,
                xy - w.x * u.y,
                xz - w.x * u.z,
                yz - w.y * u.z,
            ],
        }
    }

    /// `S − (u wᵀ + w uᵀ) + d 1`.
    #[inline(always)]
    pub(crate) fn minus_symmetric_outer_plus_diagonal(
        &self,
        u: &Vector3<f64>,
        w: &Vector3<f64>,
        d: f64,
    ) -> Self {
        let [xx, yy, zz, xy, xz, yz] = self.e;
        Self {
            e: [
                xx - 2.0 * u.x * w.x + d,
                yy - 2.0 * u.y * w.y + d,
                zz - 2.0 * u.z * w.z + d,
                xy - (u.x * w.y + w.x * u.y),
                xz - (u.x * w.z + w.x * u.z),
                yz - (u.y * w.z + w.y * u.z),
            ],
        }
    }

    /// `E S Eᵀ` for `E = Rot(A, θ)` given `(sin θ, cos θ)`: the axis row turns as a vector in
    /// the plane `(p, q)` normal to the axis, and the `(p, q)` block as a 2×2 tensor.
    #[inline(always)]
    pub(crate) fn conjugate_axis<A: CoordinateAxis>(&self, s: f64, c: f64) -> Self {
        let a = A::INDEX;
        let (p, q) = ((a + 1) % 3, (a + 2) % 3);
        let mut out = *self;
        let (ap, aq) = (self.get(a, p), self.get(a, q));
        out.e[at(a, p)] = c * ap - s * aq;
        out.e[at(a, q)] = s * ap + c * aq;
        let (pp, qq, pq) = (self.get(p, p), self.get(q, q), self.get(p, q));
        let (cc, ss, cs) = (c * c, s * s, c * s);
        let cross = 2.0 * cs * pq;
        out.e[at(p, p)] = cc * pp - cross + ss * qq;
        out.e[at(q, q)] = ss * pp + cross + cc * qq;
        out.e[at(p, q)] = cs * (pp - qq) + (cc - ss) * pq;
        out
    }

    /// `E S Eᵀ` for a general rotation.
    #[inline]
    pub(crate) fn conjugate(&self, e: &Matrix3<f64>) -> Self {
        Self::from_upper(&(e * self.matrix() * e.transpose()))
    }
}

impl std::ops::Add for Sym3 {
    type Output = Sym3;
    #[inline(always)]
    fn add(self, o: Sym3) -> Sym3 {
        let mut e = self.e;
        for (x, y) in e.iter_mut().zip(o.e) {
            *x += y;
        }
        Sym3 { e }
    }
}

impl std::ops::AddAssign for Sym3 {
    #[inline(always)]
    fn add_assign(&mut self, o: Sym3) {
        for (x, y) in self.e.iter_mut().zip(o.e) {
            *x += y;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::joint::{Axis, AxisX, AxisY, AxisZ};
    use approx::assert_relative_eq;

    fn sample() -> Sym3 {
        Sym3::from_upper(&Matrix3::new(
            0.3, 0.01, -0.02, 0.01, 0.5, 0.03, -0.02, 0.03, 0.7,
        ))
    }

    #[test]
    fn products_match_the_full_matrix() {
        let s = sample();
        let m = s.matrix();
        let u = Vector3::new(0.2, -0.4, 0.9);
        let w = Vector3::new(-0.1, 0.3, 0.5);
        assert_relative_eq!(s.mul(&u), m * u, epsilon = 1e-15);
        assert_relative_eq!(
            s.minus_outer(&u, 2.0).matrix(),
            m - u * u.transpose() * 2.0,
            epsilon = 1e-15
        );
        assert_relative_eq!(
            s.minus_symmetric_outer_plus_diagonal(&u, &w, 0.4).matrix(),
            m - (u * w.transpose() + w * u.transpose()) + Matrix3::identity() * 0.4,
            epsilon = 1e-15
        );
        assert_relative_eq!(s.column::<AxisY>(), m.column(1).into_owned(), epsilon = 0.0);
        let (sn, cs) = 0.7_f64.sin_cos();
        for (axis, rotated) in [
            (Axis::X, s.conjugate_axis::<AxisX>(sn, cs)),
            (Axis::Y, s.conjugate_axis::<AxisY>(sn, cs)),
            (Axis::Z, s.conjugate_axis::<AxisZ>(sn, cs)),
        ] {
            let e = axis.rotate(&Matrix3::identity(), sn, cs);
            assert_relative_eq!(rotated.matrix(), e * m * e.transpose(), epsilon = 1e-15);
            assert_relative_eq!(
                s.conjugate(&e).matrix(),
                e * m * e.transpose(),
                epsilon = 1e-15
            );
        }
    }
}
