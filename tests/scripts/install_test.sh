#!/usr/bin/env bash
# install_test.sh DCGPLAN SOURCE_DIR WORK_DIR BUILD_DIR: `cmake --install` of the build into a
# fresh prefix, then a user's project (tests/consumer) configured with find_package(dcgplan)
# against that prefix only, built and run: it plans a small scenario through the installed
# library and verifies the result. Also checks what the prefix holds, that the installed program
# runs, and that the consumer's compile lines see none of dcgplan's private dependencies.
source "$(dirname "$0")/lib.sh" "$1" "$2" "$3"
BUILD=$(realpath "$4")
prefix=$WORK/prefix

expect_rc 0 cmake --install "$BUILD" --prefix "$prefix"
for f in bin/dcgplan include/dcgplan/planning/planner.hpp include/dcgplan/core/version.hpp include/dcgplan/crosscheck/crosscheck.hpp \
  share/dcgplan/scenario.schema.json lib/cmake/dcgplan/dcgplanConfig.cmake \
  lib/cmake/dcgplan/dcgplanConfigVersion.cmake lib/cmake/dcgplan/dcgplanTargets.cmake; do
  [[ -e $prefix/$f ]] || fail "the install has no $f"
done
lib=$(find "$prefix" -name 'libdcgplan.so.*' -type f | head -1)
[[ -n $lib ]] || fail "the install has no libdcgplan.so"
# No archive of a module and no source or build path inside the package files.
[[ -z $(find "$prefix" -name 'libdcgplan_*.a') ]] || fail "module archives were installed"
! grep -rqF -e "$SRC" -e "$BUILD" "$prefix/lib/cmake/dcgplan" || fail "the CMake package names source or build folders"

expect_rc 0 "$prefix/bin/dcgplan" --version
expect_rc 0 "$prefix/bin/dcgplan" validate "$SRC/tests/data/scenarios/one_arm.yaml"

# The consumer sees the prefix and nothing of the build tree.
expect_rc 0 cmake -S "$SRC/tests/consumer" -B "$WORK/consumer" -G Ninja -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_PREFIX_PATH="$prefix" -DCMAKE_EXPORT_COMPILE_COMMANDS=ON
grep -q "dcgplan_DIR:PATH=$prefix/lib/cmake/dcgplan" "$WORK/consumer/CMakeCache.txt" ||
  fail "find_package(dcgplan) did not take the installed package"
expect_rc 0 cmake --build "$WORK/consumer"
# Private dependencies stay private: their include folders and definitions are not on the
# consumer's compile line.
for private in bullet hdf5 BT_USE_DOUBLE_PRECISION yaml-cpp assimp urdf fcl kdl "$SRC/lib/include" "$BUILD/lib"; do
  ! grep -q -- "$private" "$WORK/consumer/compile_commands.json" ||
    fail "the consumer's compile line contains '$private': $(cat "$WORK/consumer/compile_commands.json")"
done
expect_rc 0 "$WORK/consumer/plan_one" "$SRC/tests/data/scenarios/one_arm.yaml" "$WORK/one_arm.h5"
grep -q "one_arm: solved" "$WORK/last.out" || fail "the consumer did not plan: $(cat "$WORK/last.out")"
grep -q "verify: ok" "$WORK/last.out" || fail "the consumer's result does not verify"
grep -q "schema 1" "$WORK/last.out" || fail "DCGPLAN_SCHEMA_FILE does not name the installed schema"
# The file it wrote is a result like the program's.
expect_rc 0 "$prefix/bin/dcgplan" verify "$WORK/one_arm.h5"

# The Python module, when the build has one: in the interpreter's package folder under the prefix,
# importable from there alone, planning as the program does.
module_dir=$(sed -n 's/^DCGPLAN_PYTHON_INSTALL_DIR:PATH=//p' "$BUILD/CMakeCache.txt")
if compgen -G "$BUILD/python/dcgplan.*.so" >/dev/null; then
  [[ -n $module_dir ]] || fail "the build has a Python module but no DCGPLAN_PYTHON_INSTALL_DIR"
  compgen -G "$prefix/$module_dir/dcgplan.*.so" >/dev/null || fail "the Python module is not in $prefix/$module_dir"
  python=$(sed -n 's/^DCGPLAN_PYTHON:FILEPATH=//p' "$BUILD/CMakeCache.txt")
  (cd "$WORK" && export PYTHONPATH="$prefix/$module_dir" && expect_rc 0 "$python" -c "
import sys, dcgplan
assert dcgplan.__file__.startswith('$prefix/'), dcgplan.__file__
r = dcgplan.plan(dcgplan.load_scenario('$SRC/tests/data/scenarios/one_arm.yaml'), seed=1, threads=1, output='one_arm_py.h5')
assert r.status == 'solved' and dcgplan.verify('one_arm_py.h5')['ok'], r
")
fi
echo "install: $(find "$prefix" -type f | wc -l) files under the prefix; a find_package(dcgplan) project planned and verified one_arm"
