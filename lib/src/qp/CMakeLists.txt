dcgplan_module(qp SOURCES solver.cpp kkt.cpp DEPENDS Eigen3::Eigen)
