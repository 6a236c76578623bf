// One conformance suite run on every registered planner (issue 4): what each promises in its capabilities
// holds on the paper's scenarios; every planner honours a short time limit and never returns NaN.
#include <time.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include <gtest/gtest.h>

#include "core/plugin.h"
#include "pipeline/run.h"
#include "test_util.h"

namespace vsplan {
namespace {

using testing_util::LoadPaperScenario;
using testing_util::ThreadCpuS;

class Conformance : public ::testing::TestWithParam<std::string> {
 protected:
  const PlannerSpec& Spec() const { return *BuiltinRegistry().Find(GetParam()); }
  std::unique_ptr<Planner> Make(const Scenario& sc, const std::vector<std::pair<std::string, std::string>>& extra = {}) {
    Options o = BuiltinRegistry().AcceptedOptions(GetParam(), sc.planner_options);
    for (const auto& kv : extra) {
      if (std::find(Spec().option_keys.begin(), Spec().option_keys.end(), kv.first) != Spec().option_keys.end()) {
        o.Set(kv.first, kv.second);
      }
    }
    std::string e;
    auto p = BuiltinRegistry().Create(GetParam(), o, &e);
    EXPECT_NE(p, nullptr) << e;
    return p;
  }
  void SolvePaper(const char* name, PlanningProblem* p, PlanResult* r);
  Scenario paper_;  // the scenario of the last SolvePaper: its problem borrows paper_.robot
};

void ExpectFinite(const PlanResult& r) {
  for (const auto& y : r.poses_Y) ASSERT_TRUE(y.allFinite());
  for (const auto& s : r.image_px) ASSERT_TRUE(s.allFinite());
  for (const auto& z : r.depths) ASSERT_TRUE(z.allFinite());
  for (const auto& q : r.joints) ASSERT_TRUE(q.allFinite());
  if (!r.poses_Y.empty()) {
    EXPECT_EQ(r.image_px.size(), r.poses_Y.size());
    EXPECT_EQ(r.depths.size(), r.poses_Y.size());
  }
}

// The planner of this test on a shipped paper scenario, 10 s at most; its output must be finite.
void Conformance::SolvePaper(const char* name, PlanningProblem* p, PlanResult* r) {
  paper_ = LoadPaperScenario(name);
  const Scenario& sc = paper_;
  std::string e;
  *p = MakeProblem(sc, &e);
  ASSERT_TRUE(e.empty()) << e;
  auto planner = Make(sc);
  ASSERT_NE(planner, nullptr);
  Termination term;
  term.max_time_s = 10.0;
  *r = planner->Solve(*p, term);
  ExpectFinite(*r);
}

TEST_P(Conformance, SolvesThePaperScenariosItPromisesToAndNeverReturnsNaN) {
  for (const char* name : {"known_planar", "joint_limits"}) {
    SCOPED_TRACE(name);
    PlanningProblem p;
    PlanResult r;
    ASSERT_NO_FATAL_FAILURE(SolvePaper(name, &p, &r));
    const PlannerCapabilities& c = Spec().capabilities;
    if (!c.plans_path) {
      EXPECT_TRUE(r.poses_Y.empty());
      continue;
    }
    ASSERT_FALSE(r.image_px.empty()) << r.BriefReport();
    const bool promised = c.keeps_visibility && (p.robot == nullptr || c.keeps_joint_limits);
    if (!promised) continue;
    ASSERT_EQ(r.status, Status::kSuccess) << r.BriefReport();
    if (!r.poses_Y.empty()) {
      EXPECT_EQ(r.poses_Y.back().norm(), 0.0);
    }
    for (const auto& s : r.image_px) ASSERT_GE(p.camera.MinMarginPx(s), 0.0);
    if (p.robot != nullptr) {
      for (const auto& q : r.joints) ASSERT_GE(p.robot->MinJointMargin(q), 0.0);
    }
  }
}

// An unknown target (the planner sees the two images, the estimated intrinsics and dhat*, no model): a planner
// that promises it returns finite output and a named status (success on unknown_planar_correct when it also
// promises visibility); one that does not refuses with invalid_input.
TEST_P(Conformance, UnknownTargetIsPlannedOrRefused) {
  PlanningProblem p;
  PlanResult r;
  ASSERT_NO_FATAL_FAILURE(SolvePaper("unknown_planar_correct", &p, &r));
  const PlannerCapabilities& c = Spec().capabilities;
  if (!c.unknown_target) {
    EXPECT_EQ(r.status, Status::kInvalidInput) << r.BriefReport();
    return;
  }
  if (c.plans_path && c.keeps_visibility) {
    ASSERT_EQ(r.status, Status::kSuccess) << r.BriefReport();
    for (const auto& s : r.image_px) ASSERT_GE(p.camera.MinMarginPx(s), 0.0);
  } else {
    EXPECT_NE(r.status, Status::kInvalidInput) << r.BriefReport();
  }
}

// Every planner returns within the limit plus max(10 ms, 5 %) of CPU time, its post-processing (densifying,
// re-checking, simplifying) included. Thread CPU time, not wall time: on a loaded machine the wall clock runs
// ahead of the CPU time and the planner (which stops on the wall clock) only stops earlier.
TEST_P(Conformance, HonoursAShortTimeLimit) {
  // An arm in joint space, and an unknown non-planar target (images by the reconstruction).
  for (const char* name : {"joint_limits", "unknown_nonplanar_bad"}) {
    SCOPED_TRACE(name);
    const Scenario sc = LoadPaperScenario(name);
    std::string e;
    const PlanningProblem p = MakeProblem(sc, &e);
    ASSERT_TRUE(e.empty()) << e;
    // Ask for far more work than the time allows, where the planner has a knob for it.
    auto planner = Make(sc, {{"n_poses", "20000"}, {"time_s", "30"}, {"max_eval", "1000000"}});
    ASSERT_NE(planner, nullptr);
    constexpr double kLimitS = 0.05;
    Termination term;
    term.max_time_s = kLimitS;
    const double cpu0 = ThreadCpuS();
    const PlanResult r = planner->Solve(p, term);
    const double cpu_s = ThreadCpuS() - cpu0;
    std::printf("%s on %s: %.4f s of thread CPU time on a %.3f s limit: %s\n", GetParam().c_str(), name, cpu_s,
                kLimitS, r.BriefReport().c_str());
    EXPECT_LE(cpu_s, kLimitS + std::max(0.010, 0.05 * kLimitS)) << r.BriefReport();
    ExpectFinite(r);
  }
}

// A desired image with a point outside the image cannot be reached by a planner that keeps visibility.
TEST_P(Conformance, InfeasibleProblemIsAnHonestFailure) {
  if (!Spec().capabilities.plans_path || !Spec().capabilities.keeps_visibility) GTEST_SKIP() << "promises no visibility";
  Scenario sc = LoadPaperScenario("known_planar");
  sc.desired_T_target.t.x() += 0.2;
  const PlanningProblem p = MakeProblem(sc);
  ASSERT_LT(p.camera.MinMarginPx(p.desired_image_px), 0.0);
  auto planner = Make(sc);
  ASSERT_NE(planner, nullptr);
  Termination term;
  term.max_time_s = 5.0;
  const PlanResult r = planner->Solve(p, term);
  EXPECT_NE(r.status, Status::kSuccess) << r.BriefReport();
  ExpectFinite(r);
}

TEST_P(Conformance, SameInputSamePath) {
  if (!Spec().capabilities.deterministic) GTEST_SKIP() << "anytime planner: its path depends on timing";
  const Scenario sc = LoadPaperScenario("known_planar");
  const PlanningProblem p = MakeProblem(sc);
  auto a = Make(sc), b = Make(sc);
  ASSERT_TRUE(a && b);
  Termination term;
  term.max_time_s = 10.0;
  const PlanResult ra = a->Solve(p, term), rb = b->Solve(p, term);
  EXPECT_EQ(ra.status, rb.status);
  ASSERT_EQ(ra.poses_Y.size(), rb.poses_Y.size());
  for (size_t k = 0; k < ra.poses_Y.size(); ++k) ASSERT_EQ(ra.poses_Y[k], rb.poses_Y[k]) << k;
  ASSERT_EQ(ra.image_px.size(), rb.image_px.size());
  for (size_t k = 0; k < ra.image_px.size(); ++k) ASSERT_EQ(ra.image_px[k], rb.image_px[k]) << k;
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
