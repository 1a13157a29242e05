dcgplan_module(modes SOURCES box_object.cpp mode_graph.cpp scenario_modes.cpp DEPENDS dcgplan::scenario Eigen3::Eigen)
