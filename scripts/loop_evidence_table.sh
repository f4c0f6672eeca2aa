#!/usr/bin/env bash
# Issue 21: deferred against immediate loop closure on held-out simulated sequences, per descriptor and
# with the odometry gate off (the paper's setting) and on. One markdown row per run:
#   TP / FP (committed hypotheses judged against ground truth: 2 m / 5 deg), revisit events found / missed,
#   precision, recall (events), F1, ATE after loops and of the odometry alone, mean active hypotheses,
#   mean time to commitment, mean hypothesis evaluation (LoopCloser::OnFrame) per frame.
# Variants ("deferred-geom": the odometry prior on T_rel off, so only the residuals' evidence decides).
# Usage: scripts/loop_evidence_table.sh OUT_DIR [DURATION_S]
#   SEQS="campus:101 campus:102 bays:101:150" (default; world:seed[:duration_s], never the training seeds
#   1-3; bays walks slowly, and its first aliased candidates come after about 90 s),
#   DESCRIPTORS="scan-context" (or "scan-context std"), GATES="off on",
#   MODES="deferred deferred-geom immediate", PGFF=path of the binary.
# The calibration (params.h, evidence block) came from campus seeds 1-2; keep those out of SEQS.
set -euo pipefail
out=${1:?output folder}
duration=${2:-70}
pgff=${PGFF:-$(dirname "$0")/../build/pgff}
mkdir -p "$out"
# One config file per (gate, odometry prior): `pgff run` takes a single --config.
# shellcheck source=loop_gate_configs.sh
. "$(dirname "$0")/loop_gate_configs.sh"
write_loop_configs "$out" geom $'hypotheses:\n  prior_odometry_drift_fraction: 0\n'
echo "| seq | descriptor | gate | mode | TP | FP | events found/all | FN | precision | recall | F1 |" \
  "ATE loops m | ATE odom m | mean active | commit s | eval ms/frame |"
echo "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"
for entry in ${SEQS:-campus:101 campus:102 bays:101:150}; do
  IFS=: read -r world seed seconds <<< "$entry"
  seconds=${seconds:-$duration}
  seq="$out/seq_${world}_${seed}_${seconds}s"
  vehicle=""
  [ "$world" = campus ] && vehicle="--vehicle"
  # shellcheck disable=SC2086
  [ -f "$seq/manifest.json" ] || nice "$pgff" -q simulate --world "$world" $vehicle --seed "$seed" \
    --duration "$seconds" --out "$seq" >/dev/null
  for descriptor in ${DESCRIPTORS:-scan-context}; do
    for gate in ${GATES:-off on}; do
      for mode in ${MODES:-deferred deferred-geom immediate}; do
        res="$out/run_${world}_${seed}_${seconds}s_${descriptor}_gate${gate}_${mode}"
        config="$out/gate_$gate.yaml"
        [ "$mode" = deferred-geom ] && config="$out/gate_${gate}_geom.yaml"
        if [ ! -f "$res/eval.json" ]; then
          nice "$pgff" -q run "$seq" --loop "${mode%-geom}" --loop-descriptor "$descriptor" \
            --config "$config" --out "$res" >/dev/null
          nice "$pgff" -q eval run "$res" --gt "$seq" >/dev/null
        fi
        python3 - "$res" "$world:$seed" "$descriptor" "$gate" "$mode" <<'PY'
import json, sys
res, seq, descriptor, gate, mode = sys.argv[1:]
e = json.load(open(res + "/eval.json")); r = json.load(open(res + "/run.json"))
lo, loop = e["loops"], r["loop"]
ate = e["final"]["ate_se3_m"]["rmse"]; odo = e["odometry"]["ate_se3_m"]["rmse"]
print(f"| {seq} | {descriptor} | {gate} | {mode} | {lo['true_positives']} | {lo['false_positives']} | "
      f"{lo['events_found']}/{lo['revisit_events']} | {lo['false_negatives']} | {lo['precision']:.2f} | "
      f"{lo['recall']:.2f} | {lo['f1']:.2f} | {ate:.4f} | {odo:.4f} | {loop['mean_active_hypotheses']:.2f} | "
      f"{loop['mean_seconds_to_commit']:.2f} | {loop['ms_per_frame']['on_frame_mean']:.2f} |")
PY
      done
    done
  done
done
