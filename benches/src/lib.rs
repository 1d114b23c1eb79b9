//! Criterion benchmarks across the workspace (`cargo bench -p benchmarks`): see `benches/`.
//! The crate has no API of its own.
