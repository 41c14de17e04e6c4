// SPDX-License-Identifier: MIT
// GoogleTest assertions for Eigen matrices and vectors that print both operands on failure.
//
//   EXPECT_EIGEN_NEAR(a, b, tol)      ASSERT_EIGEN_NEAR(a, b, tol)
//     ABSOLUTE, elementwise: passes iff a and b have the same size and, for every (i, j),
//     a(i, j) == b(i, j) or |a(i, j) - b(i, j)| <= tol, where tol is a scalar or a matrix of
//     per-element tolerances tol(i, j) of the same size (EXPECT_NEAR applied to every element,
//     so a NaN anywhere fails). Use it where a test would loop EXPECT_NEAR over the elements.
//
//   EXPECT_EIGEN_REL_NEAR(a, b, rel)  ASSERT_EIGEN_REL_NEAR(a, b, rel)
//     RELATIVE, normwise: passes iff a and b have the same size and
//     ||a - b||_F <= rel * ||b||_F (Frobenius norms; b is the reference, so a zero b asks for
//     a == b), i.e. EXPECT_LE((a - b).norm(), rel * b.norm()). A NaN anywhere fails.
//
// On failure both print the expressions, both matrices with their sizes, the largest
// elementwise difference |a - b| and its index (with the tolerance there), and for the
// relative form both norms. A size mismatch is a failure, not an Eigen assertion. The operands
// may be any dense Eigen expressions with a real or complex scalar; an argument containing a
// top-level comma (e.g. Eigen::Matrix<double, 2, 2>::Zero()) must be parenthesized.
#pragma once

#include <cmath>
#include <complex>
#include <sstream>
#include <string>
#include <type_traits>

#include <gtest/gtest.h>

#include <Eigen/Core>

namespace slosh::test {

namespace eigen_assertions_detail {

template <class Derived>
using Plain = Eigen::Matrix<typename Derived::Scalar, Eigen::Dynamic, Eigen::Dynamic>;

inline std::string size_str(Eigen::Index rows, Eigen::Index cols) {
  std::ostringstream os;
  os << rows << " x " << cols;
  return os.str();
}

/// "(i)" for a column vector, else "(i, j)".
inline std::string index_str(Eigen::Index i, Eigen::Index j, Eigen::Index cols) {
  std::ostringstream os;
  os << '(' << i;
  if (cols != 1) os << ", " << j;
  os << ')';
  return os.str();
}

template <class M>
std::string matrix_str(const M& m) {
  std::ostringstream os;
  os.precision(12);
  os << m.format(Eigen::IOFormat(12, 0, ", ", "\n", "    [", "]"));
  return os.str();
}

/// Appends "<expr> (r x c) =\n<matrix>" for both operands.
template <class MA, class MB>
void print_operands(::testing::AssertionResult& r, const char* a_expr, const char* b_expr,
                    const MA& a, const MB& b) {
  r << "\n  " << a_expr << " (" << size_str(a.rows(), a.cols()) << ") =\n"
    << matrix_str(a) << "\n  " << b_expr << " (" << size_str(b.rows(), b.cols()) << ") =\n"
    << matrix_str(b);
}

/// Index of the largest |a - b| (NaN counts as largest); (-1, -1) for empty operands.
template <class D>
Plain<D> to_plain(const Eigen::MatrixBase<D>& m) {
  return m;
}

template <class D>
Plain<D> to_plain(const Eigen::ArrayBase<D>& m) {
  return m.matrix();
}

template <class MA, class MB>
void largest_difference(const MA& a, const MB& b, Eigen::Index& bi, Eigen::Index& bj,
                        double& worst) {
  bi = bj = -1;
  worst = -1.0;
  for (Eigen::Index j = 0; j < a.cols(); ++j)
    for (Eigen::Index i = 0; i < a.rows(); ++i) {
      if (std::isnan(worst)) return;  // a NaN difference is the largest there is
      const double d = std::abs(a(i, j) - b(i, j));
      if (std::isnan(d) || d > worst) {
        worst = d;
        bi = i;
        bj = j;
      }
    }
}

template <class Tol>
double tolerance_at(const Tol& tol, Eigen::Index i, Eigen::Index j) {
  if constexpr (std::is_arithmetic_v<Tol>) {
    (void)i;
    (void)j;
    return static_cast<double>(tol);
  } else {
    return static_cast<double>(tol(i, j));
  }
}

}  // namespace eigen_assertions_detail

/// Predicate formatter of EXPECT_EIGEN_NEAR / ASSERT_EIGEN_NEAR (absolute, elementwise; see the
/// file comment). `tol` is a scalar or a dense Eigen matrix of the operands' size.
template <class DA, class DB, class Tol>
::testing::AssertionResult EigenNear(const char* a_expr, const char* b_expr, const char* tol_expr,
                                     const Eigen::DenseBase<DA>& a_in,
                                     const Eigen::DenseBase<DB>& b_in, const Tol& tol_in) {
  namespace d = eigen_assertions_detail;
  const d::Plain<DA> a = d::to_plain(a_in.derived());
  const d::Plain<DB> b = d::to_plain(b_in.derived());
  if (a.rows() != b.rows() || a.cols() != b.cols()) {
    auto r = ::testing::AssertionFailure()
             << "The sizes of " << a_expr << " (" << d::size_str(a.rows(), a.cols()) << ") and "
             << b_expr << " (" << d::size_str(b.rows(), b.cols()) << ") differ";
    d::print_operands(r, a_expr, b_expr, a, b);
    return r;
  }
  if constexpr (!std::is_arithmetic_v<Tol>) {
    if (tol_in.rows() != a.rows() || tol_in.cols() != a.cols()) {
      return ::testing::AssertionFailure()
             << "The tolerance " << tol_expr << " is " << d::size_str(tol_in.rows(), tol_in.cols())
             << ", but " << a_expr << " and " << b_expr << " are "
             << d::size_str(a.rows(), a.cols());
    }
  }
  Eigen::Index failures = 0, fi = -1, fj = -1;
  for (Eigen::Index j = 0; j < a.cols(); ++j)
    for (Eigen::Index i = 0; i < a.rows(); ++i) {
      if (a(i, j) == b(i, j)) continue;
      if (std::abs(a(i, j) - b(i, j)) <= d::tolerance_at(tol_in, i, j)) continue;
      if (failures++ == 0) {
        fi = i;
        fj = j;
      }
    }
  if (failures == 0) return ::testing::AssertionSuccess();
  Eigen::Index bi = 0, bj = 0;
  double worst = 0.0;
  d::largest_difference(a, b, bi, bj, worst);
  auto r = ::testing::AssertionFailure();
  r << "The elementwise difference between " << a_expr << " and " << b_expr << " exceeds "
    << tol_expr << " (absolute) at " << failures << " of " << a.size() << " elements.\n"
    << "  largest |a - b| = " << worst << " at " << d::index_str(bi, bj, a.cols()) << ": " << a_expr
    << " = " << a(bi, bj) << ", " << b_expr << " = " << b(bi, bj) << ", tolerance "
    << d::tolerance_at(tol_in, bi, bj);
  if (fi != bi || fj != bj)
    r << "\n  first failing element " << d::index_str(fi, fj, a.cols())
      << ": |a - b| = " << std::abs(a(fi, fj) - b(fi, fj)) << ", tolerance "
      << d::tolerance_at(tol_in, fi, fj);
  d::print_operands(r, a_expr, b_expr, a, b);
  return r;
}

/// Predicate formatter of EXPECT_EIGEN_REL_NEAR / ASSERT_EIGEN_REL_NEAR (relative, normwise:
/// ||a - b||_F <= rel ||b||_F; see the file comment).
template <class DA, class DB>
::testing::AssertionResult EigenRelNear(const char* a_expr, const char* b_expr,
                                        const char* rel_expr, const Eigen::DenseBase<DA>& a_in,
                                        const Eigen::DenseBase<DB>& b_in, double rel) {
  namespace d = eigen_assertions_detail;
  const d::Plain<DA> a = d::to_plain(a_in.derived());
  const d::Plain<DB> b = d::to_plain(b_in.derived());
  if (a.rows() != b.rows() || a.cols() != b.cols()) {
    auto r = ::testing::AssertionFailure()
             << "The sizes of " << a_expr << " (" << d::size_str(a.rows(), a.cols()) << ") and "
             << b_expr << " (" << d::size_str(b.rows(), b.cols()) << ") differ";
    d::print_operands(r, a_expr, b_expr, a, b);
    return r;
  }
  const double diff = (a - b).norm(), ref = b.norm();
  if (diff <= rel * ref) return ::testing::AssertionSuccess();
  Eigen::Index bi = 0, bj = 0;
  double worst = 0.0;
  d::largest_difference(a, b, bi, bj, worst);
  auto r = ::testing::AssertionFailure();
  r << "||" << a_expr << " - " << b_expr << "||_F = " << diff << " exceeds " << rel_expr << " * ||"
    << b_expr << "||_F = " << rel << " * " << ref << " = " << rel * ref << " (relative error "
    << (ref > 0.0 ? diff / ref : diff) << ")";
  if (bi >= 0)
    r << "\n  largest |a - b| = " << worst << " at " << d::index_str(bi, bj, a.cols()) << ": "
      << a_expr << " = " << a(bi, bj) << ", " << b_expr << " = " << b(bi, bj);
  d::print_operands(r, a_expr, b_expr, a, b);
  return r;
}

/// |a - b| / |b|, or |a - b| when |b| is below `floor` (the scalar relative error of the
/// excitation tests, for real or complex values).
inline double rel_err(std::complex<double> a, std::complex<double> b, double floor = 1e-12) {
  const double dd = std::abs(a - b), s = std::abs(b);
  return s > floor ? dd / s : dd;
}

}  // namespace slosh::test

/// Absolute elementwise closeness of two Eigen objects (tol: scalar or per-element matrix).
#define EXPECT_EIGEN_NEAR(a, b, tol) EXPECT_PRED_FORMAT3(::slosh::test::EigenNear, a, b, tol)
/// Fatal form of EXPECT_EIGEN_NEAR.
#define ASSERT_EIGEN_NEAR(a, b, tol) ASSERT_PRED_FORMAT3(::slosh::test::EigenNear, a, b, tol)
/// Normwise relative closeness ||a - b||_F <= rel ||b||_F of two Eigen objects.
#define EXPECT_EIGEN_REL_NEAR(a, b, rel) EXPECT_PRED_FORMAT3(::slosh::test::EigenRelNear, a, b, rel)
/// Fatal form of EXPECT_EIGEN_REL_NEAR.
#define ASSERT_EIGEN_REL_NEAR(a, b, rel) ASSERT_PRED_FORMAT3(::slosh::test::EigenRelNear, a, b, rel)
