#!/usr/bin/env bash
# The test suite: installs the Python peers (Rerun viewer CLI for `rerun rrd verify`, ProgPy for
# the electrochemistry comparison) into .venv, then runs every test of the workspace, the scene
# regression check and the lints. Each step prints its wall time (the cold-CI budget is tracked).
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
step cargo clippy --workspace --all-targets -- -D warnings
step cargo test --workspace
step cargo run --quiet -p voltwake -- check
