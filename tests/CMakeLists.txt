find_package(Catch2 2 REQUIRED)
include(Catch)

if(EXISTS ${DCGPLAN_ROBOTS_DIR})
  get_filename_component(DCGPLAN_ROBOTS_DIR "${DCGPLAN_ROBOTS_DIR}" ABSOLUTE)
  set(DCGPLAN_HAVE_ROBOTS ON)
  message(STATUS "dcgplan: tests on third-party robots enabled (${DCGPLAN_ROBOTS_DIR})")
else()
  set(DCGPLAN_HAVE_ROBOTS OFF)
  message(STATUS "dcgplan: DCGPLAN_ROBOTS_DIR=${DCGPLAN_ROBOTS_DIR} does not exist: "
                 "tests on third-party robots (Panda, iiwa) are not registered")
endif()

# A Python interpreter with h5py and numpy for the tests that read result files as users do
# (Debian's /usr/bin/python3 first: the first python3 on PATH may be another one without them).
# Without one those tests fail under CI=true and warn otherwise; they never pass by skipping in CI.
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
  set(DCGPLAN_PYTHON "${DCGPLAN_PYTHON}" CACHE FILEPATH "Python with h5py and numpy for the tests")
endif()
if(DCGPLAN_PYTHON)
  message(STATUS "dcgplan: Python with h5py for the tests: ${DCGPLAN_PYTHON}")
else()
  message(WARNING "dcgplan: no Python with h5py and numpy found (install python3-h5py): the h5py tests fail under CI=true")
endif()

# dcgplan_test(NAME SOURCES... LIBS targets...): a Catch2 executable registered with ctest.
function(dcgplan_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} Catch2::Catch2WithMain dcgplan_warnings)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests/common)
  target_compile_definitions(${name} PRIVATE
    DCGPLAN_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    DCGPLAN_ROBOTS_DIR="${DCGPLAN_ROBOTS_DIR}"
    DCGPLAN_PYTHON="${DCGPLAN_PYTHON}")
  catch_discover_tests(${name} WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} TEST_PREFIX "${name}:")
endfunction()

# dcgplan_count_allocations(TARGET): the test counts heap allocations (tests/common/allocation_counter.hpp);
# Eigen calls malloc directly, so malloc is wrapped at link time.
function(dcgplan_count_allocations target)
  target_sources(${target} PRIVATE ${PROJECT_SOURCE_DIR}/tests/common/allocation_counter.cpp)
  target_link_options(${target} PRIVATE -Wl,--wrap=malloc -Wl,--wrap=calloc -Wl,--wrap=realloc)
endfunction()

foreach(module IN LISTS DCGPLAN_MODULES ITEMS cli scripts fuzz)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt)
    add_subdirectory(${module})
  endif()
endforeach()

if(DCGPLAN_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()
