configure_file(version.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/include/dcgplan/core/version.hpp @ONLY)
dcgplan_module(core SOURCES atomic_file.cpp error.cpp pose.cpp DEPENDS Eigen3::Eigen)
target_include_directories(dcgplan_core PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}/include>)
