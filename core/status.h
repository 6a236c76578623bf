// Outcome codes shared by planners, the simulator and the command line.
#pragma once

#include <string>
#include <vector>

namespace vsplan {

// The names are the `status` metric of docs/metrics.md; ToString/FromString are what CSV and the CLI use.
enum class Status {
  kSuccess,         // planned to the goal / converged to the desired image
  kFeatureLost,     // a point left the image (or went behind the camera) during tracking
  kJointLimit,      // a joint reached its limit (hard stop) during tracking
  kLocalMinimum,    // the potential field stopped making progress and the escape failed
  kNotConverged,    // time or iteration limit reached without convergence
  kPlanningFailed,  // the planner could not produce a usable path (e.g. a step left the image)
  kTimeout,         // the planner's termination condition (wall time) fired first
  kInvalidInput,    // the problem itself is malformed or impossible
  kGoalMissed,      // the loop settled on the controller's goal image (e.g. the end of a wrongly planned
                    // reference) away from the true desired image: a failure
};

const char* ToString(Status s);
// Every status, in the order of the enum (the ENUM values of ompl_*.log, the status_* columns of summary.csv).
const std::vector<Status>& AllStatuses();
// Returns false (and leaves *s untouched) on an unknown name.
bool FromString(const std::string& name, Status* s);

}  // namespace vsplan
