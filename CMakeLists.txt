cmake_minimum_required(VERSION 3.20)
project(dcgplan VERSION 0.1.0 LANGUAGES CXX C)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

# A compiler cache when Debian's ccache is installed: rebuilds of unchanged sources are cache hits
# (a first build is the same build, and nothing changes without ccache).
find_program(DCGPLAN_CCACHE ccache)
if(DCGPLAN_CCACHE AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  set(CMAKE_C_COMPILER_LAUNCHER "${DCGPLAN_CCACHE}")
  set(CMAKE_CXX_COMPILER_LAUNCHER "${DCGPLAN_CCACHE}")
  message(STATUS "dcgplan: compiling through ${DCGPLAN_CCACHE}")
endif()

option(DCGPLAN_BUILD_TESTS "Build the test suite" ON)
option(DCGPLAN_WERROR "Treat warnings in our own code as errors" OFF)
option(DCGPLAN_BUILD_BENCHMARKS "Build the Google Benchmark microbenchmarks" ON)
option(DCGPLAN_BUILD_PYTHON "Build the Python module (pybind11) and its tests" ON)
option(DCGPLAN_FUZZ "Instrument everything for libFuzzer and build the fuzz targets (clang only; scripts/fuzz.sh)" OFF)
set(DCGPLAN_ROBOTS_DIR "${CMAKE_CURRENT_SOURCE_DIR}/../shared/robots" CACHE PATH
    "Folder of third-party robot descriptions (Franka Panda, KUKA iiwa) used by some tests")

# Our own code compiles without warnings; dependencies' headers are included as SYSTEM.
# -Wconversion as GCC means it (narrowing, float to int): clang's also includes
# -Wsign-conversion, and signed indices into std::vector are deliberate here (Eigen's are signed).
add_library(dcgplan_warnings INTERFACE)
target_compile_options(dcgplan_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
  $<$<CXX_COMPILER_ID:Clang>:-Wno-sign-conversion> $<$<BOOL:${DCGPLAN_WERROR}>:-Werror>)

# The modules also go into the installed shared library (lib/CMakeLists.txt), so all code is
# position independent; without semantic interposition the compiler still inlines across our own
# functions as it does in an executable.
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
add_compile_options(-fno-semantic-interposition)
include(GNUInstallDirs)

if(DCGPLAN_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "DCGPLAN_FUZZ needs clang (libFuzzer): configure with -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_C_COMPILER=clang")
  endif()
  # Coverage feedback and the sanitizers in all our code; the fuzz targets add libFuzzer's main.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  # Eigen's small functions inlined at -O1 too: otherwise every coefficient access is a call with
  # its own coverage counters, and the planner runs 75 times slower than in Release (20 with this).
  add_compile_definitions("EIGEN_STRONG_INLINE=inline __attribute__((always_inline))")
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(PkgConfig REQUIRED)
# Double-precision Bullet (btScalar = double); never mix with the float build.
pkg_check_modules(BULLET64 REQUIRED IMPORTED_TARGET bullet-float64)
find_package(urdfdom REQUIRED)
# urdfdom's XML parser, for the line and column of a problem in a URDF.
pkg_check_modules(TINYXML REQUIRED IMPORTED_TARGET tinyxml)
find_package(assimp REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(spdlog REQUIRED)
find_package(fmt REQUIRED)  # every message and report line is formatted with fmt::format
find_package(HDF5 REQUIRED COMPONENTS C CXX)
find_package(nlohmann_json 3 REQUIRED)
find_package(valijson REQUIRED)
find_package(ompl 1.5 REQUIRED)  # OMPL's control-based planners as peers of our search
find_package(mujoco REQUIRED)  # the physics of dcgplan simulate (Debian's libmujoco-dev)
# Debian's mujoco 2.2.2 package names the include folders of its build's dependencies (qhull,
# tinyxml2...) that its headers do not need and that need not be installed: keep those that exist.
get_target_property(DCGPLAN_MUJOCO_INCLUDES mujoco::mujoco INTERFACE_INCLUDE_DIRECTORIES)
if(DCGPLAN_MUJOCO_INCLUDES)
  list(FILTER DCGPLAN_MUJOCO_INCLUDES EXCLUDE REGEX "^$")
  set(DCGPLAN_MUJOCO_EXISTING "")
  foreach(dir IN LISTS DCGPLAN_MUJOCO_INCLUDES)
    if(EXISTS "${dir}" OR dir MATCHES "^\\$<")
      list(APPEND DCGPLAN_MUJOCO_EXISTING "${dir}")
    endif()
  endforeach()
  set_target_properties(mujoco::mujoco PROPERTIES INTERFACE_INCLUDE_DIRECTORIES "${DCGPLAN_MUJOCO_EXISTING}")
endif()

# The library's modules in dependency order (lib/src/<module>, tests/<module>).
set(DCGPLAN_MODULES core kinematics geometry qp scenario modes control planning io crosscheck verify view run execute simulate)

include(cmake/python.cmake)
# Instrumented code (fuzzing, sanitizers) does not load into an uninstrumented Python: such builds
# have no Python module and no tests of it.
string(TOUPPER "${CMAKE_BUILD_TYPE}" DCGPLAN_BUILD_TYPE_UPPER)
if(DCGPLAN_BUILD_PYTHON AND (DCGPLAN_FUZZ OR "${CMAKE_CXX_FLAGS} ${CMAKE_CXX_FLAGS_${DCGPLAN_BUILD_TYPE_UPPER}}" MATCHES "-fsanitize"))
  message(STATUS "dcgplan: no Python module in an instrumented build (fuzzing, sanitizers)")
  set(DCGPLAN_BUILD_PYTHON OFF)
endif()

add_subdirectory(lib)
add_subdirectory(app)
if(DCGPLAN_BUILD_PYTHON)
  add_subdirectory(python)
endif()

if(DCGPLAN_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
