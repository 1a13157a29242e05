# The independent verifier: its hull, its agreement with verify on synthetic and planned results,
# tampered files, the command line, and that it uses none of the planner's modules.
# Its own geometry, from the module's private headers: the hull and the signed distance.
find_package(fcl REQUIRED)
dcgplan_test(test_crosscheck_geometry SOURCES test_convex_hull.cpp test_signed_distance.cpp LIBS dcgplan::crosscheck fcl)
target_include_directories(test_crosscheck_geometry PRIVATE ${PROJECT_SOURCE_DIR}/lib/src/crosscheck)

dcgplan_test(test_crosscheck_agreement SOURCES test_agreement.cpp LIBS dcgplan_test_synthetic dcgplan::crosscheck dcgplan::verify)

# Planned results (one thread, a seed): benchmark 1, and two Pandas where the robots folder exists.
dcgplan_test(test_crosscheck SOURCES test_crosscheck.cpp
  LIBS dcgplan::crosscheck dcgplan::verify dcgplan::run dcgplan::io dcgplan::scenario hdf5::hdf5_cpp hdf5::hdf5)
if(DCGPLAN_HAVE_ROBOTS)
  target_compile_definitions(test_crosscheck PRIVATE DCGPLAN_TEST_ROBOTS)
endif()

if(TARGET dcgplan)
  dcgplan_test(test_crosscheck_command SOURCES test_crosscheck_command.cpp
    LIBS dcgplan::run dcgplan::io dcgplan::scenario hdf5::hdf5_cpp hdf5::hdf5)
  add_dependencies(test_crosscheck_command dcgplan)
  target_compile_definitions(test_crosscheck_command PRIVATE DCGPLAN_EXECUTABLE="$<TARGET_FILE:dcgplan>")
endif()

# Independence: its sources include no planner header, and its archive calls into no planner module.
add_test(NAME crosscheck:independence
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/independence_test.sh ${PROJECT_SOURCE_DIR} $<TARGET_FILE:dcgplan_crosscheck>)
