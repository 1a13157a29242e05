dcgplan_test(test_planning SOURCES test_planner.cpp LIBS dcgplan::planning dcgplan::io dcgplan::verify)
