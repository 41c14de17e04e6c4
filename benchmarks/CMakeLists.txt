# Google Benchmark programs (see docs/benchmarks.md).
# Added by the top-level CMakeLists.txt when SLOSH_BUILD_BENCHMARKS is ON (default: top-level only).

find_package(benchmark CONFIG QUIET)
if(NOT benchmark_FOUND)
  message(FATAL_ERROR
    "SLOSH_BUILD_BENCHMARKS is ON but Google Benchmark (CMake package benchmark) was not found.\n"
    "Install it (Debian: apt-get install libbenchmark-dev) or configure with "
    "-DSLOSH_BUILD_BENCHMARKS=OFF.")
endif()
find_package(Threads REQUIRED)

# Right-hand-side throughput (Eigen only). One translation unit per element kind so that the
# two compile in parallel.
add_executable(bench_rhs bench_rhs_mass_spring.cpp bench_rhs_pendulum.cpp)
target_include_directories(bench_rhs PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(bench_rhs PRIVATE slosh::slosh slosh_warnings benchmark::benchmark_main)

# Shared support: the library cases (one translation unit each, they are the expensive ones to
# compile), the plain-SUNDIALS baseline, the reference runs.
add_library(slosh_bench_support STATIC
  support/cases.cpp support/case_mass_spring.cpp support/case_pendulum.cpp
  support/accuracy.cpp support/baseline_two_mass.cpp)
target_include_directories(slosh_bench_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(slosh_bench_support PUBLIC slosh_instances PRIVATE slosh_warnings)

# Whole 660 s burns, the baseline, variants and options.
add_executable(bench_burn bench_burn.cpp)
target_link_libraries(bench_burn PRIVATE slosh_bench_support slosh::cvode slosh_warnings
                      benchmark::benchmark_main)

# Ensembles over all cores (std::thread).
# bench_campaign.cpp: campaign throughput (runs/s, speed-up on all cores), issue #15.
add_executable(bench_ensemble bench_ensemble.cpp bench_campaign.cpp)
target_link_libraries(bench_ensemble PRIVATE slosh_bench_support slosh::cvode slosh_warnings
                      benchmark::benchmark_main Threads::Threads)

# Work-precision data (CSV) and its plot: `cmake --build --preset release --target work_precision_plot`
# writes docs/img/work_precision.csv and docs/img/work_precision.png (needs gnuplot).
add_executable(work_precision work_precision.cpp)
target_link_libraries(work_precision PRIVATE slosh_bench_support slosh::cvode slosh_warnings)
if(SLOSH_BUILD_TESTS)
  # Issue #12: an output path that looks like an option is refused, not written to.
  add_test(NAME bench.work_precision.refuses_an_option_as_output
           COMMAND work_precision --benchmark_min_time=0.2)
  set_tests_properties(bench.work_precision.refuses_an_option_as_output PROPERTIES
    PASS_REGULAR_EXPRESSION "looks like an option, not an output file")
endif()
add_custom_target(work_precision_plot
  COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/work_precision.sh" "$<TARGET_FILE:work_precision>"
  DEPENDS work_precision
  WORKING_DIRECTORY "${PROJECT_SOURCE_DIR}"
  COMMENT "Work-precision data and plot into docs/img/"
  VERBATIM)

# The spatial vehicle next to the planar one (RHS rate, 3-D burn against the planar burn).
add_executable(bench_spatial bench_spatial.cpp)
target_link_libraries(bench_spatial PRIVATE slosh_instances slosh_warnings
                      benchmark::benchmark_main)
find_package(nlohmann_json 3 CONFIG REQUIRED)  # the example's vehicle file (examples/spatial)
target_link_libraries(bench_spatial PRIVATE nlohmann_json::nlohmann_json)
target_compile_definitions(bench_spatial PRIVATE SLOSH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# A plain driver for profilers (callgrind, perf); see docs/benchmarks.md.
add_executable(profile_burn profile_burn.cpp)
target_link_libraries(profile_burn PRIVATE slosh_bench_support slosh::cvode slosh_warnings)

# Smoke tests: every benchmark program runs (a few quick benchmarks each, no timing claims).
if(SLOSH_BUILD_TESTS)
  add_test(NAME bench.smoke.rhs
           COMMAND bench_rhs --benchmark_filter=N:2$ --benchmark_min_time=0.001)
  add_test(NAME bench.smoke.burn
           COMMAND bench_burn "--benchmark_filter=^(burn/pendulum_lqr/library|kernel/two_mass/.*/initial)$"
                   --benchmark_min_time=0.001)
  add_test(NAME bench.smoke.ensemble
           COMMAND bench_ensemble --benchmark_filter=pendulum_lqr --benchmark_min_time=0.001)
  set_tests_properties(bench.smoke.ensemble PROPERTIES PROCESSORS 2)
  add_test(NAME bench.smoke.spatial
           COMMAND bench_spatial --benchmark_filter=^rhs/ --benchmark_min_time=0.001)
endif()

# Everything above: `cmake --build --preset release --target benchmarks`.
add_custom_target(benchmarks DEPENDS bench_rhs bench_burn bench_ensemble bench_spatial work_precision
                                     profile_burn)
