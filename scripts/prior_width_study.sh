#!/bin/bash
# Does PGFF help when the prior is wider? docs/RESULTS.md "Results on paper-sim", last list. Two experiments:
#  1. LiDAR-only (constant-velocity prior, about 32 mm instead of 0.6 mm): uniform, pgff and gnc on the
#     corridor, open and mixed walks s1-s4 of a `pgff bench --suite paper-sim` folder.
#  2. A consumer MEMS IMU (bmi088 preset) instead of the 3DM-GX3-25: the corridor and mixed walks s1-s4
#     simulated again with it, uniform, pgff and gnc, and the corridor ablations.
#
#   scripts/prior_width_study.sh BENCH_DIR OUT_DIR [PGFF_BINARY]
#
# One run per method and sequence (seed 1). Runs already in OUT_DIR are kept. About 35 min on one core.
set -euo pipefail
if [ $# -lt 2 ]; then
  echo "usage: $0 BENCH_DIR OUT_DIR [PGFF_BINARY]" >&2
  exit 2
fi
bench=$1
out=$2
pgff=${3:-$(dirname "$0")/../build/pgff}
walks=""
for world in corridor open mixed; do for s in 1 2 3 4; do walks="$walks $world-s$s"; done; done
for seq in $walks; do
  if [ ! -d "$bench/sequences/$seq" ]; then
    echo "$0: $bench/sequences/$seq: missing (make it with pgff bench --suite paper-sim --out $bench)" >&2
    exit 2
  fi
done
config_dir=$out/configs
mkdir -p "$config_dir"
for ablation in no-particles no-surprise; do
  printf 'consensus:\n  ablation: "%s"\n' "$ablation" > "$config_dir/pgff-$ablation.yaml"
done

# run SEQ_DIR RESULT_DIR METHOD [pgff run options...]
run() {
  local seq=$1 dir=$2 method=$3
  shift 3
  [ -f "$dir/run.json" ] && return 0
  mkdir -p "$(dirname "$dir")"
  echo "prior_width_study: $dir"
  "$pgff" run "$seq" --method "$method" --loop off --seed 1 --threads 1 --out "$dir" --quiet "$@" \
    > "$dir.log" 2>&1 || { echo "$0: $dir failed, see $dir.log" >&2; exit 1; }
}

for seq in $walks; do
  for method in uniform pgff gnc; do
    run "$bench/sequences/$seq" "$out/lidar-only/$seq/$method" $method --mode lidar-only
  done
done
for world in corridor mixed; do
  for s in 1 2 3 4; do
    seq=$out/bmi088/sequences/$world-s$s
    if [ ! -f "$seq/manifest.json" ]; then
      echo "prior_width_study: simulating $seq"
      "$pgff" simulate --world $world --sensor hdl32 --imu bmi088 --trajectory walking --duration 60 --seed $s \
        --out "$seq" --quiet > "$seq.log" 2>&1 || { echo "$0: simulating $seq failed, see $seq.log" >&2; exit 1; }
    fi
    for method in uniform pgff gnc; do run "$seq" "$out/bmi088/$world-s$s/$method" $method; done
    if [ $world = corridor ]; then
      for ablation in no-particles no-surprise; do
        run "$seq" "$out/bmi088/$world-s$s/pgff-$ablation" pgff --config "$config_dir/pgff-$ablation.yaml"
      done
    fi
  done
done

python3 - "$out" <<'PY'
import csv, json, os, statistics, sys
out = sys.argv[1]
def ate(d):
    return json.load(open(os.path.join(d, "run.json")))["metrics_odometry"]["ate_se3_m"]["rmse"]
def particles(d):
    rows = [r for r in csv.DictReader(open(os.path.join(d, "frames.csv"))) if r["num_particles"] not in ("", "0")]
    prior = statistics.median(float(r["prior_sigma_pos_m"]) for r in rows) * 1000
    n_eff = statistics.median(float(r["n_eff"]) / float(r["num_particles"]) for r in rows)
    return prior, n_eff, sum(r["resampled"] == "1" for r in rows)
for study, worlds, methods in (("lidar-only", ("corridor", "open", "mixed"), ("uniform", "pgff", "gnc")),
                               ("bmi088", ("corridor", "mixed"),
                                ("uniform", "pgff", "gnc", "pgff-no-particles", "pgff-no-surprise"))):
    print(f"\n{study}: mean ATE (m) over s1-s4, change against uniform; pgff's prior sigma_pos (median, mm), "
          "N_eff / M (median) and resampled frames (sum)")
    for world in worlds:
        cells = []
        for m in methods:
            dirs = [os.path.join(out, study, f"{world}-s{s}", m) for s in range(1, 5)]
            dirs = [d for d in dirs if os.path.exists(os.path.join(d, "run.json"))]
            if dirs:
                cells.append((m, statistics.mean(ate(d) for d in dirs)))
        base = cells[0][1]
        stats = [particles(os.path.join(out, study, f"{world}-s{s}", "pgff")) for s in range(1, 5)]
        print(f"  {world}: " + ", ".join(f"{m} {a:.4f} ({100 * (a / base - 1):+.1f} %)" for m, a in cells) +
              f"; prior {statistics.median(p for p, _, _ in stats):.1f} mm, N_eff/M "
              f"{statistics.median(n for _, n, _ in stats):.2f}, resampled {sum(r for _, _, r in stats)}")
PY
