// SPDX-License-Identifier: MIT
// A CLI11 check shared by the command-line programs: an integer option in [lo, hi], written in
// decimal or as 1e5, rewritten as a plain integer for CLI11's conversion.
#pragma once

#include <cmath>
#include <exception>
#include <string>

#include <CLI/CLI.hpp>

namespace slosh::examples {

/// Accepts an integer in [lo, hi] (e.g. "200", "1e5"); refuses anything else with "value <s>
/// <rule>". `shown_lo` is the lower end the description and rule give (an option may accept a
/// smaller value, such as 0 for "the file's").
inline CLI::Validator integer_in_range(long lo, long hi, const std::string& rule, long shown_lo) {
  const std::string range = "[" + std::to_string(shown_lo) + ", " + std::to_string(hi) + "]";
  return CLI::Validator(
      [=](std::string& s) -> std::string {
        double v = 0.0;
        std::size_t pos = 0;
        try {
          v = std::stod(s, &pos);
        } catch (const std::exception&) {
          pos = 0;
        }
        if (pos != s.size() || s.empty() || !std::isfinite(v) || v != std::floor(v) ||
            v < static_cast<double>(lo) || v > static_cast<double>(hi))
          return "value " + s + " must be an integer in " + range + " " + rule;
        s = std::to_string(static_cast<long>(v));
        return {};
      },
      "INTEGER in " + range);
}

}  // namespace slosh::examples
