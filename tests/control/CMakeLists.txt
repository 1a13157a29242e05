dcgplan_test(test_control SOURCES test_controllers.cpp test_constraint_models.cpp test_grasp.cpp test_hold_graph.cpp test_joint_profile.cpp LIBS dcgplan::control dcgplan::scenario)
dcgplan_count_allocations(test_control)
