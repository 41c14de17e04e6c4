// SPDX-License-Identifier: MIT
// Shell quoting for the examples that run gnuplot through std::system.
#pragma once

#include <string>

namespace slosh::examples {

/// Single-quotes `s` for a POSIX shell ('\'' stands for ').
inline std::string shell_quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) {
    if (c == '\'') {
      q += "'\\''";
    } else {
      q += c;
    }
  }
  return q + "'";
}

}  // namespace slosh::examples
