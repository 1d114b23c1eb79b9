#!/usr/bin/env bash
# Runs the MuJoCo backend's tests: fetches libmujoco.so.3.17.0 (once; cached in
# tools/mujoco/.cache/ by fetch_mujoco.sh, only PyPI needed), sets the build and run environment,
# then runs every test whose name mentions MuJoCo (legged-sim's MuJoCo backend and its
# cross-backend comparisons, the controller's standing and tracking tests on MuJoCo) in a
# workspace build with the `mujoco` features. The whole workspace is built so that dependency
# features unify as in `cargo test --workspace`: only the crates that see the feature rebuild.
#
#   tools/mujoco/test_mujoco.sh                 # from anywhere in the workspace
#   tools/mujoco/test_mujoco.sh --nocapture     # extra arguments go to the test binaries
set -euo pipefail

HERE="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
ROOT="$(cd "$HERE/../.." && pwd)"

"$HERE/fetch_mujoco.sh" >/dev/null
# shellcheck source=/dev/null
source "$HERE/.cache/env.sh"

cd "$ROOT"
exec cargo test --workspace --features legged-sim/mujoco,legged-wbc/mujoco,experiments/mujoco -- mujoco "$@"
