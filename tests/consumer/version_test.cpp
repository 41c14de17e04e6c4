// SPDX-License-Identifier: MIT
// include/slosh/version.hpp must agree with project(slosh VERSION ...) in CMakeLists.txt; the
// expected values are passed by tests/consumer/CMakeLists.txt as compile definitions.
#include <gtest/gtest.h>

#include <slosh/version.hpp>
#include <string>

TEST(Version, MacrosMatchCMakeProjectVersion) {
  EXPECT_EQ(SLOSH_VERSION_MAJOR, SLOSH_EXPECTED_VERSION_MAJOR);
  EXPECT_EQ(SLOSH_VERSION_MINOR, SLOSH_EXPECTED_VERSION_MINOR);
  EXPECT_EQ(SLOSH_VERSION_PATCH, SLOSH_EXPECTED_VERSION_PATCH);
  EXPECT_EQ(std::string(SLOSH_VERSION_STRING), std::string(SLOSH_EXPECTED_VERSION_STRING));
}

TEST(Version, NumberAndConstantsAreConsistent) {
  EXPECT_EQ(SLOSH_VERSION,
            SLOSH_VERSION_MAJOR * 10000 + SLOSH_VERSION_MINOR * 100 + SLOSH_VERSION_PATCH);
  EXPECT_EQ(slosh::version_major, SLOSH_VERSION_MAJOR);
  EXPECT_EQ(slosh::version_minor, SLOSH_VERSION_MINOR);
  EXPECT_EQ(slosh::version_patch, SLOSH_VERSION_PATCH);
  EXPECT_EQ(std::string(slosh::version_string), std::to_string(SLOSH_VERSION_MAJOR) + "." +
                                                    std::to_string(SLOSH_VERSION_MINOR) + "." +
                                                    std::to_string(SLOSH_VERSION_PATCH));
}
