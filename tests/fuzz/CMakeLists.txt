# Fuzz targets (docs/reliability.md). Each fuzz_<name>.cpp defines LLVMFuzzerTestOneInput:
#   scenario  scenario text -> parseScenario
#   urdf      URDF text -> KinematicModel::fromUrdfString, then kinematics on the model
#   result    edits of a valid result file (through the HDF5 API) -> readResultFile, then
#             verify::verifyResult and crosscheck::crosscheckResult
# Every build links them with replay_main.cpp as fuzz_replay_<name>, which ctest runs over the
# inputs of earlier findings (regression/<name>/) and the seeds kept in the repository, so the
# findings stay fixed with any compiler. With DCGPLAN_FUZZ=ON (clang) they are also linked with
# libFuzzer as fuzz_<name>, for scripts/fuzz.sh.
set(fuzz_names scenario urdf result)
set(fuzz_libs_scenario dcgplan::scenario)
set(fuzz_libs_urdf dcgplan::kinematics)
set(fuzz_libs_result dcgplan::io dcgplan::modes dcgplan::verify dcgplan::crosscheck hdf5::hdf5)

# Seeds in the repository, per target (the result target's are lists of edits).
set(fuzz_seeds_scenario ${PROJECT_SOURCE_DIR}/scenarios ${PROJECT_SOURCE_DIR}/tests/data/scenarios
    ${PROJECT_SOURCE_DIR}/tests/data/invalid ${PROJECT_SOURCE_DIR}/tests/data/generality)
set(fuzz_seeds_urdf ${PROJECT_SOURCE_DIR}/scenarios/robots ${PROJECT_SOURCE_DIR}/tests/data/invalid/broken.urdf)
if(DCGPLAN_HAVE_ROBOTS)
  file(GLOB_RECURSE robot_urdfs ${DCGPLAN_ROBOTS_DIR}/*.urdf)
  list(APPEND fuzz_seeds_urdf ${robot_urdfs})
endif()
set(fuzz_seeds_result ${CMAKE_CURRENT_SOURCE_DIR}/corpus/result)

foreach(name IN LISTS fuzz_names)
  set(variants fuzz_replay_${name})
  if(DCGPLAN_FUZZ)
    list(APPEND variants fuzz_${name})
  endif()
  foreach(target IN LISTS variants)
    add_executable(${target} fuzz_${name}.cpp)
    target_link_libraries(${target} PRIVATE ${fuzz_libs_${name}} dcgplan_warnings)
    target_compile_definitions(${target} PRIVATE DCGPLAN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  endforeach()
  target_sources(fuzz_replay_${name} PRIVATE replay_main.cpp)
  if(DCGPLAN_FUZZ)
    target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  endif()

  set(inputs ${fuzz_seeds_${name}})
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/regression/${name})
    list(APPEND inputs ${CMAKE_CURRENT_SOURCE_DIR}/regression/${name})
  endif()
  add_test(NAME fuzz:replay-${name} COMMAND fuzz_replay_${name} ${inputs})
  set_tests_properties(fuzz:replay-${name} PROPERTIES LABELS fuzz ENVIRONMENT "ROS_PACKAGE_PATH=${DCGPLAN_ROBOTS_DIR}")
endforeach()
