//! Seeded mutations of an input: byte-level ones for every format (bit and byte flips,
//! insertion, deletion and duplication of ranges, splicing with another input) and
//! token-aware ones for text formats (numbers replaced by extremes, deep nesting, repeated and
//! deleted lines, names swapped).

use rand::RngExt;
use rand_chacha::ChaCha8Rng;

/// Inputs grow to at most this many bytes (deep nesting and repetition stop there).
pub const MAX_INPUT_BYTES: usize = 1 << 20;

/// Numbers that stress parsers and the checks behind them.
pub const EXTREME_NUMBERS: [&str; 24] = [
    "1e308",
    "-1e308",
    "1.7976931348623157e308",
    "1e-320",
    "4.9e-324",
    "1e400",
    "-1e400",
    "1e-400",
    "NaN",
    "nan",
    "inf",
    "-inf",
    "+inf",
    "Infinity",
    "-Infinity",
    "0",
    "-0",
    "-0.0",
    "9223372036854775808",
    "-9223372036854775809",
    "18446744073709551616",
    "340282366920938463463374607431768211457",
    "99999999999999999999999999999999999999999999999999999999",
    "1e18",
];

/// How a text format nests: the opening and closing of one level.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Nesting {
    /// XML elements.
    Xml,
    /// JSON or TOML arrays.
    Array,
}

/// Applies one to four byte-level mutations to `input`; `pool` holds the inputs it may splice
/// with.
pub fn mutate_bytes(input: &mut Vec<u8>, pool: &[Vec<u8>], rng: &mut ChaCha8Rng) {
    for _ in 0..rng.random_range(1..=4) {
        match rng.random_range(0..7) {
            0 => flip_bit(input, rng),
            1 => set_interesting_byte(input, rng),
            2 => insert_random(input, rng),
            3 => delete_range(input, rng),
            4 => duplicate_range(input, rng),
            5 => splice(input, pool, rng),
            _ => overwrite_range(input, rng),
        }
    }
    input.truncate(MAX_INPUT_BYTES);
}

/// Applies one to three token-aware mutations to `text`, and sometimes a byte-level one.
pub fn mutate_text(text: &mut Vec<u8>, pool: &[Vec<u8>], nesting: Nesting, rng: &mut ChaCha8Rng) {
    for _ in 0..rng.random_range(1..=3) {
        // Deep nesting and long repetitions make inputs slow to parse: one mutation in ten.
        match rng.random_range(0..20) {
            0..=6 => replace_number(text, rng),
            7 => nest_deeply(text, nesting, rng),
            8 => repeat_lines(text, rng, 1000),
            9..=11 => repeat_lines(text, rng, 10),
            12..=15 => delete_lines(text, rng),
            _ => swap_quoted(text, rng),
        }
    }
    if rng.random_bool(0.2) {
        mutate_bytes(text, pool, rng);
    }
    text.truncate(MAX_INPUT_BYTES);
}

fn random_range_of(len: usize, max: usize, rng: &mut ChaCha8Rng) -> (usize, usize) {
    if len == 0 {
        return (0, 0);
    }
    let start = rng.random_range(0..len);
    let n = rng.random_range(1..=max.min(len - start).max(1));
    (start, (start + n).min(len))
}

fn flip_bit(input: &mut [u8], rng: &mut ChaCha8Rng) {
    if !input.is_empty() {
        let i = rng.random_range(0..input.len());
        input[i] ^= 1 << rng.random_range(0..8);
    }
}

fn set_interesting_byte(input: &mut [u8], rng: &mut ChaCha8Rng) {
    const BYTES: [u8; 8] = [0x00, 0xff, 0x7f, 0x80, 0x01, b'-', b'"', b'<'];
    if !input.is_empty() {
        let i = rng.random_range(0..input.len());
        input[i] = BYTES[rng.random_range(0..BYTES.len())];
    }
}

fn insert_random(input: &mut Vec<u8>, rng: &mut ChaCha8Rng) {
    let at = rng.random_range(0..=input.len());
    let n = rng.random_range(1..=16);
    let bytes: Vec<u8> = (0..n).map(|_| rng.random()).collect();
    input.splice(at..at, bytes);
}

fn delete_range(input: &mut Vec<u8>, rng: &mut ChaCha8Rng) {
    let (a, b) = random_range_of(input.len(), 256, rng);
    input.drain(a..b);
}

fn duplicate_range(input: &mut Vec<u8>, rng: &mut ChaCha8Rng) {
    let (a, b) = random_range_of(input.len(), 256, rng);
    let copy = input[a..b].to_vec();
    let times = rng.random_range(1..=8);
    let at = rng.random_range(0..=input.len());
    input.splice(
        at..at,
        copy.iter().copied().cycle().take(copy.len() * times),
    );
}

fn overwrite_range(input: &mut [u8], rng: &mut ChaCha8Rng) {
    let (a, b) = random_range_of(input.len(), 16, rng);
    for x in &mut input[a..b] {
        *x = rng.random();
    }
}

/// A prefix of `input` followed by a suffix of another input of the pool.
fn splice(input: &mut Vec<u8>, pool: &[Vec<u8>], rng: &mut ChaCha8Rng) {
    if pool.is_empty() {
        return;
    }
    let other = &pool[rng.random_range(0..pool.len())];
    let cut = rng.random_range(0..=input.len());
    let from = rng.random_range(0..=other.len());
    input.truncate(cut);
    input.extend_from_slice(&other[from..]);
}

/// The byte ranges of the numbers in `text` (an optional sign, digits, a point, an exponent).
pub fn number_spans(text: &[u8]) -> Vec<(usize, usize)> {
    let mut spans = Vec::new();
    let mut i = 0;
    while i < text.len() {
        let starts = text[i].is_ascii_digit()
            || (matches!(text[i], b'-' | b'+' | b'.')
                && text.get(i + 1).is_some_and(u8::is_ascii_digit));
        let in_word = i > 0 && (text[i - 1].is_ascii_alphanumeric() || text[i - 1] == b'_');
        if !starts || in_word {
            i += 1;
            continue;
        }
        let start = i;
        i += 1;
        while i < text.len()
            && (text[i].is_ascii_digit()
                || matches!(text[i], b'.' | b'e' | b'E')
                || (matches!(text[i], b'-' | b'+') && matches!(text[i - 1], b'e' | b'E')))
        {
            i += 1;
        }
        spans.push((start, i));
    }
    spans
}

fn replace_number(text: &mut Vec<u8>, rng: &mut ChaCha8Rng) {
    let spans = number_spans(text);
    if spans.is_empty() {
        return insert_random(text, rng);
    }
    let (a, b) = spans[rng.random_range(0..spans.len())];
    let extreme = EXTREME_NUMBERS[rng.random_range(0..EXTREME_NUMBERS.len())];
    text.splice(a..b, extreme.bytes());
}

fn nest_deeply(text: &mut Vec<u8>, nesting: Nesting, rng: &mut ChaCha8Rng) {
    let depth = 10usize.pow(rng.random_range(1..=5));
    let (open, close): (&[u8], &[u8]) = match nesting {
        Nesting::Xml => (b"<a>", b"</a>"),
        Nesting::Array => (b"[", b"]"),
    };
    let mut deep = Vec::with_capacity(depth * (open.len() + close.len()));
    for _ in 0..depth {
        deep.extend_from_slice(open);
    }
    for _ in 0..depth {
        deep.extend_from_slice(close);
    }
    let starts = line_starts(text);
    let at = starts[rng.random_range(0..starts.len())];
    match nesting {
        Nesting::Array => {
            // Replace a value: the text after the `=` or `:` of a random line.
            let end = text[at..]
                .iter()
                .position(|&c| c == b'\n')
                .map_or(text.len(), |p| at + p);
            match text[at..end].iter().position(|&c| c == b'=' || c == b':') {
                Some(p) => drop(text.splice(at + p + 1..end, deep)),
                None => drop(text.splice(at..at, deep)),
            }
        }
        Nesting::Xml => drop(text.splice(at..at, deep)),
    }
}

fn line_starts(text: &[u8]) -> Vec<usize> {
    std::iter::once(0)
        .chain(
            text.iter()
                .enumerate()
                .filter(|(_, c)| **c == b'\n')
                .map(|(i, _)| i + 1),
        )
        .filter(|&i| i <= text.len())
        .collect()
}

fn line_range(text: &[u8], max_lines: usize, rng: &mut ChaCha8Rng) -> (usize, usize) {
    let starts = line_starts(text);
    let first = rng.random_range(0..starts.len());
    let last = (first + rng.random_range(1..=max_lines)).min(starts.len());
    let end = starts.get(last).copied().unwrap_or(text.len());
    (starts[first], end)
}

/// Repeats a block of up to 40 lines, up to `max_times` times.
fn repeat_lines(text: &mut Vec<u8>, rng: &mut ChaCha8Rng, max_times: usize) {
    let (a, b) = line_range(text, 40, rng);
    let block = text[a..b].to_vec();
    let room = MAX_INPUT_BYTES.saturating_sub(text.len()) / block.len().max(1);
    let times = [1, 2, 10, 100, 1000][rng.random_range(0..5)]
        .min(max_times)
        .min(room);
    let repeated: Vec<u8> = block
        .iter()
        .copied()
        .cycle()
        .take(block.len() * times)
        .collect();
    text.splice(b..b, repeated);
}

fn delete_lines(text: &mut Vec<u8>, rng: &mut ChaCha8Rng) {
    let (a, b) = line_range(text, 8, rng);
    text.drain(a..b);
}

/// The byte ranges of the contents of double-quoted strings.
fn quoted_spans(text: &[u8]) -> Vec<(usize, usize)> {
    let quotes: Vec<usize> = (0..text.len()).filter(|&i| text[i] == b'"').collect();
    quotes.chunks_exact(2).map(|q| (q[0] + 1, q[1])).collect()
}

/// Replaces the contents of one quoted string by those of another (a link's parent by another
/// link, an effector's name by another's, a value by a name).
fn swap_quoted(text: &mut Vec<u8>, rng: &mut ChaCha8Rng) {
    let spans = quoted_spans(text);
    if spans.len() < 2 {
        return replace_number(text, rng);
    }
    let (a, b) = spans[rng.random_range(0..spans.len())];
    let (c, d) = spans[rng.random_range(0..spans.len())];
    let other = text[c..d].to_vec();
    text.splice(a..b, other);
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;

    #[test]
    fn numbers_are_found_with_signs_and_exponents() {
        let text = b"a = [-1.5e-3, 2] x2 = 7";
        let spans = number_spans(text);
        let found: Vec<&[u8]> = spans.iter().map(|&(a, b)| &text[a..b]).collect();
        assert_eq!(found, vec![&b"-1.5e-3"[..], b"2", b"7"]);
    }

    #[test]
    fn mutations_are_reproducible_and_change_the_input() {
        let seed = b"mass = 2.5\nhorizon = 0.1\nname = \"FL\"\nother = \"HR\"\n".to_vec();
        let run = |s: u64| {
            let mut rng = ChaCha8Rng::seed_from_u64(s);
            let mut t = seed.clone();
            mutate_text(
                &mut t,
                std::slice::from_ref(&seed),
                Nesting::Array,
                &mut rng,
            );
            t
        };
        assert_eq!(run(7), run(7));
        let changed = (0..50).filter(|&s| run(s) != seed).count();
        assert!(
            changed >= 45,
            "only {changed} of 50 mutations changed the input"
        );
    }

    #[test]
    fn byte_mutations_stay_within_the_size_bound() {
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        let mut input = vec![7u8; MAX_INPUT_BYTES];
        for _ in 0..20 {
            mutate_bytes(&mut input, &[vec![1u8; 1000]], &mut rng);
            assert!(input.len() <= MAX_INPUT_BYTES);
        }
    }
}
