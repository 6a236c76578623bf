// The unknown-target mode (issue 3, planner side): planning from the two images only.
#include <cmath>
#include <cstdio>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "bench/generate.h"
#include "core/geometry.h"
#include "estimators/reconstruction.h"
#include "pipeline/run.h"
#include "test_util.h"

namespace vsplan {
namespace {

using testing_util::LoadPaperScenario;

PlanResult Plan(const Scenario& sc) {
  std::string e;
  const PlanningProblem p = MakeProblem(sc, &e);
  EXPECT_TRUE(e.empty()) << e;
  auto planner = BuiltinRegistry().Create(sc.planner, sc.planner_options, &e);
  EXPECT_NE(planner, nullptr) << e;
  return planner->Solve(p, Termination{});
}

TEST(UnknownTarget, TheReconstructionMatchesTheTruthWithCorrectCalibration) {
  const Scenario sc = LoadPaperScenario("unknown_planar_correct");
  std::string e;
  const PlanningProblem p = MakeProblem(sc, &e);
  ASSERT_TRUE(e.empty()) << e;
  EXPECT_FALSE(p.target_known);
  EXPECT_EQ(p.points_target.cols(), 0);
  Eigen::Vector3d n;
  double d = 0.0;
  ASSERT_TRUE(TruePlane(sc, &n, &d));
  EXPECT_NEAR(d, 0.35, 1e-4);  // the placement in the file is rounded to 0.1 mm and 0.01 deg
  EXPECT_LT((p.n_star - n).norm(), 1e-6);
  EXPECT_LT((p.initial_scaled.R - sc.desired_T_initial.R).norm(), 1e-6);
  EXPECT_LT((p.initial_scaled.t - sc.desired_T_initial.t / d).norm(), 1e-6);
}

// With the visibility potential alone, (L M)^+ does not depend on d*: neither does the planned image path.
TEST(UnknownTarget, VisibilityOnlyPlanDoesNotDependOnDhat) {
  const PlanResult a = Plan(LoadPaperScenario("unknown_planar_correct", {"target.d_hat_m=0.2"}));
  const PlanResult b = Plan(LoadPaperScenario("unknown_planar_correct", {"target.d_hat_m=0.7"}));
  ASSERT_EQ(a.status, Status::kSuccess) << a.message;
  ASSERT_EQ(a.image_px.size(), b.image_px.size());
  double worst = 0.0;
  for (size_t k = 0; k < a.image_px.size(); ++k) worst = std::max(worst, (a.image_px[k] - b.image_px[k]).cwiseAbs().maxCoeff());
  EXPECT_LT(worst, 1e-6);
  // The depths do scale with dhat*.
  EXPECT_NEAR(b.depths[0](0) / a.depths[0](0), 3.5, 1e-9);
}

// Issue 16: the planner's image of the reconstructed initial pose, (22)-(24) at initial_scaled, against the
// measured initial image. Before, on the non-planar target, the decomposition's A-hat R^T t_d was not the epipole
// of F and the off-plane points were off by 6.9 px (coarse) and 12.6 px (bad). The files have no noise: with the
// true intrinsics the match is exact; with wrong ones what remains is the bundle adjustment's model residual
// (0.61 / 1.03 px measured; no Euclidean structure seen by A-hat fits both images exactly), bounded here by
// 1.5 px. With 0.5 px noise it stays within 5 sigma sqrt(2) (noise in both images) plus that residual.
double PredictedInitialErrorPx(const PlanningProblem& p) {
  ScaledScene scene;
  ImageVec s;
  EXPECT_EQ(MakeScaledScene(p.camera, p.n_star, p.desired_image_px, p.plane_ratios, &scene), EstimateStatus::kOk);
  EXPECT_EQ(PredictImage(scene, p.initial_scaled.R, p.initial_scaled.t, &s), EstimateStatus::kOk);
  double worst = 0.0;
  for (int j = 0; j < s.size() / 2; ++j) {
    worst = std::max(worst, (s.segment<2>(2 * j) - p.initial_image_px.segment<2>(2 * j)).norm());
  }
  return worst;
}

TEST(UnknownTarget, NonPlanarPredictedInitialImageMatchesTheMeasurement) {
  struct Case {
    const char* scenario;
    std::vector<std::string> sets;
    double bound_px;
  };
  const double noisy = 5.0 * 0.5 * std::sqrt(2.0);
  const std::vector<Case> cases = {
      {"unknown_nonplanar_correct", {}, 1e-6},
      {"unknown_nonplanar_coarse", {}, 1.5},
      {"unknown_nonplanar_bad", {}, 1.5},
      {"unknown_nonplanar_correct", {"noise.sigma_px=0.5"}, noisy},
      {"unknown_nonplanar_bad", {"noise.sigma_px=0.5"}, noisy + 1.5},
  };
  for (const Case& c : cases) {
    std::string e;
    const PlanningProblem p = MakeProblem(LoadPaperScenario(c.scenario, c.sets), &e);
    ASSERT_TRUE(e.empty()) << c.scenario << ": " << e;
    const double err = PredictedInitialErrorPx(p);
    std::printf("%s%s: predicted vs measured initial image, max %.3g px\n", c.scenario,
                c.sets.empty() ? "" : " (0.5 px noise)", err);
    EXPECT_LT(err, c.bound_px) << c.scenario;
  }
}

// ---- Issue 26: the reconstruction of the generated family unknown_calibrated, as a run builds its problem ----

struct FamilyReconstruction {
  int planar = 0, non_planar = 0;
  int refused = 0;              // MakeProblem's setup error (a run's planning_failed for every planner)
  int wrong_planar = 0;         // rotation of initial_scaled > 1 deg from the truth
  int wrong_planar_visible = 0;  // ... whose predicted initial image is off the measured one (the images could tell)
  int wrong_non_planar = 0;
  double worst_non_planar_px = 0.0;  // max over the non-planar cases of PredictedInitialErrorPx
  std::vector<std::string> refused_names;
};

// Cases 0..count-1 of unknown_calibrated (seed, params), the images with sigma_px noise.
FamilyReconstruction ReconstructFamily(std::uint64_t seed, long count,
                                       const std::vector<std::pair<std::string, std::string>>& params,
                                       double sigma_px) {
  FamilyReconstruction r;
  FamilyConfig cfg;
  std::string e;
  EXPECT_TRUE(MakeFamilyConfig("unknown_calibrated", seed, count, params, &cfg, &e)) << e;
  for (long i = 0; i < count; ++i) {
    Scenario sc;
    if (!GenerateCaseScenario(cfg, i, "issue26", &sc, &e)) {
      ADD_FAILURE() << e;
      continue;
    }
    sc.noise.sigma_px = sigma_px;
    const bool planar = sc.target_kind == "planar4";
    (planar ? r.planar : r.non_planar)++;
    std::string err;
    const PlanningProblem p = MakeProblem(sc, &err);
    if (!err.empty()) {
      ++r.refused;
      r.refused_names.push_back(sc.name + ": " + err);
      continue;
    }
    const double rot_deg = RotationToThetaU(p.initial_scaled.R.transpose() * sc.desired_T_initial.R).norm() * 180.0 / M_PI;
    const double pred_px = PredictedInitialErrorPx(p);
    if (planar && rot_deg > 1.0) {
      ++r.wrong_planar;
      r.wrong_planar_visible += pred_px < 1e-6 ? 0 : 1;
    }
    if (!planar) {
      r.wrong_non_planar += rot_deg > 1.0 ? 1 : 0;
      r.worst_non_planar_px = std::max(r.worst_non_planar_px, pred_px);
    }
  }
  return r;
}

// Exact intrinsics, no noise, the family's ranges and the wider ones (rotations 100-180 deg, translations
// 0.8 m), 2 x 1000 cases each: no case refused, every non-planar case reconstructed exactly, and a planar case on
// the wrong branch only where the twin reproduces both images (the twofold ambiguity of a plane, which the two
// images cannot resolve: tests/estimators_test.cc, Homography.DecompositionBranchOverSeededPlanarCases). Measured:
// 4 of 511 and 4 of 513 planar cases (default ranges, seeds 1 and 2), 3 of 511 and 10 of 504 (wider) on the twin.
TEST(UnknownTarget, GeneratedCasesWithExactIntrinsicsAreReconstructed) {
  const std::vector<std::pair<std::string, std::string>> exact = {{"error_max_percent", "0"}};
  std::vector<std::pair<std::string, std::string>> wide = exact;
  wide.push_back({"rotation_min_deg", "100"});
  wide.push_back({"translation_m", "0.8"});
  for (const auto& params : {exact, wide}) {
    for (std::uint64_t seed : {1u, 2u}) {
      const FamilyReconstruction r = ReconstructFamily(seed, 1000, params, 0.0);
      std::printf("unknown_calibrated seed %d%s, exact intrinsics: %d planar (%d on the twin branch), %d non-planar "
                  "(%d wrong, worst predicted initial image %.1e px), %d refused\n",
                  static_cast<int>(seed), params.size() > 1 ? " (rotations 100-180 deg, 0.8 m)" : "", r.planar,
                  r.wrong_planar, r.non_planar, r.wrong_non_planar, r.worst_non_planar_px, r.refused);
      EXPECT_EQ(r.refused, 0) << (r.refused_names.empty() ? "" : r.refused_names.front());
      EXPECT_EQ(r.wrong_non_planar, 0);
      EXPECT_LT(r.worst_non_planar_px, 1e-6);
      EXPECT_EQ(r.wrong_planar_visible, 0);
      EXPECT_LE(r.wrong_planar, 10);  // the measured counts (4, 4, 3, 10): a worse tie-break shows here
    }
  }
}

// A non-planar case with a valid reconstruction is not refused (issue 26). Before, with 0.5 px of noise, the
// 8-point F of the fundamental route put the epipole far from the true one (an epipole near infinity moved into
// the image), no decomposition constrained to it had the plane points in front of both cameras, and MakeProblem
// refused the case: 71 of 1474 non-planar cases of seeds 1-3 with exact intrinsics, 73 of 1474 with the family's
// intrinsic errors; 1 of 976 without noise with intrinsic errors (seed 2, case 254). Now the bundle adjustment also
// starts from the unconstrained decomposition of G and from the essential matrix (ReconstructNonPlanar): none is
// refused, and with exact intrinsics the predicted initial image stays within 5 sigma sqrt(2) of the measurement
// (noise in both images; 2.5 px measured). Checked to fail on the former code: 25 + 21 (exact intrinsics) and
// 20 + 27 (intrinsic errors) of the cases below refused, and one predicted 5.4 px off.
TEST(UnknownTarget, GeneratedNonPlanarCasesWithNoiseAreNotRefused) {
  const double sigma = 0.5;
  for (bool exact : {true, false}) {
    std::vector<std::pair<std::string, std::string>> params;
    if (exact) params.push_back({"error_max_percent", "0"});
    for (std::uint64_t seed : {1u, 2u}) {
      const FamilyReconstruction r = ReconstructFamily(seed, 1000, params, sigma);
      std::printf("unknown_calibrated seed %d, %s, %.1f px noise: %d non-planar, worst predicted initial image %.2f "
                  "px, %d refused\n",
                  static_cast<int>(seed), exact ? "exact intrinsics" : "intrinsic errors 0-50 %", sigma, r.non_planar,
                  r.worst_non_planar_px, r.refused);
      EXPECT_EQ(r.refused, 0) << (r.refused_names.empty() ? "" : r.refused_names.front());
      if (exact) {
        EXPECT_LT(r.worst_non_planar_px, 5.0 * sigma * std::sqrt(2.0));
      }
    }
  }
}

// The same independence from dhat* on the non-planar target (a reconstruction of its own, issue 16).
TEST(UnknownTarget, NonPlanarVisibilityOnlyPlanDoesNotDependOnDhat) {
  const PlanResult a = Plan(LoadPaperScenario("unknown_nonplanar_bad", {"target.d_hat_m=0.5"}));
  const PlanResult b = Plan(LoadPaperScenario("unknown_nonplanar_bad", {"target.d_hat_m=1.5"}));
  ASSERT_EQ(a.status, Status::kSuccess) << a.message;
  ASSERT_EQ(a.image_px.size(), b.image_px.size());
  double worst = 0.0;
  for (size_t k = 0; k < a.image_px.size(); ++k) {
    worst = std::max(worst, (a.image_px[k] - b.image_px[k]).cwiseAbs().maxCoeff());
  }
  EXPECT_LT(worst, 1e-6);
  EXPECT_NEAR(b.depths[0](0) / a.depths[0](0), 3.0, 1e-9);
}

TEST(UnknownTarget, CorrectCalibrationSucceedsAndIsCloseToTheKnownModelPath) {
  RunOutput out;
  std::string e;
  ASSERT_TRUE(RunScenario(LoadPaperScenario("unknown_planar_correct"), BuiltinRegistry(), "", &out, &e)) << e;
  EXPECT_EQ(out.summary.status, Status::kSuccess) << out.summary.message;
  EXPECT_GE(out.summary.tracked_min_margin_px, 0.0);
  EXPECT_LT(out.summary.max_tracking_error_px, 5.0);
  // The known-model plan of the same motion: its image path, compared point by point with the nearest sample.
  const PlanResult known = Plan(LoadPaperScenario("unknown_planar_correct", {"target.known=true"}));
  ASSERT_EQ(known.status, Status::kSuccess) << known.message;
  double worst = 0.0;
  for (const auto& s : out.plan.image_px) {
    double best = 1e300;
    for (const auto& t : known.image_px) best = std::min(best, (s - t).cwiseAbs().maxCoeff());
    worst = std::max(worst, best);
  }
  std::cout << "known vs unknown planned image paths, max distance " << worst << " px\n";
  // Not identical: Y is [t / d* ; theta-u] here and [t ; theta-u] there, so the step and the balance of the
  // forces differ once the repulsion acts; close, as the paper observes.
  EXPECT_LT(worst, 15.0);
}

// The baselines get no more than the planner for an unknown target: PBVS (which needs the model) refuses,
// image_line takes its depths from the reconstruction, classical IBVS uses the reconstructed desired depths.
TEST(UnknownTarget, BaselinesSeeOnlyTheReconstruction) {
  const Scenario sc = LoadPaperScenario("unknown_planar_correct");
  std::string e;
  const PlanningProblem p = MakeProblem(sc, &e);
  ASSERT_TRUE(e.empty()) << e;
  auto pbvs = BuiltinRegistry().Create("pbvs", Options{}, &e);
  const PlanResult rp = pbvs->Solve(p, Termination{});
  EXPECT_EQ(rp.status, Status::kInvalidInput);
  EXPECT_NE(rp.message.find("target.known"), std::string::npos) << rp.message;

  // image_line: with correct intrinsics the reconstructed depths are the true ones times dhat* / d*.
  auto line = BuiltinRegistry().Create("image_line", Options{}, &e);
  const PlanResult rl = line->Solve(p, Termination{});
  ASSERT_EQ(rl.status, Status::kSuccess) << rl.message;
  PointVec Zi, Zd;
  ASSERT_TRUE(ProjectPoints(sc.camera_true, sc.desired_T_initial.Inverse() * sc.desired_T_target, sc.points_target,
                            nullptr, &Zi));
  ASSERT_TRUE(ProjectPoints(sc.camera_true, sc.desired_T_target, sc.points_target, nullptr, &Zd));
  Eigen::Vector3d n;
  double d = 0.0;
  ASSERT_TRUE(TruePlane(sc, &n, &d));
  EXPECT_LT((rl.depths.front() - Zi * (p.d_hat_m / d)).cwiseAbs().maxCoeff(), 1e-6);
  EXPECT_LT((rl.depths.back() - Zd * (p.d_hat_m / d)).cwiseAbs().maxCoeff(), 1e-6);

  // ibvs_classic: the run depends on dhat* (the depths it uses), which it would not with measured depths.
  RunOutput a, b;
  ASSERT_TRUE(RunScenario(sc, BuiltinRegistry(), "ibvs_classic", &a, &e)) << e;
  ASSERT_TRUE(RunScenario(LoadPaperScenario("unknown_planar_correct", {"target.d_hat_m=0.2"}), BuiltinRegistry(),
                          "ibvs_classic", &b, &e))
      << e;
  ASSERT_GT(a.record.s_px.size(), 2u);
  ASSERT_GT(b.record.s_px.size(), 2u);
  EXPECT_GT((a.record.s_px[2] - b.record.s_px[2]).norm(), 1e-6);
}

// Every planner that plans a path for an unknown target: the plan is in the scaled Y = [t / d* ; theta-u], starts
// at the reconstructed initial pose, ends at Y* = 0, its image predicted by (22)-(24) stays inside, and the
// tracked run follows it.
class UnknownTargetPlanner : public testing::TestWithParam<const char*> {};

TEST_P(UnknownTargetPlanner, PlansTheScaledPathAndTracks) {
  const Scenario sc = LoadPaperScenario("unknown_planar_correct");
  RunOutput out;
  std::string e;
  ASSERT_TRUE(RunScenario(sc, BuiltinRegistry(), GetParam(), &out, &e)) << e;
  ASSERT_FALSE(out.problem.target_known);
  EXPECT_EQ(out.problem.points_target.cols(), 0);
  const PlanResult& r = out.plan;
  const RunSummary& m = out.summary;
  std::printf("unknown_planar_correct %s: %s\n  plan_time_ms %.1f length_m %.4f straightness %.4f "
              "margin %.3f px tracking %.3f px status %s\n",
              GetParam(), r.message.c_str(), m.plan_time_ms, m.camera_path_length_m, m.straightness,
              m.planned_min_margin_px, m.max_tracking_error_px, ToString(m.status));
  ASSERT_EQ(r.status, Status::kSuccess) << r.message;
  ASSERT_FALSE(r.poses_Y.empty());
  EXPECT_LT((r.poses_Y.front() - PoseToY(out.problem.initial_scaled)).norm(), 1e-12);
  EXPECT_EQ(r.poses_Y.back(), Vector6d::Zero());
  ASSERT_EQ(r.image_px.size(), r.poses_Y.size());
  ASSERT_EQ(r.depths.size(), r.poses_Y.size());
  for (const auto& Z : r.depths) EXPECT_GT(Z.minCoeff(), 0.0);
  EXPECT_GE(m.planned_min_margin_px, 0.0);
  ASSERT_TRUE(out.simulated);
  EXPECT_EQ(m.status, Status::kSuccess) << m.message;
  EXPECT_LT(m.max_tracking_error_px, 5.0);
}

INSTANTIATE_TEST_SUITE_P(Planners, UnknownTargetPlanner,
                         testing::Values("potential_field", "ompl_rrtconnect", "nlopt_slsqp", "nlopt_cobyla"),
                         [](const testing::TestParamInfo<const char*>& i) { return std::string(i.param); });

// The paper's figures of VII-C and VII-D, end to end (reconstruction from the images, plan, tracking with the
// true camera): every run succeeds with every point kept inside the image; on the planar target the tracking
// error stays below 5 px (correct, coarse) and 10 px (bad), on the planar and (since issue 16) the non-planar target.
struct PaperCase {
  const char* scenario;
  double max_tracking_px;  // 0: only success is required
};

class UnknownTargetPaper : public testing::TestWithParam<PaperCase> {};

TEST_P(UnknownTargetPaper, SucceedsInsideTheImage) {
  const PaperCase c = GetParam();
  RunOutput out;
  std::string e;
  ASSERT_TRUE(RunScenario(LoadPaperScenario(c.scenario), BuiltinRegistry(), "", &out, &e)) << e;
  const RunSummary& s = out.summary;
  std::cout << c.scenario << ": " << ToString(s.status) << ", planned margin " << s.planned_min_margin_px
            << " px, tracked margin " << s.tracked_min_margin_px << " px, max tracking error "
            << s.max_tracking_error_px << " px, final error " << s.final_error_px << " px\n";
  ASSERT_EQ(s.status, Status::kSuccess) << s.message;
  EXPECT_GT(s.planned_min_margin_px, 0.0);
  EXPECT_GT(s.tracked_min_margin_px, 0.0);
  EXPECT_LT(s.final_error_px, 0.5 + 1e-9);
  if (c.max_tracking_px > 0.0) {
    EXPECT_LT(s.max_tracking_error_px, c.max_tracking_px);
  }
}

INSTANTIATE_TEST_SUITE_P(Paper, UnknownTargetPaper,
                         testing::Values(PaperCase{"unknown_planar_correct", 5.0}, PaperCase{"unknown_planar_coarse", 5.0},
                                         PaperCase{"unknown_planar_bad", 10.0}, PaperCase{"unknown_nonplanar_correct", 5.0},
                                         PaperCase{"unknown_nonplanar_coarse", 5.0},
                                         PaperCase{"unknown_nonplanar_bad", 10.0}),
                         [](const testing::TestParamInfo<PaperCase>& i) { return std::string(i.param.scenario); });

}  // namespace
}  // namespace vsplan
