//! Spatial inertias in the forms the local-frame algorithms propagate from a joint frame to its
//! parent's: a rigid (or composite) body's inertia about a frame origin ([`OriginInertia`], CRBA
//! and RNEA), and an articulated-body inertia ([`ArticulatedInertia`], ABA). Linear parts first.

use nalgebra::{Matrix3, Matrix6, Vector3};

use crate::joint::CoordinateAxis;
use crate::local::{AxisFrame, FrameOps};
use crate::spatial::{Force, Inertia, Motion, skew};
use crate::symmetric::Sym3;

/// An inertia that can be applied to a motion and read by columns.
pub(crate) trait Columns {
    /// `I m`.
    fn apply(&self, m: &Motion) -> Force;
    /// `I [0; e_A]`, the column of the angular coordinate `A`.
    fn angular_column<A: CoordinateAxis>(&self) -> Force;
}

/// A rigid body's inertia by its mass `m`, centre of mass `c` and rotational inertia `I_c` about
/// the centre of mass (joint frame), for the Newton–Euler equations.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(crate) struct CentroidalInertia {
    pub(crate) mass: f64,
    pub(crate) com: Vector3<f64>,
    pub(crate) rotational: Sym3,
}

impl From<&Inertia> for CentroidalInertia {
    fn from(i: &Inertia) -> Self {
        Self {
            mass: i.mass,
            com: i.lever,
            rotational: Sym3::from_upper(&i.rotational),
        }
    }
}

impl CentroidalInertia {
    /// The velocity-product force `v ×* (I v)` (Newton–Euler at zero acceleration):
    /// `f_lin = m ω × v_c`, `f_ang = ω × (I_c ω) + c × f_lin`.
    #[inline(always)]
    pub(crate) fn bias(&self, v: &Motion) -> Force {
        let (w, c) = (&v.angular, &self.com);
        let vc = v.linear - c.cross(w);
        let linear = w.cross(&vc) * self.mass;
        let angular = w.cross(&self.rotational.mul(w)) + c.cross(&linear);
        Force { linear, angular }
    }

    /// The Newton–Euler force `f = I a + v ×* (I v)` at the frame origin, from the centre of
    /// mass: with `v_c = v − c × ω` and `a_c = a − c × α` (the centre of mass's velocity and
    /// acceleration, up to `ω × v_c`), `f_lin = m (a_c + ω × v_c)` and
    /// `f_ang = I_c α + ω × (I_c ω) + c × f_lin`.
    #[inline(always)]
    pub(crate) fn newton_euler(&self, v: &Motion, a: &Motion) -> Force {
        let (w, alpha, c) = (&v.angular, &a.angular, &self.com);
        let vc = v.linear - c.cross(w);
        let ac = a.linear - c.cross(alpha);
        let linear = (ac + w.cross(&vc)) * self.mass;
        let angular =
            self.rotational.mul(alpha) + w.cross(&self.rotational.mul(w)) + c.cross(&linear);
        Force { linear, angular }
    }
}

/// The spatial inertia of a rigid body (or of rigidly joined bodies) about a frame's origin, on
/// its axes: mass `m`, first moment `h = m c` and rotational inertia about the origin
/// `I_O = I_c + m [c]×ᵀ[c]×`; as a 6×6 matrix `[[m 1, −[h]×], [[h]×, I_O]]` (Featherstone 2008,
/// §2.13). Sums of these are the composite inertias of the CRBA.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(crate) struct OriginInertia {
    pub(crate) mass: f64,
    pub(crate) h: Vector3<f64>,
    pub(crate) rotational: Sym3,
}

impl From<&Inertia> for OriginInertia {
    fn from(i: &Inertia) -> Self {
        let c = i.lever;
        let shift = Matrix3::identity() * c.norm_squared() - c * c.transpose();
        Self {
            mass: i.mass,
            h: c * i.mass,
            rotational: Sym3::from_upper(&(i.rotational + shift * i.mass)),
        }
    }
}

impl OriginInertia {
    /// The same inertia seen from the parent frame, `λX*i I iXλ` for `λMi = (E, r)`: with
    /// `y = E h`, `h_λ = y + m r` and
    /// `I_λ = E I_O Eᵀ + (2 r·y + m r·r) 1 − (r wᵀ + w rᵀ)`, `w = y + (m/2) r`
    /// (the parallel-axis theorem between the two origins).
    #[inline(always)]
    pub(crate) fn in_parent<F: FrameOps>(&self, x: &F) -> Self {
        let m = self.mass;
        let r = x.translation();
        let y = x.rotate(&self.h);
        let w = y + r * (0.5 * m);
        let diagonal = 2.0 * r.dot(&y) + m * r.norm_squared();
        Self {
            mass: m,
            h: y + r * m,
            rotational: x
                .conjugate_sym(&self.rotational)
                .minus_symmetric_outer_plus_diagonal(r, &w, diagonal),
        }
    }

    /// The 6×6 matrix.
    pub(crate) fn matrix(&self) -> Matrix6<f64> {
        let hx = skew(&self.h);
        let mut y = Matrix6::zeros();
        y.fixed_view_mut::<3, 3>(0, 0)
            .copy_from(&(Matrix3::identity() * self.mass));
        y.fixed_view_mut::<3, 3>(0, 3).copy_from(&(-hx));
        y.fixed_view_mut::<3, 3>(3, 0).copy_from(&hx);
        y.fixed_view_mut::<3, 3>(3, 3)
            .copy_from(&self.rotational.matrix());
        y
    }
}

impl std::ops::AddAssign for OriginInertia {
    #[inline(always)]
    fn add_assign(&mut self, o: Self) {
        self.mass += o.mass;
        self.h += o.h;
        self.rotational += o.rotational;
    }
}

impl Columns for OriginInertia {
    /// `lin = m v − h × ω`, `ang = I_O ω + h × v`.
    #[inline(always)]
    fn apply(&self, m: &Motion) -> Force {
        Force {
            linear: m.linear * self.mass - self.h.cross(&m.angular),
            angular: self.rotational.mul(&m.angular) + self.h.cross(&m.linear),
        }
    }

    #[inline(always)]
    fn angular_column<A: CoordinateAxis>(&self) -> Force {
        // −h × e_A = e_A × h.
        Force {
            linear: A::cross_with(&self.h, -1.0),
            angular: self.rotational.column::<A>(),
        }
    }
}

/// An articulated-body inertia `[[A, B], [Bᵀ, C]]` (symmetric `A`, `C`; `B` by columns), the
/// apparent inertia of a subtree whose joints move freely (Featherstone 2008, §7.2). A rigid
/// body's is `A = m 1`, `B = −[h]×`, `C = I_O`.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(crate) struct ArticulatedInertia {
    pub(crate) a: Sym3,
    pub(crate) b: [Vector3<f64>; 3],
    pub(crate) c: Sym3,
}

impl From<&OriginInertia> for ArticulatedInertia {
    #[inline(always)]
    fn from(i: &OriginInertia) -> Self {
        let h = &i.h;
        // −[h]× by columns: −h × e_j.
        Self {
            a: Sym3::diagonal(i.mass),
            b: [
                Vector3::new(0.0, -h.z, h.y),
                Vector3::new(h.z, 0.0, -h.x),
                Vector3::new(-h.y, h.x, 0.0),
            ],
            c: i.rotational,
        }
    }
}

/// The axis `A` and the two others `(p, q)` in rotation order.
#[inline(always)]
const fn axes<A: CoordinateAxis>() -> (usize, usize, usize) {
    (A::INDEX, (A::INDEX + 1) % 3, (A::INDEX + 2) % 3)
}

/// `C + W + Wᵀ − R A R` from the columns of `W = R B` and of `R A R`.
#[inline(always)]
fn moved_angular_block(c: &Sym3, w: &[Vector3<f64>; 3], rar: &[Vector3<f64>; 3]) -> Sym3 {
    Sym3::new([
        c.get(0, 0) + 2.0 * w[0].x - rar[0].x,
        c.get(1, 1) + 2.0 * w[1].y - rar[1].y,
        c.get(2, 2) + 2.0 * w[2].z - rar[2].z,
        c.get(0, 1) + w[1].x + w[0].y - rar[1].x,
        c.get(0, 2) + w[2].x + w[0].z - rar[2].x,
        c.get(1, 2) + w[2].y + w[1].z - rar[2].y,
    ])
}

/// The columns `[r]× e_j` of `[r]×`.
#[inline(always)]
fn skew_columns(r: &Vector3<f64>) -> [Vector3<f64>; 3] {
    [
        Vector3::new(0.0, r.z, -r.y),
        Vector3::new(-r.z, 0.0, r.x),
        Vector3::new(r.y, -r.x, 0.0),
    ]
}

impl ArticulatedInertia {
    /// `I − U Uᵀ / d` for the 6-vector `U = (u_lin, u_ang)` (a joint's projection removed).
    #[inline(always)]
    pub(crate) fn downdate(&self, u: &Force, dinv: f64) -> Self {
        let ul = u.linear * dinv;
        let ua = &u.angular;
        Self {
            a: self.a.minus_outer(&u.linear, dinv),
            b: [
                self.b[0] - ul * ua.x,
                self.b[1] - ul * ua.y,
                self.b[2] - ul * ua.z,
            ],
            c: self.c.minus_outer(&u.angular, dinv),
        }
    }

    /// The same inertia seen from the parent frame, `λX*i I iXλ` for `λMi = (E, r)`: rotated
    /// block by block (`E · Eᵀ`), then moved by `r` with `R = [r]×`:
    /// `B' = B − A R`, `C' = C + R B − Bᵀ R − R A R` (`R B − Bᵀ R = W + Wᵀ` with `W = R B`).
    #[inline(always)]
    pub(crate) fn in_parent<F: FrameOps>(&self, x: &F) -> Self {
        let a = x.conjugate_sym(&self.a);
        let b = x.conjugate(&self.b);
        let c = x.conjugate_sym(&self.c);
        let r = x.translation();
        let rx = skew_columns(r);
        let ar = [a.mul(&rx[0]), a.mul(&rx[1]), a.mul(&rx[2])];
        let w = [r.cross(&b[0]), r.cross(&b[1]), r.cross(&b[2])];
        let rar = [r.cross(&ar[0]), r.cross(&ar[1]), r.cross(&ar[2])];
        Self {
            a,
            b: [b[0] - ar[0], b[1] - ar[1], b[2] - ar[2]],
            c: moved_angular_block(&c, &w, &rar),
        }
    }

    /// [`ArticulatedInertia::downdate`] by the joint's own column `U = I [0; e_A]`, `d = C_AA`:
    /// the result's column `A` of `B` and row and column `A` of `C` vanish (`I^a S = 0`), so they
    /// are not computed.
    #[inline(always)]
    pub(crate) fn project_out_axis<A: CoordinateAxis>(&self, dinv: f64) -> Self {
        let (a, p, q) = axes::<A>();
        let ul = self.b[a];
        let (uwp, uwq) = (self.c.get(a, p), self.c.get(a, q));
        let (sp, sq) = (uwp * dinv, uwq * dinv);
        let mut b = [Vector3::zeros(); 3];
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
    pub(crate) fn apply_projected<A: CoordinateAxis>(&self, m: &Motion) -> Force {
        let (_, p, q) = axes::<A>();
        let (v, w) = (&m.linear, &m.angular);
        let (b, c) = (&self.b, &self.c);
        let mut angular = Vector3::zeros();
        angular[p] = b[p].dot(v) + c.get(p, p) * w[p] + c.get(p, q) * w[q];
        angular[q] = b[q].dot(v) + c.get(p, q) * w[p] + c.get(q, q) * w[q];
        Force {
            linear: self.a.column_p_q::<A>(v[p], v[q]) + b[p] * w[p] + b[q] * w[q],
            angular,
        }
    }

    /// [`ArticulatedInertia::in_parent`] for an inertia from
    /// [`ArticulatedInertia::project_out_axis`] and a rotation about the same axis, which keeps
    /// the vanishing column and row.
    #[inline(always)]
    pub(crate) fn projected_in_parent<A: CoordinateAxis>(&self, x: &AxisFrame<'_, A>) -> Self {
        let (a, p, q) = axes::<A>();
        let (s, c) = (x.sin(), x.cos());
        let am = x.conjugate_sym(&self.a);
        let (ep, eq) = (x.rotate(&self.b[p]), x.rotate(&self.b[q]));
        let mut b = [Vector3::zeros(); 3];
        b[p] = ep * c - eq * s;
        b[q] = ep * s + eq * c;
        let cm = self.c.conjugate_plane::<A>(s, c);
        let r = x.translation();
        let rx = skew_columns(r);
        let ar = [am.mul(&rx[0]), am.mul(&rx[1]), am.mul(&rx[2])];
        let mut w = [Vector3::zeros(); 3];
        w[p] = r.cross(&b[p]);
        w[q] = r.cross(&b[q]);
        let rar = [r.cross(&ar[0]), r.cross(&ar[1]), r.cross(&ar[2])];
        let _ = a;
        Self {
            a: am,
            b: [b[0] - ar[0], b[1] - ar[1], b[2] - ar[2]],
            c: moved_angular_block(&cm, &w, &rar),
        }
    }

    /// The 6×6 matrix.
    pub(crate) fn matrix(&self) -> Matrix6<f64> {
        let b = Matrix3::from_columns(&self.b);
        let mut y = Matrix6::zeros();
        y.fixed_view_mut::<3, 3>(0, 0).copy_from(&self.a.matrix());
        y.fixed_view_mut::<3, 3>(0, 3).copy_from(&b);
        y.fixed_view_mut::<3, 3>(3, 0).copy_from(&b.transpose());
        y.fixed_view_mut::<3, 3>(3, 3).copy_from(&self.c.matrix());
        y
    }
}

impl std::ops::AddAssign for ArticulatedInertia {
    #[inline(always)]
    fn add_assign(&mut self, o: Self) {
        self.a += o.a;
        for (x, y) in self.b.iter_mut().zip(o.b) {
            *x += y;
        }
        self.c += o.c;
    }
}

impl Columns for ArticulatedInertia {
    /// `lin = A v + B ω`, `ang = Bᵀ v + C ω`.
    #[inline(always)]
    fn apply(&self, m: &Motion) -> Force {
        let (v, w) = (&m.linear, &m.angular);
        let b = &self.b;
        Force {
            linear: self.a.mul(v) + b[0] * w.x + b[1] * w.y + b[2] * w.z,
            angular: Vector3::new(b[0].dot(v), b[1].dot(v), b[2].dot(v)) + self.c.mul(w),
        }
    }

    #[inline(always)]
    fn angular_column<A: CoordinateAxis>(&self) -> Force {
        Force {
            linear: self.b[A::INDEX],
            angular: self.c.column::<A>(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::joint::{Axis, AxisPlacement, AxisY};
    use crate::local::AxisFrame;
    use crate::spatial::Placement;
    use approx::assert_relative_eq;

    fn body() -> Inertia {
        Inertia::new(
            1.3,
            Vector3::new(0.1, -0.05, 0.2),
            Matrix3::new(0.02, 0.001, 0.0, 0.001, 0.03, 0.002, 0.0, 0.002, 0.04),
        )
    }

    /// `X*ᵀ`-style reference: `λX*i I iXλ` with the 6×6 motion transform `iXλ`.
    fn reference(i: &Matrix6<f64>, p: &Placement) -> Matrix6<f64> {
        let x = p.inverse().to_motion_matrix();
        x.transpose() * i * x
    }

    #[test]
    fn origin_form_matches_the_spatial_matrix_and_moves_like_it() {
        let i = body();
        let o = OriginInertia::from(&i);
        assert_relative_eq!(o.matrix(), i.to_matrix(), epsilon = 1e-15);
        let p = Placement::from_xyz_rpy([0.3, -0.2, 0.5], [0.4, -0.7, 1.1]);
        assert_relative_eq!(
            o.in_parent(&p).matrix(),
            reference(&i.to_matrix(), &p),
            epsilon = 1e-13
        );
        let frame = AxisPlacement {
            axis: Axis::Y,
            sin: 0.3_f64.sin(),
            cos: 0.3_f64.cos(),
            translation: Vector3::new(0.0, 0.014, -0.16),
        };
        let as_placement = Placement::new(
            Axis::Y.rotate(&Matrix3::identity(), frame.sin, frame.cos),
            frame.translation,
        );
        assert_relative_eq!(
            o.in_parent(&AxisFrame::<AxisY>::new(&frame)).matrix(),
            reference(&i.to_matrix(), &as_placement),
            epsilon = 1e-13
        );
        let v = Motion::new(Vector3::new(0.1, 0.2, -0.3), Vector3::new(-1.0, 0.5, 2.0));
        assert_relative_eq!(
            o.apply(&v).to_vector(),
            i.momentum(&v).to_vector(),
            epsilon = 1e-14
        );
    }

    #[test]
    fn articulated_form_matches_the_spatial_matrix() {
        let o = OriginInertia::from(&body());
        let mut ia = ArticulatedInertia::from(&o);
        assert_relative_eq!(ia.matrix(), o.matrix(), epsilon = 1e-15);
        let u = Force::new(Vector3::new(0.1, -0.2, 0.05), Vector3::new(0.3, 0.02, -0.1));
        ia = ia.downdate(&u, 2.0);
        let uv = u.to_vector();
        assert_relative_eq!(
            ia.matrix(),
            o.matrix() - uv * uv.transpose() * 2.0,
            epsilon = 1e-15
        );
        let p = Placement::from_xyz_rpy([0.3, -0.2, 0.5], [0.4, -0.7, 1.1]);
        assert_relative_eq!(
            ia.in_parent(&p).matrix(),
            reference(&ia.matrix(), &p),
            epsilon = 1e-13
        );
        let v = Motion::new(Vector3::new(0.1, 0.2, -0.3), Vector3::new(-1.0, 0.5, 2.0));
        assert_relative_eq!(
            ia.apply(&v).to_vector(),
            ia.matrix() * v.to_vector(),
            epsilon = 1e-14
        );
    }
}
