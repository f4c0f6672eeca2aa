#!/usr/bin/env bash
# Quick start 2: install, build everything (tests and benchmarks on, whatever demo.sh left in the shared
# build folder's cache), and run every test (unit and end-to-end). CI runs exactly this, with
# PGFF_FUZZ_SMOKE=1 (.ci/run).
# Tests that need ../shared/data skip with a message when it is absent.
# Only the fast ones: scripts/test.sh -L unit      Only end-to-end: scripts/test.sh -L e2e
# PGFF_FUZZ_SMOKE=1 then runs the fuzz smoke run (scripts/fuzz.sh --smoke --clean: every harness for a
# fixed number of inputs under ASan + UBSan, in ./build-fuzz-smoke, removed when nothing is found), after
# the tests, so that its findings are the last thing printed; a test failure or a finding fails the script.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh -DPGFF_BUILD_TESTS=ON -DPGFF_BUILD_BENCHMARKS=ON -DPGFF_BUILD_VIEWER=ON
test_status=0
ctest --test-dir "${PGFF_BUILD_DIR:-build}" --output-on-failure -j "${PGFF_JOBS:-2}" "$@" || test_status=$?
fuzz_status=0
if [ "${PGFF_FUZZ_SMOKE:-0}" = 1 ]; then
  bash scripts/fuzz.sh --smoke --clean || fuzz_status=$?
fi
if [ "$test_status" -ne 0 ]; then
  echo "test.sh: the tests failed (ctest exit $test_status; its failures are above the fuzz table)" >&2
  exit "$test_status"
fi
if [ "$fuzz_status" -ne 0 ]; then
  echo "test.sh: the tests passed but the fuzz smoke run failed (exit $fuzz_status; the harness logs are above)" >&2
  exit "$fuzz_status"
fi
