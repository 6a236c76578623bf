#include "core/planner.h"

#include <algorithm>
#include <climits>
#include <cmath>
#include <sstream>

#include "core/limits.h"
#include "core/text.h"

namespace vsplan {

const char* ToString(ControlLaw c) {
  switch (c) {
    case ControlLaw::kTracking: return "tracking";
    case ControlLaw::kIbvsConstant: return "ibvs_constant";
    case ControlLaw::kPbvs: return "pbvs";
  }
  return "tracking";
}

const char* ToString(InteractionAt c) {
  switch (c) {
    case InteractionAt::kCurrent: return "current";
    case InteractionAt::kDesired: return "desired";
    case InteractionAt::kMean: return "mean";
  }
  return "current";
}

bool PlanningProblem::IsValid(bool known_target_only, const std::string& planner, std::string* error) const {
  std::string e;
  if (!camera.IsValid(&e)) {
    *error = "camera: " + e;
    return false;
  }
  if (!target_known && known_target_only) {
    *error = planner + " handles a known target only";
    return false;
  }
  if (!target_known && !(d_hat_m > 0.0 && std::isfinite(d_hat_m))) {
    *error = "unknown target: the estimate of d* must be > 0";
    return false;
  }
  if (n_points() < 4 || n_points() > kMaxPoints) {
    *error = "needs 4 to " + std::to_string(kMaxPoints) + " target points, got " + std::to_string(n_points());
    return false;
  }
  const bool finite = points_target.allFinite() && desired_image_px.allFinite() && initial_image_px.allFinite() &&
                      desired_T_target.Matrix().allFinite() && desired_T_initial.Matrix().allFinite() &&
                      initial_scaled.Matrix().allFinite() && q_initial.allFinite() &&
                      (robot == nullptr || base_T_desired.Matrix().allFinite());
  if (!finite) {
    *error = "non-finite input";
    return false;
  }
  return true;
}

std::string MalformedPlan(const PlanningProblem& problem, const PlanResult& plan) {
  // The path's length: its images (image_line plans in the image only, with no pose) or its poses.
  const size_t poses = std::max(plan.poses_Y.size(), plan.image_px.size());
  if (poses == 0) {  // a failure's empty path, or an unplanned controller's
    return plan.IsSolutionUsable() && plan.control == ControlLaw::kTracking ? "a plan for the tracking law with no pose"
                                                                             : "";
  }
  const std::string of = " for a path of " + std::to_string(poses) + " poses";
  auto rows = [&](const Rows& r, const char* what, int dim) -> std::string {
    if (r.size() != poses) return std::string(what) + " has " + std::to_string(r.size()) + " rows" + of;
    if (r.dim() != dim) {
      return std::string(what) + " rows have " + std::to_string(r.dim()) + " numbers, not " + std::to_string(dim);
    }
    const double* d = r.data();
    for (size_t i = 0; i < poses * static_cast<size_t>(dim); ++i) {
      if (!std::isfinite(d[i])) {
        return std::string("a NaN or an infinity in ") + what + " at pose " + std::to_string(i / static_cast<size_t>(dim));
      }
    }
    return "";
  };
  auto vectors = [&](const auto& v, const char* what) -> std::string {  // poses_Y, joints: empty or one per pose
    if (v.empty()) return "";
    if (v.size() != poses) return std::string(what) + " has " + std::to_string(v.size()) + " rows" + of;
    for (size_t k = 0; k < poses; ++k) {
      if (!v[k].allFinite()) return std::string("a NaN or an infinity in ") + what + " at pose " + std::to_string(k);
    }
    return "";
  };
  const int n = problem.n_points();
  std::string why = vectors(plan.poses_Y, "poses_Y");
  if (why.empty()) why = rows(plan.image_px, "image_px", 2 * n);
  if (why.empty()) why = rows(plan.depths, "depths", n);
  if (why.empty()) why = vectors(plan.joints, "joints");
  return why;
}

std::string PlanResult::BriefReport() const {
  std::ostringstream os;
  os << ToString(status) << ": " << poses_Y.size() << " poses, " << iterations << " iterations, " << escapes
     << " escapes, " << plan_time_ms << " ms";
  if (!message.empty()) os << " (" << message << ")";
  return os.str();
}

std::string PlannerSpec::NoOption(const std::string& key) const {
  for (const auto& r : retired_options) {
    if (r.first == key) return "planner '" + name + "': option '" + key + "': " + r.second;
  }
  std::string accepted;
  for (const auto& k : option_keys) accepted += (accepted.empty() ? "" : ", ") + k;
  return "planner '" + name + "' has no option '" + key + "' (accepted: " + accepted + ")";
}

bool Registry::Add(PlannerSpec spec) {
  if (spec.name.empty() || Find(spec.name) != nullptr || !spec.factory) return false;
  specs_.push_back(std::move(spec));
  return true;
}

const PlannerSpec* Registry::Find(const std::string& name) const {
  for (const auto& s : specs_) {
    if (s.name == name) return &s;
  }
  return nullptr;
}

std::unique_ptr<Planner> Registry::Create(const std::string& name, const Options& options,
                                          std::string* error) const {
  const PlannerSpec* spec = Find(name);
  if (spec == nullptr) {
    std::string known;
    for (const auto& n : Names()) known += (known.empty() ? "" : ", ") + n;
    if (error) *error = "unknown planner '" + name + "' (known: " + known + ")";
    return nullptr;
  }
  const auto unknown = options.UnknownKeys(spec->option_keys);
  if (!unknown.empty()) {
    std::string key = unknown.front();
    for (const auto& r : spec->retired_options) {  // a renamed key first: its message names the new one
      if (options.Has(r.first)) key = r.first;
    }
    if (error) *error = spec->NoOption(key);
    return nullptr;
  }
  // The documented maximum of the poses-per-plan option that the path planners share (core/limits.h).
  const auto n_poses = options.values().find("n_poses");
  if (n_poses != options.values().end()) {
    long long n = 0;
    std::string problem;  // a value that is not an integer is the planner's own message
    if (ParseDecimalInteger(n_poses->second, LLONG_MIN, LLONG_MAX, &n, &problem) && n > kMaxPlanPoses) {
      if (error) {
        *error = "planner '" + name + "': option 'n_poses' must be <= " + std::to_string(kMaxPlanPoses) +
                 " (poses per plan), got " + n_poses->second;
      }
      return nullptr;
    }
  }
  std::string why;
  auto p = spec->factory(options, &why);
  if (!p && error) *error = "planner '" + name + "': " + why;
  return p;
}

Options Registry::AcceptedOptions(const std::string& name, const Options& options) const {
  const PlannerSpec* spec = Find(name);
  if (spec == nullptr) return options;
  Options kept;
  for (const auto& kv : options.values()) {
    if (std::find(spec->option_keys.begin(), spec->option_keys.end(), kv.first) != spec->option_keys.end()) {
      kept.Set(kv.first, kv.second);
    }
  }
  return kept;
}

std::vector<std::string> Registry::Names() const {
  std::vector<std::string> n;
  for (const auto& s : specs_) n.push_back(s.name);
  std::sort(n.begin(), n.end());
  return n;
}

}  // namespace vsplan
