dcgplan_test(test_qp
  SOURCES test_qp_oracle.cpp test_qp_solver.cpp test_qp_allocation.cpp
  LIBS dcgplan::qp)
dcgplan_count_allocations(test_qp)  # test_qp_allocation.cpp
