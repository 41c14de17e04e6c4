find_package(GTest REQUIRED)
include(GoogleTest)

# The test programs compile at -O1 in Release (CMake's Release is -O3): less compile time for
# the heavy units (-O2: 10 to 25 % less than -O3, "Session 20"; -O1: about 4 % less again,
# "Session 22") and the same run time, the shared closed loops and the numerics they call being
# compiled apart (slosh_instances at -O3, slosh::compiled at -O2). GCC does not reassociate
# floating point at any of these levels, so the results are the same (docs/development.md).
add_compile_options("$<$<CONFIG:Release>:-O1>")
# GCC 12's -Wmaybe-uninitialized is known to misfire at -O1 (too little analysis to prove Eigen's
# copies initialized: DenseStorage's smart_copy in riccati_test); the sanitizer stage's clang
# still checks the test code for uninitialized reads (-Wall) and runs it under UBSan/ASan.
add_compile_options("$<$<AND:$<CONFIG:Release>,$<CXX_COMPILER_ID:GNU>>:-Wno-maybe-uninitialized>")

# One precompiled header for the test programs: GoogleTest, Eigen and <slosh/slosh.hpp>, parsed
# once instead of in every test (about 5 s of GCC's front end per test at -O3, in both CI stages;
# docs/development.md). The tests' own includes still come first in their files; the header only
# makes these declarations visible earlier. Header self-containment is checked by the consumer
# tests and readme_usage, not here.
add_library(slosh_test_pch STATIC "${CMAKE_CURRENT_SOURCE_DIR}/support/pch_anchor.cpp")
target_link_libraries(slosh_test_pch PRIVATE slosh::compiled slosh_warnings GTest::gtest_main)
target_precompile_headers(slosh_test_pch PRIVATE <gtest/gtest.h> <Eigen/Core> <Eigen/Dense>
                          "${PROJECT_SOURCE_DIR}/include/slosh/slosh.hpp")

# slosh_add_test(<name> SOURCES <files...> [LIBS <targets...>] [NO_PCH] [TEST_PREFIX <prefix>])
# Every test links slosh::compiled (the CARE/LQR numerics compiled once, see
# slosh/core/config.hpp); tests that simulate the shared closed loops add LIBS slosh_instances.
# The header-only mode is covered by the consumer tests and by the examples' readme_usage.
# NO_PCH: a test that must see Eigen first itself (support/no_alloc.hpp arms Eigen's
# allocation check before any Eigen header). TEST_PREFIX: prepended to the ctest names of the
# GoogleTest cases (e.g. "campaign.spec_json." for ctest -R 'campaign\.spec').
function(slosh_add_test name)
  cmake_parse_arguments(T "NO_PCH" "TEST_PREFIX" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE slosh::compiled slosh_warnings GTest::gtest_main ${T_LIBS})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  if(NOT T_NO_PCH)
    target_precompile_headers(${name} REUSE_FROM slosh_test_pch)
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 TEST_PREFIX "${T_TEST_PREFIX}")
endfunction()

# SLOSH_SANITIZER_SUBSET (ON in the sanitizer presets): three test programs are not built there,
# each for the reason given where it is added; the release run builds and runs them all
# (docs/development.md, "Session 18").
option(SLOSH_SANITIZER_SUBSET "Skip the test programs the sanitizer stage does not need" OFF)
# Packaging tests (version header, find_package and add_subdirectory consumers).
add_subdirectory(consumer)
# Not in the sanitizer stage (SLOSH_SANITIZER_SUBSET, above): its typed property suite over the
# built-in kinds is 35 s of that build; the same kinds run under the sanitizers in
# simulate_test, thesis_equations_test, validation_test and lagrangian_residual_test.
if(NOT SLOSH_SANITIZER_SUBSET)
slosh_add_test(vehicle_properties_test SOURCES models/vehicle_properties_test.cpp)
endif()
slosh_add_test(thesis_equations_test SOURCES models/thesis_equations_test.cpp)
slosh_add_test(cvode_test SOURCES integrators/cvode_test.cpp integrators/nvector_test.cpp
               LIBS slosh::cvode NO_PCH)
slosh_add_test(lagrangian_residual_test SOURCES models/lagrangian_residual_test.cpp)
slosh_add_test(riccati_test SOURCES control/riccati_test.cpp)
slosh_add_test(lqr_test SOURCES control/lqr_test.cpp)
slosh_add_test(controllability_test SOURCES control/controllability_test.cpp)
slosh_add_test(linear_modes_test SOURCES models/linear_modes_test.cpp)
# validation_test also holds the sign of a pendulum's hinge offset b against closed forms (mass
# centre, spinning vehicle): models/pendulum_hinge_test.cpp (one executable: CI time).
slosh_add_test(validation_test SOURCES models/validation_test.cpp models/pendulum_hinge_test.cpp)
slosh_add_test(simulate_test SOURCES integrators/simulate_test.cpp integrators/plausibility_test.cpp
               LIBS slosh_instances)
slosh_add_test(no_malloc_test SOURCES integrators/no_malloc_test.cpp LIBS slosh::cvode NO_PCH)
slosh_add_test(actuation_test SOURCES control/actuation_test.cpp)
slosh_add_test(lyapunov_test SOURCES control/lyapunov_test.cpp LIBS slosh_instances)
slosh_add_test(lqr_policy_test SOURCES control/lqr_policy_test.cpp LIBS slosh_instances)
slosh_add_test(callable_policy_test SOURCES control/callable_policy_test.cpp LIBS slosh_instances)
slosh_add_test(state_space_test SOURCES analysis/state_space_test.cpp LIBS slosh_instances)
slosh_add_test(loop_analysis_test SOURCES analysis/loop_analysis_test.cpp LIBS slosh_instances)
slosh_add_test(margin_simulation_test SOURCES analysis/margin_simulation_test.cpp LIBS slosh_instances)
slosh_add_test(excitation_validation_test SOURCES excitation/validation_test.cpp
               LIBS slosh_instances slosh::cvode)
slosh_add_test(excitation_frequency_response_test SOURCES excitation/frequency_response_test.cpp LIBS slosh::cvode)
slosh_add_test(excitation_time_domain_test SOURCES excitation/time_domain_test.cpp
               LIBS slosh_instances slosh::cvode)
slosh_add_test(eigen_assertions_test SOURCES support/eigen_assertions_test.cpp)
slosh_add_test(closed_loop_test SOURCES core/closed_loop_test.cpp)
# The ODE room's fixed-step RK4 (include/slosh/ode/rk4.hpp): order, schedules, no allocation,
# the stepper concept shared with slosh::Cvode.
slosh_add_test(rk4_test SOURCES ode/rk4_test.cpp LIBS slosh::cvode NO_PCH)
slosh_add_test(dual_test SOURCES core/dual_test.cpp)
slosh_add_test(files_test SOURCES core/files_test.cpp)
# The element contract: a new element defined in its test file alone (custom_element_test), and
# the readable message for an element that lacks a piece (bad_element.cpp must not compile).
# SLOSH_SANITIZER_SUBSET: these two are not built in the sanitizer stage. Both instantiate the
# generic vehicle over element types of their own (80 s of the sanitizer build together); the
# same generic code runs under the sanitizers for the built-in kinds (simulate_test,
# thesis_equations_test, validation_test) and for multi-coordinate and mixed layouts in
# two_coordinate_element_test.
if(NOT SLOSH_SANITIZER_SUBSET)
slosh_add_test(custom_element_test SOURCES models/custom_element_test.cpp LIBS slosh::cvode)
endif()
# An element with two coordinates (support/sliding_pendulum.hpp) through the property suite,
# linearization, simulate(), the CSV writer and a campaign scenario.
# Mixed element kinds against an independent SymPy derivation (tests/reference/README.md).
if(NOT SLOSH_SANITIZER_SUBSET)
slosh_add_test(mixed_vehicle_reference_test SOURCES models/mixed_vehicle_reference_test.cpp
               LIBS slosh::cvode)
endif()
slosh_add_test(two_coordinate_element_test SOURCES models/two_coordinate_element_test.cpp
               LIBS slosh::cvode)
# The spatial (3-D) vehicle: planar special case, independent Newton-Euler reference
# (tests/reference/spatial_newton_euler.hpp), conservation, closed forms, linearization.
find_package(nlohmann_json 3 CONFIG QUIET)
if(TARGET nlohmann_json::nlohmann_json)
  slosh_add_test(spatial_vehicle_test SOURCES spatial/spatial_vehicle_test.cpp
                 LIBS slosh_instances nlohmann_json::nlohmann_json NO_PCH)
else()
  message(FATAL_ERROR "tests: the spatial vehicle's JSON tests need nlohmann-json "
                      "(apt-get install nlohmann-json3-dev; scripts/install-deps.sh installs it)")
endif()
# Depletion of the spatial vehicle: the planar special case, jet damping, balances, burn-out.
slosh_add_test(spatial_depletion_test SOURCES spatial/spatial_depletion_test.cpp
               LIBS slosh_instances NO_PCH)
# Controlling the spatial vehicle: actuator inversion and limits, linear models in
# attitude-error coordinates, per-channel and multi-loop disk margins, labelled poles.
# Spatial campaigns: the measures of a 3-D run, the AVUM scenario, threads (campaign_test's
# machinery; the spatial closed loop from slosh_instances). The plants around the vehicle (the
# PID's integrals, the gimbal servo, depletion) in the linear analysis and in flight, and the
# spatial Lyapunov law.
slosh_add_test(spatial_control_test SOURCES spatial/spatial_control_test.cpp
               spatial/spatial_campaign_test.cpp spatial/spatial_plants_test.cpp
               LIBS slosh_instances)
get_target_property(_slosh_eigen_inc Eigen3::Eigen INTERFACE_INCLUDE_DIRECTORIES)
add_test(NAME element_contract.message
         COMMAND "${CMAKE_CXX_COMPILER}" -std=c++20 -fsyntax-only "-I${PROJECT_SOURCE_DIR}/include"
                 "-I${_slosh_eigen_inc}" "${CMAKE_CURRENT_SOURCE_DIR}/models/bad_element.cpp")
set_tests_properties(element_contract.message PROPERTIES
  PASS_REGULAR_EXPRESSION "slosh element: missing `template <class S> static PointKinematics<S> kinematics")
# Above the largest fixed N: one readable line (bad_fixed_n.cpp must not compile).
add_test(NAME fixed_modes_limit.message
         COMMAND "${CMAKE_CXX_COMPILER}" -std=c++20 -fsyntax-only "-I${PROJECT_SOURCE_DIR}/include"
                 "-I${_slosh_eigen_inc}" "${CMAKE_CURRENT_SOURCE_DIR}/models/bad_fixed_n.cpp")
set_tests_properties(fixed_modes_limit.message PROPERTIES
  PASS_REGULAR_EXPRESSION "slosh: a fixed number of slosh modes N must be <= slosh::kMaxFixedModes = 32")
# The AD Jacobian of a double-only policy: one readable line (bad_policy.cpp must not compile).
get_target_property(_slosh_sundials_inc SUNDIALS::cvodes INTERFACE_INCLUDE_DIRECTORIES)
set(_slosh_policy_inc)
foreach(_d IN LISTS _slosh_sundials_inc)
  list(APPEND _slosh_policy_inc "-I${_d}")
endforeach()
add_test(NAME policy_contract.message
         COMMAND "${CMAKE_CXX_COMPILER}" -std=c++20 -fsyntax-only "-I${PROJECT_SOURCE_DIR}/include"
                 "-I${_slosh_eigen_inc}" ${_slosh_policy_inc}
                 "${CMAKE_CURRENT_SOURCE_DIR}/models/bad_policy.cpp")
set_tests_properties(policy_contract.message PROPERTIES
  PASS_REGULAR_EXPRESSION "slosh: this policy cannot be differentiated")
# A callable of the wrong shape given to simulate(): one line that says what a policy is.
add_test(NAME policy_contract.shape_message
         COMMAND "${CMAKE_CXX_COMPILER}" -std=c++20 -fsyntax-only "-I${PROJECT_SOURCE_DIR}/include"
                 "-I${_slosh_eigen_inc}" ${_slosh_policy_inc}
                 "${CMAKE_CURRENT_SOURCE_DIR}/models/bad_policy_shape.cpp")
set_tests_properties(policy_contract.shape_message PROPERTIES
  PASS_REGULAR_EXPRESSION "slosh: a policy is a copyable callable")
add_test(NAME house.include_rules COMMAND "${CMAKE_COMMAND}" "-DSOURCE_DIR=${PROJECT_SOURCE_DIR}"
         -P "${PROJECT_SOURCE_DIR}/cmake/check_include_rules.cmake")
# The test presets' name filters are regexes CTest can apply (at most 9 groups; a regex it cannot
# compile would exclude nothing, silently).
add_test(NAME house.preset_filters COMMAND "${CMAKE_COMMAND}" "-DSOURCE_DIR=${PROJECT_SOURCE_DIR}"
         -P "${PROJECT_SOURCE_DIR}/cmake/check_preset_filters.cmake")
# Monte Carlo campaigns (include/slosh/campaign, docs/campaigns.md).
# campaign/random_test.cpp: the draws over full 64-bit seeds, runs and streams against an
# independent Philox (tests/reference/make_campaign_random_reference.py).
slosh_add_test(campaign_test SOURCES campaign/campaign_test.cpp campaign/random_test.cpp
               LIBS slosh_instances)
# Tank geometry to equivalent models (include/slosh/tanks, docs/tanks.md).
add_subdirectory(tanks)
# Every ```cpp block of README.md and docs/*.md compiled, and run where it runs (docs.snippets.*).
# (Off in the sanitizer presets: the release run compiles and runs them; they exercise no code
# that the library tests do not, and save the ASan stage about 20 s, docs/development.md.)
if(SLOSH_BUILD_DOC_SNIPPETS)
  add_subdirectory(docs)
endif()

# --- Campaign files and MPI campaigns (include/slosh/campaign/spec_json.hpp, mpi.hpp) ----------
# campaign.spec_json.*: JSON campaign specifications (nlohmann-json: apt-get install
# nlohmann-json3-dev). campaign.mpi.np2: mpi::run_campaign() on 2 ranks x 2 threads against
# run_campaign() in one process, byte for byte (a plain MPI program; no integration, no
# slosh_instances). Without nlohmann-json or MPI the test is registered as skipped, saying why.
function(_slosh_skipped_test name why)
  add_test(NAME ${name} COMMAND "${CMAKE_COMMAND}" -E echo "${why}: ${name} skipped")
  set_tests_properties(${name} PROPERTIES SKIP_REGULAR_EXPRESSION "${name} skipped")
endfunction()
if(NOT TARGET nlohmann_json::nlohmann_json)
  find_package(nlohmann_json 3 CONFIG QUIET)
endif()
if(TARGET nlohmann_json::nlohmann_json)
  slosh_add_test(spec_json_test SOURCES campaign/spec_json_test.cpp
                 LIBS nlohmann_json::nlohmann_json TEST_PREFIX "campaign.spec_json.")
else()
  _slosh_skipped_test(campaign.spec_json
                      "nlohmann-json not installed (apt-get install nlohmann-json3-dev)")
endif()
if(SLOSH_HAVE_MPI)
  add_executable(mpi_campaign_test campaign/mpi_campaign_test.cpp)
  target_link_libraries(mpi_campaign_test PRIVATE slosh::mpi slosh_warnings)
  # --oversubscribe: Open MPI refuses more ranks than cores otherwise (CI machines have 2).
  set(_slosh_mpi_flags)
  execute_process(COMMAND "${MPIEXEC_EXECUTABLE}" --version OUTPUT_VARIABLE _slosh_mpiexec_version
                  ERROR_QUIET)
  if(_slosh_mpiexec_version MATCHES "Open MPI|OpenRTE")
    set(_slosh_mpi_flags --oversubscribe)
  endif()
  add_test(NAME campaign.mpi.np2
           COMMAND "${MPIEXEC_EXECUTABLE}" ${MPIEXEC_NUMPROC_FLAG} 2 ${_slosh_mpi_flags}
                   ${MPIEXEC_PREFLAGS} $<TARGET_FILE:mpi_campaign_test> ${MPIEXEC_POSTFLAGS})
  # Open MPI refuses to run as root (containers, CI) unless both variables are set; they are
  # ignored otherwise.
  set(_slosh_mpi_env "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1")
  if(CMAKE_CXX_FLAGS MATCHES "sanitize=address")
    # Open MPI's own allocations (its components, unloaded at MPI_Finalize, hence frames in
    # "<unknown module>") are reported by LeakSanitizer: leak checks off for this test only. The
    # same campaign code is leak-checked in campaign_test; ASan and UBSan stay on.
    list(APPEND _slosh_mpi_env
         "ASAN_OPTIONS=detect_leaks=0:strict_string_checks=1:detect_stack_use_after_return=1")
  endif()
  set_tests_properties(campaign.mpi.np2 PROPERTIES
    ENVIRONMENT "${_slosh_mpi_env}"
    PROCESSORS 2 TIMEOUT 120)
else()
  _slosh_skipped_test(campaign.mpi.np2
                      "MPI not installed (apt-get install libopenmpi-dev openmpi-bin)")
endif()
