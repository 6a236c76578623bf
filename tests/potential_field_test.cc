#include "planners/potential_field/potential_field.h"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include <Eigen/LU>
#include <Eigen/QR>

#include "pipeline/run.h"
#include "test_util.h"

namespace vsplan {
namespace {

using testing_util::LoadPaperScenario;

// The scenario's options over the paper's exact form (pseudo-inverse forces, no joint fade, raise_gains): the
// force tests below check the paper's equations.
PotentialFieldOptions Opts(const Scenario& sc) {
  Options paper = sc.planner_options;
  if (!paper.Has("repulsion")) paper.Set("repulsion", "pseudo_inverse");
  if (!paper.Has("escape")) paper.Set("escape", "raise_gains");
  if (!paper.Has("joint_fade_radius")) paper.Set("joint_fade_radius", "0");
  PotentialFieldOptions o;
  std::string e;
  EXPECT_TRUE(PotentialFieldOptions::FromOptions(paper, &o, &e)) << e;
  return o;
}

TEST(PotentialFieldOptions, DefaultsAreValidAndBadValuesAreNamed) {
  std::string e;
  EXPECT_TRUE(PotentialFieldOptions{}.IsValid(&e)) << e;
  PotentialFieldOptions o;
  Options bad;
  bad.Set("alpha_px", "-3");
  EXPECT_FALSE(PotentialFieldOptions::FromOptions(bad, &o, &e));
  EXPECT_NE(e.find("alpha_px"), std::string::npos) << e;
  Options typo;
  typo.Set("gamma", "one");
  EXPECT_FALSE(PotentialFieldOptions::FromOptions(typo, &o, &e));
  EXPECT_NE(e.find("gamma"), std::string::npos) << e;
  Options unknown;
  unknown.Set("gama", "1");
  EXPECT_EQ(BuiltinRegistry().Create("potential_field", unknown, &e), nullptr);
  EXPECT_NE(e.find("gama"), std::string::npos) << e;
}

// dV/df of both barriers against central differences, features drawn in the band.
TEST(Barrier, GradientMatchesFiniteDifference) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> U(-0.97, 0.97);
  for (Barrier kind : {Barrier::kPerFeature, Barrier::kProduct}) {
    for (int c = 0; c < 200; ++c) {
      ImageVec f(8), b(8), g(8), gp(8);
      for (int i = 0; i < 8; ++i) {
        f(i) = U(rng);
        b(i) = 0.8;
      }
      f(c % 8) = (c % 2 ? 1 : -1) * (0.85 + 0.1 * std::abs(U(rng)));  // at least one feature in the band
      const double V = BarrierPotential(kind, f, b, &g);
      ASSERT_GT(V, 0.0);
      for (int i = 0; i < 8; ++i) {
        const double h = 1e-7;
        ImageVec fp = f, fm = f;
        fp(i) += h;
        fm(i) -= h;
        const double fd = (BarrierPotential(kind, fp, b, &gp) - BarrierPotential(kind, fm, b, &gp)) / (2 * h);
        ASSERT_NEAR(g(i), fd, 1e-6 * std::max(1.0, std::abs(fd))) << ToString(kind) << " case " << c << " i " << i;
      }
    }
  }
}

TEST(Barrier, ZeroInsideTheAdmissibleSet) {
  ImageVec f(4), b(4), g(4);
  f << 0.1, -0.5, 0.79, -0.79;
  b.setConstant(0.8);
  EXPECT_EQ(BarrierPotential(Barrier::kProduct, f, b, &g), 0.0);
  EXPECT_EQ(BarrierPotential(Barrier::kPerFeature, f, b, &g), 0.0);
  EXPECT_EQ(g.norm(), 0.0);
}

// The visibility force is -(df/dY)^+ grad_f V_s, with df/dY measured by finite differences of the
// normalised image under a change of Y: this checks L, M and the normalisation together.
TEST(VisibilityForce, MatchesPseudoInverseOfFiniteDifferenceJacobian) {
  const Scenario sc = LoadPaperScenario("known_planar");
  const PlanningProblem p = MakeProblem(sc);
  const PotentialFieldOptions opt = Opts(sc);
  const Vector6d Yi = PoseToY(p.desired_T_initial);
  int checked = 0;
  for (double a = 0.05; a < 1.0; a += 0.05) {  // poses along the straight path, where points enter the band
    const Vector6d Y = (1.0 - a) * Yi;
    ForceTerms ft;
    ComputeForces(p, opt, Y, Joints::Zero(), true, false, &ft);
    if (!(ft.V_s > 0.0) || !ft.inside) continue;
    const int n = p.n_points();
    const double hu = 0.5 * p.camera.width_px, hv = 0.5 * p.camera.height_px;
    auto features = [&](const Vector6d& y) {
      ForceTerms t;
      ComputeForces(p, opt, y, Joints::Zero(), false, false, &t);
      Eigen::VectorXd f(2 * n);
      for (int j = 0; j < n; ++j) {
        f(2 * j) = (t.s_px(2 * j) - hu) / hu;
        f(2 * j + 1) = (t.s_px(2 * j + 1) - hv) / hv;
      }
      return f;
    };
    Eigen::MatrixXd Jf(2 * n, 6);
    for (int i = 0; i < 6; ++i) {
      Vector6d d = Vector6d::Zero();
      d(i) = 1e-6;
      Jf.col(i) = (features(Y + d) - features(Y - d)) / 2e-6;
    }
    const Eigen::VectorXd f0 = features(Y);
    ImageVec f(2 * n), b(2 * n), g(2 * n);
    for (int j = 0; j < 2 * n; ++j) {
      f(j) = f0(j);
      b(j) = 1.0 - opt.alpha_px / (j % 2 ? hv : hu);
    }
    BarrierPotential(opt.barrier, f, b, &g);
    const Eigen::VectorXd expected = -Jf.completeOrthogonalDecomposition().solve(Eigen::VectorXd(g));
    ASSERT_LT((expected - ft.visibility).norm(), 1e-5 * std::max(1.0, expected.norm())) << "a = " << a;
    // And it lowers V_s.
    ForceTerms moved;
    ComputeForces(p, opt, Y + 1e-6 * ft.visibility / ft.visibility.norm(), Joints::Zero(), true, false, &moved);
    EXPECT_LT(moved.V_s, ft.V_s);
    ++checked;
  }
  EXPECT_GT(checked, 3);
}

// repulsion: gradient makes F_s minus the gradient of V_s in Y: checked against central differences of the
// scalar V_s itself, for the known target (Y = [t ; theta-u]) and for the unknown one (Y = [t / d* ; theta-u],
// the image by (22)-(24)), at poses along the straight path where points are in the band.
TEST(VisibilityForce, GradientModeIsMinusTheGradientOfVs) {
  for (const char* name : {"known_planar", "unknown_planar_coarse"}) {
    const Scenario sc = LoadPaperScenario(name);
    std::string e;
    const PlanningProblem p = MakeProblem(sc, &e);
    ASSERT_TRUE(e.empty()) << e;
    PotentialFieldOptions opt = Opts(sc);
    opt.repulsion = Repulsion::kGradient;
    opt.alpha_px = 120.0;  // a wide band, so that many poses have V_s > 0
    ScaledScene scene;
    const ScaledScene* sp = nullptr;
    if (!p.target_known) {
      ASSERT_TRUE(MakeProblemScene(p, &scene, &e)) << e;
      sp = &scene;
    }
    const Vector6d Yi = PoseToY(p.target_known ? p.desired_T_initial : p.initial_scaled);
    int checked = 0;
    for (double a = 0.02; a < 1.0; a += 0.02) {
      const Vector6d Y = (1.0 - a) * Yi;
      ForceTerms ft;
      ComputeForces(p, opt, Y, Joints::Zero(), true, false, &ft, sp);
      if (!(ft.V_s > 1e-8) || !ft.inside || !ft.in_front) continue;
      Vector6d fd;
      for (int i = 0; i < 6; ++i) {
        const double h = 1e-6;
        Vector6d d = Vector6d::Zero();
        d(i) = h;
        ForceTerms tp, tm;
        ComputeForces(p, opt, Y + d, Joints::Zero(), true, false, &tp, sp);
        ComputeForces(p, opt, Y - d, Joints::Zero(), true, false, &tm, sp);
        fd(i) = -(tp.V_s - tm.V_s) / (2 * h);
      }
      ASSERT_LT((fd - ft.visibility).norm(), 1e-5 * std::max(1.0, fd.norm()))
          << name << " a = " << a << "\n fd  " << fd.transpose() << "\n got " << ft.visibility.transpose();
      ++checked;
    }
    EXPECT_GT(checked, 5) << name;
  }
}

// The paper's pseudo-inverse force stalls on unknown_planar_coarse (the camera drifts away along the border
// band); the gradient force reaches the goal with every point inside the image.
TEST(PotentialField, GradientRepulsionSucceedsWhereThePseudoInverseStalls) {
  const Scenario sc = LoadPaperScenario("unknown_planar_coarse");
  std::string e;
  const PlanningProblem p = MakeProblem(sc, &e);
  ASSERT_TRUE(e.empty()) << e;
  for (const char* mode : {"pseudo_inverse", "gradient"}) {
    Options o = sc.planner_options;
    o.Set("repulsion", mode);
    o.Set("escape", "raise_gains");  // the forms alone, without an escape or the joint fade
    o.Set("joint_fade_radius", "0");
    auto planner = BuiltinRegistry().Create("potential_field", o, &e);
    ASSERT_NE(planner, nullptr) << e;
    const PlanResult r = planner->Solve(p, Termination{});
    if (std::string(mode) == "pseudo_inverse") {
      EXPECT_EQ(r.status, Status::kLocalMinimum) << r.message;
      EXPECT_GT(r.final_distance, 1.0);
      continue;
    }
    ASSERT_EQ(r.status, Status::kSuccess) << r.message;
    EXPECT_EQ(r.poses_Y.back().norm(), 0.0);
    for (const auto& s : r.image_px) {
      for (int j = 0; j < s.size(); ++j) {
        const double lim = (j % 2 ? p.camera.height_px : p.camera.width_px);
        ASSERT_GT(s(j), 0.0);
        ASSERT_LT(s(j), lim);
      }
    }
    // Honest steps: none longer than eps = ||Y_i|| / n_poses.
    const double eps = PoseToY(p.initial_scaled).norm() / 500.0;
    for (size_t k = 1; k < r.poses_Y.size(); ++k) ASSERT_LE((r.poses_Y[k] - r.poses_Y[k - 1]).norm(), eps * (1 + 1e-9));
  }
}

// repulsion: gradient_visibility is the gradient form for F_s and the paper's for F_q, term by term; on
// joint_limits it succeeds inside the image and the joint limits, where the all-gradient form stalls.
TEST(PotentialField, GradientVisibilityMixesTheTwoForms) {
  Scenario sc = LoadPaperScenario("joint_limits");
  const PlanningProblem p = MakeProblem(sc);
  PotentialFieldOptions opt = Opts(sc);
  opt.alpha_px = 200.0;  // both repulsions active at the start
  opt.joint_influence = 0.45;
  const Vector6d Y = PoseToY(p.desired_T_initial);
  ForceTerms mixed, grad, pinv;
  opt.repulsion = Repulsion::kGradientVisibility;
  ComputeForces(p, opt, Y, p.q_initial, true, true, &mixed);
  opt.repulsion = Repulsion::kGradient;
  ComputeForces(p, opt, Y, p.q_initial, true, true, &grad);
  opt.repulsion = Repulsion::kPseudoInverse;
  ComputeForces(p, opt, Y, p.q_initial, true, true, &pinv);
  ASSERT_GT(mixed.V_s, 0.0);
  ASSERT_GT(mixed.V_q, 0.0);
  EXPECT_LT((mixed.visibility - grad.visibility).norm(), 1e-12 * grad.visibility.norm());
  EXPECT_LT((mixed.joints - pinv.joints).norm(), 1e-12 * pinv.joints.norm());
  EXPECT_GT((grad.joints - pinv.joints).norm(), 1e-6);  // the two joint forms do differ here

  std::string e;
  for (const char* mode : {"gradient_visibility", "gradient"}) {
    Options o = sc.planner_options;
    o.Set("repulsion", mode);
    o.Set("escape", "raise_gains");  // the forms alone, without an escape or the joint fade
    o.Set("joint_fade_radius", "0");
    o.Set("attraction", "pose");  // the pose descent's forms (the joint descent has only the gradient form)
    auto planner = BuiltinRegistry().Create("potential_field", o, &e);
    ASSERT_NE(planner, nullptr) << e;
    const PlanResult r = planner->Solve(p, Termination{});
    if (std::string(mode) == "gradient") {
      EXPECT_EQ(r.status, Status::kLocalMinimum) << r.message;
      continue;
    }
    ASSERT_EQ(r.status, Status::kSuccess) << r.message;
    for (const auto& s : r.image_px) ASSERT_GE(p.camera.MinMarginPx(s), 0.0);
    for (const auto& q : r.joints) ASSERT_GE(sc.robot.MinJointMargin(q), 0.0);
  }
}

TEST(PotentialFieldOptions, RepulsionIsParsedAndABadValueIsNamed) {
  PotentialFieldOptions o;
  std::string e;
  Options g;
  g.Set("repulsion", "gradient");
  ASSERT_TRUE(PotentialFieldOptions::FromOptions(g, &o, &e)) << e;
  EXPECT_EQ(o.repulsion, Repulsion::kGradient);
  Options gv;
  gv.Set("repulsion", "gradient_visibility");
  ASSERT_TRUE(PotentialFieldOptions::FromOptions(gv, &o, &e)) << e;
  EXPECT_EQ(o.repulsion, Repulsion::kGradientVisibility);
  EXPECT_STREQ(ToString(o.repulsion), "gradient_visibility");
  EXPECT_EQ(PotentialFieldOptions{}.repulsion, Repulsion::kGradient);  // the default (the paper's: pseudo_inverse)
  Options bad;
  bad.Set("repulsion", "transpose");
  EXPECT_FALSE(PotentialFieldOptions::FromOptions(bad, &o, &e));
  EXPECT_NE(e.find("repulsion"), std::string::npos) << e;
  EXPECT_NE(e.find("transpose"), std::string::npos) << e;
}

// `preset: paper` is exactly {repulsion: pseudo_inverse, escape: raise_gains, joint_fade_radius: 0} over the
// defaults; it fixes these three over any other value of them (a scenario file's repulsion: gradient merged
// under it), every other key applies, and a preset it does not know is named.
TEST(PotentialFieldOptions, PresetPaperIsTheFourOptions) {
  std::string e;
  Options preset;
  preset.Set("preset", "paper");
  Options three;
  three.Set("repulsion", "pseudo_inverse");
  three.Set("escape", "raise_gains");
  three.Set("joint_fade_radius", "0");
  three.Set("attraction", "pose");
  PotentialFieldOptions a, b;
  ASSERT_TRUE(PotentialFieldOptions::FromOptions(preset, &a, &e)) << e;
  ASSERT_TRUE(PotentialFieldOptions::FromOptions(three, &b, &e)) << e;
  EXPECT_EQ(a.preset, Preset::kPaper);
  b.preset = Preset::kPaper;  // the one field that records how the values were given
  EXPECT_EQ(PotentialFieldOptions::Table().Values(a), PotentialFieldOptions::Table().Values(b));
  EXPECT_NE(PotentialFieldOptions::Table().Values(a), PotentialFieldOptions::Table().Values(PotentialFieldOptions{}));
  Options layered = preset;
  layered.Set("repulsion", "gradient");
  layered.Set("escape", "hybrid_rrtconnect");
  layered.Set("joint_fade_radius", "2");
  layered.Set("attraction", "joint");
  layered.Set("chi", "0");
  layered.Set("alpha_px", "40");
  ASSERT_TRUE(PotentialFieldOptions::FromOptions(layered, &a, &e)) << e;
  EXPECT_EQ(a.repulsion, Repulsion::kPseudoInverse);
  EXPECT_EQ(a.escape, Escape::kRaiseGains);
  EXPECT_EQ(a.joint_fade_radius, 0.0);
  EXPECT_EQ(a.attraction, Attraction::kPose);
  EXPECT_EQ(a.chi, 0.0);
  EXPECT_EQ(a.alpha_px, 40.0);
  Options none;
  none.Set("preset", "none");
  ASSERT_TRUE(PotentialFieldOptions::FromOptions(none, &a, &e)) << e;
  EXPECT_EQ(PotentialFieldOptions::Table().Values(a), PotentialFieldOptions::Table().Values(PotentialFieldOptions{}));
  Options bad;
  bad.Set("preset", "ieee");
  EXPECT_FALSE(PotentialFieldOptions::FromOptions(bad, &a, &e));
  EXPECT_NE(e.find("option 'preset'"), std::string::npos) << e;
  EXPECT_NE(e.find("ieee"), std::string::npos) << e;
}

TEST(StraightLine, CameraCentreStaysOnTheSegmentAndPointsLeaveTheImage) {
  const Scenario sc = LoadPaperScenario("known_planar");
  const PlanningProblem p = MakeProblem(sc);
  std::string e;
  auto planner = BuiltinRegistry().Create(
      "straight_line", BuiltinRegistry().AcceptedOptions("straight_line", sc.planner_options), &e);
  ASSERT_NE(planner, nullptr) << e;
  const PlanResult r = planner->Solve(p, Termination{});
  ASSERT_EQ(r.status, Status::kSuccess) << r.message;
  const Eigen::Vector3d t0 = p.desired_T_initial.t;
  double worst = 0.0, min_margin = 1e9;
  for (size_t k = 0; k < r.poses_Y.size(); ++k) {
    const Eigen::Vector3d t = r.poses_Y[k].head<3>();
    // Distance from t to the segment [t0, 0].
    const double u = std::min(1.0, std::max(0.0, t.dot(t0) / t0.squaredNorm()));
    worst = std::max(worst, (t - u * t0).norm());
    min_margin = std::min(min_margin, p.camera.MinMarginPx(r.image_px[k]));
  }
  EXPECT_LT(worst, 1e-9);
  EXPECT_LT(min_margin, 0.0);
  EXPECT_EQ(r.poses_Y.back().norm(), 0.0);
  EXPECT_EQ(static_cast<int>(r.poses_Y.size()), 500 + 1);
}

// Every success ends exactly at Y* = 0, with no step longer than eps; the path keeps every point inside.
TEST(PotentialField, KnownPlanarSucceedsInsideTheImageWithHonestSteps) {
  const Scenario sc = LoadPaperScenario("known_planar");
  const PlanningProblem p = MakeProblem(sc);
  std::string e;
  auto planner = BuiltinRegistry().Create("potential_field", sc.planner_options, &e);
  ASSERT_NE(planner, nullptr) << e;
  const PlanResult r = planner->Solve(p, Termination{});
  ASSERT_EQ(r.status, Status::kSuccess) << r.message;
  const double eps = PoseToY(p.desired_T_initial).norm() / Opts(sc).n_poses;
  for (size_t k = 1; k < r.poses_Y.size(); ++k) {
    ASSERT_LE((r.poses_Y[k] - r.poses_Y[k - 1]).norm(), eps * (1 + 1e-12)) << k;
  }
  EXPECT_EQ(r.poses_Y.back().norm(), 0.0);
  double min_margin = 1e9;
  for (const auto& s : r.image_px) min_margin = std::min(min_margin, p.camera.MinMarginPx(s));
  EXPECT_GE(min_margin, 0.0);
  // Same input, same path.
  const PlanResult again = planner->Solve(p, Termination{});
  ASSERT_EQ(again.poses_Y.size(), r.poses_Y.size());
  for (size_t k = 0; k < r.poses_Y.size(); ++k) ASSERT_EQ(again.poses_Y[k], r.poses_Y[k]);
}

// A desired image with a point outside the image cannot be reached while keeping the points inside: the
// planner must say so, and must not append the goal.
TEST(PotentialField, InfeasibleGoalIsAnHonestFailure) {
  Scenario sc = LoadPaperScenario("known_planar");
  // Move the desired target 0.2 m to the right: a point of the desired image is outside the image.
  sc.desired_T_target.t.x() += 0.2;
  sc.desired_T_initial = Pose::FromThetaU({0.05, 0.0, -0.1}, {0.0, 0.0, 0.2});
  PlanningProblem p = MakeProblem(sc);
  ImageVec sd;
  PointVec Z;
  ProjectPoints(p.camera, p.desired_T_target, p.points_target, &sd, &Z);
  ASSERT_LT(p.camera.MinMarginPx(sd), 0.0);
  std::string e;
  auto planner = BuiltinRegistry().Create("potential_field", sc.planner_options, &e);
  ASSERT_NE(planner, nullptr) << e;
  Termination term;
  const PlanResult r = planner->Solve(p, term);
  EXPECT_NE(r.status, Status::kSuccess) << r.BriefReport();
  ASSERT_FALSE(r.poses_Y.empty());
  EXPECT_GT(r.poses_Y.back().norm(), 0.0);
  EXPECT_GT(r.final_distance, 0.0);
}

// A start at the goal, or within kGoalToleranceY of it, is a solved problem: success with the one pose Y* = 0
// (||Y|| = 1e-12 was local_minimum, "total force vanished at ||Y|| = 0", from an exact eps == 0 test).
TEST(PotentialField, StartAtTheGoalIsASuccessWithOnePose) {
  for (const double d : {0.0, 1e-12, 0.5 * kGoalToleranceY}) {
    for (const char* name : {"potential_field", "straight_line"}) {
      Scenario sc = LoadPaperScenario("known_planar");
      sc.desired_T_initial = Pose::FromThetaU({d, 0.0, 0.0}, {0.0, 0.0, 0.0});
      const PlanningProblem p = MakeProblem(sc);
      std::string e;
      auto planner = BuiltinRegistry().Create(name, name == std::string("straight_line") ? Options{} : sc.planner_options, &e);
      ASSERT_NE(planner, nullptr) << e;
      const PlanResult r = planner->Solve(p, Termination{});
      EXPECT_EQ(r.status, Status::kSuccess) << name << " ||Y|| = " << d << ": " << r.BriefReport();
      ASSERT_EQ(r.poses_Y.size(), 1u) << name;
      EXPECT_EQ(r.poses_Y.back().norm(), 0.0);
      EXPECT_EQ(r.image_px.size(), 1u);
    }
  }
}

// A point of the desired image inside the repulsion band (known_planar's desired margin is 51.7 px, alpha_px
// 80): the band is narrowed to that margin, so the goal is where the force vanishes and the plan reaches it
// with every repulsion form (the paper's pseudo-inverse one ended in local_minimum).
TEST(PotentialField, DesiredImageInsideTheRepulsionBandNarrowsTheBandAndReachesTheGoal) {
  for (const char* repulsion : {"pseudo_inverse", "gradient", "gradient_visibility"}) {
    const Scenario sc = LoadPaperScenario("known_planar");
    const PlanningProblem p = MakeProblem(sc);
    ImageVec sd;
    ProjectPoints(p.camera, p.desired_T_target, p.points_target, &sd, nullptr);
    const double goal_margin = p.camera.MinMarginPx(sd);
    ASSERT_LT(goal_margin, 80.0);
    Options o = sc.planner_options;
    o.Set("alpha_px", "80");
    o.Set("repulsion", repulsion);
    std::string e;
    auto planner = BuiltinRegistry().Create("potential_field", o, &e);
    ASSERT_NE(planner, nullptr) << e;
    const PlanResult r = planner->Solve(p, Termination{});
    ASSERT_EQ(r.status, Status::kSuccess) << repulsion << ": " << r.BriefReport();
    EXPECT_EQ(r.poses_Y.back().norm(), 0.0);
    EXPECT_NE(r.message.find("alpha_px lowered from 80 to"), std::string::npos) << r.message;
    for (const auto& s : r.image_px) ASSERT_GE(p.camera.MinMarginPx(s), 0.0);
  }
}

TEST(PotentialField, HonoursATinyTimeLimit) {
  const Scenario sc = LoadPaperScenario("known_planar");
  const PlanningProblem p = MakeProblem(sc);
  std::string e;
  Options o = sc.planner_options;
  o.Set("n_poses", "100000");  // the maximum (core/limits.h, kMaxPlanPoses)
  auto planner = BuiltinRegistry().Create("potential_field", o, &e);
  ASSERT_NE(planner, nullptr) << e;
  Termination term;
  term.max_time_s = 1e-3;
  const PlanResult r = planner->Solve(p, term);
  EXPECT_EQ(r.status, Status::kTimeout) << r.BriefReport();
}

// JointStep's fixed-size LU: the same joint step as Eigen's PartialPivLU over seeded random Jacobians, and the
// singular-path refusal on a rank-deficient one.
TEST(JointStep, AgreesWithEigenLuAndRefusesASingularJacobian) {
  std::mt19937_64 rng(29);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  for (int c = 0; c < 500; ++c) {
    Matrix6d J;
    Vector6d Y, dY;
    for (int i = 0; i < 36; ++i) J(i) = U(rng);
    for (int i = 0; i < 6; ++i) {
      Y(i) = 0.5 * U(rng);
      dY(i) = 1e-3 * U(rng);
    }
    Joints dq;
    ASSERT_TRUE(JointStep(J, Y, dY, 1e-9, &dq)) << c;
    const Vector6d ref = J.partialPivLu().solve(MMatrix(Y) * dY);
    ASSERT_LT((dq - ref).norm(), 1e-10 * std::max(1.0, ref.norm())) << c;
  }
  Matrix6d S = Matrix6d::Identity();
  S.col(5) = S.col(4);  // two equal columns
  Joints dq;
  EXPECT_FALSE(JointStep(S, Vector6d::Zero(), Vector6d::Ones(), 5e-3, &dq));
}

}  // namespace
}  // namespace vsplan

namespace vsplan {
namespace {

// The joint-limit force is -(dq'/dY)^+ grad_q' V_q, with dq'/dY measured by finite differences of the
// inverse kinematics of the camera pose: this checks J, M, the normalisation and the sign together.
TEST(JointForce, MatchesPseudoInverseOfFiniteDifferenceJacobian) {
  for (const char* model : {"viper850", "afma6"}) {
    Scenario sc = testing_util::LoadPaperScenario("joint_limits");
    ASSERT_TRUE(MakeRobot(model, &sc.robot));
    const PlanningProblem p0 = MakeProblem(sc);
    PotentialFieldOptions opt;
    opt.repulsion = Repulsion::kPseudoInverse;  // the paper's (12)
    opt.joint_influence = 0.45;  // a wide band, so that V_q > 0 at the configurations drawn below
    std::mt19937_64 rng(17);
    std::uniform_real_distribution<double> U(-0.6, 0.6);
    int checked = 0;
    for (int c = 0; c < 100 && checked < 10; ++c) {
      Joints q0;
      const Joints lo = sc.robot.q_min(), hi = sc.robot.q_max();
      for (int i = 0; i < 6; ++i) q0(i) = 0.5 * (lo(i) + hi(i)) + U(rng) * (hi(i) - lo(i));
      if (model == std::string("viper850") && (std::abs(q0(2) - 1.79) < 0.5 || std::abs(q0(4)) < 0.4)) continue;
      if (model == std::string("afma6") && std::abs(q0(4) - M_PI / 2) < 0.4) continue;
      // Place F* so that the camera at q0 is at Y = Y0 in it: bT* = bTc(q0) * YToPose(Y0)^{-1}.
      Vector6d Y0;
      Y0 << 0.1, -0.05, 0.2, 0.3, -0.2, 0.4;
      const Pose base_T_desired = sc.robot.CameraPose(q0) * YToPose(Y0).Inverse();
      auto qn_of = [&](const Vector6d& Y, Joints* qn) {
        Joints q;
        if (!sc.robot.InverseKinematics(base_T_desired * YToPose(Y), q0, &q)) return false;
        *qn = sc.robot.Normalise(q);
        return true;
      };
      Matrix6d Jq;
      bool ok = true;
      for (int i = 0; i < 6 && ok; ++i) {
        Vector6d d = Vector6d::Zero();
        d(i) = 1e-6;
        Joints a = Joints::Zero(), b = Joints::Zero();
        ok = qn_of(Y0 + d, &a) && qn_of(Y0 - d, &b);
        Jq.col(i) = (a - b) / 2e-6;
      }
      if (!ok) continue;
      PlanningProblem p = p0;
      p.robot = &sc.robot;
      ForceTerms ft;
      ComputeForces(p, opt, Y0, q0, false, true, &ft);
      if (!(ft.V_q > 0.0)) continue;
      Vector6d grad;
      const Joints qn = sc.robot.Normalise(q0);
      const Vector6d band = Vector6d::Constant(1.0 - 2.0 * opt.joint_influence);
      BarrierPotential(opt.barrier, qn, band, &grad);
      const Vector6d expected = -Jq.fullPivLu().solve(grad);
      ASSERT_LT((expected - ft.joints).norm(), 1e-3 * std::max(1.0, expected.norm()))
          << model << " case " << c << "\n expected " << expected.transpose() << "\n got      " << ft.joints.transpose()
          << "\n q0 " << q0.transpose();
      // repulsion: gradient: F_q = -(dq'/dY)^T grad V_q, minus the gradient of V_q(q'(Y)).
      PotentialFieldOptions gopt = opt;
      gopt.repulsion = Repulsion::kGradient;
      ForceTerms gt;
      ComputeForces(p, gopt, Y0, q0, false, true, &gt);
      const Vector6d expected_g = -Jq.transpose() * grad;
      ASSERT_LT((expected_g - gt.joints).norm(), 1e-3 * std::max(1.0, expected_g.norm()))
          << model << " case " << c << "\n expected " << expected_g.transpose() << "\n got      " << gt.joints.transpose();
      ++checked;
    }
    EXPECT_GE(checked, 5) << model;
  }
}

}  // namespace
}  // namespace vsplan
