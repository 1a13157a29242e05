dcgplan_module(modes SOURCES mode_graph.cpp scenario_modes.cpp DEPENDS dcgplan::scenario Eigen3::Eigen)
