# Run at every build (tools/common/CMakeLists.txt): writes the checkout's
# commit into OUT, touching the file only when the commit changed, so a
# binary never reports a commit other than the one it was built from and an
# unchanged commit rebuilds nothing. "unknown" outside a git checkout.
execute_process(COMMAND git rev-parse --short HEAD
                WORKING_DIRECTORY ${SOURCE_DIR}
                OUTPUT_VARIABLE commit OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT commit)
  set(commit unknown)
endif()
set(text "#pragma once\n// Generated at build time by cmake/write_build_commit.cmake; do not edit.\n#define IMB_BUILD_COMMIT \"${commit}\"\n")
if(EXISTS ${OUT})
  file(READ ${OUT} old)
endif()
if(NOT "${old}" STREQUAL "${text}")
  file(WRITE ${OUT} "${text}")
endif()
