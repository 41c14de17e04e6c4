// SPDX-License-Identifier: MIT
// Counter-based random numbers for campaigns: Philox4x32-10 (Salmon, Moraes, Dror and Shaw,
// "Parallel random numbers: as easy as 1, 2, 3", SC 2011). A draw is a pure function of
// (seed, run index, parameter name), so a campaign's results do not depend on how its runs are
// split over threads or processes, and any subset of runs can be repeated alone.
#pragma once

#include <array>
#include <cstdint>
#include <string_view>

namespace slosh::campaign {

/// Philox4x32 with 10 rounds: a bijection of the 128-bit counter under a 64-bit key.
/// Reproduces the known-answer vectors of Random123's kat_vectors (tests/campaign).
[[nodiscard]] constexpr std::array<std::uint32_t, 4> philox4x32(std::array<std::uint32_t, 4> ctr,
                                                                std::array<std::uint32_t, 2> key) {
  constexpr std::uint32_t kM0 = 0xD2511F53u, kM1 = 0xCD9E8D57u;  // round multipliers
  constexpr std::uint32_t kW0 = 0x9E3779B9u, kW1 = 0xBB67AE85u;  // Weyl key increments
  for (int round = 0; round < 10; ++round) {
    if (round > 0) {
      key[0] += kW0;
      key[1] += kW1;
    }
    const std::uint64_t p0 = static_cast<std::uint64_t>(kM0) * ctr[0];
    const std::uint64_t p1 = static_cast<std::uint64_t>(kM1) * ctr[2];
    const auto hi0 = static_cast<std::uint32_t>(p0 >> 32), lo0 = static_cast<std::uint32_t>(p0);
    const auto hi1 = static_cast<std::uint32_t>(p1 >> 32), lo1 = static_cast<std::uint32_t>(p1);
    ctr = {hi1 ^ ctr[1] ^ key[0], lo1, hi0 ^ ctr[3] ^ key[1], lo0};
  }
  return ctr;
}

/// 64-bit FNV-1a hash of a parameter name: the name, not its position in a specification,
/// selects its random stream, so adding or reordering dispersions leaves the others' draws as
/// they were.
[[nodiscard]] constexpr std::uint64_t name_hash(std::string_view name) {
  std::uint64_t h = 0xcbf29ce484222325ull;
  for (const char c : name) {
    h ^= static_cast<unsigned char>(c);
    h *= 0x100000001b3ull;
  }
  return h;
}

/// The double in (0, 1) of 52 random bits: (bits + 1/2) / 2^52 for the top 52 bits, exact (every
/// value below 2^53 is representable), from 2^-53 to 1 - 2^-53: never 0 or 1, which the inverse
/// distribution functions need. (53 bits plus 1/2 would round the largest to 1.)
[[nodiscard]] constexpr double unit_interval(std::uint64_t bits) {
  return (static_cast<double>(bits >> 12) + 0.5) * 0x1.0p-52;
}

/// The uniform number in (0, 1) of (seed, run, stream): unit_interval() of Philox's first two
/// output words.
[[nodiscard]] constexpr double uniform01(std::uint64_t seed, std::uint64_t run,
                                         std::uint64_t stream) {
  const auto out =
      philox4x32({static_cast<std::uint32_t>(run), static_cast<std::uint32_t>(run >> 32),
                  static_cast<std::uint32_t>(stream), static_cast<std::uint32_t>(stream >> 32)},
                 {static_cast<std::uint32_t>(seed), static_cast<std::uint32_t>(seed >> 32)});
  return unit_interval((static_cast<std::uint64_t>(out[0]) << 32) | out[1]);
}

}  // namespace slosh::campaign
