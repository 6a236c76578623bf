#include "core/camera.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <random>

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <Eigen/QR>
#include <Eigen/SVD>

#include "core/interaction.h"

namespace vsplan {
namespace {

Camera SkewedCamera() {
  Camera c;
  c.au = 810.0;
  c.av = 790.0;
  c.auv = 3.5;
  c.u0 = 318.0;
  c.v0 = 243.0;
  return c;
}

TEST(Camera, PixelNormalisedRoundTripWithSkew) {
  const Camera c = SkewedCamera();
  const Eigen::Vector2d m(0.12, -0.07);
  const Eigen::Vector2d p = c.NormalisedToPixel(m);
  EXPECT_LT((c.PixelToNormalised(p) - m).norm(), 1e-15);
  const Eigen::Vector3d pk = c.K() * Eigen::Vector3d(m.x(), m.y(), 1.0);
  EXPECT_LT((pk.head<2>() - p).norm(), 1e-12);
}

TEST(Camera, MarginIsSignedDistanceToNearestBorder) {
  Camera c;
  EXPECT_DOUBLE_EQ(c.MarginPx({320, 240}), 240.0);
  EXPECT_DOUBLE_EQ(c.MarginPx({5, 240}), 5.0);
  EXPECT_DOUBLE_EQ(c.MarginPx({-3, 240}), -3.0);
  EXPECT_DOUBLE_EQ(c.MarginPx({320, 479}), 1.0);
}

TEST(Camera, WithErrorScalesEveryIntrinsic) {
  const Camera c = SkewedCamera().WithError(40.0);
  EXPECT_DOUBLE_EQ(c.au, 810.0 * 1.4);
  EXPECT_DOUBLE_EQ(c.auv, 3.5 * 1.4);
  EXPECT_DOUBLE_EQ(c.v0, 243.0 * 1.4);
}

TEST(Camera, InvalidIntrinsicsAreNamed) {
  Camera c;
  c.au = -1.0;
  std::string e;
  EXPECT_FALSE(c.IsValid(&e));
  EXPECT_NE(e.find("a_u"), std::string::npos);
}

// The pixel motion under a small camera twist (target fixed) must be L * twist.
TEST(Interaction, MatchesFiniteDifferenceOfTheProjection) {
  const Camera c = SkewedCamera();
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  for (int i = 0; i < 200; ++i) {
    Points3 X(3, 5);
    for (int j = 0; j < 5; ++j) X.col(j) = Eigen::Vector3d(0.3 * U(rng), 0.3 * U(rng), 0.8 + 0.5 * U(rng) + 0.5);
    const Pose cTo;  // the points are given in the camera frame
    Vector6d tw;
    for (int k = 0; k < 6; ++k) tw(k) = U(rng);
    const double h = 1e-6;
    ImageVec sp, sm, s;
    PointVec Z;
    ASSERT_TRUE(ProjectPoints(c, ExpTwist(tw, h).Inverse() * cTo, X, &sp, nullptr));
    ASSERT_TRUE(ProjectPoints(c, ExpTwist(tw, -h).Inverse() * cTo, X, &sm, nullptr));
    ASSERT_TRUE(ProjectPoints(c, cTo, X, &s, &Z));
    InteractionMat L;
    StackedInteraction(c, s, Z, &L);
    const ImageVec fd = (sp - sm) / (2 * h);
    ASSERT_LT((fd - L * tw).cwiseAbs().maxCoeff(), 1e-4) << "case " << i;  // pixels per unit twist
  }
}

// L^+ b by SVD of L with ViSP's threshold (singular values <= 1e-6 of the largest dropped): the reference.
Vector6d SvdPseudoInverseSolve(const InteractionMat& L, const ImageVec& b) {
  const Eigen::MatrixXd Ld = L;
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(Ld, Eigen::ComputeThinU | Eigen::ComputeThinV);
  svd.setThreshold(kPseudoInverseRelTol);
  return svd.solve(Eigen::VectorXd(b));
}

TEST(Interaction, PseudoInverseSolveAgreesWithSvdAndGivesTheMinimumNormSolutionWhenRankDeficient) {
  const Camera c;
  Points3 X(3, 4);
  X << -0.1, 0.1, 0.1, -0.1, -0.1, -0.1, 0.1, 0.1, 1.0, 1.1, 0.9, 1.0;
  ImageVec s;
  PointVec Z;
  ProjectPoints(c, Pose{}, X, &s, &Z);
  InteractionMat L;
  StackedInteraction(c, s, Z, &L);
  ImageVec b(8);
  b << 1, -2, 3, 0.5, -1, 2, 0.1, 0.3;
  Vector6d x;
  ASSERT_TRUE(PseudoInverseSolve(L, b, &x));
  const Eigen::MatrixXd Ld = L;
  const Eigen::VectorXd ref = Ld.completeOrthogonalDecomposition().solve(Eigen::VectorXd(b));
  EXPECT_LT((x - ref).norm(), 1e-9 * ref.norm());
  // One point repeated four times: rank 2 < 6. The minimum-norm least-squares twist, as the SVD gives it.
  Points3 Y(3, 4);
  for (int j = 0; j < 4; ++j) Y.col(j) = X.col(0);
  ProjectPoints(c, Pose{}, Y, &s, &Z);
  StackedInteraction(c, s, Z, &L);
  ASSERT_TRUE(PseudoInverseSolve(L, b, &x));
  const Vector6d svd = SvdPseudoInverseSolve(L, b);
  EXPECT_LT((x - svd).norm(), 1e-9 * svd.norm());
  // A zero L observes nothing: undefined.
  L.setZero();
  EXPECT_FALSE(PseudoInverseSolve(L, b, &x));
}

// The mean interaction matrix 0.5 (L(s) + L(s*)) of a square target facing the camera, the current image
// rotated by exactly 90 deg about the optical axis, has rank 4 (issue 10): its L^+ e is the minimum-norm twist
// (ViSP's SVD pseudo-inverse), not a refusal.
TEST(Interaction, MeanInteractionAtNinetyDegreesAboutTheOpticalAxisGivesTheMinimumNormTwist) {
  const Camera c;
  Points3 X(3, 4);
  X << -0.1, 0.1, 0.1, -0.1, -0.1, -0.1, 0.1, 0.1, 1.0, 1.0, 1.0, 1.0;
  Pose rot;
  rot.R = Eigen::AngleAxisd(0.5 * M_PI, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  ImageVec s_star, s;
  PointVec Z_star, Z;
  ASSERT_TRUE(ProjectPoints(c, Pose{}, X, &s_star, &Z_star));
  ASSERT_TRUE(ProjectPoints(c, rot, X, &s, &Z));
  InteractionMat L, L_star;
  StackedInteraction(c, s, Z, &L);
  StackedInteraction(c, s_star, Z_star, &L_star);
  const InteractionMat L_mean = 0.5 * (L + L_star);
  const Eigen::MatrixXd Ld = L_mean;
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(Ld);
  svd.setThreshold(kPseudoInverseRelTol);
  ASSERT_EQ(svd.rank(), 4);
  const ImageVec e = -(s - s_star);
  Vector6d x;
  ASSERT_TRUE(PseudoInverseSolve(L_mean, e, &x));
  const Vector6d ref = SvdPseudoInverseSolve(L_mean, e);
  EXPECT_LT((x - ref).norm(), 1e-9 * ref.norm()) << x.transpose() << " vs " << ref.transpose();
  EXPECT_GT(std::abs(x(5)), 0.1);  // it rotates about the optical axis
}

// The fast path (normal equations) and the rank-revealing path agree on well-conditioned systems.
TEST(Interaction, PseudoInverseSolveFastPathAgreesWithTheRankRevealingPath) {
  const Camera c = SkewedCamera();
  std::mt19937_64 rng(41);
  std::uniform_real_distribution<double> U(-0.3, 0.3), Zd(0.5, 2.0), B(-3.0, 3.0);
  for (int trial = 0; trial < 100; ++trial) {
    const int n = 4 + trial % 8;
    Points3 X(3, n);
    for (int j = 0; j < n; ++j) X.col(j) << U(rng), U(rng), Zd(rng);
    ImageVec s, b(2 * n);
    PointVec Z;
    ASSERT_TRUE(ProjectPoints(c, Pose{}, X, &s, &Z));
    for (int i = 0; i < 2 * n; ++i) b(i) = B(rng);
    InteractionMat L;
    StackedInteraction(c, s, Z, &L);
    Vector6d fast, slow;
    ASSERT_TRUE(PseudoInverseSolve(L, b, &fast));
    ASSERT_TRUE(RankRevealingSolve(L, b, &slow));
    ASSERT_LT((fast - slow).norm(), 1e-8 * std::max(1.0, slow.norm())) << "trial " << trial;
  }
}

// PseudoInverseSolve forms L^T L and L^T b by its own loops, in the order of Eigen 3.4's products with SSE2
// packets, and factors and solves them as Eigen's LDLT<Matrix6d> does (interaction.cc): the same bits as
// Eigen's expressions, so every closed-loop result is unchanged. Checked on interaction matrices of 1 to 32
// points and on random matrices whose entries span six decades (where any other order of summation shows),
// some with a column scaled down (pivoting, the rank-revealing fallback).
TEST(Interaction, PseudoInverseSolveFormsTheNormalEquationsBitForBitAsEigen) {
#if !EIGEN_VERSION_AT_LEAST(3, 4, 0) || EIGEN_VERSION_AT_LEAST(3, 4, 90)
  GTEST_SKIP() << "the order of summation is Eigen 3.4's";
#endif
  if (Eigen::internal::packet_traits<double>::size != 2) GTEST_SKIP() << "the order of summation is SSE2's";
  auto eigen_solve = [](const InteractionMat& L, const ImageVec& b, Vector6d* x) {
    const Matrix6d LtL = L.transpose() * L;
    const Vector6d Ltb = L.transpose() * b;
    Eigen::LDLT<Matrix6d> ldlt(LtL);
    if (ldlt.info() == Eigen::Success) {
      const auto d = ldlt.vectorD().cwiseAbs();
      if (d.minCoeff() > kNormalEquationsMinPivotRatio * d.maxCoeff()) {
        *x = ldlt.solve(Ltb);
        if (x->allFinite()) return true;
      }
    }
    return RankRevealingSolve(L, b, x);
  };
  const Camera c = SkewedCamera();
  std::mt19937_64 rng(97);
  std::uniform_real_distribution<double> U(-0.3, 0.3), Zd(0.5, 2.0), B(-3.0, 3.0);
  std::normal_distribution<double> G(0.0, 1.0);
  long compared = 0;
  for (int trial = 0; trial < 3200; ++trial) {
    const int n = 1 + trial % 32;
    InteractionMat L;
    ImageVec b(2 * n);
    if (trial % 2 == 0) {
      Points3 X(3, n);
      for (int j = 0; j < n; ++j) X.col(j) << U(rng), U(rng), Zd(rng);
      ImageVec s;
      PointVec Z;
      ASSERT_TRUE(ProjectPoints(c, Pose{}, X, &s, &Z));
      StackedInteraction(c, s, Z, &L);
    } else {
      L.resize(2 * n, 6);
      for (int i = 0; i < 2 * n; ++i) {
        for (int j = 0; j < 6; ++j) L(i, j) = G(rng) * std::pow(10.0, static_cast<int>(rng() % 6) - 2);
      }
    }
    if (trial % 5 == 1) L.col(trial % 6) *= 1e-5;  // ill-conditioned: pivoting, and the rank-revealing path
    for (int i = 0; i < 2 * n; ++i) b(i) = B(rng) * std::pow(10.0, static_cast<int>(rng() % 4) - 1);
    Vector6d ours = Vector6d::Zero(), eigen = Vector6d::Zero();
    const bool ok = PseudoInverseSolve(L, b, &ours);
    ASSERT_EQ(ok, eigen_solve(L, b, &eigen)) << "trial " << trial;
    if (!ok) continue;
    for (int i = 0; i < 6; ++i) {
      ASSERT_EQ(std::memcmp(&ours(i), &eigen(i), sizeof(double)), 0)
          << "trial " << trial << " (" << n << " points), component " << i << ": " << ours(i) << " vs " << eigen(i);
    }
    ++compared;
  }
  EXPECT_EQ(compared, 3000);  // all but the 200 of 1 or 2 points (fewer than 6 rows: refused by both)
}

// NormalEquations (the planner's row-by-row L^T L, fixed-size LDLT) against PseudoInverseSolve over seeded random
// well-posed systems of 4 to 9 points, and the same rank test on a rank-deficient one.
TEST(Interaction, NormalEquationsAgreeWithPseudoInverseSolve) {
  const Camera c;
  std::mt19937_64 rng(23);
  std::uniform_real_distribution<double> U(-0.3, 0.3), Zd(0.5, 2.0), B(-3.0, 3.0);
  for (int trial = 0; trial < 200; ++trial) {
    const int n = 4 + trial % 6;
    Points3 X(3, n);
    for (int j = 0; j < n; ++j) X.col(j) << U(rng), U(rng), Zd(rng);
    ImageVec s, b(2 * n);
    PointVec Z;
    ASSERT_TRUE(ProjectPoints(c, Pose{}, X, &s, &Z));
    for (int i = 0; i < 2 * n; ++i) b(i) = B(rng);
    InteractionMat L;
    StackedInteraction(c, s, Z, &L);
    Vector6d ref, x;
    ASSERT_TRUE(PseudoInverseSolve(L, b, &ref));
    NormalEquations ne;
    for (int r = 0; r < 2 * n; ++r) ne.Add(L.row(r), b(r));
    ASSERT_TRUE(ne.Solve(&x));
    ASSERT_LT((x - ref).norm(), 1e-9 * std::max(1.0, ref.norm())) << "trial " << trial;
  }
  Points3 Y(3, 4);
  for (int j = 0; j < 4; ++j) Y.col(j) << 0.1, -0.1, 1.0;  // one point four times: rank 2
  ImageVec s;
  PointVec Z;
  ASSERT_TRUE(ProjectPoints(c, Pose{}, Y, &s, &Z));
  InteractionMat L;
  StackedInteraction(c, s, Z, &L);
  NormalEquations ne;
  for (int r = 0; r < 8; ++r) ne.Add(L.row(r), 1.0);
  Vector6d x;
  EXPECT_FALSE(ne.Solve(&x));
}

}  // namespace
}  // namespace vsplan
