#!/usr/bin/env bash
# docs_commands.sh DCGPLAN SOURCE_DIR WORK_DIR MODULE_DIR: every command that README.md and
# docs/*.md show a user, run as the docs show it (tests/scripts/docs_commands.py says which and
# what is left out), in WORK_DIR/root: a folder laid out like the source tree (its folders linked)
# with the build's program as build/app/dcgplan and on PATH, and the Python module in build/python.
source "$(dirname "$0")/lib.sh" "$1" "$2" "$3"
MODULE_DIR=$(realpath "$4")
need_python
"$PY" -c 'import pandas' 2>/dev/null || skip "$PY has no pandas (Debian: python3-pandas), which the docs' examples use"
command -v dot >/dev/null 2>&1 || skip "Graphviz's dot is needed (Debian: graphviz), which the README uses"
need_parallel
PYTHONPATH=$MODULE_DIR "$PY" -c 'import dcgplan' 2>/dev/null ||
  skip "the Python module is not in $MODULE_DIR (Debian: pybind11-dev python3-dev), which docs/python.md uses"

root=$WORK/root
mkdir -p "$root/build/app"
for entry in "$SRC"/*; do
  case $(basename "$entry") in build* | results) ;; *) ln -s "$entry" "$root/" ;; esac
done
ln -s "$DCGPLAN" "$root/build/app/dcgplan"
ln -s "$MODULE_DIR" "$root/build/python"
export PATH=$root/build/app:$PATH PYTHONPATH=$MODULE_DIR MPLBACKEND=Agg
"$PY" "$HERE/docs_commands.py" "$SRC" "$root"
