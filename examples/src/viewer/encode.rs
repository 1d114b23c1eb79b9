//! The page's compact binary form: channels quantized to 16 bits, delta-coded, deflated and
//! written as base64 text that a `<script>` tag can carry.
//!
//! A channel of `n` samples `x_i` with finite range `[lo, hi]` is stored as
//! `u_i = round((x_i − lo) / step)` with `step = (hi − lo) / 65535`, so that
//! `|x_i − (lo + step·u_i)| ≤ step / 2`. The stream holds `d_i = u_i − u_{i−1} (mod 2¹⁶)`,
//! little-endian, channel after channel: smooth motions have small steps, which deflate
//! compresses well. The page inverts it with `DecompressionStream("deflate-raw")` and a running
//! sum.

use serde::Serialize;

/// Largest quantization level.
const LEVELS: f64 = 65535.0;

/// Channels of equal length, packed: `x = lo[k] + step[k]·u` for channel `k`.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct PackedChannels {
    /// Samples per channel.
    pub frames: usize,
    /// Per channel, its smallest finite value.
    pub lo: Vec<f64>,
    /// Per channel, its quantization step (0 for a constant channel).
    pub step: Vec<f64>,
    /// The deflated, delta-coded levels, base64.
    pub data: String,
}

/// Packs `channels` (each of `frames` samples; a non-finite sample is stored as `lo`).
pub fn pack_channels(channels: &[Vec<f64>], frames: usize) -> PackedChannels {
    let mut lo = Vec::with_capacity(channels.len());
    let mut step = Vec::with_capacity(channels.len());
    let mut bytes = Vec::with_capacity(2 * frames * channels.len());
    for channel in channels {
        let (min, max) = finite_range(channel);
        let s = if max > min { (max - min) / LEVELS } else { 0.0 };
        let mut previous = 0u16;
        for i in 0..frames {
            let x = channel.get(i).or(channel.last()).copied().unwrap_or(min);
            let level = if s > 0.0 && x.is_finite() {
                ((x - min) / s).round().clamp(0.0, LEVELS) as u16
            } else {
                0
            };
            bytes.extend_from_slice(&level.wrapping_sub(previous).to_le_bytes());
            previous = level;
        }
        lo.push(min);
        step.push(s);
    }
    PackedChannels {
        frames,
        lo,
        step,
        data: deflate_base64(&bytes),
    }
}

/// Raw deflate of `bytes`, as base64.
pub fn deflate_base64(bytes: &[u8]) -> String {
    base64(&miniz_oxide::deflate::compress_to_vec(bytes, 9))
}

/// The smallest and largest finite values (0, 0 for none).
fn finite_range(values: &[f64]) -> (f64, f64) {
    let mut range: Option<(f64, f64)> = None;
    for &x in values.iter().filter(|x| x.is_finite()) {
        range = Some(range.map_or((x, x), |(a, b)| (a.min(x), b.max(x))));
    }
    range.unwrap_or((0.0, 0.0))
}

/// Standard base64 (RFC 4648 §4) with padding.
pub fn base64(bytes: &[u8]) -> String {
    const ALPHABET: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    let mut out = String::with_capacity(bytes.len().div_ceil(3) * 4);
    for chunk in bytes.chunks(3) {
        let b = [
            chunk[0],
            chunk.get(1).copied().unwrap_or(0),
            chunk.get(2).copied().unwrap_or(0),
        ];
        let n = (u32::from(b[0]) << 16) | (u32::from(b[1]) << 8) | u32::from(b[2]);
        for k in 0..4 {
            if k <= chunk.len() {
                out.push(char::from(ALPHABET[((n >> (18 - 6 * k)) & 63) as usize]));
            } else {
                out.push('=');
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]
    use super::*;

    /// Inverse of [`base64`], for the tests.
    fn unbase64(text: &str) -> Vec<u8> {
        let value = |c: u8| match c {
            b'A'..=b'Z' => c - b'A',
            b'a'..=b'z' => c - b'a' + 26,
            b'0'..=b'9' => c - b'0' + 52,
            b'+' => 62,
            _ => 63,
        };
        let mut out = Vec::new();
        for chunk in text.as_bytes().chunks(4) {
            let pad = chunk.iter().filter(|&&c| c == b'=').count();
            let n = chunk
                .iter()
                .map(|&c| if c == b'=' { 0 } else { u32::from(value(c)) })
                .fold(0u32, |n, v| (n << 6) | v);
            let b = [(n >> 16) as u8, (n >> 8) as u8, n as u8];
            out.extend_from_slice(&b[..3 - pad]);
        }
        out
    }

    fn unpack(p: &PackedChannels) -> Vec<Vec<f64>> {
        let bytes = miniz_oxide::inflate::decompress_to_vec(&unbase64(&p.data)).unwrap();
        let levels: Vec<u16> = bytes
            .chunks(2)
            .map(|b| u16::from_le_bytes([b[0], b[1]]))
            .collect();
        levels
            .chunks(p.frames)
            .enumerate()
            .map(|(k, deltas)| {
                let mut u = 0u16;
                deltas
                    .iter()
                    .map(|d| {
                        u = u.wrapping_add(*d);
                        p.lo[k] + p.step[k] * f64::from(u)
                    })
                    .collect()
            })
            .collect()
    }

    #[test]
    fn base64_matches_rfc4648_vectors() {
        for (plain, coded) in [
            ("", ""),
            ("f", "Zg=="),
            ("fo", "Zm8="),
            ("foo", "Zm9v"),
            ("foob", "Zm9vYg=="),
            ("fooba", "Zm9vYmE="),
            ("foobar", "Zm9vYmFy"),
        ] {
            assert_eq!(base64(plain.as_bytes()), coded);
            assert_eq!(unbase64(coded), plain.as_bytes());
        }
    }

    #[test]
    fn channels_round_trip_within_half_a_step() {
        let n = 500;
        let wave: Vec<f64> = (0..n).map(|i| (i as f64 * 0.05).sin() * 3.0).collect();
        let ramp: Vec<f64> = (0..n).map(|i| -2.0 + 0.02 * i as f64).collect();
        let constant = vec![0.25; n];
        let short = vec![1.0, 2.0];
        let channels = vec![wave, ramp, constant, short];
        let packed = pack_channels(&channels, n);
        let back = unpack(&packed);
        assert_eq!(back.len(), 4);
        for (k, (a, b)) in channels.iter().zip(&back).enumerate() {
            for (i, y) in b.iter().enumerate() {
                let x = a.get(i).or(a.last()).copied().unwrap();
                let tolerance = packed.step[k] / 2.0 + 1e-12;
                assert!((x - y).abs() <= tolerance, "channel {k} sample {i}");
            }
        }
        assert_eq!(back[2][7], 0.25);
        assert_eq!(back[3][n - 1], 2.0);
    }

    #[test]
    fn non_finite_samples_are_stored_as_the_lowest_value() {
        let packed = pack_channels(&[vec![1.0, f64::NAN, 3.0]], 3);
        assert_eq!(unpack(&packed)[0], vec![1.0, 1.0, 3.0]);
    }
}
