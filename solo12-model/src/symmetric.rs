//! Symmetric 3×3 matrices (the rotational inertias and the diagonal blocks of articulated
//! inertias) stored by their six distinct entries, with the few products the inertia propagation
//! needs written out: half the arithmetic of a full 3×3 product, and no generic loops.

use nalgebra::Matrix3;

use crate::axis::CoordinateAxis;
use crate::lane::Lane;
use crate::vector::{V3, packed_by_map};

/// A symmetric 3×3 matrix `[[xx, xy, xz], [xy, yy, yz], [xz, yz, zz]]`.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(crate) struct Sym3<L> {
    /// Entries in the order `xx, yy, zz, xy, xz, yz`.
    e: [L; 6],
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

impl<L: Lane> Sym3<L> {
    #[inline(always)]
    pub(crate) fn map<M: Lane>(&self, f: impl Fn(L) -> M) -> Sym3<M> {
        Sym3 { e: self.e.map(f) }
    }

    /// From the entries `xx, yy, zz, xy, xz, yz`.
    #[inline(always)]
    pub(crate) fn new(e: [L; 6]) -> Self {
        Self { e }
    }

    /// `d 1`.
    #[inline(always)]
    pub(crate) fn diagonal(d: L) -> Self {
        let z = L::default();
        Self {
            e: [d, d, d, z, z, z],
        }
    }

    /// The upper triangle of `m` (assumed symmetric), in every lane.
    pub(crate) fn from_upper(m: &Matrix3<f64>) -> Self {
        let s = |i: usize, j: usize| L::splat(m[(i, j)]);
        Self {
            e: [s(0, 0), s(1, 1), s(2, 2), s(0, 1), s(0, 2), s(1, 2)],
        }
    }

    /// Lane `l` as a full matrix.
    pub(crate) fn matrix(&self, l: usize) -> Matrix3<f64> {
        let [xx, yy, zz, xy, xz, yz] = self.e.map(|x| x.lane(l));
        Matrix3::new(xx, xy, xz, xy, yy, yz, xz, yz, zz)
    }

    /// Entry `(i, j)`.
    #[inline(always)]
    pub(crate) fn get(&self, i: usize, j: usize) -> L {
        self.e[at(i, j)]
    }

    /// `S v`.
    #[inline(always)]
    pub(crate) fn mul(&self, v: &V3<L>) -> V3<L> {
        let [xx, yy, zz, xy, xz, yz] = self.e;
        let [x, y, z] = v.0;
        V3([
            xx * x + xy * y + xz * z,
            xy * x + yy * y + yz * z,
            xz * x + yz * y + zz * z,
        ])
    }

    /// Column (= row) `A`.
    #[inline(always)]
    pub(crate) fn column<A: CoordinateAxis>(&self) -> V3<L> {
        let a = A::INDEX;
        V3([self.get(a, 0), self.get(a, 1), self.get(a, 2)])
    }

    /// `S (x e_p + y e_q)`: columns `p` and `q` (those normal to axis `A`) combined.
    #[inline(always)]
    pub(crate) fn column_p_q<A: CoordinateAxis>(&self, x: L, y: L) -> V3<L> {
        let (p, q) = A::PLANE;
        V3([
            self.get(0, p) * x + self.get(0, q) * y,
            self.get(1, p) * x + self.get(1, q) * y,
            self.get(2, p) * x + self.get(2, q) * y,
        ])
    }

    /// The matrix whose only non-zero entries are the `(p, q)` block normal to axis `A`.
    #[inline(always)]
    pub(crate) fn plane<A: CoordinateAxis>(pp: L, qq: L, pq: L) -> Self {
        let (p, q) = A::PLANE;
        let mut e = [L::default(); 6];
        e[at(p, p)] = pp;
        e[at(q, q)] = qq;
        e[at(p, q)] = pq;
        Self { e }
    }

    /// The `(p, q)` block normal to axis `A` turned by `Rot(A, θ)`: `(pp, qq, pq)`.
    #[inline(always)]
    fn plane_turned<A: CoordinateAxis>(&self, s: L, c: L) -> (L, L, L) {
        let (p, q) = A::PLANE;
        let (pp, qq, pq) = (self.get(p, p), self.get(q, q), self.get(p, q));
        let (cc, ss, cs) = (c * c, s * s, c * s);
        let cross = (cs + cs) * pq;
        (
            cc * pp - cross + ss * qq,
            ss * pp + cross + cc * qq,
            cs * (pp - qq) + (cc - ss) * pq,
        )
    }

    /// [`Sym3::conjugate_axis`] of a matrix from [`Sym3::plane`] (only its plane block turns).
    #[inline(always)]
    pub(crate) fn conjugate_plane<A: CoordinateAxis>(&self, s: L, c: L) -> Self {
        let (pp, qq, pq) = self.plane_turned::<A>(s, c);
        Self::plane::<A>(pp, qq, pq)
    }

    /// `E S Eᵀ` for `E = Rot(A, θ)` given `(sin θ, cos θ)`: the axis row turns as a vector in
    /// the plane `(p, q)` normal to the axis, and the `(p, q)` block as a 2×2 tensor.
    #[inline(always)]
    pub(crate) fn conjugate_axis<A: CoordinateAxis>(&self, s: L, c: L) -> Self {
        let a = A::INDEX;
        let (p, q) = A::PLANE;
        let mut out = *self;
        let (ap, aq) = (self.get(a, p), self.get(a, q));
        out.e[at(a, p)] = c * ap - s * aq;
        out.e[at(a, q)] = s * ap + c * aq;
        let (pp, qq, pq) = self.plane_turned::<A>(s, c);
        out.e[at(p, p)] = pp;
        out.e[at(q, q)] = qq;
        out.e[at(p, q)] = pq;
        out
    }

    /// `E S Eᵀ` for a general rotation `E` given by its columns.
    #[inline(always)]
    pub(crate) fn conjugate(&self, e: &[V3<L>; 3]) -> Self {
        // T = E S by columns, then (E S Eᵀ)_ij = Σ_l T_il E_jl.
        let rotate = |v: V3<L>| e[0] * v.at(0) + e[1] * v.at(1) + e[2] * v.at(2);
        let t = [
            rotate(self.column_of(0)),
            rotate(self.column_of(1)),
            rotate(self.column_of(2)),
        ];
        let entry = |i: usize, j: usize| {
            t[0].at(i) * e[0].at(j) + t[1].at(i) * e[1].at(j) + t[2].at(i) * e[2].at(j)
        };
        Self {
            e: [
                entry(0, 0),
                entry(1, 1),
                entry(2, 2),
                entry(0, 1),
                entry(0, 2),
                entry(1, 2),
            ],
        }
    }

    /// Column `j`.
    #[inline(always)]
    fn column_of(&self, j: usize) -> V3<L> {
        V3([self.get(0, j), self.get(1, j), self.get(2, j)])
    }

    /// `S A` by columns, for `A` given by its columns.
    #[inline(always)]
    pub(crate) fn mul_columns(&self, a: &[V3<L>; 3]) -> [V3<L>; 3] {
        [self.mul(&a[0]), self.mul(&a[1]), self.mul(&a[2])]
    }

    /// `S − s u uᵀ`.
    #[inline(always)]
    pub(crate) fn minus_outer(&self, u: &V3<L>, s: L) -> Self {
        let w = *u * s;
        let [xx, yy, zz, xy, xz, yz] = self.e;
        let ([ux, uy, uz], [wx, wy, wz]) = (u.0, w.0);
        Self {
            e: [
                xx - wx * ux,
                yy - wy * uy,
                zz - wz * uz,
                xy - wx * uy,
                xz - wx * uz,
                yz - wy * uz,
            ],
        }
    }

    /// `S − (u wᵀ + w uᵀ) + d 1`.
    #[inline(always)]
    pub(crate) fn minus_symmetric_outer_plus_diagonal(&self, u: &V3<L>, w: &V3<L>, d: L) -> Self {
        let [xx, yy, zz, xy, xz, yz] = self.e;
        let ([ux, uy, uz], [wx, wy, wz]) = (u.0, w.0);
        Self {
            e: [
                xx - (ux * wx + ux * wx) + d,
                yy - (uy * wy + uy * wy) + d,
                zz - (uz * wz + uz * wz) + d,
                xy - (ux * wy + wx * uy),
                xz - (ux * wz + wx * uz),
                yz - (uy * wz + wy * uz),
            ],
        }
    }
}

impl<L: Lane> std::ops::AddAssign for Sym3<L> {
    #[inline(always)]
    fn add_assign(&mut self, o: Sym3<L>) {
        for (x, y) in self.e.iter_mut().zip(o.e) {
            *x += y;
        }
    }
}

packed_by_map!(Sym3);

#[cfg(test)]
mod tests {
    use super::*;
    use crate::axis::{AxisX, AxisY, AxisZ};
    use approx::assert_relative_eq;
    use nalgebra::{Rotation3, Vector3};

    fn sample() -> Sym3<f64> {
        Sym3::from_upper(&Matrix3::new(
            0.3, 0.01, -0.02, 0.01, 0.5, 0.03, -0.02, 0.03, 0.7,
        ))
    }

    fn columns(e: &Matrix3<f64>) -> [V3<f64>; 3] {
        [0, 1, 2].map(|j| V3::from(&e.column(j).into_owned()))
    }

    #[test]
    fn products_match_the_full_matrix() {
        let s = sample();
        let m = s.matrix(0);
        let u = Vector3::new(0.2, -0.4, 0.9);
        let w = Vector3::new(-0.1, 0.3, 0.5);
        let (u2, w2) = (V3::from(&u), V3::from(&w));
        assert_relative_eq!(Vector3::from(s.mul(&u2)), m * u, epsilon = 1e-15);
        assert_relative_eq!(
            s.minus_outer(&u2, 2.0).matrix(0),
            m - u * u.transpose() * 2.0,
            epsilon = 1e-15
        );
        assert_relative_eq!(
            s.minus_symmetric_outer_plus_diagonal(&u2, &w2, 0.4)
                .matrix(0),
            m - (u * w.transpose() + w * u.transpose()) + Matrix3::identity() * 0.4,
            epsilon = 1e-15
        );
        assert_relative_eq!(
            Vector3::from(s.column::<AxisY>()),
            m.column(1).into_owned(),
            epsilon = 0.0
        );
        let (sn, cs) = 0.7_f64.sin_cos();
        for (axis, rotated) in [
            (Vector3::x_axis(), s.conjugate_axis::<AxisX>(sn, cs)),
            (Vector3::y_axis(), s.conjugate_axis::<AxisY>(sn, cs)),
            (Vector3::z_axis(), s.conjugate_axis::<AxisZ>(sn, cs)),
        ] {
            let e = *Rotation3::from_axis_angle(&axis, 0.7).matrix();
            assert_relative_eq!(rotated.matrix(0), e * m * e.transpose(), epsilon = 1e-15);
            assert_relative_eq!(
                s.conjugate(&columns(&e)).matrix(0),
                e * m * e.transpose(),
                epsilon = 1e-15
            );
        }
    }
}
