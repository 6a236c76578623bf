#include "core/status.h"

#include <iterator>

namespace vsplan {

namespace {
constexpr Status kAll[] = {Status::kSuccess,       Status::kFeatureLost,    Status::kJointLimit,
                           Status::kLocalMinimum,  Status::kNotConverged,   Status::kPlanningFailed,
                           Status::kTimeout,       Status::kInvalidInput,   Status::kGoalMissed};
static_assert(std::size(kAll) == static_cast<size_t>(Status::kGoalMissed) + 1, "every status is listed");
}

const char* ToString(Status s) {
  switch (s) {
    case Status::kSuccess: return "success";
    case Status::kFeatureLost: return "feature_lost";
    case Status::kJointLimit: return "joint_limit";
    case Status::kLocalMinimum: return "local_minimum";
    case Status::kNotConverged: return "not_converged";
    case Status::kPlanningFailed: return "planning_failed";
    case Status::kTimeout: return "timeout";
    case Status::kInvalidInput: return "invalid_input";
    case Status::kGoalMissed: return "goal_missed";
  }
  return "invalid_input";
}

const std::vector<Status>& AllStatuses() {
  static const std::vector<Status> all(std::begin(kAll), std::end(kAll));
  return all;
}

bool FromString(const std::string& name, Status* s) {
  for (Status c : kAll) {
    if (name == ToString(c)) {
      *s = c;
      return true;
    }
  }
  return false;
}

}  // namespace vsplan
