#!/usr/bin/env bash
# Peak RSS of `pgff run` over a long simulated sequence (issue 25): simulate once (vlp16, corridor walk,
# 10 Hz), then map its first 1k, 5k and 10k frames and print /usr/bin/time's maximum resident set size. The
# memory should be bounded by the map limits and grow with the frames only by the trajectory itself.
# Usage: scripts/rss_long_run.sh [PGFF_BINARY] [WORK_DIR] [FRAMES...]   (the sequence takes ~7 GB for 10k)
set -euo pipefail
pgff=${1:-build/pgff}
work=${2:-$(mktemp -d /tmp/pgff_rss.XXXX)}
shift $(( $# > 2 ? 2 : $# )) || true
counts=("${@:-1000 5000 10000}")
read -r -a counts <<< "${counts[*]}"
max=0
for n in "${counts[@]}"; do (( n > max )) && max=$n; done
seq_dir="$work/seq"
# A 1.33 m/s walk covers 0.13 m per 10 Hz frame: 0.15 m of route per frame.
if [[ ! -f "$seq_dir/manifest.json" ]]; then
  nice "$pgff" -q simulate --world corridor --sensor vlp16 --duration $(( max / 10 + 1 )) \
    --route-length $(( max * 15 / 100 )) --threads 2 --out "$seq_dir"
fi
echo "frames  peak_rss_MB  wall_s  map_points  poses"
for n in "${counts[@]}"; do
  out="$work/run_$n"
  /usr/bin/time -v -o "$work/time_$n.txt" nice "$pgff" -q run "$seq_dir" --frames "0:$n" --loop off \
    --overwrite --out "$out" > "$work/run_$n.log" 2>&1 || true
  rss_kb=$(awk -F': ' '/Maximum resident set size/ {print $2}' "$work/time_$n.txt")
  wall=$(awk -F': ' '/Elapsed \(wall clock\)/ {print $2}' "$work/time_$n.txt")
  python3 - "$out/run.json" "$n" "$rss_kb" "$wall" <<'PY'
import json, sys
run = json.load(open(sys.argv[1]))
print(f"{sys.argv[2]:>6}  {int(sys.argv[3]) / 1024:11.1f}  {sys.argv[4]:>6}  {run['map'].get('points', 0):>10}"
      f"  {run['counts']['poses']:>5}  status {run['status']}")
PY
done
