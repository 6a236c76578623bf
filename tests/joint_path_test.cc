// The joint path kernel (core/joint_path.h): the block-structured factor of an arm's Jacobian (two 3 x 3
// inverses) against the 6 x 6 LU, and the LU against Eigen's.

#include "core/joint_path.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <string>

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <gtest/gtest.h>

#include "core/robot.h"

namespace vsplan {
namespace {

RobotModel Make(const std::string& name) {
  RobotModel r;
  EXPECT_TRUE(MakeRobot(name, &r)) << name;
  return r;
}

Joints RandomInside(const RobotModel& r, std::mt19937_64* rng) {
  Joints q;
  for (int i = 0; i < 6; ++i) q(i) = std::uniform_real_distribution<double>(r.q_min()(i), r.q_max()(i))(*rng);
  return q;
}

double Rel(const Vector6d& a, const Vector6d& b) { return (a - b).norm() / std::max(1.0, b.norm()); }

TEST(JacobianStructure, OfTheShippedArmsAndOfAGeneralOne) {
  EXPECT_EQ(Make("viper850").jacobian_structure(), JacobianStructure::kSphericalWrist);
  EXPECT_EQ(Make("afma6").jacobian_structure(), JacobianStructure::kPrismaticBase);
  // viper850 with an offset wrist (a_5 != 0): no longer spherical.
  const RobotModel v = Make("viper850");
  std::array<DhJoint, 6> j = v.joints();
  j[4].a_m = 0.01;
  EXPECT_EQ(RobotModel("offset_wrist", j, v.hand_eye()).jacobian_structure(), JacobianStructure::kGeneral);
}

// The wrist centre that CameraJacobian reports: the linear part of each wrist column is w_k x r.
TEST(JacobianStructure, WristColumnsTurnAboutTheReportedCentre) {
  const RobotModel r = Make("viper850");
  std::mt19937_64 rng(5);
  for (int c = 0; c < 200; ++c) {
    const Joints q = RandomInside(r, &rng);
    Matrix6d J;
    Eigen::Vector3d wc;
    r.CameraJacobian(q, &J, &wc);
    EXPECT_EQ(J, r.CameraJacobian(q)) << c;  // the extra output changes nothing
    for (int k = 3; k < 6; ++k) {
      const Eigen::Vector3d w = J.block<3, 1>(3, k), v = J.block<3, 1>(0, k);
      EXPECT_LT((v - w.cross(wc)).norm(), 1e-14) << c << " column " << k;
    }
  }
}

// Both block forms against the LU on many seeded configurations: Solve, SolveTransposed and Hadamard's ratio
// agree to 1e-12 (relative) wherever the ratio is above 1e-3, and WellConditioned gives the same answer.
TEST(JacobianLu, BlockFactorAgreesWithTheLu) {
  for (const char* name : {"viper850", "afma6"}) {
    const RobotModel r = Make(name);
    std::mt19937_64 rng(41);
    std::uniform_real_distribution<double> U(-1.0, 1.0);
    int compared = 0, differ = 0;
    for (int c = 0; c < 5000; ++c) {
      const Joints q = RandomInside(r, &rng);
      Matrix6d J;
      Eigen::Vector3d wc;
      r.CameraJacobian(q, &J, &wc);
      JacobianLu lu, blocks;
      lu.Factor(J);
      blocks.Factor(J, r.jacobian_structure(), wc);
      const double ratio = lu.Ratio();
      ASSERT_NEAR(blocks.Ratio(), ratio, 1e-12 * std::max(1.0, ratio)) << name << " " << c;
      for (double min_ratio : {1e-6, 1e-3, 1e-2, 0.05}) {
        if (std::abs(ratio - min_ratio) > 1e-9) {
          ASSERT_EQ(blocks.WellConditioned(min_ratio), lu.WellConditioned(min_ratio)) << name << " " << c;
        }
      }
      if (ratio < 1e-3) continue;
      Vector6d b;
      for (int i = 0; i < 6; ++i) b(i) = U(rng);
      const Vector6d x = lu.Solve(b), xt = lu.SolveTransposed(b);
      ASSERT_LT(Rel(blocks.Solve(b), x), 1e-12) << name << " " << c << " q = " << q.transpose();
      differ += blocks.Solve(b) != x;  // a different computation, not the LU again
      ASSERT_LT(Rel(blocks.SolveTransposed(b), xt), 1e-12) << name << " " << c << " q = " << q.transpose();
      ASSERT_LT(Rel(J * blocks.Solve(b), b), 1e-12) << name << " " << c;
      ASSERT_LT(Rel(J.transpose() * blocks.SolveTransposed(b), b), 1e-12) << name << " " << c;
      ++compared;
    }
    EXPECT_GT(compared, 4000) << name;
    EXPECT_GT(differ, compared / 2) << name;
  }
}

// At the arms' known wrist singularities (viper q5 = 0, afma6 q5 = pi/2) both factors refuse the joint step.
TEST(JacobianLu, BlockFactorDetectsTheWristSingularitiesAsTheLuDoes) {
  struct Case {
    const char* name;
    Joints q;
  };
  Joints qv, qa;
  qv << 0.1, -0.8, 1.2, 0.3, 0.0, 0.2;
  qa << 0.05, -0.1, 0.1, 0.2, M_PI / 2.0, 0.1;
  for (const Case& k : {Case{"viper850", qv}, Case{"afma6", qa}}) {
    const RobotModel r = Make(k.name);
    Matrix6d J;
    Eigen::Vector3d wc;
    r.CameraJacobian(k.q, &J, &wc);
    JacobianLu lu, blocks;
    lu.Factor(J);
    blocks.Factor(J, r.jacobian_structure(), wc);
    EXPECT_LT(lu.Ratio(), 1e-12) << k.name;
    EXPECT_LT(blocks.Ratio(), 1e-12) << k.name;
    EXPECT_FALSE(lu.WellConditioned(1e-6)) << k.name;
    EXPECT_FALSE(blocks.WellConditioned(1e-6)) << k.name;
    Joints dq = Joints::Constant(7.0);
    EXPECT_FALSE(JointPathStep(blocks, Vector6d::Zero(), Vector6d::Ones(), 1e-6, 1.0, &dq)) << k.name;
    EXPECT_EQ(dq, Joints::Constant(7.0)) << k.name;
  }
}

// The LU against Eigen's PartialPivLU on random general matrices, and the
// permutation applied to the right-hand side (Solve) and to the result (SolveTransposed). The determinant's
// relative tolerance grows with the condition number, like the solves': case 169 (det 1.9e-6) differs by 7.6e-12
// relative in the sanitizer build, whose code rounds differently.
TEST(JacobianLu, AgreesWithEigenOnGeneralMatrices) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  for (int c = 0; c < 2000; ++c) {
    Matrix6d J;
    Vector6d b;
    for (int i = 0; i < 36; ++i) J(i) = U(rng);
    for (int i = 0; i < 6; ++i) b(i) = U(rng);
    const Eigen::PartialPivLU<Matrix6d> ref(J);
    const JacobianLu lu(J);
    const double scale = 1e-13 * J.norm() * ref.inverse().norm();
    ASSERT_LT(Rel(lu.Solve(b), ref.solve(b)), scale) << c;
    ASSERT_LT(Rel(lu.SolveTransposed(b), ref.transpose().solve(b)), scale) << c;
    ASSERT_NEAR(lu.Ratio() * std::sqrt([&] {
      double p = 1.0;
      for (int j = 0; j < 6; ++j) p *= J.col(j).squaredNorm();
      return p;
    }()), std::abs(ref.determinant()), std::max(1e-12, scale) * std::abs(ref.determinant())) << c;
  }
}

}  // namespace
}  // namespace vsplan
