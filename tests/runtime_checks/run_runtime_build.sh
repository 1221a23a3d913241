#!/bin/sh
# Strict C99 builds of the runtime together with an emitted header.
# usage: run_runtime_build.sh SOURCE_DIR gcc|clang|cortex-m4f WORK_DIR
#   gcc, clang:  -std=c99 -Wall -Wextra -Werror -pedantic; the program is linked
#                and run: it binds the header's regen table through cf_table and
#                checks its lookups against the raw cf_lut2 and the stored values.
#   cortex-m4f:  arm-none-eabi-gcc -mcpu=cortex-m4 -mthumb -mfpu=fpv4-sp-d16
#                -mfloat-abi=hard -Os; compiled only (no board), and the
#                runtime's object sizes are printed (arm-none-eabi-size).
set -eu
root="$1"
mode="$2"
work="$3"
rt="$root/src/runtime"
hdr="$root/tables"
rm -rf "$work"
mkdir -p "$work"
strict="-std=c99 -Wall -Wextra -Werror -pedantic"
srcs="$rt/cf_lut.c $rt/cf_status.c $rt/cf_table.c $rt/cf_regen_blend.c"
srcs="$srcs $rt/cf_fuzzy_map.c $rt/cf_fuzzy_state.c"
main="$root/tests/runtime_checks/runtime_with_header.c"
case "$mode" in
  gcc | clang)
    if ! command -v "$mode" >/dev/null 2>&1; then
      echo "$mode not installed: skipped"
      exit 77
    fi
    "$mode" $strict -O2 -I "$rt" -I "$hdr" $srcs "$main" -lm -o "$work/runtime_with_header"
    "$work/runtime_with_header"
    ;;
  cortex-m4f)
    if ! command -v arm-none-eabi-gcc >/dev/null 2>&1; then
      echo "arm-none-eabi-gcc not installed (scripts/install-deps.sh: gcc-arm-none-eabi, libnewlib-arm-none-eabi): skipped"
      exit 77
    fi
    flags="-mcpu=cortex-m4 -mthumb -mfpu=fpv4-sp-d16 -mfloat-abi=hard $strict -Os -ffunction-sections -fdata-sections"
    objs=""
    for s in $srcs "$main"; do
      o="$work/$(basename "$s" .c).o"
      arm-none-eabi-gcc $flags -I "$rt" -I "$hdr" -c "$s" -o "$o"
      objs="$objs $o"
    done
    echo "Cortex-M4F (arm-none-eabi-gcc -Os) object sizes, bytes:"
    arm-none-eabi-size $objs
    ;;
  *)
    echo "unknown mode $mode"
    exit 2
    ;;
esac
