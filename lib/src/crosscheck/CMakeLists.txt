# The independent verifier. It depends on the result file's reader (io), core's errors and
# third-party libraries only: KDL and kdl_parser (kinematics and dynamics from the stored URDF
# text), urdfdom (the URDF's tree and collision elements), FCL (distances) and assimp (meshes).
# kdl_parser is found by hand: its CMake package pulls in ROS tooling.
find_package(fcl REQUIRED)
find_package(orocos_kdl REQUIRED)
find_library(KDL_PARSER_LIB kdl_parser REQUIRED)
find_path(KDL_PARSER_INCLUDE_DIR kdl_parser/kdl_parser.hpp REQUIRED)

dcgplan_module(crosscheck
  SOURCES crosscheck.cpp collision_world.cpp stored_robot.cpp joint_torques.cpp convex_hull.cpp mesh_file.cpp report.cpp
  DEPENDS dcgplan::io dcgplan::core Eigen3::Eigen)
target_include_directories(dcgplan_crosscheck SYSTEM PRIVATE ${orocos_kdl_INCLUDE_DIRS} ${KDL_PARSER_INCLUDE_DIR})
target_link_libraries(dcgplan_crosscheck PRIVATE fcl ${KDL_PARSER_LIB} ${orocos_kdl_LIBRARIES} urdfdom::urdfdom_model assimp::assimp)

# Independence, enforced here: of dcgplan's modules the verifier links only io and core.
get_target_property(crosscheck_links dcgplan_crosscheck LINK_LIBRARIES)
foreach(module IN ITEMS kinematics geometry qp scenario modes control planning verify run)
  foreach(link IN LISTS crosscheck_links)
    if(link MATCHES "dcgplan(::|_)${module}$")
      message(FATAL_ERROR "dcgplan::crosscheck must not link dcgplan::${module} (it links ${crosscheck_links})")
    endif()
  endforeach()
endforeach()
