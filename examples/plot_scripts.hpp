// SPDX-License-Identifier: MIT
// Where a program finds its gnuplot scripts: installed (`cmake --install` puts the programs in
// <prefix>/bin and their scripts in <prefix>/share/slosh/plots), or in the source tree the
// program was built from (a build-tree program). Linux: the program's own path is
// /proc/self/exe.
#pragma once

#include <filesystem>
#include <string>
#include <system_error>

namespace slosh::examples {

/// The gnuplot script `name`: <dir of this program>/../share/slosh/plots/<name> when it exists
/// (an installed program), else <source_dir>/<name> (the examples/plots directory of the source
/// tree, compiled in).
inline std::filesystem::path plot_script(const std::string& name, const std::string& source_dir) {
  std::error_code ec;
  const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const std::filesystem::path installed =
        self.parent_path().parent_path() / "share" / "slosh" / "plots" / name;
    if (std::filesystem::exists(installed, ec)) return installed;
  }
  return std::filesystem::path(source_dir) / name;
}

}  // namespace slosh::examples
