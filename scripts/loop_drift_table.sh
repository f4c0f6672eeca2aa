#!/usr/bin/env bash
# Issue 21, the drift half of the must-show: loop closure on routes whose odometry drifts (ATE > 0.1 % of
# the path), revisiting the aliased campus several times. Per sequence, descriptor, gate and mode, one
# markdown row: path, odometry ATE (m and % of the path), ATE after loops, their ratio, TP / FP (committed
# loops judged at 2 m / 5 deg), revisit events found, FN, precision, recall (events), F1, hypothesis
# evaluation per frame and per keyframe, frames/s of the whole run. Then, per descriptor and gate, the
# deferred against immediate summary over all sequences: FP reduction and recall ratio.
# Usage: scripts/loop_drift_table.sh OUT_DIR
#   SEQS="handheld:101 handheld:102" (preset:seed[:duration_s]; presets below; never the training seeds
#   1-3 for reporting; default duration 250 s), DESCRIPTORS="scan-context std", GATES="off on", MODES="deferred immediate",
#   CONFIG=extra yaml appended to every run's config, PGFF=path of the binary.
# Presets (pgff simulate arguments; --clutter 1 = the realistic worlds of issue 20):
#   handheld: the campus walked with a handheld VLP-16 and a consumer IMU (BMI088); the route goes on
#     through the identical blocks and comes back to streets it has walked (route of 600 m).
#   vehicle: the campus driven with the default HDL-32E and 3DM-GX3-25 (route of 1500 m).
set -euo pipefail
out=${1:?output folder}
pgff=${PGFF:-$(dirname "$0")/../build/pgff}
mkdir -p "$out"
# shellcheck source=loop_gate_configs.sh
. "$(dirname "$0")/loop_gate_configs.sh"
# Mode deferred-4dof: deferred with 4-DoF loop edges (pose_graph.loop_tilt_information_scale).
write_loop_configs "$out" 4dof $'pose_graph:\n  loop_tilt_information_scale: 0.0001\n' "${CONFIG:-}"
rows="$out/rows.jsonl"
: > "$rows"
echo "| seq | descriptor | gate | mode | path m | ATE odom m | odom % path | ATE loops m | loops / odom |" \
  "TP | FP | events found/all | FN | precision | recall | F1 | eval ms/frame | ms/keyframe | frames/s |"
echo "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"
for entry in ${SEQS:-handheld:101 handheld:102}; do
  IFS=: read -r preset seed seconds <<< "$entry"
  seconds=${seconds:-250}
  case $preset in
    handheld)
      sim_args=(--world campus --trajectory handheld --sensor vlp16 --imu bmi088 --clutter 1
                --route-length 600)
      ;;
    vehicle) sim_args=(--world campus --vehicle --clutter 1 --route-length 1500) ;;
    *) echo "unknown preset $preset" >&2; exit 2 ;;
  esac
  seq="$out/seq_${preset}_${seed}_${seconds}s"
  [ -f "$seq/manifest.json" ] || nice "$pgff" -q simulate "${sim_args[@]}" --seed "$seed" --duration "$seconds" \
    --out "$seq" >/dev/null
  for descriptor in ${DESCRIPTORS:-scan-context std}; do
    for gate in ${GATES:-off on}; do
      for mode in ${MODES:-deferred immediate}; do
        res="$out/run_${preset}_${seed}_${seconds}s_${descriptor}_gate${gate}_${mode//-/}"
        config="$out/gate_$gate.yaml"
        [ "$mode" = deferred-4dof ] && config="$out/gate_${gate}_4dof.yaml"
        if [ ! -f "$res/eval.json" ]; then
          nice "$pgff" -q run "$seq" --threads "${THREADS:-1}" --loop "${mode%-4dof}" \
            --loop-descriptor "$descriptor" --config "$config" --out "$res" >/dev/null
          nice "$pgff" -q eval run "$res" --gt "$seq" >/dev/null
          rm -f "$res/map.ply"  # hundreds of MB on long routes; not needed for the table
        fi
        python3 - "$res" "$preset:$seed" "$descriptor" "$gate" "$mode" "$rows" <<'PY'
import json, sys
res, seq, descriptor, gate, mode, rows = sys.argv[1:]
e = json.load(open(res + "/eval.json")); r = json.load(open(res + "/run.json"))
lo, loop = e["loops"], r["loop"]
odo = e["odometry"]; ate = e["final"]["ate_se3_m"]["rmse"]; ate_odo = odo["ate_se3_m"]["rmse"]
path = odo["path_length_m"]; fps = r["counts"]["frames"] / r["wall_time_s"]
ms = loop["ms_per_frame"]
print(f"| {seq} | {descriptor} | {gate} | {mode} | {path:.0f} | {ate_odo:.3f} | {100 * ate_odo / path:.3f} | "
      f"{ate:.3f} | {ate / ate_odo:.2f} | {lo['true_positives']} | {lo['false_positives']} | "
      f"{lo['events_found']}/{lo['revisit_events']} | {lo['false_negatives']} | {lo['precision']:.2f} | "
      f"{lo['recall']:.2f} | {lo['f1']:.2f} | {ms['on_frame_mean']:.2f} | {ms['add_keyframe_mean']:.0f} | "
      f"{fps:.1f} |")
with open(rows, "a") as f:
    f.write(json.dumps({"seq": seq, "descriptor": descriptor, "gate": gate, "mode": mode,
                        "tp": lo["true_positives"], "fp": lo["false_positives"],
                        "found": lo["events_found"], "events": lo["revisit_events"]}) + "\n")
PY
      done
    done
  done
done
python3 - "$rows" <<'PY'
import json, sys
from collections import defaultdict
rows = [json.loads(l) for l in open(sys.argv[1])]
sums = defaultdict(lambda: defaultdict(int))
for r in rows:
    s = sums[(r["descriptor"], r["gate"], r["mode"])]
    for k in ("tp", "fp", "found", "events"):
        s[k] += r[k]
print()
print("| descriptor | gate | FP deferred / immediate | FP reduction | recall deferred / immediate | recall ratio |")
print("|---|---|---|---|---|---|")
for (descriptor, gate, mode), d in sorted(sums.items()):
    if mode != "deferred" or (descriptor, gate, "immediate") not in sums:
        continue
    i = sums[(descriptor, gate, "immediate")]
    red = 1 - d["fp"] / i["fp"] if i["fp"] > 0 else float("nan")
    rd = d["found"] / d["events"] if d["events"] else 0.0
    ri = i["found"] / i["events"] if i["events"] else 0.0
    ratio = rd / ri if ri > 0 else float("nan")
    print(f"| {descriptor} | {gate} | {d['fp']} / {i['fp']} | {100 * red:.0f} % | {rd:.2f} / {ri:.2f} | "
          f"{100 * ratio:.0f} % |")
PY
