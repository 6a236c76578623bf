// Simulation fidelity (issue 6): exact integration of a free-flying camera, and every disturbance acts when
// set and changes nothing at its default.
#include <cmath>
#include <fstream>
#include <iterator>

#include <gtest/gtest.h>

#include <Eigen/QR>
#include <unsupported/Eigen/MatrixFunctions>

#include "pipeline/run.h"
#include "test_util.h"

namespace vsplan {
namespace {

using testing_util::LoadPaperScenario;

RunOutput RunOut(const Scenario& sc, const std::string& planner = "") {
  RunOutput out;
  std::string e;
  EXPECT_TRUE(RunScenario(sc, BuiltinRegistry(), planner, &out, &e)) << e;
  return out;
}

// Classical IBVS of a free-flying camera, integrated here independently: the twist from the law written
// out again, the motion over each period by the matrix exponential of the 4 x 4 twist.
TEST(FreeFlyer, ClassicalIbvsMatchesAnIndependentExactIntegration) {
  const std::vector<std::string> sets = {"estimated_camera.error_percent=0", "initial.translation_m=[0.03,-0.02,-0.05]",
                                         "initial.theta_u_deg=[0,0,10]", "control.gain=0.8"};
  const Scenario sc = LoadPaperScenario("fig10", sets);
  const RunOutput out = RunOut(sc, "ibvs_classic");
  ASSERT_EQ(out.record.status, Status::kSuccess) << out.record.message;
  const Eigen::Matrix3d K = sc.camera_true.K();
  const int n = static_cast<int>(sc.points_target.cols());
  auto image = [&](const Eigen::Matrix4d& P, Eigen::VectorXd* s, Eigen::VectorXd* Z) {
    // P: the camera in F*. Target points in the camera: inverse(P) * *T_o * X.
    const Eigen::Matrix4d cTo = P.inverse() * sc.desired_T_target.Matrix();
    s->resize(2 * n);
    Z->resize(n);
    for (int j = 0; j < n; ++j) {
      const Eigen::Vector4d X = cTo * sc.points_target.col(j).homogeneous();
      const Eigen::Vector3d p = K * (X.head<3>() / X.z());
      (*s)(2 * j) = p.x();
      (*s)(2 * j + 1) = p.y();
      (*Z)(j) = X.z();
    }
  };
  Eigen::VectorXd s_star, Z_star, s, Z;
  image(Eigen::Matrix4d::Identity(), &s_star, &Z_star);
  Eigen::Matrix4d P = sc.desired_T_initial.Matrix();
  const double lambda = sc.control.gain, T = sc.control.period_s;
  double worst = 0.0;
  for (size_t k = 0; k < out.record.s_px.size(); ++k) {
    image(P, &s, &Z);
    for (int i = 0; i < 2 * n; ++i) worst = std::max(worst, std::abs(s(i) - out.record.s_px[k](i)));
    Eigen::MatrixXd L(2 * n, 6);
    for (int j = 0; j < n; ++j) {
      const double x = (s(2 * j) - K(0, 2)) / K(0, 0), y = (s(2 * j + 1) - K(1, 2)) / K(1, 1), z = Z(j);
      Eigen::Matrix<double, 2, 6> l;
      l << -1 / z, 0, x / z, x * y, -(1 + x * x), y, 0, -1 / z, y / z, 1 + y * y, -x * y, -x;
      L.block<2, 6>(2 * j, 0) = K.topLeftCorner<2, 2>() * l;
    }
    const Eigen::VectorXd v = -lambda * L.completeOrthogonalDecomposition().solve(s - s_star);
    Eigen::Matrix4d xi = Eigen::Matrix4d::Zero();
    xi.topLeftCorner<3, 3>() << 0, -v(5), v(4), v(5), 0, -v(3), -v(4), v(3), 0;
    xi.topRightCorner<3, 1>() = v.head<3>();
    P = P * (xi * T).exp();
  }
  EXPECT_GT(out.record.s_px.size(), 20u);
  EXPECT_LT(worst, 1e-9);
}

// Bit-identical: the same record field by field.
void ExpectSameRecord(const RunOutput& a, const RunOutput& b) {
  ASSERT_EQ(a.record.s_px.size(), b.record.s_px.size());
  for (size_t k = 0; k < a.record.s_px.size(); ++k) {
    ASSERT_EQ(a.record.s_px[k], b.record.s_px[k]) << k;
    ASSERT_EQ(a.record.twist[k], b.record.twist[k]) << k;
    ASSERT_EQ(a.record.twist_realised[k], b.record.twist_realised[k]) << k;
  }
  EXPECT_EQ(a.record.status, b.record.status);
}

struct Case {
  const char* scenario;
  const char* planner;
  std::string default_set;  // the key at its default value
};

TEST(Disturbances, DefaultsAreBitIdenticalToNoKey) {
  const Case cases[] = {
      {"known_planar", "", "disturbances.depth_scale=1"},
      {"known_planar", "", "disturbances.depth_bias_m=0"},
      {"known_planar", "", "noise.quantise=false"},
      {"known_planar", "", "disturbances.latency_periods=0"},
      {"known_planar", "", "disturbances.frame_period_s=0"},
      {"known_planar", "", "disturbances.velocity_limits={linear_mps: 0, angular_radps: 0}"},
      {"known_planar", "", "disturbances.acceleration_limits={linear_mps2: 0, angular_radps2: 0}"},
      {"known_planar", "", "estimated_camera.errors_percent={au: 0, av: 0, auv: 0, u0: 0, v0: 0}"},
      {"joint_limits", "", "disturbances.hand_eye_error={translation_m: [0, 0, 0], theta_u_deg: [0, 0, 0]}"},
      {"joint_limits", "", "disturbances.velocity_limits={joint: 0}"},
      {"fig10", "ibvs_classic", "disturbances.depth_scale=1"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.default_set);
    const RunOutput base = RunOut(LoadPaperScenario(c.scenario), c.planner);
    const RunOutput same = RunOut(LoadPaperScenario(c.scenario, {c.default_set}), c.planner);
    ExpectSameRecord(base, same);
  }
}

double MaxTrackingError(const RunOutput& o) { return o.summary.max_tracking_error_px; }

TEST(Disturbances, IntrinsicErrorPerParameterMovesThePlannedImage) {
  const RunOutput base = RunOut(LoadPaperScenario("fig10", {"estimated_camera.error_percent=0"}), "ibvs_classic");
  std::ifstream f(testing_util::SourcePath("bench/scenarios/paper/fig10.yaml"));
  std::string text((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  const size_t at = text.find("error_percent: 40");
  ASSERT_NE(at, std::string::npos);
  text.replace(at, 17, "errors_percent: {au: 20}");
  Scenario sc;
  std::string e;
  ASSERT_TRUE(LoadScenarioFromString(text, "fig10-au20", {}, &sc, &e)) << e;
  EXPECT_DOUBLE_EQ(sc.camera_estimated.au, 1.2 * sc.camera_true.au);
  EXPECT_DOUBLE_EQ(sc.camera_estimated.av, sc.camera_true.av);
  const RunOutput au = RunOut(sc, "ibvs_classic");
  EXPECT_GT(au.summary.max_line_deviation_px, base.summary.max_line_deviation_px + 1.0);
  EXPECT_EQ(au.summary.status, Status::kSuccess) << au.summary.message;
}

// Depths in Lhat over-estimated by 2x: the translational part of the first twist roughly doubles.
TEST(Disturbances, DepthScaleScalesTheTranslationalVelocity) {
  const std::vector<std::string> sets = {"estimated_camera.error_percent=0", "initial.theta_u_deg=[0,0,0]"};
  auto with = [&](const char* scale) {
    auto s = sets;
    s.push_back(std::string("disturbances.depth_scale=") + scale);
    return RunOut(LoadPaperScenario("fig10", s), "ibvs_classic");
  };
  const RunOutput one = with("1"), two = with("2");
  const double v1 = one.record.twist[0].head<3>().norm(), v2 = two.record.twist[0].head<3>().norm();
  EXPECT_GT(v2, 1.5 * v1);
  EXPECT_LT(v2, 2.5 * v1);
  // A bias acts too.
  auto s = sets;
  s.push_back("disturbances.depth_bias_m=0.3");
  const RunOutput bias = RunOut(LoadPaperScenario("fig10", s), "ibvs_classic");
  EXPECT_GT(bias.record.twist[0].head<3>().norm(), 1.2 * v1);
}

TEST(Disturbances, QuantisationRoundsMeasurementsAndPerturbsTheRun) {
  const RunOutput base = RunOut(LoadPaperScenario("known_planar"));
  const RunOutput q = RunOut(LoadPaperScenario("known_planar", {"noise.quantise=true"}));
  EXPECT_NE(MaxTrackingError(q), MaxTrackingError(base));
  EXPECT_LT(std::abs(MaxTrackingError(q) - MaxTrackingError(base)), 2.0);  // half a pixel of rounding
  EXPECT_EQ(q.summary.status, Status::kSuccess) << q.summary.message;
}

TEST(Disturbances, LatencyAndFrameRateRaiseTheTrackingError) {
  // On the paper's plan (pseudo-inverse forces): the default gradient plan is tracked with a different error.
  const std::string paper = "planner.options.repulsion=pseudo_inverse";
  const RunOutput base = RunOut(LoadPaperScenario("known_planar", {paper}));
  const RunOutput lat = RunOut(LoadPaperScenario("known_planar", {paper, "disturbances.latency_periods=2"}));
  const RunOutput slow = RunOut(LoadPaperScenario("known_planar", {paper, "disturbances.frame_period_s=0.12"}));
  EXPECT_GT(MaxTrackingError(lat), MaxTrackingError(base) + 0.5);
  EXPECT_GT(MaxTrackingError(slow), MaxTrackingError(base) + 0.5);
  // With latency k the camera does not move during the first k periods.
  EXPECT_EQ(lat.record.twist[0].norm(), 0.0);
  EXPECT_EQ(lat.record.twist[1].norm(), 0.0);
  EXPECT_GT(lat.record.twist[2].norm(), 0.0);
}

TEST(Disturbances, HandEyeErrorMakesTheRealisedTwistDiffer) {
  const RunOutput base = RunOut(LoadPaperScenario("joint_limits"));
  const RunOutput he = RunOut(LoadPaperScenario(
      "joint_limits", {"disturbances.hand_eye_error={translation_m: [0.01, 0, 0], theta_u_deg: [0, 3, 0]}"}));
  EXPECT_LT(base.summary.max_twist_error, 1e-9);
  EXPECT_GT(he.summary.max_twist_error, 1e-4);
  EXPECT_GT(MaxTrackingError(he), MaxTrackingError(base));
}

TEST(Disturbances, VelocityAndAccelerationLimitsHold) {
  for (const char* mode : {"scale", "clip"}) {
    SCOPED_TRACE(mode);
    const RunOutput v = RunOut(LoadPaperScenario(
        "known_planar", {"disturbances.velocity_limits={linear_mps: 0.02, angular_radps: 0.1}",
                         std::string("disturbances.limit_mode=") + mode}));
    bool saturated = false;
    for (const auto& tw : v.record.twist_realised) {
      if (std::string(mode) == "scale") {
        ASSERT_LE(tw.head<3>().norm(), 0.02 + 1e-12);
        ASSERT_LE(tw.tail<3>().norm(), 0.1 + 1e-12);
      } else {
        ASSERT_LE(tw.head<3>().cwiseAbs().maxCoeff(), 0.02 + 1e-12);
        ASSERT_LE(tw.tail<3>().cwiseAbs().maxCoeff(), 0.1 + 1e-12);
      }
    }
    for (size_t k = 0; k < v.record.twist.size(); ++k) {
      saturated = saturated || (v.record.twist[k] - v.record.twist_realised[k]).norm() > 1e-6;
    }
    EXPECT_TRUE(saturated);
    EXPECT_GT(v.summary.max_twist_error, 0.0);
  }
  const RunOutput a = RunOut(LoadPaperScenario("known_planar", {"disturbances.acceleration_limits={linear_mps2: 0.05, angular_radps2: 0.2}"}));
  const double T = 0.04;
  for (size_t k = 1; k < a.record.twist_realised.size() - 1; ++k) {
    const Vector6d d = a.record.twist_realised[k] - a.record.twist_realised[k - 1];
    ASSERT_LE(d.head<3>().norm(), 0.05 * T + 1e-12) << k;
    ASSERT_LE(d.tail<3>().norm(), 0.2 * T + 1e-12) << k;
  }
  const RunOutput j = RunOut(LoadPaperScenario("joint_limits", {"disturbances.velocity_limits={joint: 0.05}"}));
  for (size_t k = 1; k < j.record.q.size(); ++k) {
    ASSERT_LE((j.record.q[k] - j.record.q[k - 1]).cwiseAbs().maxCoeff(), 0.05 * T + 1e-12) << k;
  }
  EXPECT_GT(j.summary.max_twist_error, 0.0);
}

TEST(Disturbances, BadValuesAreNamed) {
  Scenario sc;
  std::string e;
  const std::string path = testing_util::SourcePath("bench/scenarios/paper/known_planar.yaml");
  EXPECT_FALSE(LoadScenario(path, {"disturbances.depth_scale=0"}, &sc, &e));
  EXPECT_NE(e.find("disturbances.depth_scale"), std::string::npos) << e;
  EXPECT_FALSE(LoadScenario(path, {"disturbances.limit_mode=squash"}, &sc, &e));
  EXPECT_NE(e.find("disturbances.limit_mode"), std::string::npos) << e;
  EXPECT_FALSE(LoadScenario(path, {"disturbances.latency_periods=-1"}, &sc, &e));
  EXPECT_NE(e.find("disturbances.latency_periods"), std::string::npos) << e;
  EXPECT_FALSE(LoadScenario(path, {"disturbances.velocity_limits={linear: 1}"}, &sc, &e));
  EXPECT_NE(e.find("disturbances.velocity_limits.linear"), std::string::npos) << e;
}

}  // namespace
}  // namespace vsplan
