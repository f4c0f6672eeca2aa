#!/usr/bin/env bash
# Accuracy of the odometry methods on simulated sequences (issue 4/5 figures): for each world and seed,
# simulate DURATION seconds (HDL-32E, 3DM-GX3-25 IMU, sweep distortion on), run each method, and print one
# markdown table row per run from run.json. Usage:
#   scripts/eval_odometry.sh OUT_DIR [DURATION_S] [SEEDS] [METHODS]
# e.g. scripts/eval_odometry.sh /tmp/pgff_eval 60 "1 2 3" "uniform uniform-nodeskew gnc pgff pgff-gnc"
# WORLDS="mixed" limits the worlds (default: corridor open mixed); PGFF=path picks the binary.
set -euo pipefail
out=${1:?output folder}
duration=${2:-60}
seeds=${3:-"1 2 3"}
methods=${4:-"uniform uniform-nodeskew pgff"}
pgff=${PGFF:-$(dirname "$0")/../build/pgff}
mkdir -p "$out"
nodeskew="$out/nodeskew.yaml"
printf 'preprocess:\n  deskew: "none"\n' > "$nodeskew"
echo "| world | seed | method | path m | ATE m | drift % | NEES (P + map drift) | NEES (filter P) | frames/s | mean iters |"
echo "|---|---|---|---|---|---|---|---|---|---|"
for world in ${WORLDS:-corridor open mixed}; do
  for seed in $seeds; do
    seq="$out/seq_${world}_${seed}"
    [ -f "$seq/manifest.json" ] || "$pgff" -q simulate --world "$world" --duration "$duration" --seed "$seed" --out "$seq" >/dev/null
    for method in $methods; do
      res="$out/run_${world}_${seed}_${method}"
      extra=()
      m=$method
      if [ "$method" = "uniform-nodeskew" ]; then m=uniform; extra=(--config "$nodeskew"); fi
      "$pgff" -q run "$seq" --method "$m" --loop off --out "$res" "${extra[@]}" >/dev/null
      python3 - "$res" "$world" "$seed" "$method" <<'PY'
import json, sys, csv, statistics
res, world, seed, method = sys.argv[1:]
j = json.load(open(res + "/run.json")); m = j.get("metrics", {})
rows = [r for r in csv.DictReader(open(res + "/frames.csv")) if r["iterations"] not in ("", "0")]
iters = statistics.mean(int(r["iterations"]) for r in rows) if rows else float("nan")
fps = j["counts"]["frames"] / j["wall_time_s"]
print(f"| {world} | {seed} | {method} | {m.get('path_length_m', float('nan')):.0f} | {m['ate_se3_m']['rmse']:.3f} | "
      f"{m.get('drift_percent', float('nan')):.2f} | {m.get('nees_world_mean', float('nan')):.1f} | {m.get('nees_pose_mean', float('nan')):.0f} | {fps:.1f} | {iters:.2f} |")
PY
    done
  done
done
