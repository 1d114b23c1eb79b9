//! One-degree-of-freedom joints at a configuration, as every kernel uses them ([`OneDof`]): the
//! placement `λMi` of the joint frame in its parent's and the motion subspace `S_i` (a unit
//! 6-vector of the joint frame).
//!
//! A revolute joint about a coordinate axis whose fixed placement has no rotation (every joint
//! of Solo12) is an [`AxisFrame`]: `λRi` is a plane rotation applied through `(sin θ, cos θ)` and
//! `S_i = [0; e_A]`, so `I S` is a column of `I` and `Sᵀ f` one entry; it comes in one lane or
//! two. Every other one-degree-of-freedom joint is a [`GeneralJoint`]: a general placement and
//! subspace, one lane. The free-flyer (six degrees of freedom) is handled by each algorithm.

use crate::axis::CoordinateAxis;
use crate::frame::{AxisFrame, FrameOps};
use crate::inertia::{ArticulatedInertia, Columns};
use crate::lane::Lane;
use crate::symmetric::Sym3;
use crate::vector::{Frc, Mot, Pose, V3};

/// A one-degree-of-freedom joint: its placement in the parent frame ([`FrameOps`]) and its
/// motion subspace `S`.
pub(crate) trait OneDof<L: Lane>: FrameOps<L> {
    /// `Sᵀ f`.
    fn project(&self, f: &Frc<L>) -> L;
    /// `m + S x`.
    fn add_rate(&self, m: &Mot<L>, x: L) -> Mot<L>;
    /// `m ×m (S x)`, the velocity-product acceleration of a joint moving at rate `x`.
    fn cross_rate(&self, m: &Mot<L>, x: L) -> Mot<L>;
    /// `I S`.
    fn column<I: Columns<L>>(&self, inertia: &I) -> Frc<L>;
    /// `I − U D⁻¹ Uᵀ` for `U = I S`, `D⁻¹ = dinv` (ABA's articulated inertia with the joint's
    /// own motion removed).
    fn reduce(&self, ia: &ArticulatedInertia<L>, u: &Frc<L>, dinv: L) -> ArticulatedInertia<L>;
    /// `I^a m` for an inertia from [`OneDof::reduce`] and a velocity product `m`.
    fn apply_reduced(&self, reduced: &ArticulatedInertia<L>, m: &Mot<L>) -> Frc<L>;
    /// `λX*i I^a iXλ` for an inertia from [`OneDof::reduce`].
    fn reduced_in_parent(&self, reduced: &ArticulatedInertia<L>) -> ArticulatedInertia<L>;
    /// `oMi = oMλ · λMi`.
    fn after(&self, parent: &Pose<L>) -> Pose<L>;
    /// `oS_i = oXi S_i`, the world-frame motion subspace, from `oMi`.
    fn world_subspace(&self, omi: &Pose<L>) -> Mot<L>;
}

impl<A: CoordinateAxis, L: Lane> OneDof<L> for AxisFrame<A, L> {
    #[inline(always)]
    fn project(&self, f: &Frc<L>) -> L {
        f.angular.at(A::INDEX)
    }

    #[inline(always)]
    fn add_rate(&self, m: &Mot<L>, x: L) -> Mot<L> {
        m.plus_axis::<A>(x)
    }

    #[inline(always)]
    fn cross_rate(&self, m: &Mot<L>, x: L) -> Mot<L> {
        m.cross_axis::<A>(x)
    }

    #[inline(always)]
    fn column<I: Columns<L>>(&self, inertia: &I) -> Frc<L> {
        inertia.angular_column::<A>()
    }

    /// The result's column `A` of `B` and row and column `A` of `C` vanish (`I^a S = 0`).
    #[inline(always)]
    fn reduce(&self, ia: &ArticulatedInertia<L>, _u: &Frc<L>, dinv: L) -> ArticulatedInertia<L> {
        ia.project_out_axis::<A>(dinv)
    }

    #[inline(always)]
    fn apply_reduced(&self, reduced: &ArticulatedInertia<L>, m: &Mot<L>) -> Frc<L> {
        reduced.apply_projected::<A>(m)
    }

    #[inline(always)]
    fn reduced_in_parent(&self, reduced: &ArticulatedInertia<L>) -> ArticulatedInertia<L> {
        reduced.projected_in_parent(self)
    }

    #[inline(always)]
    fn after(&self, parent: &Pose<L>) -> Pose<L> {
        parent.after_axis::<A>(self.sin, self.cos, &self.translation)
    }

    /// `oS = (t × R e_A, R e_A)`.
    #[inline(always)]
    fn world_subspace(&self, omi: &Pose<L>) -> Mot<L> {
        let angular = omi.rotation[A::INDEX];
        Mot {
            linear: omi.translation.cross(&angular),
            angular,
        }
    }
}

/// A one-degree-of-freedom joint with a general placement `λMi(q)` and subspace `S`
/// (`[0; a]` revolute about `a`, `[a; 0]` prismatic along `a`).
#[derive(Clone, Copy, Debug)]
pub(crate) struct GeneralJoint {
    pub(crate) placement: Pose<f64>,
    pub(crate) subspace: Mot<f64>,
}

impl FrameOps<f64> for GeneralJoint {
    #[inline(always)]
    fn rotate(&self, v: &V3<f64>) -> V3<f64> {
        self.placement.rotate(v)
    }

    #[inline(always)]
    fn rotate_back(&self, v: &V3<f64>) -> V3<f64> {
        self.placement.rotate_back(v)
    }

    #[inline(always)]
    fn conjugate(&self, m: &[V3<f64>; 3]) -> [V3<f64>; 3] {
        FrameOps::conjugate(&self.placement, m)
    }

    #[inline(always)]
    fn conjugate_sym(&self, m: &Sym3<f64>) -> Sym3<f64> {
        self.placement.conjugate_sym(m)
    }

    #[inline(always)]
    fn translation(&self) -> V3<f64> {
        self.placement.translation
    }
}

impl OneDof<f64> for GeneralJoint {
    #[inline(always)]
    fn project(&self, f: &Frc<f64>) -> f64 {
        f.dot(&self.subspace)
    }

    #[inline(always)]
    fn add_rate(&self, m: &Mot<f64>, x: f64) -> Mot<f64> {
        *m + self.subspace * x
    }

    #[inline(always)]
    fn cross_rate(&self, m: &Mot<f64>, x: f64) -> Mot<f64> {
        m.cross_motion(&(self.subspace * x))
    }

    #[inline(always)]
    fn column<I: Columns<f64>>(&self, inertia: &I) -> Frc<f64> {
        inertia.apply(&self.subspace)
    }

    #[inline(always)]
    fn reduce(
        &self,
        ia: &ArticulatedInertia<f64>,
        u: &Frc<f64>,
        dinv: f64,
    ) -> ArticulatedInertia<f64> {
        ia.downdate(u, dinv)
    }

    #[inline(always)]
    fn apply_reduced(&self, reduced: &ArticulatedInertia<f64>, m: &Mot<f64>) -> Frc<f64> {
        reduced.apply(m)
    }

    #[inline(always)]
    fn reduced_in_parent(&self, reduced: &ArticulatedInertia<f64>) -> ArticulatedInertia<f64> {
        reduced.in_parent(self)
    }

    #[inline(always)]
    fn after(&self, parent: &Pose<f64>) -> Pose<f64> {
        parent.compose(&self.placement)
    }

    /// `oS = (R s_lin + t × R s_ang, R s_ang)`.
    #[inline(always)]
    fn world_subspace(&self, omi: &Pose<f64>) -> Mot<f64> {
        let angular = omi.rotate(&self.subspace.angular);
        Mot {
            linear: omi.rotate(&self.subspace.linear) + omi.translation.cross(&angular),
            angular,
        }
    }
}
