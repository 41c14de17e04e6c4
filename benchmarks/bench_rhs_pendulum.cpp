// SPDX-License-Identifier: MIT
// RHS throughput, pendulum vehicles (see bench_rhs.hpp and docs/benchmarks.md).
#include "bench_rhs.hpp"

namespace {
[[maybe_unused]] const int registered =
    slosh::bench::register_rhs_all<&slosh::samples::pendulum_n_modes, 1, 2, 4, 8, 16, 32>(
        "pendulum");
}  // namespace
