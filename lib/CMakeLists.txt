# One static library per module; folders show the architecture:
#   core       - shared small types (poses, errors, version)
#   scenario   - YAML scenario: schema validation, semantic checks, the immutable Scenario value
#   modes      - the mode graph (supports x cube faces) and its edges
#   kinematics - URDF kinematic model, forward kinematics, Jacobians, bias accelerations
#   geometry   - collision shapes and signed distances (Bullet)
#   qp         - dense active-set QP solver with warm start
#   control    - the system, constraint-based controllers, simulateController, inverse kinematics
#   planning   - the tree search
#   io         - the HDF5 result file
#   verify     - the independent trajectory checker

# dcgplan_module(NAME SOURCES... [DEPENDS targets...]) defines dcgplan_NAME / dcgplan::NAME.
function(dcgplan_module name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPENDS" ${ARGN})
  add_library(dcgplan_${name} STATIC ${ARG_SOURCES})
  add_library(dcgplan::${name} ALIAS dcgplan_${name})
  target_include_directories(dcgplan_${name} PUBLIC ${PROJECT_SOURCE_DIR}/lib/include)
  target_link_libraries(dcgplan_${name} PUBLIC ${ARG_DEPENDS} PRIVATE dcgplan_warnings)
endfunction()

foreach(module IN LISTS DCGPLAN_MODULES)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/src/${module}/CMakeLists.txt)
    add_subdirectory(src/${module})
  endif()
endforeach()
