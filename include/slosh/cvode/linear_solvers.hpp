// SPDX-License-Identifier: MIT
// The dense linear solvers of CVODE's Newton iteration (the choice, CvodeLinearSolver, is in
// cvode/options.hpp): a SUNDIALS 6.4 direct linear solver backed by Eigen's partial-pivoting LU
// for small dense systems (the slosh models have 4 + 2N states), and SUNDIALS' own dense solver.
#pragma once

#include <cmath>

#include <Eigen/Core>
#include <Eigen/LU>

#include "slosh/cvode/options.hpp"
#include "slosh/cvode/sundials.hpp"
#include "slosh/ode/problem.hpp"

namespace slosh::detail {

/// Content of the Eigen LU linear solver. K is the compile-time dimension (Eigen::Dynamic when
/// the size is known only at run time). The factorization object is created with its final size
/// at construction, so setup() and solve() do not allocate for fixed K, and for dynamic K they
/// reuse the storage made at construction.
template <int K>
struct EigenLuContent {
  using Matrix = Eigen::Matrix<double, K, K>;
  using Vector = Eigen::Matrix<double, K, 1>;

  explicit EigenLuContent(Eigen::Index size) : n(size), lu(size), work(size) {}

  Eigen::Index n;
  Eigen::PartialPivLU<Matrix> lu;
  Vector work;  ///< Solution buffer (the right-hand side and solution vectors may alias).
  sunindextype last_flag = SUNLS_SUCCESS;
  bool factored = false;  ///< a setup() has succeeded since the last failed one
};

template <int K>
EigenLuContent<K>* eigen_lu_content(SUNLinearSolver s) noexcept {
  return static_cast<EigenLuContent<K>*>(s->content);
}

/// Records and returns a failure code.
template <int K>
int eigen_lu_fail(EigenLuContent<K>* c, int code) noexcept {
  c->last_flag = code;
  c->factored = false;
  return code;
}

template <int K>
int eigen_lu_setup(SUNLinearSolver s, SUNMatrix A) noexcept {
  auto* c = eigen_lu_content<K>(s);
  c->factored = false;
  if (A == nullptr || SUNMatGetID(A) != SUNMATRIX_DENSE ||
      SUNDenseMatrix_Rows(A) != static_cast<sunindextype>(c->n) ||
      SUNDenseMatrix_Columns(A) != static_cast<sunindextype>(c->n)) {
    return eigen_lu_fail(c, SUNLS_ILL_INPUT);
  }
  try {  // nothing below throws in normal use; a throwing eigen_assert must not escape noexcept
    // SUNDIALS dense matrices are column-major and contiguous, like Eigen's default storage.
    const Eigen::Map<const Eigen::Matrix<double, K, K>> a(SUNDenseMatrix_Data(A), c->n, c->n);
    c->lu.compute(a);
  } catch (...) {
    return eigen_lu_fail(c, SUNLS_PACKAGE_FAIL_UNREC);
  }
  // Like SUNLinSol_Dense: a zero (or non-finite) pivot is a recoverable failure, reported with
  // the 1-based column, so that CVODE retries with a smaller step.
  const auto diag = c->lu.matrixLU().diagonal();
  for (Eigen::Index j = 0; j < c->n; ++j) {
    if (!(std::abs(diag(j)) > 0.0) || !std::isfinite(diag(j))) {
      c->last_flag = static_cast<sunindextype>(j + 1);
      return SUNLS_LUFACT_FAIL;
    }
  }
  c->last_flag = SUNLS_SUCCESS;
  c->factored = true;
  return SUNLS_SUCCESS;
}

template <int K>
int eigen_lu_solve(SUNLinearSolver s, SUNMatrix /*A*/, N_Vector x, N_Vector b,
                   sunrealtype /*tol*/) noexcept {
  auto* c = eigen_lu_content<K>(s);
  if (!c->factored) return eigen_lu_fail(c, SUNLS_ILL_INPUT);  // no successful setup()
  double* const bp = N_VGetArrayPointer(b);
  double* const xp = N_VGetArrayPointer(x);
  if (bp == nullptr || xp == nullptr) return eigen_lu_fail(c, SUNLS_MEM_NULL);
  if (N_VGetLength(b) != static_cast<sunindextype>(c->n) ||
      N_VGetLength(x) != static_cast<sunindextype>(c->n)) {
    return eigen_lu_fail(c, SUNLS_ILL_INPUT);
  }
  try {
    const Eigen::Map<const Eigen::Matrix<double, K, 1>> rhs(bp, c->n);
    Eigen::Map<Eigen::Matrix<double, K, 1>> sol(xp, c->n);
    c->work.noalias() = c->lu.solve(rhs);
    sol = c->work;
  } catch (...) {
    return eigen_lu_fail(c, SUNLS_PACKAGE_FAIL_UNREC);
  }
  c->last_flag = SUNLS_SUCCESS;
  return SUNLS_SUCCESS;
}

template <int K>
int eigen_lu_free(SUNLinearSolver s) noexcept {
  if (s == nullptr) return SUNLS_SUCCESS;
  delete eigen_lu_content<K>(s);
  s->content = nullptr;
  SUNLinSolFreeEmpty(s);
  return SUNLS_SUCCESS;
}

/// Creates the Eigen LU direct linear solver for n x n dense systems (the SUNMatrix given to
/// CVodeSetLinearSolver must be a SUNDenseMatrix of that size). K is n at compile time, or
/// Eigen::Dynamic. Returns nullptr when out of memory. Free it with SUNLinSolFree.
template <int K>
SUNLinearSolver make_eigen_lu_solver(Eigen::Index n, SUNContext ctx) noexcept {
  static_assert(K == Eigen::Dynamic || K > 0, "K must be positive or Eigen::Dynamic");
  if (n <= 0 || (K != Eigen::Dynamic && n != K)) return nullptr;
  SUNLinearSolver s = SUNLinSolNewEmpty(ctx);
  if (s == nullptr) return nullptr;
  try {
    s->content = new EigenLuContent<K>(n);  // for dynamic K, Eigen's allocations may throw
  } catch (...) {
    SUNLinSolFreeEmpty(s);
    return nullptr;
  }
  s->ops->gettype = [](SUNLinearSolver) noexcept { return SUNLINEARSOLVER_DIRECT; };
  s->ops->getid = [](SUNLinearSolver) noexcept { return SUNLINEARSOLVER_CUSTOM; };
  s->ops->initialize = [](SUNLinearSolver ls) noexcept {
    eigen_lu_content<K>(ls)->last_flag = SUNLS_SUCCESS;
    return SUNLS_SUCCESS;
  };
  s->ops->setup = &eigen_lu_setup<K>;
  s->ops->solve = &eigen_lu_solve<K>;
  s->ops->lastflag = [](SUNLinearSolver ls) noexcept { return eigen_lu_content<K>(ls)->last_flag; };
  s->ops->space = [](SUNLinearSolver ls, long* lenrw, long* leniw) noexcept {
    const long size = static_cast<long>(eigen_lu_content<K>(ls)->n);
    *lenrw = size * size + size;  // LU factors and the solution buffer
    *leniw = 2 * size;            // permutation and transpositions
    return SUNLS_SUCCESS;
  };
  s->ops->free = &eigen_lu_free<K>;
  return s;
}

/// Creates the linear solver `choice` for the n x n dense matrix `A` (a SUNDenseMatrix) and the
/// state vector `y` of a problem of type P: SUNLinSol_Dense, or the Eigen LU, fixed-size when
/// P declares a kFixedSize equal to n (fixed_problem_size), else dynamic. Returns nullptr when
/// out of memory. Free it with SUNLinSolFree.
template <class P>
SUNLinearSolver make_linear_solver(CvodeLinearSolver choice, Eigen::Index n, N_Vector y,
                                   SUNMatrix A, SUNContext ctx) noexcept {
  if (choice == CvodeLinearSolver::SundialsDense) return SUNLinSol_Dense(y, A, ctx);
  constexpr int k = fixed_problem_size<P>();
  if constexpr (k != Eigen::Dynamic) {  // a size() other than kFixedSize: dynamic LU
    if (k == n) return make_eigen_lu_solver<k>(n, ctx);
  }
  return make_eigen_lu_solver<Eigen::Dynamic>(n, ctx);
}

}  // namespace slosh::detail
