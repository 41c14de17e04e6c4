# Example programs (Vega AVUM reproductions, README usage example, ...).
# Added by the top-level CMakeLists.txt when SLOSH_BUILD_EXAMPLES is ON (default: top-level only).
#
# Conventions for the examples added here later:
#   * command-line parsing with CLI11 (Debian: libcli11-dev);
#   * every reproduction program is run by the `reproduce` target (scripts/reproduce.sh) and
#     writes its results and plots below SLOSH_RESULTS_DIR.

find_package(CLI11 CONFIG QUIET)
if(NOT CLI11_FOUND)
  message(FATAL_ERROR
    "SLOSH_BUILD_EXAMPLES is ON but CLI11 (CMake package CLI11) was not found.\n"
    "Install it (Debian: apt-get install libcli11-dev) or configure with "
    "-DSLOSH_BUILD_EXAMPLES=OFF.")
endif()

# The README's usage example: compiled and run by the test suite.
add_executable(readme_usage readme_usage.cpp)
target_link_libraries(readme_usage PRIVATE slosh::cvode slosh_warnings)
if(SLOSH_BUILD_TESTS)
  add_test(NAME example.readme_usage COMMAND readme_usage)
endif()

set(SLOSH_RESULTS_DIR "${PROJECT_SOURCE_DIR}/results" CACHE PATH
    "Directory the reproduction examples write their results and plots to")

# Placeholder until the reproduction examples exist: they will replace this COMMAND with one
# that runs each of them into SLOSH_RESULTS_DIR (and add DEPENDS on their targets).
add_custom_target(reproduce
  COMMAND "${CMAKE_COMMAND}" -E echo "no examples yet"
  COMMENT "Running the slosh reproduction examples into ${SLOSH_RESULTS_DIR}"
  VERBATIM)

# Chapter-2 frequency sweep (tanks under lateral and pitching excitation): CSV + gnuplot PNGs.
add_executable(excitation_sweep excitation_sweep.cpp)
target_link_libraries(excitation_sweep PRIVATE slosh::cvode slosh_warnings CLI11::CLI11)
target_compile_definitions(excitation_sweep PRIVATE
  SLOSH_EXCITATION_GP="${CMAKE_CURRENT_SOURCE_DIR}/plots/excitation.gp"
  SLOSH_EXCITATION_DEFAULT_OUT="${SLOSH_RESULTS_DIR}/excitation")
if(SLOSH_BUILD_TESTS)
  add_test(NAME example.excitation_sweep
           COMMAND "${CMAKE_COMMAND}" -DEXE=$<TARGET_FILE:excitation_sweep>
                   -DOUT=${CMAKE_CURRENT_BINARY_DIR}/excitation_sweep_check
                   -P "${CMAKE_CURRENT_SOURCE_DIR}/excitation_sweep_check.cmake")
endif()
