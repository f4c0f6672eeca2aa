#!/usr/bin/env bash
# Quick start 2: install, build everything (tests and benchmarks on, whatever demo.sh left in the shared
# build folder's cache), and run every test (unit and end-to-end). CI runs exactly this.
# Tests that need ../shared/data skip with a message when it is absent.
# Only the fast ones: scripts/test.sh -L unit      Only end-to-end: scripts/test.sh -L e2e
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh -DPGFF_BUILD_TESTS=ON -DPGFF_BUILD_BENCHMARKS=ON -DPGFF_BUILD_VIEWER=ON
ctest --test-dir "${PGFF_BUILD_DIR:-build}" --output-on-failure -j "${PGFF_JOBS:-2}" "$@"
