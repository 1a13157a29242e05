dcgplan_test(test_planning SOURCES test_planner.cpp test_ompl_planners.cpp test_shortcut.cpp test_target_sampler.cpp
  LIBS dcgplan::planning dcgplan::io dcgplan::verify dcgplan::run)
# test_target_sampler looks inside the planner: its target sampler is private to the module.
target_include_directories(test_planning PRIVATE ${PROJECT_SOURCE_DIR}/lib/src/planning)
