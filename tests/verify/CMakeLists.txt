dcgplan_test(test_verify
  SOURCES test_verify.cpp
  LIBS dcgplan_test_synthetic dcgplan::verify dcgplan::io dcgplan::kinematics)

dcgplan_test(test_route_bound SOURCES test_route_bound.cpp LIBS dcgplan::verify)

# One pair set for the controllers and the verifier.
dcgplan_test(test_pair_set SOURCES test_pair_set.cpp LIBS dcgplan::control dcgplan::verify dcgplan::io dcgplan::scenario)
if(DCGPLAN_HAVE_ROBOTS)
  target_compile_definitions(test_pair_set PRIVATE DCGPLAN_TEST_ROBOTS)
endif()

# `dcgplan verify` checked by running the program (built first).
if(TARGET dcgplan)
  dcgplan_test(test_verify_command SOURCES test_verify_command.cpp LIBS dcgplan_test_synthetic dcgplan::io)
  add_dependencies(test_verify_command dcgplan)
  target_compile_definitions(test_verify_command PRIVATE DCGPLAN_EXECUTABLE="$<TARGET_FILE:dcgplan>")
endif()
