//! Two-lane arithmetic for evaluating two congruent joints at once (the same kind of joint in
//! two isomorphic subtrees, such as the left and right legs of a quadruped): every operation acts
//! on both lanes, which the compiler maps to packed SIMD instructions without any `unsafe` code.
//!
//! [`F2`] is a pair of `f64`, [`V3`] a pair of 3-vectors, [`Mot2`] and [`Frc2`] pairs of spatial
//! motions and forces (linear parts first, as in [`crate::spatial`]).

use std::ops::{Add, AddAssign, Mul, Neg, Sub, SubAssign};

use nalgebra::Vector3;

use crate::joint::CoordinateAxis;
use crate::spatial::{Force, Motion, Placement};

/// Two `f64` lanes.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(crate) struct F2(pub(crate) [f64; 2]);

impl F2 {
    /// Both lanes `x`.
    #[inline(always)]
    pub(crate) fn splat(x: f64) -> Self {
        F2([x, x])
    }

    /// Lane `l`.
    #[inline(always)]
    pub(crate) fn lane(self, l: usize) -> f64 {
        self.0[l]
    }

    /// `1 / x` per lane.
    #[inline(always)]
    pub(crate) fn recip(self) -> Self {
        F2([1.0 / self.0[0], 1.0 / self.0[1]])
    }
}

macro_rules! lanewise {
    ($trait:ident, $method:ident, $op:tt) => {
        impl $trait for F2 {
            type Output = F2;
            #[inline(always)]
            fn $method(self, o: F2) -> F2 {
                F2([self.0[0] $op o.0[0], self.0[1] $op o.0[1]])
            }
        }
    };
}
lanewise!(Add, add, +);
lanewise!(Sub, sub, -);
lanewise!(Mul, mul, *);

impl Mul<f64> for F2 {
    type Output = F2;
    #[inline(always)]
    fn mul(self, o: f64) -> F2 {
        F2([self.0[0] * o, self.0[1] * o])
    }
}

impl Neg for F2 {
    type Output = F2;
    #[inline(always)]
    fn neg(self) -> F2 {
        F2([-self.0[0], -self.0[1]])
    }
}

impl AddAssign for F2 {
    #[inline(always)]
    fn add_assign(&mut self, o: F2) {
        *self = *self + o;
    }
}

impl SubAssign for F2 {
    #[inline(always)]
    fn sub_assign(&mut self, o: F2) {
        *self = *self - o;
    }
}

/// Two 3-vectors, by coordinate.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(crate) struct V3(pub(crate) [F2; 3]);

impl V3 {
    /// The same vector in both lanes.
    #[inline(always)]
    pub(crate) fn splat(v: &Vector3<f64>) -> Self {
        V3([F2::splat(v.x), F2::splat(v.y), F2::splat(v.z)])
    }

    /// Lane 0 from `a`, lane 1 from `b`.
    #[inline(always)]
    pub(crate) fn from_lanes(a: &Vector3<f64>, b: &Vector3<f64>) -> Self {
        V3([F2([a.x, b.x]), F2([a.y, b.y]), F2([a.z, b.z])])
    }

    /// Lane `l`.
    #[inline(always)]
    pub(crate) fn lane(&self, l: usize) -> Vector3<f64> {
        Vector3::new(self.0[0].0[l], self.0[1].0[l], self.0[2].0[l])
    }

    /// Both lanes added.
    #[inline(always)]
    pub(crate) fn lane_sum(&self) -> Vector3<f64> {
        self.lane(0) + self.lane(1)
    }

    #[inline(always)]
    pub(crate) fn cross(&self, o: &V3) -> V3 {
        let [ax, ay, az] = self.0;
        let [bx, by, bz] = o.0;
        V3([ay * bz - az * by, az * bx - ax * bz, ax * by - ay * bx])
    }

    #[inline(always)]
    pub(crate) fn dot(&self, o: &V3) -> F2 {
        self.0[0] * o.0[0] + self.0[1] * o.0[1] + self.0[2] * o.0[2]
    }

    /// Coordinate `i`.
    #[inline(always)]
    pub(crate) fn at(&self, i: usize) -> F2 {
        self.0[i]
    }

    /// `Rot(A, θ) v` per lane from `(sin θ, cos θ)`: coordinates `p, q` normal to the axis turn.
    #[inline(always)]
    pub(crate) fn rotate<A: CoordinateAxis>(&self, s: F2, c: F2) -> V3 {
        let (p, q) = ((A::INDEX + 1) % 3, (A::INDEX + 2) % 3);
        let mut out = *self;
        out.0[p] = c * self.0[p] - s * self.0[q];
        out.0[q] = s * self.0[p] + c * self.0[q];
        out
    }

    /// `u × (e_A r)`.
    #[inline(always)]
    pub(crate) fn cross_axis<A: CoordinateAxis>(&self, r: F2) -> V3 {
        let (p, q) = ((A::INDEX + 1) % 3, (A::INDEX + 2) % 3);
        // (u × e_A)_p = u_q, (u × e_A)_q = −u_p.
        let mut out = V3::default();
        out.0[p] = self.0[q] * r;
        out.0[q] = -(self.0[p] * r);
        out
    }
}

impl Add for V3 {
    type Output = V3;
    #[inline(always)]
    fn add(self, o: V3) -> V3 {
        V3([self.0[0] + o.0[0], self.0[1] + o.0[1], self.0[2] + o.0[2]])
    }
}

impl Sub for V3 {
    type Output = V3;
    #[inline(always)]
    fn sub(self, o: V3) -> V3 {
        V3([self.0[0] - o.0[0], self.0[1] - o.0[1], self.0[2] - o.0[2]])
    }
}

impl Mul<F2> for V3 {
    type Output = V3;
    #[inline(always)]
    fn mul(self, s: F2) -> V3 {
        V3([self.0[0] * s, self.0[1] * s, self.0[2] * s])
    }
}

impl AddAssign for V3 {
    #[inline(always)]
    fn add_assign(&mut self, o: V3) {
        *self = *self + o;
    }
}

/// Two spatial motions.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(crate) struct Mot2 {
    pub(crate) linear: V3,
    pub(crate) angular: V3,
}

/// Two spatial forces.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(crate) struct Frc2 {
    pub(crate) linear: V3,
    pub(crate) angular: V3,
}

impl Mot2 {
    /// The same motion in both lanes.
    #[inline(always)]
    pub(crate) fn splat(m: &Motion) -> Self {
        Mot2 {
            linear: V3::splat(&m.linear),
            angular: V3::splat(&m.angular),
        }
    }

    /// `m ×m (e_A r)` on the angular part: `(v × e_A r, ω × e_A r)`.
    #[inline(always)]
    pub(crate) fn cross_axis<A: CoordinateAxis>(&self, r: F2) -> Mot2 {
        Mot2 {
            linear: self.linear.cross_axis::<A>(r),
            angular: self.angular.cross_axis::<A>(r),
        }
    }

    /// `m + [0; e_A r]`.
    #[inline(always)]
    pub(crate) fn plus_axis<A: CoordinateAxis>(&self, r: F2) -> Mot2 {
        let mut out = *self;
        out.angular.0[A::INDEX] += r;
        out
    }

    /// `iXλ m` for `λMi = (Rot(A, θ), t)`: `ω_i = Eᵀ ω`, `v_i = Eᵀ (v − t × ω)`.
    #[inline(always)]
    pub(crate) fn in_child<A: CoordinateAxis>(&self, s: F2, c: F2, t: &V3) -> Mot2 {
        let ns = -s;
        Mot2 {
            linear: (self.linear - t.cross(&self.angular)).rotate::<A>(ns, c),
            angular: self.angular.rotate::<A>(ns, c),
        }
    }
}

impl Add for Mot2 {
    type Output = Mot2;
    #[inline(always)]
    fn add(self, o: Mot2) -> Mot2 {
        Mot2 {
            linear: self.linear + o.linear,
            angular: self.angular + o.angular,
        }
    }
}

impl Frc2 {
    /// Lane `l`.
    #[inline(always)]
    pub(crate) fn lane(&self, l: usize) -> Force {
        Force::new(self.linear.lane(l), self.angular.lane(l))
    }

    /// Both lanes added.
    #[inline(always)]
    pub(crate) fn lane_sum(&self) -> Force {
        Force::new(self.linear.lane_sum(), self.angular.lane_sum())
    }

    /// `λX*i f` for `λMi = (Rot(A, θ), t)`: `f_λ = E f`, `n_λ = E n + t × f_λ`.
    #[inline(always)]
    pub(crate) fn in_parent<A: CoordinateAxis>(&self, s: F2, c: F2, t: &V3) -> Frc2 {
        let linear = self.linear.rotate::<A>(s, c);
        Frc2 {
            linear,
            angular: self.angular.rotate::<A>(s, c) + t.cross(&linear),
        }
    }

    /// `fᵀ m`.
    #[inline(always)]
    pub(crate) fn dot(&self, m: &Mot2) -> F2 {
        self.linear.dot(&m.linear) + self.angular.dot(&m.angular)
    }
}

impl Add for Frc2 {
    type Output = Frc2;
    #[inline(always)]
    fn add(self, o: Frc2) -> Frc2 {
        Frc2 {
            linear: self.linear + o.linear,
            angular: self.angular + o.angular,
        }
    }
}

impl AddAssign for Frc2 {
    #[inline(always)]
    fn add_assign(&mut self, o: Frc2) {
        *self = *self + o;
    }
}

impl Mul<F2> for Frc2 {
    type Output = Frc2;
    #[inline(always)]
    fn mul(self, s: F2) -> Frc2 {
        Frc2 {
            linear: self.linear * s,
            angular: self.angular * s,
        }
    }
}

/// Two placements `(R, t)`, the rotations by columns.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(crate) struct Placement2 {
    pub(crate) rotation: [V3; 3],
    pub(crate) translation: V3,
}

impl Placement2 {
    /// The same placement in both lanes.
    #[inline(always)]
    pub(crate) fn splat(p: &Placement) -> Self {
        let r = &p.rotation;
        Placement2 {
            rotation: [
                V3::splat(&r.column(0).into_owned()),
                V3::splat(&r.column(1).into_owned()),
                V3::splat(&r.column(2).into_owned()),
            ],
            translation: V3::splat(&p.translation),
        }
    }

    /// Lane `l`.
    #[inline(always)]
    pub(crate) fn lane(&self, l: usize) -> Placement {
        Placement::new(
            nalgebra::Matrix3::from_columns(&[
                self.rotation[0].lane(l),
                self.rotation[1].lane(l),
                self.rotation[2].lane(l),
            ]),
            self.translation.lane(l),
        )
    }

    /// `R v`.
    #[inline(always)]
    pub(crate) fn rotate(&self, v: &V3) -> V3 {
        self.rotation[0] * v.at(0) + self.rotation[1] * v.at(1) + self.rotation[2] * v.at(2)
    }

    /// `self · (Rot(A, θ), t)`: columns `p, q` of `R` turn, `t` is carried by `R`.
    #[inline(always)]
    pub(crate) fn after<A: CoordinateAxis>(&self, s: F2, c: F2, t: &V3) -> Self {
        let (p, q) = ((A::INDEX + 1) % 3, (A::INDEX + 2) % 3);
        let mut rotation = self.rotation;
        let (rp, rq) = (self.rotation[p], self.rotation[q]);
        rotation[p] = rp * c + rq * s;
        rotation[q] = rq * c - rp * s;
        Placement2 {
            rotation,
            translation: self.rotate(t) + self.translation,
        }
    }

    /// `oX*i f`: `(R f, R n + t × R f)`.
    #[inline(always)]
    pub(crate) fn act_force(&self, f: &Frc2) -> Frc2 {
        let linear = self.rotate(&f.linear);
        Frc2 {
            linear,
            angular: self.rotate(&f.angular) + self.translation.cross(&linear),
        }
    }
}
