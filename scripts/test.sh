#!/usr/bin/env bash
# The test suite: installs the Python peers (Rerun viewer CLI for `rerun rrd verify`, ProgPy for
# the electrochemistry comparison) into .venv, then runs every test of the workspace with the
# lints and the scene regression check. Each step prints its wall time (the
# cold-CI budget is tracked in BENCHMARKS.md).
#
# The lints (`cargo clippy --all-targets -- -D warnings`) run inside the test build: clippy-driver
# compiles the workspace's own crates (RUSTC_WORKSPACE_WRAPPER, the mechanism `cargo clippy`
# itself uses), so dependencies are compiled once instead of once more in check mode (≈ 9 min
# of a cold run on 2 cores). `cargo test` builds the libraries, binaries, tests and examples:
# every target there is (the workspace has no benches).
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
cd "$root"
step() {
  local t0=$SECONDS
  echo "== $*"
  "$@"
  echo "== $1 ${2:-} took $((SECONDS - t0)) s (load $(cut -d' ' -f1-3 /proc/loadavg))"
}
step . scripts/setup.sh
step cargo fmt --all -- --check
if clippy_driver="$(command -v clippy-driver)" && [ -n "$clippy_driver" ]; then
  export RUSTC_WORKSPACE_WRAPPER="$clippy_driver"
  export CLIPPY_ARGS="-D__CLIPPY_HACKERY__warnings__CLIPPY_HACKERY__"
else
  echo "clippy-driver not found: running cargo clippy separately"
  step cargo clippy --workspace --all-targets -- -D warnings
fi
step cargo test --workspace
# The scene regression check with the `voltwake` binary the test build just made (`cargo run`
# would resolve features without the dev-dependencies and rebuild the physics crate: ≈ 100 s).
step "${CARGO_TARGET_DIR:-$root/target}/debug/voltwake" check
