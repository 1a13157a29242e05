dcgplan_module(verify
  SOURCES verify.cpp
  DEPENDS dcgplan::io dcgplan::modes dcgplan::kinematics dcgplan::geometry Eigen3::Eigen)
