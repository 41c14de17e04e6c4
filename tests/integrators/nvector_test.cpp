// SPDX-License-Identifier: MIT
// slosh's N_Vector (slosh/cvode/nvector.hpp) against SUNDIALS' NVECTOR_SERIAL: every operation
// CVODE can call gives the same bits on the same data (fixed-size even and odd lengths, run-time
// length, aliased arguments), the norms with carried quadratures ("passengers") are the larger
// of the state's and theirs, clones keep the layout, and a stepping integrator calls no
// allocation (global operator new counted).
#include <atomic>
#include <cstddef>
#include <cstdlib>
#include <cstring>
#include <new>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "slosh/cvode.hpp"

namespace {
std::atomic<long> g_news{0};
}  // namespace

// Counts every global operator new of this test program (the stepping test reads the count).
// GCC sees the replacement pair's malloc/free as mismatched new/delete: it is the definition.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
#endif
void* operator new(std::size_t n) {
  ++g_news;
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif

namespace slosh {
namespace {

struct Context {
  SUNContext ctx = nullptr;
  Context() { EXPECT_EQ(SUNContext_Create(nullptr, &ctx), 0); }
  ~Context() { SUNContext_Free(&ctx); }
};

/// A pair of vectors with the same entries: slosh's (K) and NVECTOR_SERIAL.
template <int K>
struct Pair {
  detail::UniqueNVector mine, serial;
  Pair(sunindextype n, SUNContext ctx, std::mt19937& rng, double zero_fraction = 0.0)
      : mine(detail::make_nvector<K>(n, n, ctx)), serial(N_VNew_Serial(n, ctx)) {
    std::uniform_real_distribution<double> u(-2.0, 2.0), z(0.0, 1.0);
    for (sunindextype i = 0; i < n; ++i) {
      const double v = z(rng) < zero_fraction ? 0.0 : u(rng);
      N_VGetArrayPointer(mine.get())[i] = v;
      N_VGetArrayPointer(serial.get())[i] = v;
    }
  }
};

template <int K>
void expect_same(const Pair<K>& p, const char* what) {
  const sunindextype n = N_VGetLength(p.serial.get());
  ASSERT_EQ(N_VGetLength(p.mine.get()), n) << what;
  EXPECT_EQ(std::memcmp(N_VGetArrayPointer(p.mine.get()), N_VGetArrayPointer(p.serial.get()),
                        static_cast<std::size_t>(n) * sizeof(double)),
            0)
      << what;
}

template <int K>
void check_all_operations(sunindextype n) {
  Context c;
  std::mt19937 rng(7);
  Pair<K> x(n, c.ctx, rng), y(n, c.ctx, rng), z(n, c.ctx, rng), w(n, c.ctx, rng);
  Pair<K> zeros(n, c.ctx, rng, 0.3);
  auto M = [](auto& p) { return p.mine.get(); };
  auto S = [](auto& p) { return p.serial.get(); };
  // N_VLinearSum through every special case of NVECTOR_SERIAL, and aliased outputs.
  const double coefficients[][2] = {{1, 1},     {1, -1},     {-1, 1},    {-1, -1},
                                    {0.3, 1},   {1, 0.3},    {-1, 0.7},  {0.7, -1},
                                    {0.4, 0.4}, {0.4, -0.4}, {0.3, 0.9}, {0.0, 0.5}};
  for (const auto& ab : coefficients) {
    N_VLinearSum(ab[0], M(x), ab[1], M(y), M(z));
    N_VLinearSum(ab[0], S(x), ab[1], S(y), S(z));
    expect_same(z, "linear sum");
    N_VLinearSum(ab[0], M(x), ab[1], M(z), M(z));  // z <- a x + b z (axpy when b = 1)
    N_VLinearSum(ab[0], S(x), ab[1], S(z), S(z));
    expect_same(z, "linear sum into y");
    N_VLinearSum(ab[0], M(z), ab[1], M(y), M(z));  // z <- a z + b y
    N_VLinearSum(ab[0], S(z), ab[1], S(y), S(z));
    expect_same(z, "linear sum into x");
  }
  for (double cst : {1.0, -1.0, 0.37}) {
    N_VScale(cst, M(x), M(z));
    N_VScale(cst, S(x), S(z));
    expect_same(z, "scale");
    N_VScale(cst, M(z), M(z));
    N_VScale(cst, S(z), S(z));
    expect_same(z, "scale in place");
  }
  N_VConst(0.25, M(z));
  N_VConst(0.25, S(z));
  expect_same(z, "const");
  N_VProd(M(x), M(y), M(z));
  N_VProd(S(x), S(y), S(z));
  expect_same(z, "prod");
  N_VDiv(M(x), M(y), M(z));
  N_VDiv(S(x), S(y), S(z));
  expect_same(z, "div");
  N_VAbs(M(x), M(z));
  N_VAbs(S(x), S(z));
  expect_same(z, "abs");
  N_VInv(M(y), M(z));
  N_VInv(S(y), S(z));
  expect_same(z, "inv");
  N_VAddConst(M(x), 0.6, M(z));
  N_VAddConst(S(x), 0.6, S(z));
  expect_same(z, "add const");
  N_VCompare(0.5, M(x), M(z));
  N_VCompare(0.5, S(x), S(z));
  expect_same(z, "compare");
  EXPECT_EQ(N_VInvTest(M(zeros), M(z)), N_VInvTest(S(zeros), S(z)));
  expect_same(z, "inv test");
  N_VAbs(M(w), M(w));  // positive weights
  N_VAbs(S(w), S(w));
  // Reductions: the same sums in the same order.
  EXPECT_EQ(N_VDotProd(M(x), M(y)), N_VDotProd(S(x), S(y)));
  EXPECT_EQ(N_VMaxNorm(M(x)), N_VMaxNorm(S(x)));
  EXPECT_EQ(N_VWrmsNorm(M(x), M(w)), N_VWrmsNorm(S(x), S(w)));
  EXPECT_EQ(N_VWrmsNormMask(M(x), M(w), M(zeros)), N_VWrmsNormMask(S(x), S(w), S(zeros)));
  EXPECT_EQ(N_VMin(M(x)), N_VMin(S(x)));
  EXPECT_EQ(N_VWL2Norm(M(x), M(w)), N_VWL2Norm(S(x), S(w)));
  EXPECT_EQ(N_VL1Norm(M(x)), N_VL1Norm(S(x)));
  EXPECT_EQ(N_VMinQuotient(M(x), M(zeros)), N_VMinQuotient(S(x), S(zeros)));
  // A constraint vector with every kind of entry (0, +-1, +-2).
  for (sunindextype i = 0; i < n; ++i) {
    const double cv = static_cast<double>(static_cast<int>(i % 5) - 2);
    N_VGetArrayPointer(M(z))[i] = cv;
    N_VGetArrayPointer(S(z))[i] = cv;
  }
  EXPECT_EQ(N_VConstrMask(M(z), M(x), M(y)), N_VConstrMask(S(z), S(x), S(y)));
  expect_same(y, "constraint mask");

  // Fused and vector-array operations against NVECTOR_SERIAL's fallbacks (its fused
  // operations are off by default), including z among the inputs.
  double cs[] = {0.3, 1.0, -1.0, 2.5};
  {
    N_Vector Xm[] = {M(x), M(y), M(w), M(x)};
    N_Vector Xs[] = {S(x), S(y), S(w), S(x)};
    N_VLinearCombination(4, cs, Xm, M(z));
    N_VLinearCombination(4, cs, Xs, S(z));
    expect_same(z, "linear combination");
    N_Vector Am[] = {M(z), M(x), M(z)};
    N_Vector As[] = {S(z), S(x), S(z)};
    N_VLinearCombination(3, cs, Am, M(z));
    N_VLinearCombination(3, cs, As, S(z));
    expect_same(z, "linear combination, z aliased");
  }
  {
    N_Vector Ym[] = {M(y), M(w)}, Zm[] = {M(z), M(w)};
    N_Vector Ys[] = {S(y), S(w)}, Zs[] = {S(z), S(w)};
    N_VScaleAddMulti(2, cs, M(x), Ym, Zm);
    N_VScaleAddMulti(2, cs, S(x), Ys, Zs);
    expect_same(z, "scale add multi");
    expect_same(w, "scale add multi in place");
    double dm[2], ds[2];
    N_VDotProdMulti(2, M(x), Ym, dm);
    N_VDotProdMulti(2, S(x), Ys, ds);
    EXPECT_EQ(dm[0], ds[0]);
    EXPECT_EQ(dm[1], ds[1]);
  }
  {
    N_Vector Xm[] = {M(x), M(y)}, Ym[] = {M(y), M(w)}, Zm[] = {M(z), M(w)};
    N_Vector Xs[] = {S(x), S(y)}, Ys[] = {S(y), S(w)}, Zs[] = {S(z), S(w)};
    N_VLinearSumVectorArray(2, 0.5, Xm, -1.5, Ym, Zm);
    N_VLinearSumVectorArray(2, 0.5, Xs, -1.5, Ys, Zs);
    expect_same(z, "linear sum array");
    expect_same(w, "linear sum array in place");
    N_VScaleVectorArray(2, cs, Xm, Zm);
    N_VScaleVectorArray(2, cs, Xs, Zs);
    expect_same(z, "scale array");
    N_VAbs(M(w), M(w));
    N_VAbs(S(w), S(w));
    double nm[2], ns[2];
    N_Vector Wm[] = {M(w), M(w)}, Ws[] = {S(w), S(w)};
    N_VWrmsNormVectorArray(2, Xm, Wm, nm);
    N_VWrmsNormVectorArray(2, Xs, Ws, ns);
    EXPECT_EQ(nm[0], ns[0]);
    EXPECT_EQ(nm[1], ns[1]);
    N_VConstVectorArray(2, -0.5, Zm);
    N_VConstVectorArray(2, -0.5, Zs);
    expect_same(z, "const array");
  }
  // Clones have the same length, layout and operations; CloneEmpty has no data.
  detail::UniqueNVector clone(N_VClone(M(x)));
  ASSERT_TRUE(clone);
  EXPECT_EQ(N_VGetLength(clone.get()), n);
  EXPECT_EQ(N_VGetVectorID(clone.get()), SUNDIALS_NVEC_CUSTOM);
  EXPECT_EQ(clone->ops->nvlinearsum, M(x)->ops->nvlinearsum);
  detail::UniqueNVector empty(N_VCloneEmpty(M(x)));
  ASSERT_TRUE(empty);
  EXPECT_EQ(N_VGetArrayPointer(empty.get()), nullptr);
}

TEST(NVector, FixedEvenLengthMatchesSerialBitForBit) { check_all_operations<8>(8); }
TEST(NVector, FixedOddLengthMatchesSerialBitForBit) { check_all_operations<9>(9); }
TEST(NVector, RunTimeLengthMatchesSerialBitForBit) { check_all_operations<Eigen::Dynamic>(13); }

TEST(NVector, RefusesLengthsItCannotHold) {
  Context c;
  EXPECT_EQ(detail::make_nvector<8>(9, 9, c.ctx), nullptr);
  EXPECT_EQ(detail::make_nvector<Eigen::Dynamic>(4, 5, c.ctx), nullptr);
  EXPECT_EQ(detail::make_nvector<Eigen::Dynamic>(4, 0, c.ctx), nullptr);
}

// With passengers the weighted RMS norm is the larger of the state's RMS and the passengers'
// RMS (CVODES' rule for quadratures in the error test), each over its own entries.
TEST(NVector, NormWithPassengersIsTheLargerOfStateAndPassengers) {
  Context c;
  detail::UniqueNVector x(detail::make_nvector<9>(9, 8, c.ctx));
  detail::UniqueNVector w(detail::make_nvector<9>(9, 8, c.ctx));
  ASSERT_TRUE(x && w);
  double* xd = N_VGetArrayPointer(x.get());
  double* wd = N_VGetArrayPointer(w.get());
  for (int i = 0; i < 9; ++i) {
    xd[i] = 0.1 * (i + 1);
    wd[i] = 2.0;
  }
  double state = 0.0;
  for (int i = 0; i < 8; ++i) state += (xd[i] * 2.0) * (xd[i] * 2.0);
  state = std::sqrt(state / 8.0);
  xd[8] = 1e-3;  // small passenger: the state's norm, to the bit
  EXPECT_EQ(N_VWrmsNorm(x.get(), w.get()), state);
  xd[8] = 5.0;  // large passenger: its own
  EXPECT_DOUBLE_EQ(N_VWrmsNorm(x.get(), w.get()), 10.0);
  // The max norm and the sums cover every entry.
  EXPECT_EQ(N_VMaxNorm(x.get()), 5.0);
  EXPECT_NEAR(N_VL1Norm(x.get()), 3.6 + 5.0, 1e-12);
}

/// x'' = -x - 0.1 x' (fixed size 2, analytic Jacobian).
struct Oscillator {
  static constexpr int kFixedSize = 2;
  Eigen::Index size() const { return 2; }
  void rhs(double, const Eigen::Ref<const Eigen::VectorXd>& x,
           Eigen::Ref<Eigen::VectorXd> xd) const {
    xd(0) = x(1);
    xd(1) = -x(0) - 0.1 * x(1);
  }
  void jacobian(double, const Eigen::Ref<const Eigen::VectorXd>&,
                Eigen::Ref<Eigen::MatrixXd> J) const {
    J(0, 1) = 1.0;
    J(1, 0) = -1.0;
    J(1, 1) = -0.1;
  }
};

// A stepping CVODE integrator with slosh's vector allocates nothing (operator new counted;
// SUNDIALS' own mallocs are not, and it makes none while stepping); the Serial vector's
// results are the same to the bit.
TEST(NVector, SteppingAllocatesNothingAndMatchesSerial) {
  Oscillator problem;
  Eigen::VectorXd x0(2);
  x0 << 1.0, 0.0;
  CvodeOptions o;
  o.stop_time = 50.0;
  Cvode<Oscillator> mine(problem, 0.0, x0, o);
  o.vector = CvodeVector::Serial;
  Cvode<Oscillator> serial(problem, 0.0, x0, o);
  for (int i = 0; i < 5; ++i) mine.step();  // CVODE's start-up done
  {
    const long start = g_news.load();
    const std::vector<int> probe(10);  // the counter is live
    EXPECT_GT(g_news.load() - start, 0) << probe.size();
  }
  const long before = g_news.load();
  for (int i = 0; i < 300; ++i) mine.step();
  EXPECT_EQ(g_news.load() - before, 0);
  mine.step_to(50.0);
  serial.step_to(50.0);
  EXPECT_EQ(mine.steps(), serial.steps());
  EXPECT_EQ(mine.state()(0), serial.state()(0));
  EXPECT_EQ(mine.state()(1), serial.state()(1));
}

}  // namespace
}  // namespace slosh
