dcgplan_test(test_modes SOURCES test_mode_graph.cpp LIBS dcgplan::modes)
