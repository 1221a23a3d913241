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
# The full main job once, in Release, with the real scooter fuzzy tune (the
# ASan golden test reuses the committed tuned systems, tables/scooter_*_fuzzy.fll,
# since a tune under the sanitizers takes far too long): every committed text
# file of tables/ must come out byte for byte.
cmake --preset release >/dev/null
cmake --build --preset release -j "$jobs" --target calforge
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
CALFORGE_NO_REPORT=1 ./build/release/src/calforge run --out "$out" >/dev/null
status=0
for f in $(git ls-files tables); do
  name=$(basename "$f")
  if ! cmp -s "$f" "$out/$name"; then echo "main job (Release, tuned): $f differs from a fresh run"; status=1; fi
done
[ "$status" -eq 0 ] && echo "main job (Release, tuned): every committed file of tables/ reproduced byte for byte"
exit "$status"
