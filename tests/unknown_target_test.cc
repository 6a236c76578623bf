// The unknown-target mode (issue 3, planner side): planning from the two images only.
#include <cmath>

#include <gtest/gtest.h>

#include "core/run.h"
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
  EXPECT_LT((p.initial_scaled.R - sc.initial_in_desired.R).norm(), 1e-6);
  EXPECT_LT((p.initial_scaled.t - sc.initial_in_desired.t / d).norm(), 1e-6);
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

}  // namespace
}  // namespace vsplan
