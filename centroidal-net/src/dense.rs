//! The single-sample dense-layer kernels `y = W x + b` on `pulp` SIMD vectors (runtime
//! dispatch: AVX2/FMA on x86-64, NEON on aarch64, scalar elsewhere).
//!
//! Output `j` is the dot product of row `j` of `W` with `x`. Rows go in blocks of eight
//! (then one of four, then single rows): eight independent FMA chains hide the FMA latency
//! (4 cycles, two per cycle), and each vector of `x` is loaded once per eight FMAs. Every row
//! keeps one vector accumulator over the first `m = ⌊n / L⌋` vectors of `L` lanes, reduced
//! horizontally, then adds its scalar tail (the last `n mod L` entries) in order, then the
//! bias. This order is the same in both layouts and whatever the block size, so the two
//! kernels give the same bits.
//!
//! A layer whose outputs fill passes of eight vectors exactly (`out` a multiple of `8·L`: the
//! paper's 128-wide layers in `f32` on AVX2) runs in the column form instead: per pass, eight
//! vector accumulators of outputs, and for each input `x_i` in order one broadcast and eight
//! FMAs with the pass's column of weights. There is no horizontal reduction, which in the row
//! form cost more than the products for a 32-input layer, and every output is the in-order
//! sum of its products in one lane, then the bias.
//!
//! * Row-major (`W` as stored, PyTorch's `(out, in)`): [`DenseF32`], [`DenseF64`]. A layer in
//!   the column form gathers each column from the rows, for the packed kernel's bits.
//! * Packed ([`pack`]): per block of `R` rows, the panel `[v₀(row j) … v₀(row j+R−1),
//!   v₁(row j) …]` of their vectors interleaved, then their tails, each part starting on a
//!   64-byte line. A block streams from one address range, and with a 64-byte-aligned start
//!   no vector load straddles two cache lines: the kernel is bound by how fast the weights
//!   (253 KB for the paper's first layer) arrive from L2, and this layout makes that faster.
//!   In the column form, per pass, the columns one after the other (`8·L` weights each), from
//!   a line boundary.

use std::mem::size_of;

use faer::traits::pulp::{Simd, WithSimd};

/// Bytes per cache line; packed regions start on line boundaries.
pub(crate) const LINE_BYTES: usize = 64;

/// The row blocks of a layer with `out` outputs, in kernel order.
fn blocks(out: usize) -> impl Iterator<Item = usize> {
    let rest = out % 8;
    std::iter::repeat_n(8, out / 8)
        .chain((rest >= 4).then_some(4))
        .chain(std::iter::repeat_n(1, rest % 4))
}

/// Geometry of one packed layer: `n` inputs on vectors of `lanes` lanes, parts padded to
/// `line` elements.
#[derive(Clone, Copy)]
struct Packing {
    m: usize,
    t: usize,
    lanes: usize,
    line: usize,
}

impl Packing {
    fn new<T>(n: usize, lanes: usize) -> Self {
        let lanes = lanes.max(1);
        Packing {
            m: n / lanes,
            t: n % lanes,
            lanes,
            line: (LINE_BYTES / size_of::<T>()).max(1),
        }
    }

    fn padded(&self, len: usize) -> usize {
        len.div_ceil(self.line) * self.line
    }

    /// Panel and tail lengths (unpadded) of a block of `r` rows.
    fn parts(&self, r: usize) -> (usize, usize) {
        (self.m * r * self.lanes, r * self.t)
    }

    fn block_len(&self, r: usize) -> usize {
        let (p, t) = self.parts(r);
        self.padded(p) + self.padded(t)
    }
}

/// Outputs per pass of the column form: eight vectors.
const COLUMN_VECTORS: usize = 8;

/// The widest vector, in lanes, the column form runs on (AVX-512's sixteen `f32`).
const MAX_LANES: usize = 16;

/// Whether an `out`-output layer runs in the column form on vectors of `lanes` lanes: when
/// its outputs fill passes of [`COLUMN_VECTORS`] vectors exactly.
fn by_columns(out: usize, lanes: usize) -> bool {
    let pass = COLUMN_VECTORS * lanes;
    (2..=MAX_LANES).contains(&lanes) && out >= pass && out.is_multiple_of(pass)
}

/// Length of the packed form of an `out × n` layer for vectors of `lanes` lanes of `T`.
pub(crate) fn packed_len<T>(out: usize, n: usize, lanes: usize) -> usize {
    let p = Packing::new::<T>(n, lanes);
    if by_columns(out, lanes) {
        let pass = COLUMN_VECTORS * lanes;
        return (out / pass) * p.padded(n * pass);
    }
    blocks(out).map(|r| p.block_len(r)).sum()
}

/// Writes the packed form of the row-major `out × n` matrix `w` into `dst` (at least
/// [`packed_len`] long; padding is zeroed).
pub(crate) fn pack<T: Copy + Default>(w: &[T], out: usize, n: usize, lanes: usize, dst: &mut [T]) {
    let p = Packing::new::<T>(n, lanes);
    if by_columns(out, lanes) {
        let pass = COLUMN_VECTORS * lanes;
        let len = p.padded(n * pass);
        for (k, panel) in dst.chunks_exact_mut(len).take(out / pass).enumerate() {
            panel.fill(T::default());
            for (i, column) in panel.chunks_exact_mut(pass).take(n).enumerate() {
                for (o, c) in column.iter_mut().enumerate() {
                    *c = w[(k * pass + o) * n + i];
                }
            }
        }
        return;
    }
    let (l, m) = (p.lanes, p.m);
    let mut at = 0;
    let mut j = 0;
    for r in blocks(out) {
        let (panel_len, tail_len) = p.parts(r);
        let panel = &mut dst[at..at + p.padded(panel_len)];
        panel.fill(T::default());
        for i in 0..m {
            for k in 0..r {
                let src = &w[(j + k) * n + i * l..(j + k) * n + (i + 1) * l];
                panel[(i * r + k) * l..(i * r + k + 1) * l].copy_from_slice(src);
            }
        }
        at += p.padded(panel_len);
        let tails = &mut dst[at..at + p.padded(tail_len)];
        tails.fill(T::default());
        for k in 0..r {
            tails[k * p.t..(k + 1) * p.t].copy_from_slice(&w[(j + k) * n + m * l..(j + k + 1) * n]);
        }
        at += p.padded(tail_len);
        j += r;
    }
}

macro_rules! dense_kernels {
    ($t:ty, $rowmajor:ident, $packed:ident, $lanes:ident, $rows:ident, $prows:ident, $cols:ident, $col_step:ident, $col_store:ident, $vec:ident, $splat:ident, $fma:ident, $add:ident, $as_simd:ident, $as_mut_simd:ident, $reduce:ident) => {
        /// Column form on one pass of [`COLUMN_VECTORS`] vectors of outputs: `panel` holds,
        /// input by input, the pass's column of weights; every output is the in-order sum
        /// `Σ_i w_i x_i` in one vector lane, then the bias.
        #[inline(always)]
        fn $cols<S: Simd>(simd: S, panel: &[$t], x: &[$t], b: &[$t], y: &mut [$t]) {
            let (pv, _) = S::$as_simd(panel);
            let mut acc = [simd.$splat(0.0); COLUMN_VECTORS];
            for (column, &xi) in pv.chunks_exact(COLUMN_VECTORS).zip(x) {
                $col_step(simd, &mut acc, column, xi);
            }
            $col_store(simd, acc, b, y);
        }

        /// One input of the column form: `acc += column · x_i`.
        #[inline(always)]
        fn $col_step<S: Simd>(
            simd: S,
            acc: &mut [S::$vec; COLUMN_VECTORS],
            column: &[S::$vec],
            xi: $t,
        ) {
            let v = simd.$splat(xi);
            for (a, &u) in acc.iter_mut().zip(column) {
                *a = simd.$fma(u, v, *a);
            }
        }

        /// The end of a column-form pass: `y = acc + b`.
        #[inline(always)]
        fn $col_store<S: Simd>(simd: S, acc: [S::$vec; COLUMN_VECTORS], b: &[$t], y: &mut [$t]) {
            let (bv, _) = S::$as_simd(b);
            let (yv, _) = S::$as_mut_simd(y);
            for ((yk, a), &bk) in yv.iter_mut().zip(acc).zip(bv) {
                *yk = simd.$add(a, bk);
            }
        }

        /// Row-major kernel on `R` rows: `w` holds exactly `R` rows of `x.len()` entries.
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

        /// Packed kernel on `R` rows: `panel` is their interleaved vectors (`m·R` of them),
        /// `tails` their `R` scalar tails one after the other.
        #[inline(always)]
        fn $prows<S: Simd, const R: usize>(
            simd: S,
            panel: &[$t],
            tails: &[$t],
            x: &[$t],
            b: &[$t],
            y: &mut [$t],
        ) {
            let (xs, xt) = S::$as_simd(x);
            let (pv, _) = S::$as_simd(panel);
            let mut acc = [simd.$splat(0.0); R];
            for (c, &v) in pv.chunks_exact(R).zip(xs) {
                for (a, &u) in acc.iter_mut().zip(c) {
                    *a = simd.$fma(u, v, *a);
                }
            }
            let t = xt.len();
            for (k, ((yk, a), &bk)) in y.iter_mut().zip(acc).zip(b).enumerate() {
                let mut s = simd.$reduce(a);
                for (&u, &v) in tails[k * t..(k + 1) * t].iter().zip(xt) {
                    s += u * v;
                }
                *yk = s + bk;
            }
        }

        /// `y = W x + b` with `W` row-major (`y.len() × x.len()`); sizes checked by the caller.
        pub(crate) struct $rowmajor<'a> {
            pub(crate) w: &'a [$t],
            pub(crate) b: &'a [$t],
            pub(crate) x: &'a [$t],
            pub(crate) y: &'a mut [$t],
        }

        impl WithSimd for $rowmajor<'_> {
            type Output = ();
            #[inline(always)]
            fn with_simd<S: Simd>(self, simd: S) {
                let n = self.x.len();
                let lanes = size_of::<S::$vec>() / size_of::<$t>();
                if by_columns(self.y.len(), lanes) {
                    // The packed kernel's operations in its order, on each column of a pass
                    // gathered from the rows.
                    let pass = COLUMN_VECTORS * lanes;
                    let mut column = [0.0; COLUMN_VECTORS * MAX_LANES];
                    let column = &mut column[..pass];
                    for k in 0..self.y.len() / pass {
                        let mut acc = [simd.$splat(0.0); COLUMN_VECTORS];
                        for (i, &xi) in self.x.iter().enumerate() {
                            for (o, c) in column.iter_mut().enumerate() {
                                *c = self.w[(k * pass + o) * n + i];
                            }
                            $col_step(simd, &mut acc, S::$as_simd(column).0, xi);
                        }
                        let range = k * pass..(k + 1) * pass;
                        $col_store(simd, acc, &self.b[range.clone()], &mut self.y[range]);
                    }
                    return;
                }
                let mut j = 0;
                for r in blocks(self.y.len()) {
                    let (w, b) = (&self.w[j * n..(j + r) * n], &self.b[j..j + r]);
                    let y = &mut self.y[j..j + r];
                    match r {
                        8 => $rows::<S, 8>(simd, w, b, self.x, y),
                        4 => $rows::<S, 4>(simd, w, b, self.x, y),
                        _ => $rows::<S, 1>(simd, w, b, self.x, y),
                    }
                    j += r;
                }
            }
        }

        /// `y = W x + b` with `W` in the [`pack`] layout for `lanes` lanes; sizes checked by
        /// the caller. Returns `false` (and leaves `y`) if this instruction set's vectors
        /// are not `lanes` wide.
        pub(crate) struct $packed<'a> {
            pub(crate) lanes: usize,
            pub(crate) w: &'a [$t],
            pub(crate) b: &'a [$t],
            pub(crate) x: &'a [$t],
            pub(crate) y: &'a mut [$t],
        }

        impl WithSimd for $packed<'_> {
            type Output = bool;
            #[inline(always)]
            fn with_simd<S: Simd>(self, simd: S) -> bool {
                if size_of::<S::$vec>() / size_of::<$t>() != self.lanes {
                    return false;
                }
                let p = Packing::new::<$t>(self.x.len(), self.lanes);
                if by_columns(self.y.len(), self.lanes) {
                    let pass = COLUMN_VECTORS * self.lanes;
                    let len = p.padded(self.x.len() * pass);
                    for (k, panel) in self
                        .w
                        .chunks_exact(len)
                        .take(self.y.len() / pass)
                        .enumerate()
                    {
                        let range = k * pass..(k + 1) * pass;
                        $cols(
                            simd,
                            panel,
                            self.x,
                            &self.b[range.clone()],
                            &mut self.y[range],
                        );
                    }
                    return true;
                }
                let (mut at, mut j) = (0, 0);
                for r in blocks(self.y.len()) {
                    let (panel_len, tail_len) = p.parts(r);
                    let panel = &self.w[at..at + panel_len];
                    at += p.padded(panel_len);
                    let tails = &self.w[at..at + tail_len];
                    at += p.padded(tail_len);
                    let (b, y) = (&self.b[j..j + r], &mut self.y[j..j + r]);
                    match r {
                        8 => $prows::<S, 8>(simd, panel, tails, self.x, b, y),
                        4 => $prows::<S, 4>(simd, panel, tails, self.x, b, y),
                        _ => $prows::<S, 1>(simd, panel, tails, self.x, b, y),
                    }
                    j += r;
                }
                true
            }
        }

        /// Lanes per vector of this type on the dispatched instruction set.
        pub(crate) struct $lanes;

        impl WithSimd for $lanes {
            type Output = usize;
            #[inline(always)]
            fn with_simd<S: Simd>(self, _simd: S) -> usize {
                size_of::<S::$vec>() / size_of::<$t>()
            }
        }
    };
}

dense_kernels!(
    f32,
    DenseF32,
    DensePackedF32,
    LanesF32,
    rows_f32,
    packed_rows_f32,
    columns_f32,
    column_step_f32,
    column_store_f32,
    f32s,
    splat_f32s,
    mul_add_e_f32s,
    add_f32s,
    as_simd_f32s,
    as_mut_simd_f32s,
    reduce_sum_f32s
);
dense_kernels!(
    f64,
    DenseF64,
    DensePackedF64,
    LanesF64,
    rows_f64,
    packed_rows_f64,
    columns_f64,
    column_step_f64,
    column_store_f64,
    f64s,
    splat_f64s,
    mul_add_e_f64s,
    add_f64s,
    as_simd_f64s,
    as_mut_simd_f64s,
    reduce_sum_f64s
);
