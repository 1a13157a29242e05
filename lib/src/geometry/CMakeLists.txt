dcgplan_module(geometry
  SOURCES shapes.cpp distance.cpp
  DEPENDS dcgplan::core PkgConfig::BULLET64 assimp::assimp Eigen3::Eigen)
