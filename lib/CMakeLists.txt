# One static library per module; folders show the architecture:
#   core       - shared small types (poses, errors, version)
#   scenario   - YAML scenario: schema validation, semantic checks, the immutable Scenario value
#   modes      - the mode graph (supports x cube faces) and its edges
#   kinematics - URDF kinematic model, forward kinematics, Jacobians, bias accelerations, dynamics
#   geometry   - collision shapes and signed distances (Bullet)
#   qp         - dense active-set QP solver with warm start
#   control    - the system, constraint-based controllers, simulateController, inverse kinematics
#   planning   - the tree search
#   io         - the HDF5 result file
#   crosscheck - a second verifier that shares only the result file's reader with the planner
#   verify     - the independent trajectory checker
#   run        - one planning run as `dcgplan run` and the Python module make it
#   execute    - a plan executed in worlds that differ from its scenario
#   simulate   - a plan replayed in MuJoCo

# dcgplan_module(NAME SOURCES... [DEPENDS targets...]) defines dcgplan_NAME / dcgplan::NAME.
function(dcgplan_module name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPENDS" ${ARGN})
  add_library(dcgplan_${name} STATIC ${ARG_SOURCES})
  add_library(dcgplan::${name} ALIAS dcgplan_${name})
  target_include_directories(dcgplan_${name} PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/lib/include>)
  target_link_libraries(dcgplan_${name} PUBLIC ${ARG_DEPENDS} PRIVATE dcgplan_warnings)
endfunction()

foreach(module IN LISTS DCGPLAN_MODULES)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/src/${module}/CMakeLists.txt)
    add_subdirectory(src/${module})
  endif()
endforeach()

# The installed library, dcgplan::dcgplan: every module in one shared library. Its public headers
# use only Eigen; Bullet, FCL, KDL, assimp, urdfdom, yaml-cpp, HDF5 and the JSON libraries stay
# inside it (linked privately), so a user's project needs none of them to build against dcgplan.
add_library(dcgplan_library SHARED)
add_library(dcgplan::dcgplan ALIAS dcgplan_library)
set_target_properties(dcgplan_library PROPERTIES
  OUTPUT_NAME dcgplan EXPORT_NAME dcgplan
  VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR})
foreach(module IN LISTS DCGPLAN_MODULES)
  target_sources(dcgplan_library PRIVATE $<TARGET_OBJECTS:dcgplan_${module}>)
  # The module's own dependencies; its archive adds nothing (its objects are already in).
  target_link_libraries(dcgplan_library PRIVATE dcgplan_${module})
endforeach()
target_link_libraries(dcgplan_library PUBLIC Eigen3::Eigen)
target_include_directories(dcgplan_library PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/lib/include>
  $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/lib/src/core/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(dcgplan_library PUBLIC cxx_std_20)

# cmake --install: the library, its headers (with the generated version.hpp), the scenario schema
# and the CMake package (find_package(dcgplan) -> dcgplan::dcgplan). The program is installed by
# app/CMakeLists.txt.
include(CMakePackageConfigHelpers)
set(DCGPLAN_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/dcgplan)
install(TARGETS dcgplan_library EXPORT dcgplanTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/lib/include/dcgplan ${PROJECT_BINARY_DIR}/lib/src/core/include/dcgplan
  DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} FILES_MATCHING PATTERN "*.hpp")
install(FILES ${PROJECT_SOURCE_DIR}/schemas/scenario.schema.json DESTINATION ${CMAKE_INSTALL_DATADIR}/dcgplan)
install(EXPORT dcgplanTargets NAMESPACE dcgplan:: DESTINATION ${DCGPLAN_CMAKE_DIR})
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/dcgplanConfig.cmake.in
  ${PROJECT_BINARY_DIR}/dcgplanConfig.cmake INSTALL_DESTINATION ${DCGPLAN_CMAKE_DIR} PATH_VARS CMAKE_INSTALL_DATADIR)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/dcgplanConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/dcgplanConfig.cmake ${PROJECT_BINARY_DIR}/dcgplanConfigVersion.cmake
  DESTINATION ${DCGPLAN_CMAKE_DIR})
