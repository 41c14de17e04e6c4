// SPDX-License-Identifier: MIT
// Whether this test program is built with AddressSanitizer (the asan and asan-gcc presets):
// long physics integrations then run shorter. The sanitizer stage looks for memory errors and
// undefined behaviour, which a few thousand steps exercise as well as a hundred thousand; the
// release build runs them at full length and checks the physics there.
#pragma once

namespace slosh::test {

#if defined(__SANITIZE_ADDRESS__)  // GCC
inline constexpr bool kSanitized = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)  // clang
inline constexpr bool kSanitized = true;
#else
inline constexpr bool kSanitized = false;
#endif
#else
inline constexpr bool kSanitized = false;
#endif

/// `steps`, or a twentieth of it (at least 1000) under a sanitizer.
inline constexpr long sanitized_steps(long steps) {
  return kSanitized ? (steps / 20 > 1000 ? steps / 20 : 1000) : steps;
}

}  // namespace slosh::test
