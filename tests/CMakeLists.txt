find_package(GTest REQUIRED)
include(GoogleTest)

# One precompiled header for the test programs: GoogleTest, Eigen and <slosh/slosh.hpp>, parsed
# once instead of in every test (about 5 s of GCC's front end per test at -O3, in both CI stages;
# docs/development.md). The tests' own includes still come first in their files; the header only
# makes these declarations visible earlier. Header self-containment is checked by the consumer
# tests and readme_usage, not here.
add_library(slosh_test_pch STATIC "${CMAKE_CURRENT_SOURCE_DIR}/support/pch_anchor.cpp")
target_link_libraries(slosh_test_pch PRIVATE slosh::compiled slosh_warnings GTest::gtest_main)
target_precompile_headers(slosh_test_pch PRIVATE <gtest/gtest.h> <Eigen/Core> <Eigen/Dense>
                          "${PROJECT_SOURCE_DIR}/include/slosh/slosh.hpp")

# slosh_add_test(<name> SOURCES <files...> [LIBS <targets...>] [NO_PCH])
# Every test links slosh::compiled (the CARE/LQR numerics compiled once, see
# slosh/core/config.hpp); tests that simulate the shared closed loops add LIBS slosh_instances.
# The header-only mode is covered by the consumer tests and by the examples' readme_usage.
# NO_PCH: a test that must see Eigen first itself (support/no_alloc.hpp arms Eigen's
# allocation check before any Eigen header).
function(slosh_add_test name)
  cmake_parse_arguments(T "NO_PCH" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE slosh::compiled slosh_warnings GTest::gtest_main ${T_LIBS})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  if(NOT T_NO_PCH)
    target_precompile_headers(${name} REUSE_FROM slosh_test_pch)
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

# Packaging tests (version header, find_package and add_subdirectory consumers).
add_subdirectory(consumer)
slosh_add_test(vehicle_properties_test SOURCES models/vehicle_properties_test.cpp)
slosh_add_test(thesis_equations_test SOURCES models/thesis_equations_test.cpp)
slosh_add_test(cvode_test SOURCES integrators/cvode_test.cpp LIBS slosh::cvode NO_PCH)
slosh_add_test(lagrangian_residual_test SOURCES models/lagrangian_residual_test.cpp)
slosh_add_test(riccati_test SOURCES control/riccati_test.cpp)
slosh_add_test(lqr_test SOURCES control/lqr_test.cpp)
slosh_add_test(controllability_test SOURCES control/controllability_test.cpp)
slosh_add_test(linear_modes_test SOURCES models/linear_modes_test.cpp)
slosh_add_test(validation_test SOURCES models/validation_test.cpp)
slosh_add_test(simulate_test SOURCES integrators/simulate_test.cpp LIBS slosh_instances)
slosh_add_test(no_malloc_test SOURCES integrators/no_malloc_test.cpp LIBS slosh::cvode NO_PCH)
slosh_add_test(actuation_test SOURCES control/actuation_test.cpp)
slosh_add_test(lyapunov_test SOURCES control/lyapunov_test.cpp LIBS slosh_instances)
slosh_add_test(lqr_policy_test SOURCES control/lqr_policy_test.cpp LIBS slosh_instances)
slosh_add_test(callable_policy_test SOURCES control/callable_policy_test.cpp LIBS slosh_instances)
slosh_add_test(state_space_test SOURCES analysis/state_space_test.cpp LIBS slosh_instances)
slosh_add_test(loop_analysis_test SOURCES analysis/loop_analysis_test.cpp LIBS slosh_instances)
slosh_add_test(margin_simulation_test SOURCES analysis/margin_simulation_test.cpp LIBS slosh_instances)
slosh_add_test(excitation_validation_test SOURCES excitation/validation_test.cpp LIBS slosh::cvode)
slosh_add_test(excitation_frequency_response_test SOURCES excitation/frequency_response_test.cpp LIBS slosh::cvode)
slosh_add_test(excitation_time_domain_test SOURCES excitation/time_domain_test.cpp LIBS slosh::cvode)
slosh_add_test(eigen_assertions_test SOURCES support/eigen_assertions_test.cpp)
slosh_add_test(closed_loop_test SOURCES core/closed_loop_test.cpp)
slosh_add_test(dual_test SOURCES core/dual_test.cpp)
slosh_add_test(files_test SOURCES core/files_test.cpp)
# The element contract: a new element defined in its test file alone (custom_element_test), and
# the readable message for an element that lacks a piece (bad_element.cpp must not compile).
slosh_add_test(custom_element_test SOURCES models/custom_element_test.cpp LIBS slosh::cvode)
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
# Tank geometry to equivalent models (include/slosh/tanks, docs/tanks.md).
add_subdirectory(tanks)
