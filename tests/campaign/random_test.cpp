// SPDX-License-Identifier: MIT
// The campaign's draws over the whole 64-bit range of the seed, the run index and the stream
// (the parameter-name hash): every bit of each reaches Philox, and full 64-bit inputs give the
// known answers of an independent implementation, tests/reference/
// make_campaign_random_reference.py (Philox4x32-10 from Salmon et al., SC 2011, plus the
// mapping of docs/campaigns.md section 3; provenance in tests/reference/README.md). Every seed
// of the other campaign tests is below 2^32, so a dropped high word would pass them all.
#include <gtest/gtest.h>

#include <array>
#include <cstdint>
#include <string>
#include <string_view>

#include "slosh/campaign/dispersion.hpp"
#include "slosh/campaign/random.hpp"

namespace {

using namespace slosh::campaign;

constexpr std::uint64_t kHigh = std::uint64_t{1} << 32;

// Inputs that differ only in their high 32-bit word give different draws: seed, run and
// stream, for a few low words (a dropped or truncated high word makes each pair equal).
TEST(CampaignRandom64, HighWordOfSeedRunAndStreamChangesTheDraw) {
  for (const std::uint64_t low : {std::uint64_t{0}, std::uint64_t{7}, std::uint64_t{0xffffffff}}) {
    for (const std::uint64_t high : {kHigh, std::uint64_t{0xabcdef01} * kHigh}) {
      const std::uint64_t stream = name_hash("body.F");
      EXPECT_NE(uniform01(low, 3, stream), uniform01(low + high, 3, stream))
          << "seed " << low << " vs " << low + high;
      EXPECT_NE(uniform01(11, low, stream), uniform01(11, low + high, stream))
          << "run " << low << " vs " << low + high;
      EXPECT_NE(uniform01(11, 3, low), uniform01(11, 3, low + high))
          << "stream " << low << " vs " << low + high;
    }
  }
}

// Known answers from tests/reference/make_campaign_random_reference.py (the lines it
// prints): u = uniform01(seed, run, name_hash(name)), exact (hexadecimal literals).
struct KnownDraw {
  std::uint64_t seed, run;
  std::string_view name;
  double u;
};
constexpr KnownDraw kKnown[] = {
    {0xfedcba9876543210ull, 0x0000000000000000ull, "body.F",
     0x1.0ac4ee8929a14p-3},  // 0.13025843006217086
    {0xfedcba9876543210ull, 0x0000000100000007ull, "pendulums[0].b",
     0x1.d55bdf2733bbfp-1},  // 0.9167165503839597
    {0x0000000100000007ull, 0x0000000000000003ull, "body.F",
     0x1.e458983cd83fdp-1},  // 0.945988423755011
    {0x0000000000000007ull, 0x0000000000000003ull, "body.F",
     0x1.8c41d2b0db298p-4},  // 0.09674246121512409
    {0xffffffffffffffffull, 0xffffffffffffffffull, "modes[1].zeta",
     0x1.e1756d28582c3p-1},  // 0.9403490173100056
};

TEST(CampaignRandom64, FullWidthSeedsMatchTheIndependentReference) {
  for (const KnownDraw& k : kKnown) {
    EXPECT_EQ(uniform01(k.seed, k.run, name_hash(k.name)), k.u)
        << std::hex << "seed 0x" << k.seed << ", run 0x" << k.run << ", name " << k.name;
  }
  // The raw Philox words of the first case (printed by the script as "philox words").
  EXPECT_EQ(philox4x32({0, 0, 0xa3aa8e65, 0x87780ec9}, {0x76543210, 0xfedcba98}),
            (std::array<std::uint32_t, 4>{0x21589dd1, 0x253429de, 0x45e16b82, 0xd5dde152}));
}

// The same known answers through a campaign's dispersion (Uniform(0, 1) returns u itself), so
// the seed and the run index reach the generator unchanged on the path the runner uses.
TEST(CampaignRandom64, DispersionDrawsUseTheFullSeedAndRun) {
  for (const KnownDraw& k : kKnown) {
    DispersionSpec spec;
    spec.add(std::string(k.name), Distribution::uniform(0.0, 1.0));
    EXPECT_EQ(spec.draw(0, k.seed, k.run), k.u)
        << std::hex << "seed 0x" << k.seed << ", run 0x" << k.run << ", name " << k.name;
  }
}

}  // namespace
