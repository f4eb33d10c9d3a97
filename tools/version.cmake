# version.cmake: write the generated squama_version.h (cmake -P): the
# version, and the git revision of the source tree now ("-dirty" with
# uncommitted changes, "unknown" outside git).  Run at configure time and
# again at every build, so a commit made after configuring never leaves an
# old revision in the outputs' provenance; the header is rewritten only
# when it changes.  -DSRC=source dir -DOUT=header -DVERSION=x.y.z
execute_process(COMMAND git rev-parse --short=12 HEAD
                WORKING_DIRECTORY ${SRC}
                OUTPUT_VARIABLE SQUAMA_GIT_REV OUTPUT_STRIP_TRAILING_WHITESPACE
                ERROR_QUIET RESULT_VARIABLE _git_rc)
if(NOT _git_rc EQUAL 0 OR SQUAMA_GIT_REV STREQUAL "")
  set(SQUAMA_GIT_REV "unknown")
else()
  execute_process(COMMAND git status --porcelain --untracked-files=no
                  WORKING_DIRECTORY ${SRC}
                  OUTPUT_VARIABLE _dirty OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
  if(NOT _dirty STREQUAL "")
    set(SQUAMA_GIT_REV "${SQUAMA_GIT_REV}-dirty")
  endif()
endif()
set(PROJECT_VERSION ${VERSION})
configure_file(${SRC}/src/version.h.in ${OUT} @ONLY)
