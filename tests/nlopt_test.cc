// The NLopt trajectory-optimisation planners (planners/nlopt/): the B-spline basis, the path model, and the
// planners on the paper's scenarios, end to end through RunScenario.
#include "planners/nlopt/nlopt_planners.h"

#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "pipeline/run.h"
#include "planners/nlopt/trajectory_model.h"
#include "test_util.h"

namespace vsplan {
namespace {

using nlopt_traj::CubicBSplineBasis;
using nlopt_traj::ModelSettings;
using nlopt_traj::TrajectoryModel;
using testing_util::LoadPaperScenario;

// A paper scenario whose planner options also give the OMPL / NLopt planners' hard image margin
// (min_margin_px) the value of the scenario's potential-field band (alpha_px), as the paper suite does
// (bench/suites/paper.yaml): the two are separate keys, a planner swap does not carry one into the other.
Scenario LoadPaperScenarioWithMargin(const std::string& name) {
  Scenario sc = LoadPaperScenario(name);
  if (sc.planner_options.Has("alpha_px")) sc.planner_options.Set("min_margin_px", sc.planner_options.values().at("alpha_px"));
  return sc;
}

// ---------------------------------------------------------------------------------------------------------
// B-spline basis: partition of unity, exact end values, and dN/ds against central differences.
TEST(NloptBSpline, BasisIsAPartitionOfUnityWithExactEnds) {
  for (int n : {4, 5, 6, 9, 14}) {
    std::vector<double> B(n), dB(n);
    for (int k = 0; k <= 1000; ++k) {
      const double s = k / 1000.0;
      CubicBSplineBasis(n, s, B.data(), dB.data());
      double sum = 0.0, dsum = 0.0;
      for (int i = 0; i < n; ++i) {
        ASSERT_GE(B[i], -1e-15) << n << " " << s;
        sum += B[i];
        dsum += dB[i];
      }
      ASSERT_NEAR(sum, 1.0, 1e-14) << n << " " << s;
      ASSERT_NEAR(dsum, 0.0, 1e-11) << n << " " << s;
    }
    CubicBSplineBasis(n, 0.0, B.data(), nullptr);
    EXPECT_EQ(B[0], 1.0);
    for (int i = 1; i < n; ++i) EXPECT_EQ(B[i], 0.0) << n << " i " << i;
    CubicBSplineBasis(n, 1.0, B.data(), nullptr);
    for (int i = 0; i < n - 1; ++i) EXPECT_EQ(B[i], 0.0) << n << " i " << i;
    EXPECT_NEAR(B[n - 1], 1.0, 1e-15);
  }
}

TEST(NloptBSpline, DerivativeMatchesFiniteDifference) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> U(1e-4, 1.0 - 1e-4);
  for (int n : {4, 6, 9}) {
    std::vector<double> B(n), dB(n), Bp(n), Bm(n);
    for (int c = 0; c < 300; ++c) {
      const double s = U(rng), h = 1e-6;
      CubicBSplineBasis(n, s, B.data(), dB.data());
      CubicBSplineBasis(n, s + h, Bp.data(), nullptr);
      CubicBSplineBasis(n, s - h, Bm.data(), nullptr);
      for (int i = 0; i < n; ++i) {
        ASSERT_NEAR(dB[i], (Bp[i] - Bm[i]) / (2 * h), 1e-6 * (1 + std::abs(dB[i]))) << n << " s " << s << " i " << i;
      }
    }
  }
}

// The path: Y(0) = Y_i and Y(1) = 0 exactly for any coefficients; the straight path's length is ||Y_i|| and its
// energy ||Y_i||^2; for a correction c, energy = ||Y_i||^2 + integral ||c'||^2 (c vanishes at both ends), which
// checks dN/ds inside the cost; the output has n_poses + 1 poses, the last exactly 0.
TEST(NloptModel, EndsAreExactAndTheCostsAreRight) {
  const Scenario sc = LoadPaperScenarioWithMargin("known_planar");
  const PlanningProblem p = MakeProblem(sc);
  const Vector6d Yi = PoseToY(p.desired_T_initial);
  ModelSettings ms;
  ms.cost = nlopt_traj::PathCost::kEnergy;
  const TrajectoryModel model(p, ms);
  ASSERT_EQ(model.n_vars(), 24);
  ASSERT_EQ(model.n_constraints(), 60 * 3 * 4);  // per sample: 2 image coordinates and 1 depth per point
  ModelSettings agg = ms;
  agg.aggregate_per_sample = true;
  EXPECT_EQ(TrajectoryModel(p, agg).n_constraints(), 60 * 2);
  std::mt19937_64 rng(11);
  std::normal_distribution<double> G(0.0, 0.3);
  std::vector<double> x(model.n_vars(), 0.0);
  double L = 0.0, E = 0.0;
  model.Cost(x.data(), &L, &E);
  EXPECT_NEAR(L, Yi.norm(), 1e-12);
  EXPECT_NEAR(E, Yi.squaredNorm(), 1e-12);
  for (int c = 0; c < 20; ++c) {
    for (double& xi : x) xi = G(rng);
    EXPECT_EQ(model.PathAt(x.data(), 0.0), Yi);
    EXPECT_EQ(model.PathAt(x.data(), 1.0), Vector6d::Zero());
    // integral ||c'||^2 by central differences of c(s) = Y(s) - (1 - s) Y_i on a fine grid.
    double cc = 0.0;
    const int M = 4000;
    for (int k = 0; k < M; ++k) {
      const double a = double(k) / M, b = double(k + 1) / M;
      const Vector6d ca = model.PathAt(x.data(), a) - (1 - a) * Yi, cb = model.PathAt(x.data(), b) - (1 - b) * Yi;
      cc += (cb - ca).squaredNorm() * M;
    }
    model.Cost(x.data(), &L, &E);
    EXPECT_NEAR(E, Yi.squaredNorm() + cc, 1e-4 * E) << c;
    EXPECT_GE(L, Yi.norm() - 1e-9);
    PlanResult r;
    model.Output(x.data(), 50, &r);
    ASSERT_EQ(r.poses_Y.size(), 51u);
    EXPECT_EQ(r.poses_Y.front(), Yi);
    EXPECT_EQ(r.poses_Y.back(), Vector6d::Zero());
  }
}

// ---------------------------------------------------------------------------------------------------------
TEST(NloptOptions, DefaultsAndBadValuesAreNamed) {
  std::string e;
  EXPECT_TRUE(NloptPlannerOptions{}.IsValid(&e)) << e;
  const NloptPlannerOptions d;
  EXPECT_EQ(d.max_eval, 3000);
  EXPECT_EQ(d.time_s, 2.0);
  EXPECT_EQ(d.xtol_rel, 1e-6);
  EXPECT_EQ(d.n_ctrl, 4);
  EXPECT_EQ(d.n_samples, 60);
  EXPECT_EQ(d.cost, "length");
  EXPECT_EQ(d.min_margin_px, 20.0);
  EXPECT_EQ(d.joint_margin, 0.02);
  EXPECT_EQ(d.n_poses, 500);
  for (const char* name : {"nlopt_slsqp", "nlopt_cobyla"}) {
    ASSERT_NE(BuiltinRegistry().Find(name), nullptr) << name;
    EXPECT_NE(BuiltinRegistry().Create(name, Options{}, &e), nullptr) << e;
  }
  const std::vector<std::pair<std::string, std::string>> bad = {
      {"cost", "width"}, {"n_ctrl", "1"}, {"n_samples", "x"}, {"min_margin_px", "-1"},
      {"joint_margin", "0.5"}, {"max_eval", "0"}, {"time_s", "0"}, {"n_poses", "1"}};
  for (const auto& kv : bad) {
    Options o;
    o.Set(kv.first, kv.second);
    EXPECT_EQ(BuiltinRegistry().Create("nlopt_slsqp", o, &e), nullptr) << kv.first;
    EXPECT_NE(e.find(kv.first), std::string::npos) << e;
  }
  Options o;
  o.Set("cost", "width");
  BuiltinRegistry().Create("nlopt_cobyla", o, &e);
  EXPECT_NE(e.find("'width'"), std::string::npos) << e;
  Options unknown;
  unknown.Set("n_ctrls", "4");
  EXPECT_EQ(BuiltinRegistry().Create("nlopt_slsqp", unknown, &e), nullptr);
  EXPECT_NE(e.find("n_ctrls"), std::string::npos) << e;
}

// ---------------------------------------------------------------------------------------------------------
// End to end on the paper's scenarios: the straight path breaks a constraint there (checked), the optimised
// one keeps every point inside and every joint within its limits, and the closed loop tracks it.
struct Case {
  const char* scenario;
  const char* planner;
};

void ExpectFinite(const PlanResult& r) {
  for (const auto& Y : r.poses_Y) ASSERT_TRUE(Y.allFinite());
  for (const auto& s : r.image_px) ASSERT_TRUE(s.allFinite());
  for (const auto& Z : r.depths) ASSERT_TRUE(Z.allFinite());
  for (const auto& q : r.joints) ASSERT_TRUE(q.allFinite());
  ASSERT_TRUE(std::isfinite(r.plan_time_ms));
}

class NloptScenario : public ::testing::TestWithParam<Case> {};

TEST_P(NloptScenario, PlansInsideTheLimitsAndTracks) {
  const Case c = GetParam();
  const Scenario sc = LoadPaperScenarioWithMargin(c.scenario);
  std::string e;
  RunOutput straight;
  ASSERT_TRUE(RunScenario(sc, BuiltinRegistry(), "straight_line", &straight, &e)) << e;
  if (sc.has_robot) {
    EXPECT_LT(straight.summary.planned_min_joint_margin, 0.0);
  } else {
    EXPECT_LT(straight.summary.planned_min_margin_px, 0.0);
  }

  // Both planners stop on xtol_rel well within the default time_s = 2 s here (0.1 to 1 s); the budget is raised
  // so that a loaded machine cannot make the result depend on the clock.
  Scenario timed = sc;
  timed.planner_options.Set("time_s", "30");
  RunOutput out;
  ASSERT_TRUE(RunScenario(timed, BuiltinRegistry(), c.planner, &out, &e)) << e;
  EXPECT_NE(out.plan.message.find("XTOL_REACHED"), std::string::npos) << out.plan.message;
  const PlanResult& r = out.plan;
  const RunSummary& m = out.summary;
  std::printf("%s %s: %s\n  plan_time_ms %.1f length_m %.4f straightness %.4f margin %.3f px joint margin %.4f "
              "tracking %.3f px status %s\n",
              c.scenario, c.planner, r.message.c_str(), m.plan_time_ms, m.camera_path_length_m, m.straightness,
              m.planned_min_margin_px, m.planned_min_joint_margin, m.max_tracking_error_px, ToString(m.status));
  ExpectFinite(r);
  ASSERT_EQ(r.status, Status::kSuccess) << r.message;
  EXPECT_NE(r.message.find("max violation 0 px"), std::string::npos) << r.message;
  EXPECT_EQ(r.control, ControlLaw::kTracking);
  ASSERT_EQ(r.poses_Y.size(), 501u);
  EXPECT_EQ(r.poses_Y.front(), PoseToY(out.problem.desired_T_initial));
  EXPECT_EQ(r.poses_Y.back(), Vector6d::Zero());
  EXPECT_GT(r.iterations, 0);
  const double alpha = 40.0;  // the scenarios' margin, min_margin_px (LoadPaperScenarioWithMargin)
  EXPECT_GE(m.planned_min_margin_px, alpha);
  EXPECT_GE(m.planned_min_margin_px, 0.0);
  if (sc.has_robot) {
    ASSERT_EQ(r.joints.size(), r.poses_Y.size());
    EXPECT_GE(m.planned_min_joint_margin, 0.02);
    EXPECT_GE(m.planned_min_joint_margin, 0.0);
  }
  ASSERT_TRUE(out.simulated);
  EXPECT_EQ(m.status, Status::kSuccess) << m.message;
  EXPECT_LT(m.max_tracking_error_px, 5.0);
}

INSTANTIATE_TEST_SUITE_P(Paper, NloptScenario,
                         ::testing::Values(Case{"known_planar", "nlopt_slsqp"}, Case{"known_planar", "nlopt_cobyla"},
                                           Case{"joint_limits", "nlopt_slsqp"}, Case{"joint_limits", "nlopt_cobyla"}),
                         [](const ::testing::TestParamInfo<Case>& i) {
                           return std::string(i.param.scenario) + "_" + i.param.planner;
                         });

// Same input, same output.
TEST(NloptPlanner, IsDeterministic) {
  const Scenario sc = LoadPaperScenarioWithMargin("joint_limits");
  const PlanningProblem p = MakeProblem(sc);
  std::string e;
  Options o = BuiltinRegistry().AcceptedOptions("nlopt_slsqp", sc.planner_options);
  o.Set("time_s", "30");
  auto planner = BuiltinRegistry().Create("nlopt_slsqp", o, &e);
  ASSERT_NE(planner, nullptr) << e;
  const PlanResult a = planner->Solve(p, Termination{});
  const PlanResult b = planner->Solve(p, Termination{});
  ASSERT_EQ(a.status, Status::kSuccess) << a.message;
  EXPECT_EQ(a.status, b.status);
  EXPECT_EQ(a.iterations, b.iterations);
  ASSERT_EQ(a.poses_Y.size(), b.poses_Y.size());
  for (size_t k = 0; k < a.poses_Y.size(); ++k) {
    ASSERT_EQ(a.poses_Y[k], b.poses_Y[k]) << k;
    ASSERT_EQ(a.joints[k], b.joints[k]) << k;
  }
}

// ftol_rel (0 by default: off) reaches NLopt: a coarse relative tolerance on the cost ends the search on it,
// with fewer evaluations than the default, and the path still keeps every constraint.
TEST(NloptPlanner, FtolRelStopsTheSearchOnTheCostTolerance) {
  const Scenario sc = LoadPaperScenarioWithMargin("known_planar");
  const PlanningProblem p = MakeProblem(sc);
  std::string e;
  Options o = BuiltinRegistry().AcceptedOptions("nlopt_slsqp", sc.planner_options);
  o.Set("time_s", "30");
  auto fine = BuiltinRegistry().Create("nlopt_slsqp", o, &e);
  ASSERT_NE(fine, nullptr) << e;
  o.Set("ftol_rel", "1e-3");
  auto coarse = BuiltinRegistry().Create("nlopt_slsqp", o, &e);
  ASSERT_NE(coarse, nullptr) << e;
  const PlanResult a = fine->Solve(p, Termination{});
  const PlanResult b = coarse->Solve(p, Termination{});
  ASSERT_EQ(a.status, Status::kSuccess) << a.message;
  ASSERT_EQ(b.status, Status::kSuccess) << b.message;
  EXPECT_NE(b.message.find("FTOL_REACHED"), std::string::npos) << b.message;
  EXPECT_EQ(a.message.find("FTOL_REACHED"), std::string::npos) << a.message;
  EXPECT_LT(b.iterations, a.iterations);
  o.Set("ftol_rel", "1");
  EXPECT_EQ(BuiltinRegistry().Create("nlopt_slsqp", o, &e), nullptr);
  EXPECT_EQ(e, "planner 'nlopt_slsqp': ftol_rel must be in [0, 1), got 1");
}

// A desired point outside the image: no admissible path exists. Every planner says so, without NaN, and the run
// is not simulated.
TEST(NloptPlanner, InfeasibleGoalIsAnHonestFailure) {
  Scenario sc = LoadPaperScenarioWithMargin("known_planar");
  // The target moves 0.2 m to the right in F*, and the initial camera with it, so that the initial image is the
  // scenario's own (every point 42.9 px inside) while a point of the desired image is outside.
  const Pose iTo = sc.desired_T_initial.Inverse() * sc.desired_T_target;
  sc.desired_T_target.t.x() += 0.2;
  sc.desired_T_initial = sc.desired_T_target * iTo.Inverse();
  const PlanningProblem p = MakeProblem(sc);
  ImageVec sd;
  PointVec Z;
  ProjectPoints(p.camera, p.desired_T_target, p.points_target, &sd, &Z);
  ASSERT_LT(p.camera.MinMarginPx(sd), 0.0);
  for (const char* name : {"nlopt_slsqp", "nlopt_cobyla"}) {
    RunOutput out;
    std::string e;
    ASSERT_TRUE(RunScenario(sc, BuiltinRegistry(), name, &out, &e)) << e;
    std::printf("%s\n", out.plan.message.c_str());
    EXPECT_EQ(out.plan.status, Status::kPlanningFailed) << out.plan.message;
    EXPECT_FALSE(out.simulated);
    EXPECT_NE(out.summary.status, Status::kSuccess);
    EXPECT_NE(out.plan.message.find("max violation"), std::string::npos) << out.plan.message;
    EXPECT_EQ(out.plan.message.find("nan"), std::string::npos) << out.plan.message;
    ExpectFinite(out.plan);
    EXPECT_TRUE(std::isfinite(out.summary.planned_min_margin_px));
    EXPECT_LT(out.summary.planned_min_margin_px, 0.0);
  }
}

// The same shift with the scenario's own initial pose: here a point is outside the initial image, which makes the
// problem itself invalid.
TEST(NloptPlanner, InitialPointOutsideIsInvalidInput) {
  Scenario sc = LoadPaperScenarioWithMargin("known_planar");
  sc.desired_T_target.t.x() += 0.2;
  const PlanningProblem p = MakeProblem(sc);
  std::string e;
  auto planner = BuiltinRegistry().Create("nlopt_slsqp", Options{}, &e);
  ASSERT_NE(planner, nullptr) << e;
  ImageVec si;
  PointVec Z;
  const bool front = ProjectPoints(p.camera, p.desired_T_initial.Inverse() * p.desired_T_target, p.points_target, &si, &Z);
  const PlanResult r = planner->Solve(p, Termination{});
  if (!front || p.camera.MinMarginPx(si) <= 0.0) {
    EXPECT_EQ(r.status, Status::kInvalidInput) << r.message;
  } else {
    EXPECT_EQ(r.status, Status::kPlanningFailed) << r.message;
  }
  ExpectFinite(r);
}

// A starved search cannot pass the dense check from the straight path: an honest non-success, with the
// constraint violation in the message.
TEST(NloptPlanner, StarvedSearchIsNotASuccess) {
  const Scenario sc = LoadPaperScenarioWithMargin("known_planar");
  const PlanningProblem p = MakeProblem(sc);
  std::string e;
  Options o;
  o.Set("max_eval", "3");
  auto planner = BuiltinRegistry().Create("nlopt_slsqp", o, &e);
  ASSERT_NE(planner, nullptr) << e;
  const PlanResult r = planner->Solve(p, Termination{});
  std::printf("%s\n", r.message.c_str());
  EXPECT_EQ(r.status, Status::kNotConverged) << r.message;
  EXPECT_NE(r.message.find("max violation"), std::string::npos) << r.message;
  ExpectFinite(r);

  Termination term;
  term.max_time_s = 1e-4;
  auto p2 = BuiltinRegistry().Create("nlopt_cobyla", Options{}, &e);
  const PlanResult t = p2->Solve(p, term);
  std::printf("%s: %s\n", ToString(t.status), t.message.c_str());
  EXPECT_NE(t.status, Status::kSuccess) << t.message;
  EXPECT_TRUE(t.status == Status::kTimeout || t.status == Status::kNotConverged) << t.message;
  ExpectFinite(t);
}

// With only 50 output poses the joint path (10) integrated on them drifts from the one the search integrates on
// its 240 fine steps: the samples pass and the dense check does not, so the planner tightens the samples and
// searches again (the repair round), and what it returns passes the dense check.
TEST(NloptPlanner, RepairRoundFixesADenseViolation) {
  const Scenario sc = LoadPaperScenarioWithMargin("joint_limits");
  const PlanningProblem p = MakeProblem(sc);
  std::string e;
  Options o = BuiltinRegistry().AcceptedOptions("nlopt_slsqp", sc.planner_options);
  o.Set("n_poses", "50");
  o.Set("time_s", "30");
  auto planner = BuiltinRegistry().Create("nlopt_slsqp", o, &e);
  ASSERT_NE(planner, nullptr) << e;
  const PlanResult r = planner->Solve(p, Termination{});
  std::printf("%s\n", r.message.c_str());
  ASSERT_EQ(r.status, Status::kSuccess) << r.message;
  EXPECT_EQ(r.message.find("1 round,"), std::string::npos) << r.message;
  ASSERT_EQ(r.poses_Y.size(), 51u);
  double jm = 1.0, margin = 1e9;
  for (const auto& q : r.joints) jm = std::min(jm, sc.robot.MinJointMargin(q));
  for (const auto& s : r.image_px) margin = std::min(margin, p.camera.MinMarginPx(s));
  EXPECT_GE(jm, 0.02);
  EXPECT_GE(margin, 40.0);
}

}  // namespace
}  // namespace vsplan
