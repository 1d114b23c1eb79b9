//! Spatial inertias in the forms the local-frame algorithms propagate from a joint frame to its
//! parent's: a rigid (or composite) body's inertia about a frame origin ([`OriginInertia`], CRBA
//! and RNEA), and an articulated-body inertia ([`ArticulatedInertia`], ABA). Linear parts first.

use nalgebra::{Matrix3, Matrix6, Vector3};

use crate::joint::CoordinateAxis;
use crate::local::FrameOps;
use crate::spatial::{Force, Inertia, Motion, skew};

/// An inertia that can be applied to a motion and read by columns.
pub(crate) trait Columns {
    /// `I m`.
    fn apply(&self, m: &Motion) -> Force;
    /// `I [0; e_A]`, the column of the angular coordinate `A`.
    fn angular_column<A: CoordinateAxis>(&self) -> Force;
}

/// The spatial inertia of a rigid body (or of rigidly joined bodies) about a frame's origin, on
/// its axes: mass `m`, first moment `h = m c` and rotational inertia about the origin
/// `I_O = I_c + m [c]×ᵀ[c]×`; as a 6×6 matrix `[[m 1, −[h]×], [[h]×, I_O]]` (Featherstone 2008,
/// §2.13). Sums of these are the composite inertias of the CRBA.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct OriginInertia {
    pub(crate) mass: f64,
    pub(crate) h: Vector3<f64>,
    pub(crate) rotational: Matrix3<f64>,
}

impl Default for OriginInertia {
    fn default() -> Self {
        Self {
            mass: 0.0,
            h: Vector3::zeros(),
            rotational: Matrix3::zeros(),
        }
    }
}

impl From<&Inertia> for OriginInertia {
    fn from(i: &Inertia) -> Self {
        let c = i.lever;
        let shift = Matrix3::identity() * c.norm_squared() - c * c.transpose();
        Self {
            mass: i.mass,
            h: c * i.mass,
            rotational: i.rotational + shift * i.mass,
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
        let mut rotational =
            x.conjugate(&self.rotational) - (r * w.transpose() + w * r.transpose());
        let diagonal = 2.0 * r.dot(&y) + m * r.norm_squared();
        rotational[(0, 0)] += diagonal;
        rotational[(1, 1)] += diagonal;
        rotational[(2, 2)] += diagonal;
        Self {
            mass: m,
            h: y + r * m,
            rotational,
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
        y.fixed_view_mut::<3, 3>(3, 3).copy_from(&self.rotational);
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
            angular: self.rotational * m.angular + self.h.cross(&m.linear),
        }
    }

    #[inline(always)]
    fn angular_column<A: CoordinateAxis>(&self) -> Force {
        // −h × e_A = e_A × h.
        Force {
            linear: A::cross_with(&self.h, -1.0),
            angular: self.rotational.column(A::INDEX).into(),
        }
    }
}

/// An articulated-body inertia `[[A, B], [Bᵀ, C]]` (symmetric `A`, `C`), the apparent inertia of
/// a subtree whose joints move freely (Featherstone 2008, §7.2). A rigid body's is
/// `A = m 1`, `B = −[h]×`, `C = I_O`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct ArticulatedInertia {
    pub(crate) a: Matrix3<f64>,
    pub(crate) b: Matrix3<f64>,
    pub(crate) c: Matrix3<f64>,
}

impl Default for ArticulatedInertia {
    fn default() -> Self {
        Self {
            a: Matrix3::zeros(),
            b: Matrix3::zeros(),
            c: Matrix3::zeros(),
        }
    }
}

impl From<&OriginInertia> for ArticulatedInertia {
    #[inline(always)]
    fn from(i: &OriginInertia) -> Self {
        Self {
            a: Matrix3::from_diagonal_element(i.mass),
            b: -skew(&i.h),
            c: i.rotational,
        }
    }
}

impl ArticulatedInertia {
    /// `I − U Uᵀ / d` for the 6-vector `U = (u_lin, u_ang)` (a joint's projection removed).
    #[inline(always)]
    pub(crate) fn downdate(&self, u: &Force, dinv: f64) -> Self {
        let ul = u.linear * dinv;
        let ua = u.angular * dinv;
        Self {
            a: self.a - ul * u.linear.transpose(),
            b: self.b - ul * u.angular.transpose(),
            c: self.c - ua * u.angular.transpose(),
        }
    }

    /// The same inertia seen from the parent frame, `λX*i I iXλ` for `λMi = (E, r)`: rotated
    /// block by block (`E · Eᵀ`), then moved by `r` with `R = [r]×`:
    /// `B' = B − A R`, `C' = C + R B − Bᵀ R − R A R`.
    #[inline(always)]
    pub(crate) fn in_parent<F: FrameOps>(&self, x: &F) -> Self {
        let a = x.conjugate(&self.a);
        let b = x.conjugate(&self.b);
        let c = x.conjugate(&self.c);
        let r = skew(x.translation());
        let ar = a * r;
        let rb = r * b;
        Self {
            a,
            b: b - ar,
            c: c + rb + rb.transpose() - r * ar,
        }
    }

    /// The 6×6 matrix.
    pub(crate) fn matrix(&self) -> Matrix6<f64> {
        let mut y = Matrix6::zeros();
        y.fixed_view_mut::<3, 3>(0, 0).copy_from(&self.a);
        y.fixed_view_mut::<3, 3>(0, 3).copy_from(&self.b);
        y.fixed_view_mut::<3, 3>(3, 0)
            .copy_from(&self.b.transpose());
        y.fixed_view_mut::<3, 3>(3, 3).copy_from(&self.c);
        y
    }
}

impl std::ops::AddAssign for ArticulatedInertia {
    #[inline(always)]
    fn add_assign(&mut self, o: Self) {
        self.a += o.a;
        self.b += o.b;
        self.c += o.c;
    }
}

impl Columns for ArticulatedInertia {
    /// `lin = A v + B ω`, `ang = Bᵀ v + C ω`.
    #[inline(always)]
    fn apply(&self, m: &Motion) -> Force {
        Force {
            linear: self.a * m.linear + self.b * m.angular,
            angular: self.b.tr_mul(&m.linear) + self.c * m.angular,
        }
    }

    #[inline(always)]
    fn angular_column<A: CoordinateAxis>(&self) -> Force {
        Force {
            linear: self.b.column(A::INDEX).into(),
            angular: self.c.column(A::INDEX).into(),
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
