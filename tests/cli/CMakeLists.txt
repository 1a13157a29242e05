# End-to-end checks of the dcgplan executable: exit codes, messages, files written or not.
foreach(check usage validate modes run interrupt)
  add_test(NAME cli:${check}
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.sh ${check} $<TARGET_FILE:dcgplan> ${PROJECT_SOURCE_DIR})
endforeach()
