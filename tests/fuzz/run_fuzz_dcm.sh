#!/bin/sh
# ctest: builds the DCM-reader fuzz harness with clang (libFuzzer + ASan +
# UBSan) from the reader's own sources and runs it for a fixed, seeded number
# of iterations over a copy of the seed corpus.
#   run_fuzz_dcm.sh <source dir> <work dir> [runs]
# Exit 77 (ctest SKIP) when clang or its libFuzzer runtime is missing.
set -eu
src=$1
work=$2
runs=${3:-20000}
clangxx=${CLANGXX:-clang++}
mkdir -p "$work"
if ! command -v "$clangxx" >/dev/null 2>&1; then
  echo "SKIP: $clangxx not found (the fuzz harness needs clang with libFuzzer)"
  exit 77
fi
probe="$work/probe.cpp"
printf '#include <cstddef>\n#include <cstdint>\nextern "C" int LLVMFuzzerTestOneInput(const std::uint8_t*, std::size_t) { return 0; }\n' >"$probe"
if ! "$clangxx" -fsanitize=fuzzer "$probe" -o "$work/probe" >/dev/null 2>&1; then
  echo "SKIP: $clangxx cannot link -fsanitize=fuzzer (install the libclang-rt-dev package)"
  exit 77
fi
exe="$work/fuzz_dcm_reader"
"$clangxx" -std=c++20 -O1 -g -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined \
  -I"$src/src" "$src/tests/fuzz/fuzz_dcm_reader.cpp" "$src/src/export/dcm_reader.cpp" \
  "$src/src/core/error.cpp" -o "$exe"
# libFuzzer adds new inputs to the first corpus folder: work on a copy.
corpus="$work/corpus"
rm -rf "$corpus"
mkdir -p "$corpus"
cp "$src"/tests/fuzz/corpus/dcm/* "$corpus"/
ASAN_OPTIONS=detect_leaks=1:abort_on_error=0 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
  "$exe" -runs="$runs" -seed=1 -max_len=4096 -timeout=10 -rss_limit_mb=2048 \
  -artifact_prefix="$work/" "$corpus"
