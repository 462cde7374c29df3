#!/usr/bin/env bash
# The main job: the default mission (the Velis-class trainer flying Van Nuys → Zamperini over the
# Los Angeles terrain). With a display it opens the editor on the default scene and flies it,
# streaming to the Rerun viewer; without one it runs headless and saves the recording:
#   scripts/run.sh            # editor + live Rerun viewer, or out/kvny_ktoa.rrd when headless
#   scripts/run.sh --headless # always headless
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
cd "$root"
VOLTWAKE_SKIP_PEERS=1 . scripts/setup.sh
scene=scenes/kvny_ktoa.toml
if [ "${1:-}" != "--headless" ] && { [ -n "${DISPLAY:-}" ] || [ -n "${WAYLAND_DISPLAY:-}" ]; }; then
  # One package selection per profile: `cargo run -p X` after `cargo build -p X -p Y` resolves
  # other features and rebuilds much of the graph; building and running the same selection does not.
  cargo build --release -p voltwake-studio
  exec cargo run --quiet --release -p voltwake-studio -- --scene "$scene" --run
fi
mkdir -p out
cargo build --release -p voltwake
cargo run --quiet --release -p voltwake -- run "$scene" --save out/kvny_ktoa.rrd --metrics out/kvny_ktoa.metrics.json --csv out/kvny_ktoa.csv
echo "open it with: .venv/bin/rerun out/kvny_ktoa.rrd"
