# Sourced by scripts/loop_drift_table.sh and scripts/loop_evidence_table.sh (issue 21): one `pgff run`
# config per odometry gate and per variant, since a run takes a single --config.
# write_loop_configs OUT VARIANT YAML [EXTRA]: OUT/gate_off.yaml and OUT/gate_on.yaml (gate off = the
# paper's setting, fraction 0; on = 0.05), each followed by the file EXTRA if given; and
# OUT/gate_{off,on}_VARIANT.yaml, the same plus the YAML text.
write_loop_configs() {
  local out=$1 variant=$2 yaml=$3 extra=${4:-} gate fraction
  for gate in off on; do
    fraction=0
    [ "$gate" = on ] && fraction=0.05
    printf 'loop_verification:\n  odometry_gate_fraction: %s\n' "$fraction" > "$out/gate_$gate.yaml"
    if [ -n "$extra" ]; then cat "$extra" >> "$out/gate_$gate.yaml"; fi
    cp "$out/gate_$gate.yaml" "$out/gate_${gate}_$variant.yaml"
    printf '%s' "$yaml" >> "$out/gate_${gate}_$variant.yaml"
  done
}
