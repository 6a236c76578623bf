// The closed loop end to end on the shipped paper scenarios: the figures issue 2 is held to.
#include <cmath>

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
         s == Status::kNotConverged || s == Status::kPlanningFailed || s == Status::kGoalMissed;
}

// ---------------------------------------------------------------------------------------------------------
// Honest statuses (issue 10): success means the TRUE desired image was reached.

TEST(Status, EveryStatusHasANameThatRoundTrips) {
  ASSERT_EQ(AllStatuses().size(), static_cast<size_t>(Status::kGoalMissed) + 1);
  for (const Status st : AllStatuses()) {
    Status back = Status::kSuccess;
    ASSERT_TRUE(FromString(ToString(st), &back)) << ToString(st);
    EXPECT_EQ(back, st);
  }
  Status g;
  ASSERT_TRUE(FromString("goal_missed", &g));
  EXPECT_EQ(g, Status::kGoalMissed);
}

TEST(HonestSuccess, NoiseAllowanceIsFiveSigmaPlusHalfAPixelDiagonalWhenQuantised) {
  EXPECT_EQ(NoiseAllowancePx(0.0, false), 0.0);
  EXPECT_DOUBLE_EQ(NoiseAllowancePx(0.5, false), 2.5);
  EXPECT_DOUBLE_EQ(NoiseAllowancePx(0.0, true), 0.5 * std::sqrt(2.0));
  SimSetup sim;
  sim.stop.convergence_px = 1.5;
  sim.noise.sigma_px = 0.5;
  EXPECT_DOUBLE_EQ(SuccessTolerancePx(sim), 4.0);
}

// A random case (12.8 % intrinsic error, the poses given, not estimated from the images): the potential field
// plans its reference with the wrong camera, the loop tracks it to its end, 257 px from the true desired image.
// That was `success` (the stop rule took the error to either goal); it is goal_missed.
constexpr const char* kWrongReferenceScenario = R"yaml(
name: s13148
camera:
  width_px: 1920
  height_px: 1920
  intrinsics: {au: 1225.3683752198467, av: 1248.6918401775372, auv: 0, u0: 1017.6479450467697, v0: 1101.1455754553331}
estimated_camera: {error_percent: 12.794279500018654}
target:
  kind: points
  points_m: [[0.046968045537833514, 0.13497275310876206, 0], [0.12073081855783552, 0.092184106843720914, 0], [0.048613106434808429, -0.0014355863806398972, 0], [-0.07242446457617964, -0.017025583228554464, 0], [-0.042108948268436808, 0.10619038314997736, 0], [0.13862916229996591, -0.0077645638542816198, 0], [0.05028984456030916, -0.078130099177614112, 0], [0.095511847515985016, 0.025062067812256061, 0], [-0.14977747759935053, 0.11408800300866712, 0]]
desired:
  matrix: [[0.99998541467567092, 0.0014079997480681314, -0.0052142087257751289, -0.031398206047058508], [-0.001417309976112658, 0.99999740734274578, -0.0017822851113923192, 0.005978489930347229], [0.0052116857501312321, 0.0017896492662304738, 0.9999848176283207, 0.32249602241093217], [0, 0, 0, 1]]
initial:
  frame: camera_in_desired
  translation_m: [0.046270199461468556, 0.14263380199182529, -0.026635859820232696]
  theta_u_deg: [0, 0, 0]
planner:
  name: potential_field
  options: {alpha_px: 56.161455403651857, n_poses: 200}
control: {gain: 0.5, period_s: 0.04}
)yaml";

TEST(HonestSuccess, SettlingAtTheEndOfAWronglyPlannedReferenceIsGoalMissed) {
  Scenario sc;
  std::string e;
  // planner.poses: given (the file's poses through the wrong camera), the paper's single plan and law.
  ASSERT_TRUE(LoadScenarioFromString(kWrongReferenceScenario, "err_success_257px.yaml",
                                     {"planner.poses=given", "control.replan=off", "control.jacobian=model"}, &sc, &e))
      << e;
  const RunSummary s = RunIt(sc);
  EXPECT_EQ(s.plan_status, Status::kSuccess);
  EXPECT_EQ(s.status, Status::kGoalMissed) << s.message;
  EXPECT_GT(s.final_error_px, 100.0);
  EXPECT_NE(s.message.find("from the true desired image"), std::string::npos) << s.message;
}

// Issue 26: the same scenario with the defaults (planner.poses: auto estimates the poses from the images, the
// reference is anchored to the measured s_i and s*) reaches the true desired image.
TEST(HonestSuccess, KnownTargetWithACalibrationErrorReachesTheMeasuredDesiredImageByDefault) {
  Scenario sc;
  std::string e;
  ASSERT_TRUE(LoadScenarioFromString(kWrongReferenceScenario, "err_success_257px.yaml", {}, &sc, &e)) << e;
  EXPECT_TRUE(sc.poses_from_images);
  const RunSummary s = RunIt(sc);
  EXPECT_EQ(s.status, Status::kSuccess) << s.message;
  EXPECT_LE(s.final_error_px, sc.stop.convergence_px);
  // The exact camera keeps the file's poses.
  Scenario exact;
  ASSERT_TRUE(LoadScenarioFromString(kWrongReferenceScenario, "t.yaml", {"estimated_camera.error_percent=0"}, &exact, &e));
  EXPECT_FALSE(exact.poses_from_images);
}

// Simulate directly: classical IBVS whose goal image (the measured s* it is given) is the true desired image
// shifted by `shift_px`, from a small displacement, for `max_time_s`.
RunRecord SimulateShiftedGoal(double shift_px, double max_time_s) {
  const Scenario sc = LoadPaperScenario("known_planar");
  ControllerSetup cs;
  cs.camera = sc.camera_true;
  cs.gain = 2.0;
  cs.law = ControlLaw::kIbvsConstant;
  cs.interaction = InteractionAt::kDesired;
  ImageVec s_true;
  EXPECT_TRUE(ProjectPoints(sc.camera_true, sc.desired_T_target, sc.points_target, &s_true, &cs.desired_depth_m));
  cs.desired_image_px = s_true;
  for (int j = 0; j < s_true.size() / 2; ++j) cs.desired_image_px(2 * j) += shift_px;
  Controller c(cs);
  SimSetup sim;
  sim.camera_true = sc.camera_true;
  sim.points_target = sc.points_target;
  sim.desired_T_target = sc.desired_T_target;
  sim.desired_T_initial = Pose::FromThetaU({0.01, -0.01, 0.02}, {0.0, 0.0, 0.05});
  sim.desired_image_px = s_true;
  sim.stop.convergence_px = 0.5;
  sim.time_limit_s = max_time_s;
  return Simulate(sim, &c);
}

TEST(HonestSuccess, SettlingOnAGoalAwayFromTheTrueDesiredImageIsGoalMissed) {
  const RunRecord near = SimulateShiftedGoal(0.0, 30.0);
  EXPECT_EQ(near.status, Status::kSuccess) << near.message;
  const RunRecord off = SimulateShiftedGoal(10.0, 30.0);
  EXPECT_EQ(off.status, Status::kGoalMissed) << off.message;
  EXPECT_NE(off.message.find("settled on the controller's goal image"), std::string::npos) << off.message;
}

// At the time limit: goal_missed when the controller's goal itself is beyond the tolerance from the true desired
// image (the run could not succeed by converging), not_converged otherwise.
TEST(HonestSuccess, TimeLimitWithAGoalAwayFromTheTrueDesiredImageIsGoalMissed) {
  const RunRecord near = SimulateShiftedGoal(0.0, 0.2);
  EXPECT_EQ(near.status, Status::kNotConverged) << near.message;
  const RunRecord off = SimulateShiftedGoal(10.0, 0.2);
  EXPECT_EQ(off.status, Status::kGoalMissed) << off.message;
  EXPECT_NE(off.message.find("time limit"), std::string::npos) << off.message;
}

// Genuine successes under calibration errors and noise keep their status: the paper's err20 variant (20 %
// intrinsic error, 0.5 px noise, convergence 1.5 px, poses from the images) of unknown_planar_correct ends
// 1.56 px from the true desired image: above convergence_px, within it plus the 5 sigma = 2.5 px allowance.
TEST(HonestSuccess, CalibrationErrorAndNoiseWithinTheAllowanceIsASuccess) {
  const Scenario sc = LoadPaperScenario("unknown_planar_correct",
                                        {"estimated_camera.error_percent=20", "noise.sigma_px=0.5",
                                         "stop.convergence_px=1.5", "planner.poses=from_images", "control.replan=off",
                                         "control.jacobian=model"});
  const RunSummary s = RunIt(sc);
  EXPECT_EQ(s.status, Status::kSuccess) << s.message;
  EXPECT_GT(s.final_error_px, sc.stop.convergence_px);
  EXPECT_LE(s.final_error_px, sc.stop.convergence_px + NoiseAllowancePx(sc.noise.sigma_px, sc.noise.quantise));
}

// Every success of the shipped paper scenarios is within the tolerance of the true desired image.
TEST(HonestSuccess, EveryPaperSuccessEndsWithinTheToleranceOfTheTrueDesiredImage) {
  for (const char* name : {"known_planar", "joint_limits", "fig10", "unknown_planar_bad", "unknown_nonplanar_bad"}) {
    const Scenario sc = LoadPaperScenario(name);
    const RunSummary s = RunIt(sc);
    if (s.status != Status::kSuccess) continue;
    EXPECT_LE(s.final_error_px, sc.stop.convergence_px + NoiseAllowancePx(sc.noise.sigma_px, sc.noise.quantise))
        << name;
  }
}

TEST(KnownPlanar, PotentialFieldTracksInsideTheImage) {
  const RunSummary s = RunIt(LoadPaperScenario("known_planar"));
  EXPECT_EQ(s.status, Status::kSuccess) << s.message;
  EXPECT_GE(s.planned_min_margin_px, 0.0);
  EXPECT_GE(s.tracked_min_margin_px, 0.0);
  EXPECT_LT(s.max_tracking_error_px, 5.0);
  EXPECT_LT(s.final_error_px, 1.0);
}

// Exactly 90 deg about the optical axis the mean interaction matrix has rank 4: the law uses its pseudo-inverse
// (the minimum-norm twist, as ViSP) and converges instead of stopping at t = 0 ("control law undefined").
TEST(ClassicalIbvs, MeanInteractionConvergesFromNinetyDegreesAboutTheOpticalAxis) {
  const Scenario sc = LoadPaperScenario("fig10", {"planner.options.interaction=mean", "initial.translation_m=[0,0,0]",
                                                  "initial.theta_u_deg=[0,0,90]", "estimated_camera.error_percent=0"});
  const RunSummary s = RunIt(sc, "ibvs_classic");
  EXPECT_EQ(s.status, Status::kSuccess) << s.message;
  EXPECT_LT(s.final_error_px, sc.stop.convergence_px);
  EXPECT_NEAR(s.camera_rotation_deg, 90.0, 1.0);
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

// image_line polls the Termination while it fills its samples: far more samples than a zero time limit allows
// is a timeout with the samples so far, not a full plan past the limit.
TEST(Fig10, ImageLineHonoursTheTimeLimit) {
  const Scenario sc = LoadPaperScenario("fig10");
  const PlanningProblem p = MakeProblem(sc);
  Options o;
  o.Set("n_poses", "100000");  // kMaxPlanPoses
  std::string e;
  auto planner = BuiltinRegistry().Create("image_line", o, &e);
  ASSERT_NE(planner, nullptr) << e;
  Termination term;
  term.max_time_s = 0.0;
  const PlanResult r = planner->Solve(p, term);
  EXPECT_EQ(r.status, Status::kTimeout) << r.BriefReport();
  EXPECT_LT(r.image_px.size(), 100001u);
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
  EXPECT_EQ(d.control.reference_period_s, 0.0);
  EXPECT_EQ(d.control.ReferencePeriod(), d.control.period_s);
}

// planner.poses: from_images estimates both poses from the measured images with the estimated camera
// (estimators/pose.h). Exact camera and images: the given poses to 1e-8. 20% intrinsic error: other poses, but
// they reproject onto the measured images.
TEST(PosesFromImages, RecoverTheGivenPosesAndMatchTheMeasuredImages) {
  const Scenario exact = LoadPaperScenario("known_planar", {"planner.poses=from_images"});
  std::string e;
  const PlanningProblem p = MakeProblem(exact, &e);
  ASSERT_TRUE(e.empty()) << e;
  EXPECT_LT((p.desired_T_initial.t - exact.desired_T_initial.t).norm(), 1e-8);
  EXPECT_LT((p.desired_T_initial.R - exact.desired_T_initial.R).norm(), 1e-8);
  EXPECT_LT((p.desired_T_target.t - exact.desired_T_target.t).norm(), 1e-8);

  const Scenario wrong =
      LoadPaperScenario("known_planar", {"planner.poses=from_images", "estimated_camera.error_percent=20"});
  const PlanningProblem q = MakeProblem(wrong, &e);
  ASSERT_TRUE(e.empty()) << e;
  EXPECT_GT((q.desired_T_initial.t - wrong.desired_T_initial.t).norm(), 1e-3);
  // Four points, six pose parameters and a wrong camera: the fit is not exact. It is at least as good as the
  // true poses seen through the wrong camera, and as good as Gauss-Newton started from the truth.
  const Pose iTo_true = wrong.desired_T_initial.Inverse() * wrong.desired_T_target;
  const Pose iTo_est = q.desired_T_initial.Inverse() * q.desired_T_target;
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

// With an arm and planner.poses: from_images, F* in the base is what the robot can know: its camera pose at
// q_initial (forward kinematics) times the estimated displacement, so that the arm at q_initial shows the
// image the estimated poses predict. With the true F*, a joint-space plan (attraction: joint) started 51 px
// off the measured image on joint_limits err20 (max tracking error 51 px at t = 0; 6.9 px with this F*).
TEST(PosesFromImages, WithAnArmTheDesiredFrameFollowsTheEstimatedDisplacement) {
  const Scenario wrong = LoadPaperScenario(
      "joint_limits", {"planner.poses=from_images", "estimated_camera.error_percent=20", "noise.sigma_px=0.5"});
  std::string e;
  const PlanningProblem p = MakeProblem(wrong, &e);
  ASSERT_TRUE(e.empty()) << e;
  ASSERT_NE(p.robot, nullptr);
  const Pose start = p.base_T_desired * p.desired_T_initial;  // the camera at q_initial, by the estimate
  const Pose fk = p.robot->CameraPose(p.q_initial);
  EXPECT_LT((start.t - fk.t).norm(), 1e-12);
  EXPECT_LT((start.R - fk.R).norm(), 1e-12);
  // The estimate differs from the truth, so the true F* would not satisfy this.
  const Pose true_base_T_desired = wrong.base_T_target * wrong.desired_T_target.Inverse();
  EXPECT_GT((true_base_T_desired.t - p.base_T_desired.t).norm(), 1e-3);
  // Exact poses (no from_images): the true F*, unchanged.
  const Scenario nominal = LoadPaperScenario("joint_limits");
  const PlanningProblem n = MakeProblem(nominal, &e);
  ASSERT_TRUE(e.empty()) << e;
  EXPECT_EQ((n.base_T_desired.t - (nominal.base_T_target * nominal.desired_T_target.Inverse()).t).norm(), 0.0);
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

// ---- Bounded work (issue 10) ----

// The unplanned laws run for the default 60 s: at 2e-4 s a period that is 300000 samples, more than a run
// may hold. Refused before the loop (it stored samples until bad_alloc), with the figures.
TEST(BoundedWork, TooManyControlPeriodsIsInvalidInput) {
  RunOutput out;
  std::string e;
  ASSERT_TRUE(RunScenario(LoadPaperScenario("fig10", {"control.period_s=2e-4", "stop.max_time_s=0"}), BuiltinRegistry(),
                          "ibvs_classic", &out, &e))
      << e;
  EXPECT_EQ(out.summary.status, Status::kInvalidInput) << out.summary.message;
  EXPECT_NE(out.summary.message.find("300000 control periods"), std::string::npos) << out.summary.message;
  EXPECT_NE(out.summary.message.find("default stop.max_time_s of 60 s"), std::string::npos) << out.summary.message;
  EXPECT_FALSE(out.simulated);
  // A planned reference: its duration (500 poses of 1000 s) is known after planning only.
  ASSERT_TRUE(RunScenario(LoadPaperScenario("fig10", {"control.reference_period_s=1000"}), BuiltinRegistry(),
                          "image_line", &out, &e))
      << e;
  EXPECT_EQ(out.summary.status, Status::kInvalidInput) << out.summary.message;
  EXPECT_NE(out.summary.message.find("the reference of"), std::string::npos) << out.summary.message;
}

// planner.options.n_poses: 1000000000 planned for 76 s and wrote 400 MB; the maximum is checked before.
TEST(BoundedWork, PosesPerPlanHaveADocumentedMaximum) {
  std::string e;
  Options huge, max;
  huge.Set("n_poses", "1000000000");
  max.Set("n_poses", "100000");
  for (const char* name : {"potential_field", "straight_line", "image_line"}) {
    EXPECT_FALSE(BuiltinRegistry().Create(name, huge, &e)) << name;
    EXPECT_NE(e.find("option 'n_poses' must be <= 100000 (poses per plan), got 1000000000"), std::string::npos) << e;
    EXPECT_TRUE(BuiltinRegistry().Create(name, max, &e)) << name << ": " << e;
  }
}

// control.gain: 1e300 made the camera pose NaN after one step, and the NaN error passed the convergence test:
// status success, final error 0.
TEST(BoundedWork, NonFinitePoseIsNeverASuccess) {
  const RunSummary s = RunIt(LoadPaperScenario("fig10", {"control.gain=1e300"}), "ibvs_classic");
  EXPECT_EQ(s.status, Status::kPlanningFailed) << s.message;
  EXPECT_NE(s.message.find("not finite"), std::string::npos) << s.message;
}

// Simulate itself refuses a time limit beyond kMaxSimSteps periods (it converted it to int before).
TEST(BoundedWork, SimulateRefusesTooLongARun) {
  const Scenario sc = LoadPaperScenario("fig10");
  RunOutput out;
  std::string e;
  ASSERT_TRUE(RunScenario(sc, BuiltinRegistry(), "ibvs_classic", &out, &e)) << e;
  ControllerSetup cs;
  cs.camera = sc.camera_estimated;
  cs.law = ControlLaw::kIbvsConstant;
  cs.desired_image_px = out.problem.desired_image_px;
  ProjectPoints(sc.camera_estimated, sc.desired_T_target, sc.points_target, nullptr, &cs.desired_depth_m);
  cs.points_target = sc.points_target;
  cs.desired_T_target = sc.desired_T_target;
  Controller controller(cs);
  SimSetup sim;
  sim.camera_true = sc.camera_true;
  sim.points_target = sc.points_target;
  sim.desired_T_target = sc.desired_T_target;
  sim.desired_T_initial = sc.desired_T_initial;
  sim.control.period_s = 1e-300;
  sim.time_limit_s = 1e10;
  const RunRecord rec = Simulate(sim, &controller);
  EXPECT_EQ(rec.status, Status::kInvalidInput) << rec.message;
  EXPECT_TRUE(rec.t_s.empty());
}

// stop.max_wall_s: the loop checks the wall clock (every 64 steps) and ends in timeout, with the time.
TEST(BoundedWork, WallClockLimitEndsTheRunInTimeout) {
  const RunSummary s = RunIt(LoadPaperScenario("fig10", {"stop.max_wall_s=1e-9", "control.gain=0.01"}), "ibvs_classic");
  EXPECT_EQ(s.status, Status::kTimeout) << s.message;
  EXPECT_NE(s.message.find("stop.max_wall_s"), std::string::npos) << s.message;
  EXPECT_NE(s.message.find("t = 2.52"), std::string::npos) << s.message;  // step 63 of 0.04 s
  const RunSummary unlimited = RunIt(LoadPaperScenario("fig10", {"stop.max_wall_s=0"}), "ibvs_classic");
  EXPECT_NE(unlimited.status, Status::kTimeout) << unlimited.message;
}

// A frame period that lround() overflowed (1e300 s meant "every period") is bounded at load; a long one
// within the bounds means what it says: one image at t = 0, then the camera holds its last command.
TEST(BoundedWork, LongFramePeriodIsOneFrame) {
  RunOutput out;
  std::string e;
  ASSERT_TRUE(RunScenario(LoadPaperScenario("fig10", {"disturbances.frame_period_s=100", "stop.max_time_s=4"}),
                          BuiltinRegistry(), "ibvs_classic", &out, &e))
      << e;
  ASSERT_TRUE(out.simulated);
  ASSERT_GT(out.record.twist.size(), 3u);
  for (size_t k = 0; k + 1 < out.record.twist.size(); ++k) {  // the last sample is the stop
    EXPECT_EQ(out.record.twist[k], out.record.twist[0]) << "step " << k;
  }
}

// control.ramp_s: the commanded twist grows as min(1, t / ramp_s) from rest, then is the law's own; the run
// still converges (classical IBVS starts with its largest twist).
TEST(SoftStart, RampScalesTheCommandedTwistFromRest) {
  RunOutput plain, ramped;
  std::string e;
  ASSERT_TRUE(RunScenario(LoadPaperScenario("fig10"), BuiltinRegistry(), "ibvs_classic", &plain, &e)) << e;
  ASSERT_TRUE(RunScenario(LoadPaperScenario("fig10", {"control.ramp_s=0.4"}), BuiltinRegistry(), "ibvs_classic",
                          &ramped, &e))
      << e;
  ASSERT_GT(ramped.record.twist.size(), 12u);
  EXPECT_EQ(ramped.record.twist[0], Vector6d::Zero());  // t = 0: the camera stays where it is
  // Step 1 (t = 0.04 s, no noise) sees the initial image again: a tenth of the law's first twist.
  EXPECT_TRUE(ramped.record.twist[1].isApprox(0.1 * plain.record.twist[0], 1e-9))
      << ramped.record.twist[1].transpose() << " vs " << plain.record.twist[0].transpose();
  // The largest commanded twist is lower: classical IBVS starts with its largest.
  auto peak = [](const RunRecord& r) {
    double m = 0.0;
    for (const Vector6d& v : r.twist) m = std::max(m, v.norm());
    return m;
  };
  EXPECT_LT(peak(ramped.record), 0.9 * peak(plain.record));
  EXPECT_EQ(ramped.summary.status, Status::kSuccess) << ramped.summary.message;
  EXPECT_EQ(plain.summary.status, Status::kSuccess) << plain.summary.message;
}

}  // namespace
}  // namespace vsplan
