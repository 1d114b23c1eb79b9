//! Helpers shared by the workspace's tests (`publish = false`, a dev-dependency only).
//!
//! [`CountingAllocator`] forwards every call to the system allocator and counts the
//! allocations and reallocations made on a thread while [`count_allocations`] runs a closure
//! there. A test binary installs it once as its global allocator; the counter is per thread, so
//! the test harness's other threads (and other tests running in parallel) never disturb the
//! count.
//!
//! ```
//! use test_support::{CountingAllocator, count_allocations};
//!
//! #[global_allocator]
//! static GLOBAL: CountingAllocator = CountingAllocator;
//!
//! let mut buffer = Vec::with_capacity(8);
//! let ((), allocations) = count_allocations(|| buffer.extend([1.0, 2.0, 3.0]));
//! assert_eq!(allocations, 0);
//! let (_grown, allocations) = count_allocations(|| vec![0.0_f64; 100]);
//! assert_eq!(allocations, 1);
//! ```
//!
//! Without the allocator installed, [`count_allocations`] reports
//! [`CountingAllocator::is_installed`] as false, so a test cannot pass vacuously: it checks
//! [`assert_installed`] first (which `count_allocations` does for it).

// The allocator is the one place of the workspace that needs `unsafe`: `GlobalAlloc` is an
// unsafe trait. Each method forwards to `System` under the caller's contract.
#![allow(unsafe_code)]

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

thread_local! {
    static COUNTING: Cell<bool> = const { Cell::new(false) };
    static ALLOCATIONS: Cell<usize> = const { Cell::new(0) };
    static INSTALLED: Cell<bool> = const { Cell::new(false) };
}

/// A global allocator that counts the allocations made on a thread inside
/// [`count_allocations`]; install it with `#[global_allocator]`.
#[derive(Clone, Copy, Debug, Default)]
pub struct CountingAllocator;

impl CountingAllocator {
    /// Whether this allocator serves the current program (probed with one allocation).
    pub fn is_installed() -> bool {
        INSTALLED.with(|i| i.set(false));
        let probe = std::hint::black_box(Box::new(0_u64));
        drop(probe);
        INSTALLED.with(Cell::get)
    }

    fn record() {
        // `try_with`: a thread being torn down has no locals left, and nothing to count.
        let _ = INSTALLED.try_with(|i| i.set(true));
        if COUNTING.try_with(Cell::get).unwrap_or(false) {
            let _ = ALLOCATIONS.try_with(|a| a.set(a.get() + 1));
        }
    }
}

// SAFETY: every method forwards to the system allocator with the caller's arguments, under the
// caller's contract; the bookkeeping touches only `const` thread-locals, which never allocate.
unsafe impl GlobalAlloc for CountingAllocator {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        Self::record();
        // SAFETY: same contract as the caller's.
        unsafe { System.alloc(layout) }
    }

    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        Self::record();
        // SAFETY: same contract as the caller's.
        unsafe { System.alloc_zeroed(layout) }
    }

    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: same contract as the caller's.
        unsafe { System.dealloc(ptr, layout) }
    }

    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        Self::record();
        // SAFETY: same contract as the caller's.
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

/// Panics unless [`CountingAllocator`] is this program's global allocator: a count of zero
/// from another allocator would prove nothing.
pub fn assert_installed() {
    assert!(
        CountingAllocator::is_installed(),
        "install test_support::CountingAllocator with #[global_allocator] in this test binary"
    );
}

/// Runs `f` on this thread and returns its result with the number of allocations and
/// reallocations it made (deallocations are free and not counted).
pub fn count_allocations<R>(f: impl FnOnce() -> R) -> (R, usize) {
    assert_installed();
    ALLOCATIONS.with(|a| a.set(0));
    COUNTING.with(|c| c.set(true));
    let result = f();
    COUNTING.with(|c| c.set(false));
    (result, ALLOCATIONS.with(Cell::get))
}
