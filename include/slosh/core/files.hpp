// SPDX-License-Identifier: MIT
// Output files that are complete or absent: write to a temporary, rename; output sets (the files
// of one run of a program) that are complete or absent and never mixed with an older run's; and
// no temporary left behind when the program is interrupted (signals.hpp).
#pragma once

#include <fnmatch.h>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <system_error>

#include <unistd.h>

#include <utility>
#include <vector>

#include "slosh/core/signals.hpp"

namespace slosh {

/// Installs the library's signal handler (install_signal_handlers(), slosh/core/signals.hpp):
/// on SIGINT, SIGTERM, SIGHUP or SIGXFSZ the temporary file write_file_atomically() is writing,
/// the staging folders of the OutputSet objects alive and the child processes of
/// run_child_process() are cleaned up, and the process exits with status 128 + signal. The
/// library's example programs call it at the start of main(); call it in yours if you want
/// the same. Replaces any handler installed before for these signals.
inline void remove_temporaries_on_signals() { install_signal_handlers(); }

/// The whole text of the file `path`, read as bytes. Throws std::invalid_argument
/// "<path>: cannot read the <what> (no such file)" (or "(not a readable file)", e.g. a
/// directory), or "<path>: read error" when reading fails midway.
inline std::string read_text_file(const std::filesystem::path& path, std::string_view what) {
  const std::string source = path.string();
  std::ifstream in(path, std::ios::binary);
  if (!in || std::filesystem::is_directory(path))
    throw std::invalid_argument(
        source + ": cannot read the " + std::string(what) + " (" +
        (std::filesystem::exists(path) ? "not a readable file" : "no such file") + ")");
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw std::invalid_argument(source + ": read error");
  return text.str();
}

/// Writes `text` to `path` through the temporary `path.tmp` in the same directory, renamed at
/// the end: the file is then either complete or absent. A failed write (disk full, no such
/// directory, no permission) removes the temporary and throws std::runtime_error naming the
/// file and the reason; an interrupted program leaves no temporary when
/// remove_temporaries_on_signals() was called.
inline void write_file_atomically(const std::filesystem::path& path, std::string_view text) {
  const std::string tmp = path.string() + ".tmp";
  struct Pending {  // the signal handler sees the temporary only while it exists
    explicit Pending(const std::string& p) { detail::pending_temporary().store(p.c_str()); }
    ~Pending() { detail::pending_temporary().store(nullptr); }
    Pending(const Pending&) = delete;
    Pending& operator=(const Pending&) = delete;
  } pending(tmp);
  auto fail = [&](const std::string& what) {
    std::error_code ec;
    std::filesystem::remove(tmp, ec);
    throw std::runtime_error(what);
  };
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out)
      fail(std::string("cannot write ")
               .append(path.string())
               .append(": ")
               .append(std::strerror(errno)));
    out.write(text.data(), static_cast<std::streamsize>(text.size()));
    out.flush();
    if (!out) {
      const int err = errno;
      out.close();
      fail(std::string("cannot write ")
               .append(path.string())
               .append(": ")
               .append(err != 0 ? std::strerror(err) : "write failed (disk full?)"));
    }
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    fail(std::string("cannot rename ")
             .append(tmp)
             .append(" to ")
             .append(path.string())
             .append(": ")
             .append(ec.message()));
  }
}

/// The files one run of a program writes into an output folder, switched in all at once
/// (issue #26). The new files are written into a staging folder inside the output folder
/// (`<dir>/.<tag>.tmp-<pid>`, same filesystem); commit() then removes the files of the previous
/// run that the program owns (the names or patterns `owned`, e.g. `"runs.csv"`,
/// `"trajectories/run_*.csv"`, `"bode_*.png"`: fnmatch(3) patterns of a file name, optionally
/// after one folder) and moves the new ones into place. So the output folder holds either the
/// complete previous set or the complete new one, never a mix, and nothing of an older run
/// stays beside the new results; files that match no owned pattern are left alone.
///
/// A failed write (disk full, `ulimit -f`) throws; the destructor of a set that was not
/// committed removes the staging folder, leaving the previous set untouched. The staging folder
/// is registered with the signal handler (install_signal_handlers()), which removes it, so a
/// signal leaves the previous set and no temporary. commit() is a handful of renames inside one
/// folder; a signal that arrives meanwhile is handled after it, and a rename that fails puts
/// the previous files back. Staging folders left by a process that was killed with SIGKILL are
/// removed by the next set of the same tag.
class OutputSet {
 public:
  /// `dir`: the output folder, created when missing (and removed again when the set is not
  /// committed and it is still empty). `tag`: names the temporaries, usually the program.
  /// @throws std::runtime_error when the folder cannot be created.
  OutputSet(std::filesystem::path dir, std::string tag, std::vector<std::string> owned)
      : dir_(std::move(dir)), tag_(std::move(tag)), owned_(std::move(owned)) {
    namespace fs = std::filesystem;
    std::error_code ec;
    if (dir_.empty()) dir_ = ".";
    if (!fs::exists(dir_, ec)) {
      fs::create_directories(dir_, ec);
      if (ec) throw std::runtime_error("cannot create " + dir_.string() + ": " + ec.message());
      created_dir_ = true;
    }
    remove_stale_temporaries();
    const std::string pid = std::to_string(::getpid());
    staging_.reset((dir_ / ("." + tag_ + ".tmp-" + pid)).string());
    trash_.reset((dir_ / ("." + tag_ + ".old-" + pid)).string());
    fs::remove_all(staging_.path(), ec);
    fs::create_directory(staging_.path(), ec);
    if (ec) {
      if (created_dir_) fs::remove(dir_, ec);
      throw std::runtime_error("cannot create " + staging_.path() + ": " + ec.message());
    }
  }
  ~OutputSet() {
    std::error_code ec;
    std::filesystem::remove_all(staging_.path(), ec);
    std::filesystem::remove_all(trash_.path(), ec);
    if (!committed_ && created_dir_) std::filesystem::remove(dir_, ec);  // only when empty
  }
  OutputSet(const OutputSet&) = delete;
  OutputSet& operator=(const OutputSet&) = delete;

  /// The output folder.
  [[nodiscard]] const std::filesystem::path& dir() const { return dir_; }
  /// The staging folder: write the new files there (or use write()).
  [[nodiscard]] std::filesystem::path staging() const { return staging_.path(); }
  /// `relative` inside the staging folder.
  [[nodiscard]] std::filesystem::path path(const std::filesystem::path& relative) const {
    return staging() / relative;
  }
  /// Writes `text` to `relative` in the staging folder (creating its folders).
  /// @throws std::runtime_error naming the file (its final path) and the reason.
  void write(const std::filesystem::path& relative, std::string_view text) const {
    std::error_code ec;
    if (relative.has_parent_path())
      std::filesystem::create_directories(path(relative.parent_path()), ec);
    try {
      write_file_atomically(path(relative), text);
    } catch (const std::runtime_error& e) {
      std::string what = e.what();  // name the file where it is meant to be, not the staging
      const std::string staged = staging().string() + "/";
      for (std::size_t at; (at = what.find(staged)) != std::string::npos;)
        what.replace(at, staged.size(), dir_.string() + "/");
      throw std::runtime_error(what);
    }
  }

  /// Removes the previous run's owned files and moves the staged ones into place.
  /// @throws std::runtime_error naming what could not be moved (the previous files are then
  ///         put back).
  void commit() {
    namespace fs = std::filesystem;
    detail::SignalRegistry& reg = detail::signal_registry();
    reg.defer.fetch_add(1);
    std::vector<std::pair<fs::path, fs::path>> moved_old, moved_new;  // (from, to)
    std::string error;
    std::error_code ec;
    fs::create_directory(trash_.path(), ec);
    // 1. The previous run's files (owned, not staged) go to the trash folder.
    int k = 0;
    for (const fs::path& old : owned_files()) {
      const fs::path to = fs::path(trash_.path()) / std::to_string(k++);
      fs::rename(old, to, ec);
      if (ec) {
        error = "cannot move " + old.string() + " away: " + ec.message();
        break;
      }
      moved_old.emplace_back(old, to);
    }
    // 2. The new ones into place.
    if (error.empty()) {
      std::vector<fs::path> staged;
      for (auto it = fs::recursive_directory_iterator(staging_.path(), ec);
           !ec && it != fs::recursive_directory_iterator(); it.increment(ec))
        if (!it->is_directory(ec)) staged.push_back(it->path());
      for (const fs::path& from : staged) {
        const fs::path to = dir_ / fs::relative(from, staging_.path(), ec);
        fs::create_directories(to.parent_path(), ec);
        fs::rename(from, to, ec);
        if (ec) {
          error = "cannot move " + to.string() + " into place: " + ec.message();
          break;
        }
        moved_new.emplace_back(from, to);
      }
    }
    if (!error.empty()) {  // back as it was
      for (const auto& [from, to] : moved_new) fs::rename(to, from, ec);
      for (const auto& [from, to] : moved_old) fs::rename(to, from, ec);
    }
    fs::remove_all(trash_.path(), ec);
    remove_empty_owned_folders();
    if (error.empty()) committed_ = true;
    const int pending = reg.defer.fetch_sub(1) == 1 ? reg.deferred.exchange(0) : 0;
    if (pending != 0) std::raise(pending);
    if (!error.empty()) throw std::runtime_error(error);
  }

  /// The files of the output folder an owned pattern matches (the previous run's): regular
  /// files and links, not folders, not hidden entries.
  [[nodiscard]] std::vector<std::filesystem::path> owned_files() const {
    namespace fs = std::filesystem;
    std::vector<fs::path> out;
    for (const std::string& pattern : owned_) {
      const fs::path p(pattern);
      const fs::path folder = dir_ / p.parent_path();
      const std::string name = p.filename().string();
      std::error_code ec;
      for (auto it = fs::directory_iterator(folder, ec); !ec && it != fs::directory_iterator();
           it.increment(ec)) {
        const std::string f = it->path().filename().string();
        if (f.starts_with(".")) continue;    // the temporaries (and hidden files) are not results
        if (it->is_directory(ec)) continue;  // a program owns files, never a folder of yours
        if (::fnmatch(name.c_str(), f.c_str(), FNM_PERIOD) == 0 &&
            std::find(out.begin(), out.end(), it->path()) == out.end())
          out.push_back(it->path());
      }
    }
    return out;
  }

 private:
  /// `.<tag>.tmp-<pid>` and `.<tag>.old-<pid>` of processes that no longer exist.
  void remove_stale_temporaries() const {
    namespace fs = std::filesystem;
    std::error_code ec;
    for (auto it = fs::directory_iterator(dir_, ec); !ec && it != fs::directory_iterator();
         it.increment(ec)) {
      const std::string f = it->path().filename().string();
      for (const char* kind : {".tmp-", ".old-"}) {
        const std::string prefix = "." + tag_ + kind;
        if (!f.starts_with(prefix)) continue;
        const std::string digits = f.substr(prefix.size());
        if (digits.empty() ||
            !std::all_of(digits.begin(), digits.end(), [](char c) { return c >= '0' && c <= '9'; }))
          continue;
        const long pid = std::stol(digits);
        if (::kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH) {
          std::error_code e2;
          fs::remove_all(it->path(), e2);
        }
      }
    }
  }
  /// An owned folder (`trajectories/` of `trajectories/run_*.csv`) left empty is removed.
  void remove_empty_owned_folders() const {
    for (const std::string& pattern : owned_) {
      const std::filesystem::path parent = std::filesystem::path(pattern).parent_path();
      std::error_code ec;
      if (!parent.empty() && std::filesystem::is_empty(dir_ / parent, ec) && !ec)
        std::filesystem::remove(dir_ / parent, ec);
    }
  }

  std::filesystem::path dir_;
  std::string tag_;
  std::vector<std::string> owned_;
  TemporaryPath staging_;
  TemporaryPath trash_;
  bool created_dir_ = false;
  bool committed_ = false;
};

}  // namespace slosh
