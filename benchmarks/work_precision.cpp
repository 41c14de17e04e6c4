// SPDX-License-Identifier: MIT
// Work-precision data: error at t = 660 s against a very tight reference (rtol 1e-12,
// atol 1e-14) versus wall time, over rtol = 1e-4 .. 1e-10 (atol = 1e-2 rtol, the ratio of the
// CvodeOptions defaults), for BDF / Adams, AD / difference-quotient Jacobian, library /
// plain-SUNDIALS baseline; and two candidate defaults of issue #25 (BDF, AD): the slosh
// coordinates and rates at atol = rtol (in m, m/s or rad, rad/s: a unit scale instead of
// 1e-2), without and with stability-limit detection (impl library_slosh_atol and
// library_slosh_atol_stald). Writes CSV (see docs/benchmarks.md); plotted by work_precision.gp.
//
// Usage: work_precision [out.csv] [repeats]   (defaults: work_precision.csv, 3; the wall time
// is the best of `repeats` runs, made round-robin over the methods)
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <iterator>
#include <limits>
#include <sstream>
#include <string>

#include "slosh/core/files.hpp"
#include "support/accuracy.hpp"
#include "support/baseline_two_mass.hpp"
#include "support/cases.hpp"

namespace {

using namespace slosh;
using namespace slosh::bench;

struct Point {
  double error = 0.0, seconds = std::numeric_limits<double>::infinity();
  long steps = 0, rhs = 0, jac = 0;
};

enum class Variant { kDefaults, kSloshAtol, kSloshAtolStald };

Point run_library_point(Case c, CvodeMethod m, CvodeJacobian j, double rtol, int repeats,
                        Variant v = Variant::kDefaults) {
  CvodeOptions o = burn_options();
  o.method = m;
  o.jacobian = j;
  o.rtol = rtol;
  o.atol = 1e-2 * rtol;
  o.max_steps = 10'000'000;
  if (v != Variant::kDefaults) {  // [rigid states | coordinates | rates]: 4 + 2 n entries
    const Eigen::Index size = initial_state(c).size(), n = (size - 4) / 2;
    Eigen::VectorXd atol = Eigen::VectorXd::Constant(size, o.atol);
    atol.segment(4, 2 * n).setConstant(rtol);
    o.atol_vector = atol;
    o.stability_limit_detection = v == Variant::kSloshAtolStald;
  }
  Point p;
  for (int r = 0; r < repeats; ++r) {
    const LibraryRun run = run_library(c, o);
    p.seconds = std::min(p.seconds, run.seconds);
    p.error = relative_error(run.x, reference_state(c));
    p.steps = run.stats.steps;
    p.rhs = run.stats.total_rhs_evals;
    p.jac = run.stats.jac_evals;
  }
  return p;
}

Point run_baseline_point(bool adams, double rtol, int repeats, Eigen::VectorXd* state = nullptr) {
  BaselineConfig b;
  b.adams = adams;
  b.rtol = rtol;
  b.atol = 1e-2 * rtol;
  b.max_steps = 10'000'000;
  double x0[8];
  baseline_initial_state(x0);
  Point p;
  for (int r = 0; r < repeats; ++r) {
    const auto start = std::chrono::steady_clock::now();
    const BaselineResult res = run_two_mass_baseline(b, x0);
    const double s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (res.flag < 0)
      throw std::runtime_error("baseline failed, CVODE flag " + std::to_string(res.flag));
    const Eigen::VectorXd x = Eigen::Map<const Eigen::VectorXd>(res.x, 8);
    if (state) *state = x;
    p.seconds = std::min(p.seconds, s);
    p.error = relative_error(x, reference_state(Case::kTwoMass));
    p.steps = res.steps;
    p.rhs = res.rhs_evals + res.lin_rhs_evals;
    p.jac = res.jac_evals;
  }
  return p;
}

}  // namespace

int main(int argc, char** argv) {
  slosh::remove_temporaries_on_signals();
  const std::string out_path = argc > 1 ? argv[1] : "work_precision.csv";
  if (out_path.empty() || out_path.front() == '-') {  // e.g. --benchmark_min_time=0.2
    std::cerr << "work_precision: '" << out_path
              << "' looks like an option, not an output file (usage: work_precision [out.csv] "
                 "[repeats]; this program takes no Google Benchmark flags)\n";
    return 1;
  }
  int repeats = 3;
  if (argc > 2) {
    char* end = nullptr;
    const long r = std::strtol(argv[2], &end, 10);
    if (end == argv[2] || *end != '\0' || r < 1 || r > 1000) {
      std::cerr << "work_precision: repeats = '" << argv[2]
                << "' is not a whole number in 1..1000\n";
      return 1;
    }
    repeats = static_cast<int>(r);
  }
  std::ostringstream out;  // written to out_path atomically at the end
  out.precision(6);
  out << "case,impl,method,jacobian,rtol,atol,error,ms,steps,rhs,jac\n";

  // The references are implementation independent: the baseline's own rtol 1e-12 run agrees.
  Eigen::VectorXd base_ref;
  (void)run_baseline_point(false, kReferenceRtol, 1, &base_ref);
  std::printf(
      "reference (library, rtol 1e-12) vs baseline at rtol 1e-12: relative difference %.3e\n",
      relative_error(base_ref, reference_state(Case::kTwoMass)));

  const double rtols[] = {1e-4, 1e-5, 1e-6, 1e-7, 1e-8, 1e-9, 1e-10};
  auto emit = [&](const char* c, const char* impl, const char* method, const char* jac, double rtol,
                  const Point& p) {
    out << c << ',' << impl << ',' << method << ',' << jac << ',' << rtol << ',' << 1e-2 * rtol
        << ',' << p.error << ',' << 1e3 * p.seconds << ',' << p.steps << ',' << p.rhs << ','
        << p.jac << '\n';
    std::printf(
        "%-12s %-8s %-5s %-2s rtol %.0e  err %.3e  %9.3f ms  steps %8ld rhs %8ld jac %6ld\n", c,
        impl, method, jac, rtol, p.error, 1e3 * p.seconds, p.steps, p.rhs, p.jac);
    std::fflush(stdout);
  };
  // Round-robin: for each case and rtol every method runs once per repeat, so that a drift of
  // the machine's speed affects all methods alike; the best time of the repeats is kept.
  struct Method {
    const char* impl;
    CvodeMethod method;
    CvodeJacobian jacobian;
    Variant variant = Variant::kDefaults;
  };
  const Method methods[] = {
      {"library", CvodeMethod::Bdf, CvodeJacobian::Auto},
      {"library", CvodeMethod::Bdf, CvodeJacobian::DifferenceQuotient},
      {"library", CvodeMethod::Adams, CvodeJacobian::Auto},
      {"library", CvodeMethod::Adams, CvodeJacobian::DifferenceQuotient},
      {"library_slosh_atol", CvodeMethod::Bdf, CvodeJacobian::Auto, Variant::kSloshAtol},
      {"library_slosh_atol_stald", CvodeMethod::Bdf, CvodeJacobian::Auto, Variant::kSloshAtolStald},
      {"baseline", CvodeMethod::Bdf, CvodeJacobian::DifferenceQuotient},
      {"baseline", CvodeMethod::Adams, CvodeJacobian::DifferenceQuotient}};
  constexpr std::size_t kMethods = std::size(methods);
  constexpr std::size_t kRtols = std::size(rtols);
  for (Case c : {Case::kTwoMass, Case::kPendulumLqr}) {
    Point best[kMethods][kRtols];
    for (std::size_t r = 0; r < kRtols; ++r) {
      for (int rep = 0; rep < repeats; ++rep) {
        for (std::size_t k = 0; k < kMethods; ++k) {
          const Method& m = methods[k];
          const bool baseline = std::string(m.impl) == "baseline";
          if (baseline && c != Case::kTwoMass) continue;  // the baseline exists for case (a) only
          const Point p = baseline
                              ? run_baseline_point(m.method == CvodeMethod::Adams, rtols[r], 1)
                              : run_library_point(c, m.method, m.jacobian, rtols[r], 1, m.variant);
          if (rep == 0 || p.seconds < best[k][r].seconds) best[k][r] = p;
        }
      }
    }
    for (std::size_t k = 0; k < kMethods; ++k) {
      const Method& m = methods[k];
      if (std::string(m.impl) == "baseline" && c != Case::kTwoMass) continue;
      for (std::size_t r = 0; r < kRtols; ++r) {
        emit(case_name(c), m.impl, m.method == CvodeMethod::Bdf ? "bdf" : "adams",
             m.jacobian == CvodeJacobian::DifferenceQuotient ? "dq" : "ad", rtols[r], best[k][r]);
      }
    }
  }
  try {
    slosh::write_file_atomically(out_path, out.str());
  } catch (const std::exception& e) {
    std::cerr << "work_precision: " << e.what() << "\n";
    return 1;
  }
  std::printf("wrote %s\n", out_path.c_str());
  return 0;
}
