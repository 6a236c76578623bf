// One run end to end: scenario -> planning problem -> plan -> reference -> closed loop -> metrics.
#pragma once

#include <string>

#include "core/control.h"
#include "core/metrics.h"
#include "core/planner.h"
#include "core/scenario.h"
#include "core/sim.h"

namespace vsplan {

struct RunOutput {
  PlanningProblem problem;
  PlanResult plan;
  bool simulated = false;   // false when the plan was not usable
  RunRecord record;
  RunSummary summary;
  ImageVec desired_image_true_px;
};

// The planner's view of a scenario: estimated camera, model, poses, and the images measured through the true
// camera (with the scenario's noise, drawn from a generator seeded by noise.seed).
PlanningProblem MakeProblem(const Scenario& sc);

// Runs `planner_name` (empty: the scenario's) from `registry`. Returns false with *error only for input
// errors (unknown planner, bad option); a failed plan or run is a normal result with its status.
bool RunScenario(const Scenario& sc, const Registry& registry, const std::string& planner_name, RunOutput* out,
                 std::string* error);

}  // namespace vsplan
