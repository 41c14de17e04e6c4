# SPDX-License-Identifier: MIT
# ctest helper: a reproduction program given bad options must fail with a message and write nothing.
# Usage: cmake -DEXE=<program> -DOUT=<dir> -DARGS=a;b;c -DPATTERN=<regex> -P expect_failure.cmake
#   The program runs with --out OUT and ARGS; it must exit non-zero, print something matching
#   PATTERN (stdout or stderr), and OUT must not exist afterwards (nothing half-written).
if(NOT EXE OR NOT OUT OR NOT PATTERN)
  message(FATAL_ERROR "EXE, OUT and PATTERN must be set")
endif()
file(REMOVE_RECURSE "${OUT}")
execute_process(COMMAND "${EXE}" --out "${OUT}" ${ARGS}
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(rc EQUAL 0)
  message(FATAL_ERROR "'${ARGS}' was accepted (exit status 0):\n${out}\n${err}")
endif()
if(NOT "${out}${err}" MATCHES "${PATTERN}")
  message(FATAL_ERROR "the message does not match '${PATTERN}':\n${out}\n${err}")
endif()
if(EXISTS "${OUT}")
  message(FATAL_ERROR "a rejected command line created ${OUT}")
endif()
message(STATUS "rejected as expected (exit status ${rc}): ${err}")
