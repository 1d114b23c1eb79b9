//! Standard normal variates for the training noise, by the ziggurat method of Marsaglia &
//! Tsang ("The Ziggurat Method for Generating Random Variables", J. Stat. Softw. 5(8), 2000)
//! with 128 layers, from 32-bit words of a ChaCha8 stream drawn in blocks.
//!
//! The normal density `f(x) = exp(−x²/2)` (unnormalised) is covered by 127 rectangles of
//! equal area `V` stacked on a base strip of the same area (rectangle plus the tail beyond
//! `R`). A word gives the layer `i` (its low 7 bits) and a signed 25-bit integer `j` (the
//! other bits; Doornik, "An Improved Ziggurat Method", 2005, showed that sharing these bits
//! correlates the variates): `x = j·w_i` is accepted at once when it lies under the layer
//! above (`|j| < k_i`, about 99 % of draws), otherwise the wedge or the tail is sampled
//! exactly. Cost: one 32-bit word per variate in the common case, against 64 bits and a longer
//! path for `rand_distr::StandardNormal`.

use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

const LAYERS: usize = 128;
/// Right edge of the bottom rectangle, where the tail starts.
const R: f64 = 3.442619855899;
/// Area of every layer (rectangle, or the base strip with its tail), for `f(x) = exp(−x²/2)`.
const V: f64 = 9.91256303526217e-3;
/// `j` ranges over `[−2²⁴, 2²⁴)`.
const SCALE: f64 = 16_777_216.0;
/// Words drawn from the stream at a time.
const BLOCK: usize = 1024;

/// A stream of standard normal variates, seeded and deterministic.
#[derive(Clone, Debug)]
pub(crate) struct NormalSampler {
    rng: ChaCha8Rng,
    words: Vec<u32>,
    next: usize,
    /// `|j| < k[i]` accepts `x = j·w[i]` without further test.
    k: [i32; LAYERS],
    w: [f64; LAYERS],
    /// `f` at the right edge of each layer (`f[0] = f(0) = 1` serves the top layer's wedge).
    f: [f64; LAYERS],
    /// Draws of the current block that need the wedge or tail step: (output index, word).
    rejected: Vec<(usize, u32)>,
}

impl NormalSampler {
    /// A sampler drawing from a ChaCha8 stream seeded with `seed`.
    pub(crate) fn new(seed: u64) -> Self {
        let mut k = [0i32; LAYERS];
        let mut w = [0.0; LAYERS];
        let mut f = [0.0; LAYERS];
        // Marsaglia & Tsang's table set-up, edges from the bottom layer (x = R) upwards.
        let mut x = R;
        let mut x_below = x;
        let q = V / (-0.5 * x * x).exp();
        k[0] = (x / q * SCALE) as i32;
        w[0] = q / SCALE;
        w[LAYERS - 1] = x / SCALE;
        f[0] = 1.0;
        f[LAYERS - 1] = (-0.5 * x * x).exp();
        for i in (1..LAYERS - 1).rev() {
            x = (-2.0 * (V / x + (-0.5 * x * x).exp()).ln()).sqrt();
            k[i + 1] = (x / x_below * SCALE) as i32;
            x_below = x;
            f[i] = (-0.5 * x * x).exp();
            w[i] = x / SCALE;
        }
        NormalSampler {
            rng: ChaCha8Rng::seed_from_u64(seed),
            words: vec![0; BLOCK],
            next: BLOCK,
            k,
            w,
            f,
            rejected: Vec::with_capacity(BLOCK),
        }
    }

    fn word(&mut self) -> u32 {
        if self.next == self.words.len() {
            self.rng.fill(&mut self.words[..]);
            self.next = 0;
        }
        let u = self.words.get(self.next).copied().unwrap_or_default();
        self.next += 1;
        u
    }

    /// A uniform variate in `(0, 1)`, 24 bits.
    fn uniform(&mut self) -> f64 {
        (f64::from(self.word() >> 8) + 0.5) / SCALE
    }

    /// The next standard normal variate.
    #[cfg(test)]
    fn sample(&mut self) -> f64 {
        let mut x = [0.0];
        self.fill(&mut x);
        x[0]
    }

    /// Fills `out` with standard normal variates. Words are taken block by block: one pass
    /// over a block accepts the ~99 % of draws that fall inside their layer's rectangle, then
    /// the others go through the wedge or tail step, which draws further words. The stream
    /// is therefore a function of the seed and of the lengths of the successive `fill`s.
    pub(crate) fn fill(&mut self, out: &mut [f64]) {
        let mut pos = 0;
        while pos < out.len() {
            if self.next == self.words.len() {
                self.rng.fill(&mut self.words[..]);
                self.next = 0;
            }
            let take = (self.words.len() - self.next).min(out.len() - pos);
            let chunk = &mut out[pos..pos + take];
            let NormalSampler {
                words,
                next,
                k,
                w,
                rejected,
                ..
            } = self;
            rejected.clear();
            for (q, (o, &u)) in chunk.iter_mut().zip(&words[*next..]).enumerate() {
                let (i, j) = layer_and_value(u);
                if j.abs() < k[i] {
                    *o = f64::from(j) * w[i];
                } else {
                    rejected.push((q, u));
                }
            }
            *next += take;
            for r in 0..self.rejected.len() {
                let (q, u) = self.rejected[r];
                let (i, j) = layer_and_value(u);
                chunk[q] = self.wedge_or_tail(i, j);
            }
            pos += take;
        }
    }

    /// The rejection steps of Marsaglia & Tsang's `nfix`.
    fn wedge_or_tail(&mut self, mut i: usize, mut j: i32) -> f64 {
        loop {
            let x = f64::from(j) * self.w[i];
            if i == 0 {
                // Tail beyond R (Marsaglia 1964): x = −ln(U₁)/R, accepted when −2 ln U₂ > x².
                loop {
                    let x = -self.uniform().ln() / R;
                    let y = -self.uniform().ln();
                    if y + y >= x * x {
                        return if j > 0 { R + x } else { -R - x };
                    }
                }
            }
            if self.f[i] + self.uniform() * (self.f[i - 1] - self.f[i]) < (-0.5 * x * x).exp() {
                return x;
            }
            (i, j) = layer_and_value(self.word());
            if j.abs() < self.k[i] {
                return f64::from(j) * self.w[i];
            }
        }
    }
}

/// The layer (low 7 bits) and the signed 25-bit value (the other bits) of a word.
#[inline(always)]
fn layer_and_value(u: u32) -> (usize, i32) {
    ((u as usize) % LAYERS, (u as i32) >> 7)
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

    use super::*;

    /// Φ(x) through erfc (Numerical Recipes' Chebyshev fit, |error| < 1.2e-7).
    fn normal_cdf(x: f64) -> f64 {
        let z = x.abs() / std::f64::consts::SQRT_2;
        let t = 1.0 / (1.0 + 0.5 * z);
        let erfc = t
            * (-z * z - 1.26551223
                + t * (1.00002368
                    + t * (0.37409196
                        + t * (0.09678418
                            + t * (-0.18628806
                                + t * (0.27886807
                                    + t * (-1.13520398
                                        + t * (1.48851587
                                            + t * (-0.82215223 + t * 0.17087277)))))))))
                .exp();
        if x >= 0.0 {
            1.0 - 0.5 * erfc
        } else {
            0.5 * erfc
        }
    }

    /// The layers tile the density: the top layer's edge follows from the recursion, and the
    /// k and w tables are consistent (k ≈ ratio of consecutive edges).
    #[test]
    fn tables_close_the_ziggurat() {
        let s = NormalSampler::new(0);
        let x1 = s.w[1] * SCALE;
        // The top layer is a rectangle of area V under f from 0 to x₁ plus its wedge.
        assert!((x1 * (1.0 - s.f[1]) - V).abs() < 1e-9, "x1 {x1}");
        for i in 2..LAYERS {
            let ratio = s.w[i - 1] / s.w[i];
            assert!((f64::from(s.k[i]) / SCALE - ratio).abs() < 1e-6);
        }
    }

    /// Kolmogorov–Smirnov distance to Φ over 10⁶ variates, moments, and tail mass.
    #[test]
    fn variates_are_standard_normal() {
        let mut s = NormalSampler::new(7);
        let n = 1_000_000;
        let mut x: Vec<f64> = (0..n).map(|_| s.sample()).collect();
        let mean = x.iter().sum::<f64>() / n as f64;
        let var = x.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / n as f64;
        let kurt = x.iter().map(|v| (v - mean).powi(4)).sum::<f64>() / (n as f64 * var * var);
        let beyond = |t: f64| x.iter().filter(|v| v.abs() > t).count() as f64 / n as f64;
        let (t3, t4) = (beyond(3.0), beyond(R + 0.2));
        x.sort_by(f64::total_cmp);
        let mut d: f64 = 0.0;
        for (i, &v) in x.iter().enumerate() {
            let c = normal_cdf(v);
            d = d.max((c - i as f64 / n as f64).abs());
            d = d.max(((i + 1) as f64 / n as f64 - c).abs());
        }
        println!("mean {mean:.2e} var {var:.5} kurtosis {kurt:.4} P(|x|>3) {t3:.2e} KS {d:.2e}");
        assert!(mean.abs() < 5e-3, "mean {mean}");
        assert!((var - 1.0).abs() < 5e-3, "variance {var}");
        assert!((kurt - 3.0).abs() < 3e-2, "kurtosis {kurt}");
        // P(|x| > 3) = 2.6998e-3; P(|x| > 3.6426) = 2.70e-4 (the tail method's range).
        assert!((t3 - 2.6998e-3).abs() < 2e-4, "P(|x| > 3) = {t3}");
        assert!((t4 - 2.70e-4).abs() < 6e-5, "P(|x| > R + 0.2) = {t4}");
        // 1.63/√n is the 1 % critical value.
        assert!(d < 1.63 / (n as f64).sqrt(), "KS distance {d}");
    }

    /// The tail beyond R, sampled separately: its mass 2Q(R) = 5.761e-4 and the mean excess
    /// E[|x| − R | |x| > R] = φ(R)/Q(R) − R = 0.2547, over 10⁷ variates (≈ 5 800 in the tail).
    #[test]
    fn tail_beyond_r_is_the_normal_tail() {
        let mut s = NormalSampler::new(11);
        let n = 10_000_000;
        let (mut count, mut excess) = (0usize, 0.0);
        for _ in 0..n {
            let a = s.sample().abs();
            if a > R {
                count += 1;
                excess += a - R;
            }
        }
        let mass = count as f64 / n as f64;
        let mean_excess = excess / count.max(1) as f64;
        println!("tail mass {mass:.4e}, mean excess {mean_excess:.4}");
        assert!((mass - 5.761e-4).abs() < 3e-5, "tail mass {mass}");
        assert!(
            (mean_excess - 0.2547).abs() < 0.012,
            "mean excess {mean_excess}"
        );
    }

    #[test]
    fn same_seed_same_stream() {
        let (mut a, mut b, mut c) = (
            NormalSampler::new(3),
            NormalSampler::new(3),
            NormalSampler::new(4),
        );
        let va: Vec<u64> = (0..5000).map(|_| a.sample().to_bits()).collect();
        let vb: Vec<u64> = (0..5000).map(|_| b.sample().to_bits()).collect();
        let vc: Vec<u64> = (0..5000).map(|_| c.sample().to_bits()).collect();
        assert_eq!(va, vb);
        assert_ne!(va, vc);
    }
}
