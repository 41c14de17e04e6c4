# Packaging tests: the version header and the two ways a project consumes slosh.
# Included from tests/CMakeLists.txt (after slosh_add_test is defined).

# --- include/slosh/version.hpp must match project(slosh VERSION ...) ---------------------------
slosh_add_test(slosh_version_test SOURCES version_test.cpp)
target_compile_definitions(slosh_version_test PRIVATE
  SLOSH_EXPECTED_VERSION_MAJOR=${slosh_VERSION_MAJOR}
  SLOSH_EXPECTED_VERSION_MINOR=${slosh_VERSION_MINOR}
  SLOSH_EXPECTED_VERSION_PATCH=${slosh_VERSION_PATCH}
  SLOSH_EXPECTED_VERSION_STRING="${slosh_VERSION}")

# --- Consumer projects (tests/consumer/project), driven by consumer_test.cmake -----------------
# Each test configures, builds and runs the tiny consumer in its own build directory under
# <build>/consumer/, so the tests can run in parallel. Label: "consumer" (ctest -LE consumer
# skips them).
set(_slosh_driver "${CMAKE_CURRENT_SOURCE_DIR}/consumer_test.cmake")
set(_slosh_consumer_work "${slosh_BINARY_DIR}/consumer")
set(_slosh_prefix "${slosh_BINARY_DIR}/consumer-prefix")
# The downstream projects are built with clang++ when it is installed (SLOSH_CONSUMER_CXX): a
# second compiler for the installed package and the separate-compilation mode, and 2.6 times
# faster than GCC 12 on <slosh/src.hpp> unoptimised (34 s against 89 s, docs/development.md).
find_program(SLOSH_CONSUMER_CXX NAMES clang++ clang++-14
             DOC "C++ compiler of the consumer tests' downstream projects (default: clang++ if found)")
if(NOT SLOSH_CONSUMER_CXX)
  set(SLOSH_CONSUMER_CXX "${CMAKE_CXX_COMPILER}")
endif()
set(_slosh_common
  "-DCONSUMER_SOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/project"
  "-DGENERATOR=${CMAKE_GENERATOR}"
  "-DMAKE_PROGRAM=${CMAKE_MAKE_PROGRAM}"
  "-DCXX_COMPILER=${SLOSH_CONSUMER_CXX}"
  "-DCONFIG=$<CONFIG>")

# slosh_consumer_test(<name> [FIXTURE] [FAIL_REGEX <regex>] ARGS <consumer cache args...>)
function(slosh_consumer_test name)
  cmake_parse_arguments(C "FIXTURE" "FAIL_REGEX" "ARGS" ${ARGN})
  list(JOIN C_ARGS "|" _args)
  add_test(NAME slosh.consumer.${name}
           COMMAND "${CMAKE_COMMAND}" ${_slosh_common}
                   "-DACTION=consumer"
                   "-DCONSUMER_BINARY_DIR=${_slosh_consumer_work}/${name}"
                   "-DCONSUMER_ARGS=${_args}"
                   "-DEXPECT_CONFIGURE_FAILURE_REGEX=${C_FAIL_REGEX}"
                   -P "${_slosh_driver}")
  set_tests_properties(slosh.consumer.${name} PROPERTIES LABELS consumer TIMEOUT 600)
  if(C_FIXTURE)
    set_tests_properties(slosh.consumer.${name} PROPERTIES
                         FIXTURES_REQUIRED slosh_consumer_prefix)
  endif()
endfunction()

set(_slosh_find_common
  "-DSLOSH_CONSUMER_MODE=find_package"
  "-DCMAKE_PREFIX_PATH=${_slosh_prefix}"
  "-DSLOSH_CONSUMER_PREFIX=${_slosh_prefix}"
  "-DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF"
  "-DCMAKE_FIND_USE_SYSTEM_PACKAGE_REGISTRY=OFF")

if(SLOSH_INSTALL)
  # (a) cmake --install this build tree into <build>/consumer-prefix ...
  add_test(NAME slosh.consumer.install
           COMMAND "${CMAKE_COMMAND}" "-DACTION=install" "-DSLOSH_BINARY_DIR=${slosh_BINARY_DIR}"
                   "-DPREFIX=${_slosh_prefix}" "-DCONFIG=$<CONFIG>" -P "${_slosh_driver}")
  set_tests_properties(slosh.consumer.install PROPERTIES
                       LABELS consumer TIMEOUT 300 FIXTURES_SETUP slosh_consumer_prefix)

  # ... the command-line programs it installed run from there and find their plot scripts ...
  if(SLOSH_BUILD_EXAMPLES)
    add_test(NAME slosh.consumer.installed_programs
             COMMAND "${CMAKE_COMMAND}" "-DPREFIX=${_slosh_prefix}"
                     "-DWORK=${CMAKE_CURRENT_BINARY_DIR}/installed_programs"
                     -P "${CMAKE_CURRENT_SOURCE_DIR}/installed_programs.cmake")
    set_tests_properties(slosh.consumer.installed_programs PROPERTIES
                         LABELS consumer TIMEOUT 120 FIXTURES_REQUIRED slosh_consumer_prefix)
  endif()
  # ... then find_package(slosh 0.1 REQUIRED COMPONENTS cvode) from that prefix.
  if(SLOSH_WITH_CVODE)
    slosh_consumer_test(find_package.cvode FIXTURE ARGS ${_slosh_find_common}
                        "-DSLOSH_CONSUMER_WITH_CVODE=ON"
                        "-DSLOSH_CONSUMER_EXPECT_VERSION=${slosh_VERSION}")
  endif()
  # Separate compilation from an installed slosh: SLOSH_SEPARATE_COMPILATION + <slosh/src.hpp>.
  slosh_consumer_test(find_package.separate FIXTURE ARGS ${_slosh_find_common}
                      "-DSLOSH_CONSUMER_WITH_CVODE=OFF"
                      "-DSLOSH_CONSUMER_LQR=ON" "-DSLOSH_CONSUMER_SEPARATE=ON")
  # find_package(slosh 0.1 REQUIRED) must work with SUNDIALS made unfindable; the LQR numerics
  # are used header-only here.
  slosh_consumer_test(find_package.core FIXTURE ARGS ${_slosh_find_common}
                      "-DSLOSH_CONSUMER_WITH_CVODE=OFF" "-DSLOSH_CONSUMER_LQR=ON"
                      "-DSLOSH_CONSUMER_EXPECT_VERSION=${slosh_VERSION}"
                      "-DCMAKE_DISABLE_FIND_PACKAGE_SUNDIALS=ON")
  # SameMinorVersion: a request for the next minor version must be refused.
  math(EXPR _slosh_next_minor "${slosh_VERSION_MINOR} + 1")
  set(_slosh_next "${slosh_VERSION_MAJOR}.${_slosh_next_minor}")
  string(REPLACE "." "\\." _slosh_next_re "${_slosh_next}")
  slosh_consumer_test(find_package.version_mismatch FIXTURE
                      FAIL_REGEX "compatible with requested version \"${_slosh_next_re}\""
                      ARGS ${_slosh_find_common}
                      "-DSLOSH_CONSUMER_WITH_CVODE=OFF"
                      "-DSLOSH_CONSUMER_REQUEST_VERSION=${_slosh_next}")
  # The optional MPI component: find_package(slosh 0.1 REQUIRED COMPONENTS mpi) and a program
  # including <slosh/campaign/mpi.hpp> (issue #15).
  if(SLOSH_HAVE_MPI)
    slosh_consumer_test(find_package.mpi FIXTURE ARGS ${_slosh_find_common}
                        "-DSLOSH_CONSUMER_WITH_CVODE=OFF"
                        "-DSLOSH_CONSUMER_EXTRA_COMPONENTS=mpi")
  endif()
  # An unknown required component must be refused with a clear message.
  slosh_consumer_test(find_package.unknown_component FIXTURE
                      FAIL_REGEX "unknown component 'no_such_component'"
                      ARGS ${_slosh_find_common}
                      "-DSLOSH_CONSUMER_WITH_CVODE=OFF"
                      "-DSLOSH_CONSUMER_EXTRA_COMPONENTS=no_such_component")
endif()

# (b) add_subdirectory(<slosh source dir>): slosh must not build its tests, examples or
# benchmarks, nor need GoogleTest, Google Benchmark or CLI11.
slosh_consumer_test(add_subdirectory ARGS
                    "-DSLOSH_CONSUMER_MODE=add_subdirectory"
                    "-DSLOSH_SOURCE_DIR=${slosh_SOURCE_DIR}"
                    "-DSLOSH_WITH_CVODE=${SLOSH_WITH_CVODE}"
                    "-DSLOSH_CONSUMER_WITH_CVODE=${SLOSH_WITH_CVODE}"
                    "-DCMAKE_DISABLE_FIND_PACKAGE_GTest=ON"
                    "-DCMAKE_DISABLE_FIND_PACKAGE_benchmark=ON"
                    "-DCMAKE_DISABLE_FIND_PACKAGE_CLI11=ON")

# (c) add_subdirectory with SLOSH_COMPILED_LIBRARY=ON: slosh::compiled links and runs.
slosh_consumer_test(add_subdirectory.compiled ARGS
                    "-DSLOSH_CONSUMER_MODE=add_subdirectory"
                    "-DSLOSH_SOURCE_DIR=${slosh_SOURCE_DIR}"
                    "-DSLOSH_WITH_CVODE=OFF"
                    "-DSLOSH_CONSUMER_WITH_CVODE=OFF"
                    "-DSLOSH_COMPILED_LIBRARY=ON"
                    "-DSLOSH_CONSUMER_LQR=ON" "-DSLOSH_CONSUMER_SEPARATE=ON"
                    "-DCMAKE_DISABLE_FIND_PACKAGE_GTest=ON"
                    "-DCMAKE_DISABLE_FIND_PACKAGE_benchmark=ON"
                    "-DCMAKE_DISABLE_FIND_PACKAGE_CLI11=ON")

# (d) The consumer-only install of the README (preset `package`: neither GoogleTest, Google
# Benchmark, CLI11 nor pybind11), then find_package(slosh COMPONENTS cvode) from that prefix.
set(_slosh_package_prefix "${slosh_BINARY_DIR}/consumer-package-prefix")
add_test(NAME slosh.consumer.package_install
         COMMAND "${CMAKE_COMMAND}" "-DACTION=package" "-DSLOSH_SOURCE_DIR=${slosh_SOURCE_DIR}"
                 "-DWORK_DIR=${_slosh_consumer_work}/package" "-DPREFIX=${_slosh_package_prefix}"
                 "-DGENERATOR=${CMAKE_GENERATOR}" "-DMAKE_PROGRAM=${CMAKE_MAKE_PROGRAM}"
                 -P "${_slosh_driver}")
set_tests_properties(slosh.consumer.package_install PROPERTIES
                     LABELS consumer TIMEOUT 300 FIXTURES_SETUP slosh_consumer_package)
if(SLOSH_WITH_CVODE)
  slosh_consumer_test(find_package.package ARGS
                      "-DSLOSH_CONSUMER_MODE=find_package"
                      "-DCMAKE_PREFIX_PATH=${_slosh_package_prefix}"
                      "-DSLOSH_CONSUMER_PREFIX=${_slosh_package_prefix}"
                      "-DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF"
                      "-DCMAKE_FIND_USE_SYSTEM_PACKAGE_REGISTRY=OFF"
                      "-DSLOSH_CONSUMER_WITH_CVODE=ON")
  set_tests_properties(slosh.consumer.find_package.package PROPERTIES
                       FIXTURES_REQUIRED slosh_consumer_package)
endif()

# (e) The README's FetchContent snippet, pointed at this source tree with
# FETCHCONTENT_SOURCE_DIR_SLOSH (nothing is downloaded); like add_subdirectory, slosh must not
# build its tests, examples or benchmarks.
slosh_consumer_test(fetchcontent ARGS
                    "-DSLOSH_CONSUMER_MODE=fetchcontent"
                    "-DFETCHCONTENT_SOURCE_DIR_SLOSH=${slosh_SOURCE_DIR}"
                    "-DSLOSH_WITH_CVODE=${SLOSH_WITH_CVODE}"
                    "-DSLOSH_CONSUMER_WITH_CVODE=${SLOSH_WITH_CVODE}"
                    "-DCMAKE_DISABLE_FIND_PACKAGE_GTest=ON"
                    "-DCMAKE_DISABLE_FIND_PACKAGE_benchmark=ON"
                    "-DCMAKE_DISABLE_FIND_PACKAGE_CLI11=ON")
