#!/bin/sh
# ctest: builds the runtime table fuzz harness with clang (libFuzzer + ASan +
# UBSan) straight from the runtime's C sources and runs a fixed, seeded
# number of iterations (no corpus: libFuzzer starts from the empty input).
#   run_fuzz_runtime.sh <source dir> <work dir> [runs]
# Exit 77 (ctest SKIP) when clang or its libFuzzer runtime is missing.
set -eu
src=$1
work=$2
runs=${3:-200000}
cc=${CLANG:-clang}
mkdir -p "$work"
if ! command -v "$cc" >/dev/null 2>&1; then
  echo "SKIP: $cc not found (the fuzz harness needs clang with libFuzzer)"
  exit 77
fi
probe="$work/probe.c"
printf '#include <stddef.h>\n#include <stdint.h>\nint LLVMFuzzerTestOneInput(const uint8_t *d, size_t n) { (void)d; (void)n; return 0; }\n' >"$probe"
if ! "$cc" -fsanitize=fuzzer "$probe" -o "$work/probe" >/dev/null 2>&1; then
  echo "SKIP: $cc cannot link -fsanitize=fuzzer (install the libclang-rt-dev package)"
  exit 77
fi
rt="$src/src/runtime"
exe="$work/fuzz_runtime_tables"
"$cc" -std=c99 -O1 -g -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined \
  -I"$rt" "$src/tests/fuzz/fuzz_runtime_tables.c" "$rt/cf_lut.c" "$rt/cf_table.c" "$rt/cf_status.c" -o "$exe"
corpus="$work/corpus"
rm -rf "$corpus"
mkdir -p "$corpus"
ASAN_OPTIONS=detect_leaks=1:abort_on_error=0 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
  "$exe" -runs="$runs" -seed=1 -max_len=20000 -timeout=10 -rss_limit_mb=2048 \
  -artifact_prefix="$work/" "$corpus"
