// Tests for core/robot.h: the shipped models, forward kinematics, the camera-frame Jacobian, inverse
// kinematics and the joint-limit helpers. Models and home configurations are documented in docs/robots.md.
#include "core/robot.h"

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <Eigen/SVD>
#include <gtest/gtest.h>

#include "core/geometry.h"

namespace vsplan {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Home configurations of docs/robots.md.
Joints ViperHome() {
  Joints q;
  q << 0.0, -kPi / 4.0, kPi, 0.0, kPi / 4.0, 0.0;
  return q;
}
Joints Afma6Home() {
  Joints q;
  q << 0.0, 0.0, 0.0, 0.0, kPi / 4.0, 0.0;
  return q;
}
Joints Home(const RobotModel& r) { return r.name() == "viper850" ? ViperHome() : Afma6Home(); }

RobotModel Make(const std::string& name) {
  RobotModel r;
  EXPECT_TRUE(MakeRobot(name, &r)) << name;
  return r;
}

Joints RandomInside(const RobotModel& r, std::mt19937* rng) {
  Joints q;
  for (int i = 0; i < 6; ++i) {
    std::uniform_real_distribution<double> u(r.q_min()(i), r.q_max()(i));
    q(i) = u(*rng);
  }
  return q;
}

Eigen::Vector3d Vee(const Eigen::Matrix3d& S) {
  const Eigen::Matrix3d A = 0.5 * (S - S.transpose());
  return {A(2, 1), A(0, 2), A(1, 0)};
}

double PoseDistance(const Pose& a, const Pose& b) {
  return std::max((a.R - b.R).cwiseAbs().maxCoeff(), (a.t - b.t).cwiseAbs().maxCoeff());
}

Eigen::Matrix3d RotZ(double a) { return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitZ()).toRotationMatrix(); }

// Central finite difference of CameraPose: column i is (R^T dt/dq_i, vee(R^T dR/dq_i)), the camera-frame twist
// per unit joint rate under the convention dt/dt = R v, dR/dt = R [w]x.
Matrix6d NumericJacobian(const RobotModel& r, const Joints& q, double h) {
  const Pose P = r.CameraPose(q);
  Matrix6d J;
  for (int i = 0; i < 6; ++i) {
    Joints qp = q, qm = q;
    qp(i) += h;
    qm(i) -= h;
    const Pose Pp = r.CameraPose(qp), Pm = r.CameraPose(qm);
    J.block<3, 1>(0, i) = P.R.transpose() * (Pp.t - Pm.t) / (2.0 * h);
    J.block<3, 1>(3, i) = Vee(P.R.transpose() * (Pp.R - Pm.R) / (2.0 * h));
  }
  return J;
}

double MinSingularValue(const Matrix6d& J) {
  Eigen::JacobiSVD<Matrix6d> svd(J);
  return svd.singularValues()(5);
}

// ---------------------------------------------------------------------------------------------------------
// Model registry and validation

TEST(RobotRegistry, ShipsBothModelsAndTheyAreValid) {
  const std::vector<std::string> names = RobotNames();
  ASSERT_EQ(names.size(), 2u);
  EXPECT_EQ(names[0], "viper850");
  EXPECT_EQ(names[1], "afma6");
  for (const auto& n : names) {
    RobotModel r;
    ASSERT_TRUE(MakeRobot(n, &r)) << n;
    EXPECT_EQ(r.name(), n);
    std::string err;
    EXPECT_TRUE(r.IsValid(&err)) << n << ": " << err;
  }
}

TEST(RobotRegistry, RejectsUnknownNamesAndNullOutput) {
  RobotModel r = Make("viper850");
  EXPECT_FALSE(MakeRobot("puma560", &r));
  EXPECT_FALSE(MakeRobot("", &r));
  EXPECT_FALSE(MakeRobot("Viper850", &r));  // names are case-sensitive
  EXPECT_EQ(r.name(), "viper850");          // untouched on failure
  EXPECT_FALSE(MakeRobot("viper850", nullptr));
}

TEST(RobotRegistry, PublishedJointLimits) {
  const RobotModel v = Make("viper850");
  Joints lo, hi;
  lo << -2.9671, -3.3161, -0.5061, -3.3161, -2.0944, -6.2832;
  hi << 2.9671, 0.7854, 4.4680, 3.3161, 2.0944, 6.2832;
  EXPECT_EQ(v.q_min(), lo);
  EXPECT_EQ(v.q_max(), hi);
  const RobotModel a = Make("afma6");
  lo << -0.6501, -0.6001, -0.5001, -2.7301, -0.1001, -1.5901;
  hi << 0.7001, 0.5201, 0.4601, 2.7301, 2.4801, 1.5901;
  EXPECT_EQ(a.q_min(), lo);
  EXPECT_EQ(a.q_max(), hi);
  for (int i = 0; i < 6; ++i) {
    EXPECT_EQ(v.joints()[static_cast<size_t>(i)].type, JointType::kRevolute);
    EXPECT_EQ(a.joints()[static_cast<size_t>(i)].type, i < 3 ? JointType::kPrismatic : JointType::kRevolute);
  }
}

TEST(RobotValidity, RejectsSwappedOrEqualLimitsNamingTheJoint) {
  const RobotModel good = Make("viper850");
  std::array<DhJoint, 6> j = good.joints();
  std::swap(j[4].q_min, j[4].q_max);
  RobotModel bad("swapped", j, good.hand_eye());
  std::string err;
  EXPECT_FALSE(bad.IsValid(&err));
  EXPECT_NE(err.find("joint 5: q_max must be > q_min"), std::string::npos) << err;
  EXPECT_NE(err.find("2.0944"), std::string::npos) << err;

  j = good.joints();
  j[0].q_max = j[0].q_min;
  EXPECT_FALSE(RobotModel("equal", j, good.hand_eye()).IsValid(&err));
  EXPECT_NE(err.find("joint 1:"), std::string::npos) << err;

  j = good.joints();
  j[2].a_m = std::nan("");
  EXPECT_FALSE(RobotModel("nan", j, good.hand_eye()).IsValid(&err));
  EXPECT_NE(err.find("joint 3:"), std::string::npos) << err;

  EXPECT_FALSE(bad.IsValid(nullptr));  // a null error pointer is allowed
}

TEST(RobotValidity, RejectsNonRigidHandEyeAndDefaultModel) {
  RobotModel r = Make("afma6");
  Pose flange_T_camera = r.hand_eye();
  flange_T_camera.R(0, 0) *= 1.01;
  r.set_hand_eye(flange_T_camera);
  std::string err;
  EXPECT_FALSE(r.IsValid(&err));
  EXPECT_NE(err.find("hand-eye"), std::string::npos) << err;
  flange_T_camera.R = -Eigen::Matrix3d::Identity();  // orthogonal but a reflection
  r.set_hand_eye(flange_T_camera);
  EXPECT_FALSE(r.IsValid(&err));
  EXPECT_FALSE(RobotModel().IsValid(&err));
}

// ---------------------------------------------------------------------------------------------------------
// Forward kinematics, hand-computed cases

TEST(RobotForwardKinematics, ViperAtZeroMatchesHandComputation) {
  // q = 0: upper arm along +x_0, forearm up, flange z up, flange rotation = I. Flange origin
  // (a1 + a2 - a3, 0, d1 + d4 + d6) = (0.075 + 0.365 - 0.090, 0, 0.335 + 0.405 + 0.080).
  const RobotModel v = Make("viper850");
  const Pose flange = v.CameraPose(Joints::Zero()) * v.hand_eye().Inverse();
  EXPECT_NEAR((flange.R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff(), 0.0, 1e-15);
  EXPECT_NEAR((flange.t - Eigen::Vector3d(0.350, 0.0, 0.820)).cwiseAbs().maxCoeff(), 0.0, 1e-15);
  // Camera: 3 cm along flange y, 5 cm along flange z.
  const Pose cam = v.CameraPose(Joints::Zero());
  EXPECT_NEAR((cam.t - Eigen::Vector3d(0.350, 0.030, 0.870)).cwiseAbs().maxCoeff(), 0.0, 1e-15);
}

TEST(RobotForwardKinematics, ViperWristCentreAndBaseYaw) {
  const RobotModel v = Make("viper850");
  std::mt19937 rng(11);
  for (int k = 0; k < 20; ++k) {
    Joints q = RandomInside(v, &rng);
    // The wrist centre (flange origin - d6 * flange z) does not depend on q4, q5, q6 and, in the x-z plane of
    // joint 1, is (a1 + a2 cos q2 - a3 cos q23 + d4 sin q23, d1 - a2 sin q2 + a3 sin q23 + d4 cos q23).
    auto wrist = [&v](const Joints& qq) {
      const Pose f = v.CameraPose(qq) * v.hand_eye().Inverse();
      return Eigen::Vector3d(f.t - 0.080 * f.R.col(2));
    };
    Joints q2 = q;
    q2.tail<3>() = RandomInside(v, &rng).tail<3>();
    EXPECT_NEAR((wrist(q) - wrist(q2)).norm(), 0.0, 1e-14);
    const double q23 = q(1) + q(2);
    const double r = 0.075 + 0.365 * std::cos(q(1)) - 0.090 * std::cos(q23) + 0.405 * std::sin(q23);
    const double z = 0.335 - 0.365 * std::sin(q(1)) + 0.090 * std::sin(q23) + 0.405 * std::cos(q23);
    const Eigen::Vector3d expected(r * std::cos(q(0)), r * std::sin(q(0)), z);
    EXPECT_NEAR((wrist(q) - expected).norm(), 0.0, 1e-14);
    // Joint 1 rotates the whole arm about the base z axis.
    Joints q0 = q;
    q0(0) = 0.0;
    const Pose rotated = Pose{RotZ(q(0)), Eigen::Vector3d::Zero()} * v.CameraPose(q0);
    EXPECT_NEAR(PoseDistance(rotated, v.CameraPose(q)), 0.0, 1e-14);
  }
}

TEST(RobotForwardKinematics, GantryPrismaticJointsTranslateAlongBaseAxes) {
  // Base = DH frame 0 of the gantry: q1 moves along z_0, q2 along x_0, q3 along y_0 (docs/robots.md), and they
  // do not change the camera orientation.
  const RobotModel a = Make("afma6");
  std::mt19937 rng(5);
  const Eigen::Vector3d axis[3] = {Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY()};
  for (int k = 0; k < 10; ++k) {
    const Joints q = RandomInside(a, &rng);
    const Pose P = a.CameraPose(q);
    for (int i = 0; i < 3; ++i) {
      Joints q2 = q;
      const double dq = 0.1234 * (i + 1) * (k % 2 == 0 ? 1.0 : -1.0);
      q2(i) += dq;
      const Pose P2 = a.CameraPose(q2);
      EXPECT_NEAR((P2.t - P.t - dq * axis[i]).cwiseAbs().maxCoeff(), 0.0, 1e-14) << "joint " << i + 1;
      EXPECT_NEAR((P2.R - P.R).cwiseAbs().maxCoeff(), 0.0, 1e-15) << "joint " << i + 1;
    }
  }
}

TEST(RobotForwardKinematics, GantryWristMatchesHandComputation) {
  // In the gantry frame G (X_G = z_0, Y_G = x_0, Z_G = y_0) the flange origin is (q1 + L c4, q2 + L s4, q3)
  // with the wrist offset L = 0.1 m along the q5 axis, and the q6 axis is Rz(q4) (0, cos q5, sin q5).
  const RobotModel a = Make("afma6");
  std::mt19937 rng(6);
  for (int k = 0; k < 20; ++k) {
    const Joints q = RandomInside(a, &rng);
    const Pose f = a.CameraPose(q) * a.hand_eye().Inverse();
    const Eigen::Vector3d tG(f.t.z(), f.t.x(), f.t.y());
    const Eigen::Vector3d zG(f.R(2, 2), f.R(0, 2), f.R(1, 2));
    const double c4 = std::cos(q(3)), s4 = std::sin(q(3)), c5 = std::cos(q(4)), s5 = std::sin(q(4));
    EXPECT_NEAR((tG - Eigen::Vector3d(q(0) + 0.1 * c4, q(1) + 0.1 * s4, q(2))).norm(), 0.0, 1e-14);
    EXPECT_NEAR((zG - Eigen::Vector3d(-s4 * c5, c4 * c5, s5)).norm(), 0.0, 1e-14);
  }
}

TEST(RobotForwardKinematics, HomeCamerasLookDown) {
  // viper850: optical axis along -z_0 (base z is up). afma6: optical axis along +Z_G = +y_0 (Z_G points down).
  const RobotModel v = Make("viper850");
  const Pose pv = v.CameraPose(ViperHome());
  EXPECT_NEAR((pv.R.col(2) - Eigen::Vector3d(0, 0, -1)).norm(), 0.0, 1e-12);
  EXPECT_GT(pv.t.z(), 0.2);
  const RobotModel a = Make("afma6");
  const Pose pa = a.CameraPose(Afma6Home());
  EXPECT_NEAR((pa.R.col(2) - Eigen::Vector3d(0, 1, 0)).norm(), 0.0, 1e-12);
}

// ---------------------------------------------------------------------------------------------------------
// Camera Jacobian

void CheckJacobianAgainstFiniteDifferences(const RobotModel& r, unsigned seed) {
  std::mt19937 rng(seed);
  double worst = 0.0;
  for (int k = 0; k < 60; ++k) {
    const Joints q = RandomInside(r, &rng);
    const Matrix6d err = r.CameraJacobian(q) - NumericJacobian(r, q, 1e-6);
    worst = std::max(worst, err.cwiseAbs().maxCoeff());
    ASSERT_LT(err.cwiseAbs().maxCoeff(), 1e-6) << r.name() << " at q = " << q.transpose() << "\n" << err;
  }
  EXPECT_LT(worst, 1e-6);
}

TEST(RobotJacobian, MatchesFiniteDifferencesViper850) { CheckJacobianAgainstFiniteDifferences(Make("viper850"), 1); }

TEST(RobotJacobian, MatchesFiniteDifferencesAfma6) { CheckJacobianAgainstFiniteDifferences(Make("afma6"), 2); }

TEST(RobotJacobian, MatchesFiniteDifferencesWithGeneralHandEye) {
  // A hand-eye with a large rotation and offset exercises the base-to-camera rotation of the twist.
  for (const auto& n : RobotNames()) {
    RobotModel r = Make(n);
    r.set_hand_eye(Pose::FromThetaU(Eigen::Vector3d(0.07, -0.12, 0.2), Eigen::Vector3d(0.9, -1.7, 0.4)));
    CheckJacobianAgainstFiniteDifferences(r, 3);
  }
}

TEST(RobotJacobian, ViperLastColumnIsHandComputed) {
  // q6 turns the flange about its z axis, which is the camera's optical axis; the camera origin sits 3 cm along
  // flange y = camera y, so w = (0, 0, 1) and v = w x (0, 0.03, 0) = (-0.03, 0, 0) in the camera frame.
  const RobotModel v = Make("viper850");
  std::mt19937 rng(9);
  for (int k = 0; k < 5; ++k) {
    const Matrix6d J = v.CameraJacobian(RandomInside(v, &rng));
    Vector6d expected;
    expected << -0.03, 0.0, 0.0, 0.0, 0.0, 1.0;
    EXPECT_NEAR((J.col(5) - expected).norm(), 0.0, 1e-14);
  }
}

TEST(RobotJacobian, NotSingularAtHome) {
  for (const auto& n : RobotNames()) {
    const RobotModel r = Make(n);
    const Joints q = Home(r);
    EXPECT_TRUE(r.WithinLimits(q)) << n;
    EXPECT_GT(r.MinJointMargin(q), 0.2) << n;
    EXPECT_GT(MinSingularValue(r.CameraJacobian(q)), 0.1) << n;
  }
}

TEST(RobotJacobian, DetectsKnownWristSingularities) {
  // The check above can fail: with the roll axes aligned (viper q5 = 0, afma6 q5 = pi/2) J is singular.
  const RobotModel v = Make("viper850");
  Joints q = ViperHome();
  q(4) = 0.0;
  EXPECT_LT(MinSingularValue(v.CameraJacobian(q)), 1e-12);
  const RobotModel a = Make("afma6");
  q = Afma6Home();
  q(4) = kPi / 2.0;
  EXPECT_LT(MinSingularValue(a.CameraJacobian(q)), 1e-12);
}

// ---------------------------------------------------------------------------------------------------------
// Inverse kinematics

void CheckIkRoundTrip(const RobotModel& r, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, 0.05);
  for (int k = 0; k < 50; ++k) {
    const Joints q_true = RandomInside(r, &rng);
    const Pose goal = r.CameraPose(q_true);
    Joints q_start = q_true;
    for (int i = 0; i < 6; ++i) q_start(i) += noise(rng);
    Joints q;
    ASSERT_TRUE(r.InverseKinematics(goal, q_start, &q)) << r.name() << " from " << q_start.transpose();
    EXPECT_TRUE(r.WithinLimits(q));
    EXPECT_LT(PoseDistance(r.CameraPose(q), goal), 1e-9) << r.name() << " k = " << k;
  }
}

TEST(RobotInverseKinematics, RoundTripViper850) { CheckIkRoundTrip(Make("viper850"), 21); }

TEST(RobotInverseKinematics, RoundTripAfma6) { CheckIkRoundTrip(Make("afma6"), 22); }

TEST(RobotInverseKinematics, FromMidRangeSeedToHome) {
  // The scenario loader seeds IK at the middle of the joint ranges by default.
  for (const auto& n : RobotNames()) {
    const RobotModel r = Make(n);
    const Pose goal = r.CameraPose(Home(r));
    Joints q;
    ASSERT_TRUE(r.InverseKinematics(goal, 0.5 * (r.q_min() + r.q_max()), &q)) << n;
    EXPECT_LT(PoseDistance(r.CameraPose(q), goal), 1e-9) << n;
  }
}

TEST(RobotInverseKinematics, WrapsRevoluteJointsIntoTheirRange) {
  // Start one turn away on joint 1 (range +-170 deg): the solution is brought back by 2 pi.
  const RobotModel v = Make("viper850");
  const Joints q_true = ViperHome();
  Joints q_start = q_true;
  q_start(0) += 2.0 * kPi;
  Joints q;
  ASSERT_TRUE(v.InverseKinematics(v.CameraPose(q_true), q_start, &q));
  EXPECT_NEAR((q - q_true).cwiseAbs().maxCoeff(), 0.0, 1e-8);
}

TEST(RobotInverseKinematics, FailsOnUnreachableTargetsAndLeavesOutputUntouched) {
  const RobotModel v = Make("viper850");
  Pose far = v.CameraPose(ViperHome());
  far.t += Eigen::Vector3d(5.0, 0.0, 0.0);  // far beyond the ~1 m reach
  Joints q = Joints::Constant(42.0);
  EXPECT_FALSE(v.InverseKinematics(far, ViperHome(), &q));
  EXPECT_EQ(q, Joints::Constant(42.0));
  EXPECT_FALSE(v.InverseKinematics(v.CameraPose(ViperHome()), ViperHome(), nullptr));

  // Reachable only with a prismatic joint beyond its stroke: q1 = 0.9 m > 0.7001 m.
  const RobotModel a = Make("afma6");
  Joints q_out_of_range = Afma6Home();
  q_out_of_range(0) = 0.9;
  EXPECT_FALSE(a.InverseKinematics(a.CameraPose(q_out_of_range), Afma6Home(), &q));
}

// ---------------------------------------------------------------------------------------------------------
// Joint-limit helpers

TEST(RobotLimits, NormaliseMapsLimitsToMinusOneAndOne) {
  for (const auto& n : RobotNames()) {
    const RobotModel r = Make(n);
    const Joints lo = r.q_min(), hi = r.q_max();
    EXPECT_NEAR((r.Normalise(lo) - Joints::Constant(-1.0)).cwiseAbs().maxCoeff(), 0.0, 1e-15) << n;
    EXPECT_NEAR((r.Normalise(hi) - Joints::Constant(1.0)).cwiseAbs().maxCoeff(), 0.0, 1e-15) << n;
    EXPECT_NEAR(r.Normalise(0.5 * (lo + hi)).cwiseAbs().maxCoeff(), 0.0, 1e-15) << n;
    // NormaliseScale is d q' / d q.
    const Joints q = Home(r), dq = Joints::Constant(1e-3);
    const Vector6d fd = (r.Normalise(q + dq) - r.Normalise(q - dq)) / 2e-3;
    EXPECT_NEAR((fd - r.NormaliseScale()).cwiseAbs().maxCoeff(), 0.0, 1e-9) << n;
    EXPECT_NEAR(r.NormaliseScale()(0), 2.0 / (hi(0) - lo(0)), 1e-15) << n;
  }
}

TEST(RobotLimits, MinJointMarginSignAndValue) {
  const RobotModel a = Make("afma6");
  const Joints mid = 0.5 * (a.q_min() + a.q_max());
  EXPECT_NEAR(a.MinJointMargin(mid), 0.5, 1e-15);
  EXPECT_NEAR(a.MinJointMargin(a.q_min()), 0.0, 1e-15);
  EXPECT_NEAR(a.MinJointMargin(a.q_max()), 0.0, 1e-15);
  Joints q = mid;
  q(4) = a.q_min()(4) + 0.1 * (a.q_max()(4) - a.q_min()(4));  // 10 % from q5's lower limit
  EXPECT_NEAR(a.MinJointMargin(q), 0.1, 1e-12);
  EXPECT_TRUE(a.WithinLimits(q));
  q(4) = a.q_max()(4) + 0.05 * (a.q_max()(4) - a.q_min()(4));  // 5 % beyond the upper limit
  EXPECT_NEAR(a.MinJointMargin(q), -0.05, 1e-12);
  EXPECT_FALSE(a.WithinLimits(q));
  EXPECT_TRUE(a.WithinLimits(a.q_min()));
  EXPECT_TRUE(a.WithinLimits(a.q_max()));
  q = mid;
  q(2) = std::nan("");
  EXPECT_FALSE(a.WithinLimits(q));
}

}  // namespace
// CameraPoseAndJacobian: the Jacobian is CameraJacobian's bit for bit, and the pose its backward recursion ends
// on is CameraPose's (forward products) up to rounding, on seeded configurations of both arms.
TEST(Robot, JacobianRecursionEndsOnTheCameraPose) {
  for (const std::string name : {"viper850", "afma6"}) {
    const RobotModel r = Make(name);
    std::mt19937 rng(17);
    for (int i = 0; i < 500; ++i) {
      const Joints q = RandomInside(r, &rng);
      Pose T;
      Matrix6d J;
      r.CameraPoseAndJacobian(q, &T, &J);
      const Pose F = r.CameraPose(q);
      EXPECT_LT((T.R - F.R).cwiseAbs().maxCoeff(), 1e-12) << name << " " << i;
      EXPECT_LT((T.t - F.t).cwiseAbs().maxCoeff(), 1e-12) << name << " " << i;
      EXPECT_EQ((J - r.CameraJacobian(q)).cwiseAbs().maxCoeff(), 0.0) << name << " " << i;
    }
  }
}

// The potential-field step's Jacobian (different operations, the same J up to rounding) against CameraJacobian,
// with the wrist centre it reports, on both arms and on a general arm (alphas that are not quarter turns, a
// prismatic joint in the middle, offsets everywhere, a rotated hand-eye): seeded random joints inside and far
// outside the limits, and singular configurations.
TEST(Robot, StepJacobianMatchesCameraJacobian) {
  std::vector<RobotModel> arms = {Make("viper850"), Make("afma6")};
  {
    std::array<DhJoint, 6> j = arms[0].joints();
    j[1].alpha_rad = 0.3;
    j[2].type = JointType::kPrismatic;
    j[2].d_m = 0.12;
    j[2].theta_rad = 0.7;
    j[3].alpha_rad = -1.1;
    j[4].a_m = 0.02;
    j[5].theta_rad = -0.4;
    Pose eMc;
    eMc.R = Eigen::AngleAxisd(0.8, Eigen::Vector3d(1.0, -2.0, 0.5).normalized()).toRotationMatrix();
    eMc.t = Eigen::Vector3d(0.01, -0.04, 0.09);
    arms.emplace_back("general", j, eMc);
  }
  std::mt19937 rng(2026);
  std::uniform_real_distribution<double> wide(-3.0, 3.0);
  for (const RobotModel& r : arms) {
    std::vector<Joints> qs;
    for (int i = 0; i < 4000; ++i) {
      Joints q = RandomInside(r, &rng);
      if (i % 4 == 3) {  // far outside the limits as well: any q gives a Jacobian
        for (int k = 0; k < 6; ++k) q(k) = wide(rng) * (r.q_max()(k) - r.q_min()(k));
      }
      qs.push_back(q);
    }
    Joints q = Home(r);  // singular: viper850's wrist (q5 = 0), afma6's (q5 = pi/2), the zero vector
    q(4) = r.name() == "afma6" ? kPi / 2.0 : 0.0;
    qs.push_back(q);
    qs.push_back(Joints::Zero());
    for (size_t i = 0; i < qs.size(); ++i) {
      Matrix6d J_ref, J;
      Eigen::Vector3d c_ref, c;
      r.CameraJacobian(qs[i], &J_ref, &c_ref);
      r.StepJacobian(qs[i], &J, &c);
      const double scale = std::max(1.0, J_ref.cwiseAbs().maxCoeff());
      ASSERT_LT((J - J_ref).cwiseAbs().maxCoeff(), 1e-12 * scale) << r.name() << " case " << i;
      ASSERT_LT((c - c_ref).cwiseAbs().maxCoeff(), 1e-12 * std::max(1.0, c_ref.norm())) << r.name() << " case " << i;
    }
  }
}

}  // namespace vsplan
