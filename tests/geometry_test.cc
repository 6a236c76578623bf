#include "core/geometry.h"

#include <cmath>
#include <algorithm>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <Eigen/Geometry>

namespace vsplan {
namespace {

Eigen::Vector3d RandomAxis(std::mt19937_64& rng) {
  std::normal_distribution<double> g;
  Eigen::Vector3d u(g(rng), g(rng), g(rng));
  return u.normalized();
}

TEST(ThetaU, RoundTripOverRandomRotationsIncludingNearPi) {
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> angle(0.0, M_PI);
  double worst = 0.0;
  for (int i = 0; i < 2000; ++i) {
    double th = angle(rng);
    if (i % 4 == 1) th = M_PI - std::pow(10.0, -1.0 - 8.0 * angle(rng) / M_PI);  // 1e-1 .. 1e-9 from pi
    if (i % 4 == 2) th = std::pow(10.0, -1.0 - 8.0 * angle(rng) / M_PI);        // near 0
    const Eigen::Vector3d tu = th * RandomAxis(rng);
    const Eigen::Matrix3d R = ThetaUToRotation(tu);
    // Against Eigen's independent construction.
    const Eigen::Matrix3d Re = Eigen::AngleAxisd(th, tu.normalized()).toRotationMatrix();
    ASSERT_LT((R - Re).norm(), 1e-12) << "theta = " << th;
    const Eigen::Vector3d back = RotationToThetaU(R);
    ASSERT_LT((ThetaUToRotation(back) - R).norm(), 1e-9) << "theta = " << th;
    worst = std::max(worst, (back - tu).norm());
  }
  // theta-u itself is unique for theta < pi; the recovered vector matches to 1e-6 even 1e-9 rad from pi.
  EXPECT_LT(worst, 1e-6);
}

TEST(ThetaU, ExactlyPiAndIdentity) {
  const Eigen::Vector3d tu(0.0, M_PI, 0.0);
  const Eigen::Vector3d back = RotationToThetaU(ThetaUToRotation(tu));
  EXPECT_NEAR(back.norm(), M_PI, 1e-12);
  EXPECT_NEAR(std::abs(back.y()), M_PI, 1e-12);
  EXPECT_LT(RotationToThetaU(Eigen::Matrix3d::Identity()).norm(), 1e-15);
}

// d(theta u)/dt under dR/dt = R [w]x, by central finite differences: must equal Jr^{-1} w.
TEST(RightJacobian, MatchesFiniteDifferenceAndInverse) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> angle(1e-3, 3.0);
  for (int i = 0; i < 200; ++i) {
    const Eigen::Vector3d tu = angle(rng) * RandomAxis(rng);
    const Eigen::Vector3d w = RandomAxis(rng);
    const double h = 1e-6;
    const Eigen::Matrix3d R = ThetaUToRotation(tu);
    const Eigen::Vector3d tp = RotationToThetaU(R * ThetaUToRotation(h * w));
    const Eigen::Vector3d tm = RotationToThetaU(R * ThetaUToRotation(-h * w));
    const Eigen::Vector3d fd = (tp - tm) / (2 * h);
    ASSERT_LT((fd - RightJacobianSO3Inverse(tu) * w).norm(), 1e-6) << tu.transpose();
    ASSERT_LT((RightJacobianSO3(tu) * RightJacobianSO3Inverse(tu) - Eigen::Matrix3d::Identity()).norm(), 1e-12);
  }
}

// The paper's L_w^{-1} has +(theta/2) sinc^2(theta/2) [u]x; with our convention the sign is opposite.
TEST(RightJacobian, IsThePaperLwInverseWithTheOppositeSkewSign) {
  const Eigen::Vector3d u = Eigen::Vector3d(1, 2, -0.5).normalized();
  const double th = 1.3;
  const auto sinc = [](double x) { return std::sin(x) / x; };
  const Eigen::Matrix3d S = Skew(u);
  const Eigen::Matrix3d paper = Eigen::Matrix3d::Identity() + 0.5 * th * sinc(0.5 * th) * sinc(0.5 * th) * S +
                                (1 - sinc(th)) * S * S;
  const Eigen::Matrix3d ours = RightJacobianSO3(th * u);
  EXPECT_LT((ours - (paper - 2 * 0.5 * th * sinc(0.5 * th) * sinc(0.5 * th) * S)).norm(), 1e-12);
  EXPECT_GT((ours - paper).norm(), 0.1);
}

// Tc = M dY/dt: move the camera by a twist (camera frame) and difference Y.
TEST(MMatrix, MatchesFiniteDifferenceOfThePose) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  std::uniform_real_distribution<double> angle(1e-3, 3.0);
  for (double scale : {1.0, 0.35}) {
    for (int i = 0; i < 200; ++i) {
      Vector6d Y;
      Y << U(rng), U(rng), U(rng), angle(rng) * RandomAxis(rng);
      Vector6d Tc;
      for (int k = 0; k < 6; ++k) Tc(k) = U(rng);
      const double h = 1e-6;
      // The scaled state of an unknown target uses t / d*: the camera moves by v, t_d by R v / d*.
      Pose P = YToPose(Y);
      P.t *= scale;
      auto state = [&](const Pose& Q) {
        Vector6d y = PoseToY(Q);
        y.head<3>() /= scale;
        return y;
      };
      const Vector6d fd = (state(P * ExpTwist(Tc, h)) - state(P * ExpTwist(Tc, -h))) / (2 * h);
      const Matrix6d M = MMatrix(Y, scale);
      ASSERT_LT((M * fd - Tc).norm(), 1e-6) << "Y = " << Y.transpose();
      ASSERT_LT((M * MMatrixInverse(Y, scale) - Matrix6d::Identity()).norm(), 1e-12);
    }
  }
}

TEST(ExpTwist, IsTheExactFlowOfAConstantTwist) {
  // Compose many small steps (first-order) and compare with one exact step.
  Vector6d tw;
  tw << 0.1, -0.2, 0.3, 0.4, -0.5, 0.6;
  Pose acc;
  const int n = 100000;
  for (int i = 0; i < n; ++i) {
    const Vector6d d = tw / n;
    acc = acc * Pose{ThetaUToRotation(d.tail<3>()), d.head<3>()};
  }
  const Pose exact = ExpTwist(tw, 1.0);
  EXPECT_LT((acc.t - exact.t).norm(), 1e-5);
  EXPECT_LT((acc.R - exact.R).norm(), 1e-9);
}

TEST(Pose, CompositionAndInverse) {
  const Pose a = Pose::FromThetaU({0.1, 0.2, 0.3}, {0.3, -0.2, 1.0});
  const Pose b = Pose::FromThetaU({-0.4, 0.0, 0.9}, {1.0, 0.5, -0.7});
  const Eigen::Vector3d x(0.3, -0.1, 2.0);
  EXPECT_LT(((a * b).Apply(x) - a.Apply(b.Apply(x))).norm(), 1e-14);
  EXPECT_LT(((a * a.Inverse()).Matrix() - Eigen::Matrix4d::Identity()).norm(), 1e-14);
  EXPECT_LT((YToPose(PoseToY(a)).Matrix() - a.Matrix()).norm(), 1e-14);
}

// ThetaUTrig (one sin/cos for R, Jr and Jr^{-1}) against the separate functions, over random theta-u from
// 1e-9 rad to just below pi, including the small-angle series.
TEST(ThetaUTrig, AgreesWithTheSeparateFunctions) {
  std::mt19937_64 rng(41);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  for (int c = 0; c < 2000; ++c) {
    const double th = c % 4 == 0 ? std::pow(10.0, -9.0 + 5.0 * U(rng)) : (M_PI - 1e-6) * U(rng);
    const Eigen::Vector3d w = th * RandomAxis(rng);
    const ThetaUTrig t(w);
    ASSERT_LT((t.Rotation() - ThetaUToRotation(w)).norm(), 1e-14) << th;
    ASSERT_LT((t.RightJacobian() - RightJacobianSO3(w)).norm(), 1e-14) << th;
    ASSERT_LT((t.RightJacobianInverse() - RightJacobianSO3Inverse(w)).norm(), 1e-12 * std::max(1.0, 1.0 / (M_PI - th)))
        << th;
  }
}

}  // namespace
// The inline sin/cos of the robot's step Jacobian against libm: within 2 ulp of 1 (absolute; libm's own error
// is below an ulp) over the joint angles an arm takes and beyond, at the quadrant boundaries, and through the
// libm fallback for large and non-finite arguments.
TEST(Geometry, FastSinCosMatchesLibm) {
  constexpr double kPi = 3.14159265358979323846;
  std::mt19937_64 rng(13);
  std::uniform_real_distribution<double> angle(-40.0, 40.0);
  std::vector<double> xs = {0.0, -0.0, 1e-300, -1e-20, 1.0, kPi / 4, kPi / 2, kPi, 1.5 * kPi, 2 * kPi, -kPi / 2,
                            99999.0, 1e5, 1.5e5, -3e7, 1e300};
  for (int k = -30; k <= 30; ++k) {  // next to the multiples of pi/4 (the reduction's switch points)
    for (double e : {-1e-15, 0.0, 1e-15, 1e-9}) xs.push_back(k * kPi / 4 + e);
  }
  for (int i = 0; i < 200000; ++i) xs.push_back(angle(rng));
  double worst = 0.0;
  for (double x : xs) {
    double s, c;
    FastSinCos(x, &s, &c);
    worst = std::max({worst, std::abs(s - std::sin(x)), std::abs(c - std::cos(x))});
    ASSERT_LE(std::abs(s - std::sin(x)), 4.5e-16) << x;
    ASSERT_LE(std::abs(c - std::cos(x)), 4.5e-16) << x;
  }
  double s, c;
  FastSinCos(std::numeric_limits<double>::quiet_NaN(), &s, &c);
  EXPECT_TRUE(std::isnan(s) && std::isnan(c));
  FastSinCos(std::numeric_limits<double>::infinity(), &s, &c);
  EXPECT_TRUE(std::isnan(s) && std::isnan(c));
  RecordProperty("worst_abs_error", std::to_string(worst));
}

}  // namespace vsplan
