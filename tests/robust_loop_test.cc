// Issue 26: the closed loop under large calibration errors. The family unknown_uncalibrated (bench/generate.cc),
// the receding-horizon replanning (control.replan, planners/classic/replanning.h) and the on-line estimate of the
// intrinsics (control.jacobian: adaptive, planners/classic/adaptive.h).
#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include <cmath>

#include "bench/generate.h"
#include "core/interaction.h"
#include "pipeline/run.h"
#include "planners/classic/adaptive.h"
#include "planners/classic/replanning.h"
#include "test_util.h"

namespace vsplan {
namespace {

Scenario GeneratedCase(const std::string& family, std::uint64_t seed, long index,
                       const std::vector<std::string>& sets = {}) {
  FamilyConfig c;
  std::string yaml, error;
  EXPECT_TRUE(MakeFamilyConfig(family, seed, index + 1, {}, &c, &error)) << error;
  EXPECT_TRUE(GenerateCaseYaml(c, index, &yaml, &error)) << error;
  Scenario sc;
  EXPECT_TRUE(LoadScenarioFromString(yaml, family, sets, &sc, &error)) << error;
  return sc;
}

RunOutput RunCase(const Scenario& sc) {
  RunOutput out;
  std::string error;
  EXPECT_TRUE(RunScenario(sc, BuiltinRegistry(), "", &out, &error)) << error;
  return out;
}

// The smallest margin of the recorded (true, noiseless) images: a success never leaves the image.
double RecordedMinMargin(const Scenario& sc, const RunOutput& out) {
  double m = INFINITY;
  for (size_t k = 0; k < out.record.s_px.size(); ++k) m = std::min(m, sc.camera_true.MinMarginPx(out.record.s_px[k]));
  return m;
}

// The family: unknown targets, every intrinsic of the estimated camera off by 10-50 % with either sign, dhat* off
// by up to a factor 2, planar and non-planar targets, pixel noise in about 30 % of the cases.
TEST(UnknownUncalibrated, CasesAreUnknownTargetsWithLargeUnequalErrors) {
  int noisy = 0, planar = 0, mixed_signs = 0;
  const int n = 60;
  for (long i = 0; i < n; ++i) {
    const Scenario sc = GeneratedCase("unknown_uncalibrated", 3, i);
    EXPECT_FALSE(sc.target_known);
    const double e[] = {sc.camera_estimated.au / sc.camera_true.au - 1.0, sc.camera_estimated.av / sc.camera_true.av - 1.0,
                        sc.camera_estimated.u0 / sc.camera_true.u0 - 1.0, sc.camera_estimated.v0 / sc.camera_true.v0 - 1.0};
    bool pos = false, neg = false;
    for (double x : e) {
      EXPECT_GE(std::abs(x), 0.10 - 1e-12) << i;
      EXPECT_LE(std::abs(x), 0.50 + 1e-12) << i;
      pos = pos || x > 0.0;
      neg = neg || x < 0.0;
    }
    mixed_signs += pos && neg;
    noisy += sc.noise.sigma_px > 0.0;
    planar += sc.target_kind == "planar4";
    EXPECT_DOUBLE_EQ(sc.stop.convergence_px, 0.5 + 2.0 * sc.noise.sigma_px);
  }
  EXPECT_GT(noisy, n / 10);
  EXPECT_LT(noisy, n / 2);
  EXPECT_GT(planar, n / 4);
  EXPECT_LT(planar, 3 * n / 4);
  EXPECT_GT(mixed_signs, n / 2);
}

// Before any image motion the adaptive tracker is the feed-forward law with the estimated camera.
TEST(AdaptiveTracker, FirstPeriodIsTheFeedForwardLaw) {
  const Scenario sc = GeneratedCase("unknown_uncalibrated", 101, 21);
  const RunOutput out = RunCase(sc);
  ASSERT_TRUE(out.plan.IsSolutionUsable());
  ReferenceTrajectory ref;
  ASSERT_TRUE(BuildReference(out.plan, sc.control.ReferencePeriod(), &ref, nullptr));
  ImageVec s = out.plan.image_px.front();
  s.array() += 1.5;
  ControllerSetup cs;
  cs.camera = sc.camera_estimated;
  cs.gain = sc.control.gain;
  cs.reference = &ref;
  Controller law(cs);
  Vector6d v_law, v_adaptive;
  ASSERT_TRUE(law.Compute(0.0, s, PointVec(), &v_law));
  AdaptiveOptions o;
  o.gain = sc.control.gain;
  AdaptiveTracker tracker(sc.camera_estimated, &ref, o);
  ASSERT_TRUE(tracker.Compute(0.0, s, &v_adaptive));
  EXPECT_LT((v_law - v_adaptive).norm(), 1e-12);
  EXPECT_EQ(tracker.updates(), 0);
}

// Synthetic ground truth: with the true intrinsics as the prior's mean the estimate stays there (the model of the
// image motion is right at the truth), and the depth factor converges to d* / dhat*, the planned depths' error.
TEST(AdaptiveTracker, RecoversTheDepthFactorAndKeepsTheTrueIntrinsics) {
  for (const long index : {21L, 41L, 79L}) {
    SCOPED_TRACE("unknown_uncalibrated seed 101 case " + std::to_string(index));
    Scenario sc = GeneratedCase("unknown_uncalibrated", 101, index);
    sc.camera_estimated = sc.camera_true;
    sc.noise.sigma_px = 0.0;
    sc.stop.convergence_px = 0.5;
    RunOutput out = RunCase(sc);
    ASSERT_TRUE(out.plan.IsSolutionUsable());
    // The same closed loop again, with the tracker in hand.
    ReferenceTrajectory ref;
    ASSERT_TRUE(BuildReference(out.plan, sc.control.ReferencePeriod(), &ref, nullptr));
    AdaptiveOptions o;
    o.gain = sc.control.gain;
    AdaptiveTracker tracker(sc.camera_estimated, &ref, o);
    ControllerSetup cs;
    cs.camera = sc.camera_estimated;
    cs.gain = sc.control.gain;
    cs.reference = &ref;
    cs.tracker = &tracker;
    Controller controller(cs);
    SimSetup sim;
    sim.camera_true = sc.camera_true;
    sim.points_target = sc.points_target;
    sim.desired_T_target = sc.desired_T_target;
    sim.desired_T_initial = sc.desired_T_initial;
    sim.desired_image_px = out.desired_image_true_px;
    sim.control = sc.control;
    sim.stop = sc.stop;
    sim.settle_after_s = ref.duration_s();
    sim.time_limit_s = ref.duration_s() + 20.0;
    RunRecord rec;
    Simulate(sim, &controller, &rec);
    EXPECT_EQ(rec.status, Status::kSuccess) << rec.message;
    EXPECT_GT(tracker.updates(), 10);
    Eigen::Vector3d n;
    double d_star = 0.0;
    const Eigen::Vector3d p1 = sc.desired_T_target.Apply(sc.points_target.col(0));
    const Eigen::Vector3d p2 = sc.desired_T_target.Apply(sc.points_target.col(1));
    const Eigen::Vector3d p3 = sc.desired_T_target.Apply(sc.points_target.col(2));
    n = (p2 - p1).cross(p3 - p1).normalized();
    d_star = std::abs(n.dot(p1));
    EXPECT_NEAR(tracker.depth_factor(), d_star / sc.d_hat_m, 0.03 * d_star / sc.d_hat_m);
    const Camera c = tracker.camera();
    EXPECT_NEAR(c.au, sc.camera_true.au, 0.02 * sc.camera_true.au);
    EXPECT_NEAR(c.av, sc.camera_true.av, 0.02 * sc.camera_true.av);
    EXPECT_NEAR(c.u0, sc.camera_true.u0, 5.0);
    EXPECT_NEAR(c.v0, sc.camera_true.v0, 5.0);
  }
}

// Named cases of the family (seed 101, no noise) that the paper's loop loses (a point leaves the image although
// the plan was inside) and that replanning from the current image saves, alone and with the learned matrices;
// a success never has a point outside the image.
TEST(Replanning, TurnsLostCasesIntoSuccessesInsideTheImage) {
  for (const long index : {21L, 41L, 79L, 80L}) {
    SCOPED_TRACE("unknown_uncalibrated seed 101 case " + std::to_string(index));
    const Scenario base =
        GeneratedCase("unknown_uncalibrated", 101, index, {"control.replan=off", "control.jacobian=model"});
    ASSERT_EQ(base.noise.sigma_px, 0.0);
    const RunOutput model = RunCase(base);
    ASSERT_TRUE(model.plan.IsSolutionUsable());
    EXPECT_EQ(model.summary.status, Status::kFeatureLost) << model.summary.message;
    EXPECT_GE(model.summary.planned_min_margin_px, 10.0);
    for (const std::vector<std::string>& sets :
         {std::vector<std::string>{"control.replan=on", "control.jacobian=model"},
          std::vector<std::string>{"control.replan=on", "control.jacobian=broyden"},
          std::vector<std::string>{"control.replan=on", "control.jacobian=adaptive"}}) {
      const Scenario sc = GeneratedCase("unknown_uncalibrated", 101, index, sets);
      const RunOutput out = RunCase(sc);
      EXPECT_EQ(out.summary.status, Status::kSuccess) << sets[1] << ": " << out.summary.message;
      EXPECT_GE(RecordedMinMargin(sc, out), 0.0) << sets[1];
      EXPECT_LE(out.summary.final_error_px, sc.stop.convergence_px) << sets[1];
    }
  }
}

// A new plan's first image is the reconstruction's prediction of the current image, off by its residual under
// the wrong camera (44 px at a replan of seed 1 case 73, non-planar): control.replan_anchor (on by default)
// starts the new reference at the measured image. Named cases of the family (seed 101, no noise, non-planar)
// that the loop loses with the new reference starting at the prediction and wins with it anchored, inside the
// image.
TEST(Replanning, AnchoredReplansTurnLostCasesIntoSuccesses) {
  for (const long index : {35L, 58L, 74L}) {
    SCOPED_TRACE("unknown_uncalibrated seed 101 case " + std::to_string(index));
    const Scenario off = GeneratedCase("unknown_uncalibrated", 101, index, {"control.replan_anchor=off"});
    ASSERT_EQ(off.noise.sigma_px, 0.0);
    EXPECT_NE(RunCase(off).summary.status, Status::kSuccess);
    const Scenario sc = GeneratedCase("unknown_uncalibrated", 101, index);
    EXPECT_TRUE(sc.control.replan_anchor);
    const RunOutput out = RunCase(sc);
    EXPECT_EQ(out.summary.status, Status::kSuccess) << out.summary.message;
    EXPECT_GE(RecordedMinMargin(sc, out), 0.0);
    EXPECT_LE(out.summary.final_error_px, sc.stop.convergence_px);
  }
}

// Planar cases of the family (seed 101, no noise) where no factorisation of the homography has every point in
// front under the estimated camera: refused as planning_failed before the decomposition's rule 4
// (estimators/reconstruction.h), planned from the constrained fit and won now, inside the image.
TEST(Reconstruction, PlanarCasesNoCandidateInFrontArePlannedAndWon) {
  for (const long index : {6L, 24L, 77L}) {
    SCOPED_TRACE("unknown_uncalibrated seed 101 case " + std::to_string(index));
    const Scenario sc = GeneratedCase("unknown_uncalibrated", 101, index);
    ASSERT_EQ(sc.noise.sigma_px, 0.0);
    const RunOutput out = RunCase(sc);
    ASSERT_TRUE(out.plan.IsSolutionUsable()) << out.summary.message;
    EXPECT_EQ(out.summary.status, Status::kSuccess) << out.summary.message;
    EXPECT_GE(RecordedMinMargin(sc, out), 0.0);
  }
}

// The keys are checked while reading, naming the key; what the learned laws cannot pair is refused.
TEST(Replanning, ScenarioKeysAreChecked) {
  const std::string path = testing_util::SourcePath("bench/scenarios/paper/known_planar.yaml");
  const std::vector<std::pair<std::vector<std::string>, std::string>> bad = {
      {{"control.replan=maybe"}, "control.replan"},
      {{"control.replan_error_px=0"}, "control.replan_error_px"},
      {{"control.replan_interval_s=-1"}, "control.replan_interval_s"},
      {{"control.replan_max=-1"}, "control.replan_max"},
      {{"control.replan_anchor=yes"}, "control.replan_anchor"},
      {{"control.replan_other_view=1"}, "control.replan_other_view"},
      {{"control.jacobian=learned"}, "control.jacobian"},
      {{"control.adaptive_noise_px=0"}, "control.adaptive_noise_px"},
      {{"control.jacobian=adaptive", "disturbances.latency_periods=2"}, "control.jacobian"},
      {{"control.jacobian=adaptive", "control.tracker=predictive"}, "control.jacobian"}};
  for (const auto& b : bad) {
    Scenario sc;
    std::string error;
    EXPECT_FALSE(LoadScenario(path, b.first, &sc, &error)) << b.second;
    EXPECT_NE(error.find(b.second), std::string::npos) << error;
  }
  Scenario sc;
  std::string error;
  ASSERT_TRUE(LoadScenario(path, {"control.jacobian=adaptive", "control.replan=on", "control.replan_max=3"}, &sc, &error))
      << error;
  EXPECT_TRUE(sc.control.jacobian_adaptive());
  EXPECT_TRUE(sc.control.replan);
  EXPECT_EQ(sc.control.replan_max, 3);
}

// replan_max = 0 is the run without replanning, bit for bit.
TEST(Replanning, NoReplanIsTheLoopWithout) {
  const RunOutput a = RunCase(GeneratedCase("unknown_uncalibrated", 101, 21, {"control.replan=off", "control.jacobian=model"}));
  const RunOutput b = RunCase(
      GeneratedCase("unknown_uncalibrated", 101, 21, {"control.replan=on", "control.replan_max=0", "control.jacobian=model"}));
  ASSERT_EQ(a.record.s_px.size(), b.record.s_px.size());
  for (size_t k = 0; k < a.record.s_px.size(); ++k) ASSERT_EQ(a.record.s_px[k], b.record.s_px[k]);
  EXPECT_EQ(a.summary.status, b.summary.status);
}

}  // namespace
}  // namespace vsplan
