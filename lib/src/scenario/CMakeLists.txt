# The JSON Schema is compiled in, so an installed dcgplan validates without the source tree.
set(schema_file ${PROJECT_SOURCE_DIR}/schemas/scenario.schema.json)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${schema_file})
file(READ ${schema_file} DCGPLAN_SCHEMA_TEXT)
configure_file(schema_text.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/schema_text.cpp @ONLY)

dcgplan_module(scenario
  SOURCES loader.cpp schema_validation.cpp yaml_document.cpp ${CMAKE_CURRENT_BINARY_DIR}/schema_text.cpp
  DEPENDS dcgplan::core dcgplan::kinematics dcgplan::geometry Eigen3::Eigen nlohmann_json::nlohmann_json)
target_include_directories(dcgplan_scenario PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(dcgplan_scenario PRIVATE yaml-cpp valijson)
# GCC 12 reports a false -Wrestrict inside valijson's json_pointer helpers, inlined into this file.
set_source_files_properties(schema_validation.cpp PROPERTIES COMPILE_OPTIONS $<$<CXX_COMPILER_ID:GNU>:-Wno-restrict>)
