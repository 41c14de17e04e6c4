// SPDX-License-Identifier: MIT
// Counts every heap allocation (the global operator new, std::vector and std::string included,
// which support/no_alloc.hpp's Eigen guard does not see) while slosh::test::g_counting is set.
// It replaces the global operator new and delete: include it in exactly one translation unit of
// a test program.
#pragma once

#include <atomic>
#include <cstdlib>
#include <new>

// (GCC warns that the replaced operator delete frees what its inlined operator new took from
// malloc: it does.)
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
#endif

namespace slosh::test {
inline std::atomic<bool> g_counting{false};  ///< count while set
inline std::atomic<long> g_allocations{0};   ///< operator new calls counted
}  // namespace slosh::test

void* operator new(std::size_t n) {
  if (slosh::test::g_counting.load()) ++slosh::test::g_allocations;
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
