// SPDX-License-Identifier: MIT
// write_file_atomically(): complete or absent, no temporary left behind on a failed write or
// when the program is killed while writing (remove_temporaries_on_signals).
#include <sys/resource.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <set>
#include <stdexcept>
#include <string>
#include <thread>

#include <gtest/gtest.h>

#include "slosh/core/files.hpp"

namespace slosh {
namespace {

namespace fs = std::filesystem;

fs::path scratch(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / "slosh_files_test";
  fs::create_directories(dir);
  fs::remove(dir / name);
  fs::remove(dir / (name + ".tmp"));
  return dir / name;
}

std::string read(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

TEST(Files, WritesCompletelyAndLeavesNoTemporary) {
  const fs::path p = scratch("complete.csv");
  write_file_atomically(p, "a,b\n1,2\n");
  EXPECT_EQ(read(p), "a,b\n1,2\n");
  write_file_atomically(p, "replaced\n");  // an existing file is replaced whole
  EXPECT_EQ(read(p), "replaced\n");
  EXPECT_FALSE(fs::exists(p.string() + ".tmp"));
}

TEST(Files, AFailedWriteThrowsAndLeavesNothing) {
  const fs::path p = fs::temp_directory_path() / "slosh_no_such_dir" / "x.csv";
  try {
    write_file_atomically(p, "data");
    ADD_FAILURE() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("cannot write " + p.string() + ": "), std::string::npos)
        << e.what();
  }
  EXPECT_FALSE(fs::exists(p));
  EXPECT_FALSE(fs::exists(p.string() + ".tmp"));
  // A rename that fails (a non-empty directory in the way) removes the temporary too.
  const fs::path blocked = scratch("blocked");
  fs::create_directories(blocked / "child");  // rename(file, non-empty directory) fails
  EXPECT_THROW(write_file_atomically(blocked, "data"), std::runtime_error);
  EXPECT_FALSE(fs::exists(blocked.string() + ".tmp"));
  fs::remove_all(blocked);
}

// Killed while the temporary exists: the handler removes it and the process exits with
// 128 + signal.
TEST(FilesDeathTest, SigtermRemovesThePendingTemporary) {
  const fs::path p = scratch("killed.csv");
  const std::string tmp = p.string() + ".tmp";
  EXPECT_EXIT(
      {
        remove_temporaries_on_signals();
        std::ofstream(tmp) << "partial";
        detail::pending_temporary().store(tmp.c_str());  // as write_file_atomically does
        std::raise(SIGTERM);
      },
      testing::ExitedWithCode(128 + SIGTERM), "");
  EXPECT_FALSE(fs::exists(tmp));
  EXPECT_FALSE(fs::exists(p));
}

/// The entries of `dir` (recursively, hidden ones included) as "name" or "name/".
std::set<std::string> listing(const fs::path& dir) {
  std::set<std::string> out;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    out.insert(fs::relative(e.path(), dir).string() + (e.is_directory() ? "/" : ""));
  return out;
}

fs::path fresh_dir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / "slosh_files_test" / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

// A committed set replaces every owned file of the previous one (a stale trajectory and plot
// included), moves the new ones in, and leaves foreign files and no temporary (issue #26).
TEST(OutputSet, ReplacesTheOwnedFilesAndNothingElse) {
  const fs::path dir = fresh_dir("replace");
  {
    OutputSet set(dir, "prog", {"runs.csv", "plot_*.png", "traj/run_*.csv"});
    set.write("runs.csv", "old\n");
    set.write("plot_a.png", "a");
    set.write("plot_b.png", "b");
    set.write("traj/run_1.csv", "1");
    set.write("traj/run_2.csv", "2");
    set.commit();
  }
  std::ofstream(dir / "notes.txt") << "mine";
  std::ofstream(dir / "plot_a.png.bak") << "mine too";
  {
    OutputSet set(dir, "prog", {"runs.csv", "plot_*.png", "traj/run_*.csv"});
    set.write("runs.csv", "new\n");
    set.write("plot_a.png", "A");
    set.commit();
  }
  EXPECT_EQ(listing(dir),
            (std::set<std::string>{"notes.txt", "plot_a.png", "plot_a.png.bak", "runs.csv"}));
  EXPECT_EQ(read(dir / "runs.csv"), "new\n");
  EXPECT_EQ(read(dir / "plot_a.png"), "A");
  fs::remove_all(dir);
}

// A set that is not committed (a write failed: disk full, here a file size limit) leaves the
// previous set byte for byte and no temporary; a folder it created is removed again.
TEST(OutputSetDeathTest, AFailedWriteLeavesThePreviousSet) {
  const fs::path dir = fresh_dir("failed");
  {
    OutputSet set(dir, "prog", {"a.csv", "b.csv"});
    set.write("a.csv", "old a");
    set.write("b.csv", "old b");
    set.commit();
  }
  EXPECT_EXIT(
      {
        std::signal(SIGXFSZ, SIG_IGN);
        rlimit rl;
        rl.rlim_cur = rl.rlim_max = 1000;
        setrlimit(RLIMIT_FSIZE, &rl);
        try {
          OutputSet set(dir, "prog", {"a.csv", "b.csv"});
          set.write("a.csv", "new a");                 // fits
          set.write("b.csv", std::string(5000, 'b'));  // does not
          set.commit();
        } catch (const std::runtime_error& e) {
          // The message names the file where it was meant to be.
          std::_Exit(
              std::string(e.what()).find("cannot write " + (dir / "b.csv").string()) == 0 ? 3 : 4);
        }
        std::_Exit(0);
      },
      testing::ExitedWithCode(3), "");
  EXPECT_EQ(listing(dir), (std::set<std::string>{"a.csv", "b.csv"}));
  EXPECT_EQ(read(dir / "a.csv"), "old a");
  EXPECT_EQ(read(dir / "b.csv"), "old b");
  {
    OutputSet never(dir / "new", "prog", {"a.csv"});
    never.write("a.csv", "x");
  }
  EXPECT_FALSE(fs::exists(dir / "new"));
  fs::remove_all(dir);
}

// SIGTERM while a set is staged and a child runs: the child's process group is ended and
// waited for, the staging folder removed, the exit status 128 + SIGTERM; the previous set stays.
TEST(OutputSetDeathTest, ASignalEndsTheChildAndRemovesTheStaging) {
  const fs::path dir = fresh_dir("signal");
  {
    OutputSet set(dir, "prog", {"a.csv"});
    set.write("a.csv", "old");
    set.commit();
  }
  const fs::path pid_file = dir.parent_path() / "signal_child.pid";
  fs::remove(pid_file);
  EXPECT_EXIT(
      {
        remove_temporaries_on_signals();
        OutputSet set(dir, "prog", {"a.csv"});
        set.write("a.csv", "new");
        std::thread([] {
          std::this_thread::sleep_for(std::chrono::milliseconds(500));
          ::kill(::getpid(), SIGTERM);
        }).detach();
        (void)run_child_process(
            {"sh", "-c", "echo $$ > '" + pid_file.string() + "'; exec sleep 30"});
        std::_Exit(0);
      },
      testing::ExitedWithCode(128 + SIGTERM), "");
  EXPECT_EQ(listing(dir), (std::set<std::string>{"a.csv"}));
  EXPECT_EQ(read(dir / "a.csv"), "old");
  std::ifstream in(pid_file);
  pid_t child = 0;
  ASSERT_TRUE(in >> child);
  EXPECT_NE(::kill(child, 0), 0) << "the child " << child << " outlived the program";
  fs::remove(pid_file);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace slosh
