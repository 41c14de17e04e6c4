// SPDX-License-Identifier: MIT
// Sample statistics of campaign results: mean, standard deviation, percentiles, extremes, and
// Spearman's rank correlation for the sensitivity ranking.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <numeric>
#include <span>
#include <vector>

namespace slosh::campaign {

/// The percentiles every summary reports: 1, 5, 50, 95 and 99.
inline constexpr double kPercentiles[] = {1.0, 5.0, 50.0, 95.0, 99.0};

/// Statistics of the finite values of a sample (NaN entries, e.g. a settling time never reached,
/// are counted in `missing` and left out).
struct SampleStatistics {
  std::size_t count = 0;    ///< finite values
  std::size_t missing = 0;  ///< NaN or infinite values left out
  double mean = std::numeric_limits<double>::quiet_NaN();
  double sd = std::numeric_limits<double>::quiet_NaN();  ///< sample standard deviation (n - 1)
  double min = std::numeric_limits<double>::quiet_NaN();
  double max = std::numeric_limits<double>::quiet_NaN();
  double percentiles[std::size(kPercentiles)] = {};  ///< at kPercentiles; NaN when count = 0
};

/// The p-th percentile (0 <= p <= 100) of sorted finite values, by linear interpolation between
/// order statistics (Hyndman and Fan's definition 7, the default of R and NumPy).
[[nodiscard]] inline double percentile_sorted(std::span<const double> sorted, double p) {
  if (sorted.empty()) return std::numeric_limits<double>::quiet_NaN();
  const double h = (static_cast<double>(sorted.size()) - 1.0) * p / 100.0;
  const auto lo = static_cast<std::size_t>(std::floor(h));
  const std::size_t hi = std::min(lo + 1, sorted.size() - 1);
  return sorted[lo] + (h - static_cast<double>(lo)) * (sorted[hi] - sorted[lo]);
}

/// Statistics of `values` (any order).
[[nodiscard]] inline SampleStatistics sample_statistics(std::span<const double> values) {
  SampleStatistics s;
  std::vector<double> v;
  v.reserve(values.size());
  for (double x : values) {
    if (std::isfinite(x))
      v.push_back(x);
    else
      ++s.missing;
  }
  s.count = v.size();
  for (double& p : s.percentiles) p = std::numeric_limits<double>::quiet_NaN();
  if (v.empty()) return s;
  std::sort(v.begin(), v.end());
  s.min = v.front();
  s.max = v.back();
  // Two passes (mean, then squared deviations): no cancellation for large means.
  double sum = 0.0;
  for (double x : v) sum += x;
  s.mean = sum / static_cast<double>(v.size());
  if (v.size() > 1) {
    double ss = 0.0;
    for (double x : v) ss += (x - s.mean) * (x - s.mean);
    s.sd = std::sqrt(ss / static_cast<double>(v.size() - 1));
  }
  for (std::size_t i = 0; i < std::size(kPercentiles); ++i)
    s.percentiles[i] = percentile_sorted(v, kPercentiles[i]);
  return s;
}

/// Ranks 1..n of `v` with ties given their average rank.
[[nodiscard]] inline std::vector<double> ranks(std::span<const double> v) {
  std::vector<std::size_t> order(v.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return v[a] < v[b]; });
  std::vector<double> r(v.size());
  for (std::size_t i = 0; i < order.size();) {
    std::size_t j = i;
    while (j + 1 < order.size() && v[order[j + 1]] == v[order[i]]) ++j;
    const double avg = 0.5 * static_cast<double>(i + j) + 1.0;
    for (std::size_t k = i; k <= j; ++k) r[order[k]] = avg;
    i = j + 1;
  }
  return r;
}

/// Spearman's rank correlation of the pairs (x_i, y_i) where both are finite: the Pearson
/// correlation of their ranks, in [-1, 1]. NaN with fewer than 3 pairs or when either side is
/// constant.
[[nodiscard]] inline double rank_correlation(std::span<const double> x, std::span<const double> y) {
  std::vector<double> a, b;
  for (std::size_t i = 0; i < std::min(x.size(), y.size()); ++i)
    if (std::isfinite(x[i]) && std::isfinite(y[i])) {
      a.push_back(x[i]);
      b.push_back(y[i]);
    }
  if (a.size() < 3) return std::numeric_limits<double>::quiet_NaN();
  const std::vector<double> ra = ranks(a), rb = ranks(b);
  const double mean = 0.5 * (static_cast<double>(a.size()) + 1.0);
  double sab = 0.0, saa = 0.0, sbb = 0.0;
  for (std::size_t i = 0; i < ra.size(); ++i) {
    sab += (ra[i] - mean) * (rb[i] - mean);
    saa += (ra[i] - mean) * (ra[i] - mean);
    sbb += (rb[i] - mean) * (rb[i] - mean);
  }
  if (saa == 0.0 || sbb == 0.0) return std::numeric_limits<double>::quiet_NaN();
  return sab / std::sqrt(saa * sbb);
}

}  // namespace slosh::campaign
