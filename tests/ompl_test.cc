// The OMPL sampling planners (issue 4) on the shipped paper scenarios: valid plans, tracked runs, honest
// failures, reproducibility and time limits.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <limits>
#include <map>
#include <string>

#include <gtest/gtest.h>

#include "pipeline/run.h"
#include "test_util.h"

namespace vsplan {
namespace {

using testing_util::LoadPaperScenario;

// A paper scenario whose planner options also give the OMPL / NLopt planners' hard image margin
// (min_margin_px) the value of the scenario's potential-field band (alpha_px), as the paper suite does
// (bench/suites/paper.yaml): the two are separate keys, a planner swap does not carry one into the other.
Scenario LoadPaperScenarioWithMargin(const std::string& name) {
  Scenario sc = LoadPaperScenario(name);
  if (sc.planner_options.Has("alpha_px")) sc.planner_options.Set("min_margin_px", sc.planner_options.values().at("alpha_px"));
  return sc;
}

const char* const kPlanners[] = {"ompl_rrtconnect", "ompl_rrtstar", "ompl_prmstar", "ompl_bitstar"};

std::unique_ptr<Planner> Make(const std::string& name, const Options& o) {
  std::string e;
  auto p = BuiltinRegistry().Create(name, o, &e);
  EXPECT_NE(p, nullptr) << e;
  return p;
}

// The scenario's options that this planner accepts (min_margin_px and n_poses carry over), plus extra ones.
Options OptionsFor(const Scenario& sc, const std::string& name, const std::map<std::string, std::string>& extra = {}) {
  Options o = BuiltinRegistry().AcceptedOptions(name, sc.planner_options);
  for (const auto& kv : extra) o.Set(kv.first, kv.second);
  return o;
}

Options Opt(const std::map<std::string, std::string>& m) { return Options(m); }

bool AllFinite(const PlanResult& r) {
  for (const auto& y : r.poses_Y) {
    if (!y.allFinite()) return false;
  }
  for (const auto& s : r.image_px) {
    if (!s.allFinite()) return false;
  }
  for (const auto& z : r.depths) {
    if (!z.allFinite()) return false;
  }
  for (const auto& q : r.joints) {
    if (!q.allFinite()) return false;
  }
  return std::isfinite(r.final_distance) && std::isfinite(r.plan_time_ms);
}

// Checks the shape and the constraints of a successful plan.
void ExpectValidPlan(const PlanningProblem& p, const PlanResult& r, int n_poses, double alpha_px) {
  ASSERT_EQ(r.status, Status::kSuccess) << r.BriefReport();
  ASSERT_EQ(static_cast<int>(r.poses_Y.size()), n_poses + 1);
  ASSERT_EQ(r.image_px.size(), r.poses_Y.size());
  ASSERT_EQ(r.depths.size(), r.poses_Y.size());
  EXPECT_EQ(r.control, ControlLaw::kTracking);
  EXPECT_TRUE(AllFinite(r));
  EXPECT_EQ(r.poses_Y.back().norm(), 0.0);
  EXPECT_EQ(r.final_distance, 0.0);
  EXPECT_LT((r.poses_Y.front() - PoseToY(p.desired_T_initial)).norm(), 1e-6);
  for (const auto& s : r.image_px) EXPECT_GE(p.camera.MinMarginPx(s), alpha_px);
  for (const auto& z : r.depths) EXPECT_GT(z.minCoeff(), 1e-3);
  // Between consecutive planned poses (a linear step in Y, or in the joints with an arm), finely subdivided,
  // every point stays inside the image: the motion check cannot step over an exit.
  for (size_t k = 1; k < r.poses_Y.size(); ++k) {
    for (int i = 1; i < 20; ++i) {
      const double a = i / 20.0;
      Pose cam;
      if (p.robot != nullptr) {
        const Joints q = r.joints[k - 1] + a * (r.joints[k] - r.joints[k - 1]);
        cam = p.base_T_desired.Inverse() * p.robot->CameraPose(q);
      } else {
        cam = YToPose(r.poses_Y[k - 1] + a * (r.poses_Y[k] - r.poses_Y[k - 1]));
      }
      ImageVec s;
      PointVec Z;
      ASSERT_TRUE(ProjectPoints(p.camera, cam.Inverse() * p.desired_T_target, p.points_target, &s, &Z, 1e-3)) << k;
      ASSERT_GT(p.camera.MinMarginPx(s), 0.0) << k << " " << a;
    }
  }
  if (p.robot != nullptr) {
    ASSERT_EQ(r.joints.size(), r.poses_Y.size());
    EXPECT_EQ(r.joints.front(), p.q_initial);
    for (const auto& q : r.joints) EXPECT_TRUE(p.robot->WithinLimits(q));
    // The joints and the poses agree (forward kinematics).
    for (size_t k = 0; k < r.joints.size(); k += 50) {
      const Pose c = p.base_T_desired.Inverse() * p.robot->CameraPose(r.joints[k]);
      const Pose y = YToPose(r.poses_Y[k]);
      EXPECT_LT((c.t - y.t).norm(), 1e-6) << k;
      EXPECT_LT((c.R - y.R).norm(), 1e-6) << k;
    }
  } else {
    EXPECT_TRUE(r.joints.empty());
    // Equally spaced in Y.
    const double step = (r.poses_Y[1] - r.poses_Y[0]).norm();
    for (size_t k = 1; k < r.poses_Y.size(); ++k) {
      EXPECT_LE((r.poses_Y[k] - r.poses_Y[k - 1]).norm(), step * (1 + 1e-6) + 1e-12) << k;
    }
  }
}

RunSummary RunIt(const Scenario& sc, const std::string& planner) {
  RunOutput out;
  std::string e;
  EXPECT_TRUE(RunScenario(sc, BuiltinRegistry(), planner, &out, &e)) << e;
  return out.summary;
}

TEST(OmplOptions, BadValuesAndKeysAreRejectedByName) {
  std::string e;
  EXPECT_EQ(BuiltinRegistry().Create("ompl_rrtconnect", Opt({{"objective", "speed"}}), &e), nullptr);
  EXPECT_NE(e.find("objective"), std::string::npos) << e;
  EXPECT_NE(e.find("speed"), std::string::npos) << e;
  EXPECT_EQ(BuiltinRegistry().Create("ompl_rrtstar", Opt({{"seed", "0"}}), &e), nullptr);
  EXPECT_NE(e.find("seed"), std::string::npos) << e;
  EXPECT_EQ(BuiltinRegistry().Create("ompl_bitstar", Opt({{"time_s", "-1"}}), &e), nullptr);
  EXPECT_NE(e.find("time_s"), std::string::npos) << e;
  EXPECT_EQ(BuiltinRegistry().Create("ompl_prmstar", Opt({{"range", "0.1"}}), &e), nullptr);
  EXPECT_NE(e.find("range"), std::string::npos) << e;
  EXPECT_EQ(BuiltinRegistry().Create("ompl_rrtconnect", Opt({{"simplify", "maybe"}}), &e), nullptr);
  EXPECT_NE(e.find("simplify"), std::string::npos) << e;
  for (const char* name : kPlanners) {
    EXPECT_NE(BuiltinRegistry().Create(name, Options(), &e), nullptr) << name << ": " << e;
  }
  EXPECT_NE(BuiltinRegistry().Create("ompl_rrtconnect",
                                     Opt({{"objective", "length_clearance"}, {"range", "0.3"}, {"seed", "3"}}), &e),
            nullptr)
      << e;
}

TEST(OmplRRTConnect, KnownPlanarFreeFlyerPlansAndTracks) {
  const Scenario sc = LoadPaperScenarioWithMargin("known_planar");
  const PlanningProblem p = MakeProblem(sc);
  ASSERT_EQ(p.robot, nullptr);
  const Options o = OptionsFor(sc, "ompl_rrtconnect");
  double alpha = 20.0;
  if (o.Has("min_margin_px")) alpha = std::stod(o.values().at("min_margin_px"));
  auto planner = Make("ompl_rrtconnect", o);
  ASSERT_NE(planner, nullptr);
  const PlanResult r = planner->Solve(p, Termination());
  ExpectValidPlan(p, r, 500, alpha);

  const RunSummary s = RunIt(sc, "ompl_rrtconnect");
  EXPECT_EQ(s.plan_status, Status::kSuccess) << s.message;
  EXPECT_EQ(s.status, Status::kSuccess) << s.message;
  EXPECT_GE(s.planned_min_margin_px, 0.0);
  EXPECT_LT(s.max_tracking_error_px, 5.0);
  std::cout << "known_planar ompl_rrtconnect: plan " << s.plan_time_ms << " ms, margin " << s.planned_min_margin_px
            << " px, tracking error " << s.max_tracking_error_px << " px, length " << s.camera_path_length_m
            << " m\n";
}

TEST(OmplRRTConnect, JointLimitsArmPlansInJointSpaceAndTracks) {
  const Scenario sc = LoadPaperScenarioWithMargin("joint_limits");
  const PlanningProblem p = MakeProblem(sc);
  ASSERT_NE(p.robot, nullptr);
  const Options o = OptionsFor(sc, "ompl_rrtconnect");
  double alpha = 20.0;
  if (o.Has("min_margin_px")) alpha = std::stod(o.values().at("min_margin_px"));
  auto planner = Make("ompl_rrtconnect", o);
  ASSERT_NE(planner, nullptr);
  const PlanResult r = planner->Solve(p, Termination());
  ExpectValidPlan(p, r, 500, alpha);
  for (const auto& q : r.joints) EXPECT_GE(p.robot->MinJointMargin(q), 0.02 - 1e-12);

  const RunSummary s = RunIt(sc, "ompl_rrtconnect");
  EXPECT_EQ(s.plan_status, Status::kSuccess) << s.message;
  EXPECT_EQ(s.status, Status::kSuccess) << s.message;
  EXPECT_GE(s.planned_min_margin_px, 0.0);
  EXPECT_GE(s.planned_min_joint_margin, 0.0);
  EXPECT_LT(s.max_tracking_error_px, 5.0);
  std::cout << "joint_limits ompl_rrtconnect: plan " << s.plan_time_ms << " ms, margin " << s.planned_min_margin_px
            << " px, joint margin " << s.planned_min_joint_margin << ", tracking error " << s.max_tracking_error_px
            << " px\n";
}

TEST(OmplRRTConnect, InfeasibleGoalIsAnHonestFailure) {
  for (const bool with_arm : {false, true}) {
    Scenario sc = LoadPaperScenarioWithMargin(with_arm ? "joint_limits" : "known_planar");
    // Move the desired target to the right (0.2 m; 0.5 m for the wide-angle camera of joint_limits): a point of
    // the desired image is outside the image.
    sc.desired_T_target.t.x() += with_arm ? 0.5 : 0.2;
    const PlanningProblem p = MakeProblem(sc);
    ImageVec sd;
    PointVec Z;
    ProjectPoints(p.camera, p.desired_T_target, p.points_target, &sd, &Z);
    ASSERT_LT(p.camera.MinMarginPx(sd), 0.0);
    auto planner = Make("ompl_rrtconnect", OptionsFor(sc, "ompl_rrtconnect", {{"time_s", "0.5"}}));
    ASSERT_NE(planner, nullptr);
    const PlanResult r = planner->Solve(p, Termination());
    EXPECT_NE(r.status, Status::kSuccess) << r.BriefReport();
    EXPECT_FALSE(r.IsSolutionUsable());
    EXPECT_FALSE(r.message.empty());
    EXPECT_TRUE(AllFinite(r)) << r.BriefReport();
    EXPECT_GT(r.final_distance, 0.0);
    for (const auto& y : r.poses_Y) EXPECT_TRUE(y.allFinite());
    const RunSummary s = RunIt(sc, "ompl_rrtconnect");
    EXPECT_NE(s.status, Status::kSuccess) << s.message;
  }
}

TEST(OmplRRTConnect, StartAtTheGoalIsATrivialSuccess) {
  Scenario sc = LoadPaperScenarioWithMargin("known_planar");
  sc.desired_T_initial = Pose();
  const PlanningProblem p = MakeProblem(sc);
  const PlanResult r = Make("ompl_rrtconnect", OptionsFor(sc, "ompl_rrtconnect"))->Solve(p, Termination());
  ASSERT_EQ(r.status, Status::kSuccess) << r.BriefReport();
  ASSERT_EQ(r.poses_Y.size(), 501u);
  for (const auto& y : r.poses_Y) EXPECT_LT(y.norm(), 1e-12);
  EXPECT_EQ(r.poses_Y.back().norm(), 0.0);
}

TEST(OmplRRTConnect, SameSeedSamePath) {
  const Scenario sc = LoadPaperScenarioWithMargin("known_planar");
  const PlanningProblem p = MakeProblem(sc);
  const Options o = OptionsFor(sc, "ompl_rrtconnect", {{"seed", "7"}});
  const PlanResult a = Make("ompl_rrtconnect", o)->Solve(p, Termination());
  const PlanResult b = Make("ompl_rrtconnect", o)->Solve(p, Termination());
  ASSERT_EQ(a.status, Status::kSuccess) << a.BriefReport();
  ASSERT_EQ(b.status, Status::kSuccess) << b.BriefReport();
  ASSERT_EQ(a.poses_Y.size(), b.poses_Y.size());
  for (size_t k = 0; k < a.poses_Y.size(); ++k) ASSERT_EQ(a.poses_Y[k], b.poses_Y[k]) << k;
  EXPECT_EQ(a.iterations, b.iterations);
  // Another seed explores differently.
  const PlanResult c = Make("ompl_rrtconnect", OptionsFor(sc, "ompl_rrtconnect", {{"seed", "8"}}))->Solve(p, Termination());
  ASSERT_EQ(c.status, Status::kSuccess) << c.BriefReport();
  bool differs = c.poses_Y.size() != a.poses_Y.size();
  for (size_t k = 0; !differs && k < a.poses_Y.size(); ++k) differs = a.poses_Y[k] != c.poses_Y[k];
  EXPECT_TRUE(differs);
  // The joint-space planner too.
  const Scenario sj = LoadPaperScenarioWithMargin("joint_limits");
  const PlanningProblem pj = MakeProblem(sj);
  const Options oj = OptionsFor(sj, "ompl_rrtconnect", {{"seed", "3"}});
  const PlanResult ja = Make("ompl_rrtconnect", oj)->Solve(pj, Termination());
  const PlanResult jb = Make("ompl_rrtconnect", oj)->Solve(pj, Termination());
  ASSERT_EQ(ja.status, Status::kSuccess) << ja.BriefReport();
  ASSERT_EQ(ja.joints.size(), jb.joints.size());
  for (size_t k = 0; k < ja.joints.size(); ++k) ASSERT_EQ(ja.joints[k], jb.joints[k]) << k;
}

TEST(OmplTimeLimit, ShortTimeIsHonoured) {
  const Scenario sc = LoadPaperScenarioWithMargin("known_planar");
  const PlanningProblem p = MakeProblem(sc);
  // RRT* uses its whole budget: time_s = 0.05 s.
  {
    auto planner = Make("ompl_rrtstar", OptionsFor(sc, "ompl_rrtstar", {{"time_s", "0.05"}}));
    const auto t0 = std::chrono::steady_clock::now();
    const double cpu0 = testing_util::ThreadCpuS();
    const PlanResult r = planner->Solve(p, Termination());
    const double cpu_ms = 1e3 * (testing_util::ThreadCpuS() - cpu0);
    const double wall_ms = 1e3 * std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    EXPECT_LT(cpu_ms, 50.0 + 150.0) << r.BriefReport();  // CPU time: a loaded machine does not stretch it
    EXPECT_LE(r.plan_time_ms, wall_ms);
    EXPECT_GE(r.plan_time_ms, 45.0) << r.BriefReport();
    EXPECT_TRUE(AllFinite(r));
    if (r.status != Status::kSuccess && !r.poses_Y.empty()) {
      EXPECT_GT(r.poses_Y.back().norm(), 0.0);  // an approximate path does not end at the goal
    }
    std::cout << "rrtstar time_s = 0.05: " << r.BriefReport() << ", wall " << wall_ms << " ms, CPU " << cpu_ms
              << " ms\n";
  }
  // A Termination that has already fired: OMPL's TIMEOUT, an honest timeout with no path.
  {
    auto planner = Make("ompl_rrtconnect", OptionsFor(sc, "ompl_rrtconnect"));
    Termination term;
    term.cancel = [] { return true; };
    const PlanResult r = planner->Solve(p, term);
    EXPECT_EQ(r.status, Status::kTimeout) << r.BriefReport();
    EXPECT_TRUE(r.poses_Y.empty());
    EXPECT_GT(r.final_distance, 0.0);
  }
  // The Termination's max_time_s cuts a longer time_s.
  {
    auto planner = Make("ompl_prmstar", OptionsFor(sc, "ompl_prmstar", {{"time_s", "10"}}));
    Termination term;
    term.max_time_s = 0.05;
    const double cpu0 = testing_util::ThreadCpuS();
    const PlanResult r = planner->Solve(p, term);
    EXPECT_LT(1e3 * (testing_util::ThreadCpuS() - cpu0), 50.0 + 150.0) << r.BriefReport();
    EXPECT_TRUE(AllFinite(r));
  }
}

TEST(OmplPlanners, EachRunsOnKnownPlanarAndReportsAStatus) {
  const Scenario sc = LoadPaperScenarioWithMargin("known_planar");
  const PlanningProblem p = MakeProblem(sc);
  for (const char* name : kPlanners) {
    for (const char* objective : {"length", "length_clearance"}) {
      if (std::string(name) != "ompl_rrtconnect" && std::string(objective) == "length_clearance" &&
          std::string(name) != "ompl_rrtstar") {
        continue;  // keep the test short: the clearance objective on RRTConnect and RRT*
      }
      auto planner = Make(name, OptionsFor(sc, name, {{"time_s", "1"}, {"objective", objective}}));
      ASSERT_NE(planner, nullptr);
      const double cpu0 = testing_util::ThreadCpuS();
      const PlanResult r = planner->Solve(p, Termination());
      const double cpu_ms = 1e3 * (testing_util::ThreadCpuS() - cpu0);
      EXPECT_TRUE(AllFinite(r)) << name;
      EXPECT_FALSE(r.IsSolutionUsable() && r.poses_Y.empty()) << name;
      EXPECT_LT(cpu_ms, 1000.0 + 1500.0) << name;  // time_s = 1, in CPU time of this thread
      if (r.status == Status::kSuccess) {
        EXPECT_EQ(static_cast<int>(r.poses_Y.size()), 501) << name;
        EXPECT_EQ(r.poses_Y.back().norm(), 0.0) << name;
        for (const auto& s : r.image_px) EXPECT_GE(p.camera.MinMarginPx(s), 0.0) << name;
      } else {
        EXPECT_TRUE(r.status == Status::kNotConverged || r.status == Status::kTimeout ||
                    r.status == Status::kPlanningFailed)
            << name << ": " << r.BriefReport();
        if (!r.poses_Y.empty()) {
          EXPECT_GT(r.poses_Y.back().norm(), 0.0) << name;
        }
      }
      std::cout << name << " (" << objective << "): " << r.BriefReport() << "\n";
    }
  }
}

// A desired pose whose in-range configurations are all across a singularity from the start (the former
// arm_workspace seed 2 case 15, afma6: every inverse-kinematics solution has q5 beyond pi/2, the wrist
// singularity, while q_initial has q5 = 0.73): no regular joint path exists. The goal choice says so, instead
// of a search whose path jumped over the singular band between two checked states and was refused at a
// resampled pose.
TEST(OmplRrtConnect, RefusesAGoalAcrossASingularityFromTheStart) {
  const std::string text =
      "name: arm_workspace_s2_i15\n"
      "description: \"generated arm_workspace case 15 of seed 2\"\n"
      "camera:\n"
      "  width_px: 640\n"
      "  height_px: 480\n"
      "  intrinsics: {au: 400, av: 400, auv: 0, u0: 320, v0: 240}\n"
      "target:\n"
      "  kind: planar4\n"
      "  size_m: 0.12\n"
      "desired:\n"
      "  translation_m: [0.047932256709866672, -0.0028259015265260849, 0.68352927041738298]\n"
      "  theta_u_deg: [-0.70062423269799257, 1.2922548028943626, 0.10702677578411912]\n"
      "initial:\n"
      "  frame: target_in_camera\n"
      "  translation_m: [0.19860227242303982, 0.072936539845755183, 0.60875007219524002]\n"
      "  theta_u_deg: [-15.318332180421013, 16.139189618486263, -74.413801324146974]\n"
      "robot:\n"
      "  model: afma6\n"
      "  q_initial_rad: [0.14805037811665725, -0.21290000568684928, -0.098008337957051134, 0.69292079973131515, 0.72860538254059082, -1.2380192740428801]\n"
      "planner:\n"
      "  name: potential_field\n"
      "control:\n"
      "  gain: 1\n"
      "  period_s: 0.04\n"
      "  feed_forward: true\n"
      "noise:\n"
      "  sigma_px: 0\n"
      "  seed: 1\n"
      "stop:\n"
      "  convergence_px: 0.5\n"
      "  extra_time_s: 20\n"
      "  max_time_s: 0\n";
  Scenario sc;
  std::string error;
  ASSERT_TRUE(LoadScenarioFromString(text, "across_singularity", {}, &sc, &error)) << error;
  const PlanningProblem problem = MakeProblem(sc, &error);
  ASSERT_TRUE(error.empty()) << error;
  std::unique_ptr<Planner> rrt = BuiltinRegistry().Create("ompl_rrtconnect", Options(), &error);
  ASSERT_TRUE(rrt) << error;
  const PlanResult r = rrt->Solve(problem, Termination());
  EXPECT_EQ(r.status, Status::kPlanningFailed) << r.message;
  EXPECT_NE(r.message.find("across a singularity from q_initial"), std::string::npos) << r.message;
}

// arm_workspace case 440 of seed 1 (`vsplan generate arm_workspace --index 440`), planner seed 792384329
// (its row in results/bench/hard/arm_workspace: the suite derives the seed from the row): the simplified path's
// resampled pose 108 was 19.989 px from the border (min_margin_px 20), between two states the search had
// checked at 20 px or more, and the re-check refused the path (planning_failed). The search keeps 0.5 px
// more than the margin (kSearchPadPx), so its resampled poses clear the margin.
TEST(OmplRrtConnect, ResampledPathKeepsTheMarginBetweenCheckedStates) {
  const std::string text =
      "name: arm_workspace_s1_i440\n"
      "description: \"generated arm_workspace case 440 of seed 1\"\n"
      "camera:\n"
      "  width_px: 640\n"
      "  height_px: 480\n"
      "  intrinsics: {au: 400, av: 400, auv: 0, u0: 320, v0: 240}\n"
      "target:\n"
      "  kind: planar4\n"
      "  size_m: 0.12\n"
      "desired:\n"
      "  translation_m: [0.072458235044410554, -0.04788630279835264, 0.35093534266054915]\n"
      "  theta_u_deg: [-10.333027600482094, 4.6940435539157823, -12.629202629221854]\n"
      "initial:\n"
      "  frame: target_in_camera\n"
      "  translation_m: [0.10128088528958504, 0.019212365499966751, 0.30307296839040643]\n"
      "  theta_u_deg: [15.591012983578027, 3.1042844027795122, 82.854108416090483]\n"
      "robot:\n"
      "  model: viper850\n"
      "  q_initial_rad: [-2.4325760467699253, -0.43146430958750637, 0.3669209439679556, -2.6625692148176681, -0.75551332159994011, -3.5899066460370248]\n"
      "planner:\n"
      "  name: potential_field\n"
      "control:\n"
      "  gain: 1\n"
      "  period_s: 0.04\n"
      "  feed_forward: true\n"
      "noise:\n"
      "  sigma_px: 0\n"
      "  seed: 1\n"
      "stop:\n"
      "  convergence_px: 0.5\n"
      "  extra_time_s: 20\n"
      "  max_time_s: 0\n"
;
  Scenario sc;
  std::string error;
  ASSERT_TRUE(LoadScenarioFromString(text, "arm_workspace_s1_i440", {}, &sc, &error)) << error;
  const PlanningProblem problem = MakeProblem(sc, &error);
  ASSERT_TRUE(error.empty()) << error;
  Options o;
  o.Set("iterations", "1000000");  // a deterministic budget: the same plan whatever the machine's load
  o.Set("time_s", "20");
  o.Set("seed", "792384329");
  std::unique_ptr<Planner> rrt = BuiltinRegistry().Create("ompl_rrtconnect", o, &error);
  ASSERT_TRUE(rrt) << error;
  const PlanResult r = rrt->Solve(problem, Termination());
  ASSERT_EQ(r.status, Status::kSuccess) << r.message;
  double min_margin = std::numeric_limits<double>::infinity();
  for (const auto& s : r.image_px) min_margin = std::min(min_margin, problem.camera.MinMarginPx(s));
  EXPECT_GE(min_margin, 20.0);
}

}  // namespace
}  // namespace vsplan
