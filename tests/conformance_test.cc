// One conformance suite run on every registered planner (issue 4): what each promises in its capabilities
// holds on the paper's scenarios; every planner honours a short time limit and never returns NaN. The checks
// themselves are bench/conformance.cc, which `vsplan conformance --plugin LIB` runs too.
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <limits>

#include <gtest/gtest.h>

#include "bench/conformance.h"
#include "core/plugin.h"
#include "test_util.h"

namespace vsplan {
namespace {

// The scenarios as the source tree has them (the command line uses the copies compiled in).
bool LoadFromSource(const std::string& name, Scenario* sc, std::string* error) {
  return LoadScenario(testing_util::SourcePath("bench/scenarios/paper/" + name + ".yaml"), {}, sc, error);
}

// The built-in planners; VSPLAN_PLUGIN=path/to/lib.so adds a plugin's planners (tests/plugin_test.sh does).
const Registry& Planners() {
  static const Registry registry = [] {
    Registry r = MakeBuiltinRegistry();
    const char* path = std::getenv("VSPLAN_PLUGIN");
    std::string e;
    if (path != nullptr && !LoadPlugin(path, &r, &e)) {
      std::fprintf(stderr, "%s\n", e.c_str());
      std::abort();
    }
    return r;
  }();
  return registry;
}

class Conformance : public ::testing::TestWithParam<std::string> {
 protected:
  void Run(const std::string& check) {
    const CheckResult r = RunConformanceCheck(check, Planners(), GetParam(), LoadFromSource);
    if (!r.detail.empty()) std::printf("%s %s: %s\n", GetParam().c_str(), check.c_str(), r.detail.c_str());
    if (r.outcome == CheckOutcome::kSkipped) GTEST_SKIP() << r.detail;
    EXPECT_EQ(r.outcome, CheckOutcome::kPassed) << r.detail;
  }
};

TEST_P(Conformance, SolvesThePaperScenariosItPromisesToAndNeverReturnsNaN) {
  Run("SolvesThePaperScenariosItPromisesToAndNeverReturnsNaN");
}
TEST_P(Conformance, UnknownTargetIsPlannedOrRefused) { Run("UnknownTargetIsPlannedOrRefused"); }
TEST_P(Conformance, HonoursAShortTimeLimit) { Run("HonoursAShortTimeLimit"); }
TEST_P(Conformance, InfeasibleProblemIsAnHonestFailure) { Run("InfeasibleProblemIsAnHonestFailure"); }
TEST_P(Conformance, SameInputSamePath) { Run("SameInputSamePath"); }

// Every check of the library has its test above.
TEST(ConformanceChecks, EachHasATest) {
  std::vector<std::string> tested;
  const ::testing::UnitTest& u = *::testing::UnitTest::GetInstance();
  for (int i = 0; i < u.total_test_suite_count(); ++i) {
    const ::testing::TestSuite& s = *u.GetTestSuite(i);
    if (std::string(s.name()) != "EveryPlanner/Conformance") continue;
    for (int j = 0; j < s.total_test_count(); ++j) {
      std::string n = s.GetTestInfo(j)->name();
      tested.push_back(n.substr(0, n.find('/')));
    }
  }
  for (const auto& c : ConformanceCheckNames()) {
    EXPECT_GT(std::count(tested.begin(), tested.end(), c), 0) << c;
  }
}

// The compiled-in scenarios are the source tree's (the checks of `vsplan conformance` run on the same problems).
TEST(ConformanceChecks, BuiltInScenariosAreTheSourceFiles) {
  const PaperScenarioLoader embedded = EmbeddedPaperScenarios();
  for (const char* name : {"known_planar", "joint_limits", "unknown_planar_correct", "unknown_nonplanar_bad"}) {
    Scenario a, b;
    std::string e;
    ASSERT_TRUE(embedded(name, &a, &e)) << e;
    ASSERT_TRUE(LoadFromSource(name, &b, &e)) << e;
    EXPECT_EQ(a.name, b.name);
    EXPECT_EQ(MakeProblem(a).initial_image_px, MakeProblem(b).initial_image_px) << name;
  }
  Scenario s;
  std::string e;
  EXPECT_FALSE(embedded("fig10", &s, &e));
}

// A failure names the status: gtest prints a Status by its name (PrintTo in tests/test_util.h), not as
// "4-byte object <00-00 00-00>".
TEST(ConformanceChecks, StatusPrintsItsName) {
  EXPECT_EQ(::testing::PrintToString(Status::kTimeout), "timeout");
  EXPECT_EQ(::testing::PrintToString(CheckOutcome::kFailed), "FAIL");
}

// A planner that breaks its promise fails the check, and the line names the status it returned.
class GivesUp final : public Planner {
 public:
  std::string name() const override { return "gives_up"; }
  PlanResult Solve(const PlanningProblem&, const Termination&) override {
    PlanResult r;
    r.status = Status::kTimeout;
    r.message = "gave up";
    r.image_px.push_back(ImageVec::Zero(8));  // a well-formed one-pose path: the check is about the status
    r.depths.push_back(PointVec::Constant(4, 1.0));
    return r;
  }
};

TEST(ConformanceChecks, ABrokenPromiseFailsAndNamesTheStatus) {
  Registry registry;
  ASSERT_TRUE(registry.Add(PlannerSpec("gives_up", "test", {}, [](const Options&, std::string*) {
    return std::unique_ptr<Planner>(new GivesUp);
  })));
  const CheckResult r = RunConformanceCheck("SolvesThePaperScenariosItPromisesToAndNeverReturnsNaN", registry,
                                            "gives_up", LoadFromSource);
  EXPECT_EQ(r.outcome, CheckOutcome::kFailed);
  EXPECT_NE(r.detail.find("known_planar: status timeout, expected success"), std::string::npos) << r.detail;
  EXPECT_EQ(RunConformanceCheck("NoSuchCheck", registry, "gives_up", LoadFromSource).outcome, CheckOutcome::kFailed);
  EXPECT_EQ(RunConformanceCheck("SameInputSamePath", registry, "nobody", LoadFromSource).detail, "no planner 'nobody'");
}

// A planner (a plugin, typically) whose path has the wrong shape: the run drops the path and says why, instead
// of running the closed loop or the metrics on it (MalformedPlan, core/planner.h; pipeline/run.cc).
class MalformedPath : public Planner {
 public:
  explicit MalformedPath(int kind) : kind_(kind) {}
  std::string name() const override { return "malformed"; }
  PlanResult Solve(const PlanningProblem& p, const Termination&) override {
    PlanResult r;
    r.status = kind_ == 4 ? Status::kTimeout : Status::kSuccess;
    r.message = "as built";
    const int n = p.n_points();
    if (kind_ == 3) return r;  // success without a pose
    for (int k = 0; k < 5; ++k) {
      r.poses_Y.push_back(Vector6d::Constant(0.01 * (4 - k)));
      r.image_px.push_back(kind_ == 0 ? ImageVec::Constant(2 * n + 2, 300.0) : ImageVec::Constant(2 * n, 300.0));
      PointVec z = PointVec::Constant(n, 0.5);
      if (kind_ == 1 && k == 2) z(1) = std::numeric_limits<double>::quiet_NaN();
      r.depths.push_back(z);
      if (kind_ == 2 && k < 3) r.joints.push_back(Joints::Zero());
    }
    if (kind_ == 4) r.image_px.push_back(ImageVec::Constant(2 * n, 300.0));  // 6 images, 5 poses and depths
    return r;
  }

 private:
  int kind_;
};

TEST(MalformedPlan, ARunDropsAPathOfTheWrongShapeAndNamesWhy) {
  Registry registry;
  for (int kind = 0; kind < 5; ++kind) {
    ASSERT_TRUE(registry.Add(PlannerSpec("malformed" + std::to_string(kind), "test", {},
                                         [kind](const Options&, std::string*) {
                                           return std::unique_ptr<Planner>(new MalformedPath(kind));
                                         })));
  }
  Scenario sc;
  std::string error;
  ASSERT_TRUE(LoadFromSource("known_planar", &sc, &error)) << error;
  const char* why[] = {"image_px rows have 10 numbers, not 8", "a NaN or an infinity in depths at pose 2",
                       "joints has 3 rows for a path of 5 poses", "a plan for the tracking law with no pose",
                       "poses_Y has 5 rows for a path of 6 poses"};
  for (int kind = 0; kind < 5; ++kind) {
    SCOPED_TRACE(kind);
    RunOutput out;
    ASSERT_TRUE(RunScenario(sc, registry, "malformed" + std::to_string(kind), &out, &error)) << error;
    EXPECT_EQ(out.summary.status, kind == 4 ? Status::kTimeout : Status::kPlanningFailed);
    EXPECT_NE(out.summary.message.find(why[kind]), std::string::npos) << out.summary.message;
    EXPECT_NE(out.summary.message.find("its message: as built"), std::string::npos) << out.summary.message;
    EXPECT_FALSE(out.simulated);
    EXPECT_TRUE(out.plan.poses_Y.empty() && out.plan.image_px.empty() && out.plan.depths.empty());
    EXPECT_EQ(out.summary.n_poses, 0);
  }
  // A well-formed path from a built-in planner passes the same check.
  PlanningProblem p = MakeProblem(sc);
  for (const char* name : {"potential_field", "straight_line", "image_line", "ibvs_classic"}) {
    auto planner = Planners().Create(name, Planners().AcceptedOptions(name, sc.planner_options), &error);
    ASSERT_TRUE(planner) << error;
    const PlanResult r = planner->Solve(p, Termination{});
    ASSERT_TRUE(r.IsSolutionUsable()) << name << ": " << r.message;
    EXPECT_EQ(MalformedPlan(p, r), "") << name;
  }
}

INSTANTIATE_TEST_SUITE_P(EveryPlanner, Conformance, ::testing::ValuesIn(Planners().Names()),
                         [](const ::testing::TestParamInfo<std::string>& i) { return i.param; });

}  // namespace
}  // namespace vsplan
