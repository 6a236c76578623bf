// vsplan's Viper 850 and Afma6 (core/robot.h, docs/robots.md) against ViSP's own models, from the committed
// data of tests/visp_fixture/visp_robots.txt (written by tests/visp_fixture/visp_robot_fixture.cc with ViSP
// 3.5; this test needs no ViSP).
//
// Conventions mapped here: ViSP writes the flange pose fMe in its reference frame f and the flange twist per
// joint velocity in the flange frame (eJe) and in f (fJe), twists (v, w). vsplan's CameraPose is the camera
// (after the hand-eye eMc, which is vsplan's own) in the base frame and CameraJacobian the camera twist in
// the camera frame. So: flange = CameraPose(q) * eMc^-1, and J_flange_in_e = eVc * CameraJacobian(q) with
// eVc = [R, [t]x R; 0, R] for eMc = (R, t). For the Afma6, ViSP's f is the gantry frame G and vsplan's base is
// G with its axes renamed (x_0 = Y_G, y_0 = Z_G, z_0 = X_G): fMe = G_T_0 * flange.
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/robot.h"
#include "test_util.h"

namespace vsplan {
namespace {

struct Sample {
  Joints q;
  Pose fMe;
  Matrix6d eJe, fJe;
};

std::map<std::string, std::vector<Sample>> ReadFixture() {
  std::map<std::string, std::vector<Sample>> out;
  std::ifstream in(testing_util::SourcePath("tests/visp_fixture/visp_robots.txt"));
  EXPECT_TRUE(in.good());
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream ss(line);
    std::string robot;
    Sample s;
    ss >> robot;
    for (int i = 0; i < 6; ++i) ss >> s.q(i);
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) ss >> s.fMe.R(r, c);
      ss >> s.fMe.t(r);
    }
    for (Matrix6d* J : {&s.eJe, &s.fJe}) {
      for (int r = 0; r < 6; ++r) {
        for (int c = 0; c < 6; ++c) ss >> (*J)(r, c);
      }
    }
    EXPECT_FALSE(ss.fail()) << line.substr(0, 80);
    out[robot].push_back(s);
  }
  return out;
}

Eigen::Matrix3d Skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d m;
  m << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return m;
}

// The twist transform from the camera frame to the flange frame, for eMc = (R, t).
Matrix6d FlangeFromCamera(const Pose& flange_T_camera) {
  Matrix6d V = Matrix6d::Zero();
  V.topLeftCorner<3, 3>() = flange_T_camera.R;
  V.topRightCorner<3, 3>() = Skew(flange_T_camera.t) * flange_T_camera.R;
  V.bottomRightCorner<3, 3>() = flange_T_camera.R;
  return V;
}

struct Errors {
  double pose = 0.0, eJe = 0.0, fJe = 0.0;
};

// The largest differences over the samples: pose (rotation entries and metres), Jacobian entries.
Errors Compare(const RobotModel& robot, const Pose& f_T_base, const std::vector<Sample>& samples) {
  Errors e;
  const Pose flange_T_camera = robot.hand_eye();
  for (const Sample& s : samples) {
    const Pose flange = f_T_base * robot.CameraPose(s.q) * flange_T_camera.Inverse();
    e.pose = std::max({e.pose, (flange.R - s.fMe.R).cwiseAbs().maxCoeff(), (flange.t - s.fMe.t).cwiseAbs().maxCoeff()});
    const Matrix6d J_e = FlangeFromCamera(flange_T_camera) * robot.CameraJacobian(s.q);
    e.eJe = std::max(e.eJe, (J_e - s.eJe).cwiseAbs().maxCoeff());
    Matrix6d rot = Matrix6d::Zero();
    rot.topLeftCorner<3, 3>() = flange.R;
    rot.bottomRightCorner<3, 3>() = flange.R;
    e.fJe = std::max(e.fJe, (rot * J_e - s.fJe).cwiseAbs().maxCoeff());
  }
  return e;
}

Pose AfmaGantryFromBase() {
  Pose G_T_0;
  G_T_0.R << 0, 0, 1,  // x_0 = Y_G, y_0 = Z_G, z_0 = X_G: the columns are the base axes in G
      1, 0, 0,         //
      0, 1, 0;
  return G_T_0;
}

constexpr double kTol = 1e-12;

TEST(RobotFixture, HoldsTheSamplesOfBothRobots) {
  const auto f = ReadFixture();
  for (const char* r : {"viper850_visp", "viper850_vsplan_d6", "afma6_visp", "afma6_vsplan_wrist"}) {
    ASSERT_EQ(f.count(r), 1u) << r;
    EXPECT_GE(f.at(r).size(), 10u) << r;
  }
}

// With ViSP's d6 set to vsplan's 0.080 m, the models agree; everything else (the DH rows, zeros, directions
// and the other lengths) is ViSP's.
TEST(RobotFixture, Viper850IsVispsModelWithOurD6) {
  RobotModel viper;
  ASSERT_TRUE(MakeRobot("viper850", &viper));
  const Errors e = Compare(viper, Pose{}, ReadFixture()["viper850_vsplan_d6"]);
  std::printf("viper850 vs ViSP with d6 = 0.080 m: pose %.3g, eJe %.3g, fJe %.3g\n", e.pose, e.eJe, e.fJe);
  EXPECT_LT(e.pose, kTol);
  EXPECT_LT(e.eJe, kTol);
  EXPECT_LT(e.fJe, kTol);
}

// ViSP 3.5's own vpViper850 has d6 = 0.1816 m (the fixture's header): its flange is vsplan's moved along the
// flange z axis by the difference, and nothing else differs.
TEST(RobotFixture, Viper850DiffersFromVispsOnlyByD6) {
  RobotModel viper;
  ASSERT_TRUE(MakeRobot("viper850", &viper));
  std::ifstream in(testing_util::SourcePath("tests/visp_fixture/visp_robots.txt"));
  std::string line;
  double visp_d6 = NAN;
  while (std::getline(in, line)) {
    if (line.rfind("# vpViper850 defaults: d6 = ", 0) == 0) visp_d6 = std::stod(line.substr(28));
  }
  ASSERT_TRUE(std::isfinite(visp_d6));
  const double ours_d6 = viper.joints()[5].d_m;
  EXPECT_GT(std::abs(visp_d6 - ours_d6), 0.05) << "d6 agrees now: fold the two fixtures into one";
  Pose shift;
  shift.t.z() = visp_d6 - ours_d6;
  double err = 0.0;
  const auto fixture = ReadFixture();  // a named map: a range-for over ReadFixture()[...] would dangle
  for (const Sample& s : fixture.at("viper850_visp")) {
    const Pose flange = viper.CameraPose(s.q) * viper.hand_eye().Inverse() * shift;
    err = std::max({err, (flange.R - s.fMe.R).cwiseAbs().maxCoeff(), (flange.t - s.fMe.t).cwiseAbs().maxCoeff()});
  }
  std::printf("viper850 vs ViSP's own (d6 %.4f m vs %.4f m), flange moved by the difference: pose %.3g\n", visp_d6,
              ours_d6, err);
  EXPECT_LT(err, kTol);
}

// With ViSP's wrist set to vsplan's (0.1 m between joints 5 and 6, no 5-6 coupling; docs/robots.md).
TEST(RobotFixture, Afma6IsVispsModelWithOurWrist) {
  RobotModel afma6;
  ASSERT_TRUE(MakeRobot("afma6", &afma6));
  const Errors e = Compare(afma6, AfmaGantryFromBase(), ReadFixture()["afma6_vsplan_wrist"]);
  std::printf("afma6 vs ViSP with vsplan's wrist: pose %.3g, eJe %.3g, fJe %.3g\n", e.pose, e.eJe, e.fJe);
  EXPECT_LT(e.pose, kTol);
  EXPECT_LT(e.eJe, kTol);
  EXPECT_LT(e.fJe, kTol);
}

// With ViSP's own wrist (_long_56 = -0.06924 m, coupling 0.009091) the models differ, as documented.
TEST(RobotFixture, Afma6DiffersFromVispsOwnWrist) {
  RobotModel afma6;
  ASSERT_TRUE(MakeRobot("afma6", &afma6));
  const Errors e = Compare(afma6, AfmaGantryFromBase(), ReadFixture()["afma6_visp"]);
  std::printf("afma6 vs ViSP's own wrist: pose %.3g, eJe %.3g\n", e.pose, e.eJe);
  EXPECT_GT(e.pose, 0.01);
}

}  // namespace
}  // namespace vsplan
