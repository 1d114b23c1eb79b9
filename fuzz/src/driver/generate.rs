//! The deterministic generation of a target's inputs.

use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

use crate::mutate::{Nesting, mutate_bytes, mutate_text};
use crate::states::{encode, random_state};
use crate::targets::InputKind;

/// A random generator for input `index` of a run with `seed` (SplitMix64 of the pair).
fn rng_for(seed: u64, index: u64) -> ChaCha8Rng {
    let mut z = seed ^ index.wrapping_mul(0x9e37_79b9_7f4a_7c15);
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    ChaCha8Rng::seed_from_u64(z ^ (z >> 31))
}

/// Input `index` of a target: the pool's inputs first, verbatim; then mutations of a pool
/// input (text: token-aware; binary: byte-level or, on their text headers, token-aware), or
/// for states mostly fresh random states around the nominal one.
pub fn generate(kind: &InputKind, pool: &[Vec<u8>], seed: u64, index: u64) -> Vec<u8> {
    if let Some(input) = usize::try_from(index).ok().and_then(|i| pool.get(i)) {
        return input.clone();
    }
    let mut rng = rng_for(seed, index);
    let pick = |rng: &mut ChaCha8Rng| {
        if pool.is_empty() {
            Vec::new()
        } else {
            pool[rng.random_range(0..pool.len())].clone()
        }
    };
    match kind {
        InputKind::Text(nesting) => {
            let mut input = pick(&mut rng);
            mutate_text(&mut input, pool, *nesting, &mut rng);
            input
        }
        InputKind::Binary => {
            let mut input = pick(&mut rng);
            if rng.random_bool(0.5) {
                mutate_bytes(&mut input, pool, &mut rng);
            } else {
                mutate_text(&mut input, pool, Nesting::Array, &mut rng);
            }
            input
        }
        InputKind::State(nominal) => {
            if pool.is_empty() || rng.random_bool(0.8) {
                encode(&random_state(nominal, &mut rng))
            } else {
                let mut input = pick(&mut rng);
                mutate_bytes(&mut input, pool, &mut rng);
                input
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn inputs_are_a_function_of_seed_and_index() {
        let pool = vec![b"a = 1.0\nb = [2, 3]\n".to_vec()];
        let kind = InputKind::Text(Nesting::Array);
        assert_eq!(generate(&kind, &pool, 5, 0), pool[0]);
        assert_eq!(generate(&kind, &pool, 5, 9), generate(&kind, &pool, 5, 9));
        assert_ne!(generate(&kind, &pool, 5, 9), generate(&kind, &pool, 6, 9));
        let state = InputKind::State(vec![0.0; 4]);
        assert_eq!(generate(&state, &[], 1, 3).len(), 32);
    }
}
