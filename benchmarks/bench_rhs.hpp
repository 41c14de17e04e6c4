// SPDX-License-Identifier: MIT
// Right-hand-side throughput of Vehicle::derivative: N slosh modes, fixed or dynamic N,
// double or forward-mode AD (one AD evaluation = the value and the full Jacobian df/dx).
#pragma once

#include <string>

#include <benchmark/benchmark.h>
#include <Eigen/Core>
#include <unsupported/Eigen/AutoDiff>

#include "slosh/core/dual.hpp"
#include "slosh/models/mass_spring.hpp"
#include "slosh/models/pendulum.hpp"
#include "slosh/sample_models.hpp"

namespace slosh::bench {

/// Inputs used throughout: delta = 0.01 rad, M = 10 N m.
inline constexpr double kDelta = 0.01;
inline constexpr double kMoment = 10.0;

/// double: the state is passed as CVODE's callback passes it (Eigen::Map over a VectorXd
/// buffer, i.e. Eigen::Ref<const VectorXd>), so this is the cost of one CVODE RHS call minus the
/// trampoline.
/// `Params(n)` gives the vehicle parameters of n elements (e.g. samples::mass_spring_n_modes):
/// the registering file names the element kind and its sample, nothing here tests for a kind.
template <auto Params, int N, bool Fixed>
void rhs_double(benchmark::State& st) {
  constexpr int NV = Fixed ? N : Eigen::Dynamic;
  const auto v = make_vehicle<NV>(Params(N));
  const Eigen::VectorXd x = samples::representative_state(N);
  Eigen::VectorXd xd(x.size());
  const Eigen::Ref<const Eigen::VectorXd> xr(x);
  Eigen::Ref<Eigen::VectorXd> xdr(xd);
  const Inputs<double> u{kDelta, kMoment};
  benchmark::DoNotOptimize(x.data());
  for (auto _ : st) {
    v.derivative(xr, u, xdr);
    benchmark::DoNotOptimize(xd.data());
    benchmark::ClobberMemory();
  }
  st.SetItemsProcessed(st.iterations());
  st.counters["states"] = static_cast<double>(x.size());
}

/// AD seeded with the identity. Fixed N: slosh::Dual<4+2N> (derivatives on the stack, no
/// allocation; what ClosedLoop::jacobian uses). Dynamic N: Eigen::AutoDiffScalar with
/// Eigen::VectorXd derivatives (heap; what slosh::linearize uses).
template <auto Params, int N, bool Fixed>
void rhs_ad(benchmark::State& st) {
  constexpr int NV = Fixed ? N : Eigen::Dynamic;
  constexpr int NS = kStateSize<NV>;
  using AD = std::conditional_t<Fixed, Dual<kStateSize<N>>, Eigen::AutoDiffScalar<Eigen::VectorXd>>;
  const auto v = make_vehicle<NV>(Params(N));
  const Eigen::VectorXd x = samples::representative_state(N);
  const Eigen::Index n = x.size();
  Eigen::Matrix<AD, NS, 1> xa(n), xd(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    if constexpr (Fixed) {
      xa(i) = AD::variable(x(i), static_cast<int>(i));
    } else {
      xa(i).value() = x(i);
      xa(i).derivatives() = Eigen::VectorXd::Unit(n, i);
    }
  }
  const Inputs<AD> u{AD(kDelta), AD(kMoment)};
  benchmark::DoNotOptimize(xa.data());
  for (auto _ : st) {
    v.derivative(xa, u, xd);
    benchmark::DoNotOptimize(xd.data());
    benchmark::ClobberMemory();
  }
  st.SetItemsProcessed(st.iterations());
  st.counters["states"] = static_cast<double>(n);
}

template <auto Params, int N>
void register_rhs(const std::string& kind) {
  const std::string tail = "/N:" + std::to_string(N);
  benchmark::RegisterBenchmark(("rhs/" + kind + "/double/fixed" + tail).c_str(),
                               rhs_double<Params, N, true>);
  benchmark::RegisterBenchmark(("rhs/" + kind + "/double/dynamic" + tail).c_str(),
                               rhs_double<Params, N, false>);
  benchmark::RegisterBenchmark(("rhs/" + kind + "/ad/fixed" + tail).c_str(),
                               rhs_ad<Params, N, true>);
  benchmark::RegisterBenchmark(("rhs/" + kind + "/ad/dynamic" + tail).c_str(),
                               rhs_ad<Params, N, false>);
}

template <auto Params, int... Ns>
int register_rhs_all(const std::string& kind) {
  (register_rhs<Params, Ns>(kind), ...);
  return 0;
}

}  // namespace slosh::bench
