dcgplan_module(control SOURCES system.cpp worker.cpp grasp.cpp hold_graph.cpp controller.cpp controller_model.cpp laws/random.cpp laws/transition.cpp joint_profile.cpp inverse_kinematics.cpp
  constraints/collision_barrier.cpp constraints/joint_limits.cpp constraints/surface_contact.cpp constraints/grasp_pose.cpp
  constraints/placement.cpp constraints/torque_limits.cpp
  DEPENDS dcgplan::scenario dcgplan::modes dcgplan::kinematics dcgplan::geometry dcgplan::qp Eigen3::Eigen)
