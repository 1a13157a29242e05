# A project of a dcgplan user: built against an installed dcgplan with find_package
# (tests/scripts/install_test.sh). It needs only CMake, a C++20 compiler and Eigen.
cmake_minimum_required(VERSION 3.20)
project(dcgplan_consumer LANGUAGES CXX)

find_package(dcgplan 0.1 REQUIRED)

add_executable(plan_one consumer.cpp)
target_link_libraries(plan_one PRIVATE dcgplan::dcgplan)
target_compile_definitions(plan_one PRIVATE DCGPLAN_SCHEMA_FILE="${DCGPLAN_SCHEMA_FILE}")
