//! Whole-body control (work in progress).
