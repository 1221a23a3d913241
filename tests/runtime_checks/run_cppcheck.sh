#!/bin/sh
# cppcheck over the C99 runtime. usage: run_cppcheck.sh SOURCE_DIR strict|misra [WORK_DIR]
#   strict: warning, style, performance and portability checks; any finding fails.
#   misra:  the MISRA C:2012 add-on (rule numbers only: the rule texts are not
#           free); prints the findings per rule, fails only if cppcheck fails.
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
mkdir -p "$work"
cppcheck --addon=misra --cppcheck-build-dir="$work" --std=c99 --language=c --quiet -I "$src" $files 2>"$work/misra.txt" || {
  cat "$work/misra.txt"
  exit 1
}
echo "MISRA C:2012 add-on findings (rule: count), details in $work/misra.txt:"
grep -o 'misra-c2012-[0-9.]*' "$work/misra.txt" | sort | uniq -c | sort -rn || echo "  none"
exit 0
