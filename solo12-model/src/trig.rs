//! `sin` and `cos` of several angles together, for the joint transforms of every pass.
//!
//! Joint angles are small (a few radians), so the general-purpose `f64::sin_cos`, which handles
//! any magnitude, spends most of its time on argument reduction it does not need (the crate README's speed
//! table gives the instruction counts of both). This version
//! reduces the angle by multiples of π/2 with a two-part Cody–Waite constant and evaluates the
//! classic fdlibm kernels (minimax polynomials on [−π/4, π/4]); it is accurate to about one ulp for
//! `|x| ≤ 2²⁰` and falls back to the standard library beyond that (and for non-finite input).

// The kernel coefficients are written as fdlibm publishes them.
#![allow(clippy::excessive_precision)]

/// π/2 split into a high part with trailing zero bits and the remainder.
const PIO2_HI: f64 = 1.570_796_326_734_125_6;
const PIO2_LO: f64 = 6.077_100_506_506_192e-11;
const TWO_OVER_PI: f64 = std::f64::consts::FRAC_2_PI;

const S1: f64 = -1.666_666_666_666_663_2e-1;
const S2: f64 = 8.333_333_333_322_49e-3;
const S3: f64 = -1.984_126_982_985_795e-4;
const S4: f64 = 2.755_731_370_707_006_8e-6;
const S5: f64 = -2.505_076_025_340_686_3e-8;
const S6: f64 = 1.589_690_995_211_55e-10;

const C1: f64 = 4.166_666_666_666_660_2e-2;
const C2: f64 = -1.388_888_888_887_411e-3;
const C3: f64 = 2.480_158_728_947_673e-5;
const C4: f64 = -2.755_731_435_139_066_3e-7;
const C5: f64 = 2.087_572_321_298_175e-9;
const C6: f64 = -1.135_964_755_778_819_5e-11;

#[inline(always)]
fn kernel_sin(x: f64, y: f64) -> f64 {
    let z = x * x;
    let v = z * x;
    let r = S2 + z * (S3 + z * (S4 + z * (S5 + z * S6)));
    x - ((z * (0.5 * y - v * r) - y) - v * S1)
}

#[inline(always)]
fn kernel_cos(x: f64, y: f64) -> f64 {
    let z = x * x;
    let r = z * (C1 + z * (C2 + z * (C3 + z * (C4 + z * (C5 + z * C6)))));
    let hz = 0.5 * z;
    let w = 1.0 - hz;
    w + (((1.0 - w) - hz) + (z * r - x * y))
}

/// `1.5 · 2⁵²`: adding it rounds an `f64` of magnitude below 2⁵¹ to an integer, which then sits
/// in the low bits of the sum's mantissa.
const ROUND_MAGIC: f64 = 6_755_399_441_055_744.0;

/// `(sin x, cos x)` of `N` angles at once: lane by lane, without a
/// branch (the quadrant is read from the rounded multiple's bits, and applied by swapping and
/// flipping sign bits), so that the lanes' long polynomial chains run side by side. The passes
/// call it for all joint angles of the leg pairs before they walk the tree.
#[inline]
pub(crate) fn sin_cos_lanes<const N: usize>(x: [f64; N]) -> ([f64; N], [f64; N]) {
    let mut sin = [0.0; N];
    let mut cos = [0.0; N];
    for l in 0..N {
        let t = x[l] * TWO_OVER_PI + ROUND_MAGIC;
        let quadrant = t.to_bits();
        let n = t - ROUND_MAGIC;
        let r = x[l] - n * PIO2_HI;
        let w = n * PIO2_LO;
        let hi = r - w;
        let lo = (r - hi) - w;
        let (s, c) = (kernel_sin(hi, lo), kernel_cos(hi, lo));
        // Quadrant k: sin x = (s, c, −s, −c)[k], cos x = (c, −s, −c, s)[k].
        let swap = 0u64.wrapping_sub(quadrant & 1);
        let (sb, cb) = (s.to_bits(), c.to_bits());
        let first = (sb & !swap) | (cb & swap);
        let second = (cb & !swap) | (sb & swap);
        sin[l] = f64::from_bits(first ^ ((quadrant & 2) << 62));
        cos[l] = f64::from_bits(second ^ (((quadrant + 1) & 2) << 62));
    }
    for l in 0..N {
        if x[l].is_nan() || x[l].abs() > 1_048_576.0 {
            (sin[l], cos[l]) = x[l].sin_cos();
        }
    }
    (sin, cos)
}

#[cfg(test)]
mod tests {
    use super::sin_cos_lanes;

    #[test]
    fn lanes_agree_with_the_standard_library() {
        // Twelve lanes, as the passes use them, each on its own sweep.
        let mut worst: f64 = 0.0;
        let mut x = -40.0;
        while x <= 40.0 {
            let angles: [f64; 12] =
                std::array::from_fn(|l| x * (1.0 - 0.17 * l as f64) + 0.01 * l as f64);
            let (s, c) = sin_cos_lanes(angles);
            for (l, a) in angles.into_iter().enumerate() {
                let (s0, c0) = a.sin_cos();
                worst = worst.max((s[l] - s0).abs()).max((c[l] - c0).abs());
            }
            x += 0.000_731;
        }
        assert!(worst <= 4.0 * f64::EPSILON, "worst difference {worst:e}");
        let close =
            |u: f64, v: f64| (u - v).abs() <= 4.0 * f64::EPSILON || (u.is_nan() && v.is_nan());
        for a in [
            0.0,
            -0.0,
            std::f64::consts::FRAC_PI_4,
            1e7,
            f64::NAN,
            f64::INFINITY,
        ] {
            let (s, c) = sin_cos_lanes([0.3, a]);
            let (s0, c0) = a.sin_cos();
            assert!(close(s[1], s0) && close(c[1], c0), "{a}");
        }
        assert_eq!(sin_cos_lanes([-0.0]).0[0].to_bits(), (-0.0f64).to_bits());
    }
}
