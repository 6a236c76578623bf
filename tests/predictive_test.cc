#include "planners/classic/predictive.h"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "pipeline/run.h"
#include "test_util.h"

namespace vsplan {
namespace {

using testing_util::LoadPaperScenario;

// A reference of 4 points drifting across the image, depths around 0.5 m.
ReferenceTrajectory DriftingReference() {
  const int N = 30;
  Eigen::MatrixXd S(N, 8), Z(N, 4);
  for (int k = 0; k < N; ++k) {
    S.row(k) << 200 + 2 * k, 150, 300 + 2 * k, 160 - k, 310, 260 + k, 190, 250;
    Z.row(k) << 0.5, 0.52 + 0.001 * k, 0.55, 0.48;
  }
  ReferenceTrajectory ref;
  EXPECT_TRUE(ref.image.Fit(0.04, S, nullptr));
  EXPECT_TRUE(ref.depth.Fit(0.04, Z, nullptr));
  return ref;
}

// The analytic gradients of the cost and of the visibility constraints against central differences, at random
// twists (fixed seed), with an intrinsic matrix that has skew.
TEST(PredictiveTracker, GradientsMatchFiniteDifferences) {
  const ReferenceTrajectory ref = DriftingReference();
  Camera cam;
  cam.auv = 3.0;
  PredictiveOptions o;
  o.horizon = 4;
  o.effort_weight = 2.5;
  o.visibility_margin_px = 10.0;
  PredictiveTracker tr(cam, &ref, o);
  ImageVec s(8);
  s << 205, 148, 302, 161, 309, 262, 192, 251;
  PointVec Z(4);
  Z << 0.5, 0.53, 0.56, 0.47;
  Vector6d vprev;
  vprev << 0.01, -0.02, 0.03, 0.1, -0.05, 0.2;
  tr.SetProblem(0.2, s, Z, vprev);
  std::mt19937 rng(15);
  std::uniform_real_distribution<double> U(-0.3, 0.3);
  const int nv = tr.n_variables(), m = tr.n_constraints();
  for (int trial = 0; trial < 5; ++trial) {
    Eigen::VectorXd V(nv);
    for (int i = 0; i < nv; ++i) V(i) = U(rng);
    Eigen::VectorXd g(nv), c(m), cp(m), cm(m);
    Eigen::MatrixXd G(nv, m);  // row-major m x nv as NLopt lays it out = column-major nv x m
    tr.Cost(V.data(), g.data());
    tr.Constraints(c.data(), V.data(), G.data());
    const double h = 1e-6;
    for (int i = 0; i < nv; ++i) {
      Eigen::VectorXd Vp = V, Vm = V;
      Vp(i) += h;
      Vm(i) -= h;
      const double fd = (tr.Cost(Vp.data(), nullptr) - tr.Cost(Vm.data(), nullptr)) / (2 * h);
      EXPECT_NEAR(g(i), fd, 1e-5 * std::max(1.0, std::abs(fd))) << "cost, variable " << i << " trial " << trial;
      tr.Constraints(cp.data(), Vp.data(), nullptr);
      tr.Constraints(cm.data(), Vm.data(), nullptr);
      for (int r = 0; r < m; ++r) {
        const double fdc = (cp(r) - cm(r)) / (2 * h);
        EXPECT_NEAR(G(i, r), fdc, 1e-5 * std::max(1.0, std::abs(fdc))) << "constraint " << r << " variable " << i;
      }
    }
  }
}

// With the true camera, no noise and the reference's own motion, the tracker follows the reference closely and
// keeps the twists within their bounds.
TEST(PredictiveTracker, KnownPlanarSucceedsAndTracksTightly) {
  Scenario sc = LoadPaperScenario("known_planar", {"control.tracker=predictive"});
  EXPECT_TRUE(sc.control.tracker_predictive);
  RunOutput out;
  std::string e;
  ASSERT_TRUE(RunScenario(sc, BuiltinRegistry(), "", &out, &e)) << e;
  EXPECT_EQ(out.summary.status, Status::kSuccess) << out.summary.message;
  EXPECT_LT(out.summary.max_tracking_error_px, 1.0);
  for (const auto& v : out.record.twist) {
    EXPECT_LE(v.head<3>().cwiseAbs().maxCoeff(), 0.5 + 1e-9);
    EXPECT_LE(v.tail<3>().cwiseAbs().maxCoeff(), 2.0 + 1e-9);
  }
}

TEST(PredictiveTracker, ScenarioKeysAreChecked) {
  Scenario sc;
  std::string e;
  const std::string path = testing_util::SourcePath("bench/scenarios/paper/known_planar.yaml");
  // The rows of kControlKeys (a choice, an integer, a number) land in ControlSettings.
  ASSERT_TRUE(LoadScenario(path, {"control.tracker=predictive", "control.horizon=7", "control.effort_weight=0.5"},
                           &sc, &e))
      << e;
  EXPECT_TRUE(sc.control.tracker_predictive);
  EXPECT_EQ(sc.control.horizon, 7);
  EXPECT_EQ(sc.control.effort_weight, 0.5);
  ASSERT_TRUE(LoadScenario(path, {"control.tracker=feed_forward"}, &sc, &e)) << e;
  EXPECT_FALSE(sc.control.tracker_predictive);
  EXPECT_EQ(sc.control.horizon, 5);
  EXPECT_FALSE(LoadScenario(path, {"control.tracker=mpc"}, &sc, &e));
  EXPECT_NE(e.find("control.tracker: expected feed_forward or predictive, got 'mpc'"), std::string::npos) << e;
  EXPECT_FALSE(LoadScenario(path, {"control.horizon=0"}, &sc, &e));
  EXPECT_NE(e.find("control.horizon"), std::string::npos) << e;
  EXPECT_FALSE(LoadScenario(path, {"control.horizon=51"}, &sc, &e));
  EXPECT_NE(e.find("control.horizon"), std::string::npos) << e;
  EXPECT_FALSE(LoadScenario(path, {"control.horizon=2.5"}, &sc, &e));
  EXPECT_NE(e.find("control.horizon"), std::string::npos) << e;
  EXPECT_FALSE(LoadScenario(path, {"control.effort_weight=-1"}, &sc, &e));
  EXPECT_NE(e.find("control.effort_weight"), std::string::npos) << e;
  PredictiveOptions o;
  EXPECT_TRUE(o.IsValid(&e)) << e;
}

}  // namespace
}  // namespace vsplan
