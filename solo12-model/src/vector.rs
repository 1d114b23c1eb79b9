//! 3-vectors, spatial motions and forces, and placements over a [`Lane`] type: the arithmetic
//! every kernel is written in, once, for one joint (`f64`) or two congruent joints ([`F2`]).
//! Linear parts first, as in [`crate::spatial`], to which [`Mot`], [`Frc`] and [`Pose`] of `f64`
//! convert.

use std::ops::{Add, AddAssign, Mul, Neg, Sub};

use nalgebra::{Matrix3, Vector3};

use crate::axis::CoordinateAxis;
use crate::lane::{F2, Lane};
use crate::spatial::{Force, Motion, Placement};

/// A value of one or two lanes, and its two-lane buffer form ([`Lane::pack`]).
pub(crate) trait Packed<L: Lane>: Copy {
    /// The two-lane form.
    type Buffer: Copy;
    /// The value held in a buffer.
    fn load(b: &Self::Buffer) -> Self;
    /// The value as a buffer.
    fn store(&self) -> Self::Buffer;
    /// The lanes' sum as a buffer (what a lone parent receives from a pair).
    fn store_sum(&self) -> Self::Buffer;
}

/// Implements [`Packed`] for a type generic over its lane with a `map` over its scalars.
macro_rules! packed_by_map {
    ($ty:ident) => {
        impl<L: $crate::lane::Lane> $crate::vector::Packed<L> for $ty<L> {
            type Buffer = $ty<$crate::lane::F2>;
            #[inline(always)]
            fn load(b: &Self::Buffer) -> Self {
                b.map(L::unpack)
            }
            #[inline(always)]
            fn store(&self) -> Self::Buffer {
                self.map(L::pack)
            }
            #[inline(always)]
            fn store_sum(&self) -> Self::Buffer {
                self.map(L::pack_sum)
            }
        }
    };
}
pub(crate) use packed_by_map;

/// Adds a child's contribution to its parent's buffer: lane by lane from a pair to a pair, the
/// lanes' sum to a lone parent.
#[inline(always)]
pub(crate) fn accumulate<L: Lane, X: Packed<L>>(buffer: &mut X::Buffer, x: &X, lone_parent: bool)
where
    X::Buffer: AddAssign,
{
    if lone_parent && L::WIDTH == 2 {
        *buffer += x.store_sum();
    } else {
        *buffer += x.store();
    }
}

/// A 3-vector, by coordinate.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(crate) struct V3<L>(pub(crate) [L; 3]);

impl<L: Lane> V3<L> {
    #[inline(always)]
    pub(crate) fn map<M: Lane>(&self, f: impl Fn(L) -> M) -> V3<M> {
        V3([f(self.0[0]), f(self.0[1]), f(self.0[2])])
    }

    /// Every lane `v`.
    #[inline(always)]
    pub(crate) fn splat(v: &Vector3<f64>) -> Self {
        V3([L::splat(v.x), L::splat(v.y), L::splat(v.z)])
    }

    /// Lane `l`.
    #[inline(always)]
    pub(crate) fn lane(&self, l: usize) -> Vector3<f64> {
        Vector3::new(self.0[0].lane(l), self.0[1].lane(l), self.0[2].lane(l))
    }

    /// Coordinate `i`.
    #[inline(always)]
    pub(crate) fn at(&self, i: usize) -> L {
        self.0[i]
    }

    #[inline(always)]
    pub(crate) fn cross(&self, o: &V3<L>) -> V3<L> {
        let [ax, ay, az] = self.0;
        let [bx, by, bz] = o.0;
        V3([ay * bz - az * by, az * bx - ax * bz, ax * by - ay * bx])
    }

    #[inline(always)]
    pub(crate) fn dot(&self, o: &V3<L>) -> L {
        self.0[0] * o.0[0] + self.0[1] * o.0[1] + self.0[2] * o.0[2]
    }

    /// `Rot(A, θ) v` from `(sin θ, cos θ)`: coordinates `p, q` normal to the axis turn.
    #[inline(always)]
    pub(crate) fn rotate<A: CoordinateAxis>(&self, s: L, c: L) -> V3<L> {
        let (p, q) = A::PLANE;
        let mut out = *self;
        out.0[p] = c * self.0[p] - s * self.0[q];
        out.0[q] = s * self.0[p] + c * self.0[q];
        out
    }

    /// `u × (e_A r)`.
    #[inline(always)]
    pub(crate) fn cross_axis<A: CoordinateAxis>(&self, r: L) -> V3<L> {
        let (p, q) = A::PLANE;
        // (u × e_A)_p = u_q, (u × e_A)_q = −u_p.
        let mut out = V3::default();
        out.0[p] = self.0[q] * r;
        out.0[q] = -(self.0[p] * r);
        out
    }
}

impl From<&Vector3<f64>> for V3<f64> {
    #[inline(always)]
    fn from(v: &Vector3<f64>) -> Self {
        V3([v.x, v.y, v.z])
    }
}

impl From<V3<f64>> for Vector3<f64> {
    #[inline(always)]
    fn from(v: V3<f64>) -> Self {
        Vector3::new(v.0[0], v.0[1], v.0[2])
    }
}

impl<L: Lane> Add for V3<L> {
    type Output = V3<L>;
    #[inline(always)]
    fn add(self, o: V3<L>) -> V3<L> {
        V3([self.0[0] + o.0[0], self.0[1] + o.0[1], self.0[2] + o.0[2]])
    }
}

impl<L: Lane> Sub for V3<L> {
    type Output = V3<L>;
    #[inline(always)]
    fn sub(self, o: V3<L>) -> V3<L> {
        V3([self.0[0] - o.0[0], self.0[1] - o.0[1], self.0[2] - o.0[2]])
    }
}

impl<L: Lane> Neg for V3<L> {
    type Output = V3<L>;
    #[inline(always)]
    fn neg(self) -> V3<L> {
        V3([-self.0[0], -self.0[1], -self.0[2]])
    }
}

impl<L: Lane> Mul<L> for V3<L> {
    type Output = V3<L>;
    #[inline(always)]
    fn mul(self, s: L) -> V3<L> {
        V3([self.0[0] * s, self.0[1] * s, self.0[2] * s])
    }
}

impl<L: Lane> AddAssign for V3<L> {
    #[inline(always)]
    fn add_assign(&mut self, o: V3<L>) {
        *self = *self + o;
    }
}

packed_by_map!(V3);

/// A spatial motion.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(crate) struct Mot<L> {
    pub(crate) linear: V3<L>,
    pub(crate) angular: V3<L>,
}

impl<L: Lane> Mot<L> {
    #[inline(always)]
    pub(crate) fn map<M: Lane>(&self, f: impl Fn(L) -> M + Copy) -> Mot<M> {
        Mot {
            linear: self.linear.map(f),
            angular: self.angular.map(f),
        }
    }

    /// `m ×m (e_A r)` on the angular part: `(v × e_A r, ω × e_A r)`.
    #[inline(always)]
    pub(crate) fn cross_axis<A: CoordinateAxis>(&self, r: L) -> Mot<L> {
        Mot {
            linear: self.linear.cross_axis::<A>(r),
            angular: self.angular.cross_axis::<A>(r),
        }
    }

    /// `m + [0; e_A r]`.
    #[inline(always)]
    pub(crate) fn plus_axis<A: CoordinateAxis>(&self, r: L) -> Mot<L> {
        let mut out = *self;
        out.angular.0[A::INDEX] += r;
        out
    }

    /// The motion cross product `self ×m m`.
    #[inline(always)]
    pub(crate) fn cross_motion(&self, m: &Mot<L>) -> Mot<L> {
        Mot {
            linear: self.angular.cross(&m.linear) + self.linear.cross(&m.angular),
            angular: self.angular.cross(&m.angular),
        }
    }
}

impl<L: Lane> Add for Mot<L> {
    type Output = Mot<L>;
    #[inline(always)]
    fn add(self, o: Mot<L>) -> Mot<L> {
        Mot {
            linear: self.linear + o.linear,
            angular: self.angular + o.angular,
        }
    }
}

impl<L: Lane> Mul<L> for Mot<L> {
    type Output = Mot<L>;
    #[inline(always)]
    fn mul(self, s: L) -> Mot<L> {
        Mot {
            linear: self.linear * s,
            angular: self.angular * s,
        }
    }
}

impl<L: Lane> AddAssign for Mot<L> {
    #[inline(always)]
    fn add_assign(&mut self, o: Mot<L>) {
        *self = *self + o;
    }
}

impl From<&Motion> for Mot<f64> {
    #[inline(always)]
    fn from(m: &Motion) -> Self {
        Mot {
            linear: V3::from(&m.linear),
            angular: V3::from(&m.angular),
        }
    }
}

impl From<Mot<f64>> for Motion {
    #[inline(always)]
    fn from(m: Mot<f64>) -> Self {
        Motion::new(m.linear.into(), m.angular.into())
    }
}

packed_by_map!(Mot);

/// A spatial force.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(crate) struct Frc<L> {
    pub(crate) linear: V3<L>,
    pub(crate) angular: V3<L>,
}

impl<L: Lane> Frc<L> {
    #[inline(always)]
    pub(crate) fn map<M: Lane>(&self, f: impl Fn(L) -> M + Copy) -> Frc<M> {
        Frc {
            linear: self.linear.map(f),
            angular: self.angular.map(f),
        }
    }

    /// `fᵀ m`.
    #[inline(always)]
    pub(crate) fn dot(&self, m: &Mot<L>) -> L {
        self.linear.dot(&m.linear) + self.angular.dot(&m.angular)
    }

    /// The same force with its moment about the point `p`: `n_p = n − p × f`.
    #[inline(always)]
    pub(crate) fn moment_about(&self, p: &V3<L>) -> Frc<L> {
        Frc {
            linear: self.linear,
            angular: self.angular - p.cross(&self.linear),
        }
    }
}

impl<L: Lane> Add for Frc<L> {
    type Output = Frc<L>;
    #[inline(always)]
    fn add(self, o: Frc<L>) -> Frc<L> {
        Frc {
            linear: self.linear + o.linear,
            angular: self.angular + o.angular,
        }
    }
}

impl<L: Lane> AddAssign for Frc<L> {
    #[inline(always)]
    fn add_assign(&mut self, o: Frc<L>) {
        *self = *self + o;
    }
}

impl<L: Lane> Mul<L> for Frc<L> {
    type Output = Frc<L>;
    #[inline(always)]
    fn mul(self, s: L) -> Frc<L> {
        Frc {
            linear: self.linear * s,
            angular: self.angular * s,
        }
    }
}

impl From<&Force> for Frc<f64> {
    #[inline(always)]
    fn from(f: &Force) -> Self {
        Frc {
            linear: V3::from(&f.linear),
            angular: V3::from(&f.angular),
        }
    }
}

impl From<Frc<f64>> for Force {
    #[inline(always)]
    fn from(f: Frc<f64>) -> Self {
        Force::new(f.linear.into(), f.angular.into())
    }
}

packed_by_map!(Frc);

/// A placement `(R, t)`, the rotation by columns: `p_a = R p_b + t`.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(crate) struct Pose<L> {
    pub(crate) rotation: [V3<L>; 3],
    pub(crate) translation: V3<L>,
}

impl<L: Lane> Pose<L> {
    #[inline(always)]
    pub(crate) fn map<M: Lane>(&self, f: impl Fn(L) -> M + Copy) -> Pose<M> {
        Pose {
            rotation: [
                self.rotation[0].map(f),
                self.rotation[1].map(f),
                self.rotation[2].map(f),
            ],
            translation: self.translation.map(f),
        }
    }

    /// Lane `l`.
    #[inline(always)]
    pub(crate) fn lane(&self, l: usize) -> Placement {
        Placement::new(
            Matrix3::from_columns(&[
                self.rotation[0].lane(l),
                self.rotation[1].lane(l),
                self.rotation[2].lane(l),
            ]),
            self.translation.lane(l),
        )
    }

    /// Every lane `p`.
    #[inline(always)]
    pub(crate) fn splat(p: &Placement) -> Self {
        let r = &p.rotation;
        let column = |j: usize| V3::splat(&r.column(j).into_owned());
        Pose {
            rotation: [column(0), column(1), column(2)],
            translation: V3::splat(&p.translation),
        }
    }

    /// `R v`.
    #[inline(always)]
    pub(crate) fn rotate(&self, v: &V3<L>) -> V3<L> {
        self.rotation[0] * v.at(0) + self.rotation[1] * v.at(1) + self.rotation[2] * v.at(2)
    }

    /// `Rᵀ v`.
    #[inline(always)]
    pub(crate) fn rotate_back(&self, v: &V3<L>) -> V3<L> {
        V3([
            self.rotation[0].dot(v),
            self.rotation[1].dot(v),
            self.rotation[2].dot(v),
        ])
    }

    /// `self · (Rot(A, θ), t)`: columns `p, q` of `R` turn, `t` is carried by `R`.
    #[inline(always)]
    pub(crate) fn after_axis<A: CoordinateAxis>(&self, s: L, c: L, t: &V3<L>) -> Self {
        let (p, q) = A::PLANE;
        let mut rotation = self.rotation;
        let (rp, rq) = (self.rotation[p], self.rotation[q]);
        rotation[p] = rp * c + rq * s;
        rotation[q] = rq * c - rp * s;
        Pose {
            rotation,
            translation: self.rotate(t) + self.translation,
        }
    }

    /// `self · other`.
    #[inline(always)]
    pub(crate) fn compose(&self, other: &Pose<L>) -> Self {
        Pose {
            rotation: [
                self.rotate(&other.rotation[0]),
                self.rotate(&other.rotation[1]),
                self.rotate(&other.rotation[2]),
            ],
            translation: self.rotate(&other.translation) + self.translation,
        }
    }

    /// `oX*i f`: `(R f, R n + t × R f)`.
    #[inline(always)]
    pub(crate) fn act_force(&self, f: &Frc<L>) -> Frc<L> {
        let linear = self.rotate(&f.linear);
        Frc {
            linear,
            angular: self.rotate(&f.angular) + self.translation.cross(&linear),
        }
    }
}

impl From<&Placement> for Pose<f64> {
    #[inline(always)]
    fn from(p: &Placement) -> Self {
        Pose::splat(p)
    }
}

packed_by_map!(Pose);

/// `(sin, cos)` of two lanes, the buffer form of a joint angle.
pub(crate) type SinCos = (F2, F2);
