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

# DCGPLAN_PYTHON (cmake/python.cmake): the Python with h5py and numpy for the tests that read result
# files as users do. Without one those tests fail under CI=true and warn otherwise; they never pass
# by skipping in CI.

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
  # A name CTest cuts short (a ';' in it) matches no test case, and Catch then exits 0 having run
  # nothing: that fails here.
  catch_discover_tests(${name} WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} TEST_PREFIX "${name}:"
                       PROPERTIES FAIL_REGULAR_EXPRESSION "No test cases matched")
endfunction()

# dcgplan_count_allocations(TARGET): the test counts heap allocations (tests/common/allocation_counter.hpp);
# Eigen calls malloc directly, so malloc is wrapped at link time.
function(dcgplan_count_allocations target)
  target_sources(${target} PRIVATE ${PROJECT_SOURCE_DIR}/tests/common/allocation_counter.cpp)
  # Compiled on its own: inlined into a test's unity file, its malloc wrappers meet the tests' news.
  set_source_files_properties(${PROJECT_SOURCE_DIR}/tests/common/allocation_counter.cpp TARGET_DIRECTORY ${target}
                              PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
  target_link_options(${target} PRIVATE -Wl,--wrap=malloc -Wl,--wrap=calloc -Wl,--wrap=realloc)
endfunction()

foreach(module IN LISTS DCGPLAN_MODULES ITEMS cli scripts fuzz python)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt)
    add_subdirectory(${module})
  endif()
endforeach()

if(DCGPLAN_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()
