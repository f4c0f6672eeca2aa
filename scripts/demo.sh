#!/usr/bin/env bash
# Quick start 1: install, build, and run the embedded default job (`pgff demo`).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
exec "${PGFF_BUILD_DIR:-build}/pgff" demo "$@"
