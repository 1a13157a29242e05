dcgplan_module(io
  SOURCES result_file.cpp hdf5_util.cpp
  DEPENDS dcgplan::core dcgplan::scenario dcgplan::modes Eigen3::Eigen hdf5::hdf5_cpp hdf5::hdf5)
target_link_libraries(dcgplan_io PRIVATE assimp::assimp)
