// SPDX-License-Identifier: MIT
// One signal mechanism for the programs that write output sets (issue #26): on SIGINT, SIGTERM,
// SIGHUP or SIGXFSZ the child processes started with run_child_process() are ended and waited
// for, the registered temporaries (files and folders) are removed, and the process exits with
// status 128 + signal. A program may instead let the first SIGINT/SIGTERM set a stop flag
// (set_interrupt_flag(), what a campaign does to write its finished runs).
#pragma once

#include <fcntl.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>
#if defined(__linux__)
#include <sys/syscall.h>
#endif

#include <atomic>
#include <cerrno>
#include <csignal>
#include <cstdint>
#include <ctime>
#include <iostream>
#include <string>
#include <utility>
#include <vector>

namespace slosh {

namespace detail {

/// Slots of the signal handler's registry (temporaries and children); a program registers a
/// handful at a time (an output set, its staging folder, one gnuplot child).
inline constexpr int kSignalSlots = 32;

/// What the handler of install_signal_handlers() cleans up. Everything is lock-free atomics: the
/// handler only reads them.
struct SignalRegistry {
  std::atomic<const char*> temporaries[kSignalSlots] = {};  ///< files or folders (recursive)
  std::atomic<pid_t> children[kSignalSlots] = {};           ///< process-group leaders
  std::atomic<std::atomic<bool>*> stop{nullptr};            ///< set_interrupt_flag()
  std::atomic<int> defer{0};     ///< > 0: a commit is switching an output set, signals wait
  std::atomic<int> deferred{0};  ///< the signal that arrived during the commit
  std::atomic<bool> installed{false};
};

inline SignalRegistry& signal_registry() {
  static SignalRegistry r;
  return r;
}

/// The temporary file write_file_atomically() is writing, or null (one per process: the last
/// writer to start; a program writing files from several threads at once keeps the others').
inline std::atomic<const char*>& pending_temporary() {
  static std::atomic<const char*> path{nullptr};
  return path;
}

/// The signals the handler takes.
inline constexpr int kHandledSignals[] = {SIGINT, SIGTERM, SIGHUP, SIGXFSZ};

/// Removes `name` (relative to the folder `dirfd`), a file or a folder with everything in it,
/// using only async-signal-safe calls (openat, getdents64, unlinkat: no allocation).
inline void remove_tree_signal_safe(int dirfd, const char* name, int depth) {
  if (::unlinkat(dirfd, name, 0) == 0 || errno == ENOENT) return;
  if (depth > 16) return;
#if defined(__linux__)
  for (int pass = 0; pass < 4; ++pass) {
    const int fd = ::openat(dirfd, name, O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC);
    if (fd < 0) return;
    alignas(8) char buf[4096];
    for (;;) {
      const long n = ::syscall(SYS_getdents64, fd, buf, sizeof buf);
      if (n <= 0) break;
      for (long off = 0; off < n;) {
        // struct linux_dirent64: u64 d_ino, s64 d_off, u16 d_reclen, u8 d_type, char d_name[]
        unsigned short reclen = 0;
        __builtin_memcpy(&reclen, buf + off + 16, sizeof reclen);
        const char* entry = buf + off + 19;
        off += reclen;
        if (entry[0] == '.' && (entry[1] == '\0' || (entry[1] == '.' && entry[2] == '\0')))
          continue;
        remove_tree_signal_safe(fd, entry, depth + 1);
      }
    }
    ::close(fd);
    if (::unlinkat(dirfd, name, AT_REMOVEDIR) == 0 || errno != ENOTEMPTY) return;
  }
#else
  ::unlinkat(dirfd, name, AT_REMOVEDIR);  // only an empty folder without getdents64
#endif
}

/// Ends the registered children (SIGTERM to their process groups, SIGKILL after 2 s) and waits
/// for them, then removes the registered temporaries. Async-signal-safe.
inline void end_children_and_remove_temporaries() {
  SignalRegistry& r = signal_registry();
  for (auto& c : r.children)
    if (const pid_t pid = c.load(); pid > 0) ::kill(-pid, SIGTERM);
  for (auto& c : r.children) {
    const pid_t pid = c.load();
    if (pid <= 0) continue;
    int status = 0;
    bool gone = false;
    for (int k = 0; k < 200 && !gone; ++k) {  // 200 x 10 ms
      const pid_t w = ::waitpid(pid, &status, WNOHANG);
      gone = w == pid || (w < 0 && errno != EINTR);
      if (!gone) {
        const timespec ten_ms{0, 10'000'000};
        ::nanosleep(&ten_ms, nullptr);
      }
    }
    if (!gone) {
      ::kill(-pid, SIGKILL);
      while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
      }
    }
  }
  if (const char* p = pending_temporary().load()) ::unlink(p);
  for (auto& t : r.temporaries)
    if (const char* p = t.load()) remove_tree_signal_safe(AT_FDCWD, p, 0);
}

extern "C" inline void slosh_signal_handler(int sig) {
  SignalRegistry& r = signal_registry();
  const int saved_errno = errno;
  if (r.defer.load() > 0) {  // an output set is being switched: finish it first
    r.deferred.store(sig);
    errno = saved_errno;
    return;
  }
  if (sig == SIGINT || sig == SIGTERM) {
    if (std::atomic<bool>* flag = r.stop.load(); flag != nullptr && !flag->exchange(true)) {
      errno = saved_errno;
      return;  // the first one stops the work; the program writes what is finished
    }
  }
  end_children_and_remove_temporaries();
  ::_exit(128 + sig);
}

/// Blocks the handled signals in the calling thread while it lives (around fork()).
class BlockHandledSignals {
 public:
  BlockHandledSignals() {
    sigset_t set;
    sigemptyset(&set);
    for (const int s : kHandledSignals) sigaddset(&set, s);
    pthread_sigmask(SIG_BLOCK, &set, &old_);
  }
  ~BlockHandledSignals() { pthread_sigmask(SIG_SETMASK, &old_, nullptr); }
  BlockHandledSignals(const BlockHandledSignals&) = delete;
  BlockHandledSignals& operator=(const BlockHandledSignals&) = delete;

 private:
  sigset_t old_;
};

/// A registry slot holding `value` while the object lives (no slot free: not registered, the
/// value is then just not cleaned up by a signal).
template <class T>
class SignalSlot {
 public:
  SignalSlot() = default;
  SignalSlot(std::atomic<T>* slots, T value) { acquire(slots, value); }
  ~SignalSlot() { release(); }
  SignalSlot(const SignalSlot&) = delete;
  SignalSlot& operator=(const SignalSlot&) = delete;
  void acquire(std::atomic<T>* slots, T value) {
    release();
    for (int i = 0; i < kSignalSlots; ++i) {
      T expected{};
      if (slots[i].compare_exchange_strong(expected, value)) {
        slot_ = &slots[i];
        return;
      }
    }
  }
  void release() {
    if (slot_ != nullptr) slot_->store(T{});
    slot_ = nullptr;
  }

 private:
  std::atomic<T>* slot_ = nullptr;
};

}  // namespace detail

/// Installs the library's handler for SIGINT, SIGTERM, SIGHUP and SIGXFSZ (file too large, e.g.
/// under `ulimit -f`): it ends the child processes run_child_process() is running (SIGTERM to
/// their process groups, SIGKILL after 2 s, and waits for them), removes every registered
/// temporary (TemporaryPath, the staging folders of OutputSet, the file write_file_atomically()
/// is writing), then ends the process with exit status 128 + signal (130 for SIGINT, 143 for
/// SIGTERM, 129 for SIGHUP, 153 for SIGXFSZ). A signal that arrives while an OutputSet is being
/// switched into place waits until the switch is done. Replaces any handler installed before
/// for these signals; the example programs call it at the start of main().
inline void install_signal_handlers() {
  struct sigaction sa {};
  sa.sa_handler = detail::slosh_signal_handler;
  sigemptyset(&sa.sa_mask);
  for (const int s : detail::kHandledSignals) sigaddset(&sa.sa_mask, s);
  sa.sa_flags = SA_RESTART;
  for (const int s : detail::kHandledSignals) sigaction(s, &sa, nullptr);
  detail::signal_registry().installed.store(true);
}

/// While `flag` is not null, the first SIGINT or SIGTERM sets `*flag` and the program goes on
/// (to write what it has finished); a second one, or SIGHUP or SIGXFSZ, is handled as
/// install_signal_handlers() says. Null: every signal is. Installs the handlers.
inline void set_interrupt_flag(std::atomic<bool>* flag) {
  detail::signal_registry().stop.store(flag);
  install_signal_handlers();
}

/// A file or folder removed (recursively) by the signal handler while the object lives. The
/// object does not remove it itself.
class TemporaryPath {
 public:
  TemporaryPath() = default;
  explicit TemporaryPath(std::string path) { reset(std::move(path)); }
  /// Registers `path` instead (an empty path: none).
  void reset(std::string path) {
    slot_.release();
    path_ = std::move(path);
    if (!path_.empty()) slot_.acquire(detail::signal_registry().temporaries, path_.c_str());
  }
  [[nodiscard]] const std::string& path() const { return path_; }

 private:
  std::string path_;  // before slot_: its c_str() must exist while registered
  detail::SignalSlot<const char*> slot_;
};

/// Runs `argv` (argv[0] searched on the PATH, no shell) in a process group of its own and
/// waits for it; while it runs, the signal handler (install_signal_handlers()) ends it before
/// the program exits. Returns its exit status, 127 when it cannot be started, -1 when it was
/// ended by a signal or could not be waited for.
inline int run_child_process(const std::vector<std::string>& argv) {
  if (argv.empty()) return 127;
  std::cout.flush();
  std::cerr.flush();
  std::vector<char*> args;
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  pid_t pid = -1;
  detail::SignalSlot<pid_t> slot;
  {
    // Blocked from the fork until the child is registered: a signal in between cannot miss it.
    const detail::BlockHandledSignals blocked;
    pid = ::fork();
    if (pid < 0) return -1;
    if (pid == 0) {
      for (const int s : detail::kHandledSignals) std::signal(s, SIG_DFL);
      ::setpgid(0, 0);
      sigset_t none;
      sigemptyset(&none);
      pthread_sigmask(SIG_SETMASK, &none, nullptr);
      ::execvp(args[0], args.data());
      ::_exit(127);
    }
    ::setpgid(pid, pid);  // also here: whichever of the two runs first
    slot.acquire(detail::signal_registry().children, pid);
  }
  // Wait without reaping, so that the pid cannot be reused while it is registered.
  siginfo_t info{};
  while (::waitid(P_PID, static_cast<id_t>(pid), &info, WEXITED | WNOWAIT) < 0) {
    if (errno != EINTR) break;
  }
  int status = 0;
  {
    const detail::BlockHandledSignals blocked;
    slot.release();
    while (::waitpid(pid, &status, 0) < 0) {
      if (errno != EINTR) return -1;
    }
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

}  // namespace slosh
