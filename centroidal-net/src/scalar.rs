//! The floating-point types the MLP runs in (`f32` for training and inference, `f64` for the
//! finite-difference gradient checks).

use faer::traits::RealField;
use faer::traits::pulp::{Arch, Simd, WithSimd};

mod sealed {
    pub trait Sealed {}
    impl Sealed for f32 {}
    impl Sealed for f64 {}
}

/// A floating-point scalar the MLP can run in: `f32` or `f64`.
///
/// Sealed: faer's kernels and the safetensors dtype are known for exactly these two.
pub trait Scalar:
    RealField
    + Copy
    + Default
    + Send
    + Sync
    + std::fmt::Debug
    + std::ops::Neg<Output = Self>
    + sealed::Sealed
    + 'static
{
    /// The safetensors dtype name of this type (`"F32"` or `"F64"`).
    const DTYPE_NAME: &'static str;
    /// Size in bytes.
    const BYTES: usize;
    /// Conversion from `f64` (rounding to nearest for `f32`).
    fn from_f64(x: f64) -> Self;
    /// Conversion to `f64` (exact).
    fn to_f64(self) -> f64;
    /// Absolute value.
    fn abs_(self) -> Self;
    /// Square root.
    fn sqrt_(self) -> Self;
    /// Hyperbolic tangent.
    fn tanh_(self) -> Self;
    /// Whether the value is neither NaN nor infinite.
    fn is_finite_(self) -> bool;
    /// Little-endian bytes.
    fn write_le(self, out: &mut Vec<u8>);
    /// From little-endian bytes (`b.len() == BYTES`).
    fn read_le(b: &[u8]) -> Self;
    /// Dense layer kernel `y_j = b_j + Σ_i w[j·n + i] x_i` for `j < y.len()`, `n = x.len()`
    /// (`w` row-major `out × in`): one SIMD dot product per output, four rows at a time
    /// (one load of `x` per four FMAs), on the best instruction set the CPU offers (runtime dispatch through
    /// `pulp`, the SIMD layer faer itself uses). Deterministic on a given CPU.
    fn dense(arch: Arch, w: &[Self], b: &[Self], x: &[Self], y: &mut [Self]);
    /// Zero.
    #[inline(always)]
    fn zero_() -> Self {
        Self::from_f64(0.0)
    }
    /// One.
    #[inline(always)]
    fn one_() -> Self {
        Self::from_f64(1.0)
    }
}

macro_rules! impl_scalar {
    ($t:ty, $name:literal, $n:literal, $kernel:ident, $splat:ident, $fma:ident, $add:ident, $as_simd:ident, $reduce:ident) => {
        struct $kernel<'a> {
            w: &'a [$t],
            b: &'a [$t],
            x: &'a [$t],
            y: &'a mut [$t],
        }

        impl WithSimd for $kernel<'_> {
            type Output = ();
            #[inline(always)]
            fn with_simd<S: Simd>(self, simd: S) {
                let n = self.x.len();
                if n == 0 {
                    self.y.copy_from_slice(&self.b[..self.y.len()]);
                    return;
                }
                let (xs, xt) = S::$as_simd(self.x);
                let out = self.y.len();
                let z = simd.$splat(0.0);
                // Four rows at a time: each x vector is loaded once for four FMAs.
                let mut j = 0;
                while j + 4 <= out {
                    let r0 = S::$as_simd(&self.w[j * n..(j + 1) * n]);
                    let r1 = S::$as_simd(&self.w[(j + 1) * n..(j + 2) * n]);
                    let r2 = S::$as_simd(&self.w[(j + 2) * n..(j + 3) * n]);
                    let r3 = S::$as_simd(&self.w[(j + 3) * n..(j + 4) * n]);
                    let (mut a0, mut a1, mut a2, mut a3) = (z, z, z, z);
                    for ((((&v, &u0), &u1), &u2), &u3) in
                        xs.iter().zip(r0.0).zip(r1.0).zip(r2.0).zip(r3.0)
                    {
                        a0 = simd.$fma(u0, v, a0);
                        a1 = simd.$fma(u1, v, a1);
                        a2 = simd.$fma(u2, v, a2);
                        a3 = simd.$fma(u3, v, a3);
                    }
                    let mut s = [
                        simd.$reduce(a0),
                        simd.$reduce(a1),
                        simd.$reduce(a2),
                        simd.$reduce(a3),
                    ];
                    for (k, &v) in xt.iter().enumerate() {
                        s[0] += r0.1[k] * v;
                        s[1] += r1.1[k] * v;
                        s[2] += r2.1[k] * v;
                        s[3] += r3.1[k] * v;
                    }
                    for (k, sk) in s.iter().enumerate() {
                        self.y[j + k] = *sk + self.b[j + k];
                    }
                    j += 4;
                }
                while j < out {
                    let (ws, wt) = S::$as_simd(&self.w[j * n..(j + 1) * n]);
                    let mut a0 = z;
                    for (&u, &v) in ws.iter().zip(xs) {
                        a0 = simd.$fma(u, v, a0);
                    }
                    let mut s = simd.$reduce(a0);
                    for (&u, &v) in wt.iter().zip(xt) {
                        s += u * v;
                    }
                    self.y[j] = s + self.b[j];
                    j += 1;
                }
            }
        }

        impl Scalar for $t {
            const DTYPE_NAME: &'static str = $name;
            const BYTES: usize = $n;
            #[inline(always)]
            fn from_f64(x: f64) -> Self {
                x as $t
            }
            #[inline(always)]
            fn to_f64(self) -> f64 {
                self as f64
            }
            #[inline(always)]
            fn abs_(self) -> Self {
                self.abs()
            }
            #[inline(always)]
            fn sqrt_(self) -> Self {
                self.sqrt()
            }
            #[inline(always)]
            fn tanh_(self) -> Self {
                self.tanh()
            }
            #[inline(always)]
            fn is_finite_(self) -> bool {
                self.is_finite()
            }
            fn write_le(self, out: &mut Vec<u8>) {
                out.extend_from_slice(&self.to_le_bytes());
            }
            #[inline]
            fn dense(arch: Arch, w: &[Self], b: &[Self], x: &[Self], y: &mut [Self]) {
                arch.dispatch($kernel { w, b, x, y });
            }
            fn read_le(b: &[u8]) -> Self {
                let mut a = [0u8; $n];
                a.copy_from_slice(&b[..$n]);
                <$t>::from_le_bytes(a)
            }
        }
    };
}

impl_scalar!(
    f32,
    "F32",
    4,
    DenseF32,
    splat_f32s,
    mul_add_e_f32s,
    add_f32s,
    as_simd_f32s,
    reduce_sum_f32s
);
impl_scalar!(
    f64,
    "F64",
    8,
    DenseF64,
    splat_f64s,
    mul_add_e_f64s,
    add_f64s,
    as_simd_f64s,
    reduce_sum_f64s
);
