dcgplan_test(test_verify
  SOURCES test_verify.cpp
  LIBS dcgplan::verify dcgplan::io dcgplan::kinematics)
