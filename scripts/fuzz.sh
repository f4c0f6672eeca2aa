#!/usr/bin/env bash
# Builds the libFuzzer harnesses of fuzz/ (clang, ASan + UBSan) in build-fuzz/ and runs each for a given
# time, niced. Not part of scripts/test.sh. Corpora live in build-fuzz/corpus/<harness>/ (seeded from
# ../shared/data and pgff's own writers, grown by the runs), crashes in build-fuzz/crashes/<harness>/,
# logs in build-fuzz/logs/; the table of executions and coverage goes to stdout and build-fuzz/fuzz_report.txt.
#
#   scripts/fuzz.sh [--time S] [--harness NAME]... [--smoke] [--no-build]
#     --time S       seconds per harness (default 60)
#     --harness NAME only this harness (repeatable; default: all of fuzz/harnesses.cmake)
#     --smoke        3 s per harness, corpus from seeds only; exits 1 if any harness found something
#     --no-build     use the harnesses already built
# Environment: PGFF_SHARED_DATA_DIR (default ../shared/data), PGFF_JOBS (build jobs, default 2),
# PGFF_FUZZ_DIR (default ./build-fuzz).
set -euo pipefail
cd "$(dirname "$0")/.."
ROOT=$(pwd)

TIME=60
HARNESSES=()
SMOKE=0
BUILD=1
while [ $# -gt 0 ]; do
  case "$1" in
    --time) TIME="$2"; shift 2 ;;
    --harness) HARNESSES+=("$2"); shift 2 ;;
    --smoke) SMOKE=1; TIME=3; shift ;;
    --no-build) BUILD=0; shift ;;
    *) echo "fuzz.sh: unknown argument '$1' (see the comment at the top of scripts/fuzz.sh)" >&2; exit 2 ;;
  esac
done

OUT=${PGFF_FUZZ_DIR:-$ROOT/build-fuzz}
DATA=${PGFF_SHARED_DATA_DIR:-$ROOT/../shared/data}
if [ ${#HARNESSES[@]} -eq 0 ]; then
  mapfile -t HARNESSES < <(sed -n 's/^pgff_add_fuzzer(NAME \([a-z0-9_]*\).*/\1/p' fuzz/harnesses.cmake)
fi

# -max_len per format: room for a few records or packets, small enough to stay fast.
max_len() {
  case "$1" in
    ros2_sqlite) echo 1048576 ;;
    ouster_packets) echo 131072 ;;
    rosbag1|mcap|pcap|velodyne_calibration|ouster_metadata|cloud_file|config) echo 65536 ;;
    velodyne) echo 16384 ;;
    *) echo 8192 ;;
  esac
}

if [ "$BUILD" -eq 1 ]; then
  command -v clang++ >/dev/null || { echo "fuzz.sh: clang++ not found (scripts/install_deps.sh)" >&2; exit 1; }
  launcher=()
  if command -v ccache >/dev/null; then
    launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache)
  fi
  # Debug without -g: assertions stay on (NDEBUG unset), -O1 as libFuzzer recommends; line tables come
  # from fuzz/CMakeLists.txt.
  cmake -S . -B "$OUT" -DCMAKE_BUILD_TYPE=Debug -DCMAKE_CXX_FLAGS_DEBUG=-O1 -DCMAKE_C_FLAGS_DEBUG=-O1 \
    -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_C_COMPILER=clang -DPGFF_BUILD_FUZZERS=ON -DPGFF_BUILD_TESTS=OFF \
    -DPGFF_BUILD_BENCHMARKS=OFF "${launcher[@]}" >"$OUT.configure.log" 2>&1 \
    || { tail -n 20 "$OUT.configure.log" >&2; exit 1; }
  targets=(fuzz_make_seeds)
  for h in "${HARNESSES[@]}"; do targets+=("fuzz_$h"); done
  nice cmake --build "$OUT" -j"${PGFF_JOBS:-2}" --target "${targets[@]}"
fi

mkdir -p "$OUT/corpus" "$OUT/crashes" "$OUT/logs"
"$OUT/fuzz/fuzz_make_seeds" "$DATA" "$OUT/corpus"
python3 fuzz/seeds.py "$DATA" "$OUT/corpus" "$ROOT"

report="$OUT/fuzz_report.txt"
printf '%-22s %9s %12s %8s %8s %8s  %s\n' harness max_len executions exec/s cov ft found | tee "$report"
found_any=0
total=0
for h in "${HARNESSES[@]}"; do
  corpus="$OUT/corpus/$h"
  mkdir -p "$corpus" "$OUT/crashes/$h"
  if [ "$SMOKE" -eq 1 ]; then
    corpus_args=("$(mktemp -d)" "$corpus")  # new units go to a scratch folder; the seeds stay as they are
  else
    corpus_args=("$corpus")
  fi
  log="$OUT/logs/$h.log"
  set +e
  nice "$OUT/fuzz/fuzz_$h" "${corpus_args[@]}" -max_total_time="$TIME" -max_len="$(max_len "$h")" \
    -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 -artifact_prefix="$OUT/crashes/$h/" >"$log" 2>&1
  rc=$?
  set -e
  # A harness that fails on its seed corpus prints no cov/ft line: grep's status must not end the script.
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -n 1 || true)
  speed=$(sed -n 's/^stat::average_exec_per_sec: *//p' "$log" | tail -n 1 || true)
  cov=$(grep -o 'cov: [0-9]*' "$log" | tail -n 1 | cut -d' ' -f2 || true)
  ft=$(grep -o 'ft: [0-9]*' "$log" | tail -n 1 | cut -d' ' -f2 || true)
  found="-"
  if [ "$rc" -ne 0 ]; then
    found=$(grep -o -m1 -E 'ERROR: (AddressSanitizer|UndefinedBehaviorSanitizer|libFuzzer): [a-z-]*|runtime error|terminate called|SUMMARY: [A-Za-z]*: [a-z-]*' "$log" | head -n 1 || true)
    found="${found:-exit $rc} (see $log)"
    found_any=1
  fi
  total=$((total + ${execs:-0}))
  printf '%-22s %9s %12s %8s %8s %8s  %s\n' "$h" "$(max_len "$h")" "${execs:-0}" "${speed:-0}" "${cov:-?}" \
    "${ft:-?}" "$found" | tee -a "$report"
done
printf '%-22s %9s %12s\n' total "" "$total" | tee -a "$report"
if [ "$SMOKE" -eq 1 ] && [ "$found_any" -eq 1 ]; then exit 1; fi
exit 0
