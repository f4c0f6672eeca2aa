#!/usr/bin/env bash
# Peak RSS of `pgff run` over a long simulated sequence (issue 25): simulate once (vlp16, 10 Hz, a walk of
# the campus world that goes on through its 6x6 street grid, so it keeps revisiting a bounded area), then
# map its first N frames for each N asked and print /usr/bin/time's maximum resident set size with what the
# map and the keyframe store hold (run.json). The memory should be bounded by the map limits
# (mapping.max_points, keyframes.store_memory_mb, the local map's radius) and grow with the frames only by
# the trajectory itself.
# Usage: scripts/rss_long_run.sh [PGFF_BINARY] [WORK_DIR] [FRAMES...]   (default 1000 5000 10000; the
#        10k-frame sequence takes ~5 GB)
# Env: PGFF_RSS_WORLD (campus; corridor walks a new straight corridor, so its map grows with the route),
#      PGFF_RSS_LOOP (off; deferred adds loop closure), PGFF_RSS_SEED (1), PGFF_RSS_CONFIG (a YAML file passed
#      as --config, e.g. a smaller global_map.max_points or keyframes.store_memory_mb; its name tags the runs).
set -euo pipefail
pgff=${1:-build/pgff}
work=${2:-$(mktemp -d /tmp/pgff_rss.XXXX)}
shift $(( $# > 2 ? 2 : $# )) || true
counts=("${@:-1000 5000 10000}")
read -r -a counts <<< "${counts[*]}"
world=${PGFF_RSS_WORLD:-campus}
loop=${PGFF_RSS_LOOP:-off}
seed=${PGFF_RSS_SEED:-1}
config=${PGFF_RSS_CONFIG:-}
config_args=()
tag="${world}_${loop}"
if [[ -n "$config" ]]; then
  config_args=(--config "$config")
  tag="${tag}_$(basename "$config" .yaml)"
fi
max=0
for n in "${counts[@]}"; do (( n > max )) && max=$n; done
seq_dir="$work/seq_${world}_$seed"
# A 1.33 m/s walk covers 0.13 m per 10 Hz frame: 0.15 m of route per frame leaves room for the stops.
if [[ ! -f "$seq_dir/manifest.json" ]]; then
  nice "$pgff" -q simulate --world "$world" --sensor vlp16 --seed "$seed" --duration $(( max / 10 + 1 )) \
    --route-length $(( max * 15 / 100 )) --threads 2 --out "$seq_dir"
fi
echo "world $world, loop $loop, seed $seed, config ${config:-defaults}"
echo "frames  peak_rss_MB  wall    map_points  accumulator_MB  store_MB  spilled  spilled_MB  poses  status"
for n in "${counts[@]}"; do
  out="$work/run_${tag}_$n"
  /usr/bin/time -v -o "$work/time_${tag}_$n.txt" nice "$pgff" -q run "$seq_dir" --frames "0:$n" \
    --loop "$loop" "${config_args[@]}" --overwrite --out "$out" > "$work/run_${tag}_$n.log" 2>&1 || true
  rss_kb=$(awk -F': ' '/Maximum resident set size/ {print $2}' "$work/time_${tag}_$n.txt")
  wall=$(awk -F': ' '/Elapsed \(wall clock\)/ {print $2}' "$work/time_${tag}_$n.txt")
  python3 - "$out/run.json" "$n" "$rss_kb" "$wall" <<'PY'
import json, sys
run = json.load(open(sys.argv[1]))
m = run.get("map", {})
mb = lambda key: m.get(key, 0) / 2**20
print(f"{sys.argv[2]:>6}  {int(sys.argv[3]) / 1024:11.1f}  {sys.argv[4]:>7}  {m.get('points', 0):>10}"
      f"  {mb('accumulator_bytes'):14.1f}  {mb('keyframe_store_bytes'):8.1f}  {m.get('keyframe_store_spilled', 0):>7}"
      f"  {mb('keyframe_store_spilled_bytes'):10.1f}  {run['counts']['poses']:>5}  {run['status']}")
PY
done
