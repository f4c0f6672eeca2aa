#!/usr/bin/env bash
# Issue 20: which realism candidate makes uniform LIO (FAST-LIO2-equivalent) drift as on real logs. For each
# variant and seed: simulate a vehicle route (every issue-19 error on), map it with `pgff run --method
# uniform --loop off`, measure the scene statistics of the same sequence (`pgff inspect --stats`), and print
# one markdown row: linear / planar / scattered / sparse fractions, ground residual, path, ATE and ATE / path
# (the paper's FAST-LIO2 on VBR: 0.05-0.11 %).
# Usage: scripts/realism_drift.sh OUT_DIR [ROUTE_M] [SEEDS] [VARIANTS]
#   ROUTE_M  route length (default 350; 1000 for the held-out kilometre)
#   SEEDS    default "1 2 3" (training seeds; held-out 101 102 only for the final check)
#   VARIANTS default "c1 c2"; each is a name from the table below. WORLDS="open campus" (default),
#   PGFF=binary (default build/pgff). Runs and each sequence's manifest and ground truth are kept in OUT_DIR
#   and reused when present; the scans and world mesh (1.5 GB per 350 m route, 3 GB per km) are deleted
#   once measured unless KEEP_SCANS=1.
set -euo pipefail
out=${1:?output folder}
route=${2:-350}
seeds=${3:-"1 2 3"}
variants=${4:-"c1 c2"}
pgff=${PGFF:-$(dirname "$0")/../build/pgff}
mkdir -p "$out"
declare -A flags=(
  [c0]="--clutter 0"
  [c1]="--clutter 1"
  [c2]="--clutter 2"
  [c1_noplat]="--clutter 1 --no-platform-errors"
  [c1_noimu]="--clutter 1 --no-imu-errors"
  [c1_bmi]="--clutter 1 --imu bmi088"
  [c1_timing]="--clutter 1 --clock-drift-ppm 30 --sweep-stamp-jitter 0.001"
  [c1_crowd]="--clutter 1 --crowd-fraction 0.1"
  [c1_rough]="--clutter 1 --world-param surface_roughness_m=0.08 --world-param ground_roughness_m=0.3"
)
echo "| world | variant | seed | linear | planar | scattered | sparse | ground res. m | path m | ATE m | ATE / path % |"
echo "|---|---|---|---|---|---|---|---|---|---|---|"
for world in ${WORLDS:-open campus}; do
  for variant in $variants; do
    [ -n "${flags[$variant]+x}" ] || { echo "unknown variant $variant (known: ${!flags[*]})" >&2; exit 2; }
    for seed in $seeds; do
      seq="$out/seq_${world}_${route}_${variant}_${seed}"
      res="$out/run_${world}_${route}_${variant}_${seed}"
      # shellcheck disable=SC2086
      [ -f "$seq/manifest.json" ] || nice "$pgff" -q simulate --world "$world" --vehicle --route-length "$route" \
        --seed "$seed" ${flags[$variant]} --out "$seq" >/dev/null
      [ -f "$res/run.json" ] || nice "$pgff" -q run "$seq" --method uniform --loop off --out "$res" >/dev/null
      [ -f "$res/stats.json" ] || nice "$pgff" inspect --stats --json --quiet "$seq" --stride 25 >"$res/stats.json"
      [ "${KEEP_SCANS:-0}" = 1 ] || rm -rf "$seq/scans" "$seq/world.ply" "$seq/imu.csv"
      python3 - "$res" "$world" "$variant" "$seed" <<'PY'
import json, sys
res, world, variant, seed = sys.argv[1:]
m = json.load(open(res + "/run.json"))["metrics"]
s = json.load(open(res + "/stats.json"))["scalars"]
f = lambda k, d=3: "-" if s[k]["median"] is None else f"{s[k]['median']:.{d}f}"
path, ate = m["path_length_m"], m["ate_se3_m"]["rmse"]
print(f"| {world} | {variant} | {seed} | {f('linear_fraction', 2)} | {f('planar_fraction', 2)} | "
      f"{f('scattered_fraction')} | {f('sparse_fraction')} | {f('ground_residual_rms_m')} | {path:.0f} | "
      f"{ate:.3f} | {100 * ate / path:.4f} |")
PY
    done
  done
done
