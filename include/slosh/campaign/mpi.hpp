// SPDX-License-Identifier: MIT
// Campaigns over MPI ranks (CMake component slosh::mpi): the run indices are dealt round-robin
// to the ranks, each rank flies its share on its own threads, and the records are gathered to
// the root, where the result equals that of run_campaign() in one process.
#pragma once

/// @file
/// Optional: needs an MPI implementation (Debian: apt-get install libopenmpi-dev openmpi-bin)
/// and the CMake target `slosh::mpi` (find_package(slosh COMPONENTS mpi)). Only the C API of
/// MPI is used; the deprecated C++ bindings are skipped.

#ifndef OMPI_SKIP_MPICXX
#define OMPI_SKIP_MPICXX 1
#endif
#ifndef MPICH_SKIP_MPICXX
#define MPICH_SKIP_MPICXX 1
#endif
#include <mpi.h>

#include <algorithm>
#include <chrono>
#include <climits>
#include <cstdint>
#include <cstdlib>
#include <exception>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "slosh/campaign/campaign.hpp"
#include "slosh/campaign/random.hpp"
#include "slosh/core/errors.hpp"

namespace slosh::campaign::mpi {

/// True when this process was started by an MPI launcher: Open MPI's mpirun
/// (OMPI_COMM_WORLD_SIZE), a PMI or PMIx launcher such as MPICH's Hydra or srun --mpi=pmix
/// (PMI_SIZE, PMI_RANK, PMIX_RANK). Slurm's own variables are not used: an sbatch script sets
/// them without any MPI launcher; under Slurm, start the program with `srun --mpi=pmix` (or
/// pmi2), which sets PMIX_RANK (PMI_RANK). A program uses it to decide whether to start an MPI
/// Session. Call it before the Session: Open MPI's MPI_Init sets these variables in a singleton
/// too.
[[nodiscard]] inline bool launched_by_mpi() {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMI_RANK", "PMIX_RANK"})
    if (std::getenv(v)) return true;
  return false;
}

namespace detail {

/// Throws std::runtime_error naming the MPI call and MPI's error string when rc is not
/// MPI_SUCCESS (reached only when the communicator's error handler returns, e.g.
/// MPI_ERRORS_RETURN; the default handler aborts the job).
inline void check(int rc, const char* call) {
  if (rc == MPI_SUCCESS) return;
  char text[MPI_MAX_ERROR_STRING];
  int len = 0;
  if (MPI_Error_string(rc, text, &len) != MPI_SUCCESS) len = 0;
  throw std::runtime_error(std::string(call) + " failed: " + std::string(text, len));
}

}  // namespace detail

/// MPI for the lifetime of the object: MPI_Init_thread with MPI_THREAD_FUNNELED (the campaign's
/// worker threads never call MPI; only the thread that made the Session does) and
/// MPI_Finalize. When MPI was already initialized, the Session only reads rank and size and
/// leaves MPI running when it is destroyed. Not copyable, not movable; make one, in main().
class Session {
 public:
  /// Initializes MPI without the command line.
  Session() : Session(nullptr, nullptr) {}
  /// Initializes MPI with the command line (MPI may remove its own arguments).
  Session(int& argc, char**& argv) : Session(&argc, &argv) {}
  Session(const Session&) = delete;
  Session& operator=(const Session&) = delete;
  ~Session() {
    int finalized = 0;
    if (owner_ && MPI_Finalized(&finalized) == MPI_SUCCESS && !finalized) MPI_Finalize();
  }

  /// This process's rank in MPI_COMM_WORLD.
  [[nodiscard]] int rank() const { return rank_; }
  /// Number of processes in MPI_COMM_WORLD.
  [[nodiscard]] int size() const { return size_; }
  /// MPI_COMM_WORLD.
  [[nodiscard]] MPI_Comm comm() const { return MPI_COMM_WORLD; }
  /// The thread support MPI provides (>= MPI_THREAD_FUNNELED).
  [[nodiscard]] int thread_level() const { return provided_; }
  /// True when this Session initialized MPI (and finalizes it).
  [[nodiscard]] bool owner() const { return owner_; }
  /// Ends every process of the job with `code` (MPI_Abort): for an error seen by one rank only,
  /// which would otherwise leave the others waiting in a collective.
  [[noreturn]] void abort(int code) const {
    MPI_Abort(MPI_COMM_WORLD, code);
    std::abort();
  }

 private:
  Session(int* argc, char*** argv) {
    int initialized = 0, finalized = 0;
    detail::check(MPI_Initialized(&initialized), "MPI_Initialized");
    detail::check(MPI_Finalized(&finalized), "MPI_Finalized");
    if (finalized) throw std::runtime_error("slosh::campaign::mpi::Session: MPI was finalized");
    if (initialized) {
      detail::check(MPI_Query_thread(&provided_), "MPI_Query_thread");
    } else {
      detail::check(MPI_Init_thread(argc, argv, MPI_THREAD_FUNNELED, &provided_),
                    "MPI_Init_thread");
      owner_ = true;
    }
    if (provided_ < MPI_THREAD_FUNNELED) {
      if (owner_) MPI_Finalize();
      throw std::runtime_error(
          "slosh::campaign::mpi::Session: the MPI library provides thread level " +
          std::to_string(provided_) + " < MPI_THREAD_FUNNELED (" +
          std::to_string(MPI_THREAD_FUNNELED) + "); campaigns run threads beside MPI");
    }
    detail::check(MPI_Comm_rank(MPI_COMM_WORLD, &rank_), "MPI_Comm_rank");
    detail::check(MPI_Comm_size(MPI_COMM_WORLD, &size_), "MPI_Comm_size");
  }

  bool owner_ = false;
  int provided_ = MPI_THREAD_SINGLE;
  int rank_ = 0, size_ = 1;
};

namespace detail {

/// A hash of what every rank must agree on: scenario, parameters, dispersions, seed, indices,
/// envelope settings (not the threads, which may differ).
inline std::uint64_t campaign_fingerprint(const Scenario& s, const DispersionSpec& spec,
                                          const CampaignOptions& o,
                                          const std::vector<std::uint64_t>& indices) {
  std::string text = s.name + '\n';
  const auto num = [&](double v) { (text += slosh::detail::format_value(v)) += ' '; };
  for (const Parameter& p : s.parameters) {
    (text += p.name) += ' ';
    num(p.nominal);
  }
  text += '\n';
  for (const Dispersion& d : spec.items())
    ((text += d.parameter) += d.distribution.describe()) += '\n';
  (text += std::to_string(o.seed)) += o.envelopes ? " e\n" : " -\n";
  for (double t : s.envelope_times) num(t);
  for (std::uint64_t k : indices) (text += std::to_string(k)) += ',';
  return name_hash(text);
}

/// Makes every rank throw when any rank caught an exception in a step that all ranks take
/// together: the lowest failing rank's message is broadcast, and every rank throws
/// std::invalid_argument (`invalid`) or std::runtime_error with it. Collective.
inline void agree_on_failure(MPI_Comm comm, const std::string& error, bool failed, bool invalid,
                             int rank, int size) {
  int mine = failed ? rank : size, first = size;
  check(MPI_Allreduce(&mine, &first, 1, MPI_INT, MPI_MIN, comm), "MPI_Allreduce");
  if (first == size) return;
  int kind = invalid ? 1 : 0;
  check(MPI_Bcast(&kind, 1, MPI_INT, first, comm), "MPI_Bcast");
  std::string msg = rank == first ? error : std::string();
  std::uint64_t n = msg.size();
  check(MPI_Bcast(&n, 1, MPI_UINT64_T, first, comm), "MPI_Bcast");
  msg.resize(static_cast<std::size_t>(std::min<std::uint64_t>(n, INT_MAX)));
  check(MPI_Bcast(msg.data(), static_cast<int>(msg.size()), MPI_CHAR, first, comm), "MPI_Bcast");
  if (rank != first && !kind) msg = "rank " + std::to_string(first) + ": " + msg;
  if (kind) throw std::invalid_argument(msg);
  throw std::runtime_error(msg);
}

/// mpi::run_campaign() with at most `max_message_bytes` bytes per rank and gather round (the
/// tests use a small value to exercise the rounds that campaigns of more than 2 GiB need).
inline CampaignResult run_campaign(MPI_Comm comm, const Scenario& s, const DispersionSpec& spec,
                                   const CampaignOptions& o, int root,
                                   std::size_t max_message_bytes) {
  int rank = 0, size = 1;
  check(MPI_Comm_rank(comm, &rank), "MPI_Comm_rank");
  check(MPI_Comm_size(comm, &size), "MPI_Comm_size");

  // 1. Validation, identical on every rank, before anything is run.
  std::string error;
  std::vector<std::uint64_t> indices;
  try {
    if (root < 0 || root >= size)
      throw_invalid("root", root,
                    "must be a rank of the communicator, in [0, " + std::to_string(size) + ")");
    campaign::validate_campaign(s, spec, o);
    indices = campaign::campaign_indices(o);
  } catch (const std::invalid_argument& e) {
    error = e.what();
  }
  agree_on_failure(comm, error, !error.empty(), true, rank, size);
  const std::uint64_t fp = campaign_fingerprint(s, spec, o, indices);
  std::uint64_t fp_min = 0, fp_max = 0;
  check(MPI_Allreduce(&fp, &fp_min, 1, MPI_UINT64_T, MPI_MIN, comm), "MPI_Allreduce");
  check(MPI_Allreduce(&fp, &fp_max, 1, MPI_UINT64_T, MPI_MAX, comm), "MPI_Allreduce");
  if (fp_min != fp_max)
    throw std::invalid_argument(
        "slosh::campaign::mpi::run_campaign: the ranks were given different campaigns (the "
        "scenario, its parameters, the dispersions, the seed, the runs or indices, or the "
        "envelope settings differ)");

  // 2. This rank's share: positions rank, rank + size, ... of the index list.
  CampaignOptions local = o;
  local.indices.clear();
  for (std::size_t i = static_cast<std::size_t>(rank); i < indices.size();
       i += static_cast<std::size_t>(size))
    local.indices.push_back(indices[i]);
  if (rank != root) local.progress = nullptr;
  CampaignResult mine;
  std::string bytes;
  error.clear();
  try {
    if (!local.indices.empty()) {
      mine = campaign::run_campaign(s, spec, local);
    } else {  // more ranks than runs: nothing to fly here
      mine.scenario = s.name;
      mine.verdicts_checked = static_cast<bool>(s.check);
      mine.seed = o.seed;
      for (const Dispersion& d : spec.items()) {
        mine.dispersed.push_back(d.parameter);
        mine.dispersions.push_back(d.distribution.describe());
      }
      mine.envelope_times = o.envelopes ? s.envelope_times : std::vector<double>{};
      mine.threads = 0;
    }
    mine.processes = size;
    if (rank != root)
      for (const RunRecord& r : mine.records) serialize(r, bytes);
  } catch (const std::exception& e) {
    error = e.what();
  } catch (...) {
    error = "unknown exception";
  }
  agree_on_failure(comm, error, !error.empty(), false, rank, size);

  // 3. Sizes, flags and times to the root; the records' bytes in rounds of at most
  // `chunk` bytes per rank, so that every count and displacement fits an int.
  const std::int64_t meta[4] = {static_cast<std::int64_t>(bytes.size()),
                                static_cast<std::int64_t>(mine.records.size()),
                                mine.partial ? 1 : 0, mine.threads};
  std::vector<std::int64_t> metas(rank == root ? 4 * static_cast<std::size_t>(size) : 0);
  check(MPI_Gather(meta, 4, MPI_INT64_T, metas.data(), 4, MPI_INT64_T, root, comm), "MPI_Gather");
  double wall = mine.wall_s, wall_max = 0.0;
  check(MPI_Reduce(&wall, &wall_max, 1, MPI_DOUBLE, MPI_MAX, root, comm), "MPI_Reduce");
  std::uint64_t longest = bytes.size(), longest_all = 0;
  check(MPI_Allreduce(&longest, &longest_all, 1, MPI_UINT64_T, MPI_MAX, comm), "MPI_Allreduce");
  const std::size_t chunk = std::max<std::size_t>(
      1, std::min<std::size_t>(max_message_bytes, static_cast<std::size_t>(INT_MAX / size)));
  const std::uint64_t rounds = (longest_all + chunk - 1) / chunk;
  std::vector<std::string> received(rank == root ? static_cast<std::size_t>(size) : 0);
  if (rank == root)
    for (int r = 0; r < size; ++r)
      received[static_cast<std::size_t>(r)].reserve(
          static_cast<std::size_t>(metas[4 * static_cast<std::size_t>(r)]));
  std::vector<int> counts(received.size()), displs(received.size());
  std::string buffer;
  for (std::uint64_t round = 0; round < rounds; ++round) {
    const auto piece = [&](std::uint64_t total) {
      const std::uint64_t begin = round * chunk;
      return begin >= total ? 0 : static_cast<int>(std::min<std::uint64_t>(chunk, total - begin));
    };
    const int send = piece(bytes.size());
    if (rank == root) {
      int offset = 0;
      for (int r = 0; r < size; ++r) {
        counts[static_cast<std::size_t>(r)] =
            piece(static_cast<std::uint64_t>(metas[4 * static_cast<std::size_t>(r)]));
        displs[static_cast<std::size_t>(r)] = offset;
        offset += counts[static_cast<std::size_t>(r)];
      }
      buffer.resize(static_cast<std::size_t>(offset));
    }
    const char* from = send > 0 ? bytes.data() + round * chunk : bytes.data();
    check(MPI_Gatherv(from, send, MPI_CHAR, buffer.data(), counts.data(), displs.data(), MPI_CHAR,
                      root, comm),
          "MPI_Gatherv");
    if (rank == root)
      for (int r = 0; r < size; ++r)
        received[static_cast<std::size_t>(r)].append(
            buffer, static_cast<std::size_t>(displs[static_cast<std::size_t>(r)]),
            static_cast<std::size_t>(counts[static_cast<std::size_t>(r)]));
  }

  // 4. Other ranks: their own share, records sent and cleared.
  if (rank != root) {
    mine.records.clear();
    return mine;
  }

  // 5. Root: every record, by index, as one process would have them.
  CampaignResult res;
  res.scenario = s.name;
  res.verdicts_checked = static_cast<bool>(s.check);
  res.seed = o.seed;
  res.dispersed = std::move(mine.dispersed);
  res.dispersions = std::move(mine.dispersions);
  res.requested = indices.size();
  res.envelope_times = std::move(mine.envelope_times);
  res.processes = size;
  res.wall_s = wall_max;
  res.threads = 1;
  res.records = std::move(mine.records);
  res.records.reserve(indices.size());
  for (int r = 0; r < size; ++r) {
    const std::int64_t* m = &metas[4 * static_cast<std::size_t>(r)];
    res.partial = res.partial || m[2] != 0;
    res.threads = std::max<int>(res.threads, static_cast<int>(m[3]));
    if (r == root) continue;
    std::string in = std::move(received[static_cast<std::size_t>(r)]);  // freed after this rank
    std::size_t pos = 0;
    for (std::int64_t k = 0; k < m[1]; ++k) res.records.push_back(deserialize(in, pos));
    if (pos != in.size())
      throw std::runtime_error(
          "slosh::campaign::mpi::run_campaign: " + std::to_string(in.size() - pos) +
          " bytes left after the records "
          "of rank " +
          std::to_string(r));
  }
  std::sort(res.records.begin(), res.records.end(),
            [](const RunRecord& a, const RunRecord& b) { return a.index < b.index; });
  res.partial = res.partial || res.records.size() < res.requested;
  return res;
}

}  // namespace detail

/// Runs a campaign on the ranks of `comm`, each with `options.threads` threads, and gathers the
/// records to `root`. Collective: every rank of `comm` calls it with the same scenario,
/// specification and options (the threads may differ), from the thread that initialized MPI.
///
/// The run indices (0 .. runs - 1, or options.indices sorted without repeats) are dealt
/// round-robin: position i of the list goes to rank i % size, which runs its share with
/// campaign::run_campaign(). The records are then sent to the root (serialize(), MPI_Gather of
/// the sizes, MPI_Gatherv of the bytes in rounds of at most 2 GiB in all).
///
/// On the root the result is that of campaign::run_campaign() of the whole list in one process:
/// the same records, by index, and the same scenario, seed, dispersed, dispersions, requested
/// and envelope_times; partial when any rank stopped early (options.stop); processes = the
/// communicator's size, threads = the largest number of threads of a rank, wall_s = the longest
/// time a rank took to fly its share. The other ranks return their own share (requested = its
/// size) with the records cleared after sending them.
///
/// options.progress is called on the root only and reports the root's share (about 1/size of
/// the runs); the other ranks' progress is not reported.
///
/// @throws std::invalid_argument on every rank, before any run, with the message of
///         campaign::run_campaign() (runs <= 0, threads < 0, an unknown parameter, ...), when
///         root is not a rank of `comm`, or when the ranks were given different campaigns.
/// @throws std::runtime_error on every rank when a rank failed to run its share (e.g. out of
///         memory), with that rank's message; on the root for malformed record bytes.
inline CampaignResult run_campaign(MPI_Comm comm, const Scenario& scenario,
                                   const DispersionSpec& spec, const CampaignOptions& options,
                                   int root = 0) {
  return detail::run_campaign(comm, scenario, spec, options, root, std::size_t{1} << 30);
}

}  // namespace slosh::campaign::mpi
