dcgplan_test(test_modes SOURCES test_mode_graph.cpp test_mode_product.cpp test_object_shape.cpp LIBS dcgplan::modes)
