# SPDX-License-Identifier: MIT
# ctest helper: runs a reproduction program into a fresh directory and checks it succeeded cleanly.
# Usage: cmake -DEXE=<program> -DOUT=<dir> [-DARGS=a;b;c] [-DEXPECT=file1;file2] [-DPATTERN=<regex>]
#              -P run_example.cmake
#   OUT is removed first and passed as --out; ARGS are further arguments; every file of EXPECT
#   (relative to OUT) must exist afterwards and no *.part file may remain; PATTERN, when given,
#   must match the program's standard output.
if(NOT EXE OR NOT OUT)
  message(FATAL_ERROR "EXE and OUT must be set")
endif()
file(REMOVE_RECURSE "${OUT}")
execute_process(COMMAND "${EXE}" --out "${OUT}" ${ARGS}
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
message("${out}")
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "${EXE} failed (exit status ${rc}):\n${err}")
endif()
foreach(f IN LISTS EXPECT)
  if(NOT EXISTS "${OUT}/${f}")
    message(FATAL_ERROR "expected output ${OUT}/${f} is missing")
  endif()
endforeach()
file(GLOB parts "${OUT}/*.part")
if(parts)
  message(FATAL_ERROR "temporary files left behind: ${parts}")
endif()
if(PATTERN AND NOT out MATCHES "${PATTERN}")
  message(FATAL_ERROR "the output does not match '${PATTERN}'")
endif()
