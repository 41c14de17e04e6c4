// SPDX-License-Identifier: MIT
// Forward-mode dual numbers with a fixed number of derivative directions: the scalar of the
// closed loop's automatic-differentiation Jacobian for fixed-size plants.
#pragma once

#include <array>
#include <cmath>
#include <cstddef>
#include <limits>

#include <Eigen/Core>

namespace slosh {

/// A forward-mode dual number v + sum_i d_i e_i with N (fixed, > 0) derivative directions:
/// the value and the gradient of a scalar function with respect to N inputs.
///
/// Why not Eigen::AutoDiffScalar: that type keeps every operation as a lazy Eigen expression,
/// so each arithmetic expression in a model instantiates a new nested expression type; the
/// closed loop's Jacobian over a vehicle, its actuator inversion and its policy then costs
/// minutes of compilation per (plant, policy) pair. Dual evaluates every operation at once
/// into its fixed-size array (one small loop the compiler vectorizes), which compiles in a
/// fraction of the time and runs as fast. Its interface is the part of AutoDiffScalar that
/// models and policies use: value(), derivatives(), the arithmetic operators with Dual and
/// double on either side, comparisons on the value, and the elementary functions found by
/// argument-dependent lookup (write `using std::sin; sin(x)` in scalar-generic code).
/// Eigen::NumTraits is specialized, so Eigen matrices of Dual work (including the dense
/// decompositions).
template <int N>
class Dual {
  static_assert(N > 0,
                "slosh::Dual<N>: N is the number of derivative directions and must be a "
                "positive compile-time constant (dynamic sizes use Eigen::AutoDiffScalar)");

 public:
  /// Derivative vector type (a column of N doubles).
  using Derivatives = Eigen::Matrix<double, N, 1>;
  /// The value type.
  using Real = double;
  /// Number of derivative directions.
  static constexpr int kDirections = N;

  /// Zero value, zero derivatives.
  constexpr Dual() : v_(0.0), d_{} {}
  /// A constant: value v, zero derivatives (implicit, so that doubles mix with duals).
  constexpr Dual(double v) : v_(v), d_{} {}  // NOLINT(google-explicit-constructor)
  /// Value v and derivatives d.
  Dual(double v, const Derivatives& d) : v_(v) {
    for (int i = 0; i < N; ++i) d_[i] = d(i);
  }
  /// The independent variable number i (0-based) of N, with value v: derivative e_i.
  static Dual variable(double v, int i) {
    Dual r(v);
    r.d_[i] = 1.0;
    return r;
  }

  /// The value.
  constexpr double value() const { return v_; }
  /// The value (writable).
  double& value() { return v_; }
  /// The derivatives, as an Eigen view.
  Eigen::Map<const Derivatives> derivatives() const { return Eigen::Map<const Derivatives>(d_); }
  /// The derivatives, as a writable Eigen view.
  Eigen::Map<Derivatives> derivatives() { return Eigen::Map<Derivatives>(d_); }
  /// Derivative number i (0-based).
  constexpr double derivative(int i) const { return d_[i]; }

  Dual& operator+=(const Dual& b) {
    v_ += b.v_;
    for (int i = 0; i < N; ++i) d_[i] += b.d_[i];
    return *this;
  }
  Dual& operator-=(const Dual& b) {
    v_ -= b.v_;
    for (int i = 0; i < N; ++i) d_[i] -= b.d_[i];
    return *this;
  }
  Dual& operator*=(const Dual& b) {
    for (int i = 0; i < N; ++i) d_[i] = d_[i] * b.v_ + v_ * b.d_[i];
    v_ *= b.v_;
    return *this;
  }
  Dual& operator/=(const Dual& b) {
    // The value is divided exactly (bit-identical to the double evaluation, so branches on
    // values agree between rhs() and jacobian()); the derivatives use the reciprocal.
    v_ /= b.v_;
    const double inv = 1.0 / b.v_;
    for (int i = 0; i < N; ++i) d_[i] = (d_[i] - v_ * b.d_[i]) * inv;
    return *this;
  }
  Dual& operator+=(double b) {
    v_ += b;
    return *this;
  }
  Dual& operator-=(double b) {
    v_ -= b;
    return *this;
  }
  Dual& operator*=(double b) {
    v_ *= b;
    for (int i = 0; i < N; ++i) d_[i] *= b;
    return *this;
  }
  Dual& operator/=(double b) {
    v_ /= b;  // exact, as for a double
    const double inv = 1.0 / b;
    for (int i = 0; i < N; ++i) d_[i] *= inv;
    return *this;
  }

  friend Dual operator-(const Dual& a) {
    Dual r(kNoInit);
    r.v_ = -a.v_;
    for (int i = 0; i < N; ++i) r.d_[i] = -a.d_[i];
    return r;
  }
  friend Dual operator+(const Dual& a) { return a; }

  friend Dual operator+(const Dual& a, const Dual& b) {
    Dual r(kNoInit);
    r.v_ = a.v_ + b.v_;
    for (int i = 0; i < N; ++i) r.d_[i] = a.d_[i] + b.d_[i];
    return r;
  }
  friend Dual operator-(const Dual& a, const Dual& b) {
    Dual r(kNoInit);
    r.v_ = a.v_ - b.v_;
    for (int i = 0; i < N; ++i) r.d_[i] = a.d_[i] - b.d_[i];
    return r;
  }
  friend Dual operator*(const Dual& a, const Dual& b) {
    Dual r(kNoInit);
    r.v_ = a.v_ * b.v_;
    for (int i = 0; i < N; ++i) r.d_[i] = a.d_[i] * b.v_ + a.v_ * b.d_[i];
    return r;
  }
  friend Dual operator/(const Dual& a, const Dual& b) {
    Dual r(kNoInit);
    r.v_ = a.v_ / b.v_;
    const double inv = 1.0 / b.v_;
    for (int i = 0; i < N; ++i) r.d_[i] = (a.d_[i] - r.v_ * b.d_[i]) * inv;
    return r;
  }
  friend Dual operator+(const Dual& a, double b) {
    Dual r(a);
    r.v_ += b;
    return r;
  }
  friend Dual operator-(const Dual& a, double b) {
    Dual r(a);
    r.v_ -= b;
    return r;
  }
  friend Dual operator*(const Dual& a, double b) {
    Dual r(kNoInit);
    r.v_ = a.v_ * b;
    for (int i = 0; i < N; ++i) r.d_[i] = a.d_[i] * b;
    return r;
  }
  friend Dual operator/(const Dual& a, double b) {
    Dual r(kNoInit);
    r.v_ = a.v_ / b;
    const double inv = 1.0 / b;
    for (int i = 0; i < N; ++i) r.d_[i] = a.d_[i] * inv;
    return r;
  }
  friend Dual operator+(double a, const Dual& b) { return b + a; }
  friend Dual operator-(double a, const Dual& b) {
    Dual r(kNoInit);
    r.v_ = a - b.v_;
    for (int i = 0; i < N; ++i) r.d_[i] = -b.d_[i];
    return r;
  }
  friend Dual operator*(double a, const Dual& b) { return b * a; }
  friend Dual operator/(double a, const Dual& b) {
    // d(a / b) = -a db / b^2
    Dual r(kNoInit);
    r.v_ = a / b.v_;
    const double s = -r.v_ / b.v_;
    for (int i = 0; i < N; ++i) r.d_[i] = s * b.d_[i];
    return r;
  }

  // Comparisons look at the value only (as AutoDiffScalar's do).
  friend constexpr bool operator==(const Dual& a, const Dual& b) { return a.v_ == b.v_; }
  friend constexpr bool operator!=(const Dual& a, const Dual& b) { return a.v_ != b.v_; }
  friend constexpr bool operator<(const Dual& a, const Dual& b) { return a.v_ < b.v_; }
  friend constexpr bool operator<=(const Dual& a, const Dual& b) { return a.v_ <= b.v_; }
  friend constexpr bool operator>(const Dual& a, const Dual& b) { return a.v_ > b.v_; }
  friend constexpr bool operator>=(const Dual& a, const Dual& b) { return a.v_ >= b.v_; }
  friend constexpr bool operator==(const Dual& a, double b) { return a.v_ == b; }
  friend constexpr bool operator!=(const Dual& a, double b) { return a.v_ != b; }
  friend constexpr bool operator<(const Dual& a, double b) { return a.v_ < b; }
  friend constexpr bool operator<=(const Dual& a, double b) { return a.v_ <= b; }
  friend constexpr bool operator>(const Dual& a, double b) { return a.v_ > b; }
  friend constexpr bool operator>=(const Dual& a, double b) { return a.v_ >= b; }
  friend constexpr bool operator==(double a, const Dual& b) { return a == b.v_; }
  friend constexpr bool operator!=(double a, const Dual& b) { return a != b.v_; }
  friend constexpr bool operator<(double a, const Dual& b) { return a < b.v_; }
  friend constexpr bool operator<=(double a, const Dual& b) { return a <= b.v_; }
  friend constexpr bool operator>(double a, const Dual& b) { return a > b.v_; }
  friend constexpr bool operator>=(double a, const Dual& b) { return a >= b.v_; }

  /// The chain rule through K intermediate variables u_j whose own derivatives are u[j]'s: sets
  /// the value to v and the derivatives to sum_j c[j] u_j', in one pass over the N directions
  /// (c[j] is the partial derivative with respect to u_j, e.g. from a Dual<K>).
  template <std::size_t K>
  void set_chain(double v, const std::array<double, K>& c, const std::array<const Dual*, K>& u) {
    v_ = v;
    chain_into<false>(c, u);
  }
  /// As set_chain(), adding sum_j c[j] u_j' to the derivatives (the value is left alone).
  template <std::size_t K>
  void add_chain(const std::array<double, K>& c, const std::array<const Dual*, K>& u) {
    chain_into<true>(c, u);
  }

  /// f(a) with f(value) = fv and f'(value) = dfv: the chain rule for elementary functions.
  static Dual chain(const Dual& a, double fv, double dfv) {
    Dual r(kNoInit);
    r.v_ = fv;
    for (int i = 0; i < N; ++i) r.d_[i] = dfv * a.d_[i];
    return r;
  }

 private:
  template <bool kAdd, std::size_t K>
  void chain_into(const std::array<double, K>& c, const std::array<const Dual*, K>& u) {
    std::array<const double*, K> src;
    for (std::size_t j = 0; j < K; ++j) src[j] = u[j]->d_;
    for (int i = 0; i < N; ++i) {
      double s = kAdd ? d_[i] : 0.0;
      for (std::size_t j = 0; j < K; ++j) s += c[j] * src[j][i];
      d_[i] = s;
    }
  }

  struct NoInit {};
  static constexpr NoInit kNoInit{};
  /// Uninitialized storage, for results that the caller writes whole.
  explicit Dual(NoInit) {}  // NOLINT(cppcoreguidelines-pro-type-member-init)

  double v_;
  double d_[N];
};

// Elementary functions, found by argument-dependent lookup (`using std::sin; sin(x)`).
template <int N>
Dual<N> sin(const Dual<N>& a) {
  return Dual<N>::chain(a, std::sin(a.value()), std::cos(a.value()));
}
template <int N>
Dual<N> cos(const Dual<N>& a) {
  return Dual<N>::chain(a, std::cos(a.value()), -std::sin(a.value()));
}
template <int N>
Dual<N> tan(const Dual<N>& a) {
  const double t = std::tan(a.value());
  return Dual<N>::chain(a, t, 1.0 + t * t);
}
template <int N>
Dual<N> asin(const Dual<N>& a) {
  return Dual<N>::chain(a, std::asin(a.value()), 1.0 / std::sqrt(1.0 - a.value() * a.value()));
}
template <int N>
Dual<N> acos(const Dual<N>& a) {
  return Dual<N>::chain(a, std::acos(a.value()), -1.0 / std::sqrt(1.0 - a.value() * a.value()));
}
template <int N>
Dual<N> atan(const Dual<N>& a) {
  return Dual<N>::chain(a, std::atan(a.value()), 1.0 / (1.0 + a.value() * a.value()));
}
/// atan2(y, x), d = (x dy - y dx) / (x^2 + y^2).
template <int N>
Dual<N> atan2(const Dual<N>& y, const Dual<N>& x) {
  const double r2 = x.value() * x.value() + y.value() * y.value();
  Dual<N> r = Dual<N>::chain(y, std::atan2(y.value(), x.value()), x.value() / r2);
  r.derivatives() -= (y.value() / r2) * x.derivatives();
  return r;
}
template <int N>
Dual<N> atan2(const Dual<N>& y, double x) {
  return atan2(y, Dual<N>(x));
}
template <int N>
Dual<N> atan2(double y, const Dual<N>& x) {
  return atan2(Dual<N>(y), x);
}
template <int N>
Dual<N> sqrt(const Dual<N>& a) {
  const double s = std::sqrt(a.value());
  return Dual<N>::chain(a, s, 0.5 / s);
}
template <int N>
Dual<N> exp(const Dual<N>& a) {
  const double e = std::exp(a.value());
  return Dual<N>::chain(a, e, e);
}
template <int N>
Dual<N> log(const Dual<N>& a) {
  return Dual<N>::chain(a, std::log(a.value()), 1.0 / a.value());
}
template <int N>
Dual<N> tanh(const Dual<N>& a) {
  const double t = std::tanh(a.value());
  return Dual<N>::chain(a, t, 1.0 - t * t);
}
/// a^p for a constant exponent p.
template <int N>
Dual<N> pow(const Dual<N>& a, double p) {
  const double f = std::pow(a.value(), p);
  return Dual<N>::chain(a, f, p * std::pow(a.value(), p - 1.0));
}
/// |a|; the derivative at 0 is taken as that of +a (as AutoDiffScalar does).
template <int N>
Dual<N> abs(const Dual<N>& a) {
  return a.value() < 0.0 ? -a : a;
}
/// a^2 (Eigen's abs2 for real scalars).
template <int N>
Dual<N> abs2(const Dual<N>& a) {
  return a * a;
}
/// sqrt(a^2 + b^2).
template <int N>
Dual<N> hypot(const Dual<N>& a, const Dual<N>& b) {
  const double h = std::hypot(a.value(), b.value());
  Dual<N> r = Dual<N>::chain(a, h, h > 0.0 ? a.value() / h : 0.0);
  if (h > 0.0) r.derivatives() += (b.value() / h) * b.derivatives();
  return r;
}
// What Eigen asks of a real custom scalar (see Eigen's "Using custom scalar types").
template <int N>
const Dual<N>& conj(const Dual<N>& a) {
  return a;
}
template <int N>
const Dual<N>& real(const Dual<N>& a) {
  return a;
}
template <int N>
Dual<N> imag(const Dual<N>&) {
  return Dual<N>(0.0);
}
/// Whether the value and every derivative are finite.
template <int N>
bool isfinite(const Dual<N>& a) {
  if (!std::isfinite(a.value())) return false;
  for (int i = 0; i < N; ++i)
    if (!std::isfinite(a.derivative(i))) return false;
  return true;
}
template <int N>
bool isnan(const Dual<N>& a) {
  return std::isnan(a.value());
}
template <int N>
bool isinf(const Dual<N>& a) {
  return std::isinf(a.value());
}

}  // namespace slosh

namespace Eigen {

/// Eigen's traits of the dual number: a real, non-integer scalar whose cost is that of N + 1
/// doubles.
template <int N>
struct NumTraits<slosh::Dual<N>> : NumTraits<double> {
  using Real = slosh::Dual<N>;
  using NonInteger = slosh::Dual<N>;
  using Nested = slosh::Dual<N>;
  using Literal = double;
  enum {
    IsComplex = 0,
    IsInteger = 0,
    IsSigned = 1,
    RequireInitialization = 1,
    ReadCost = N + 1,
    AddCost = N + 1,
    MulCost = 2 * N + 1
  };
  static slosh::Dual<N> epsilon() { return slosh::Dual<N>(NumTraits<double>::epsilon()); }
  static slosh::Dual<N> dummy_precision() {
    return slosh::Dual<N>(NumTraits<double>::dummy_precision());
  }
  static slosh::Dual<N> highest() { return slosh::Dual<N>(NumTraits<double>::highest()); }
  static slosh::Dual<N> lowest() { return slosh::Dual<N>(NumTraits<double>::lowest()); }
  static slosh::Dual<N> infinity() { return slosh::Dual<N>(NumTraits<double>::infinity()); }
  static slosh::Dual<N> quiet_NaN() { return slosh::Dual<N>(NumTraits<double>::quiet_NaN()); }
};

/// Dual and double mix in Eigen expressions (a double matrix times a dual vector, ...).
template <int N, typename BinaryOp>
struct ScalarBinaryOpTraits<slosh::Dual<N>, double, BinaryOp> {
  using ReturnType = slosh::Dual<N>;
};
template <int N, typename BinaryOp>
struct ScalarBinaryOpTraits<double, slosh::Dual<N>, BinaryOp> {
  using ReturnType = slosh::Dual<N>;
};

}  // namespace Eigen

/// std::numeric_limits of the dual number: those of double (Eigen's decompositions read
/// numeric_limits<RealScalar>::min() and friends as tolerances).
namespace std {
template <int N>
struct numeric_limits<slosh::Dual<N>> : numeric_limits<double> {};
}  // namespace std
