//! The largest problem the optimizer sets up. Each limit is checked before the memory it bounds
//! is allocated, so a description with a horizon of hours or a time step of nanoseconds is a
//! [`KinoError::ProblemTooLarge`] naming the limit, not gigabytes of allocation.
//!
//! The conic subproblem's memory grows linearly with each bounded quantity: the steps (the
//! states and their dynamics rows), the effector-steps (the table of who is in contact when)
//! and the matrix entries (the sparse data and, through them, the solver's factorization: about
//! 200 bytes per entry in all, the 14.1 s walk's 224 000 entries peaking at 44 MB resident).
//! The limits sit far above the paper's longest motion (the 70.1 s marathon: 7010 steps,
//! 28 044 effector-steps, about 1.1 million entries) and keep one optimizer within about 2 GB.

use crate::KinoError;
use crate::sparse::Emit;

/// Largest number of steps `N = horizon / dt`: 500 s on the 100 Hz grid.
pub const MAX_STEPS: usize = 50_000;

/// Largest number of effectors times samples, `n_effectors · (N + 1)`: eight effectors over
/// [`MAX_STEPS`] steps.
pub const MAX_EFFECTOR_STEPS: usize = 400_000;

/// Largest number of entries emitted into the conic problem's constraint and cost matrices
/// together (duplicates counted), counted before they are stored: a four-foot walk of
/// [`MAX_STEPS`] steps (about 40 per effector-sample) fits.
pub const MAX_MATRIX_ENTRIES: usize = 10_000_000;

/// Largest iteration count of any solver setting (`max_sca_iterations`,
/// `max_consensus_iterations`, `max_conic_iterations`, `local_optimum.max_iterations` and
/// `max_rejections`). The optimizer keeps one report per iteration, reserved up front, so an
/// unbounded count is an unbounded allocation; 10 000 is three orders of magnitude above the
/// defaults (6, 8, 100, 20, 3).
pub const MAX_ITERATIONS: usize = 10_000;

/// Counts the entries an assembly routine emits, without storing them.
#[derive(Debug, Default)]
pub(crate) struct Count(pub usize);

impl Emit for Count {
    fn add(&mut self, _row: usize, _col: usize, _value: f64) {
        self.0 += 1;
    }
}

/// `Err(ProblemTooLarge)` if `size > limit`.
pub(crate) fn check_size(what: &str, size: usize, limit: usize) -> Result<(), KinoError> {
    if size > limit {
        return Err(KinoError::ProblemTooLarge {
            what: what.to_owned(),
            size,
            limit,
        });
    }
    Ok(())
}
