# Writes OUT (a one-line C++ header) with the commit of SRC, run at every
# build so provenance never names a stale commit: `git describe --always
# --dirty` gives the short hash plus "-dirty" when the tree has uncommitted
# changes. The file is rewritten only when the text changes, so an unchanged
# commit recompiles nothing.
execute_process(COMMAND git describe --always --dirty --abbrev=7
  WORKING_DIRECTORY ${SRC} OUTPUT_VARIABLE commit OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET
  RESULT_VARIABLE failed)
if(failed OR NOT commit)
  set(commit "unknown")
endif()
set(text "#define SOILUNIT_GIT_COMMIT \"${commit}\"\n")
if(EXISTS ${OUT})
  file(READ ${OUT} old)
endif()
if(NOT old STREQUAL text)
  file(WRITE ${OUT} "${text}")
endif()
