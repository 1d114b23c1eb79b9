//! The floating-point types the MLP runs in (`f32` for training and inference, `f64` for the
//! finite-difference gradient checks).

use centroidal_dynamics::validate::check_dimension;
use faer::traits::RealField;
use faer::traits::pulp::Arch;

use crate::error::NetError;

pub(crate) mod sealed {
    use faer::traits::pulp::Arch;

    /// The crate's kernels per type (unnameable outside the crate, which also seals
    /// [`super::Scalar`]).
    pub trait Sealed: Sized {
        /// Lanes per SIMD vector of this type on `arch`.
        fn lanes(arch: Arch) -> usize;
        /// `y = W x + b`, `W` packed by `crate::dense::pack` for `lanes` lanes; `false` if
        /// `arch` has another width. Sizes are the caller's to check.
        fn dense_packed(
            arch: Arch,
            lanes: usize,
            w: &[Self],
            b: &[Self],
            x: &[Self],
            y: &mut [Self],
        ) -> bool;
    }

    macro_rules! impl_sealed {
        ($t:ty, $packed:ident, $lanes:ident) => {
            impl Sealed for $t {
                fn lanes(arch: Arch) -> usize {
                    arch.dispatch(crate::dense::$lanes)
                }
                #[inline]
                fn dense_packed(
                    arch: Arch,
                    lanes: usize,
                    w: &[Self],
                    b: &[Self],
                    x: &[Self],
                    y: &mut [Self],
                ) -> bool {
                    arch.dispatch(crate::dense::$packed { lanes, w, b, x, y })
                }
            }
        };
    }
    impl_sealed!(f32, DensePackedF32, LanesF32);
    impl_sealed!(f64, DensePackedF64, LanesF64);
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
    /// (`w` row-major `out × in`): one SIMD dot product per output, eight rows at a time
    /// (one load of `x` per eight FMAs), on the best instruction set `arch` offers (runtime
    /// dispatch through `pulp`, the SIMD layer faer itself uses). Deterministic on a given CPU.
    /// Errors if `w.len() ≠ y.len()·x.len()` or `b.len() ≠ y.len()`.
    fn dense(
        arch: Arch,
        w: &[Self],
        b: &[Self],
        x: &[Self],
        y: &mut [Self],
    ) -> Result<(), NetError>;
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
    ($t:ty, $name:literal, $n:literal, $kernel:ident) => {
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
            fn dense(
                arch: Arch,
                w: &[Self],
                b: &[Self],
                x: &[Self],
                y: &mut [Self],
            ) -> Result<(), NetError> {
                check_dimension("dense weights", y.len() * x.len(), w.len())?;
                check_dimension("dense bias", y.len(), b.len())?;
                arch.dispatch(crate::dense::$kernel { w, b, x, y });
                Ok(())
            }
            fn read_le(b: &[u8]) -> Self {
                let mut a = [0u8; $n];
                a.copy_from_slice(&b[..$n]);
                <$t>::from_le_bytes(a)
            }
        }
    };
}

impl_scalar!(f32, "F32", 4, DenseF32);
impl_scalar!(f64, "F64", 8, DenseF64);
