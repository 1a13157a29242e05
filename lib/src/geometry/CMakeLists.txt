dcgplan_module(geometry
  SOURCES shapes.cpp distance.cpp hull_shape.cpp scene.cpp robot.cpp world.cpp kept_apart.cpp
  DEPENDS dcgplan::core dcgplan::kinematics PkgConfig::BULLET64 assimp::assimp Eigen3::Eigen)
