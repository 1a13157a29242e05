configure_file(version.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/include/dcgplan/core/version.hpp @ONLY)
set(commit_source ${CMAKE_CURRENT_BINARY_DIR}/commit_id.cpp)
add_custom_target(dcgplan_commit_id
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUTPUT=${commit_source} -P ${PROJECT_SOURCE_DIR}/cmake/commit_id.cmake
  BYPRODUCTS ${commit_source}
  COMMENT "Commit id"
  VERBATIM)
dcgplan_module(core SOURCES atomic_file.cpp error.cpp pose.cpp ${commit_source} DEPENDS Eigen3::Eigen fmt::fmt)
add_dependencies(dcgplan_core dcgplan_commit_id)
set_source_files_properties(${commit_source} PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
target_include_directories(dcgplan_core PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}/include>)
