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

# dcgplan_test(NAME SOURCES... LIBS targets...): a Catch2 executable registered with ctest.
function(dcgplan_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} Catch2::Catch2WithMain dcgplan_warnings)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests/common)
  target_compile_definitions(${name} PRIVATE
    DCGPLAN_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    DCGPLAN_ROBOTS_DIR="${DCGPLAN_ROBOTS_DIR}")
  catch_discover_tests(${name} WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} TEST_PREFIX "${name}:")
endfunction()

foreach(module IN LISTS DCGPLAN_MODULES ITEMS cli scripts)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt)
    add_subdirectory(${module})
  endif()
endforeach()

if(DCGPLAN_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()
