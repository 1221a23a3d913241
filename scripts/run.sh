#!/usr/bin/env bash
# README command 1: the main job. Installs dependencies if missing, builds the
# release preset and runs `calforge run`, which writes every table and report
# for the shipped configs into tables/ (or the folder given as $1).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
cmake --preset release >/dev/null
cmake --build --preset release --target calforge
./build/release/src/calforge run --out "${1:-tables}"
