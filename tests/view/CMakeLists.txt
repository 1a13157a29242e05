dcgplan_test(test_view
  SOURCES test_scene.cpp test_export.cpp test_page.cpp
  LIBS dcgplan_test_synthetic dcgplan::view dcgplan::io dcgplan::kinematics dcgplan::modes dcgplan::scenario nlohmann_json::nlohmann_json)
target_include_directories(test_view PRIVATE ${PROJECT_SOURCE_DIR}/tests/io)
if(DCGPLAN_HAVE_ROBOTS)
  target_compile_definitions(test_view PRIVATE DCGPLAN_TEST_ROBOTS)
endif()
