dcgplan_module(io
  SOURCES result_file.cpp hdf5_util.cpp world_layout.cpp
  DEPENDS dcgplan::core dcgplan::scenario dcgplan::modes dcgplan::geometry Eigen3::Eigen hdf5::hdf5_cpp hdf5::hdf5)
