// One run end to end: scenario -> planning problem -> plan -> reference -> closed loop -> metrics.
#pragma once

#include <string>

#include "core/control.h"
#include "core/metrics.h"
#include "core/planner.h"
#include "core/scenario.h"
#include "core/sim.h"

namespace vsplan {

// One run's results. A caller that runs many scenarios may pass the same RunOutput to every RunScenario (one
// per worker): the closed loop's record and the reference splines are then refilled in their storage instead of
// being allocated (and page-faulted in) again for every run.
struct RunOutput {
  PlanningProblem problem;
  PlanResult plan;
  bool simulated = false;   // false when the plan was not usable
  RunRecord record;         // empty (RunRecord::Clear) when the run ended before the closed loop
  ReferenceTrajectory reference;  // the tracking law's s*(t) and Z*(t); empty splines for the other laws
  RunSummary summary;
  ImageVec desired_image_true_px;
};

// The planner's view of a scenario: estimated camera, model, poses, and the images measured through the true
// camera (with the scenario's noise, drawn from a generator seeded by noise.seed). For an unknown target
// (target.known: false) the model and the poses are replaced by the scaled reconstruction estimated from the
// two images (homography or fundamental matrix, decomposition, ratios (25)); when that estimation fails the
// problem is returned with `*setup_error` set (if given) and must not be planned.
PlanningProblem MakeProblem(const Scenario& sc, std::string* setup_error = nullptr);

// The true plane of an unknown target in F*: normal n* (towards the desired camera: n*_z > 0 convention of
// the estimators) and distance d* > 0, from the plane points. False if they are collinear.
bool TruePlane(const Scenario& sc, Eigen::Vector3d* n_star, double* d_star_m);

// Runs `planner_name` (empty: the scenario's) from `registry`. Returns false with *error only for input
// errors (unknown planner, bad option); a failed plan or run is a normal result with its status.
bool RunScenario(const Scenario& sc, const Registry& registry, const std::string& planner_name, RunOutput* out,
                 std::string* error);

}  // namespace vsplan
