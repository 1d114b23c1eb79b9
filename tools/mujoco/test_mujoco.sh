#!/usr/bin/env bash
# Runs the MuJoCo backend's tests: fetches libmujoco.so.3.17.0 (once; cached in
# tools/mujoco/.cache/ by fetch_mujoco.sh, only PyPI needed), sets the build and run environment,
# then `cargo test -p legged-sim --features mujoco` (the workspace test profile) (every legged-sim test, the
# cross-backend ones included; about 1 min of build on a warm target dir, ~5 s of tests), then
# `cargo test -p wbc --features mujoco` (the controller's standing and tracking tests on both
# backends).
#
#   tools/mujoco/test_mujoco.sh               # from anywhere in the workspace
#   tools/mujoco/test_mujoco.sh -- --nocapture # extra arguments go to cargo test
set -euo pipefail

HERE="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
ROOT="$(cd "$HERE/../.." && pwd)"

"$HERE/fetch_mujoco.sh" >/dev/null
# shellcheck source=/dev/null
source "$HERE/.cache/env.sh"

cd "$ROOT"
cargo test -p legged-sim --features mujoco "$@"
exec cargo test -p wbc --features mujoco "$@"
