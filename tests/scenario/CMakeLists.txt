dcgplan_test(test_scenario SOURCES test_scenario.cpp test_invalid_corpus.cpp
             LIBS dcgplan::scenario nlohmann_json::nlohmann_json)
