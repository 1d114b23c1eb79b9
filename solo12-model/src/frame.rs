//! The placement `λMi = (E, r)` of a joint frame in its parent's (`p_λ = E p_i + r`), as the
//! local-frame algorithms apply it to motions, forces and inertias ([`FrameOps`]): a rotation
//! about a coordinate axis applied through `(sin θ, cos θ)` ([`AxisFrame`]), or a general
//! placement ([`Pose`]).

use std::marker::PhantomData;

use crate::axis::CoordinateAxis;
use crate::lane::Lane;
use crate::symmetric::Sym3;
use crate::vector::{Frc, Mot, Pose, V3};

/// A joint frame's placement in its parent's.
pub(crate) trait FrameOps<L: Lane> {
    /// `E v`.
    fn rotate(&self, v: &V3<L>) -> V3<L>;
    /// `Eᵀ v`.
    fn rotate_back(&self, v: &V3<L>) -> V3<L>;
    /// `E M Eᵀ` for `M` given by its columns.
    fn conjugate(&self, m: &[V3<L>; 3]) -> [V3<L>; 3];
    /// `E S Eᵀ` for a symmetric `S`.
    fn conjugate_sym(&self, m: &Sym3<L>) -> Sym3<L>;
    /// `r`, the joint frame's origin in the parent frame.
    fn translation(&self) -> V3<L>;

    /// A motion of the parent frame expressed in the joint frame, `iXλ m`:
    /// `ω_i = Eᵀ ω`, `v_i = Eᵀ (v − r × ω)`.
    #[inline(always)]
    fn motion_to_child(&self, m: &Mot<L>) -> Mot<L> {
        Mot {
            linear: self.rotate_back(&(m.linear - self.translation().cross(&m.angular))),
            angular: self.rotate_back(&m.angular),
        }
    }

    /// A force of the joint frame expressed in the parent frame, `λX*i f`:
    /// `f_λ = E f`, `n_λ = E n + r × f_λ`.
    #[inline(always)]
    fn force_to_parent(&self, f: &Frc<L>) -> Frc<L> {
        let linear = self.rotate(&f.linear);
        Frc {
            linear,
            angular: self.rotate(&f.angular) + self.translation().cross(&linear),
        }
    }
}

/// `λMi = (Rot(A, θ), r)`, a rotation about the coordinate axis `A`.
#[derive(Clone, Copy, Debug)]
pub(crate) struct AxisFrame<A, L> {
    pub(crate) sin: L,
    pub(crate) cos: L,
    pub(crate) translation: V3<L>,
    axis: PhantomData<A>,
}

impl<A: CoordinateAxis, L: Lane> AxisFrame<A, L> {
    #[inline(always)]
    pub(crate) fn new(sin: L, cos: L, translation: V3<L>) -> Self {
        Self {
            sin,
            cos,
            translation,
            axis: PhantomData,
        }
    }
}

impl<A: CoordinateAxis, L: Lane> FrameOps<L> for AxisFrame<A, L> {
    #[inline(always)]
    fn rotate(&self, v: &V3<L>) -> V3<L> {
        v.rotate::<A>(self.sin, self.cos)
    }

    #[inline(always)]
    fn rotate_back(&self, v: &V3<L>) -> V3<L> {
        v.rotate::<A>(-self.sin, self.cos)
    }

    /// Every column turns (`E M`), then columns `p, q` mix (`(E M) Eᵀ`).
    #[inline(always)]
    fn conjugate(&self, m: &[V3<L>; 3]) -> [V3<L>; 3] {
        let (s, c) = (self.sin, self.cos);
        let (p, q) = A::PLANE;
        let mut r = [self.rotate(&m[0]), self.rotate(&m[1]), self.rotate(&m[2])];
        let (mp, mq) = (r[p], r[q]);
        r[p] = mp * c - mq * s;
        r[q] = mp * s + mq * c;
        r
    }

    #[inline(always)]
    fn conjugate_sym(&self, m: &Sym3<L>) -> Sym3<L> {
        m.conjugate_axis::<A>(self.sin, self.cos)
    }

    #[inline(always)]
    fn translation(&self) -> V3<L> {
        self.translation
    }
}

impl<L: Lane> FrameOps<L> for Pose<L> {
    #[inline(always)]
    fn rotate(&self, v: &V3<L>) -> V3<L> {
        Pose::rotate(self, v)
    }

    #[inline(always)]
    fn rotate_back(&self, v: &V3<L>) -> V3<L> {
        Pose::rotate_back(self, v)
    }

    #[inline(always)]
    fn conjugate(&self, m: &[V3<L>; 3]) -> [V3<L>; 3] {
        let e = &self.rotation;
        let em = [self.rotate(&m[0]), self.rotate(&m[1]), self.rotate(&m[2])];
        let column = |j: usize| em[0] * e[0].at(j) + em[1] * e[1].at(j) + em[2] * e[2].at(j);
        [column(0), column(1), column(2)]
    }

    #[inline(always)]
    fn conjugate_sym(&self, m: &Sym3<L>) -> Sym3<L> {
        m.conjugate(&self.rotation)
    }

    #[inline(always)]
    fn translation(&self) -> V3<L> {
        self.translation
    }
}
