dcgplan_module(modes SOURCES object_shape.cpp mode_graph.cpp mode_product.cpp scenario_modes.cpp DEPENDS dcgplan::scenario dcgplan::kinematics dcgplan::geometry Eigen3::Eigen)
