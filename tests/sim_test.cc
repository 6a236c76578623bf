// The closed loop end to end on the shipped paper scenarios: the figures issue 2 is held to.
#include <gtest/gtest.h>

#include "core/control.h"
#include "pipeline/run.h"
#include "estimators/pose.h"
#include "test_util.h"

namespace vsplan {
namespace {

using testing_util::LoadPaperScenario;

RunSummary RunIt(const Scenario& sc, const std::string& planner = "") {
  RunOutput out;
  std::string e;
  EXPECT_TRUE(RunScenario(sc, BuiltinRegistry(), planner, &out, &e)) << e;
  return out.summary;
}

bool IsNamedFailure(Status s) {
  return s == Status::kFeatureLost || s == Status::kJointLimit || s == Status::kLocalMinimum ||
         s == Status::kNotConverged || s == Status::kPlanningFailed;
}

TEST(KnownPlanar, PotentialFieldTracksInsideTheImage) {
  const RunSummary s = RunIt(LoadPaperScenario("known_planar"));
  EXPECT_EQ(s.status, Status::kSuccess) << s.message;
  EXPECT_GE(s.planned_min_margin_px, 0.0);
  EXPECT_GE(s.tracked_min_margin_px, 0.0);
  EXPECT_LT(s.max_tracking_error_px, 5.0);
  EXPECT_LT(s.final_error_px, 1.0);
}

TEST(KnownPlanar, StraightLineLosesPoints) {
  const RunSummary s = RunIt(LoadPaperScenario("known_planar"), "straight_line");
  EXPECT_LT(s.planned_min_margin_px, 0.0);
  EXPECT_EQ(s.status, Status::kFeatureLost) << s.message;
}

TEST(KnownPlanar, ClassicalControllersFailWithANamedStatus) {
  for (const char* name : {"ibvs_classic", "pbvs"}) {
    const RunSummary s = RunIt(LoadPaperScenario("known_planar"), name);
    EXPECT_TRUE(IsNamedFailure(s.status)) << name << ": " << ToString(s.status) << " " << s.message;
  }
}

// Fig. 10: a constant reference with correct intrinsics moves the points on (nearly) straight lines; with a
// 40% error the lines bend; the straight planned reference with the same error is followed.
TEST(Fig10, PlannedReferenceIsRobustToIntrinsicErrors) {
  const RunSummary exact = RunIt(LoadPaperScenario("fig10", {"estimated_camera.error_percent=0"}), "ibvs_classic");
  const RunSummary bent = RunIt(LoadPaperScenario("fig10"), "ibvs_classic");
  const RunSummary planned = RunIt(LoadPaperScenario("fig10"), "image_line");
  EXPECT_EQ(exact.status, Status::kSuccess) << exact.message;
  EXPECT_EQ(planned.status, Status::kSuccess) << planned.message;
  EXPECT_LT(planned.max_line_deviation_px, 3.0);
  EXPECT_GT(bent.max_line_deviation_px, 5.0 * planned.max_line_deviation_px);
  EXPECT_GT(bent.max_line_deviation_px, 10.0);
  std::cout << "fig10 max distance to the straight image line: constant s*, 0% error "
            << exact.max_line_deviation_px << " px; constant s*, 40% " << bent.max_line_deviation_px
            << " px; planned s*(t), 40% " << planned.max_line_deviation_px << " px\n";
}

TEST(Tracking, FeedForwardReducesTheTrackingError) {
  const RunSummary with = RunIt(LoadPaperScenario("known_planar"));
  const RunSummary without = RunIt(LoadPaperScenario("known_planar", {"control.feed_forward=false"}));
  EXPECT_LT(with.max_tracking_error_px, without.max_tracking_error_px);
}

// control.reference_period_s plays the same planned path more slowly: the run lasts that much longer, the
// planned path is the same, and the tracking error (a lag under calibration errors) shrinks.
TEST(Tracking, SlowerReferenceSamePathSmallerLag) {
  const std::vector<std::string> base = {"control.reference_period_s=0.04"};
  RunOutput fast, slow;
  std::string e;
  ASSERT_TRUE(RunScenario(LoadPaperScenario("unknown_planar_coarse", base), BuiltinRegistry(), "", &fast, &e)) << e;
  ASSERT_TRUE(RunScenario(LoadPaperScenario("unknown_planar_coarse", {"control.reference_period_s=0.16"}),
                          BuiltinRegistry(), "", &slow, &e)) << e;
  ASSERT_EQ(fast.plan.image_px.size(), slow.plan.image_px.size());
  const size_t n = fast.plan.image_px.size();
  ASSERT_GT(fast.record.t_s.size(), 2u);
  // The reference ends at (n - 1) T: the slow run is about 4 times as long.
  EXPECT_GT(slow.record.t_s.back(), 3.5 * (n - 1) * 0.04);
  EXPECT_LT(fast.record.t_s.back(), (n - 1) * 0.04 + 20.0 + 1e-9);
  EXPECT_LT(slow.summary.max_tracking_error_px, 0.5 * fast.summary.max_tracking_error_px);
  // 0 (the default) is the control period.
  const Scenario d = LoadPaperScenario("known_planar");
  EXPECT_EQ(d.reference_period_s, 0.0);
  EXPECT_EQ(d.ReferencePeriod(), d.period_s);
}

// planner.poses: from_images estimates both poses from the measured images with the estimated camera
// (estimators/pose.h). Exact camera and images: the given poses to 1e-8. 20% intrinsic error: other poses, but
// they reproject onto the measured images.
TEST(PosesFromImages, RecoverTheGivenPosesAndMatchTheMeasuredImages) {
  const Scenario exact = LoadPaperScenario("known_planar", {"planner.poses=from_images"});
  std::string e;
  const PlanningProblem p = MakeProblem(exact, &e);
  ASSERT_TRUE(e.empty()) << e;
  EXPECT_LT((p.initial_in_desired.t - exact.initial_in_desired.t).norm(), 1e-8);
  EXPECT_LT((p.initial_in_desired.R - exact.initial_in_desired.R).norm(), 1e-8);
  EXPECT_LT((p.desired_T_target.t - exact.desired_T_target.t).norm(), 1e-8);

  const Scenario wrong =
      LoadPaperScenario("known_planar", {"planner.poses=from_images", "estimated_camera.error_percent=20"});
  const PlanningProblem q = MakeProblem(wrong, &e);
  ASSERT_TRUE(e.empty()) << e;
  EXPECT_GT((q.initial_in_desired.t - wrong.initial_in_desired.t).norm(), 1e-3);
  // Four points, six pose parameters and a wrong camera: the fit is not exact. It is at least as good as the
  // true poses seen through the wrong camera, and as good as Gauss-Newton started from the truth.
  const Pose iTo_true = wrong.initial_in_desired.Inverse() * wrong.desired_T_target;
  const Pose iTo_est = q.initial_in_desired.Inverse() * q.desired_T_target;
  const Points3& X = q.points_target;
  for (int which = 0; which < 2; ++which) {
    const ImageVec& s = which == 0 ? q.initial_image_px : q.desired_image_px;
    const Pose& truth = which == 0 ? iTo_true : wrong.desired_T_target;
    const Pose& est = which == 0 ? iTo_est : q.desired_T_target;
    Pose gn = truth;
    ASSERT_TRUE(RefinePoseGaussNewton(q.camera, X, s, &gn, 50));
    const double rms = ReprojectionRmsPx(q.camera, X, s, est);
    EXPECT_LT(rms, ReprojectionRmsPx(q.camera, X, s, truth)) << which;
    EXPECT_LE(rms, ReprojectionRmsPx(q.camera, X, s, gn) + 1e-6) << which;
  }
  const RunSummary r = RunIt(wrong);
  EXPECT_EQ(r.status, Status::kSuccess) << r.message;
}

TEST(Noise, SameSeedSameNumbersOtherSeedOtherNumbers) {
  const std::vector<std::string> base = {"noise.sigma_px=0.5", "noise.seed=7"};
  const RunSummary a = RunIt(LoadPaperScenario("known_planar", base));
  const RunSummary b = RunIt(LoadPaperScenario("known_planar", base));
  const RunSummary c = RunIt(LoadPaperScenario("known_planar", {"noise.sigma_px=0.5", "noise.seed=8"}));
  EXPECT_EQ(a.max_tracking_error_px, b.max_tracking_error_px);
  EXPECT_EQ(a.final_error_px, b.final_error_px);
  EXPECT_NE(a.max_tracking_error_px, c.max_tracking_error_px);
  EXPECT_EQ(a.status, Status::kSuccess) << a.message;
}

}  // namespace
}  // namespace vsplan

namespace vsplan {
namespace {

// The paper's Figs. 20-21: without the joint potential joint 5 reaches its limit; with both it does not.
TEST(JointLimits, OnlyBothPotentialsKeepTheJointsInside) {
  const RunSummary both = RunIt(testing_util::LoadPaperScenario("joint_limits"));
  const RunSummary straight = RunIt(testing_util::LoadPaperScenario("joint_limits"), "straight_line");
  const RunSummary vis = RunIt(testing_util::LoadPaperScenario("joint_limits", {"planner.options.chi=0"}));
  EXPECT_EQ(both.status, Status::kSuccess) << both.message;
  EXPECT_GE(both.planned_min_joint_margin, 0.0);
  EXPECT_GE(both.tracked_min_joint_margin, 0.0);
  EXPECT_GE(both.tracked_min_margin_px, 0.0);
  EXPECT_LT(both.max_tracking_error_px, 5.0);
  for (const RunSummary* s : {&straight, &vis}) {
    EXPECT_EQ(s->status, Status::kJointLimit) << s->message;
    EXPECT_LT(s->planned_min_joint_margin, 0.0);
    EXPECT_NE(s->message.find("joint 5"), std::string::npos) << s->message;
  }
}

// A joint path through the stretched-elbow singularity of the viper850 is refused, not followed.
TEST(JointLimits, PlannerRefusesASingularJointPath) {
  Scenario sc = testing_util::LoadPaperScenario("joint_limits");
  // Start with the elbow 0.01 rad from stretched (q3 = 1.79 rad), keeping the same initial camera view.
  const Pose iTo = sc.robot.CameraPose(sc.q_initial).Inverse() * sc.base_T_target;
  sc.q_initial(2) = 1.7895;
  sc.base_T_target = sc.robot.CameraPose(sc.q_initial) * iTo;
  const RunSummary s = RunIt(sc);
  EXPECT_EQ(s.plan_status, Status::kPlanningFailed) << s.message;
  EXPECT_NE(s.message.find("singularity"), std::string::npos) << s.message;
}

}  // namespace
}  // namespace vsplan
