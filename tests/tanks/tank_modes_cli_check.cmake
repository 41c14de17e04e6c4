# SPDX-License-Identifier: MIT
# Runs tank_modes on one command line (tests/tanks/CMakeLists.txt, issue #26): requires the exit
# status STATUS and output (stdout + stderr) matching PATTERN; on failure, nothing on stdout and
# one line on stderr; no ABSENT path afterwards.
# cmake -DEXE=<tank_modes> -DARGS=<a;b;..> -DSTATUS=<status> -DPATTERN=<regex> [-DABSENT=<paths>]
#       -P tank_modes_cli_check.cmake
execute_process(COMMAND "${EXE}" ${ARGS} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc STREQUAL STATUS)
  message(FATAL_ERROR "exit status ${rc}, expected ${STATUS}\nstdout:\n${out}\nstderr:\n${err}")
endif()
if(NOT "${out}${err}" MATCHES "${PATTERN}")
  message(FATAL_ERROR "the output does not match '${PATTERN}':\n${out}\n${err}")
endif()
if(NOT STATUS EQUAL 0)
  string(STRIP "${err}" line)
  if(NOT out STREQUAL "" OR line STREQUAL "" OR line MATCHES "\n")
    message(FATAL_ERROR "expected one line on stderr and nothing on stdout:\n${out}\n${err}")
  endif()
endif()
foreach(f IN LISTS ABSENT)
  if(EXISTS "${f}")
    message(FATAL_ERROR "${f} was created by a rejected command line")
  endif()
endforeach()
message(STATUS "exit status ${rc} as expected: ${out}${err}")
