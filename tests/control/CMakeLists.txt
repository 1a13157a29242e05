dcgplan_test(test_control SOURCES test_controllers.cpp LIBS dcgplan::control)
dcgplan_count_allocations(test_control)
