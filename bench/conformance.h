// The conformance checks (issue 4): what a planner promises in its PlannerCapabilities holds on the paper's
// scenarios; it honours a short time limit, never returns NaN, fails honestly on an infeasible problem and,
// when deterministic, gives the same path twice. One library for tests/conformance_test.cc (every registered
// planner, GoogleTest) and `vsplan conformance` (a loaded plugin's planners; docs/writing_a_planner.md).
#pragma once

#include <functional>
#include <ostream>
#include <string>
#include <vector>

#include "core/planner.h"
#include "core/scenario.h"

namespace vsplan {

enum class CheckOutcome { kPassed, kFailed, kSkipped };
const char* ToString(CheckOutcome o);  // "PASS", "FAIL", "SKIP"
inline void PrintTo(CheckOutcome o, std::ostream* os) { *os << ToString(o); }  // GoogleTest

struct CheckResult {
  std::string check;    // the check's name, e.g. "HonoursAShortTimeLimit"
  CheckOutcome outcome = CheckOutcome::kPassed;
  std::string detail;   // why it failed or was skipped; for a pass, what was measured (may be empty)
};

// Loads a paper scenario by name (known_planar, joint_limits, unknown_planar_correct, unknown_nonplanar_bad).
using PaperScenarioLoader = std::function<bool(const std::string& name, Scenario* sc, std::string* error)>;
// The loader of the four scenarios the checks use, compiled into the binary (bench/scenarios/paper/).
PaperScenarioLoader EmbeddedPaperScenarios();

// The checks, in the order they run.
const std::vector<std::string>& ConformanceCheckNames();
// Runs check `check` on planner `planner` of `registry`. An unknown check or planner is a failure naming it.
CheckResult RunConformanceCheck(const std::string& check, const Registry& registry, const std::string& planner,
                                const PaperScenarioLoader& load);

}  // namespace vsplan
