#!/usr/bin/env bash
# `pgff view --benchmark` on a results folder (default: the demo's) and on a synthetic 10 M-point map, under
# xvfb-run (Mesa llvmpipe). Prints load time, time to first frame and the orbit frame rates, offscreen
# (frames read back) and in the real window (frames counted when they reach the X screen; slower than
# offscreen while the camera moves). Not a test: numbers depend on the machine.
#   scripts/viewer_benchmark.sh [RESULTS_DIR] [FRAMES]
set -euo pipefail
cd "$(dirname "$0")/.."
PGFF="${PGFF_BUILD_DIR:-build}/pgff"
DIR="${1:-/tmp/demo_out/results}"
FRAMES="${2:-60}"
BIG=/tmp/pgff_viewer_10M.ply

if [ ! -f "$BIG" ]; then
  # 10 M points on a 400 m x 400 m ground with walls every 20 m; float x y z weight (binary PLY).
  python3 - "$BIG" <<'PY'
import array, math, random, sys
n = 10_000_000
random.seed(1)
data = array.array("f")
for i in range(n):
    x, y = random.uniform(0, 400), random.uniform(0, 400)
    if i % 3 == 0:                      # a wall on the nearest 20 m grid line
        x = round(x / 20) * 20 + random.uniform(-0.05, 0.05)
        z = random.uniform(0, 6)
    else:
        z = 0.02 * math.sin(x) + random.uniform(-0.03, 0.03)
    data.extend((x, y, z, random.random()))
with open(sys.argv[1], "wb") as f:
    f.write(b"ply\nformat binary_little_endian 1.0\nelement vertex %d\n" % n)
    f.write(b"property float x\nproperty float y\nproperty float z\nproperty float weight\nend_header\n")
    data.tofile(f)
PY
fi

run() { xvfb-run -a -s "-screen 0 1600x1200x24" "$PGFF" view "$@" 2>&1 | grep -v '^WARNING\|^FEngine'; }
echo "== $DIR"
run "$DIR" --benchmark "$FRAMES"
echo "== $BIG (default point budget)"
run "$BIG" --benchmark "$FRAMES"
echo "== $BIG (--full-resolution)"
run "$BIG" --benchmark "$FRAMES" --full-resolution
