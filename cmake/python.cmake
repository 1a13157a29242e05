# The Python interpreter of the project: the tests that read result files as users do (h5py,
# numpy) and the Python module (python/) use the same one. Debian's /usr/bin/python3 comes first:
# the first python3 on PATH may be another one (pyenv, a virtualenv) without Debian's packages.
if(NOT DEFINED DCGPLAN_PYTHON)
  set(DCGPLAN_PYTHON "")
  find_program(DCGPLAN_PYTHON_ON_PATH NAMES python3)
  foreach(candidate /usr/bin/python3 ${DCGPLAN_PYTHON_ON_PATH})
    if(EXISTS ${candidate})
      execute_process(COMMAND ${candidate} -c "import h5py, numpy" RESULT_VARIABLE status OUTPUT_QUIET ERROR_QUIET)
      if(status EQUAL 0)
        set(DCGPLAN_PYTHON ${candidate})
        break()
      endif()
    endif()
  endforeach()
  set(DCGPLAN_PYTHON "${DCGPLAN_PYTHON}" CACHE FILEPATH "Python with h5py and numpy for the tests and the Python module")
endif()
if(DCGPLAN_PYTHON)
  message(STATUS "dcgplan: Python with h5py and numpy: ${DCGPLAN_PYTHON}")
else()
  message(WARNING "dcgplan: no Python with h5py and numpy found (install python3-h5py): the h5py tests fail under CI=true "
                  "and the Python module is not built")
endif()
