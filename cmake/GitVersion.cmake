# Writes OUTPUT (a header, from TEMPLATE) with the commit the source tree at SOURCE_DIR is at and whether it has
# changes, at build time: LADDER_GIT_COMMIT ("" outside git) and LADDER_GIT_DIRTY (0 or 1). The
# file is rewritten only when that changes, so a build with nothing new recompiles nothing.
#   cmake -DSOURCE_DIR=... -DTEMPLATE=.../git_version.h.in -DOUTPUT=... -DGIT_EXECUTABLE=... \
#         -P GitVersion.cmake
set(commit "")
set(dirty 0)
if(GIT_EXECUTABLE)
  execute_process(COMMAND ${GIT_EXECUTABLE} rev-parse HEAD WORKING_DIRECTORY ${SOURCE_DIR}
                  OUTPUT_VARIABLE commit OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET
                  RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    set(commit "")
  else()
    # Changes to tracked files, staged or not (untracked files are not the build's).
    execute_process(COMMAND ${GIT_EXECUTABLE} status --porcelain --untracked-files=no
                    WORKING_DIRECTORY ${SOURCE_DIR} OUTPUT_VARIABLE changes ERROR_QUIET)
    if(NOT changes STREQUAL "")
      set(dirty 1)
    endif()
  endif()
endif()
# configure_file leaves OUTPUT alone when its text would not change.
configure_file(${TEMPLATE} ${OUTPUT} @ONLY)
