dcgplan_test(test_verify
  SOURCES test_verify.cpp
  LIBS dcgplan::verify dcgplan::io dcgplan::kinematics)

# `dcgplan verify` checked by running the program (built first).
if(TARGET dcgplan)
  dcgplan_test(test_verify_command SOURCES test_verify_command.cpp LIBS dcgplan::io)
  add_dependencies(test_verify_command dcgplan)
  target_compile_definitions(test_verify_command PRIVATE DCGPLAN_EXECUTABLE="$<TARGET_FILE:dcgplan>")
endif()
