//! The single-sample dense-layer kernel `y = W x + b` on `pulp` SIMD vectors (runtime
//! dispatch: AVX2/FMA on x86-64, NEON on aarch64, scalar elsewhere).
//!
//! `W` is row-major `out × in`, so output `j` is one contiguous dot product. Rows go in blocks
//! of eight: eight independent FMA chains hide the FMA latency (4 cycles, two per cycle), and
//! each vector of `x` is loaded once per eight FMAs. Every row keeps a single vector
//! accumulator, reduced horizontally at the end, then the scalar tail of the row, then the
//! bias: the rounding is the same whatever the block size, so the result does not depend on
//! where a row falls in the blocking.

use faer::traits::pulp::{Simd, WithSimd};

macro_rules! dense_kernel {
    ($t:ty, $kernel:ident, $rows:ident, $vec:ident, $splat:ident, $fma:ident, $as_simd:ident, $reduce:ident) => {
        /// `R` rows of `y = W x + b`: `w` holds exactly `R` rows of `x.len()` entries.
        #[inline(always)]
        fn $rows<S: Simd, const R: usize>(simd: S, w: &[$t], b: &[$t], x: &[$t], y: &mut [$t]) {
            let n = x.len();
            let (xs, xt) = S::$as_simd(x);
            let m = xs.len();
            let rows: [(&[S::$vec], &[$t]); R] = std::array::from_fn(|k| {
                let (h, t) = S::$as_simd(&w[k * n..(k + 1) * n]);
                (&h[..m], t)
            });
            let mut acc = [simd.$splat(0.0); R];
            for (i, &v) in xs.iter().enumerate() {
                for (a, r) in acc.iter_mut().zip(&rows) {
                    *a = simd.$fma(r.0[i], v, *a);
                }
            }
            for (((yk, a), r), &bk) in y.iter_mut().zip(acc).zip(&rows).zip(b) {
                let mut s = simd.$reduce(a);
                for (&u, &v) in r.1.iter().zip(xt) {
                    s += u * v;
                }
                *yk = s + bk;
            }
        }

        pub(crate) struct $kernel<'a> {
            pub(crate) w: &'a [$t],
            pub(crate) b: &'a [$t],
            pub(crate) x: &'a [$t],
            pub(crate) y: &'a mut [$t],
        }

        impl WithSimd for $kernel<'_> {
            type Output = ();
            #[inline(always)]
            fn with_simd<S: Simd>(self, simd: S) {
                let n = self.x.len();
                let out = self.y.len();
                let mut j = 0;
                while j + 8 <= out {
                    $rows::<S, 8>(
                        simd,
                        &self.w[j * n..(j + 8) * n],
                        &self.b[j..j + 8],
                        self.x,
                        &mut self.y[j..j + 8],
                    );
                    j += 8;
                }
                if j + 4 <= out {
                    $rows::<S, 4>(
                        simd,
                        &self.w[j * n..(j + 4) * n],
                        &self.b[j..j + 4],
                        self.x,
                        &mut self.y[j..j + 4],
                    );
                    j += 4;
                }
                while j < out {
                    $rows::<S, 1>(
                        simd,
                        &self.w[j * n..(j + 1) * n],
                        &self.b[j..j + 1],
                        self.x,
                        &mut self.y[j..j + 1],
                    );
                    j += 1;
                }
            }
        }
    };
}

dense_kernel!(
    f32,
    DenseF32,
    rows_f32,
    f32s,
    splat_f32s,
    mul_add_e_f32s,
    as_simd_f32s,
    reduce_sum_f32s
);
dense_kernel!(
    f64,
    DenseF64,
    rows_f64,
    f64s,
    splat_f64s,
    mul_add_e_f64s,
    as_simd_f64s,
    reduce_sum_f64s
);
