// control.jacobian: broyden (issue 12): the feed-forward tracking law with an interaction matrix corrected on
// line (planners/classic/broyden.h), on the unknown_calibrated cases where the model's Lhat makes it unstable.
#include "planners/classic/broyden.h"

#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>

#include "bench/generate.h"
#include "core/interaction.h"
#include "pipeline/run.h"
#include "test_util.h"

namespace vsplan {
namespace {

// The paper's single plan and model matrix unless `sets` says otherwise (the defaults of issue 26 replan and
// adapt: tests/robust_loop_test.cc).
Scenario GeneratedCase(const std::string& family, std::uint64_t seed, long index,
                       const std::vector<std::string>& extra_sets = {}) {
  std::vector<std::string> sets = {"control.replan=off", "control.jacobian=model"};
  sets.insert(sets.end(), extra_sets.begin(), extra_sets.end());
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

// The smallest real part of the eigenvalues of Lhat^+ L: the linearised feed-forward law is stable only while
// it is positive.
double SmallestRealEigenvalue(const InteractionMat& Lhat, const InteractionMat& L) {
  const Eigen::MatrixXd P = Lhat.completeOrthogonalDecomposition().pseudoInverse();
  const Eigen::Matrix<double, 6, 6> M = P * L;
  return Eigen::EigenSolver<Eigen::Matrix<double, 6, 6>>(M).eigenvalues().real().minCoeff();
}

TEST(BroydenOptions, DefaultsAreValidAndBoundsAreNamed) {
  std::string error;
  EXPECT_TRUE(BroydenOptions{}.IsValid(&error)) << error;
  BroydenOptions o;
  o.rate = 1.5;
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_NE(error.find("control.broyden_rate"), std::string::npos) << error;
}

// Before any image motion, the correction is zero: the first twist is the feed-forward law's.
TEST(BroydenTracker, FirstPeriodIsTheFeedForwardLaw) {
  const Scenario sc = GeneratedCase("unknown_calibrated", 1, 86);
  const RunOutput out = RunCase(sc);
  ReferenceTrajectory ref;
  ASSERT_TRUE(BuildReference(out.plan, sc.control.ReferencePeriod(), &ref, nullptr));
  ImageVec s = out.plan.image_px.front();
  s.array() += 1.5;
  ControllerSetup cs;
  cs.camera = sc.camera_estimated;
  cs.gain = sc.control.gain;
  cs.reference = &ref;
  Controller law(cs);
  Vector6d v_law, v_broyden;
  ASSERT_TRUE(law.Compute(0.0, s, PointVec(), &v_law));
  BroydenOptions o;
  o.gain = sc.control.gain;
  BroydenTracker tracker(sc.camera_estimated, &ref, o);
  ASSERT_TRUE(tracker.Compute(0.0, s, &v_broyden));
  EXPECT_LT((v_law - v_broyden).norm(), 1e-12);
  EXPECT_EQ(tracker.updates(), 0);
  EXPECT_EQ(tracker.correction().norm(), 0.0);
}

// unknown_calibrated seed 1: case 86 (46 % intrinsic error, dhat* = 0.65 d*) stalls beside the goal with the
// model's Lhat, which is locally unstable there (an eigenvalue of Lhat^+ L at the true desired pose is
// negative); 202 (42 %) and 106 (32 %) leave the image (the law turns unstable at t = 0 and at t = 24 s). With
// the Broyden-corrected matrix all three reach the true desired image.
TEST(BroydenTracker, SucceedsWhereTheModelInteractionMatrixIsUnstable) {
  for (const long index : {86L, 202L, 106L}) {
    SCOPED_TRACE("unknown_calibrated seed 1 case " + std::to_string(index));
    const RunOutput model = RunCase(GeneratedCase("unknown_calibrated", 1, index));
    ASSERT_EQ(model.plan.status, Status::kSuccess);
    EXPECT_NE(model.summary.status, Status::kSuccess) << model.summary.message;
    const RunOutput broyden = RunCase(GeneratedCase("unknown_calibrated", 1, index, {"control.jacobian=broyden"}));
    EXPECT_EQ(broyden.summary.status, Status::kSuccess) << broyden.summary.message;
    EXPECT_LE(broyden.summary.final_error_px, 0.5);
  }
  // Case 86: the eigenvalue that makes the stall, at the true desired pose.
  const Scenario sc = GeneratedCase("unknown_calibrated", 1, 86);
  const RunOutput out = RunCase(sc);
  ImageVec s;
  PointVec Z;
  ASSERT_TRUE(ProjectPoints(sc.camera_true, sc.desired_T_target, sc.points_target, &s, &Z));
  InteractionMat L, Lhat;
  StackedInteraction(sc.camera_true, s, Z, &L);
  StackedInteraction(sc.camera_estimated, out.plan.image_px.back(), out.plan.depths.back(), &Lhat);
  EXPECT_LT(SmallestRealEigenvalue(Lhat, L), 0.0);
  EXPECT_EQ(out.summary.status, Status::kNotConverged);
}

// The default (issue 26) is the adaptive matrix: `control.jacobian: adaptive` is the run without the key, bit
// for bit.
TEST(BroydenTracker, AdaptiveIsTheDefault) {
  FamilyConfig c;
  std::string yaml, error;
  ASSERT_TRUE(MakeFamilyConfig("unknown_calibrated", 1, 4, {}, &c, &error)) << error;
  ASSERT_TRUE(GenerateCaseYaml(c, 3, &yaml, &error)) << error;
  Scenario plain, adaptive;
  ASSERT_TRUE(LoadScenarioFromString(yaml, "t", {}, &plain, &error)) << error;
  ASSERT_TRUE(LoadScenarioFromString(yaml, "t", {"control.jacobian=adaptive"}, &adaptive, &error)) << error;
  EXPECT_EQ(plain.control.jacobian, ControlSettings::kJacobianAuto);
  const RunOutput a = RunCase(plain);
  const RunOutput b = RunCase(adaptive);
  ASSERT_EQ(a.record.s_px.size(), b.record.s_px.size());
  for (size_t k = 0; k < a.record.s_px.size(); ++k) ASSERT_EQ(a.record.s_px[k], b.record.s_px[k]);
  EXPECT_EQ(a.summary.status, b.summary.status);
}

// What the update cannot pair is refused while reading, naming the key.
TEST(BroydenTracker, ScenarioRefusesWhatTheUpdateCannotPair) {
  const std::string path = testing_util::SourcePath("bench/scenarios/paper/known_planar.yaml");
  const std::vector<std::pair<std::vector<std::string>, std::string>> bad = {
      {{"control.jacobian=broyden", "disturbances.latency_periods=2"}, "control.jacobian"},
      {{"control.jacobian=broyden", "disturbances.frame_period_s=0.12"}, "control.jacobian"},
      {{"control.jacobian=broyden", "control.tracker=predictive"}, "control.jacobian"},
      {{"control.broyden_rate=1.5"}, "control.broyden_rate"},
      {{"control.broyden_min_motion_px=-1"}, "control.broyden_min_motion_px"},
      {{"control.jacobian=learned"}, "control.jacobian"}};
  for (const auto& b : bad) {
    Scenario sc;
    std::string error;
    EXPECT_FALSE(LoadScenario(path, b.first, &sc, &error)) << b.second;
    EXPECT_NE(error.find(b.second), std::string::npos) << error;
  }
  Scenario sc;
  std::string error;
  EXPECT_TRUE(LoadScenario(path, {"control.jacobian=broyden", "control.broyden_rate=1"}, &sc, &error)) << error;
  EXPECT_TRUE(sc.control.jacobian_broyden());
}

}  // namespace
}  // namespace vsplan
