# The synthetic result files of the io, verify and view tests (synthetic_result.hpp), compiled once.
add_library(dcgplan_test_synthetic STATIC synthetic_result.cpp)
target_include_directories(dcgplan_test_synthetic PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(dcgplan_test_synthetic PUBLIC dcgplan::io dcgplan::kinematics dcgplan::modes dcgplan::scenario
                      PRIVATE dcgplan_warnings)
target_compile_definitions(dcgplan_test_synthetic PRIVATE DCGPLAN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

dcgplan_test(test_io
  SOURCES test_result_file.cpp
  LIBS dcgplan_test_synthetic dcgplan::io dcgplan::kinematics hdf5::hdf5_cpp hdf5::hdf5)

# `dcgplan info` checked by running the program (built first).
if(TARGET dcgplan)
  dcgplan_test(test_info_command SOURCES test_info_command.cpp LIBS dcgplan_test_synthetic dcgplan::io nlohmann_json::nlohmann_json)
  add_dependencies(test_info_command dcgplan)
  target_compile_definitions(test_info_command PRIVATE DCGPLAN_EXECUTABLE="$<TARGET_FILE:dcgplan>")
endif()

# Bad result files through the reader and through `dcgplan info` / `dcgplan verify`.
if(TARGET dcgplan)
  dcgplan_test(test_bad_result_files SOURCES test_bad_result_files.cpp
               LIBS dcgplan_test_synthetic dcgplan::io dcgplan::kinematics dcgplan::modes hdf5::hdf5_cpp hdf5::hdf5)
  add_dependencies(test_bad_result_files dcgplan)
  target_compile_definitions(test_bad_result_files PRIVATE DCGPLAN_EXECUTABLE="$<TARGET_FILE:dcgplan>")
endif()
