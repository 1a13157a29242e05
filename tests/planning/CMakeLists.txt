dcgplan_test(test_planning SOURCES test_planner.cpp test_ompl_planners.cpp test_shortcut.cpp LIBS dcgplan::planning dcgplan::io dcgplan::verify)
