// SPDX-License-Identifier: MIT
// Version of the slosh library. Must match project(slosh VERSION ...) in the top-level
// CMakeLists.txt; the test slosh_version_test (tests/consumer/version_test.cpp) checks it.
#pragma once

#define SLOSH_VERSION_MAJOR 0
#define SLOSH_VERSION_MINOR 1
#define SLOSH_VERSION_PATCH 0

#define SLOSH_VERSION_STRING "0.1.0"

/// Single comparable number: MAJOR * 10000 + MINOR * 100 + PATCH.
#define SLOSH_VERSION \
  (SLOSH_VERSION_MAJOR * 10000 + SLOSH_VERSION_MINOR * 100 + SLOSH_VERSION_PATCH)

namespace slosh {

inline constexpr int version_major = SLOSH_VERSION_MAJOR;
inline constexpr int version_minor = SLOSH_VERSION_MINOR;
inline constexpr int version_patch = SLOSH_VERSION_PATCH;
inline constexpr const char* version_string = SLOSH_VERSION_STRING;

}  // namespace slosh
