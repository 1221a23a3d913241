#!/bin/sh
# cppcheck over the C99 runtime. usage: run_cppcheck.sh SOURCE_DIR strict|misra [WORK_DIR]
#   strict: warning, style, performance and portability checks; any finding fails.
#   misra:  the MISRA C:2012 add-on (rule numbers only: the rule texts are not
#           free) over the runtime and over translation units that include
#           every emitted header of tables/; fails on any finding that is not
#           a deviation listed (rule, file, count, reason) in
#           tests/runtime_checks/misra_deviations.txt.
set -eu
src="$1/src/runtime"
mode="$2"
if ! command -v cppcheck >/dev/null 2>&1; then
  echo "cppcheck not installed (scripts/install-deps.sh installs it): skipped"
  exit 77
fi
files=$(ls "$src"/*.c)
if [ "$mode" = strict ]; then
  # --error-exitcode: a finding fails the test; missingIncludeSystem: libc headers are not analysed.
  cppcheck --enable=warning,style,performance,portability --std=c99 --language=c --error-exitcode=1 \
    --inline-suppr --suppress=missingIncludeSystem --quiet -I "$src" $files
  echo "cppcheck: no findings in $(echo $files | wc -w) files"
  exit 0
fi
work="$3"
tables="$1/tables"
deviations="$1/tests/runtime_checks/misra_deviations.txt"
rm -rf "$work"
mkdir -p "$work"
# Translation units that include every emitted header of tables/ (what calforge
# run writes; the main-job check keeps it byte for byte): the static headers in
# one, the calibratable ones (each with its <SET>_CALIB_DEFINE) in another, as
# an ECU build would see them. Each is checked on its own, and so is the runtime.
: >"$work/headers_static.c"
: >"$work/headers_calib.c"
for h in "$tables"/*.h; do
  b=$(basename "$h")
  case "$b" in
    cf_*) ;;
    *_calib.h)
      set_upper=$(echo "${b%_calib.h}" | tr 'a-z' 'A-Z')
      printf '#define %s_CALIB_DEFINE\n#include "%s"\n' "$set_upper" "$b" >>"$work/headers_calib.c" ;;
    *) printf '#include "%s"\n' "$b" >>"$work/headers_static.c" ;;
  esac
done
run() {  # run NAME INCLUDE_DIR FILES...
  name="$1"
  inc="$2"
  shift 2
  cppcheck --addon=misra --cppcheck-build-dir="$work/$name" --std=c99 --language=c --quiet -I "$inc" "$@" \
    2>"$work/$name.txt" || {
    cat "$work/$name.txt"
    exit 1
  }
}
mkdir -p "$work/runtime" "$work/static" "$work/calib"
run runtime "$src" $files
run static "$tables" "$work/headers_static.c"
run calib "$tables" "$work/headers_calib.c"
# Findings as "<rule> <file> <count>", the format of misra_deviations.txt.
cat "$work/runtime.txt" "$work/static.txt" "$work/calib.txt" |
  sed -n 's|^\([^:]*\):[0-9]*:[0-9]*:.*\[misra-c2012-\([0-9.]*\)\]$|\2 \1|p' |
  while read -r rule file; do echo "$rule $(basename "$file")"; done | sort | uniq -c |
  awk '{print $2, $3, $1}' >"$work/found.txt"
echo "MISRA C:2012 add-on findings (rule file count), details in $work/*.txt:"
cat "$work/found.txt"
# Every finding must be a listed deviation, at most as often as listed.
grep -v '^#' "$deviations" | awk 'NF >= 3 {print $1, $2, $3}' >"$work/allowed.txt"
status=0
while read -r rule file count; do
  allowed=$(awk -v r="$rule" -v f="$file" '$1 == r && $2 == f {print $3}' "$work/allowed.txt")
  if [ -z "$allowed" ]; then
    echo "NEW MISRA finding: rule $rule in $file ($count): fix it, or list it with its reason in $deviations"
    status=1
  elif [ "$count" -gt "$allowed" ]; then
    echo "MORE MISRA findings: rule $rule in $file: $count, $allowed listed in $deviations"
    status=1
  fi
done <"$work/found.txt"
[ "$status" -eq 0 ] && echo "every finding is a listed deviation ($deviations)"
exit "$status"
