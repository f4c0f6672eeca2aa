#!/usr/bin/env bash
# Builds the libFuzzer harnesses of fuzz/ (clang, ASan + UBSan) and runs each for a given time, niced, a
# few at once. Not part of scripts/test.sh's default run (PGFF_FUZZ_SMOKE=1 adds the smoke run; CI sets it).
# Corpora live in <dir>/corpus/<harness>/ (seeded from ../shared/data and pgff's own writers, grown by the
# full runs), crashes in <dir>/crashes/<harness>/, logs in <dir>/logs/; the table of executions and
# coverage goes to stdout and <dir>/fuzz_report.txt. See fuzz/README.md.
#
#   scripts/fuzz.sh [--time S] [--harness NAME]... [--smoke] [--no-build] [--clean]
#     --time S       seconds per harness (default 60); one binary per harness (fuzz/fuzz_<name>)
#     --harness NAME only this harness (repeatable; default: all of fuzz/harnesses.cmake)
#     --smoke        a fixed number of inputs per harness (smoke_runs below: about 3 s each here) with a
#                    fixed mutation seed, from the seeds alone (new inputs are dropped): a machine's speed
#                    no longer decides how far the run goes (a time limit made CI run further than a local
#                    check and find what the check had not). Every harness from one binary
#                    (fuzz/all/fuzz_all: one link), in its own folder; exits 1 if any harness found
#                    something, after printing the end of its log and the input (base64, up to 16 KB)
#     --no-build     use the harnesses already built
#     --clean        remove the folder at the end when nothing was found (kept, with the findings, otherwise)
# Environment: PGFF_SHARED_DATA_DIR (default ../shared/data), PGFF_JOBS (build jobs and harnesses run at
# once, default 2), PGFF_FUZZ_DIR (default ./build-fuzz, ./build-fuzz-smoke with --smoke), PGFF_FUZZ_TMPDIR
# (where the harnesses write each input as a file; default <dir>/scratch/tmp; a tmpfs such as /dev/shm makes
# the file-reading harnesses faster on a slow disk).
set -euo pipefail
cd "$(dirname "$0")/.."
ROOT=$(pwd)

TIME=60
HARNESSES=()
SMOKE=0
BUILD=1
CLEAN=0
while [ $# -gt 0 ]; do
  case "$1" in
    --time) TIME="$2"; shift 2 ;;
    --harness) HARNESSES+=("$2"); shift 2 ;;
    --smoke) SMOKE=1; TIME=60; shift ;;  # the smoke's time is only a guard; smoke_runs sets its length
    --no-build) BUILD=0; shift ;;
    --clean) CLEAN=1; shift ;;
    *) echo "fuzz.sh: unknown argument '$1' (see the comment at the top of scripts/fuzz.sh)" >&2; exit 2 ;;
  esac
done

if [ "$SMOKE" -eq 1 ]; then OUT=${PGFF_FUZZ_DIR:-$ROOT/build-fuzz-smoke}; else OUT=${PGFF_FUZZ_DIR:-$ROOT/build-fuzz}; fi
DATA=${PGFF_SHARED_DATA_DIR:-$ROOT/../shared/data}
JOBS=${PGFF_JOBS:-2}
ALL_HARNESSES=()
mapfile -t ALL_HARNESSES < <(sed -n 's/^pgff_add_fuzzer(NAME \([a-z0-9_]*\).*/\1/p' fuzz/harnesses.cmake)
if [ ${#HARNESSES[@]} -eq 0 ]; then HARNESSES=("${ALL_HARNESSES[@]}"); fi
# The smoke run's harnesses are symlinks to fuzz_all (all_fuzzer.cc runs the one it is called as).
if [ "$SMOKE" -eq 1 ]; then BIN="$OUT/fuzz/all"; else BIN="$OUT/fuzz"; fi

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

# Inputs per harness in the smoke run (seed replays included): about 3 s each on this machine kind,
# measured with -max_total_time=3 (docs/RESULTS.md, issue 25).
smoke_runs() {
  case "$1" in
    ros2_sqlite|ouster_packets) echo 200 ;;
    rosbag1|velodyne) echo 3000 ;;
    ros1_msgs|cdr_msgs) echo 100000 ;;
    config) echo 15000 ;;
    *) echo 6000 ;;
  esac
}

build() {
  command -v clang++ >/dev/null || { echo "fuzz.sh: clang++ not found (scripts/install_deps.sh)" >&2; exit 1; }
  local launcher=()
  if command -v ccache >/dev/null; then
    launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache)
  fi
  # Debug without -g: assertions stay on (NDEBUG unset), -O1 as libFuzzer recommends; line tables come
  # from fuzz/CMakeLists.txt. The smoke build compiles in unity batches, for a cold build CI can afford
  # (-O0 would save another third of the compile time but runs the readers several times slower).
  local unity=OFF
  if [ "$SMOKE" -eq 1 ]; then unity=ON; fi
  # The source and build folders mapped to fixed names (-ffile-prefix-map) in __FILE__ and the line
  # tables. (The binary still depends on the clone's folder: ASan's global metadata names the sources.)
  local flags="-O1 -ffile-prefix-map=$ROOT=src -ffile-prefix-map=$OUT=build"
  cmake -S . -B "$OUT" -DCMAKE_BUILD_TYPE=Debug -DCMAKE_CXX_FLAGS_DEBUG="$flags" -DCMAKE_C_FLAGS_DEBUG="$flags" \
    -DPGFF_FUZZ_UNITY_BUILD=$unity -DCMAKE_CXX_COMPILER=clang++ \
    -DCMAKE_C_COMPILER=clang -DPGFF_BUILD_FUZZERS=ON -DPGFF_BUILD_TESTS=OFF -DPGFF_BUILD_BENCHMARKS=OFF \
    -DPGFF_BUILD_VIEWER=OFF "${launcher[@]}" >"$OUT.configure.log" 2>&1 \
    || { tail -n 20 "$OUT.configure.log" >&2; exit 1; }
  # One target per build: the Makefile generator builds several --target goals one after the other.
  local targets=()
  if [ "$SMOKE" -eq 1 ]; then
    targets=(fuzz_all)
  elif [ ${#HARNESSES[@]} -eq ${#ALL_HARNESSES[@]} ]; then
    targets=(fuzzers)
  else
    targets=(fuzz_make_seeds)
    for h in "${HARNESSES[@]}"; do targets+=("fuzz_$h"); done
  fi
  nice cmake --build "$OUT" -j"$JOBS" --target "${targets[@]}"
}

# One harness into logs/<h>.log and its exit status into logs/<h>.rc.
run_one() {
  local h=$1 corpus_args=("$OUT/corpus/$1") rc=0
  mkdir -p "$OUT/corpus/$h" "$OUT/crashes/$h"
  local seed_args=()
  if [ "$SMOKE" -eq 1 ]; then
    mkdir -p "$OUT/scratch/$h"
    corpus_args=("$OUT/scratch/$h" "$OUT/corpus/$h")  # new units go to scratch; the seeds stay as they are
    # A fixed mutation seed and a fixed number of inputs: the same binary runs the same inputs (measured:
    # identical tables in 17 of 18 harnesses over two runs). A build in another folder is a different
    # binary (ASan's metadata holds the source paths) and mutates differently; so a CI finding prints its
    # input. Finding new bugs is the job of the long runs.
    seed_args=(-seed=1 -runs="$(smoke_runs "$h")")
  fi
  # The harnesses' scratch files (fuzz_input.h) go under the folder: a crash ends the process before its
  # exit handler removes them.
  mkdir -p "${PGFF_FUZZ_TMPDIR:-$OUT/scratch/tmp}"
  local scratch_env=() launch=()
  if [ "$SMOKE" -eq 1 ]; then
    # The same inputs for the same binary: libFuzzer's mutations follow the coverage, which also depends
    # on addresses (ASLR) and on the length of the scratch path; so no ASLR, and a scratch path whose
    # length does not depend on the clone's location or the process id.
    scratch_env=(PGFF_FUZZ_SCRATCH="$SMOKE_SCRATCH/$h")
    launch=("${NO_ASLR[@]}")
  fi
  env TMPDIR="${PGFF_FUZZ_TMPDIR:-$OUT/scratch/tmp}" "${scratch_env[@]}" nice "${launch[@]}" "$BIN/fuzz_$h" "${corpus_args[@]}" "${seed_args[@]}" -max_total_time="$TIME" -max_len="$(max_len "$h")" \
    -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 -artifact_prefix="$OUT/crashes/$h/" \
    >"$OUT/logs/$h.log" 2>&1 || rc=$?
  echo "$rc" >"$OUT/logs/$h.rc"
}

# One row of the table; returns 1 when the harness found something.
report_row() {
  local h=$1 log="$OUT/logs/$1.log" rc execs speed cov ft found="-"
  rc=$(cat "$OUT/logs/$h.rc")
  # A harness that fails on its seed corpus prints no cov/ft line: grep's status must not end the script.
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -n 1 || true)
  speed=$(sed -n 's/^stat::average_exec_per_sec: *//p' "$log" | tail -n 1 || true)
  cov=$(grep -o 'cov: [0-9]*' "$log" | tail -n 1 | cut -d' ' -f2 || true)
  ft=$(grep -o 'ft: [0-9]*' "$log" | tail -n 1 | cut -d' ' -f2 || true)
  if [ "$rc" -ne 0 ]; then
    found=$(grep -o -m1 -E 'ERROR: (AddressSanitizer|UndefinedBehaviorSanitizer|libFuzzer): [a-z-]*|runtime error|terminate called|SUMMARY: [A-Za-z]*: [a-z-]*' "$log" | head -n 1 || true)
    found="${found:-exit $rc} (see $log)"
  fi
  total=$((total + ${execs:-0}))
  printf '%-22s %9s %12s %8s %8s %8s  %s\n' "$h" "$(max_len "$h")" "${execs:-0}" "${speed:-0}" "${cov:-?}" \
    "${ft:-?}" "$found"
  [ "$rc" -eq 0 ]
}

started=$SECONDS
if [ "$BUILD" -eq 1 ]; then build; fi
built=$SECONDS
rm -rf "$OUT/logs" "$OUT/scratch"
mkdir -p "$OUT/corpus" "$OUT/crashes" "$OUT/logs"
"$BIN/fuzz_make_seeds" "$DATA" "$OUT/corpus"
python3 fuzz/seeds.py "$DATA" "$OUT/corpus" "$ROOT"

NO_ASLR=()
SMOKE_SCRATCH=""
if [ "$SMOKE" -eq 1 ]; then
  if setarch -R true 2>/dev/null; then
    NO_ASLR=(setarch -R)
  else
    echo "fuzz.sh: setarch -R is refused here; the smoke run's inputs may differ from another machine's" >&2
  fi
  SMOKE_SCRATCH=$(mktemp -d /tmp/pgff-smoke-XXXXXXXX)
fi
running=0
for h in "${HARNESSES[@]}"; do
  if [ "$running" -ge "$JOBS" ]; then wait -n; running=$((running - 1)); fi
  run_one "$h" &
  running=$((running + 1))
done
wait
rm -rf "$OUT/scratch"
if [ -n "$SMOKE_SCRATCH" ]; then rm -rf "$SMOKE_SCRATCH"; fi

report="$OUT/fuzz_report.txt"
failed=()
total=0
{
  printf '%-22s %9s %12s %8s %8s %8s  %s\n' harness max_len executions exec/s cov ft found
  for h in "${HARNESSES[@]}"; do report_row "$h" || failed+=("$h"); done
  printf '%-22s %9s %12s\n' total "" "$total"
} >"$report"
cat "$report"
echo "fuzz.sh: build $((built - started)) s, seeds and runs $((SECONDS - built)) s (wall)"
for h in "${failed[@]}"; do
  echo "--- fuzz_$h found something; the end of $OUT/logs/$h.log (input in $OUT/crashes/$h/):"
  tail -n 60 "$OUT/logs/$h.log"
  # The inputs themselves, when small: a CI machine's folder is gone after the run, its output is not.
  for input in "$OUT/crashes/$h"/*; do
    [ -f "$input" ] || continue
    if [ "$(stat -c %s "$input")" -le 16384 ]; then
      echo "--- $(basename "$input") as base64 (base64 -d > input; $BIN/fuzz_$h input):"
      base64 -w 0 "$input"
      echo
    fi
  done
done
if [ ${#failed[@]} -gt 0 ]; then
  echo "fuzz.sh: ${#failed[@]} of ${#HARNESSES[@]} harnesses found something: ${failed[*]}"
  if [ "$SMOKE" -eq 1 ]; then exit 1; fi
elif [ "$CLEAN" -eq 1 ]; then
  rm -rf "$OUT" "$OUT.configure.log"
fi
exit 0
