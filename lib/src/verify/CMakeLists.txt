dcgplan_module(verify
  SOURCES verify.cpp route_bound.cpp torques.cpp
  DEPENDS dcgplan::io dcgplan::modes dcgplan::kinematics dcgplan::geometry Eigen3::Eigen)
