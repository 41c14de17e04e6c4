# Driver of the packaging tests (run with cmake -P from ctest; see CMakeLists.txt here).
#
#   ACTION=install   SLOSH_BINARY_DIR PREFIX [CONFIG]
#       Empties PREFIX, then `cmake --install SLOSH_BINARY_DIR --prefix PREFIX`.
#   ACTION=package   SLOSH_SOURCE_DIR WORK_DIR PREFIX GENERATOR [MAKE_PROGRAM]
#       The consumer-only install of the README: configures the slosh source tree with the
#       `package` preset into WORK_DIR, with GoogleTest, Google Benchmark, CLI11 and pybind11
#       made unfindable (none may be needed), then installs it into PREFIX (emptied first).
#   ACTION=consumer  CONSUMER_SOURCE_DIR CONSUMER_BINARY_DIR GENERATOR [MAKE_PROGRAM]
#                    [CXX_COMPILER] [CONFIG] [CONSUMER_ARGS="-DA=1|-DB=2"]
#                    [EXPECT_CONFIGURE_FAILURE_REGEX]
#       Configures the consumer project from scratch with CONSUMER_ARGS (an existing build tree
#       keeps its objects: see below), builds it and runs
#       bin/slosh_consumer, which must print "slosh consumer OK". With
#       EXPECT_CONFIGURE_FAILURE_REGEX, the configure step must instead fail with a message
#       matching it (whitespace runs in the output are collapsed to one space first).
cmake_minimum_required(VERSION 3.20)

function(run_step what)
  execute_process(COMMAND ${ARGN}
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE out TIMEOUT 280)
  set(step_rc "${rc}" PARENT_SCOPE)
  set(step_out "${out}" PARENT_SCOPE)
endfunction()

function(require_success what)
  if(NOT step_rc STREQUAL "0")
    message(FATAL_ERROR "${what} failed (${step_rc}):\n${step_out}")
  endif()
  message(STATUS "${what}: OK")
endfunction()

# The installed tree under `prefix` holds the headers and sloshConfig.cmake.
function(require_installed_tree prefix)
  foreach(f include/slosh/version.hpp include/slosh/core/errors.hpp include/slosh/slosh.hpp)
    if(NOT EXISTS "${prefix}/${f}")
      message(FATAL_ERROR "installed tree lacks ${f}")
    endif()
  endforeach()
  file(GLOB_RECURSE configs "${prefix}/*/sloshConfig.cmake")
  if(NOT configs)
    message(FATAL_ERROR "installed tree lacks sloshConfig.cmake")
  endif()
endfunction()

foreach(var ACTION)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "consumer_test.cmake: ${var} not set")
  endif()
endforeach()

set(config_args "")
if(NOT "${CONFIG}" STREQUAL "")
  set(config_args --config "${CONFIG}")
endif()

if(ACTION STREQUAL "install")
  file(REMOVE_RECURSE "${PREFIX}")
  run_step(install "${CMAKE_COMMAND}" --install "${SLOSH_BINARY_DIR}" --prefix "${PREFIX}"
           ${config_args})
  require_success("cmake --install ${SLOSH_BINARY_DIR} --prefix ${PREFIX}")
  message(STATUS "${step_out}")
  require_installed_tree("${PREFIX}")
  return()
endif()

if(ACTION STREQUAL "package")
  file(REMOVE_RECURSE "${WORK_DIR}" "${PREFIX}")
  set(make_args "")
  if(MAKE_PROGRAM)
    set(make_args "-DCMAKE_MAKE_PROGRAM=${MAKE_PROGRAM}")
  endif()
  run_step(configure "${CMAKE_COMMAND}" -S "${SLOSH_SOURCE_DIR}" --preset package -B "${WORK_DIR}"
           -G "${GENERATOR}" ${make_args}
           -DCMAKE_DISABLE_FIND_PACKAGE_GTest=ON -DCMAKE_DISABLE_FIND_PACKAGE_benchmark=ON
           -DCMAKE_DISABLE_FIND_PACKAGE_CLI11=ON -DCMAKE_DISABLE_FIND_PACKAGE_pybind11=ON)
  require_success("configure slosh with the package preset")
  run_step(install "${CMAKE_COMMAND}" --install "${WORK_DIR}" --prefix "${PREFIX}")
  require_success("cmake --install ${WORK_DIR} --prefix ${PREFIX}")
  require_installed_tree("${PREFIX}")
  return()
endif()

if(NOT ACTION STREQUAL "consumer")
  message(FATAL_ERROR "consumer_test.cmake: unknown ACTION '${ACTION}'")
endif()

string(REPLACE "|" ";" consumer_args "${CONSUMER_ARGS}")
set(configure_cmd "${CMAKE_COMMAND}" -S "${CONSUMER_SOURCE_DIR}" -B "${CONSUMER_BINARY_DIR}"
                  -G "${GENERATOR}")
if(MAKE_PROGRAM)
  list(APPEND configure_cmd "-DCMAKE_MAKE_PROGRAM=${MAKE_PROGRAM}")
endif()
if(CXX_COMPILER)
  list(APPEND configure_cmd "-DCMAKE_CXX_COMPILER=${CXX_COMPILER}")
endif()
# The consumer checks packaging (headers found, targets link, the program runs), not numerics:
# it is built unoptimised (build type None: no -O flags). The consumers that compile the
# CARE/LQR numerics still take about a minute each: Eigen's template instantiation (the
# compiler's front end), not optimisation, is most of their cost (docs/development.md).
list(APPEND configure_cmd "-DCMAKE_BUILD_TYPE=None")
list(APPEND configure_cmd ${consumer_args})

# Every run configures from scratch (the cache is removed, so each find_package and option is
# evaluated anew), but an existing build tree keeps its object files and the build tool's
# dependency records: the build step then recompiles only what the changed slosh headers touch,
# as in a user's project (cmake --install keeps the headers' time stamps). A clean clone, as
# in CI, always builds everything.
file(REMOVE "${CONSUMER_BINARY_DIR}/CMakeCache.txt")
run_step(configure ${configure_cmd})

if(NOT "${EXPECT_CONFIGURE_FAILURE_REGEX}" STREQUAL "")
  if(step_rc STREQUAL "0")
    message(FATAL_ERROR "configure was expected to fail but succeeded:\n${step_out}")
  endif()
  # CMake wraps long messages: match against the output with all whitespace runs as one space.
  string(REGEX REPLACE "[ \t\r\n]+" " " flat_out "${step_out}")
  if(NOT flat_out MATCHES "${EXPECT_CONFIGURE_FAILURE_REGEX}")
    message(FATAL_ERROR "configure failed, but without a message matching "
                        "'${EXPECT_CONFIGURE_FAILURE_REGEX}':\n${step_out}")
  endif()
  message(STATUS "configure failed as expected (matched '${EXPECT_CONFIGURE_FAILURE_REGEX}')")
  return()
endif()
require_success("configure consumer")
message(STATUS "${step_out}")

run_step(build "${CMAKE_COMMAND}" --build "${CONSUMER_BINARY_DIR}" ${config_args})
require_success("build consumer")

run_step(run "${CONSUMER_BINARY_DIR}/bin/slosh_consumer")
require_success("run consumer")
if(NOT step_out MATCHES "slosh consumer OK")
  message(FATAL_ERROR "consumer ran but did not report success:\n${step_out}")
endif()
message(STATUS "${step_out}")

# The `mpi` component's program, when the consumer built one (COMPONENTS mpi).
if(EXISTS "${CONSUMER_BINARY_DIR}/bin/slosh_mpi_consumer")
  run_step(run_mpi "${CONSUMER_BINARY_DIR}/bin/slosh_mpi_consumer")
  require_success("run the slosh::mpi consumer")
  if(NOT step_out MATCHES "not under an MPI launcher, MPI initialized = 0")
    message(FATAL_ERROR "the slosh::mpi consumer did not report success:\n${step_out}")
  endif()
  message(STATUS "${step_out}")
endif()
