dcgplan_test(test_qp
  SOURCES test_qp_oracle.cpp test_qp_solver.cpp test_qp_allocation.cpp
  LIBS dcgplan::qp)
# test_qp_allocation.cpp counts heap allocations; Eigen calls malloc directly, so wrap it.
target_link_options(test_qp PRIVATE -Wl,--wrap=malloc -Wl,--wrap=calloc -Wl,--wrap=realloc)
