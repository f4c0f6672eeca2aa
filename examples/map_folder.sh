#!/usr/bin/env bash
# Maps one sequence folder with pgff, then renders a trajectory figure and the figure report.
#
# Usage: examples/map_folder.sh [INPUT_DIR] [OUT_DIR]
#   INPUT_DIR  any folder `pgff inspect` recognises (pgff-sim, KITTI, KITTI raw, NCLT, PLY/PCD/bin
#              folders). Without one, a 15 s walk through the corridor world is simulated into
#              OUT_DIR/sequence first (VLP-16, with ground truth), so the example runs anywhere.
#   OUT_DIR    where everything goes (default: map_folder_out)
# Env: PGFF         the pgff binary (default: build/pgff; `scripts/build.sh -- --target pgff` makes it)
#      PGFF_CONFIG  a config for `pgff run --config`, e.g. examples/config/hdl64.yaml for KITTI drives
#
# Writes OUT_DIR/results/ (trajectories, map.ply, frames.csv, loops.csv, ...; see the README),
# OUT_DIR/trajectory.png and OUT_DIR/results/report/report.html.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
pgff=${PGFF:-$root/build/pgff}
out=${2:-map_folder_out}
if [ ! -x "$pgff" ]; then
  echo "map_folder.sh: no pgff binary at $pgff (build it with scripts/build.sh -- --target pgff, or set PGFF)" >&2
  exit 2
fi

simulated=false
if [ $# -ge 1 ] && [ -n "$1" ]; then
  input=$1
else
  input=$out/sequence
  simulated=true
  "$pgff" simulate --world corridor --sensor vlp16 --duration 15 --seed 1 --out "$input" --quiet
fi

# What the loader sees (frames, per-point time, IMU, ground truth) and its warnings, before mapping.
"$pgff" inspect "$input"

config_args=()
if [ -n "${PGFF_CONFIG:-}" ]; then config_args=(--config "$PGFF_CONFIG"); fi
"$pgff" run "$input" --method pgff --loop deferred "${config_args[@]}" --out "$out/results" --quiet

# A simulated folder carries its ground truth: score the run against it (writes results/eval.json).
if $simulated; then "$pgff" eval run "$out/results"; fi

"$pgff" render "$out/results" --figure trajectory --out "$out/trajectory.png"
"$pgff" report "$out/results"
echo "map: $out/results/map.ply"
echo "figure: $out/trajectory.png"
echo "report: $out/results/report/report.html"
