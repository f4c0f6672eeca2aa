#!/usr/bin/env bash
# Issue 22: simulate one degenerate or easy world and run it with several weightings (LIO and LiDAR-only),
# for scripts/degenerate_accuracy_table.py.
#
#   scripts/degenerate_accuracy_runs.sh ROOT WORLD SEED VARIANT...
#
# WORLD: tunnel | field | bays (vehicle, whole route) | corridor (40 s walk) | campus (40 s drive); every
# world with --clutter 1 and the simulator's default sensor and platform errors (paper-sim's "realistic").
# VARIANT: uniform pgff gnc pgff-gnc uniform-lo pgff-lo, or NAME=CONFIG.yaml[:lo] (pgff with that config,
# :lo in LiDAR-only mode). Writes ROOT/WORLD-sSEED/sim (removed after the runs unless KEEP_SIM=1) and
# ROOT/WORLD-sSEED/VARIANT/ (the run folder without map.ply). PGFF=path to the binary (build/pgff).
set -euo pipefail
root=$1 world=$2 seed=$3
shift 3
pgff=${PGFF:-build/pgff}
dir=$root/$world-s$seed
mkdir -p "$dir"
case $world in
  tunnel | field | bays) sim_args=(--trajectory vehicle --vehicle) ;;
  corridor) sim_args=(--trajectory walking --duration 40) ;;
  campus) sim_args=(--trajectory vehicle --vehicle --duration 40) ;;
  *) echo "unknown world $world" >&2; exit 2 ;;
esac
if [[ ! -f $dir/sim/manifest.json ]]; then
  nice "$pgff" simulate --world "$world" "${sim_args[@]}" --clutter 1 --seed "$seed" --out "$dir/sim" --quiet
fi
for variant in "$@"; do
  name=${variant%%=*}
  [[ -f $dir/$name/odometry_tum.txt ]] && continue
  args=()
  case $variant in
    uniform | pgff | gnc | pgff-gnc) args=(--method "$variant") ;;
    uniform-lo | pgff-lo) args=(--method "${variant%-lo}" --mode lidar-only) ;;
    *=*)
      spec=${variant#*=}
      args=(--method pgff --config "${spec%:lo}")
      [[ $spec == *:lo ]] && args+=(--mode lidar-only)
      ;;
    *) echo "unknown variant $variant" >&2; exit 2 ;;
  esac
  nice "$pgff" run "$dir/sim" "${args[@]}" --loop off --threads 1 --out "$dir/$name" --overwrite --quiet
  rm -f "$dir/$name/map.ply"
done
[[ ${KEEP_SIM:-0} == 1 ]] || rm -rf "$dir/sim/scans"
