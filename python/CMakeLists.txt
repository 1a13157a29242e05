# The Python module `dcgplan` (docs/python.md): one extension module built with pybind11 from the
# library's static modules, so it needs no other file of the build. In the build tree it is
# build/python/dcgplan.*.so (PYTHONPATH=build/python); `cmake --install` puts it into the
# interpreter's package folder under the prefix (DCGPLAN_PYTHON_INSTALL_DIR).
set(DCGPLAN_PYTHON_MODULE_DIR ${CMAKE_CURRENT_BINARY_DIR} CACHE INTERNAL "Folder of the built Python module")

if(NOT DCGPLAN_PYTHON)
  message(WARNING "dcgplan: the Python module is not built: no Python with numpy (DCGPLAN_PYTHON)")
  return()
endif()
# pybind11 finds the interpreter and its headers with FindPython; the module is for DCGPLAN_PYTHON.
set(Python_EXECUTABLE ${DCGPLAN_PYTHON})
find_package(Python 3.7 COMPONENTS Interpreter Development.Module)
if(NOT Python_Development.Module_FOUND)
  message(WARNING "dcgplan: the Python module is not built: no headers for ${DCGPLAN_PYTHON} (Debian: python3-dev); "
                  "its tests fail under CI=true")
  return()
endif()
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 2.6 CONFIG QUIET)
if(NOT pybind11_FOUND)
  message(WARNING "dcgplan: the Python module is not built: pybind11 not found (Debian: pybind11-dev); its tests fail under CI=true")
  return()
endif()
message(STATUS "dcgplan: the Python module for ${DCGPLAN_PYTHON} (pybind11 ${pybind11_VERSION})")

pybind11_add_module(dcgplan_python MODULE src/module.cpp src/errors.cpp src/scenario.cpp src/result.cpp src/plan.cpp src/execute.cpp src/simulate.cpp src/view.cpp src/arguments.cpp)
set_target_properties(dcgplan_python PROPERTIES OUTPUT_NAME dcgplan LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(dcgplan_python PRIVATE dcgplan::simulate dcgplan::execute dcgplan::run dcgplan::verify dcgplan::view dcgplan::crosscheck dcgplan::io dcgplan::scenario dcgplan::modes dcgplan_warnings)

# The interpreter's folder for compiled packages relative to the install prefix: sysconfig's
# platlib of its default scheme (lib/python3.X/site-packages; Debian's default scheme, posix_local,
# is lib/python3.X/dist-packages under {prefix}/local, and the prefix here is that folder).
if(NOT DEFINED DCGPLAN_PYTHON_INSTALL_DIR)
  execute_process(
    COMMAND ${DCGPLAN_PYTHON} -c [=[
import os, sysconfig
scheme = sysconfig.get_default_scheme() if hasattr(sysconfig, "get_default_scheme") else sysconfig._get_default_scheme()
path = os.path.relpath(sysconfig.get_path("platlib", scheme, vars={"base": "/prefix", "platbase": "/prefix"}), "/prefix")
print(os.path.relpath(path, "local") if scheme == "posix_local" else path, end="")
]=]
    OUTPUT_VARIABLE platlib RESULT_VARIABLE status)
  if(NOT status EQUAL 0 OR platlib STREQUAL "")
    message(FATAL_ERROR "dcgplan: ${DCGPLAN_PYTHON} did not name its package folder; set DCGPLAN_PYTHON_INSTALL_DIR")
  endif()
  set(DCGPLAN_PYTHON_INSTALL_DIR ${platlib} CACHE PATH "Where cmake --install puts the Python module, relative to the prefix")
endif()
message(STATUS "dcgplan: the Python module installs into <prefix>/${DCGPLAN_PYTHON_INSTALL_DIR}")
install(TARGETS dcgplan_python LIBRARY DESTINATION ${DCGPLAN_PYTHON_INSTALL_DIR})
