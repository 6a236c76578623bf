// One conformance suite run on every registered planner (issue 4): what each promises in its capabilities
// holds on the paper's scenarios; every planner honours a short time limit and never returns NaN. The checks
// themselves are bench/conformance.cc, which `vsplan conformance --plugin LIB` runs too.
#include <algorithm>
#include <cstdio>
#include <cstdlib>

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

class Conformance : public ::testing::TestWithParam<std::string> {
 protected:
  void Run(const std::string& check) {
    const CheckResult r = RunConformanceCheck(check, BuiltinRegistry(), GetParam(), LoadFromSource);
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
    r.image_px.push_back(ImageVec::Zero(8));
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

// VSPLAN_PLUGIN=path/to/lib.so adds a plugin's planners to the suite (tests/plugin_test.sh does).
const bool kPluginLoaded = [] {
  const char* path = std::getenv("VSPLAN_PLUGIN");
  if (path == nullptr) return false;
  std::string e;
  if (!LoadPlugin(path, MutableBuiltinRegistry(), &e)) {
    std::fprintf(stderr, "%s\n", e.c_str());
    std::abort();
  }
  return true;
}();

INSTANTIATE_TEST_SUITE_P(EveryPlanner, Conformance, ::testing::ValuesIn(BuiltinRegistry().Names()),
                         [](const ::testing::TestParamInfo<std::string>& i) { return i.param; });

}  // namespace
}  // namespace vsplan
