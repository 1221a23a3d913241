#!/usr/bin/env bash
# README command 2: the whole test suite under AddressSanitizer +
# UndefinedBehaviorSanitizer. Installs dependencies if missing, builds the
# asan preset, runs ctest and ends with ctest's summary.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
jobs=$(nproc 2>/dev/null || echo 2)
cmake --preset asan >/dev/null
cmake --build --preset asan -j "$jobs"
ctest --preset asan -j "$jobs"
