//! The entry checks of the algorithms, on the shared checks of
//! [`centroidal_dynamics::validate`].

use centroidal_dynamics::validate::{check_dimension, check_finite};

use crate::error::ModelError;
use crate::model::{JointKind, Model};
use crate::spatial::Placement;

/// Checks an input vector: `expected` entries, every one finite.
pub(crate) fn check_vector(what: &str, x: &[f64], expected: usize) -> Result<(), ModelError> {
    check_dimension(what, expected, x.len())?;
    check_finite(what, x)?;
    Ok(())
}

/// Checks a configuration: size, finiteness, and a usable base quaternion.
pub(crate) fn check_configuration(model: &Model, q: &[f64]) -> Result<(), ModelError> {
    check_vector("q", q, model.nq)?;
    for joint in &model.joints {
        if joint.kind == JointKind::FreeFlyer {
            let quat = &q[joint.idx_q + 3..joint.idx_q + 7];
            let norm = quat.iter().map(|x| x * x).sum::<f64>().sqrt();
            // A norm that overflows (components near 1e154 and above) cannot be normalised.
            if !(norm >= 1e-6 && norm.is_finite()) {
                return Err(ModelError::DegenerateQuaternion { norm });
            }
        }
    }
    Ok(())
}

/// The exponent bits of an `f64`: all ones for an infinity or a NaN.
const EXPONENT: u64 = 0x7ff0_0000_0000_0000;

/// The biased exponent of [`crate::limits::MAX_POSITION`] (2¹⁰¹⁹): positions at or above it are refused.
const POSITION_EXPONENT: u64 = 1023 + 1019;

/// A word whose top bit is set iff the biased exponent of `v` is at least `biased` (1 ≤ biased
/// ≤ 2047): `(bits & EXPONENT) + (2048 − biased)·2⁵²` carries into bit 63 exactly then. Integer
/// operations only, so an OR over many values vectorises.
#[inline(always)]
fn exponent_at_least(v: f64, biased: u64) -> u64 {
    (v.to_bits() & EXPONENT) + ((2048 - biased) << 52)
}

/// A word whose top bit is set iff `v` is not finite (its exponent is all ones).
#[inline(always)]
fn non_finite_bit(v: f64) -> u64 {
    exponent_at_least(v, 2047)
}

/// Whether every value is finite: a branch-free OR reduction in four lanes, which the compiler
/// maps to vector instructions.
#[inline]
pub(crate) fn all_finite(x: &[f64]) -> bool {
    let (chunks, rest) = x.as_chunks::<4>();
    let mut lanes = [0_u64; 4];
    for chunk in chunks {
        for (lane, &v) in lanes.iter_mut().zip(chunk) {
            *lane |= non_finite_bit(v);
        }
    }
    let tail = rest.iter().fold(0, |acc, &v| acc | non_finite_bit(v));
    (lanes[0] | lanes[1] | lanes[2] | lanes[3] | tail) >> 63 == 0
}

/// Whether every coordinate of a position is below [`crate::limits::MAX_POSITION`] in magnitude (so finite).
#[inline(always)]
pub(crate) fn position_in_range(t: &nalgebra::Vector3<f64>) -> bool {
    let e = POSITION_EXPONENT;
    (exponent_at_least(t.x, e) | exponent_at_least(t.y, e) | exponent_at_least(t.z, e)) >> 63 == 0
}

/// Checks a result computed from finite input: every entry finite, or
/// [`ModelError::NonFiniteResult`] naming the result and its first non-finite entry.
#[inline]
pub(crate) fn check_result(what: &str, x: &[f64]) -> Result<(), ModelError> {
    if all_finite(x) {
        return Ok(());
    }
    Err(ModelError::NonFiniteResult {
        what: what.to_owned(),
        index: x.iter().position(|v| !v.is_finite()).unwrap_or(0),
    })
}

/// Checks the placements computed by a kinematic pass: every translation within
/// [`crate::limits::MAX_POSITION`] (the rotations need no check: products of rotation matrices built from
/// finite angles and normalised quaternions are bounded), or
/// [`ModelError::NonFiniteResult`] with the index of the first placement out of range.
pub(crate) fn check_placements(what: &str, placements: &[Placement]) -> Result<(), ModelError> {
    let in_range = |p: &Placement| position_in_range(&p.translation);
    if placements.iter().fold(true, |ok, p| ok & in_range(p)) {
        return Ok(());
    }
    Err(ModelError::NonFiniteResult {
        what: what.to_owned(),
        index: placements.iter().position(|p| !in_range(p)).unwrap_or(0),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::limits::MAX_POSITION;

    #[test]
    fn the_position_limit_is_two_to_the_1019() {
        assert_eq!(MAX_POSITION, 2.0_f64.powi(1019));
        let below = nalgebra::Vector3::new(0.0, -MAX_POSITION * (1.0 - f64::EPSILON), 1.0);
        assert!(position_in_range(&below));
        for bad in [MAX_POSITION, -MAX_POSITION, f64::INFINITY, f64::NAN] {
            assert!(!position_in_range(&nalgebra::Vector3::new(1.0, bad, 0.0)));
        }
    }

    #[test]
    fn all_finite_finds_any_non_finite_entry() {
        for n in 0..11 {
            let mut x = vec![1e308; n];
            assert!(all_finite(&x));
            for i in 0..n {
                for bad in [f64::INFINITY, f64::NEG_INFINITY, f64::NAN] {
                    x[i] = bad;
                    assert!(!all_finite(&x));
                    x[i] = -f64::MAX;
                }
            }
        }
    }
}
