// SPDX-License-Identifier: MIT
// The no-allocation guard of the hot-path tests: Eigen's run-time heap-allocation check made
// fatal in every build type, and an RAII guard that forbids Eigen heap allocations in a scope.
//
// With EIGEN_RUNTIME_NO_MALLOC, every Eigen heap allocation calls
// eigen_assert(is_malloc_allowed()). The tests build in Release (NDEBUG), where Eigen's own
// eigen_assert is a no-op, so this header routes eigen_assert to an exception,
// slosh::test::EigenAssertion (a std::logic_error). Thrown inside a CVODE problem callback it is
// caught by the library's trampoline and surfaces as an IntegrationError. Both macros must be
// seen before any Eigen header: include this header FIRST in the translation unit (it refuses
// to compile otherwise). Note that every other eigen_assert (e.g. Eigen's size checks) then
// throws too, in Release as in Debug.
//
// Scope: this checks Eigen's allocations (dynamic-size matrices and vectors, temporaries of
// decompositions), which is what the library's "allocation-free for fixed N" promises are
// about; it does not count std::vector or other global operator new calls.
#pragma once

#if defined(EIGEN_CORE_H)
#error "support/no_alloc.hpp must be included before any Eigen or slosh header"
#else

#include <stdexcept>

namespace slosh::test {

/// Thrown by eigen_assert in translation units that include support/no_alloc.hpp, in particular
/// on an Eigen heap allocation inside a NoEigenAlloc scope.
struct EigenAssertion : std::logic_error {
  using std::logic_error::logic_error;
};

}  // namespace slosh::test

#define EIGEN_RUNTIME_NO_MALLOC
#define eigen_assert(x)                                                           \
  do {                                                                            \
    if (!(x)) throw ::slosh::test::EigenAssertion("Eigen assertion failed: " #x); \
  } while (false)

#include <Eigen/Core>

namespace slosh::test {

/// Forbids Eigen heap allocations for its lifetime: any Eigen allocation in the scope throws
/// EigenAssertion. The previous setting is restored on destruction, also while unwinding, so
/// guards nest. Not thread-safe (Eigen keeps one process-wide flag).
class NoEigenAlloc {
 public:
  NoEigenAlloc() : previous_(Eigen::internal::is_malloc_allowed()) {
    Eigen::internal::set_is_malloc_allowed(false);
  }
  NoEigenAlloc(const NoEigenAlloc&) = delete;
  NoEigenAlloc& operator=(const NoEigenAlloc&) = delete;
  ~NoEigenAlloc() { Eigen::internal::set_is_malloc_allowed(previous_); }

 private:
  bool previous_;
};

}  // namespace slosh::test

#endif  // !defined(EIGEN_CORE_H)
