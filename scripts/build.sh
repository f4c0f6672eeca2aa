#!/usr/bin/env bash
# Installs the Debian packages pgff needs, then configures and builds it in ./build (Release).
# Usage: scripts/build.sh [extra cmake args...]   Env: PGFF_BUILD_DIR (default build), PGFF_JOBS (default 2).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install_deps.sh
build_dir=${PGFF_BUILD_DIR:-build}
cmake -S . -B "$build_dir" -DCMAKE_BUILD_TYPE=Release "$@" >/dev/null
cmake --build "$build_dir" -j "${PGFF_JOBS:-2}"
