#!/usr/bin/env bash
# Screenshots of the reference recordings as they open in the Rerun viewer (issue 13), into
# docs/screenshots/rerun_<scene>.png, with the time from launch to the saved screenshot.
#
# The viewer is the PyPI rerun-sdk 0.36.3 binary of the project's .venv (scripts/setup.sh), run
# under Xvfb with Mesa's software Vulkan driver (Debian packages xvfb, mesa-vulkan-drivers;
# Mesa's OpenGL driver lacks the R32Float render target the viewer needs). No GPU is needed.
#
#     bash scripts/viewer_screenshots.sh [scene ...]
set -euo pipefail
cd "$(dirname "$0")/.."
. scripts/setup.sh >/dev/null
scenes=("$@")
[ ${#scenes[@]} -gt 0 ] || scenes=(kvny_ktoa rooftop_approach_rotor1_fault quadrotor_30nm_1000m egenius_record_2000km)
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cargo build -q -p voltwake
bin="${CARGO_TARGET_DIR:-target}/debug/voltwake"
for s in "${scenes[@]}"; do
  "$bin" run "scenes/$s.toml" -q --save "$tmp/$s.rrd" || [ $? -eq 2 ]
  size=$(stat -c %s "$tmp/$s.rrd")
  t0=$(date +%s.%N)
  XDG_RUNTIME_DIR="$tmp" timeout 300 xvfb-run -a -s "-screen 0 1600x1000x24" \
    rerun "$tmp/$s.rrd" --renderer vulkan --window-size 1600x1000 \
    --screenshot-to "$tmp/$s.png" >"$tmp/$s.log" 2>&1 || true
  t1=$(date +%s.%N)
  [ -f "$tmp/$s.png" ] || { echo "$s: no screenshot (see the viewer's log below)"; tail -5 "$tmp/$s.log"; exit 1; }
  # half size: the viewer renders at twice the window's points
  python3 -c "import sys; from PIL import Image; im = Image.open(sys.argv[1]); im.resize((im.width // 2, im.height // 2), Image.LANCZOS).save(sys.argv[2], optimize=True)" \
    "$tmp/$s.png" "docs/screenshots/rerun_$s.png"
  printf '%-32s %6.1f MB  launch to screenshot %5.1f s\n' "$s" "$(echo "$size/1000000" | bc -l)" "$(echo "$t1-$t0" | bc -l)"
done
