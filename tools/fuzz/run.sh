#!/usr/bin/env bash
# The bounded fuzz run: every target of the fuzz-targets crate for 100,000 inputs or 2 minutes,
# whichever comes first, two targets at a time (each in its own child process). It exits
# non-zero on any finding and prints, for each, the target, the kept input
# (fuzz/corpus/regressions/<target>/<hash>) and the failure.
#
#   tools/fuzz/run.sh                      # every target
#   tools/fuzz/run.sh urdf npy             # some targets
#   tools/fuzz/run.sh --seconds 10 wbc     # any option of the driver (see fuzz/README.md)
#
# The build uses the `test` profile: the workspace's crates optimised, and the artifacts that
# `cargo test --workspace` already built.
set -euo pipefail

HERE="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
ROOT="$(cd "$HERE/../.." && pwd)"
cd "$ROOT"

cargo build -p fuzz-targets --profile test
exec cargo run -q -p fuzz-targets --profile test -- \
    --seconds 120 --inputs 100000 --jobs 2 "$@"
