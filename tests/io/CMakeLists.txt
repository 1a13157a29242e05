dcgplan_test(test_io
  SOURCES test_result_file.cpp
  LIBS dcgplan::io dcgplan::kinematics hdf5::hdf5_cpp hdf5::hdf5)
