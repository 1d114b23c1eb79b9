//! Targets that fail on purpose, for the driver's own tests: an input starting with `P`
//! panics, `N` returns a non-finite output, `S` is slow, `A` aborts the process, `O` overflows
//! the stack, `H` hangs; any other input passes.

use super::{InputKind, Target};
use crate::failure::{Failure, check_finite};
use crate::mutate::Nesting;

/// The self-test target of `name`, if it is one.
pub(super) fn build(name: &str) -> Option<Box<dyn Target>> {
    (name == "selftest").then(|| Box::new(SelfTest) as Box<dyn Target>)
}

struct SelfTest;

/// Recursion that keeps each frame alive after the call, so that it cannot become a loop.
fn recurse(depth: u64) -> u64 {
    let frame = std::hint::black_box([depth; 64]);
    if depth == u64::MAX {
        return 0;
    }
    let below = recurse(depth + 1);
    std::hint::black_box(&frame);
    below.wrapping_add(frame[1])
}

impl Target for SelfTest {
    fn kind(&self) -> InputKind {
        InputKind::Text(Nesting::Array)
    }

    #[allow(clippy::panic)]
    fn run(&mut self, input: &[u8]) -> Result<(), Failure> {
        match input.first() {
            Some(b'P') => panic!("self-test panic"),
            Some(b'N') => check_finite("selftest", "output", &[1.0, f64::NAN]),
            Some(b'S') => {
                std::thread::sleep(std::time::Duration::from_millis(300));
                Ok(())
            }
            Some(b'A') => std::process::abort(),
            Some(b'O') => {
                std::hint::black_box(recurse(0));
                Ok(())
            }
            Some(b'H') => loop {
                std::thread::sleep(std::time::Duration::from_secs(1));
            },
            _ => Ok(()),
        }
    }
}
