//! Random extreme states: vectors of `f64` around a nominal state, with magnitudes from
//! 1e-300 to 1e300 and NaN, infinities, signed zeros and subnormals sprinkled, stored as
//! little-endian bytes so that a failing state is a file like any other input.

use rand::RngExt;
use rand_chacha::ChaCha8Rng;

/// Values that break arithmetic: NaN, the infinities, signed zeros, subnormals, the extremes.
pub const SPECIAL_VALUES: [f64; 11] = [
    f64::NAN,
    f64::INFINITY,
    f64::NEG_INFINITY,
    0.0,
    -0.0,
    5e-324,
    1e-320,
    f64::MIN_POSITIVE,
    f64::MAX,
    f64::MIN,
    9.223_372_036_854_776e18,
];

/// The `f64` values of `bytes`, read 8 bytes at a time (little endian); `n` values, zeros after
/// the end of the input.
pub fn decode(bytes: &[u8], n: usize) -> Vec<f64> {
    let mut values = vec![0.0; n];
    for (v, chunk) in values.iter_mut().zip(bytes.chunks(8)) {
        let mut word = [0u8; 8];
        word[..chunk.len()].copy_from_slice(chunk);
        *v = f64::from_le_bytes(word);
    }
    values
}

/// The bytes [`decode`] reads back as `values`.
pub fn encode(values: &[f64]) -> Vec<u8> {
    values.iter().flat_map(|v| v.to_le_bytes()).collect()
}

/// A magnitude `10^u`, `u` uniform in [-300, 300], with a random sign.
fn extreme(rng: &mut ChaCha8Rng) -> f64 {
    let magnitude = 10f64.powf(rng.random_range(-300.0..=300.0));
    if rng.random_bool(0.5) {
        magnitude
    } else {
        -magnitude
    }
}

fn special(rng: &mut ChaCha8Rng) -> f64 {
    SPECIAL_VALUES[rng.random_range(0..SPECIAL_VALUES.len())]
}

/// One value of the mixture: extreme, special, moderate or nominal.
fn any_value(nominal: f64, rng: &mut ChaCha8Rng) -> f64 {
    match rng.random_range(0..10) {
        0..=2 => extreme(rng),
        3 => special(rng),
        4..=6 => rng.random_range(-10.0..10.0),
        _ => nominal + rng.random_range(-0.1..0.1),
    }
}

/// A random state around `nominal` (the length of the result), in one of four modes:
/// nominal with a few entries replaced by extreme or special values; every entry drawn from a
/// mixture; the nominal state scaled by one extreme factor; or nominal with small noise.
pub fn random_state(nominal: &[f64], rng: &mut ChaCha8Rng) -> Vec<f64> {
    let mut x = nominal.to_vec();
    match rng.random_range(0..4) {
        0 => {
            for _ in 0..rng.random_range(1..=3) {
                let i = rng.random_range(0..x.len().max(1));
                if let Some(v) = x.get_mut(i) {
                    *v = if rng.random_bool(0.7) {
                        extreme(rng)
                    } else {
                        special(rng)
                    };
                }
            }
        }
        1 => {
            for (v, &n) in x.iter_mut().zip(nominal) {
                *v = any_value(n, rng);
            }
        }
        2 => {
            let s = extreme(rng);
            for v in &mut x {
                *v *= s;
            }
        }
        _ => {
            let scale = 10f64.powi(rng.random_range(-6..=1));
            for v in &mut x {
                *v += scale * rng.random_range(-1.0..1.0);
            }
        }
    }
    x
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;

    #[test]
    fn decode_reads_back_encode_and_pads_with_zeros() {
        let x = [1.5, -0.0, f64::MAX, 3e-310];
        let bytes = encode(&x);
        assert_eq!(decode(&bytes, 4), x.to_vec());
        let padded = decode(&bytes[..12], 3);
        assert_eq!(padded[0], 1.5);
        assert_eq!(padded[2], 0.0);
    }

    #[test]
    fn random_states_reach_both_extremes_and_non_finite_values() {
        let mut rng = ChaCha8Rng::seed_from_u64(1);
        let (mut huge, mut tiny, mut nan) = (false, false, false);
        for _ in 0..2000 {
            for v in random_state(&[0.1; 19], &mut rng) {
                huge |= v.abs() > 1e250;
                tiny |= v != 0.0 && v.abs() < 1e-250;
                nan |= !v.is_finite();
            }
        }
        assert!(huge && tiny && nan);
    }
}
