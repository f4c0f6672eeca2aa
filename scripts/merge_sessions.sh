#!/usr/bin/env bash
# Multi-session merge cost and accuracy (issue 24): the sessions of test_merge_e2e (three LIO sessions of
# one campus with their own seeds, routes and start points, and one of another world), each simulated and
# mapped once, then `pgff merge` of the first 2, 3 and 4 of them, with wall and CPU time of each merge
# (the CPU time is the figure to compare on a shared machine) and the pairs' counts from merge.json.
# Usage: scripts/merge_sessions.sh OUT_DIR [DURATION_S]      PGFF=path of the binary
set -euo pipefail
out=${1:?output folder}
duration=${2:-30}
pgff=${PGFF:-$(dirname "$0")/../build/pgff}
mkdir -p "$out"
sims=(
  "--world campus --world-seed 7 --seed 1 --duration $duration"
  "--world campus --world-seed 7 --seed 2 --duration $((duration + 5)) --route-start 12"
  "--world campus --world-seed 7 --seed 3 --duration $duration --route-reverse --route-start 499"
  "--world mixed --world-seed 8 --seed 4 --duration 15"
)
for k in 0 1 2 3; do
  [[ -f "$out/run$k/run.json" ]] && continue
  # shellcheck disable=SC2086
  "$pgff" --quiet simulate ${sims[$k]} --out "$out/sim$k"
  "$pgff" --quiet run "$out/sim$k" --out "$out/run$k"
done
echo "| sessions | wall s | CPU s (user+sys) | registrations | clouds prepared | merge.json timing (load / place recognition / graph) |"
echo "|---|---|---|---|---|---|"
for n in 2 3 4; do
  dirs=()
  for ((k = 0; k < n; ++k)); do dirs+=("$out/run$k"); done
  /usr/bin/time -f "%e %U %S" -o "$out/time$n.txt" "$pgff" --quiet merge "${dirs[@]}" --out "$out/merged$n" > /dev/null
  read -r wall user sys < "$out/time$n.txt"
  python3 - "$out/merged$n/merge.json" "$n" "$wall" "$user" "$sys" <<'PY'
import json, sys
m = json.load(open(sys.argv[1])); t = m["timing_s"]
regs = sum(p["verifications"] for p in m["pairs"])
cpu = float(sys.argv[4]) + float(sys.argv[5])
print(f"| {sys.argv[2]} | {float(sys.argv[3]):.1f} | {cpu:.1f} | {regs} | {m['registration_clouds_prepared']} | "
      f"{t['load']:.1f} / {t['place_recognition']:.1f} / {t['pose_graph']:.2f} |")
PY
done
