# End-to-end checks of the dcgplan executable: exit codes, messages, files written or not.
foreach(check usage validate modes objects run execute simulate torques interrupt)
  add_test(NAME cli:${check}
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.sh ${check} $<TARGET_FILE:dcgplan> ${PROJECT_SOURCE_DIR})
endforeach()

# A few scenarios of the generality suite end to end, with one thread (deterministic). The whole
# suite over seeds is a benchmark (scripts/generality.sh), not a test.
set(generality_runs "cube_20mm 1" "cube_50mm 1" "box_40x60x100 4" "goal_on_belt 1" "goal_over_edge 1" "rotated_bases 1" "three_arms 1"
    "goal_up_face 1" "goal_yaw_range 1" "open_bin 1" "tall_box_near_base 1" "shelf_under_board 1" "slot 3" "slot_turned 1" "slot_out 1")
if(DCGPLAN_HAVE_ROBOTS)
  list(APPEND generality_runs "panda_and_iiwa 1" "panda_flange 1" "panda_moving_fingers 1")
endif()
foreach(run IN LISTS generality_runs)
  separate_arguments(run)
  list(GET run 0 scenario)
  list(GET run 1 seed)
  add_test(NAME generality:${scenario}
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/generality_test.sh $<TARGET_FILE:dcgplan> ${PROJECT_SOURCE_DIR} ${scenario} ${seed})
  set_tests_properties(generality:${scenario} PROPERTIES ENVIRONMENT "ROS_PACKAGE_PATH=${DCGPLAN_ROBOTS_DIR}" TIMEOUT 120)
endforeach()
