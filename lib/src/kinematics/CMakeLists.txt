dcgplan_module(kinematics
  SOURCES model.cpp algorithms.cpp
  DEPENDS dcgplan::core Eigen3::Eigen urdfdom::urdfdom_model)
