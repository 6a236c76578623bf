#include "core/certificate.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <random>

#include <gtest/gtest.h>

namespace vsplan {
namespace {

// Dense sampling of one segment of one component: 1e5 + 1 points including both ends.
void DenseRange(const NaturalCubicSpline& sp, int k, int j, double* lo, double* hi) {
  constexpr int kDense = 100000;
  double c[4];
  sp.SegmentCoefficients(k, j, c);
  *lo = std::numeric_limits<double>::infinity();
  *hi = -*lo;
  for (int i = 0; i <= kDense; ++i) {
    const double tau = sp.dt() * i / kDense;
    const double v = ((c[3] * tau + c[2]) * tau + c[1]) * tau + c[0];
    *lo = std::min(*lo, v);
    *hi = std::max(*hi, v);
  }
}

// Random image-like splines (pixel values, control-period knots): on every segment the exact range is never
// inside the dense one (it is exact, not a sample) and is within 1e-9 px of it. The dense sampling itself is
// only that accurate where the curve is smooth: between two of its points (spacing d) it misses an extremum
// by at most max|f''| d^2 / 8, which for the wild trials (a sample anywhere in the image every 0.04 s,
// |f''| up to 1e6 px/s^2) is a few 1e-9 px; there the tolerance is that bound.
TEST(Certificate, SegmentRangeMatchesDenseSamplingOnRandomSplines) {
  std::mt19937 rng(15);
  std::uniform_real_distribution<double> U(0.0, 640.0), J(-2.0, 2.0);
  int segments = 0;
  for (int trial = 0; trial < 6; ++trial) {
    const int N = 4 + trial * 3;
    Eigen::MatrixXd S(N, 2);
    for (int k = 0; k < N; ++k) {
      // Smooth paths with jitter and some wild ones (large jumps between samples).
      S(k, 0) = (trial % 2 == 0) ? 320.0 + 200.0 * std::sin(0.3 * k + trial) + J(rng) : U(rng);
      S(k, 1) = (trial % 2 == 0) ? 240.0 + 150.0 * std::cos(0.25 * k) + J(rng) : U(rng);
    }
    NaturalCubicSpline sp;
    ASSERT_TRUE(sp.Fit(0.04, S, nullptr));
    for (int j = 0; j < 2; ++j) {
      for (int k = 0; k + 1 < N; ++k) {
        double c[4], lo, hi, dlo, dhi;
        sp.SegmentCoefficients(k, j, c);
        CubicRange(c, sp.dt(), &lo, &hi);
        DenseRange(sp, k, j, &dlo, &dhi);
        EXPECT_LE(lo, dlo + 1e-12) << "trial " << trial << " segment " << k;
        EXPECT_GE(hi, dhi - 1e-12) << "trial " << trial << " segment " << k;
        const double f2 = std::max(std::abs(2.0 * c[2]), std::abs(2.0 * c[2] + 6.0 * c[3] * sp.dt()));
        const double d = sp.dt() / 100000.0;
        const double tol = std::max(1e-9, f2 * d * d / 8.0);
        if (trial % 2 == 0) {
          EXPECT_EQ(tol, 1e-9) << "a smooth trial is checked to 1e-9 px";
        }
        EXPECT_NEAR(lo, dlo, tol) << "trial " << trial << " segment " << k;
        EXPECT_NEAR(hi, dhi, tol) << "trial " << trial << " segment " << k;
        ++segments;
      }
    }
  }
  EXPECT_GT(segments, 100);
}

// The spline's extremes as the certificate first computed them: every root of the derivative by the stable
// quadratic formula, then those inside the segment. ComponentExtremes now skips the divisions whose quotient
// cannot be inside; the extremes and where they are must stay the same bit for bit.
void ExtremesWithEveryRoot(const NaturalCubicSpline& sp, int j, double* lo, double* hi, double* t_lo) {
  *lo = std::numeric_limits<double>::infinity();
  *hi = -*lo;
  const double h = sp.dt();
  auto cubic = [](const double c[4], double tau) { return ((c[3] * tau + c[2]) * tau + c[1]) * tau + c[0]; };
  auto visit = [&](double v, double t) {
    if (v < *lo) {
      *lo = v;
      *t_lo = t;
    }
    if (v > *hi) *hi = v;
  };
  for (int k = 0; k + 1 < sp.n_samples(); ++k) {
    double c[4];
    sp.SegmentCoefficients(k, j, c);
    visit(cubic(c, 0.0), k * h);
    visit(cubic(c, h), k * h + h);
    const double a = 3.0 * c[3], b = 2.0 * c[2], cc = c[1];
    const double scale = std::max({std::abs(a), std::abs(b), std::abs(cc)});
    double r[2];
    int nr = 0;
    if (!(scale > 0.0)) {
      nr = 0;
    } else if (std::abs(a) <= 1e-14 * scale) {
      if (b != 0.0) r[nr++] = -cc / b;
    } else {
      const double disc = b * b - 4.0 * a * cc;
      if (disc >= 0.0) {
        const double q = -0.5 * (b + std::copysign(std::sqrt(disc), b));
        if (q == 0.0) {
          r[nr++] = 0.0;
        } else {
          r[nr++] = q / a;
          r[nr++] = cc / q;
        }
      }
    }
    for (int i = 0; i < nr; ++i) {
      if (r[i] > 0.0 && r[i] < h) visit(cubic(c, r[i]), k * h + r[i]);
    }
  }
}

TEST(Certificate, ExtremesAreThoseOfEveryRootBitForBit) {
  std::mt19937 rng(77);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  long segments = 0;
  for (int trial = 0; trial < 400; ++trial) {
    const int N = 2 + trial % 60, D = 1 + trial % 3;
    const double dt = trial % 2 == 0 ? 0.04 : 1e-3 * (1 + trial % 7);
    Eigen::MatrixXd S(N, D);
    for (int k = 0; k < N; ++k) {
      for (int j = 0; j < D; ++j) {
        // Smooth (extrema near knots and mid-segment), wild, and flat stretches (zero derivatives).
        const double smooth = 300.0 * std::sin(0.3 * k + j + 0.1 * trial) + 320.0;
        S(k, j) = trial % 3 == 0 ? smooth : trial % 3 == 1 ? 640.0 * (0.5 + 0.5 * U(rng)) : std::round(smooth / 50.0) * 50.0;
      }
    }
    NaturalCubicSpline sp;
    ASSERT_TRUE(sp.Fit(dt, S, nullptr));
    for (int j = 0; j < D; ++j) {
      double lo, hi, ref_lo, ref_hi, ref_t_lo = 0.0;
      SplineRange(sp, j, &lo, &hi);
      ExtremesWithEveryRoot(sp, j, &ref_lo, &ref_hi, &ref_t_lo);
      ASSERT_EQ(std::memcmp(&lo, &ref_lo, sizeof lo), 0) << "trial " << trial << " component " << j;
      ASSERT_EQ(std::memcmp(&hi, &ref_hi, sizeof hi), 0) << "trial " << trial << " component " << j;
    }
    if (D >= 2) {  // where: the time of the smallest margin (an image of D / 2 points in a 640 x 640 image)
      Camera cam;
      cam.width_px = 640;
      cam.height_px = 640;
      const CurveMinimum m = ReferenceMinMarginPx(sp, cam);
      double best = std::numeric_limits<double>::infinity(), best_t = 0.0;
      for (int j = 0; j < D; ++j) {
        double lo, hi, t_lo = 0.0;
        ExtremesWithEveryRoot(sp, j, &lo, &hi, &t_lo);
        if (lo < best) {
          best = lo;
          best_t = t_lo;
        }
      }
      if (m.value == best) {
        EXPECT_EQ(m.t_s, best_t) << "trial " << trial;
      }
    }
    segments += (N - 1) * D;
  }
  EXPECT_GT(segments, 10000);
}

TEST(Certificate, SegmentCoefficientsReproduceEvaluate) {
  Eigen::MatrixXd S(7, 3);
  S << 1, 2, 3, 4, 0, 1, 2, 5, -1, 0, 0, 0, 3, 3, 3, 7, -2, 1, 1, 1, 1;
  NaturalCubicSpline sp;
  ASSERT_TRUE(sp.Fit(0.3, S, nullptr));
  for (double t = 0.0; t < sp.duration(); t += 0.01) {
    double v[3];
    sp.Evaluate(t, v, nullptr);
    const int k = std::min(5, static_cast<int>(std::floor(t / 0.3)));
    for (int j = 0; j < 3; ++j) {
      double c[4];
      sp.SegmentCoefficients(k, j, c);
      const double tau = t - k * 0.3;
      EXPECT_NEAR(((c[3] * tau + c[2]) * tau + c[1]) * tau + c[0], v[j], 1e-12);
    }
  }
}

TEST(Certificate, CubicRangeOfKnownCubics) {
  double lo, hi;
  const double c1[4] = {0.0, -3.0, 0.0, 1.0};  // tau^3 - 3 tau: min -2 at tau = 1 over [0, 2], max 2 at 2
  CubicRange(c1, 2.0, &lo, &hi);
  EXPECT_DOUBLE_EQ(lo, -2.0);
  EXPECT_DOUBLE_EQ(hi, 2.0);
  const double c2[4] = {1.0, 0.0, -1.0, 0.0};  // 1 - tau^2 on [0, 1]: a quadratic (c3 = 0)
  CubicRange(c2, 1.0, &lo, &hi);
  EXPECT_DOUBLE_EQ(lo, 0.0);
  EXPECT_DOUBLE_EQ(hi, 1.0);
  const double c3[4] = {5.0, 0.0, 0.0, 0.0};  // constant: the derivative is identically zero
  CubicRange(c3, 1.0, &lo, &hi);
  EXPECT_DOUBLE_EQ(lo, 5.0);
  EXPECT_DOUBLE_EQ(hi, 5.0);
}

// The samples are all inside the image (margin >= 2 px), but the natural spline through a sharp turn near the
// left border overshoots it: the sampled check passes, the certificate catches the excursion.
TEST(Certificate, CatchesAnOvershootingSplineWhoseSamplesAreInside) {
  Camera cam;  // 640 x 480
  Eigen::MatrixXd S(6, 2);
  // u comes in fast, stays at 2 px for one period and leaves: the spline dips below 0 between the two.
  S << 300, 240, 150, 240, 2, 240, 2, 240, 150, 240, 300, 240;
  NaturalCubicSpline sp;
  ASSERT_TRUE(sp.Fit(0.04, S, nullptr));
  double sampled = std::numeric_limits<double>::infinity();
  for (int k = 0; k < S.rows(); ++k) {
    ImageVec s(2);
    s << S(k, 0), S(k, 1);
    sampled = std::min(sampled, cam.MinMarginPx(s));
  }
  EXPECT_GE(sampled, 2.0);
  const CurveMinimum m = ReferenceMinMarginPx(sp, cam);
  EXPECT_LT(m.value, -kPlanMarginTolerancePx);
  EXPECT_EQ(m.index, 0);
  EXPECT_GT(m.t_s, 0.08);  // strictly between the third and the fourth sample
  EXPECT_LT(m.t_s, 0.12);
  EXPECT_GT(std::abs(std::fmod(m.t_s, 0.04)), 1e-6);

  RunSummary sum;
  const std::string note = CertifyReference(sp, {}, cam, nullptr, &sum);
  EXPECT_EQ(sum.reference_check, ReferenceCheck::kLeavesImage);
  EXPECT_DOUBLE_EQ(sum.reference_min_margin_px, m.value);
  EXPECT_TRUE(std::isnan(sum.reference_min_joint_margin));
  EXPECT_NE(note.find("leaves the image between samples"), std::string::npos) << note;

  // The dense check agrees with the certificate's value.
  double dense = std::numeric_limits<double>::infinity();
  for (int i = 0; i <= 500000; ++i) {
    double v[2];
    sp.Evaluate(sp.duration() * i / 500000.0, v, nullptr);
    ImageVec s(2);
    s << v[0], v[1];
    dense = std::min(dense, cam.MinMarginPx(s));
  }
  EXPECT_NEAR(dense, m.value, 1e-6);
}

TEST(Certificate, ReferenceInsideIsOk) {
  Camera cam;
  Eigen::MatrixXd S(5, 4);
  for (int k = 0; k < 5; ++k) S.row(k) << 100 + 10 * k, 100, 300, 200 + 5 * k;
  NaturalCubicSpline sp;
  ASSERT_TRUE(sp.Fit(0.04, S, nullptr));
  RunSummary sum;
  EXPECT_EQ(CertifyReference(sp, {}, cam, nullptr, &sum), "");
  EXPECT_EQ(sum.reference_check, ReferenceCheck::kOk);
  EXPECT_NEAR(sum.reference_min_margin_px, 100.0, 1e-9);
}

// A joint path whose samples are inside the range while its spline crosses a limit.
TEST(Certificate, CatchesAJointSplineBeyondALimit) {
  RobotModel robot;
  ASSERT_TRUE(MakeRobot("viper850", &robot));
  const Joints qmin = robot.q_min(), qmax = robot.q_max();
  std::vector<Joints> q(6, 0.5 * (qmin + qmax));
  const double r0 = qmax(0) - qmin(0);
  const double u[6] = {0.5, 0.2, 0.001, 0.001, 0.2, 0.5};  // fraction of the range from q_min
  for (int k = 0; k < 6; ++k) q[k](0) = qmin(0) + u[k] * r0;
  Camera cam;
  Eigen::MatrixXd S(6, 2);
  for (int k = 0; k < 6; ++k) S.row(k) << 320, 240;
  NaturalCubicSpline sp;
  ASSERT_TRUE(sp.Fit(0.04, S, nullptr));
  RunSummary sum;
  const std::string note = CertifyReference(sp, q, cam, &robot, &sum);
  for (const auto& qk : q) EXPECT_GE(robot.MinJointMargin(qk), 0.0);
  EXPECT_EQ(sum.reference_check, ReferenceCheck::kJointLimit) << note;
  EXPECT_LT(sum.reference_min_joint_margin, -kPlanJointMarginTolerance);
  EXPECT_NE(note.find("joint 1"), std::string::npos) << note;
}

}  // namespace
}  // namespace vsplan
