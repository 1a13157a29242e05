find_package(benchmark REQUIRED)

# Each bench_<module>.cpp is one Google Benchmark executable linked to that module.
foreach(module IN LISTS DCGPLAN_MODULES)
  set(source ${CMAKE_CURRENT_SOURCE_DIR}/bench_${module}.cpp)
  if(EXISTS ${source} AND TARGET dcgplan_${module})
    add_executable(bench_${module} ${source})
    target_link_libraries(bench_${module} PRIVATE dcgplan::${module} benchmark::benchmark dcgplan_warnings)
    target_compile_definitions(bench_${module} PRIVATE DCGPLAN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
    target_include_directories(bench_${module} PRIVATE ${PROJECT_SOURCE_DIR}/tests/common ${PROJECT_SOURCE_DIR}/tests/io)
  endif()
endforeach()
