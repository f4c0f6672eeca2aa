#!/bin/bash
# The NEES study of docs/RESULTS.md "Pose NEES on held-out sequences": uniform and pgff on the 14 odometry
# sequences of a `pgff bench --suite paper-sim` folder, then the drift model fitted on the uniform runs of
# corridor-s1, open-s1 and mixed-s1 and applied to every other run (held out).
#
#   scripts/nees_study.sh BENCH_DIR OUT_DIR [PGFF_BINARY]
#
# BENCH_DIR/sequences must hold the sequences (the bench makes them). Runs already in OUT_DIR are kept.
# About 10 min on one core of the 2-core reference machine.
set -euo pipefail
if [ $# -lt 2 ]; then
  echo "usage: $0 BENCH_DIR OUT_DIR [PGFF_BINARY]" >&2
  exit 2
fi
bench=$1
out=$2
pgff=${3:-$(dirname "$0")/../build/pgff}
train="corridor-s1 open-s1 mixed-s1"
held_out="corridor-s2 open-s2 mixed-s2 corridor-s3 open-s3 mixed-s3 corridor-s4 open-s4 mixed-s4 kitti07-mixed kitti00-open"
for seq in $train $held_out; do
  if [ ! -d "$bench/sequences/$seq" ]; then
    echo "$0: $bench/sequences/$seq: missing (make it with pgff bench --suite paper-sim --out $bench)" >&2
    exit 2
  fi
done
for method in uniform pgff; do
  for seq in $train $held_out; do
    dir=$out/$seq/$method
    [ -f "$dir/run.json" ] && [ -f "$dir/odometry_covariance.csv" ] && continue
    mkdir -p "$out/$seq"
    echo "nees_study: $seq $method"
    "$pgff" run "$bench/sequences/$seq" --method $method --loop off --seed 1 --threads 1 --out "$dir" --quiet \
      > "$dir.log" 2>&1 || { echo "$0: $seq $method failed, see $dir.log" >&2; exit 1; }
  done
done
fit_dirs=()
for seq in $train; do fit_dirs+=("$out/$seq/uniform"); done
test_dirs=()
for seq in $held_out; do test_dirs+=("$out/$seq/uniform" "$out/$seq/pgff"); done
for seq in $train; do test_dirs+=("$out/$seq/pgff"); done
"$pgff" eval drift-fit "${fit_dirs[@]}" --test "${test_dirs[@]}" | tee "$out/drift_fit.txt"
