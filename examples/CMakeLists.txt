# Example programs (Vega AVUM reproductions, README usage example, ...).
# Added by the top-level CMakeLists.txt when SLOSH_BUILD_EXAMPLES is ON (default: top-level only).
#
# Conventions for the examples added here later:
#   * command-line parsing with CLI11 (Debian: libcli11-dev);
#   * every reproduction program is run by the `reproduce` target (scripts/reproduce.sh) and
#     writes its results and plots below SLOSH_RESULTS_DIR.

# The example programs compile at -O1 in Release: each runs in well under a second, their closed
# loops mostly come from slosh_instances (-O3) and their numerics from slosh::compiled, and -O1
# compiles them about 20 % faster than -O2 (all examples: about 240 s of CPU against 300 s;
# depletion.cpp 30 s against 36 s) with the same output: every CSV file the example ctests
# write is byte-identical to the -O2 build's but for the wall_s column (docs/development.md,
# "Session 21"). The benchmarks stay at -O3, the tests at -O2.
add_compile_options("$<$<CONFIG:Release>:-O1>")

find_package(CLI11 CONFIG QUIET)
if(NOT CLI11_FOUND)
  message(FATAL_ERROR
    "SLOSH_BUILD_EXAMPLES is ON but CLI11 (CMake package CLI11) was not found.\n"
    "Install it (Debian: apt-get install libcli11-dev) or configure with "
    "-DSLOSH_BUILD_EXAMPLES=OFF.")
endif()

# The README's usage example: compiled and run by the test suite, in header-only mode (the
# mode users get by default; everything else here links slosh::compiled / slosh_instances).
add_executable(readme_usage readme_usage.cpp)
target_link_libraries(readme_usage PRIVATE slosh::cvode slosh_warnings)
if(SLOSH_BUILD_TESTS)
  add_test(NAME example.readme_usage COMMAND readme_usage)
endif()

set(SLOSH_RESULTS_DIR "${PROJECT_SOURCE_DIR}/results" CACHE PATH
    "Directory the reproduction examples write their results and plots to")

# --- Vega AVUM reproductions (thesis chapters 3 and 4), see docs/reproduction.md ------------
# Each program writes <run>.csv, summary_<program>.csv and (with gnuplot) PNGs made by
# plots/<case>.gp into --out; common.hpp holds the shared options, output and summary code.
# depletion: the two-mass and pendulum cases with a tank draining over the burn (issue #14).
set(SLOSH_REPRODUCTION_PROGRAMS
    two_mass_lyapunov four_mass_lyapunov mass_spring_lqr pendulum_lqr pendulum_lyapunov depletion)
foreach(prog IN LISTS SLOSH_REPRODUCTION_PROGRAMS)
  add_executable(${prog} ${prog}.cpp)
  target_link_libraries(${prog} PRIVATE slosh_instances CLI11::CLI11 slosh_warnings)
  target_compile_definitions(${prog} PRIVATE SLOSH_EXAMPLES_PLOTS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/plots")
endforeach()

if(SLOSH_BUILD_TESTS)
  # Issue #12: at --rtol 1 --atol 1 the printed law "diverges" at 0.358 s, yet the coarse run used
  # to call it regulated. Every run's energy balance is now far off (3e-2 of E), so no verdict
  # is given: "UNRESOLVED" is printed and "regulated" never is.
  add_test(NAME example.verdict_needs_a_resolved_run
           COMMAND two_mass_lyapunov --rtol 1 --atol 1 --t-end 20
                   --out "${CMAKE_CURRENT_BINARY_DIR}/unresolved_check")
  set_tests_properties(example.verdict_needs_a_resolved_run PROPERTIES
    PASS_REGULAR_EXPRESSION "UNRESOLVED at this tolerance"
    FAIL_REGULAR_EXPRESSION "[(]<= 2 % left[)]")
  # Issue #26: no wrong verdict at any tolerance. Each program at --rtol 1, 0.1, 1e-2 and 1e-3:
  # every run says UNRESOLVED (and nothing else of a verdict), or gives the converged run's
  # verdict (examples/tests/verdict_at_any_tolerance.py). The energy gate alone let
  # two_mass_lyapunov --rtol 0.1 call 1.01 m of slosh EXCEEDED (converged: 0.15 m, within) and
  # depletion --rtol 1 --atol 1 report a burn-out where the converged run loses attitude.
  find_package(Python3 COMPONENTS Interpreter)
  if(Python3_Interpreter_FOUND)
    foreach(prog IN LISTS SLOSH_REPRODUCTION_PROGRAMS)
      add_test(NAME example.${prog}.verdict_at_any_tolerance
               COMMAND "${Python3_EXECUTABLE}"
                       "${CMAKE_CURRENT_SOURCE_DIR}/tests/verdict_at_any_tolerance.py"
                       $<TARGET_FILE:${prog}> "${CMAKE_CURRENT_BINARY_DIR}/verdict-${prog}"
                       1:1 0.1:1e-10 1e-2:1e-10 1e-3:1e-10)
      set_tests_properties(example.${prog}.verdict_at_any_tolerance PROPERTIES TIMEOUT 300)
    endforeach()
  endif()
endif()

# Collects every summary_*.csv of a results directory into one table (summary.md, summary.csv).
add_executable(reproduce_summary reproduce_summary.cpp)
target_link_libraries(reproduce_summary PRIVATE slosh::slosh CLI11::CLI11 slosh_warnings)
# summary.md links docs/reproduction.md of this source tree.
target_compile_definitions(reproduce_summary PRIVATE SLOSH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# The `reproduce` target (scripts/reproduce.sh): every reproduction program into
# SLOSH_RESULTS_DIR, then the summary table. Defined at the end of this directory (deferred) so
# that it also runs programs appended below, such as excitation_sweep, when they exist.
function(slosh_define_reproduce_target)
  set(commands)
  foreach(prog IN LISTS SLOSH_REPRODUCTION_PROGRAMS)
    list(APPEND commands COMMAND $<TARGET_FILE:${prog}> --out "${SLOSH_RESULTS_DIR}")
  endforeach()
  set(deps ${SLOSH_REPRODUCTION_PROGRAMS} reproduce_summary)
  if(TARGET excitation_sweep)
    list(APPEND commands COMMAND $<TARGET_FILE:excitation_sweep> --out "${SLOSH_RESULTS_DIR}/excitation")
    list(APPEND deps excitation_sweep)
  endif()
  if(TARGET tvc_margins)
    list(APPEND commands COMMAND $<TARGET_FILE:tvc_margins> --out "${SLOSH_RESULTS_DIR}/margins")
    list(APPEND deps tvc_margins)
  endif()
  if(TARGET spatial_avum)
    list(APPEND commands COMMAND $<TARGET_FILE:spatial_avum> --out "${SLOSH_RESULTS_DIR}/spatial_avum")
    list(APPEND deps spatial_avum)
  endif()
  if(TARGET swirl)
    list(APPEND commands COMMAND $<TARGET_FILE:swirl> --out "${SLOSH_RESULTS_DIR}/swirl")
    list(APPEND deps swirl)
  endif()
  if(TARGET baffle_sizing)
    list(APPEND commands COMMAND $<TARGET_FILE:baffle_sizing> --out "${SLOSH_RESULTS_DIR}/baffles")
    list(APPEND deps baffle_sizing)
  endif()
  if(TARGET tank_modes)
    # Slosh modes against fill fraction (docs/tanks.md, "The tank_modes program"): R = 1 m,
    # a = 2 m/s^2 (an upper stage), rho = 1000 kg/m^3, 3 modes, 37 fills from 0.05 to 0.95;
    # cylinder 4 m tall (closed form), sphere, capsule with 2 m between its heads (FE).
    set(sweep --radius 1 --accel 2 --density 1000 --modes 3 --sweep-fill 37
              --out "${SLOSH_RESULTS_DIR}/tanks")
    list(APPEND commands
         COMMAND $<TARGET_FILE:tank_modes> --shape cylinder --length 4 ${sweep}
         COMMAND $<TARGET_FILE:tank_modes> --shape sphere ${sweep}
         COMMAND $<TARGET_FILE:tank_modes> --shape capsule --length 2 ${sweep})
    list(APPEND deps tank_modes)
  endif()
  if(TARGET slosh_campaign)
    # Dispersion campaigns of the two-mass and pendulum cases, 200 runs each (docs/campaigns.md).
    list(APPEND commands
         COMMAND $<TARGET_FILE:slosh_campaign> --spec "${CMAKE_CURRENT_SOURCE_DIR}/campaigns/two_mass.json"
                 --runs 200 --seed 1 --threads 0 --save-trajectories 3 --quiet
                 --out "${SLOSH_RESULTS_DIR}/campaign_two_mass"
         COMMAND $<TARGET_FILE:slosh_campaign> --spec "${CMAKE_CURRENT_SOURCE_DIR}/campaigns/pendulum.json"
                 --runs 200 --seed 1 --threads 0 --save-trajectories 3 --quiet
                 --out "${SLOSH_RESULTS_DIR}/campaign_pendulum"
         # The 3-D AVUM case, PD and PID (docs/campaigns.md section 8.2; beyond the thesis).
         COMMAND $<TARGET_FILE:slosh_campaign> --spec "${CMAKE_CURRENT_SOURCE_DIR}/campaigns/spatial_avum.json"
                 --runs 200 --seed 1 --threads 0 --quiet
                 --out "${SLOSH_RESULTS_DIR}/campaign_spatial_avum"
         COMMAND $<TARGET_FILE:slosh_campaign> --spec "${CMAKE_CURRENT_SOURCE_DIR}/campaigns/spatial_avum_pid.json"
                 --runs 200 --seed 1 --threads 0 --quiet
                 --out "${SLOSH_RESULTS_DIR}/campaign_spatial_avum_pid")
    list(APPEND deps slosh_campaign)
  endif()
  add_custom_target(reproduce
    COMMAND "${CMAKE_COMMAND}" -E make_directory "${SLOSH_RESULTS_DIR}"
    ${commands}
    COMMAND $<TARGET_FILE:reproduce_summary> "${SLOSH_RESULTS_DIR}"
    DEPENDS ${deps}
    WORKING_DIRECTORY "${PROJECT_SOURCE_DIR}"
    COMMENT "Running the slosh reproduction examples into ${SLOSH_RESULTS_DIR}"
    USES_TERMINAL
    VERBATIM)
endfunction()
cmake_language(DEFER CALL slosh_define_reproduce_target)

# ctest cases of the reproduction programs: examples/tests.cmake (checker: example_check).
if(SLOSH_BUILD_TESTS)
  include(tests.cmake)
endif()

# Chapter-2 frequency sweep (tanks under lateral and pitching excitation): CSV + gnuplot PNGs.
add_executable(excitation_sweep excitation_sweep.cpp)
target_link_libraries(excitation_sweep PRIVATE slosh::compiled slosh::cvode slosh_warnings CLI11::CLI11)
target_compile_definitions(excitation_sweep PRIVATE
  SLOSH_EXCITATION_GP="${CMAKE_CURRENT_SOURCE_DIR}/plots/excitation.gp")
if(SLOSH_BUILD_TESTS)
  add_test(NAME example.excitation_sweep
           COMMAND "${CMAKE_COMMAND}" -DEXE=$<TARGET_FILE:excitation_sweep>
                   -DOUT=${CMAKE_CURRENT_BINARY_DIR}/excitation_sweep_check
                   -P "${CMAKE_CURRENT_SOURCE_DIR}/excitation_sweep_check.cmake")
endif()

# Ring baffles for margins with slosh over the burn (issue #30; docs/tanks.md, "Damping").
add_executable(baffle_sizing baffle_sizing.cpp)
target_link_libraries(baffle_sizing PRIVATE slosh::compiled slosh_warnings CLI11::CLI11)
target_compile_definitions(baffle_sizing PRIVATE
  SLOSH_BAFFLE_GP_DIR="${CMAKE_CURRENT_SOURCE_DIR}/plots")
if(SLOSH_BUILD_TESTS)
  # The default case (a small upper stage whose PD law loses the first slosh mode without
  # baffles): exit 0 (a design found), the unbaffled loop unstable, and the answer printed.
  add_test(NAME example.baffle_sizing
           COMMAND baffle_sizing --fills 21 --out "${CMAKE_CURRENT_BINARY_DIR}/baffle_sizing_check")
  set_tests_properties(example.baffle_sizing PROPERTIES
    PASS_REGULAR_EXPRESSION "without baffles: the closed loop is UNSTABLE.*answer: rings [0-9.]+ m wide")
endif()

# Stability margins of the TVC loop with slosh (docs/control.md, section 8): CSV tables.
add_executable(tvc_margins tvc_margins.cpp)
target_link_libraries(tvc_margins PRIVATE slosh::compiled slosh_warnings CLI11::CLI11)
target_compile_definitions(tvc_margins PRIVATE
  SLOSH_MARGINS_GP_DIR="${CMAKE_CURRENT_SOURCE_DIR}/plots")
if(SLOSH_BUILD_TESTS)
  # Exit status 0: every case analysed, every file and (with gnuplot) every plot written.
  add_test(NAME example.tvc_margins
           COMMAND tvc_margins --out "${CMAKE_CURRENT_BINARY_DIR}/tvc_margins_check")
  # Absurd grids refused up front, naming the option, the value and the bound (issue #26;
  # before: --points 100000000 wrote 10.9 GB in 10 minutes). Each must end within seconds.
  foreach(_points 100000000 1e8 1000001)
    add_test(NAME example.tvc_margins.bound.points_${_points}
             COMMAND "${CMAKE_COMMAND}" -DEXE=$<TARGET_FILE:tvc_margins>
                     -DOUT=${CMAKE_CURRENT_BINARY_DIR}/tvc_margins_bound_${_points}
                     "-DARGS=--points;${_points}"
                     "-DPATTERN=--points: value ${_points} must be an integer in \\[2, 1000000\\]"
                     -P "${CMAKE_CURRENT_SOURCE_DIR}/tests/expect_failure.cmake")
    set_tests_properties(example.tvc_margins.bound.points_${_points} PROPERTIES TIMEOUT 20)
  endforeach()
  # Against Octave's control package (margin(), eig()) from the exported loop_<case>.m models
  # (docs/control.md); skipped (exit 77) when Octave or octave-control is not installed.
  find_package(Python3 COMPONENTS Interpreter)
  if(Python3_Interpreter_FOUND)
    add_test(NAME example.tvc_margins.octave
             COMMAND "${Python3_EXECUTABLE}" "${CMAKE_CURRENT_SOURCE_DIR}/tests/octave_margins.py"
                     $<TARGET_FILE:tvc_margins> "${CMAKE_CURRENT_BINARY_DIR}/tvc_margins_octave")
    set_tests_properties(example.tvc_margins.octave PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 120)
    # The spatial loops (per channel, PD and LQR, at rest and with roll rate) and the spatial
    # LQR of spatial_avum against Octave (docs/control.md section 9).
    if(TARGET spatial_avum)
      add_test(NAME example.spatial_avum.octave
               COMMAND "${Python3_EXECUTABLE}" "${CMAKE_CURRENT_SOURCE_DIR}/tests/octave_spatial_margins.py"
                       $<TARGET_FILE:spatial_avum> "${CMAKE_CURRENT_BINARY_DIR}/spatial_avum_octave")
      set_tests_properties(example.spatial_avum.octave PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 120)
    endif()
  endif()
  add_test(NAME example.tvc_margins.bound.help COMMAND tvc_margins --help)
  set_tests_properties(example.tvc_margins.bound.help PROPERTIES
    PASS_REGULAR_EXPRESSION "replaces the set of files.*at most 1e6")
  # Output sets (issue #26): SIGTERM at a few moments, gnuplot included, leaves the previous set,
  # no temporary and no gnuplot (examples/tests/output_check.sh).
  add_test(NAME example.output.term_tvc
           COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/tests/output_check.sh" term_tvc
                   $<TARGET_FILE:tvc_margins> "${CMAKE_CURRENT_BINARY_DIR}/output_term_tvc")
  set_tests_properties(example.output.term_tvc PROPERTIES TIMEOUT 120)
endif()

# Equivalent slosh models of a tank from its shape and fill (docs/tanks.md, "The tank_modes
# program"): table, JSON (nlohmann-json) or CSV on stdout; --sweep-fill writes CSV + gnuplot PNGs.
find_package(nlohmann_json 3 CONFIG QUIET)
if(NOT nlohmann_json_FOUND)
  message(FATAL_ERROR
    "SLOSH_BUILD_EXAMPLES is ON but nlohmann-json (CMake package nlohmann_json) was not found.\n"
    "Install it (Debian: apt-get install nlohmann-json3-dev) or configure with "
    "-DSLOSH_BUILD_EXAMPLES=OFF.")
endif()

# A three-dimensional AVUM-like burn (beyond the thesis): slosh::spatial with a spherical fuel
# tank on the axis and an oxidizer tank off it, open loop and per-axis PD; CSV + gnuplot PNGs.
# Header-only (slosh::cvode; no slosh_instances): one translation unit. --vehicle flies a JSON
# vehicle (slosh/spatial/vehicle_json.hpp, nlohmann-json).
# Swirl of a spherical pendulum tank under lateral excitation (beyond the thesis): a frequency
# sweep up and down, CSV + gnuplot PNGs.
add_executable(swirl swirl.cpp)
target_link_libraries(swirl PRIVATE slosh::compiled slosh::cvode slosh_warnings CLI11::CLI11)
target_compile_definitions(swirl PRIVATE SLOSH_EXAMPLES_PLOTS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/plots")
add_executable(spatial_avum spatial_avum.cpp)
target_link_libraries(spatial_avum PRIVATE slosh_instances slosh_warnings CLI11::CLI11
                      nlohmann_json::nlohmann_json)
target_compile_definitions(spatial_avum PRIVATE SLOSH_EXAMPLES_PLOTS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/plots")

add_executable(tank_modes tank_modes.cpp)
target_link_libraries(tank_modes PRIVATE slosh::compiled slosh_warnings CLI11::CLI11
                      nlohmann_json::nlohmann_json)
target_compile_definitions(tank_modes PRIVATE
  SLOSH_TANK_MODES_GP_DIR="${CMAKE_CURRENT_SOURCE_DIR}/plots")
if(SLOSH_BUILD_TESTS)
  # (a) the closed-form cylinder at h/R = 1 (half of a 2R-tall cylinder): lambda_1 = omega_1^2 R/a
  #     = xi_1 tanh(xi_1 h/R) with xi_1 = 1.8411838 (first zero of J1') = 1.75079757 (docs/tanks.md).
  #     PASS_REGULAR_EXPRESSION ignores the exit status: example.tank_modes.cylinder_values below
  #     checks it, and parses the JSON.
  add_test(NAME example.tank_modes.cylinder_json
           COMMAND tank_modes --shape cylinder --radius 1 --fill-fraction 0.5 --json)
  set_tests_properties(example.tank_modes.cylinder_json PROPERTIES
    PASS_REGULAR_EXPRESSION "\"lambda\": 1\\.7507975")

  # The checker: runs tank_modes, requires the exit status STATUS and output matching PATTERN;
  # on failure, nothing on stdout and a single line on stderr; JSON members on stdout (path with
  # dots, e.g. modes.0.lambda) must match regexes; FILES must exist afterwards, ABSENT must not.
  set(_tm_check "${CMAKE_CURRENT_BINARY_DIR}/tank_modes_check.cmake")
  file(WRITE "${_tm_check}" [==[
# Generated by examples/CMakeLists.txt (tank_modes tests).
# cmake -DEXE=<tank_modes> -DARGS=<a;b;..> -DSTATUS=<exit status> -DPATTERN=<regex>
#       [-DJSON=<path=regex;...>] [-DFILES=<paths>] [-DABSENT=<paths>] [-DREMOVE=<dir>]
#       -P tank_modes_check.cmake
if(REMOVE)
  file(REMOVE_RECURSE "${REMOVE}")
endif()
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
foreach(check IN LISTS JSON)
  string(FIND "${check}" "=" eq)
  string(SUBSTRING "${check}" 0 ${eq} path)
  math(EXPR from "${eq} + 1")
  string(SUBSTRING "${check}" ${from} -1 regex)
  string(REPLACE "." ";" keys "${path}")
  string(JSON value ERROR_VARIABLE jerr GET "${out}" ${keys})
  if(jerr)
    message(FATAL_ERROR "JSON ${path}: ${jerr}\n${out}")
  endif()
  if(NOT value MATCHES "${regex}")
    message(FATAL_ERROR "JSON ${path} = ${value} does not match '${regex}'")
  endif()
endforeach()
foreach(f IN LISTS FILES)
  if(NOT EXISTS "${f}")
    message(FATAL_ERROR "${f} was not written\n${out}\n${err}")
  endif()
endforeach()
foreach(f IN LISTS ABSENT)
  if(EXISTS "${f}")
    message(FATAL_ERROR "${f} was created by a rejected command line")
  endif()
endforeach()
message(STATUS "exit status ${rc} as expected: ${err}")
]==])
  # slosh_tank_modes_test(<name> <status> <regex> ARGS ... [JSON path=regex ...] [FILES ...]
  #                       [ABSENT ...] [REMOVE dir])
  function(slosh_tank_modes_test name status pattern)
    cmake_parse_arguments(T "" "REMOVE" "ARGS;JSON;FILES;ABSENT" ${ARGN})
    add_test(NAME example.tank_modes.${name}
             COMMAND "${CMAKE_COMMAND}" -DEXE=$<TARGET_FILE:tank_modes> "-DARGS=${T_ARGS}"
                     -DSTATUS=${status} "-DPATTERN=${pattern}" "-DJSON=${T_JSON}"
                     "-DFILES=${T_FILES}" "-DABSENT=${T_ABSENT}" "-DREMOVE=${T_REMOVE}"
                     -P "${_tm_check}")
  endfunction()

  # Profiles used by the tests: a cylinder R = 1 m, 2 m tall, written as a profile (comma and
  # whitespace separators, comments), one that is not a function of height, one with a bad line.
  set(_tm_dir "${CMAKE_CURRENT_BINARY_DIR}/tank_modes_check")
  file(WRITE "${_tm_dir}/cylinder_profile.txt"
       "# cylinder R = 1 m, 2 m tall, as a profile: z r [m]\n0 0\n0, 1   # flat bottom\n\n2\t1\n")
  file(WRITE "${_tm_dir}/not_a_function.txt" "0 0\n0 1\n1 1.2\n0.5 1\n2 1\n")
  file(WRITE "${_tm_dir}/bad_line.txt" "0 0\n0 1 3\n2 1\n")

  slosh_tank_modes_test(cylinder_values 0 "closed form"
    ARGS --shape cylinder --radius 1 --fill-fraction 0.5 --json
    JSON "modes.0.lambda=^1\\.7507975" "modes.0.n=^1$" "fill.height_m=^1\\.0$"
         "fill.height_over_radius=^1\\.0$" "modes.0.mass_fraction=^0\\.4321966"
         "modes.0.position_m=^0\\.211184" "fixed.mass_fraction=^0\\.550865" "shape.type=^cylinder$")
  # The FE solver on the same cylinder (docs/tanks.md: FE = closed form to 1e-13).
  slosh_tank_modes_test(cylinder_fe 0 "finite elements"
    ARGS --shape cylinder --radius 1 --fill-height 1 --solver fe --json
    JSON "modes.0.lambda=^1\\.750797574" "modes.1.lambda=^5\\.33119" "fe.order=^4$")
  # Half-full sphere: lambda_1 R = 1.560157 (docs/tanks.md, sphere validation table).
  slosh_tank_modes_test(sphere_half 0 "finite elements"
    ARGS --shape sphere --radius 1 --fill-fraction 0.5 --json
    JSON "modes.0.lambda=^1\\.56015[67]" "fill.height_m=^(1\\.0|0\\.99999999|1\\.0000000)"
         "modes.0.hinge_position_m=^(1\\.0|0\\.9999|1\\.0000)")
  # The cylinder as a profile file through the FE solver.
  slosh_tank_modes_test(profile_cylinder 0 "finite elements"
    ARGS --shape profile --profile "${_tm_dir}/cylinder_profile.txt" --fill-height 1 --json
    JSON "modes.0.lambda=^1\\.750797574" "shape.points=^3$" "shape.radius_m=^1\\.0$")
  slosh_tank_modes_test(capsule_table 0 "m_n/m_F.*fixed part"
    ARGS --shape capsule --radius 1 --length 2 --fill-fraction 0.4 --accel 2 --modes 2)
  slosh_tank_modes_test(elliptical_csv 0 "^shape,fill_height_m,fill_fraction,part,lambda,.*mode_2.*fixed.*liquid"
    ARGS --shape elliptical --radius 1 --length 1 --elliptical-head-height 0.5
         --fill-fraction 0.3 --modes 2 --csv)
  slosh_tank_modes_test(version 0 "slosh 0\\.1\\.0" ARGS --version)
  # Damping from the tank (issue #30): J. W. Miles' deep 10 ft cylinder of water (R = 1.524 m,
  # h = 3R, g): the Mikishev-Dorozhkin correlation 3.26e-4 (docs/tanks.md, "Damping"); the
  # issue's sphere R = 0.6 m at 55 % fill under 2 m/s^2: about 0.003, with a baffle's line.
  slosh_tank_modes_test(damping_miles_cylinder 0 "Mikishev-Dorozhkin"
    ARGS --shape cylinder --radius 1.524 --length 10 --fill-height 4.572 --accel 9.80665
         --viscosity 1e-6 --json
    JSON "damping.modes.0.wall_zeta=^0\\.0003262838" "damping.modes.0.wall_estimate=^(OFF|false)$"
         "damping.modes.1.wall_estimate=^(ON|true)$")
  slosh_tank_modes_test(damping_sphere_baffle 0
    "1 +0\\.0032[0-9]* +0\\.12[0-9]* +0\\.026[0-9]* +Mikishev-Dorozhkin sphere.*for cylinders"
    ARGS --shape sphere --radius 0.6 --fill-fraction 0.55 --accel 2 --viscosity 0.9e-6
         --baffle 0.1,0.05 --modes 2)
  slosh_tank_modes_test(bad.baffle_syntax 1 "--baffle 0\\.3: expected DEPTH,WIDTH"
    ARGS --shape cylinder --radius 1 --fill-height 1 --viscosity 1e-6 --baffle 0.3)
  slosh_tank_modes_test(bad.viscosity 1 "--viscosity = -1: must be > 0"
    ARGS --shape cylinder --radius 1 --fill-height 1 --viscosity -1)
  set(_tm_files "${_tm_dir}/sweep/tank_cylinder.csv")
  find_program(SLOSH_GNUPLOT gnuplot)
  set(_tm_plots --no-plots)
  if(SLOSH_GNUPLOT)
    set(_tm_plots "")
    list(APPEND _tm_files "${_tm_dir}/sweep/tank_cylinder_frequency.png"
                          "${_tm_dir}/sweep/tank_cylinder_mass_fraction.png")
  endif()
  slosh_tank_modes_test(sweep 0 "wrote .*tank_cylinder\\.csv"
    ARGS --shape cylinder --radius 1 --sweep-fill 5 --out "${_tm_dir}/sweep" ${_tm_plots}
    FILES ${_tm_files} REMOVE "${_tm_dir}/sweep")

  # Bad input: one line naming the option and the value, exit status 1.
  slosh_tank_modes_test(bad.radius_negative 1 "--radius = -1: must be > 0"
    ARGS --shape cylinder --radius -1 --fill-fraction 0.5)
  slosh_tank_modes_test(bad.fill_both 1 "--fill-height excludes --fill-fraction"
    ARGS --shape cylinder --radius 1 --fill-height 1 --fill-fraction 0.5)
  slosh_tank_modes_test(bad.fill_missing 1 "one of --fill-height or --fill-fraction is required"
    ARGS --shape cylinder --radius 1)
  slosh_tank_modes_test(bad.fill_above_top 1 "--fill-height = 3: must be <= the tank height 2 m"
    ARGS --shape cylinder --radius 1 --fill-height 3)
  slosh_tank_modes_test(bad.fill_fraction 1 "--fill-fraction = 1\\.5: must be in \\(0, 1\\]"
    ARGS --shape sphere --radius 1 --fill-fraction 1.5)
  slosh_tank_modes_test(bad.sphere_full 1 "--fill-fraction = 1: must be < 1"
    ARGS --shape sphere --radius 1 --fill-fraction 1)
  slosh_tank_modes_test(bad.unknown_shape 1 "--shape: cone not in"
    ARGS --shape cone --radius 1 --fill-fraction 0.5)
  slosh_tank_modes_test(bad.radius_not_a_number 1 "--radius = abc"
    ARGS --shape sphere --radius abc --fill-fraction 0.5)
  slosh_tank_modes_test(bad.accel_zero 1 "--accel = 0: must be > 0"
    ARGS --shape sphere --radius 1 --fill-fraction 0.5 --accel 0)
  slosh_tank_modes_test(bad.modes_zero 1 "--modes = 0: must be >= 1"
    ARGS --shape cylinder --radius 1 --fill-fraction 0.5 --modes 0)
  slosh_tank_modes_test(bad.modes_too_many 1 "--modes = 20: must be <= [0-9]+, a quarter.*--fe-elements"
    ARGS --shape sphere --radius 1 --fill-fraction 0.5 --modes 20)
  slosh_tank_modes_test(bad.closed_sphere 1 "--solver = closed"
    ARGS --shape sphere --radius 1 --fill-fraction 0.5 --solver closed)
  slosh_tank_modes_test(bad.length_sphere 1 "--length: not used with --shape sphere"
    ARGS --shape sphere --radius 1 --length 2 --fill-fraction 0.5)
  slosh_tank_modes_test(bad.json_csv 1 "--json excludes --csv"
    ARGS --shape sphere --radius 1 --fill-fraction 0.5 --json --csv)
  slosh_tank_modes_test(bad.profile_missing_file 1 "--profile = .*no_such_file\\.txt: cannot be read"
    ARGS --shape profile --profile "${_tm_dir}/no_such_file.txt" --fill-fraction 0.5)
  slosh_tank_modes_test(bad.profile_not_a_function 1 "--profile = .*: line 4: z = 0\\.5: must be > the previous z"
    ARGS --shape profile --profile "${_tm_dir}/not_a_function.txt" --fill-fraction 0.5)
  slosh_tank_modes_test(bad.profile_line 1 "--profile = .*: line 2: expected two numbers"
    ARGS --shape profile --profile "${_tm_dir}/bad_line.txt" --fill-fraction 0.5)
  slosh_tank_modes_test(bad.out_without_sweep 1 "--out requires --sweep-fill"
    ARGS --shape sphere --radius 1 --fill-fraction 0.5 --out "${_tm_dir}/never"
    ABSENT "${_tm_dir}/never")
  slosh_tank_modes_test(bad.fe_options_closed 1 "--fe-order/--fe-elements: used only with"
    ARGS --shape cylinder --radius 1 --fill-fraction 0.5 --fe-order 3)
  # A sweep with a bad value writes nothing (every fill is computed before any file is written).
  slosh_tank_modes_test(bad.sweep_density 1 "--density = -1000: must be > 0"
    ARGS --shape capsule --radius 1 --sweep-fill 3 --density -1000 --out "${_tm_dir}/bad_sweep"
    ABSENT "${_tm_dir}/bad_sweep" REMOVE "${_tm_dir}/bad_sweep")
  # Absurd input refused up front, naming the option (issue #26); each case must end within
  # seconds (before: --modes 1000000000 ran until killed).
  # Before: "--modes = 3: must be <= <nonsense>, a quarter of ..." (a 32-bit overflow).
  slosh_tank_modes_test(bound.fe_elements_huge 1
    "--fe-elements = 2147483647: gives a mesh .* needs about .* GiB, more than the bound of 8 GiB.*lower --fe-elements or --fe-order"
    ARGS --shape sphere --radius 1 --fill-fraction 0.5 --fe-elements 2147483647)
  slosh_tank_modes_test(bound.fe_elements_40000 1 "--fe-elements = 40000: .*GiB"
    ARGS --shape capsule --radius 1 --fill-fraction 0.5 --fe-elements 40000)
  # Before: ran until killed (one-fill and sweep).
  slosh_tank_modes_test(bound.modes_huge_closed 1 "--modes = 1e\\+09: must be <= 1000 for the closed form"
    ARGS --shape cylinder --radius 1 --fill-fraction 0.5 --modes 1000000000)
  slosh_tank_modes_test(bound.modes_huge_sweep 1 "--modes = 1e\\+09: must be <= 1000"
    ARGS --shape cylinder --radius 1 --sweep-fill 3 --modes 1000000000 --out "${_tm_dir}/bounds/sweep"
    ABSENT "${_tm_dir}/bounds/sweep" REMOVE "${_tm_dir}/bounds/sweep")
  slosh_tank_modes_test(bound.modes_huge_fe 1 "--modes = 1e\\+09: must be <= [0-9]+, a quarter"
    ARGS --shape sphere --radius 1 --fill-fraction 0.5 --modes 1000000000)
  slosh_tank_modes_test(bound.help_names_the_bounds 0 "at most 1000.*8 GiB" ARGS --help)
  # Before: m_F = inf and a NaN inertia, exit status 0.
  slosh_tank_modes_test(bound.radius_huge 1 "--radius = 1e\\+300: is implausible: .*\\[1e-6 m, 1000 m\\]"
    ARGS --shape cylinder --radius 1e300 --fill-fraction 0.5)
  slosh_tank_modes_test(bound.radius_tiny 1 "--radius = 1e-300: is implausible: .*\\[1e-6 m, 1000 m\\]"
    ARGS --shape sphere --radius 1e-300 --fill-fraction 0.5)
  slosh_tank_modes_test(bound.length_huge 1 "--length = 1e\\+300: is implausible"
    ARGS --shape capsule --radius 1 --length 1e300 --fill-fraction 0.5)
  # Output sets (issue #26): a sweep leaves no PNG of an earlier sweep of its name; SIGXFSZ part-way
  # (ulimit -f) leaves the previous sweep and no temporary (examples/tests/output_check.sh).
  foreach(_mode stale_tank xfsz_tank)
    add_test(NAME example.output.${_mode}
             COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/tests/output_check.sh" ${_mode}
                     $<TARGET_FILE:tank_modes> "${CMAKE_CURRENT_BINARY_DIR}/output_${_mode}")
    set_tests_properties(example.output.${_mode} PROPERTIES TIMEOUT 120)
  endforeach()
  foreach(_bound fe_elements_huge fe_elements_40000 modes_huge_closed modes_huge_sweep
                 modes_huge_fe help_names_the_bounds radius_huge radius_tiny length_huge)
    set_tests_properties(example.tank_modes.bound.${_bound} PROPERTIES TIMEOUT 20)
  endforeach()
endif()

# Monte Carlo dispersion campaigns (issue #15, docs/campaigns.md): slosh_campaign, on threads,
# and across processes under mpirun when the slosh::mpi component exists.
add_executable(slosh_campaign slosh_campaign.cpp)
target_link_libraries(slosh_campaign PRIVATE slosh_instances CLI11::CLI11
                      nlohmann_json::nlohmann_json slosh_warnings)
target_compile_definitions(slosh_campaign PRIVATE
  SLOSH_EXAMPLES_PLOTS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/plots")
if(SLOSH_HAVE_MPI)
  target_link_libraries(slosh_campaign PRIVATE slosh::mpi)
  target_compile_definitions(slosh_campaign PRIVATE SLOSH_CAMPAIGN_MPI)
endif()
if(SLOSH_BUILD_TESTS)
  set(_campaign_check "${CMAKE_CURRENT_SOURCE_DIR}/campaign_check.cmake")
  set(_campaign_spec "${CMAKE_CURRENT_SOURCE_DIR}/campaigns/two_mass.json")
  foreach(mode run bad interrupt)
    add_test(NAME example.campaign.${mode}
             COMMAND "${CMAKE_COMMAND}" -DEXE=$<TARGET_FILE:slosh_campaign> -DMODE=${mode}
                     -DSPEC=${_campaign_spec} -DOUT=${CMAKE_CURRENT_BINARY_DIR}/campaign_${mode}
                     -P "${_campaign_check}")
  endforeach()
  set_tests_properties(example.campaign.run example.campaign.interrupt PROPERTIES PROCESSORS 2)
  # Output sets (issue #26): a rerun leaves nothing of the previous campaign; SIGXFSZ part-way and
  # SIGTERM while gnuplot runs leave the previous set, no temporary and no gnuplot.
  foreach(_mode stale_campaign xfsz_campaign term_campaign)
    add_test(NAME example.output.${_mode}
             COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/tests/output_check.sh" ${_mode}
                     $<TARGET_FILE:slosh_campaign> "${CMAKE_CURRENT_BINARY_DIR}/output_${_mode}"
                     "${_campaign_spec}")
    set_tests_properties(example.output.${_mode} PROPERTIES TIMEOUT 120 PROCESSORS 2)
  endforeach()
  # Absurd run counts refused before the first run, naming the option or the file's field, the
  # value and the bound (issue #26; before: --runs 1e9 ran until killed).
  file(WRITE "${CMAKE_CURRENT_BINARY_DIR}/campaign_bound_runs.json"
       "{\"scenario\": \"two_mass_lyapunov\", \"runs\": 100000000}\n")
  function(slosh_campaign_bound name pattern)
    add_test(NAME example.campaign.bound.${name}
             COMMAND "${CMAKE_COMMAND}" -DEXE=$<TARGET_FILE:slosh_campaign>
                     -DOUT=${CMAKE_CURRENT_BINARY_DIR}/campaign_bound_${name}
                     "-DARGS=${ARGN}" "-DPATTERN=${pattern}"
                     -P "${CMAKE_CURRENT_SOURCE_DIR}/tests/expect_failure.cmake")
    set_tests_properties(example.campaign.bound.${name} PROPERTIES TIMEOUT 20)
  endfunction()
  slosh_campaign_bound(runs_1e9 "--runs: value 1e9 must be an integer in .1, 10000000."
                       --spec "${_campaign_spec}" --runs 1e9)
  slosh_campaign_bound(runs_1000000000
                       "--runs: value 1000000000 must be an integer in .1, 10000000."
                       --spec "${_campaign_spec}" --runs 1000000000)
  slosh_campaign_bound(runs_envelopes
                       "--runs = 2000000: must be <= 1000000 with envelopes.*--no-envelopes"
                       --spec "${_campaign_spec}" --runs 2000000)
  slosh_campaign_bound(runs_file "campaign_bound_runs.json: runs = 100000000: must be <= 10000000"
                       --spec "${CMAKE_CURRENT_BINARY_DIR}/campaign_bound_runs.json")
  add_test(NAME example.campaign.bound.help COMMAND slosh_campaign --help)
  set_tests_properties(example.campaign.bound.help PROPERTIES
    PASS_REGULAR_EXPRESSION "at most 1e7, 1e6 with envelopes")
  if(SLOSH_HAVE_MPI)
    # Open MPI refuses more ranks than cores without --oversubscribe, and root without the
    # two variables (CI runs as root).
    add_test(NAME example.campaign.mpi
             COMMAND "${CMAKE_COMMAND}" -DEXE=$<TARGET_FILE:slosh_campaign> -DMODE=mpi
                     -DSPEC=${_campaign_spec} -DOUT=${CMAKE_CURRENT_BINARY_DIR}/campaign_mpi
                     -DMPIEXEC=${MPIEXEC_EXECUTABLE} -DMPIFLAGS=--oversubscribe
                     -P "${_campaign_check}")
    set_tests_properties(example.campaign.mpi PROPERTIES PROCESSORS 2
      ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1")
    # The 3-D AVUM scenario (slosh/spatial/campaign.hpp) the same way: 1 process x 1 thread
    # against 2 ranks x 2 threads, byte for byte.
    add_test(NAME example.campaign.spatial_mpi
             COMMAND "${CMAKE_COMMAND}" -DEXE=$<TARGET_FILE:slosh_campaign> -DMODE=mpi
                     -DSPEC=${CMAKE_CURRENT_SOURCE_DIR}/campaigns/spatial_avum.json
                     -DOUT=${CMAKE_CURRENT_BINARY_DIR}/campaign_spatial_mpi
                     -DMPIEXEC=${MPIEXEC_EXECUTABLE} -DMPIFLAGS=--oversubscribe
                     -P "${_campaign_check}")
    set_tests_properties(example.campaign.spatial_mpi PROPERTIES PROCESSORS 2
      ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1")
  else()
    add_test(NAME example.campaign.mpi COMMAND "${CMAKE_COMMAND}" -E echo
             "MPI not installed (apt-get install libopenmpi-dev openmpi-bin): example.campaign.mpi skipped")
    set_tests_properties(example.campaign.mpi PROPERTIES SKIP_REGULAR_EXPRESSION "skipped")
  endif()
endif()

# The command-line programs a user runs on their own tanks, loops and campaigns are installed
# with the headers (`cmake --install`): <prefix>/bin/{tank_modes,tvc_margins,slosh_campaign} and
# their gnuplot scripts in <prefix>/share/slosh/plots (examples/plot_scripts.hpp finds them
# there). The reproduction programs stay in the build tree.
if(SLOSH_INSTALL)
  install(TARGETS tank_modes tvc_margins slosh_campaign RUNTIME DESTINATION "${CMAKE_INSTALL_BINDIR}")
  install(FILES plots/tank_modes.gp plots/margins.gp plots/campaign.gp
          DESTINATION "${CMAKE_INSTALL_DATADIR}/slosh/plots")
endif()
