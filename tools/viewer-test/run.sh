#!/usr/bin/env bash
# The viewer in a real browser: Debian's chromium (installed when missing), the test's npm
# package from the lockfile, then the browser test over the viewer of a quick report and over
# the viewer of a robot drawn with URDF primitives only.
#
#   tools/viewer-test/run.sh [screenshot.png]   (default target/viewer-test/report.png)
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../.." && pwd)"
# The test profile reuses what `cargo test` built (the workspace crates optimised); release
# runs the quick report faster but builds everything again with LTO.
profile="${VIEWER_TEST_PROFILE:-test}"
"$here/install-chromium.sh"
(cd "$here" && npm ci --no-audit --no-fund --loglevel=error)
out="$(mktemp -d)"
trap 'rm -rf "$out"' EXIT
cd "$root"
cargo run --profile "$profile" --example reproduce -- --quick --no-progress --out "$out/report"
cargo run --profile "$profile" --example view_urdf -- \
    --urdf examples/tests/fixtures/primitives.urdf --effectors left_foot,right_foot \
    --out "$out/primitives"
# The screenshots outlive the temporary reports: the given path, or target/viewer-test/.
shots="$root/target/viewer-test"
mkdir -p "$shots"
node "$here/test.mjs" "$out/report" --screenshot "${1:-$shots/report.png}"
node "$here/test.mjs" "$out/primitives" --screenshot "$shots/primitives.png"
