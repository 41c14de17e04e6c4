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

  EigenLuContent(Eigen::Index size, Eigen::Index total_size)
      : n(size), total(total_size), lu(size), work(size) {}

  Eigen::Index n;                  ///< the state block factored by the LU
  Eigen::Index total;              ///< n plus the carried quadratures (rows solved by substitution)
  const double* matrix = nullptr;  ///< the matrix of the last setup (its passenger rows)
  bool coupled = false;   ///< some passenger row has off-diagonal entries (else x_i = b_i / a_ii)
  Eigen::Index rows = 0;  ///< rows of the last setup's matrix: total, or n (identity passengers)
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
  // The matrix is total x total, or n x n when the carried rows are the identity's.
  const sunindextype rows = A != nullptr ? SUNDenseMatrix_Rows(A) : 0;
  if (A == nullptr || SUNMatGetID(A) != SUNMATRIX_DENSE ||
      (rows != static_cast<sunindextype>(c->total) && rows != static_cast<sunindextype>(c->n)) ||
      SUNDenseMatrix_Columns(A) != rows) {
    return eigen_lu_fail(c, SUNLS_ILL_INPUT);
  }
  c->rows = static_cast<Eigen::Index>(rows);
  try {  // nothing below throws in normal use; a throwing eigen_assert must not escape noexcept
    // SUNDIALS dense matrices are column-major and contiguous, like Eigen's default storage;
    // the state block is the leading n x n one (outer stride total).
    const Eigen::Map<const Eigen::Matrix<double, K, K>, 0, Eigen::OuterStride<>> a(
        SUNDenseMatrix_Data(A), c->n, c->n, Eigen::OuterStride<>(c->rows));
    c->lu.compute(a);
    c->matrix = SUNDenseMatrix_Data(A);
    c->coupled = false;
    for (Eigen::Index i = c->n; i < c->rows; ++i)
      for (Eigen::Index j = 0; j < i; ++j)
        c->coupled = c->coupled || c->matrix[j * c->rows + i] != 0.0;
  } catch (...) {
    return eigen_lu_fail(c, SUNLS_PACKAGE_FAIL_UNREC);
  }
  // Like SUNLinSol_Dense: a zero (or non-finite) pivot is a recoverable failure, reported with
  // the 1-based column, so that CVODE retries with a smaller step.
  const auto diag = c->lu.matrixLU().diagonal();
  for (Eigen::Index j = 0; j < c->rows; ++j) {
    const double d = j < c->n ? diag(j) : c->matrix[j * c->rows + j];
    if (!(std::abs(d) > 0.0) || !std::isfinite(d)) {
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
  if (N_VGetLength(b) != static_cast<sunindextype>(c->total) ||
      N_VGetLength(x) != static_cast<sunindextype>(c->total)) {
    return eigen_lu_fail(c, SUNLS_ILL_INPUT);
  }
  try {
    const Eigen::Map<const Eigen::Matrix<double, K, 1>> rhs(bp, c->n);
    Eigen::Map<Eigen::Matrix<double, K, 1>> sol(xp, c->n);
    c->work.noalias() = c->lu.solve(rhs);
    sol = c->work;
    // Carried quadratures: the state does not depend on them, so the matrix is block lower
    // triangular and their rows follow by forward substitution.
    // (With an n x n matrix their rows are the identity's: x_i = b_i, already in place when x
    // and b alias.)
    const Eigen::Index rows = c->rows;
    for (Eigen::Index i = c->n; i < c->total; ++i) {
      if (rows == c->n) {
        xp[i] = bp[i];
        continue;
      }
      double r = bp[i];
      if (c->coupled)
        for (Eigen::Index j = 0; j < i; ++j) r -= c->matrix[j * rows + i] * xp[j];
      xp[i] = r / c->matrix[i * rows + i];
    }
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

/// Creates the Eigen LU direct linear solver for total x total dense systems (the SUNMatrix
/// given to CVodeSetLinearSolver must be a SUNDenseMatrix of that size) whose leading n x n
/// block is factored by the LU and whose last total - n rows (carried quadratures, on which
/// nothing depends: the upper right block is zero) are solved by forward substitution. K is n
/// at compile time, or Eigen::Dynamic. Returns nullptr when out of memory. Free it with
/// SUNLinSolFree.
template <int K>
SUNLinearSolver make_eigen_lu_solver(Eigen::Index n, SUNContext ctx,
                                     Eigen::Index total = -1) noexcept {
  static_assert(K == Eigen::Dynamic || K > 0, "K must be positive or Eigen::Dynamic");
  if (total < 0) total = n;
  if (n <= 0 || total < n || (K != Eigen::Dynamic && n != K)) return nullptr;
  SUNLinearSolver s = SUNLinSolNewEmpty(ctx);
  if (s == nullptr) return nullptr;
  try {
    s->content = new EigenLuContent<K>(n, total);  // dynamic K: Eigen's allocations may throw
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
    const long size = static_cast<long>(eigen_lu_content<K>(ls)->total);
    *lenrw = size * size + size;  // LU factors and the solution buffer
    *leniw = 2 * size;            // permutation and transpositions
    return SUNLS_SUCCESS;
  };
  s->ops->free = &eigen_lu_free<K>;
  return s;
}

/// Creates the linear solver `choice` for the total x total dense matrix `A` (a
/// SUNDenseMatrix; total = n plus the carried quadratures) and the vector `y` of a problem of
/// type P with n states: SUNLinSol_Dense (the whole matrix), or the Eigen LU, fixed-size when
/// P declares a kFixedSize equal to n (fixed_problem_size), else dynamic. Returns nullptr when
/// out of memory. Free it with SUNLinSolFree.
template <class P>
SUNLinearSolver make_linear_solver(CvodeLinearSolver choice, Eigen::Index n, Eigen::Index total,
                                   N_Vector y, SUNMatrix A, SUNContext ctx) noexcept {
  if (choice == CvodeLinearSolver::SundialsDense) {
    // SUNLinSol_Dense accepts only NVECTOR_SERIAL-like vectors at creation (it reads their ID
    // and length, keeps nothing) and then uses N_VGetArrayPointer and N_VScale, which slosh's
    // vector has: it is created with a serial vector of the same length.
    if (N_VGetVectorID(y) == SUNDIALS_NVEC_SERIAL) return SUNLinSol_Dense(y, A, ctx);
    N_Vector like = N_VNewEmpty_Serial(N_VGetLength(y), ctx);
    if (like == nullptr) return nullptr;
    SUNLinearSolver s = SUNLinSol_Dense(like, A, ctx);
    N_VDestroy(like);
    return s;
  }
  constexpr int k = fixed_problem_size<P>();
  if constexpr (k != Eigen::Dynamic) {  // a size() other than kFixedSize: dynamic LU
    if (k == n) return make_eigen_lu_solver<k>(n, ctx, total);
  }
  return make_eigen_lu_solver<Eigen::Dynamic>(n, ctx, total);
}

}  // namespace slosh::detail
