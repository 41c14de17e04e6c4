# Google Benchmark programs (see docs/benchmarks.md).
# Added by the top-level CMakeLists.txt when SLOSH_BUILD_BENCHMARKS is ON (default: top-level only).

find_package(benchmark CONFIG QUIET)
if(NOT benchmark_FOUND)
  message(FATAL_ERROR
    "SLOSH_BUILD_BENCHMARKS is ON but Google Benchmark (CMake package benchmark) was not found.\n"
    "Install it (Debian: apt-get install libbenchmark-dev) or configure with "
    "-DSLOSH_BUILD_BENCHMARKS=OFF.")
endif()

# No benchmarks yet. Add them as e.g.
#   add_executable(bench_foo bench_foo.cpp)
#   target_link_libraries(bench_foo PRIVATE slosh::slosh slosh_warnings benchmark::benchmark_main)
