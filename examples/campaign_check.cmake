# ctest checks of slosh_campaign (examples/CMakeLists.txt):
#   cmake -DEXE=<slosh_campaign> -DMODE=<mode> -DOUT=<dir> -DSPEC=<json> [-DMPIEXEC=<mpiexec>
#         -DMPIFLAGS=<a;b>] -P campaign_check.cmake
# MODE run:        a small campaign (24 runs, 120 s, 2 threads): every output file, 24 rows, the
#                  trajectories of the 2 worst runs, the PNGs when gnuplot is installed.
# MODE mpi:        the same campaign with 1 thread, then under mpiexec -np 2 with 2 threads
#                  each: runs.csv byte for byte identical; a repeat of runs 3 and 17 alone
#                  (--indices) gives the same two rows.
# MODE interrupt:  SIGINT during a campaign: complete rows of the finished runs, a partial
#                  summary, exit status 130.
# MODE bad:        bad inputs (unknown parameter, negative sd, empty range, excluding
#                  truncation, --runs 0, unwritable --out): exit status 2, one line naming the
#                  field on stderr, nothing written.
cmake_minimum_required(VERSION 3.20)

function(run_campaign out_var rc_expected)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE o ERROR_VARIABLE e)
  if(NOT rc STREQUAL "${rc_expected}")
    message(FATAL_ERROR "exit status ${rc}, expected ${rc_expected}: ${ARGN}\n${o}\n${e}")
  endif()
  set(${out_var} "${o}${e}" PARENT_SCOPE)
endfunction()

file(REMOVE_RECURSE "${OUT}")
set(small --spec "${SPEC}" --runs 24 --t-end 120 --quiet)

if(MODE STREQUAL "run")
  run_campaign(log 0 "${EXE}" ${small} --threads 2 --out "${OUT}/a" --save-trajectories 2)
  foreach(f runs.csv summary.json envelopes.csv sensitivity.csv)
    if(NOT EXISTS "${OUT}/a/${f}")
      message(FATAL_ERROR "${f} not written\n${log}")
    endif()
  endforeach()
  file(STRINGS "${OUT}/a/runs.csv" rows)
  list(LENGTH rows n)
  if(NOT n EQUAL 25)
    message(FATAL_ERROR "runs.csv has ${n} lines, expected 25 (header + 24 runs)")
  endif()
  file(READ "${OUT}/a/summary.json" json)
  string(JSON requested GET "${json}" runs_requested)
  string(JSON partial GET "${json}" partial)
  string(JSON p99 GET "${json}" metrics peak_delta_deg p99)
  if(NOT requested EQUAL 24 OR NOT partial STREQUAL "OFF" OR p99 STREQUAL "")
    message(FATAL_ERROR "summary.json: runs_requested ${requested}, partial ${partial}, p99 ${p99}")
  endif()
  file(GLOB traj "${OUT}/a/trajectories/run_*.csv")
  list(LENGTH traj nt)
  if(NOT nt EQUAL 2)
    message(FATAL_ERROR "expected 2 saved trajectories, found ${nt}\n${log}")
  endif()
  find_program(GNUPLOT gnuplot)
  if(GNUPLOT)
    file(GLOB png "${OUT}/a/*.png")
    list(LENGTH png np)
    if(np LESS 10)
      message(FATAL_ERROR "expected the campaign PNGs, found ${np}\n${log}")
    endif()
  endif()
elseif(MODE STREQUAL "mpi")
  run_campaign(log 0 "${EXE}" ${small} --threads 1 --no-plots --out "${OUT}/threads")
  run_campaign(log 0 "${MPIEXEC}" -n 2 ${MPIFLAGS} "${EXE}" ${small} --threads 2 --no-plots
               --out "${OUT}/mpi")
  file(READ "${OUT}/threads/runs.csv" a)
  file(READ "${OUT}/mpi/runs.csv" b)
  if(NOT a STREQUAL b)
    message(FATAL_ERROR "runs.csv differs between 1 process x 1 thread and 2 processes x 2 threads")
  endif()
  file(READ "${OUT}/mpi/summary.json" json)
  string(JSON procs GET "${json}" processes)
  if(NOT procs EQUAL 2)
    message(FATAL_ERROR "summary.json: processes = ${procs}, expected 2\n${log}")
  endif()
  run_campaign(log 0 "${EXE}" ${small} --indices 17,3 --no-plots --out "${OUT}/again")
  file(STRINGS "${OUT}/threads/runs.csv" all)
  file(STRINGS "${OUT}/again/runs.csv" again)
  list(GET all 4 row3)
  list(GET all 18 row17)
  list(GET again 1 again3)
  list(GET again 2 again17)
  if(NOT row3 STREQUAL again3 OR NOT row17 STREQUAL again17)
    message(FATAL_ERROR "the repeated runs differ:\n${row3}\n${again3}\n${row17}\n${again17}")
  endif()
elseif(MODE STREQUAL "bad")
  file(MAKE_DIRECTORY "${OUT}")
  set(cases
      "unknown|{\"scenario\": \"two_mass_lyapunov\", \"dispersions\": {\"modes[0].omgea\": {\"fixed\": 1}}}|unknown parameter"
      "sd|{\"scenario\": \"two_mass_lyapunov\", \"dispersions\": {\"body.F\": {\"normal\": {\"sd\": -1}}}}|sd = -1"
      "range|{\"scenario\": \"two_mass_lyapunov\", \"dispersions\": {\"body.F\": {\"uniform\": {\"min\": 5, \"max\": 5}}}}|empty range"
      "truncation|{\"scenario\": \"two_mass_lyapunov\", \"dispersions\": {\"body.F\": {\"normal\": {\"mean\": 0, \"sd\": 1, \"min\": 50, \"max\": 60}}}}|excludes every value"
      "scenario|{\"scenario\": \"three_mass\"}|scenario = 'three_mass'"
      "fixed|{\"scenario\": \"two_mass_lyapunov\", \"dispersions\": {\"modes[0].zeta\": {\"fixed\": -0.1}}}|fixed\\.json: .*no run could fly")
  foreach(c IN LISTS cases)
    string(REPLACE "|" ";" parts "${c}")
    list(GET parts 0 name)
    list(GET parts 1 text)
    list(GET parts 2 expect)
    file(WRITE "${OUT}/${name}.json" "${text}")
    run_campaign(log 2 "${EXE}" --spec "${OUT}/${name}.json" --runs 5 --out "${OUT}/${name}_out")
    if(NOT log MATCHES "${expect}" OR EXISTS "${OUT}/${name}_out")
      message(FATAL_ERROR "${name}: expected '${expect}' and no output directory:\n${log}")
    endif()
  endforeach()
  # 2^64 does not fit the seed: refused, not clamped to 2^64 - 1.
  run_campaign(log 2 "${EXE}" --spec "${SPEC}" --runs 3 --seed 18446744073709551616
               --out "${OUT}/seed")
  if(NOT log MATCHES "seed.*must be <= 2\\^64 - 1" OR EXISTS "${OUT}/seed")
    message(FATAL_ERROR "--seed 2^64: ${log}")
  endif()
  run_campaign(log 2 "${EXE}" --spec "${SPEC}" --runs 0 --out "${OUT}/zero")
  if(NOT log MATCHES "--runs = 0" OR EXISTS "${OUT}/zero")
    message(FATAL_ERROR "--runs 0: ${log}")
  endif()
  file(WRITE "${OUT}/a_file" "x")
  run_campaign(log 2 "${EXE}" --spec "${SPEC}" --runs 3 --out "${OUT}/a_file/sub")
  if(NOT log MATCHES "--out = .*not a directory")
    message(FATAL_ERROR "unwritable --out: ${log}")
  endif()
elseif(MODE STREQUAL "interrupt")
  # SIGINT after 3 s (coreutils timeout) into a campaign of about 25 s: the finished runs are
  # written as complete rows, summary.json says partial, the exit status is 130.
  # --foreground: one SIGINT, to the program only. Without it timeout also signals its process
  # group, and the program, which takes a second SIGINT for "end now", may get two (a Ctrl-C on
  # a terminal sends one).
  find_program(TIMEOUT timeout REQUIRED)
  execute_process(COMMAND "${TIMEOUT}" --foreground --preserve-status -s INT 3 "${EXE}" --spec "${SPEC}"
                          --runs 2000 --threads 2 --quiet --no-plots --out "${OUT}/int"
                  RESULT_VARIABLE rc OUTPUT_VARIABLE o ERROR_VARIABLE e)
  if(NOT rc EQUAL 130)
    message(FATAL_ERROR "exit status ${rc}, expected 130 (interrupted)\n${o}\n${e}")
  endif()
  file(READ "${OUT}/int/summary.json" json)
  string(JSON partial GET "${json}" partial)
  string(JSON finished GET "${json}" runs_finished)
  if(NOT partial STREQUAL "ON" OR NOT finished GREATER 0 OR NOT finished LESS 2000)
    message(FATAL_ERROR "summary.json: partial ${partial}, runs_finished ${finished}")
  endif()
  file(STRINGS "${OUT}/int/runs.csv" rows)
  list(LENGTH rows n)
  math(EXPR expected "${finished} + 1")
  if(NOT n EQUAL expected)
    message(FATAL_ERROR "runs.csv has ${n} lines, expected ${expected} (header + finished runs)")
  endif()
  list(GET rows 0 header)
  string(REGEX REPLACE "[^,]" "" hc "${header}")
  foreach(row IN LISTS rows)
    string(REGEX REPLACE "[^,]" "" rcomma "${row}")
    if(NOT rcomma STREQUAL hc AND NOT row MATCHES "\"")
      message(FATAL_ERROR "incomplete row in runs.csv: ${row}")
    endif()
  endforeach()
  message(STATUS "interrupted after ${finished} of 2000 runs: ${n} lines in runs.csv")
else()
  message(FATAL_ERROR "MODE = '${MODE}': run, mpi, bad or interrupt")
endif()
