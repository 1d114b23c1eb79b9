//! Spatial inertias in the forms the local-frame algorithms propagate from a joint frame to its
//! parent's, over a [`Lane`] type: a rigid body's inertia about its centre of mass
//! ([`CentroidalInertia`], the Newton–Euler equations of RNEA), a rigid (or composite) body's
//! inertia about a frame origin ([`OriginInertia`], CRBA and CCRBA), and an articulated-body
//! inertia ([`ArticulatedInertia`], ABA). Linear parts first.

use nalgebra::{Matrix3, Matrix6};

use crate::axis::CoordinateAxis;
use crate::frame::{AxisFrame, FrameOps};
use crate::lane::Lane;
use crate::spatial::{Inertia, skew};
use crate::symmetric::Sym3;
use crate::vector::{Frc, Mot, V3, packed_by_map};

/// An inertia that can be applied to a motion and read by columns.
pub(crate) trait Columns<L: Lane> {
    /// `I m`.
    fn apply(&self, m: &Mot<L>) -> Frc<L>;
    /// `I [0; e_A]`, the column of the angular coordinate `A`.
    fn angular_column<A: CoordinateAxis>(&self) -> Frc<L>;
}

/// A rigid body's inertia by its mass `m`, centre of mass `c` and rotational inertia `I_c` about
/// the centre of mass (joint frame), for the Newton–Euler equations.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(crate) struct CentroidalInertia<L> {
    pub(crate) mass: L,
    pub(crate) com: V3<L>,
    pub(crate) rotational: Sym3<L>,
}

impl<L: Lane> CentroidalInertia<L> {
    /// Every lane `i`.
    pub(crate) fn splat(i: &Inertia) -> Self {
        Self {
            mass: L::splat(i.mass),
            com: V3::splat(&i.lever),
            rotational: Sym3::from_upper(&i.rotational),
        }
    }

    #[inline(always)]
    pub(crate) fn map<M: Lane>(&self, f: impl Fn(L) -> M + Copy) -> CentroidalInertia<M> {
        CentroidalInertia {
            mass: f(self.mass),
            com: self.com.map(f),
            rotational: self.rotational.map(f),
        }
    }

    /// The velocity-product force `v ×* (I v)` (Newton–Euler at zero acceleration):
    /// `f_lin = m ω × v_c`, `f_ang = ω × (I_c ω) + c × f_lin`.
    #[inline(always)]
    pub(crate) fn bias(&self, v: &Mot<L>) -> Frc<L> {
        let (w, c) = (&v.angular, &self.com);
        let vc = v.linear - c.cross(w);
        let linear = w.cross(&vc) * self.mass;
        let angular = w.cross(&self.rotational.mul(w)) + c.cross(&linear);
        Frc { linear, angular }
    }

    /// The Newton–Euler force `f = I a + v ×* (I v)` at the frame origin, from the centre of
    /// mass: with `v_c = v − c × ω` and `a_c = a − c × α` (the centre of mass's velocity and
    /// acceleration, up to `ω × v_c`), `f_lin = m (a_c + ω × v_c)` and
    /// `f_ang = I_c α + ω × (I_c ω) + c × f_lin`.
    #[inline(always)]
    pub(crate) fn newton_euler(&self, v: &Mot<L>, a: &Mot<L>) -> Frc<L> {
        let (w, alpha, c) = (&v.angular, &a.angular, &self.com);
        let vc = v.linear - c.cross(w);
        let ac = a.linear - c.cross(alpha);
        let linear = (ac + w.cross(&vc)) * self.mass;
        let angular =
            self.rotational.mul(alpha) + w.cross(&self.rotational.mul(w)) + c.cross(&linear);
        Frc { linear, angular }
    }
}

packed_by_map!(CentroidalInertia);

/// The spatial inertia of a rigid body (or of rigidly joined bodies) about a frame's origin, on
/// its axes: mass `m`, first moment `h = m c` and rotational inertia about the origin
/// `I_O = I_c + m [c]×ᵀ[c]×`; as a 6×6 matrix `[[m 1, −[h]×], [[h]×, I_O]]` (Featherstone 2008,
/// §2.13). Sums of these are the composite inertias of the CRBA.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(crate) struct OriginInertia<L> {
    pub(crate) mass: L,
    pub(crate) h: V3<L>,
    pub(crate) rotational: Sym3<L>,
}

impl<L: Lane> OriginInertia<L> {
    /// Every lane `i`.
    pub(crate) fn splat(i: &Inertia) -> Self {
        let c = i.lever;
        let shift = Matrix3::identity() * c.norm_squared() - c * c.transpose();
        Self {
            mass: L::splat(i.mass),
            h: V3::splat(&(c * i.mass)),
            rotational: Sym3::from_upper(&(i.rotational + shift * i.mass)),
        }
    }

    #[inline(always)]
    pub(crate) fn map<M: Lane>(&self, f: impl Fn(L) -> M + Copy) -> OriginInertia<M> {
        OriginInertia {
            mass: f(self.mass),
            h: self.h.map(f),
            rotational: self.rotational.map(f),
        }
    }

    /// The same inertia seen from the parent frame, `λX*i I iXλ` for `λMi = (E, r)`: with
    /// `y = E h`, `h_λ = y + m r` and
    /// `I_λ = E I_O Eᵀ + (2 r·y + m r·r) 1 − (r wᵀ + w rᵀ)`, `w = y + (m/2) r`
    /// (the parallel-axis theorem between the two origins).
    #[inline(always)]
    pub(crate) fn in_parent<F: FrameOps<L>>(&self, x: &F) -> Self {
        let m = self.mass;
        let r = x.translation();
        let y = x.rotate(&self.h);
        let w = y + r * (m * L::splat(0.5));
        let ry = r.dot(&y);
        let diagonal = ry + ry + m * r.dot(&r);
        Self {
            mass: m,
            h: y + r * m,
            rotational: x
                .conjugate_sym(&self.rotational)
                .minus_symmetric_outer_plus_diagonal(&r, &w, diagonal),
        }
    }

    /// Lane `l` as a 6×6 matrix.
    pub(crate) fn matrix(&self, l: usize) -> Matrix6<f64> {
        let hx = skew(&self.h.lane(l));
        let mut y = Matrix6::zeros();
        y.fixed_view_mut::<3, 3>(0, 0)
            .copy_from(&(Matrix3::identity() * self.mass.lane(l)));
        y.fixed_view_mut::<3, 3>(0, 3).copy_from(&(-hx));
        y.fixed_view_mut::<3, 3>(3, 0).copy_from(&hx);
        y.fixed_view_mut::<3, 3>(3, 3)
            .copy_from(&self.rotational.matrix(l));
        y
    }
}

impl<L: Lane> std::ops::AddAssign for OriginInertia<L> {
    #[inline(always)]
    fn add_assign(&mut self, o: Self) {
        self.mass += o.mass;
        self.h += o.h;
        self.rotational += o.rotational;
    }
}

impl<L: Lane> Columns<L> for OriginInertia<L> {
    /// `lin = m v − h × ω`, `ang = I_O ω + h × v`.
    #[inline(always)]
    fn apply(&self, m: &Mot<L>) -> Frc<L> {
        Frc {
            linear: m.linear * self.mass - self.h.cross(&m.angular),
            angular: self.rotational.mul(&m.angular) + self.h.cross(&m.linear),
        }
    }

    #[inline(always)]
    fn angular_column<A: CoordinateAxis>(&self) -> Frc<L> {
        // −h × e_A.
        Frc {
            linear: self.h.cross_axis::<A>(-L::splat(1.0)),
            angular: self.rotational.column::<A>(),
        }
    }
}

packed_by_map!(OriginInertia);

/// An articulated-body inertia `[[A, B], [Bᵀ, C]]` (symmetric `A`, `C`; `B` by columns), the
/// apparent inertia of a subtree whose joints move freely (Featherstone 2008, §7.2). A rigid
/// body's is `A = m 1`, `B = −[h]×`, `C = I_O`.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(crate) struct ArticulatedInertia<L> {
    pub(crate) a: Sym3<L>,
    pub(crate) b: [V3<L>; 3],
    pub(crate) c: Sym3<L>,
}

impl<L: Lane> From<&OriginInertia<L>> for ArticulatedInertia<L> {
    #[inline(always)]
    fn from(i: &OriginInertia<L>) -> Self {
        let [hx, hy, hz] = i.h.0;
        let zero = L::default();
        Self {
            a: Sym3::diagonal(i.mass),
            // −[h]× by columns: −h × e_j.
            b: [
                V3([zero, -hz, hy]),
                V3([hz, zero, -hx]),
                V3([-hy, hx, zero]),
            ],
            c: i.rotational,
        }
    }
}

/// `C + W + Wᵀ − R A R` from the columns of `W = R B` and of `R A R`.
#[inline(always)]
fn moved_angular_block<L: Lane>(c: &Sym3<L>, w: &[V3<L>; 3], rar: &[V3<L>; 3]) -> Sym3<L> {
    let two = |x: L| x + x;
    Sym3::new([
        c.get(0, 0) + two(w[0].at(0)) - rar[0].at(0),
        c.get(1, 1) + two(w[1].at(1)) - rar[1].at(1),
        c.get(2, 2) + two(w[2].at(2)) - rar[2].at(2),
        c.get(0, 1) + w[1].at(0) + w[0].at(1) - rar[1].at(0),
        c.get(0, 2) + w[2].at(0) + w[0].at(2) - rar[2].at(0),
        c.get(1, 2) + w[2].at(1) + w[1].at(2) - rar[2].at(1),
    ])
}

/// The columns `[r]× e_j` of `[r]×`.
#[inline(always)]
fn skew_columns<L: Lane>(r: &V3<L>) -> [V3<L>; 3] {
    let [x, y, z] = r.0;
    let zero = L::default();
    [V3([zero, z, -y]), V3([-z, zero, x]), V3([y, -x, zero])]
}

/// The moved blocks of `λX*i I iXλ` for the rotated blocks `(A, B, C)` and translation `r`
/// (`R = [r]×`): `B' = B − A R`, `C' = C + R B − Bᵀ R − R A R` (`R B − Bᵀ R = W + Wᵀ` with
/// `W = R B`).
#[inline(always)]
fn translated<L: Lane>(a: Sym3<L>, b: [V3<L>; 3], c: &Sym3<L>, r: &V3<L>) -> ArticulatedInertia<L> {
    let ar = a.mul_columns(&skew_columns(r));
    let w = [r.cross(&b[0]), r.cross(&b[1]), r.cross(&b[2])];
    let rar = [r.cross(&ar[0]), r.cross(&ar[1]), r.cross(&ar[2])];
    ArticulatedInertia {
        a,
        b: [b[0] - ar[0], b[1] - ar[1], b[2] - ar[2]],
        c: moved_angular_block(c, &w, &rar),
    }
}

impl<L: Lane> ArticulatedInertia<L> {
    #[inline(always)]
    pub(crate) fn map<M: Lane>(&self, f: impl Fn(L) -> M + Copy) -> ArticulatedInertia<M> {
        ArticulatedInertia {
            a: self.a.map(f),
            b: [self.b[0].map(f), self.b[1].map(f), self.b[2].map(f)],
            c: self.c.map(f),
        }
    }

    /// `I − U Uᵀ / d` for the 6-vector `U = (u_lin, u_ang)` (a joint's projection removed).
    #[inline(always)]
    pub(crate) fn downdate(&self, u: &Frc<L>, dinv: L) -> Self {
        let ul = u.linear * dinv;
        let ua = &u.angular;
        Self {
            a: self.a.minus_outer(&u.linear, dinv),
            b: [
                self.b[0] - ul * ua.at(0),
                self.b[1] - ul * ua.at(1),
                self.b[2] - ul * ua.at(2),
            ],
            c: self.c.minus_outer(&u.angular, dinv),
        }
    }

    /// The same inertia seen from the parent frame, `λX*i I iXλ` for `λMi = (E, r)`: rotated
    /// block by block (`E · Eᵀ`), then moved by `r`.
    #[inline(always)]
    pub(crate) fn in_parent<F: FrameOps<L>>(&self, x: &F) -> Self {
        let c = x.conjugate_sym(&self.c);
        translated(
            x.conjugate_sym(&self.a),
            x.conjugate(&self.b),
            &c,
            &x.translation(),
        )
    }

    /// [`ArticulatedInertia::downdate`] by the joint's own column `U = I [0; e_A]`, `d = C_AA`:
    /// the result's column `A` of `B` and row and column `A` of `C` vanish (`I^a S = 0`), so they
    /// are not computed.
    #[inline(always)]
    pub(crate) fn project_out_axis<A: CoordinateAxis>(&self, dinv: L) -> Self {
        let a = A::INDEX;
        let (p, q) = A::PLANE;
        let ul = self.b[a];
        let (uwp, uwq) = (self.c.get(a, p), self.c.get(a, q));
        let (sp, sq) = (uwp * dinv, uwq * dinv);
        let mut b = [V3::default(); 3];
        b[p] = self.b[p] - ul * sp;
        b[q] = self.b[q] - ul * sq;
        Self {
            a: self.a.minus_outer(&ul, dinv),
            b,
            c: Sym3::plane::<A>(
                self.c.get(p, p) - uwp * sp,
                self.c.get(q, q) - uwq * sq,
                self.c.get(p, q) - uwp * sq,
            ),
        }
    }

    /// `I m` for an inertia from [`ArticulatedInertia::project_out_axis`] and a motion without
    /// `A` components (a velocity product `v ×m [0; e_A] q̇`).
    #[inline(always)]
    pub(crate) fn apply_projected<A: CoordinateAxis>(&self, m: &Mot<L>) -> Frc<L> {
        let (p, q) = A::PLANE;
        let (v, w) = (&m.linear, &m.angular);
        let (b, c) = (&self.b, &self.c);
        let (wp, wq) = (w.at(p), w.at(q));
        let mut angular = V3::default();
        angular.0[p] = b[p].dot(v) + c.get(p, p) * wp + c.get(p, q) * wq;
        angular.0[q] = b[q].dot(v) + c.get(p, q) * wp + c.get(q, q) * wq;
        Frc {
            linear: self.a.column_p_q::<A>(v.at(p), v.at(q)) + b[p] * wp + b[q] * wq,
            angular,
        }
    }

    /// [`ArticulatedInertia::in_parent`] for an inertia from
    /// [`ArticulatedInertia::project_out_axis`] and a rotation about the same axis, which keeps
    /// the vanishing column and row.
    #[inline(always)]
    pub(crate) fn projected_in_parent<A: CoordinateAxis>(&self, x: &AxisFrame<A, L>) -> Self {
        let (p, q) = A::PLANE;
        let (s, c) = (x.sin, x.cos);
        let (ep, eq) = (x.rotate(&self.b[p]), x.rotate(&self.b[q]));
        let mut b = [V3::default(); 3];
        b[p] = ep * c - eq * s;
        b[q] = ep * s + eq * c;
        let cm = self.c.conjugate_plane::<A>(s, c);
        translated(x.conjugate_sym(&self.a), b, &cm, &x.translation)
    }

    /// Lane `l` as a 6×6 matrix.
    pub(crate) fn matrix(&self, l: usize) -> Matrix6<f64> {
        let b = Matrix3::from_columns(&[self.b[0].lane(l), self.b[1].lane(l), self.b[2].lane(l)]);
        let mut y = Matrix6::zeros();
        y.fixed_view_mut::<3, 3>(0, 0).copy_from(&self.a.matrix(l));
        y.fixed_view_mut::<3, 3>(0, 3).copy_from(&b);
        y.fixed_view_mut::<3, 3>(3, 0).copy_from(&b.transpose());
        y.fixed_view_mut::<3, 3>(3, 3).copy_from(&self.c.matrix(l));
        y
    }
}

impl<L: Lane> std::ops::AddAssign for ArticulatedInertia<L> {
    #[inline(always)]
    fn add_assign(&mut self, o: Self) {
        self.a += o.a;
        for (x, y) in self.b.iter_mut().zip(o.b) {
            *x += y;
        }
        self.c += o.c;
    }
}

impl<L: Lane> Columns<L> for ArticulatedInertia<L> {
    /// `lin = A v + B ω`, `ang = Bᵀ v + C ω`.
    #[inline(always)]
    fn apply(&self, m: &Mot<L>) -> Frc<L> {
        let (v, w) = (&m.linear, &m.angular);
        let b = &self.b;
        Frc {
            linear: self.a.mul(v) + b[0] * w.at(0) + b[1] * w.at(1) + b[2] * w.at(2),
            angular: V3([b[0].dot(v), b[1].dot(v), b[2].dot(v)]) + self.c.mul(w),
        }
    }

    #[inline(always)]
    fn angular_column<A: CoordinateAxis>(&self) -> Frc<L> {
        Frc {
            linear: self.b[A::INDEX],
            angular: self.c.column::<A>(),
        }
    }
}

packed_by_map!(ArticulatedInertia);

impl<L: Lane> std::ops::AddAssign for CentroidalInertia<L> {
    /// Entry by entry (used to join lanes).
    #[inline(always)]
    fn add_assign(&mut self, o: Self) {
        self.mass += o.mass;
        self.com += o.com;
        self.rotational += o.rotational;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::axis::AxisY;
    use crate::spatial::{Force, Motion, Placement};
    use crate::vector::Pose;
    use approx::assert_relative_eq;
    use nalgebra::{Rotation3, Vector3};

    fn body() -> Inertia {
        Inertia::new(
            1.3,
            Vector3::new(0.1, -0.05, 0.2),
            Matrix3::new(0.02, 0.001, 0.0, 0.001, 0.03, 0.002, 0.0, 0.002, 0.04),
        )
    }

    /// `λX*i I iXλ` with the 6×6 motion transform `iXλ`.
    fn reference(i: &Matrix6<f64>, p: &Placement) -> Matrix6<f64> {
        let x = p.inverse().to_motion_matrix();
        x.transpose() * i * x
    }

    #[test]
    fn origin_form_matches_the_spatial_matrix_and_moves_like_it() {
        let i = body();
        let o = OriginInertia::<f64>::splat(&i);
        assert_relative_eq!(o.matrix(0), i.to_matrix(), epsilon = 1e-15);
        let p = Placement::from_xyz_rpy([0.3, -0.2, 0.5], [0.4, -0.7, 1.1]);
        assert_relative_eq!(
            o.in_parent(&Pose::from(&p)).matrix(0),
            reference(&i.to_matrix(), &p),
            epsilon = 1e-13
        );
        let (s, c) = 0.3_f64.sin_cos();
        let t = Vector3::new(0.0, 0.014, -0.16);
        let frame = AxisFrame::<AxisY, f64>::new(s, c, V3::from(&t));
        let as_placement = Placement::new(
            *Rotation3::from_axis_angle(&Vector3::y_axis(), 0.3).matrix(),
            t,
        );
        assert_relative_eq!(
            o.in_parent(&frame).matrix(0),
            reference(&i.to_matrix(), &as_placement),
            epsilon = 1e-13
        );
        let v = Motion::new(Vector3::new(0.1, 0.2, -0.3), Vector3::new(-1.0, 0.5, 2.0));
        assert_relative_eq!(
            Force::from(o.apply(&Mot::from(&v))).to_vector(),
            i.momentum(&v).to_vector(),
            epsilon = 1e-14
        );
    }

    #[test]
    fn articulated_form_matches_the_spatial_matrix() {
        let o = OriginInertia::<f64>::splat(&body());
        let mut ia = ArticulatedInertia::from(&o);
        assert_relative_eq!(ia.matrix(0), o.matrix(0), epsilon = 1e-15);
        let u = Force::new(Vector3::new(0.1, -0.2, 0.05), Vector3::new(0.3, 0.02, -0.1));
        ia = ia.downdate(&Frc::from(&u), 2.0);
        let uv = u.to_vector();
        assert_relative_eq!(
            ia.matrix(0),
            o.matrix(0) - uv * uv.transpose() * 2.0,
            epsilon = 1e-15
        );
        let p = Placement::from_xyz_rpy([0.3, -0.2, 0.5], [0.4, -0.7, 1.1]);
        assert_relative_eq!(
            ia.in_parent(&Pose::from(&p)).matrix(0),
            reference(&ia.matrix(0), &p),
            epsilon = 1e-13
        );
        let v = Motion::new(Vector3::new(0.1, 0.2, -0.3), Vector3::new(-1.0, 0.5, 2.0));
        assert_relative_eq!(
            Force::from(ia.apply(&Mot::from(&v))).to_vector(),
            ia.matrix(0) * v.to_vector(),
            epsilon = 1e-14
        );
    }

    /// The coordinate-axis forms of ABA's projection equal the general ones.
    #[test]
    fn projected_forms_equal_the_general_forms() {
        let o = OriginInertia::<f64>::splat(&body());
        let ia = ArticulatedInertia::from(&o);
        let u = ia.angular_column::<AxisY>();
        let dinv = 1.0 / u.angular.at(1);
        let general = ia.downdate(&u, dinv);
        let projected = ia.project_out_axis::<AxisY>(dinv);
        assert_relative_eq!(projected.matrix(0), general.matrix(0), epsilon = 1e-15);
        let (s, c) = 0.7_f64.sin_cos();
        let frame = AxisFrame::<AxisY, f64>::new(s, c, V3([0.1, 0.014, -0.16]));
        assert_relative_eq!(
            projected.projected_in_parent(&frame).matrix(0),
            general.in_parent(&frame).matrix(0),
            epsilon = 1e-14
        );
        let m = Mot {
            linear: V3([0.3, 0.0, -0.2]),
            angular: V3([0.5, 0.0, 0.1]),
        };
        let (a, b) = (projected.apply_projected::<AxisY>(&m), general.apply(&m));
        assert_relative_eq!(
            Force::from(a).to_vector(),
            Force::from(b).to_vector(),
            epsilon = 1e-15
        );
    }
}
