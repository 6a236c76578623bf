#include "core/spline.h"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

namespace vsplan {
namespace {

Eigen::MatrixXd RandomSamples(int N, int D, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  Eigen::MatrixXd S(N, D);
  for (int k = 0; k < N; ++k)
    for (int j = 0; j < D; ++j) S(k, j) = std::sin(0.1 * k + j) + 0.2 * U(rng);
  return S;
}

TEST(NaturalCubicSpline, InterpolatesEverySample) {
  const Eigen::MatrixXd S = RandomSamples(50, 3, 1);
  NaturalCubicSpline sp;
  ASSERT_TRUE(sp.Fit(0.04, S, nullptr));
  EXPECT_NEAR(sp.duration(), 49 * 0.04, 1e-12);
  double v[3];
  for (int k = 0; k < 50; ++k) {
    sp.Evaluate(k * 0.04, v, nullptr);
    for (int j = 0; j < 3; ++j) ASSERT_NEAR(v[j], S(k, j), 1e-12) << k;
  }
}

TEST(NaturalCubicSpline, DerivativeMatchesFiniteDifference) {
  const Eigen::MatrixXd S = RandomSamples(30, 2, 2);
  NaturalCubicSpline sp;
  ASSERT_TRUE(sp.Fit(0.1, S, nullptr));
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> T(0.001, sp.duration() - 0.001);
  for (int i = 0; i < 200; ++i) {
    const double t = T(rng), h = 1e-7;
    double vp[2], vm[2], v[2], d[2];
    sp.Evaluate(t + h, vp, nullptr);
    sp.Evaluate(t - h, vm, nullptr);
    sp.Evaluate(t, v, d);
    for (int j = 0; j < 2; ++j) ASSERT_NEAR(d[j], (vp[j] - vm[j]) / (2 * h), 1e-6);
  }
}

// C2: the second derivative (by differencing the closed-form first derivative) is continuous across knots,
// and zero at both ends (natural).
TEST(NaturalCubicSpline, IsC2AndNatural) {
  const Eigen::MatrixXd S = RandomSamples(20, 1, 3);
  const double dt = 0.5;
  NaturalCubicSpline sp;
  ASSERT_TRUE(sp.Fit(dt, S, nullptr));
  auto second = [&](double t, double h) {
    double v, d1, d2;
    sp.Evaluate(t, &v, &d1);
    sp.Evaluate(t + h, &v, &d2);
    return (d2 - d1) / h;
  };
  for (int k = 1; k < 19; ++k) {
    const double t = k * dt, h = 1e-6;
    EXPECT_NEAR(second(t - 2 * h, h), second(t + h, h), 1e-3) << "knot " << k;
  }
  EXPECT_NEAR(second(1e-6, 1e-6), 0.0, 1e-3);
  EXPECT_NEAR(second(sp.duration() - 3e-6, 1e-6), 0.0, 1e-3);
}

TEST(NaturalCubicSpline, ReproducesLinearDataAndHoldsOutsideTheRange) {
  Eigen::MatrixXd S(10, 1);
  for (int k = 0; k < 10; ++k) S(k, 0) = 2.0 + 3.0 * k;
  NaturalCubicSpline sp;
  ASSERT_TRUE(sp.Fit(1.0, S, nullptr));
  double v, d;
  sp.Evaluate(4.3, &v, &d);
  EXPECT_NEAR(v, 2.0 + 3.0 * 4.3, 1e-12);
  EXPECT_NEAR(d, 3.0, 1e-12);
  sp.Evaluate(100.0, &v, &d);
  EXPECT_EQ(v, S(9, 0));
  EXPECT_EQ(d, 0.0);
}

TEST(NaturalCubicSpline, RejectsBadInput) {
  NaturalCubicSpline sp;
  std::string e;
  EXPECT_FALSE(sp.Fit(0.0, Eigen::MatrixXd::Zero(5, 1), &e));
  EXPECT_FALSE(sp.Fit(1.0, Eigen::MatrixXd::Zero(1, 1), &e));
  Eigen::MatrixXd S = Eigen::MatrixXd::Zero(5, 1);
  S(2, 0) = std::nan("");
  EXPECT_FALSE(sp.Fit(1.0, S, &e));
  EXPECT_NE(e.find("non-finite"), std::string::npos);
}

}  // namespace
}  // namespace vsplan
