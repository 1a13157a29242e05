# Writes OUTPUT, a source file defining dcgplan::kCommit as `git describe --always --dirty` of
# SOURCE_DIR ("unknown" outside a git checkout). Run at every build (a custom target), it rewrites
# the file only when the commit changed, so an unchanged checkout rebuilds nothing.
execute_process(
  COMMAND git -C "${SOURCE_DIR}" describe --always --dirty --abbrev=12
  OUTPUT_VARIABLE commit OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET RESULT_VARIABLE failed)
if(failed OR commit STREQUAL "")
  set(commit "unknown")
endif()
set(text "// Generated at build time by cmake/commit_id.cmake.\n#include \"dcgplan/core/version.hpp\"\n\nnamespace dcgplan {\nconst char* const kCommit = \"${commit}\";\n}  // namespace dcgplan\n")
if(EXISTS "${OUTPUT}")
  file(READ "${OUTPUT}" old)
endif()
if(NOT old STREQUAL text)
  file(WRITE "${OUTPUT}" "${text}")
endif()
