// SPDX-License-Identifier: MIT
// The command-line checks of the example programs (CLI11 validators) and their default output
// directory, in a header of their own so that a program need not include the reproduction
// helpers (common.hpp) to use them.
#pragma once

#include <cmath>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <limits>
#include <sstream>
#include <string>

#include <CLI/CLI.hpp>

namespace slosh::examples {

inline constexpr double kInf = std::numeric_limits<double>::infinity();

/// Default output directory: $SLOSH_RESULTS_DIR, else "results".
inline std::string default_out_dir() {
  const char* env = std::getenv("SLOSH_RESULTS_DIR");
  return (env != nullptr && *env != '\0') ? std::string(env) : std::string("results");
}

/// A program's default output directory: default_out_dir() / name.
inline std::string results_subdir(const std::string& name) {
  return (std::filesystem::path(default_out_dir()) / name).string();
}

/// CLI11 check: a finite number > 0 (lo_open) or >= 0, and <= hi.
inline CLI::Validator finite_number(double lo, double hi, bool lo_open,
                                    bool hi_may_be_inf = false) {
  std::ostringstream desc;
  desc << "NUMBER " << (lo_open ? "> " : ">= ") << lo;
  if (hi < kInf) desc << " and <= " << hi;
  return CLI::Validator(
      [=](std::string& s) -> std::string {
        double v = 0.0;
        try {
          std::size_t pos = 0;
          v = std::stod(s, &pos);
          if (pos != s.size()) return "'" + s + "' is not a number";
        } catch (const std::exception&) {
          return "'" + s + "' is not a number";
        }
        if (std::isnan(v)) return "'" + s + "' is not a number";
        if (std::isinf(v) && !(hi_may_be_inf && v > 0)) return "value " + s + " must be finite";
        std::ostringstream bound;
        if (lo_open ? !(v > lo) : !(v >= lo)) {
          bound << "value " << s << (lo_open ? " must be > " : " must be >= ") << lo;
          return bound.str();
        }
        if (v > hi) {
          bound << "value " << s << " must be <= " << hi;
          return bound.str();
        }
        return {};
      },
      desc.str());
}

}  // namespace slosh::examples
