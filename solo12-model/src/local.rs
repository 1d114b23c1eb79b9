//! The two operators the local-frame algorithms apply at every joint, specialised at compile time:
//! the placement `λMi` of the joint frame in its parent's ([`FrameOps`]) and the joint's motion
//! subspace `S_i` ([`Subspace`]).
//!
//! A revolute joint about a coordinate axis whose fixed placement has no rotation (every joint of
//! Solo12) gets [`AxisFrame`] and [`AxisSubspace`]: `λRi` is a plane rotation applied through
//! `(sin θ, cos θ)`, `S_i` is a unit vector, so `I S` is a column of `I` and `Sᵀ f` one entry.
//! Every other one-degree-of-freedom joint uses a general [`Placement`] and [`GeneralSubspace`].
//! [`dispatch_joint!`] picks the pair once per joint, so the per-joint kernels are branch-free.

use std::marker::PhantomData;

use nalgebra::Vector3;

use crate::joint::{AxisPlacement, CoordinateAxis};
use crate::spatial::{Force, Motion, Placement};
use crate::symmetric::Sym3;

/// The placement `λMi = (E, r)` of a joint frame in its parent's: `p_λ = E p_i + r`.
pub(crate) trait FrameOps {
    /// `E v`.
    fn rotate(&self, v: &Vector3<f64>) -> Vector3<f64>;
    /// `Eᵀ v`.
    fn rotate_back(&self, v: &Vector3<f64>) -> Vector3<f64>;
    /// `E M Eᵀ` for `M` given by its columns.
    fn conjugate(&self, m: &[Vector3<f64>; 3]) -> [Vector3<f64>; 3];
    /// `E S Eᵀ` for a symmetric `S`.
    fn conjugate_sym(&self, m: &Sym3) -> Sym3;
    /// `r`, the joint frame's origin in the parent frame.
    fn translation(&self) -> &Vector3<f64>;

    /// A motion of the parent frame expressed in the joint frame, `iXλ m`:
    /// `ω_i = Eᵀ ω`, `v_i = Eᵀ (v − r × ω)`.
    #[inline(always)]
    fn motion_to_child(&self, m: &Motion) -> Motion {
        Motion {
            linear: self.rotate_back(&(m.linear - self.translation().cross(&m.angular))),
            angular: self.rotate_back(&m.angular),
        }
    }

    /// A force of the joint frame expressed in the parent frame, `λX*i f`:
    /// `f_λ = E f`, `n_λ = E n + r × f_λ`.
    #[inline(always)]
    fn force_to_parent(&self, f: &Force) -> Force {
        let linear = self.rotate(&f.linear);
        Force {
            linear,
            angular: self.rotate(&f.angular) + self.translation().cross(&linear),
        }
    }
}

/// `λMi = (Rot(A, θ), r)`, a rotation about the coordinate axis `A`.
#[derive(Clone, Copy, Debug)]
pub(crate) struct AxisFrame<'a, A> {
    sin: f64,
    cos: f64,
    translation: &'a Vector3<f64>,
    axis: PhantomData<A>,
}

impl<'a, A: CoordinateAxis> AxisFrame<'a, A> {
    #[inline(always)]
    pub(crate) fn new(frame: &'a AxisPlacement) -> Self {
        Self {
            sin: frame.sin,
            cos: frame.cos,
            translation: &frame.translation,
            axis: PhantomData,
        }
    }

    /// `sin θ`.
    #[inline(always)]
    pub(crate) fn sin(&self) -> f64 {
        self.sin
    }

    /// `cos θ`.
    #[inline(always)]
    pub(crate) fn cos(&self) -> f64 {
        self.cos
    }
}

impl<A: CoordinateAxis> FrameOps for AxisFrame<'_, A> {
    #[inline(always)]
    fn rotate(&self, v: &Vector3<f64>) -> Vector3<f64> {
        A::rotate(self.sin, self.cos, v)
    }

    #[inline(always)]
    fn rotate_back(&self, v: &Vector3<f64>) -> Vector3<f64> {
        A::rotate(-self.sin, self.cos, v)
    }

    #[inline(always)]
    fn conjugate(&self, m: &[Vector3<f64>; 3]) -> [Vector3<f64>; 3] {
        A::conjugate(self.sin, self.cos, m)
    }

    #[inline(always)]
    fn conjugate_sym(&self, m: &Sym3) -> Sym3 {
        m.conjugate_axis::<A>(self.sin, self.cos)
    }

    #[inline(always)]
    fn translation(&self) -> &Vector3<f64> {
        self.translation
    }
}

impl<T: FrameOps> FrameOps for &T {
    #[inline(always)]
    fn rotate(&self, v: &Vector3<f64>) -> Vector3<f64> {
        (**self).rotate(v)
    }

    #[inline(always)]
    fn rotate_back(&self, v: &Vector3<f64>) -> Vector3<f64> {
        (**self).rotate_back(v)
    }

    #[inline(always)]
    fn conjugate(&self, m: &[Vector3<f64>; 3]) -> [Vector3<f64>; 3] {
        (**self).conjugate(m)
    }

    #[inline(always)]
    fn conjugate_sym(&self, m: &Sym3) -> Sym3 {
        (**self).conjugate_sym(m)
    }

    #[inline(always)]
    fn translation(&self) -> &Vector3<f64> {
        (**self).translation()
    }
}

impl FrameOps for Placement {
    #[inline(always)]
    fn rotate(&self, v: &Vector3<f64>) -> Vector3<f64> {
        self.rotation * v
    }

    #[inline(always)]
    fn rotate_back(&self, v: &Vector3<f64>) -> Vector3<f64> {
        self.rotation.tr_mul(v)
    }

    #[inline(always)]
    fn conjugate(&self, m: &[Vector3<f64>; 3]) -> [Vector3<f64>; 3] {
        let e = &self.rotation;
        let em = [e * m[0], e * m[1], e * m[2]];
        let column = |j: usize| em[0] * e[(j, 0)] + em[1] * e[(j, 1)] + em[2] * e[(j, 2)];
        [column(0), column(1), column(2)]
    }

    #[inline(always)]
    fn conjugate_sym(&self, m: &Sym3) -> Sym3 {
        m.conjugate(&self.rotation)
    }

    #[inline(always)]
    fn translation(&self) -> &Vector3<f64> {
        &self.translation
    }
}

/// The motion subspace `S` (a unit 6-vector, joint frame) of a one-degree-of-freedom joint.
pub(crate) trait Subspace {
    /// `Sᵀ f`.
    fn project(&self, f: &Force) -> f64;
    /// `m + S x`.
    fn add(&self, m: &Motion, x: f64) -> Motion;
    /// `m ×m (S x)`, the velocity-product acceleration of a joint moving at rate `x`.
    fn cross(&self, m: &Motion, x: f64) -> Motion;
    /// `I S`, a column of the inertia's 6×6 matrix for a coordinate axis.
    fn column<I: crate::inertia::Columns>(&self, inertia: &I) -> Force;
}

/// `S = [0; e_A]`: rotation about the coordinate axis `A` of the joint frame.
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct AxisSubspace<A>(PhantomData<A>);

impl<A: CoordinateAxis> AxisSubspace<A> {
    #[inline(always)]
    pub(crate) fn new() -> Self {
        Self(PhantomData)
    }
}

impl<A: CoordinateAxis> Subspace for AxisSubspace<A> {
    #[inline(always)]
    fn project(&self, f: &Force) -> f64 {
        A::component(&f.angular)
    }

    #[inline(always)]
    fn add(&self, m: &Motion, x: f64) -> Motion {
        let mut out = *m;
        A::add_to(&mut out.angular, x);
        out
    }

    #[inline(always)]
    fn cross(&self, m: &Motion, x: f64) -> Motion {
        Motion::new(A::cross_with(&m.linear, x), A::cross_with(&m.angular, x))
    }

    #[inline(always)]
    fn column<I: crate::inertia::Columns>(&self, inertia: &I) -> Force {
        inertia.angular_column::<A>()
    }
}

/// A general unit subspace: `[0; a]` (revolute about `a`) or `[a; 0]` (prismatic along `a`).
#[derive(Clone, Copy, Debug)]
pub(crate) struct GeneralSubspace(pub(crate) Motion);

impl Subspace for GeneralSubspace {
    #[inline(always)]
    fn project(&self, f: &Force) -> f64 {
        f.dot(&self.0)
    }

    #[inline(always)]
    fn add(&self, m: &Motion, x: f64) -> Motion {
        *m + self.0 * x
    }

    #[inline(always)]
    fn cross(&self, m: &Motion, x: f64) -> Motion {
        m.cross_motion(&(self.0 * x))
    }

    #[inline(always)]
    fn column<I: crate::inertia::Columns>(&self, inertia: &I) -> Force {
        inertia.apply(&self.0)
    }
}

/// Runs `$body` with `$frame` bound to the joint's [`FrameOps`] and `$subspace` to its
/// [`Subspace`], monomorphised per kind: `$local` is the joint's [`crate::joint::LocalFrame`] and
/// `$motion` its [`crate::joint::JointMotion`] (one degree of freedom).
macro_rules! dispatch_joint {
    ($local:expr, $motion:expr, |$frame:ident, $subspace:ident| $body:expr) => {{
        use $crate::joint::{Axis, AxisX, AxisY, AxisZ, JointMotion, LocalFrame};
        use $crate::local::{AxisFrame, AxisSubspace, GeneralSubspace};
        match ($local, $motion) {
            (LocalFrame::Axis(a), _) => match a.axis {
                Axis::X => {
                    let $frame = AxisFrame::<AxisX>::new(a);
                    let $subspace = AxisSubspace::<AxisX>::new();
                    $body
                }
                Axis::Y => {
                    let $frame = AxisFrame::<AxisY>::new(a);
                    let $subspace = AxisSubspace::<AxisY>::new();
                    $body
                }
                _ => {
                    let $frame = AxisFrame::<AxisZ>::new(a);
                    let $subspace = AxisSubspace::<AxisZ>::new();
                    $body
                }
            },
            (LocalFrame::General(p), motion) => {
                let $frame = p;
                let $subspace = GeneralSubspace(match motion {
                    JointMotion::Revolute(axis) => {
                        $crate::spatial::Motion::new(nalgebra::Vector3::zeros(), axis.vector())
                    }
                    JointMotion::Prismatic(axis) => {
                        $crate::spatial::Motion::new(*axis, nalgebra::Vector3::zeros())
                    }
                    JointMotion::FreeFlyer => $crate::spatial::Motion::zero(),
                });
                $body
            }
        }
    }};
}
pub(crate) use dispatch_joint;
