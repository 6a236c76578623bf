#include "bench/conformance.h"

#include <time.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <sstream>

#include "pipeline/run.h"
#include "vsplan_conformance_scenarios.h"  // generated: kConformanceScenarios (CMakeLists.txt)

namespace vsplan {

namespace {

double ThreadCpuS() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

// What a check knows and how it reports: Require() ends the check on a failure (an ASSERT), Expect() records
// it and goes on (an EXPECT).
class Check {
 public:
  Check(const Registry& registry, std::string planner, const PaperScenarioLoader& load)
      : registry_(registry), planner_(std::move(planner)), load_(load) {}

  const PlannerSpec& Spec() const { return *registry_.Find(planner_); }
  const std::string& planner() const { return planner_; }

  bool Expect(bool ok, const std::string& what) {
    if (!ok) failures_.push_back(what);
    return ok;
  }
  bool failed() const { return !failures_.empty(); }
  std::string Failures() const {
    std::string s;
    for (const auto& f : failures_) s += (s.empty() ? "" : "; ") + f;
    return s;
  }
  void Note(const std::string& n) { notes_ += (notes_.empty() ? "" : "; ") + n; }
  const std::string& notes() const { return notes_; }

  bool Load(const std::string& name, Scenario* sc) {
    std::string e;
    return Expect(load_(name, sc, &e), name + ": " + e);
  }
  bool Problem(const Scenario& sc, PlanningProblem* p) {
    std::string e;
    *p = MakeProblem(sc, &e);
    return Expect(e.empty(), sc.name + ": " + e);
  }
  // The planner with the scenario's options it accepts, plus `extra` where it has the key.
  std::unique_ptr<Planner> Make(const Scenario& sc, const std::vector<std::pair<std::string, std::string>>& extra = {}) {
    Options o = registry_.AcceptedOptions(planner_, sc.planner_options);
    const auto& keys = Spec().option_keys;
    for (const auto& kv : extra) {
      if (std::find(keys.begin(), keys.end(), kv.first) != keys.end()) o.Set(kv.first, kv.second);
    }
    std::string e;
    auto p = registry_.Create(planner_, o, &e);
    Expect(p != nullptr, "cannot create the planner: " + e);
    return p;
  }
  // The path as a run would take it (MalformedPlan, core/planner.h: row counts and lengths, no NaN or infinity).
  bool WellFormed(const PlanningProblem& p, const PlanResult& r, const std::string& where) {
    const std::string why = MalformedPlan(p, r);
    return Expect(why.empty(), where + ": " + why);
  }


 private:
  const Registry& registry_;
  std::string planner_;
  const PaperScenarioLoader& load_;
  std::vector<std::string> failures_;
  std::string notes_;
};

std::string Report(const PlanResult& r) { return r.BriefReport(); }

// Solves paper scenario `name` with a 10 s limit; false (recorded) when it cannot or the path is malformed.
bool SolvePaper(Check* c, const std::string& name, Scenario* sc, PlanningProblem* p, PlanResult* r) {
  if (!c->Load(name, sc) || !c->Problem(*sc, p)) return false;
  auto planner = c->Make(*sc);
  if (!planner) return false;
  Termination term;
  term.max_time_s = 10.0;
  *r = planner->Solve(*p, term);
  return c->WellFormed(*p, *r, name);
}

void SolvesThePaperScenariosItPromisesTo(Check* c) {
  for (const char* name : {"known_planar", "joint_limits"}) {
    Scenario sc;
    PlanningProblem p;
    PlanResult r;
    if (!SolvePaper(c, name, &sc, &p, &r)) return;
    const PlannerCapabilities& caps = c->Spec().capabilities;
    if (!caps.plans_path) {
      c->Expect(r.poses_Y.empty(), std::string(name) + ": an unplanned controller returned poses");
      continue;
    }
    if (!c->Expect(!r.image_px.empty(), std::string(name) + ": no planned image: " + Report(r))) return;
    const bool promised = caps.keeps_visibility && (p.robot == nullptr || caps.keeps_joint_limits);
    if (!promised) continue;
    if (!c->Expect(r.status == Status::kSuccess, std::string(name) + ": status " + ToString(r.status) +
                                                     ", expected success: " + Report(r))) {
      return;
    }
    if (!r.poses_Y.empty()) c->Expect(r.poses_Y.back().norm() == 0.0, std::string(name) + ": the last pose is not Y = 0");
    double margin = INFINITY, joint_margin = INFINITY;
    for (const auto& s : r.image_px) margin = std::min(margin, p.camera.MinMarginPx(s));
    if (p.robot != nullptr) {
      for (const auto& q : r.joints) joint_margin = std::min(joint_margin, p.robot->MinJointMargin(q));
    }
    c->Expect(margin >= 0.0, std::string(name) + ": a planned point leaves the image (margin " + std::to_string(margin) + " px)");
    c->Expect(joint_margin >= 0.0, std::string(name) + ": a planned joint leaves its limits (margin " +
                                       std::to_string(joint_margin) + ")");
  }
}

// The planner sees the two images, the estimated intrinsics and dhat*, no model: one that promises an unknown
// target returns finite output and a named status (success on unknown_planar_correct when it also promises
// visibility); one that does not refuses with invalid_input.
void UnknownTargetIsPlannedOrRefused(Check* c) {
  Scenario sc;
  PlanningProblem p;
  PlanResult r;
  if (!SolvePaper(c, "unknown_planar_correct", &sc, &p, &r)) return;
  const PlannerCapabilities& caps = c->Spec().capabilities;
  const std::string got = std::string("status ") + ToString(r.status);
  if (!caps.unknown_target) {
    c->Expect(r.status == Status::kInvalidInput, got + ", expected invalid_input (no unknown_target capability): " + Report(r));
    return;
  }
  if (caps.plans_path && caps.keeps_visibility) {
    if (!c->Expect(r.status == Status::kSuccess, got + ", expected success: " + Report(r))) return;
    double margin = INFINITY;
    for (const auto& s : r.image_px) margin = std::min(margin, p.camera.MinMarginPx(s));
    c->Expect(margin >= 0.0, "a planned point leaves the image (margin " + std::to_string(margin) + " px)");
  } else {
    c->Expect(r.status != Status::kInvalidInput, got + ", expected a plan or a named failure: " + Report(r));
  }
}

// Returns within the limit plus max(10 ms, 5 %) of thread CPU time, post-processing included. CPU time, not
// wall time: on a loaded machine the wall clock runs ahead and the planner (which stops on it) only stops earlier.
void HonoursAShortTimeLimit(Check* c) {
  for (const char* name : {"joint_limits", "unknown_nonplanar_bad"}) {
    Scenario sc;
    PlanningProblem p;
    if (!c->Load(name, &sc) || !c->Problem(sc, &p)) return;
    // Ask for far more work than the time allows, where the planner has a knob for it.
    auto planner = c->Make(sc, {{"n_poses", "20000"}, {"time_s", "30"}, {"max_eval", "1000000"}});
    if (!planner) return;
    constexpr double kLimitS = 0.05;
    Termination term;
    term.max_time_s = kLimitS;
    const double cpu0 = ThreadCpuS();
    const PlanResult r = planner->Solve(p, term);
    const double cpu_s = ThreadCpuS() - cpu0;
    char line[160];
    std::snprintf(line, sizeof line, "%s: %.4f s of thread CPU time on a %.3f s limit (%s)", name, cpu_s, kLimitS,
                  ToString(r.status));
    c->Note(line);
    c->Expect(cpu_s <= kLimitS + std::max(0.010, 0.05 * kLimitS), std::string(line) + ": over the limit: " + Report(r));
    c->WellFormed(p, r, name);
  }
}

// A desired image with a point outside the image cannot be reached by a planner that keeps visibility.
void InfeasibleProblemIsAnHonestFailure(Check* c) {
  Scenario sc;
  if (!c->Load("known_planar", &sc)) return;
  sc.desired_T_target.t.x() += 0.2;
  PlanningProblem p;
  if (!c->Problem(sc, &p)) return;
  if (!c->Expect(p.camera.MinMarginPx(p.desired_image_px) < 0.0, "the shifted goal is still inside the image")) return;
  auto planner = c->Make(sc);
  if (!planner) return;
  Termination term;
  term.max_time_s = 5.0;
  const PlanResult r = planner->Solve(p, term);
  c->Expect(r.status != Status::kSuccess, "status success on a goal outside the image: " + Report(r));
  c->WellFormed(p, r, "known_planar, goal shifted 0.2 m");
}

void SameInputSamePath(Check* c) {
  Scenario sc;
  PlanningProblem p;
  if (!c->Load("known_planar", &sc) || !c->Problem(sc, &p)) return;
  auto a = c->Make(sc), b = c->Make(sc);
  if (!a || !b) return;
  Termination term;
  term.max_time_s = 10.0;
  const PlanResult ra = a->Solve(p, term), rb = b->Solve(p, term);
  c->Expect(ra.status == rb.status, std::string("statuses differ: ") + ToString(ra.status) + " and " + ToString(rb.status));
  if (!c->Expect(ra.poses_Y.size() == rb.poses_Y.size() && ra.image_px.size() == rb.image_px.size(),
                 "path lengths differ: " + std::to_string(ra.poses_Y.size()) + " and " + std::to_string(rb.poses_Y.size()))) {
    return;
  }
  for (size_t k = 0; k < ra.poses_Y.size(); ++k) {
    if (!c->Expect(ra.poses_Y[k] == rb.poses_Y[k], "pose " + std::to_string(k) + " differs")) return;
  }
  for (size_t k = 0; k < ra.image_px.size(); ++k) {
    if (!c->Expect(ra.image_px[k] == rb.image_px[k], "image " + std::to_string(k) + " differs")) return;
  }
}

struct CheckSpec {
  const char* name;
  void (*run)(Check*);
  const char* skip_unless;  // the capability the check needs, or nullptr
  bool (*applies)(const PlannerCapabilities&);
};

const CheckSpec kChecks[] = {
    {"SolvesThePaperScenariosItPromisesToAndNeverReturnsNaN", SolvesThePaperScenariosItPromisesTo, nullptr, nullptr},
    {"UnknownTargetIsPlannedOrRefused", UnknownTargetIsPlannedOrRefused, nullptr, nullptr},
    {"HonoursAShortTimeLimit", HonoursAShortTimeLimit, nullptr, nullptr},
    {"InfeasibleProblemIsAnHonestFailure", InfeasibleProblemIsAnHonestFailure, "promises no visibility",
     [](const PlannerCapabilities& c) { return c.plans_path && c.keeps_visibility; }},
    {"SameInputSamePath", SameInputSamePath, "anytime planner: its path depends on timing",
     [](const PlannerCapabilities& c) { return c.deterministic; }},
};

}  // namespace

const char* ToString(CheckOutcome o) {
  switch (o) {
    case CheckOutcome::kPassed: return "PASS";
    case CheckOutcome::kFailed: return "FAIL";
    case CheckOutcome::kSkipped: return "SKIP";
  }
  return "FAIL";
}

PaperScenarioLoader EmbeddedPaperScenarios() {
  return [](const std::string& name, Scenario* sc, std::string* error) {
    for (const auto& s : kConformanceScenarios) {
      if (name == s.name) {
        return LoadScenarioFromString(s.yaml, std::string("bench/scenarios/paper/") + s.name + ".yaml (built in)",
                                      {}, sc, error);
      }
    }
    *error = "no built-in paper scenario '" + name + "'";
    return false;
  };
}

const std::vector<std::string>& ConformanceCheckNames() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> n;
    for (const auto& c : kChecks) n.push_back(c.name);
    return n;
  }();
  return names;
}

CheckResult RunConformanceCheck(const std::string& check, const Registry& registry, const std::string& planner,
                                const PaperScenarioLoader& load) {
  CheckResult result;
  result.check = check;
  const CheckSpec* spec = nullptr;
  for (const auto& c : kChecks) {
    if (check == c.name) spec = &c;
  }
  if (spec == nullptr || registry.Find(planner) == nullptr) {
    result.outcome = CheckOutcome::kFailed;
    result.detail = spec == nullptr ? "no check '" + check + "'" : "no planner '" + planner + "'";
    return result;
  }
  if (spec->applies != nullptr && !spec->applies(registry.Find(planner)->capabilities)) {
    result.outcome = CheckOutcome::kSkipped;
    result.detail = spec->skip_unless;
    return result;
  }
  Check c(registry, planner, load);
  try {
    spec->run(&c);
  } catch (const std::exception& e) {  // a planner must never throw across Solve
    c.Expect(false, std::string("exception: ") + e.what());
  }
  result.outcome = c.failed() ? CheckOutcome::kFailed : CheckOutcome::kPassed;
  result.detail = c.failed() ? c.Failures() : c.notes();
  return result;
}

}  // namespace vsplan
