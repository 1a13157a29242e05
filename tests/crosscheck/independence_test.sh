#!/usr/bin/env bash
# independence_test.sh SOURCE_DIR ARCHIVE: the crosscheck module shares no code with the planner
# but the result file's data types: its sources include no dcgplan header besides its own,
# io/result_data.hpp and core/error.hpp, and its object code refers to no symbol of dcgplan's other
# modules (nm lists the undefined ones).
set -uo pipefail
src=$1 archive=$2
fail() { echo "FAIL: $*" >&2; exit 1; }

includes=$(grep -ho '#include "dcgplan/[^"]*"' "$src"/lib/src/crosscheck/*.[ch]pp "$src"/lib/include/dcgplan/crosscheck/*.hpp | sort -u)
[ -n "$includes" ] || fail "no dcgplan include found: wrong folder?"
while read -r line; do
  case $line in
    '#include "dcgplan/crosscheck/crosscheck.hpp"' | '#include "dcgplan/io/result_data.hpp"' | '#include "dcgplan/core/error.hpp"') ;;
    *) fail "crosscheck includes $line" ;;
  esac
done <<<"$includes"

command -v nm >/dev/null || fail "nm (binutils) is needed"
# dcgplan's names it needs from elsewhere: core's input errors only (the result file's data are
# plain structs of io's header, defined nowhere else).
symbols=$(nm -C --undefined-only "$archive") || fail "nm cannot read $archive"
needed=$(grep -o 'dcgplan::[A-Za-z_]*' <<<"$symbols" | sort -u)
foreign=$(grep -v -x -e 'dcgplan::crosscheck' -e 'dcgplan::InputError' -e 'dcgplan::Diagnostic' <<<"$needed" || true)
[ -z "$foreign" ] || fail "crosscheck calls into other modules: $(echo $foreign)"
grep -q 'dcgplan::InputError::InputError' <<<"$symbols" || fail "expected core's InputError among the symbols"
echo "crosscheck: includes $(wc -l <<<"$includes") dcgplan headers, all allowed; no symbol of another module"
