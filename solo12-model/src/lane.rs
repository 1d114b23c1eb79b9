//! The lane types the kernels are generic over: `f64` for a joint evaluated alone and [`F2`]
//! for two congruent joints evaluated together (the same kind of joint in two isomorphic
//! subtrees, such as the left and right legs of a quadruped). Every operation of [`F2`] acts on
//! both lanes, which the compiler maps to packed SIMD instructions without any `unsafe` code.
//!
//! Per-item buffers hold two lanes whatever the item's width ([`Lane::pack`]): a lone joint's
//! value is stored in both lanes, so a pair whose parent is a lone joint reads the parent's
//! buffer as it is.

use std::fmt::Debug;
use std::ops::{Add, AddAssign, Mul, Neg, Sub, SubAssign};

/// A scalar of one or two lanes.
pub(crate) trait Lane:
    Copy
    + Debug
    + Default
    + PartialEq
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Neg<Output = Self>
    + AddAssign
    + SubAssign
{
    /// The number of lanes.
    const WIDTH: usize;
    /// Every lane `x`.
    fn splat(x: f64) -> Self;
    /// Lane `l`.
    fn lane(self, l: usize) -> f64;
    /// `1 / x` per lane.
    fn recip(self) -> Self;
    /// Whether every lane is finite and positive.
    fn all_positive(self) -> bool;
    /// This value in a two-lane buffer (a lone value in both lanes).
    fn pack(self) -> F2;
    /// The sum of the lanes in a two-lane buffer (both lanes), for a lone parent.
    fn pack_sum(self) -> F2;
    /// The value of a two-lane buffer (a lone value is lane 0).
    fn unpack(p: F2) -> Self;
    /// `x[index[l]]` per lane.
    fn gather(x: &[f64], index: [usize; 2]) -> Self;
    /// `x[index[l]] = self[l]` per lane.
    #[inline(always)]
    fn scatter(self, x: &mut [f64], index: [usize; 2]) {
        for l in 0..Self::WIDTH {
            x[index[l]] = self.lane(l);
        }
    }
}

impl Lane for f64 {
    const WIDTH: usize = 1;
    #[inline(always)]
    fn splat(x: f64) -> Self {
        x
    }
    #[inline(always)]
    fn lane(self, _l: usize) -> f64 {
        self
    }
    #[inline(always)]
    fn recip(self) -> Self {
        1.0 / self
    }
    #[inline(always)]
    fn all_positive(self) -> bool {
        self.is_finite() && self > 0.0
    }
    #[inline(always)]
    fn pack(self) -> F2 {
        F2([self, self])
    }
    #[inline(always)]
    fn pack_sum(self) -> F2 {
        F2([self, self])
    }
    #[inline(always)]
    fn unpack(p: F2) -> Self {
        p.0[0]
    }
    #[inline(always)]
    fn gather(x: &[f64], index: [usize; 2]) -> Self {
        x[index[0]]
    }
}

/// Two `f64` lanes.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(crate) struct F2(pub(crate) [f64; 2]);

impl Lane for F2 {
    const WIDTH: usize = 2;
    #[inline(always)]
    fn splat(x: f64) -> Self {
        F2([x, x])
    }
    #[inline(always)]
    fn lane(self, l: usize) -> f64 {
        self.0[l]
    }
    #[inline(always)]
    fn recip(self) -> Self {
        F2([1.0 / self.0[0], 1.0 / self.0[1]])
    }
    #[inline(always)]
    fn all_positive(self) -> bool {
        self.0[0].all_positive() && self.0[1].all_positive()
    }
    #[inline(always)]
    fn pack(self) -> F2 {
        self
    }
    #[inline(always)]
    fn pack_sum(self) -> F2 {
        F2::splat(self.0[0] + self.0[1])
    }
    #[inline(always)]
    fn unpack(p: F2) -> Self {
        p
    }
    #[inline(always)]
    fn gather(x: &[f64], index: [usize; 2]) -> Self {
        F2([x[index[0]], x[index[1]]])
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
