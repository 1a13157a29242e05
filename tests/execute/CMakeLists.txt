dcgplan_test(test_execute SOURCES test_execute.cpp LIBS dcgplan::execute dcgplan::run dcgplan::verify dcgplan::io dcgplan::scenario)
