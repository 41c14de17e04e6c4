// SPDX-License-Identifier: MIT
// slosh's own SUNDIALS 6.4 N_Vector: a contiguous array of doubles whose operations are inline
// C++ compiled with the program (fixed-length loops for a fixed-size problem), with the fused
// and vector-array operations CVODE calls, and "passenger" entries behind the state (the
// quadratures a problem carries, e.g. the work of simulate()'s energy balance) that enter the
// weighted RMS norm only where they exceed it.
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Core>

#include "slosh/cvode/sundials.hpp"

namespace slosh::detail {

/// Content of slosh's N_Vector. The first `states` entries are the integrated state, the
/// remaining `length - states` the passengers (quadratures carried in the same vector).
struct NVectorContent {
  double* data = nullptr;   ///< length doubles (owned when `owned` is set)
  sunindextype length = 0;  ///< total length
  sunindextype states = 0;  ///< leading entries that form the state (1..length)
  bool owned = false;       ///< data was allocated with this content (freed with it)
};

/// The operations of slosh's N_Vector for a total length K known at compile time (fixed-size
/// problems: the loops have constant trip counts) or Eigen::Dynamic.
///
/// Arithmetic: every operation computes each entry exactly as SUNDIALS' NVECTOR_SERIAL does
/// (with fused operations disabled, its default), so a problem without passengers integrates
/// to the same bits with either vector (the special cases of N_VLinearSum_Serial that change
/// the rounding, a == b and a == -b, are kept; its other special cases round alike).
///
/// Norms: N_VWrmsNorm (and the masked form) is max(norm of the state entries, norm of the
/// passenger entries), each the root mean square over its own entries. Without passengers this
/// is NVECTOR_SERIAL's norm; with them the state's error test, Newton convergence test and
/// initial-step estimate are unchanged as long as the passengers' weighted corrections stay
/// below the state's, which is how CVODES combines the error norms of quadratures in its error
/// test (cvQuadUpdateNorm: the larger of the two). The other norms (max, L1, weighted L2) and
/// reductions run over all entries.
template <int K>
struct NVectorOps {
  static NVectorContent* content(N_Vector v) noexcept {
    return static_cast<NVectorContent*>(v->content);
  }
  static double* data(N_Vector v) noexcept { return content(v)->data; }
  static sunindextype length(N_Vector v) noexcept {
    if constexpr (K != Eigen::Dynamic) {
      return K;
    } else {
      return content(v)->length;
    }
  }
  static sunindextype states(N_Vector v) noexcept { return content(v)->states; }

  // --- construction ------------------------------------------------------------------------

  /// A vector with the ops of this K and a content of `length` entries; data allocated when
  /// `allocate`, else null (N_VCloneEmpty). nullptr when out of memory.
  static N_Vector create(SUNContext ctx, sunindextype len, sunindextype n_states,
                         bool allocate) noexcept {
    N_Vector v = N_VNewEmpty(ctx);
    if (v == nullptr) return nullptr;
    install(v);
    // Plain new/delete (not the nothrow forms), so that a program that replaces the global
    // operator new and delete (an allocation-counting test) allocates and frees through the
    // same pair.
    NVectorContent* c = nullptr;
    try {
      c = new NVectorContent;
      c->length = len;
      c->states = n_states;
      if (allocate) {
        c->data = new double[static_cast<std::size_t>(len)]();
        c->owned = true;
      }
    } catch (...) {
      delete c;
      N_VFreeEmpty(v);
      return nullptr;
    }
    v->content = c;
    return v;
  }

  static void install(N_Vector v) noexcept {
    N_Vector_Ops o = v->ops;
    o->nvgetvectorid = [](N_Vector) noexcept { return SUNDIALS_NVEC_CUSTOM; };
    o->nvclone = &clone;
    o->nvcloneempty = &clone_empty;
    o->nvdestroy = &destroy;
    o->nvspace = [](N_Vector x, sunindextype* lrw, sunindextype* liw) noexcept {
      *lrw = length(x);
      *liw = 3;
    };
    o->nvgetarraypointer = [](N_Vector x) noexcept -> sunrealtype* { return data(x); };
    o->nvsetarraypointer = [](sunrealtype* d, N_Vector x) noexcept { content(x)->data = d; };
    o->nvgetlength = [](N_Vector x) noexcept { return length(x); };
    o->nvlinearsum = &linear_sum;
    o->nvconst = &constant;
    o->nvprod = &prod;
    o->nvdiv = &div;
    o->nvscale = &scale;
    o->nvabs = &abs;
    o->nvinv = &inv;
    o->nvaddconst = &add_const;
    o->nvdotprod = &dot;
    o->nvmaxnorm = &max_norm;
    o->nvwrmsnorm = &wrms_norm;
    o->nvwrmsnormmask = &wrms_norm_mask;
    o->nvmin = &min;
    o->nvwl2norm = &wl2_norm;
    o->nvl1norm = &l1_norm;
    o->nvcompare = &compare;
    o->nvinvtest = &inv_test;
    o->nvconstrmask = &constr_mask;
    o->nvminquotient = &min_quotient;
    o->nvlinearcombination = &linear_combination;
    o->nvscaleaddmulti = &scale_add_multi;
    o->nvdotprodmulti = &dot_multi;
    o->nvlinearsumvectorarray = &linear_sum_array;
    o->nvscalevectorarray = &scale_array;
    o->nvconstvectorarray = &const_array;
    o->nvwrmsnormvectorarray = &wrms_norm_array;
    o->nvwrmsnormmaskvectorarray = &wrms_norm_mask_array;
    o->nvscaleaddmultivectorarray = &scale_add_multi_array;
    o->nvlinearcombinationvectorarray = &linear_combination_array;
    o->nvdotprodlocal = &dot;
    o->nvmaxnormlocal = &max_norm;
    o->nvminlocal = &min;
    o->nvl1normlocal = &l1_norm;
    o->nvinvtestlocal = &inv_test;
    o->nvconstrmasklocal = &constr_mask;
    o->nvminquotientlocal = &min_quotient;
    o->nvwsqrsumlocal = [](N_Vector x, N_Vector w) noexcept {
      return sum_squares(data(x), data(w), 0, length(x));
    };
    o->nvwsqrsummasklocal = [](N_Vector x, N_Vector w, N_Vector id) noexcept {
      return sum_squares_mask(data(x), data(w), data(id), 0, length(x));
    };
  }

  static N_Vector clone_empty(N_Vector w) noexcept {
    return w == nullptr ? nullptr : create(w->sunctx, length(w), states(w), false);
  }
  static N_Vector clone(N_Vector w) noexcept {
    return w == nullptr ? nullptr : create(w->sunctx, length(w), states(w), true);
  }
  static void destroy(N_Vector v) noexcept {
    if (v == nullptr) return;
    if (auto* c = content(v)) {
      if (c->owned) delete[] c->data;
      delete c;
      v->content = nullptr;
    }
    N_VFreeEmpty(v);
  }

  // --- elementwise operations (the arithmetic of NVECTOR_SERIAL) ----------------------------

#if defined(__OPTIMIZE__)
  static constexpr bool kPlainLoops = false;
#else
  // Unoptimized builds (the sanitizer preset's -O0) run Eigen's expression templates as
  // thousands of uninlined calls per operation: there, one plain loop of the same arithmetic
  // (the same entries, the same bits) runs the vector at NVECTOR_SERIAL's speed.
  static constexpr bool kPlainLoops = true;
#endif

  /// Applies `f` to the vectors' entries: with optimization, to Eigen array maps (for fixed K,
  /// first the leading even-length block, unrolled packet code, then for odd K, a state of
  /// even size plus one carried quadrature, the last entry; for dynamic K the whole vectors);
  /// without, to each entry in turn. `f` is written once for both (array and scalar
  /// arithmetic, entry by entry, round alike).
  template <class F, class... V>
#if defined(__GNUC__)
  __attribute__((always_inline))
#endif
  static inline void
  each(F&& f, N_Vector first, V... v) noexcept {
    if constexpr (kPlainLoops) {
      double* z = data(first);
      for (sunindextype i = 0, n = length(first); i < n; ++i) f(z[i], data(v)[i]...);
    } else if constexpr (K == Eigen::Dynamic) {
      f(arr(first), arr(v)...);
    } else {
      constexpr int kEven = K - K % 2;
      each_fixed<kEven>(f, data(first), data(v)...);
    }
  }
  /// The entries as an Eigen array (fixed size for fixed K).
  static Eigen::Map<Eigen::Array<double, K, 1>> arr(N_Vector v) noexcept {
    return {data(v), length(v)};
  }
  template <int kEven, class F, class... P>
#if defined(__GNUC__)
  __attribute__((always_inline))
#endif
  static inline void
  each_fixed(F& f, P... p) noexcept {
    if constexpr (kEven > 0) f(Eigen::Map<Eigen::Array<double, kEven, 1>>(p)...);
    if constexpr (K % 2 == 1) f(Eigen::Map<Eigen::Array<double, 1, 1>>(p + kEven)...);
  }

  static void linear_sum(sunrealtype a, N_Vector x, sunrealtype b, N_Vector y,
                         N_Vector z) noexcept {
    if (a == b) {  // VScaleSum (a = b = 1 is VSum: the same bits)
      each([a](auto&& zv, auto xv, auto yv) { zv = a * (xv + yv); }, z, x, y);
    } else if (a == -b) {  // VScaleDiff (a = 1, b = -1 and a = -1, b = 1 are VDiff: the same)
      each([a](auto&& zv, auto xv, auto yv) { zv = a * (xv - yv); }, z, x, y);
    } else {  // the general case; axpy and VLin1/VLin2 (a or b = +-1) round alike
      each([a, b](auto&& zv, auto xv, auto yv) { zv = a * xv + b * yv; }, z, x, y);
    }
  }
  static void constant(sunrealtype c, N_Vector z) noexcept {
    if constexpr (kPlainLoops) {
      std::fill_n(data(z), length(z), c);
    } else {
      arr(z).setConstant(c);
    }
  }
  static void prod(N_Vector x, N_Vector y, N_Vector z) noexcept {
    each([](auto&& zv, auto xv, auto yv) { zv = xv * yv; }, z, x, y);
  }
  static void div(N_Vector x, N_Vector y, N_Vector z) noexcept {
    each([](auto&& zv, auto xv, auto yv) { zv = xv / yv; }, z, x, y);
  }
  static void scale(sunrealtype c, N_Vector x, N_Vector z) noexcept {
    each([c](auto&& zv, auto xv) { zv = c * xv; }, z, x);
  }
  static void abs(N_Vector x, N_Vector z) noexcept {
    each(
        [](auto&& zv, auto xv) {
          using std::abs;
          zv = abs(xv);
        },
        z, x);
  }
  static void inv(N_Vector x, N_Vector z) noexcept {
    each([](auto&& zv, auto xv) { zv = 1.0 / xv; }, z, x);
  }
  static void add_const(N_Vector x, sunrealtype b, N_Vector z) noexcept {
    each([b](auto&& zv, auto xv) { zv = xv + b; }, z, x);
  }
  static void compare(sunrealtype c, N_Vector x, N_Vector z) noexcept {
    const double* xd = data(x);
    double* zd = data(z);
    for (sunindextype i = 0, n = length(x); i < n; ++i) zd[i] = std::abs(xd[i]) >= c ? 1.0 : 0.0;
  }
  static sunbooleantype inv_test(N_Vector x, N_Vector z) noexcept {
    const double* xd = data(x);
    double* zd = data(z);
    sunbooleantype no_zero = SUNTRUE;
    for (sunindextype i = 0, n = length(x); i < n; ++i) {
      if (xd[i] == 0.0)
        no_zero = SUNFALSE;
      else
        zd[i] = 1.0 / xd[i];
    }
    return no_zero;
  }
  static sunbooleantype constr_mask(N_Vector c, N_Vector x, N_Vector m) noexcept {
    const double* cd = data(c);
    const double* xd = data(x);
    double* md = data(m);
    bool violated = false;
    for (sunindextype i = 0, n = length(x); i < n; ++i) {
      md[i] = 0.0;
      if (cd[i] == 0.0) continue;
      if ((std::abs(cd[i]) > 1.5 && xd[i] * cd[i] <= 0.0) ||
          (std::abs(cd[i]) > 0.5 && xd[i] * cd[i] < 0.0)) {
        md[i] = 1.0;
        violated = true;
      }
    }
    return violated ? SUNFALSE : SUNTRUE;
  }

  // --- reductions -----------------------------------------------------------------------------

  static sunrealtype dot(N_Vector x, N_Vector y) noexcept {
    const double* xd = data(x);
    const double* yd = data(y);
    double sum = 0.0;
    for (sunindextype i = 0, n = length(x); i < n; ++i) sum += xd[i] * yd[i];
    return sum;
  }
  static sunrealtype max_norm(N_Vector x) noexcept {
    const double* xd = data(x);
    double m = 0.0;
    for (sunindextype i = 0, n = length(x); i < n; ++i)
      m = std::abs(xd[i]) > m ? std::abs(xd[i]) : m;
    return m;
  }
  static sunrealtype min(N_Vector x) noexcept {
    const double* xd = data(x);
    double m = xd[0];
    for (sunindextype i = 1, n = length(x); i < n; ++i) m = xd[i] < m ? xd[i] : m;
    return m;
  }
  static sunrealtype l1_norm(N_Vector x) noexcept {
    const double* xd = data(x);
    double sum = 0.0;
    for (sunindextype i = 0, n = length(x); i < n; ++i) sum += std::abs(xd[i]);
    return sum;
  }
  static sunrealtype min_quotient(N_Vector num, N_Vector denom) noexcept {
    const double* nd = data(num);
    const double* dd = data(denom);
    bool none = true;
    double m = std::numeric_limits<double>::max();
    for (sunindextype i = 0, n = length(num); i < n; ++i) {
      if (dd[i] == 0.0) continue;
      m = none ? nd[i] / dd[i] : std::min(m, nd[i] / dd[i]);
      none = false;
    }
    return m;
  }
  static double sum_squares(const double* xd, const double* wd, sunindextype from,
                            sunindextype to) noexcept {
    double sum = 0.0;
    for (sunindextype i = from; i < to; ++i) {
      const double p = xd[i] * wd[i];
      sum += p * p;
    }
    return sum;
  }
  static double sum_squares_mask(const double* xd, const double* wd, const double* id,
                                 sunindextype from, sunindextype to) noexcept {
    double sum = 0.0;
    for (sunindextype i = from; i < to; ++i) {
      if (id[i] > 0.0) {
        const double p = xd[i] * wd[i];
        sum += p * p;
      }
    }
    return sum;
  }
  static sunrealtype wl2_norm(N_Vector x, N_Vector w) noexcept {
    return std::sqrt(sum_squares(data(x), data(w), 0, length(x)));
  }
  /// max(state RMS, passenger RMS); the state's alone (NVECTOR_SERIAL's) without passengers.
  static sunrealtype wrms_norm(N_Vector x, N_Vector w) noexcept {
    const sunindextype n = length(x), s = states(x);
    const double* xd = data(x);
    const double* wd = data(w);
    const double state = std::sqrt(sum_squares(xd, wd, 0, s) / static_cast<double>(s));
    if (s == n) return state;
    const double passengers =
        n - s == 1 ? std::abs(xd[s] * wd[s])
                   : std::sqrt(sum_squares(xd, wd, s, n) / static_cast<double>(n - s));
    return std::max(state, passengers);
  }
  static sunrealtype wrms_norm_mask(N_Vector x, N_Vector w, N_Vector id) noexcept {
    const sunindextype n = length(x), s = states(x);
    const double* xd = data(x);
    const double* wd = data(w);
    const double* idd = data(id);
    const double state = std::sqrt(sum_squares_mask(xd, wd, idd, 0, s) / static_cast<double>(s));
    if (s == n) return state;
    const double passengers =
        std::sqrt(sum_squares_mask(xd, wd, idd, s, n) / static_cast<double>(n - s));
    return std::max(state, passengers);
  }

  // --- fused and vector-array operations ------------------------------------------------------
  // Each entry is computed as SUNDIALS' generic fallbacks compute it from the single-vector
  // operations (N_VScale, then N_VLinearSum(c, X, 1, z, z) per term), in one pass and without
  // the fallbacks' temporary arrays. Aliasing (z among the X) reads what the fallback reads.

  static int linear_combination(int nvec, sunrealtype* c, N_Vector* X, N_Vector z) noexcept {
    scale(c[0], X[0], z);
    for (int k = 1; k < nvec; ++k) {  // N_VLinearSum(c, x, 1, z, z) is an axpy in place
      const double ck = c[k];
      if (ck == 1.0) {
        each([](auto&& zv, auto xv) { zv += xv; }, z, X[k]);
      } else if (ck == -1.0) {
        each([](auto&& zv, auto xv) { zv -= xv; }, z, X[k]);
      } else {
        each([ck](auto&& zv, auto xv) { zv += ck * xv; }, z, X[k]);
      }
    }
    return 0;
  }
  static int scale_add_multi(int nvec, sunrealtype* a, N_Vector x, N_Vector* Y,
                             N_Vector* Z) noexcept {
    for (int k = 0; k < nvec; ++k) linear_sum(a[k], x, 1.0, Y[k], Z[k]);
    return 0;
  }
  static int dot_multi(int nvec, N_Vector x, N_Vector* Y, sunrealtype* d) noexcept {
    for (int k = 0; k < nvec; ++k) d[k] = dot(x, Y[k]);
    return 0;
  }
  static int linear_sum_array(int nvec, sunrealtype a, N_Vector* X, sunrealtype b, N_Vector* Y,
                              N_Vector* Z) noexcept {
    for (int k = 0; k < nvec; ++k) linear_sum(a, X[k], b, Y[k], Z[k]);
    return 0;
  }
  static int scale_array(int nvec, sunrealtype* c, N_Vector* X, N_Vector* Z) noexcept {
    for (int k = 0; k < nvec; ++k) scale(c[k], X[k], Z[k]);
    return 0;
  }
  static int const_array(int nvec, sunrealtype c, N_Vector* Z) noexcept {
    for (int k = 0; k < nvec; ++k) constant(c, Z[k]);
    return 0;
  }
  static int wrms_norm_array(int nvec, N_Vector* X, N_Vector* W, sunrealtype* nrm) noexcept {
    for (int k = 0; k < nvec; ++k) nrm[k] = wrms_norm(X[k], W[k]);
    return 0;
  }
  static int wrms_norm_mask_array(int nvec, N_Vector* X, N_Vector* W, N_Vector id,
                                  sunrealtype* nrm) noexcept {
    for (int k = 0; k < nvec; ++k) nrm[k] = wrms_norm_mask(X[k], W[k], id);
    return 0;
  }
  static int scale_add_multi_array(int nvec, int nsum, sunrealtype* a, N_Vector* X, N_Vector** Y,
                                   N_Vector** Z) noexcept {
    for (int i = 0; i < nvec; ++i)
      for (int j = 0; j < nsum; ++j) linear_sum(a[j], X[i], 1.0, Y[j][i], Z[j][i]);
    return 0;
  }
  static int linear_combination_array(int nvec, int nsum, sunrealtype* c, N_Vector** X,
                                      N_Vector* Z) noexcept {
    for (int i = 0; i < nvec; ++i) {
      scale(c[0], X[0][i], Z[i]);
      for (int j = 1; j < nsum; ++j) linear_sum(c[j], X[j][i], 1.0, Z[i], Z[i]);
    }
    return 0;
  }
};

/// Creates slosh's N_Vector of `length` entries (zeroed), the first `states` of them the state
/// (1 <= states <= length), with fixed-length operations when K == length (K = Eigen::Dynamic:
/// run-time length). Returns nullptr when out of memory or for a K that does not match. Free
/// it with N_VDestroy; its clones (CVODE's work vectors) have the same operations.
template <int K>
N_Vector make_nvector(sunindextype length, sunindextype states, SUNContext ctx) noexcept {
  if (length <= 0 || states <= 0 || states > length) return nullptr;
  if constexpr (K != Eigen::Dynamic) {
    if (length != K) return nullptr;
  }
  return NVectorOps<K>::create(ctx, length, states, true);
}

/// The entries of slosh's N_Vector (or any N_Vector with an array pointer) as an Eigen map.
inline Eigen::Map<Eigen::VectorXd> nvector_map(N_Vector v) noexcept {
  return {N_VGetArrayPointer(v), static_cast<Eigen::Index>(N_VGetLength(v))};
}

}  // namespace slosh::detail
