# SPDX-License-Identifier: MIT
# ctest helper: the command-line programs installed by `cmake --install` (bin/tank_modes,
# bin/tvc_margins, bin/slosh_campaign) run from the prefix, and their gnuplot scripts are in
# share/slosh/plots. Usage: cmake -DPREFIX=<install prefix> -DWORK=<scratch dir> -P installed_programs.cmake
if(NOT PREFIX OR NOT WORK)
  message(FATAL_ERROR "PREFIX and WORK must be set")
endif()
foreach(prog tank_modes tvc_margins slosh_campaign)
  if(NOT EXISTS "${PREFIX}/bin/${prog}")
    message(FATAL_ERROR "cmake --install did not install bin/${prog}")
  endif()
  execute_process(COMMAND "${PREFIX}/bin/${prog}" --version RESULT_VARIABLE rc OUTPUT_VARIABLE out
                  ERROR_VARIABLE err)
  if(NOT rc EQUAL 0 OR NOT out MATCHES "slosh [0-9]")
    message(FATAL_ERROR "${PREFIX}/bin/${prog} --version: exit status ${rc}\n${out}${err}")
  endif()
endforeach()
foreach(gp tank_modes.gp margins.gp campaign.gp)
  if(NOT EXISTS "${PREFIX}/share/slosh/plots/${gp}")
    message(FATAL_ERROR "cmake --install did not install share/slosh/plots/${gp}")
  endif()
endforeach()
# A tank sweep from the installed program, with its plots when gnuplot is there.
file(REMOVE_RECURSE "${WORK}")
execute_process(COMMAND "${PREFIX}/bin/tank_modes" --shape cylinder --radius 1 --sweep-fill 3
                        --out "${WORK}/sweep"
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "installed tank_modes --sweep-fill: exit status ${rc}\n${out}${err}")
endif()
file(GLOB csv "${WORK}/sweep/*.csv")
if(NOT csv)
  message(FATAL_ERROR "installed tank_modes --sweep-fill wrote no CSV into ${WORK}/sweep:\n${out}")
endif()
find_program(GNUPLOT gnuplot)
if(GNUPLOT)
  file(GLOB png "${WORK}/sweep/*.png")
  if(NOT png)
    message(FATAL_ERROR "installed tank_modes drew no plot (gnuplot is ${GNUPLOT}):\n${out}${err}")
  endif()
endif()
message(STATUS "installed programs run: ${out}")
