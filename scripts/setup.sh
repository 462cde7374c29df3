#!/usr/bin/env bash
# Installs what Voltwake needs beyond the Rust toolchain, idempotently, into the repository:
#   .venv/  Python environment with the Rerun viewer CLI (PyPI rerun-sdk at exactly the Rust
#           crate's version, 0.36.3) and the peer tools the tests compare against (ProgPy).
# Usage: source it (`. scripts/setup.sh`) to get .venv/bin on PATH, or run it once.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
RERUN_VERSION=0.36.3
venv="$root/.venv"
if [ ! -x "$venv/bin/python" ]; then
  python3 -m venv "$venv"
fi
"$venv/bin/python" -m pip install --quiet --upgrade pip >/dev/null 2>&1 || true
if ! "$venv/bin/rerun" --version 2>/dev/null | grep -q "$RERUN_VERSION"; then
  echo "installing the Rerun viewer (rerun-sdk==$RERUN_VERSION) into $venv"
  "$venv/bin/python" -m pip install --quiet "rerun-sdk==$RERUN_VERSION"
fi
if [ "${VOLTWAKE_SKIP_PEERS:-0}" != 1 ] && ! "$venv/bin/python" -c "import progpy, jsbsim" 2>/dev/null; then
  echo "installing peer tools for the tests (tests/python/requirements.txt) into $venv"
  "$venv/bin/python" -m pip install --quiet -r "$root/tests/python/requirements.txt"
fi
export PATH="$venv/bin:$PATH"
export VOLTWAKE_PYTHON="$venv/bin/python"
