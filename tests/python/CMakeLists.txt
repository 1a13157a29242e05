# The Python module's tests (pytest, tests/python/test_*.py) against the module in the build tree.
# A missing prerequisite (the module not built: no pybind11 or Python headers; no pytest) fails
# under CI=true and is reported as skipped otherwise. Builds without the module on purpose
# (DCGPLAN_BUILD_PYTHON=OFF, instrumented builds) have no such test.
if(NOT DCGPLAN_BUILD_PYTHON)
  return()
endif()
set(module_built false)
if(TARGET dcgplan_python)
  set(module_built true)
endif()
add_test(NAME python:pytest
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_pytest.sh "${DCGPLAN_PYTHON}" ${DCGPLAN_PYTHON_MODULE_DIR} ${module_built}
          ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/work)
# The program too, for the tests that compare its files with the module's.
set_tests_properties(python:pytest PROPERTIES TIMEOUT 300 SKIP_RETURN_CODE 77 LABELS python PROCESSORS 2
                     ENVIRONMENT "DCGPLAN_EXECUTABLE=$<TARGET_FILE:dcgplan>")
