dcgplan_module(control SOURCES system.cpp worker.cpp grasp.cpp controller.cpp inverse_kinematics.cpp
  DEPENDS dcgplan::scenario dcgplan::modes dcgplan::kinematics dcgplan::geometry dcgplan::qp Eigen3::Eigen)
