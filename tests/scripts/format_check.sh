#!/usr/bin/env bash
# format_check.sh SOURCE_DIR: every C++ file of the repository is as .clang-format has it; the
# files that are not are listed with the command that fixes them. First it checks that the check
# can fail: a copy of a source file with one line joined is reported.
set -euo pipefail
SRC=$(realpath "$1")
FORMAT=${CLANG_FORMAT:-clang-format}
if ! command -v "$FORMAT" >/dev/null; then
  [[ ${CI:-} != true ]] || { echo "FAIL: $FORMAT not found (scripts/install-deps.sh installs it)" >&2; exit 1; }
  echo "SKIP: $FORMAT not found" >&2
  exit 77
fi
style="--style=file:$SRC/.clang-format"

# The check must see a badly formatted file.
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
sed -e '0,/^namespace dcgplan {$/s//namespace dcgplan {    int   badly_placed ;/' "$SRC/lib/src/core/atomic_file.cpp" > "$work/bad.cpp"
if "$FORMAT" "$style" --dry-run --Werror "$work/bad.cpp" 2>/dev/null; then
  echo "FAIL: clang-format did not report a misformatted file" >&2
  exit 1
fi

if git -C "$SRC" rev-parse --is-inside-work-tree >/dev/null 2>&1; then
  mapfile -t files < <(git -C "$SRC" ls-files '*.cpp' '*.hpp' '*.h')
else
  mapfile -t files < <(cd "$SRC" && find lib app tests python -name '*.cpp' -o -name '*.hpp' -o -name '*.h')
fi
[[ ${#files[@]} -gt 100 ]] || { echo "FAIL: only ${#files[@]} C++ files found" >&2; exit 1; }
differ=()
for f in "${files[@]}"; do
  "$FORMAT" "$style" --dry-run --Werror "$SRC/$f" >/dev/null 2>&1 || differ+=("$f")
done
if [[ ${#differ[@]} -gt 0 ]]; then
  echo "FAIL: ${#differ[@]} of ${#files[@]} files differ from .clang-format; to reformat them:" >&2
  echo "  clang-format -i ${differ[*]}" >&2
  exit 1
fi
echo "PASS: ${#files[@]} files as .clang-format has them"
