# SPDX-License-Identifier: MIT
# ctest case for excitation_sweep: a short sweep into a fresh directory; checks the CSV header,
# that the lowest-frequency normalized lateral force is ~1 (rigid fuel mass), and that an
# unknown option fails with a message and writes nothing.
# Usage: cmake -DEXE=<excitation_sweep> -DOUT=<scratch dir> -P excitation_sweep_check.cmake
if(NOT EXE OR NOT OUT)
  message(FATAL_ERROR "EXE and OUT must be set")
endif()
file(REMOVE_RECURSE "${OUT}")

execute_process(COMMAND "${EXE}" --out "${OUT}/run" --points 12 --no-plots
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "excitation_sweep failed (${rc}):\n${out}\n${err}")
endif()

set(expected_header
    "omega,omega_ratio,Fx_abs,Fx_phase_deg,Fx_norm,My_abs,My_phase_deg,Fx_undamped,My_undamped,q1_abs,q1_phase_deg,q2_abs,q2_phase_deg")
foreach(name mass_spring_lateral mass_spring_pitch pendulum_lateral pendulum_pitch)
  set(csv "${OUT}/run/${name}.csv")
  if(NOT EXISTS "${csv}")
    message(FATAL_ERROR "missing ${csv}")
  endif()
  file(STRINGS "${csv}" lines)
  list(LENGTH lines n)
  if(NOT n EQUAL 13)
    message(FATAL_ERROR "${csv}: expected 13 lines (header + 12 rows), got ${n}")
  endif()
  list(GET lines 0 header)
  if(NOT header STREQUAL expected_header)
    message(FATAL_ERROR "${csv}: unexpected header\n  ${header}\nexpected\n  ${expected_header}")
  endif()
  if(name MATCHES "lateral")
    list(GET lines 1 row)
    string(REPLACE "," ";" fields "${row}")
    list(GET fields 4 fx_norm)
    # CMake has no floating-point compare beyond the integer part: check the leading digits.
    if(NOT fx_norm MATCHES "^(1\\.00[0-9]*|0\\.99[0-9]*)$")
      message(FATAL_ERROR "${csv}: low-frequency |F_x|/(m_f X0 Omega^2) = ${fx_norm}, expected ~1")
    endif()
    message(STATUS "${name}: low-frequency normalized force ${fx_norm}")
  endif()
endforeach()
file(GLOB leftovers "${OUT}/run/*.tmp" "${OUT}/run/.excitation_sweep.tmp")
if(leftovers)
  message(FATAL_ERROR "temporary files left behind: ${leftovers}")
endif()

execute_process(COMMAND "${EXE}" --out "${OUT}/bad" --no-such-option
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(rc EQUAL 0)
  message(FATAL_ERROR "an unknown option was accepted")
endif()
if(NOT "${out}${err}" MATCHES "no-such-option")
  message(FATAL_ERROR "the error message does not name the unknown option:\n${out}\n${err}")
endif()
if(EXISTS "${OUT}/bad")
  message(FATAL_ERROR "a failed run created ${OUT}/bad")
endif()
file(REMOVE_RECURSE "${OUT}")
