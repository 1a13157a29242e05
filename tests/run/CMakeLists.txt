dcgplan_test(test_run SOURCES test_run.cpp LIBS dcgplan::run dcgplan::scenario)
