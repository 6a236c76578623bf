#include "core/planner.h"

#include <algorithm>
#include <sstream>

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

std::string PlanResult::BriefReport() const {
  std::ostringstream os;
  os << ToString(status) << ": " << poses_Y.size() << " poses, " << iterations << " iterations, " << escapes
     << " escapes, " << plan_time_ms << " ms";
  if (!message.empty()) os << " (" << message << ")";
  return os.str();
}

bool Registry::Add(PlannerSpec spec) {
  if (spec.name.empty() || Find(spec.name) != nullptr || !spec.factory) return false;
  specs_.push_back(std::move(spec));
  return true;
}

bool Registry::SetCapabilities(const std::string& name, const PlannerCapabilities& caps) {
  for (auto& s : specs_) {
    if (s.name == name) {
      s.capabilities = caps;
      return true;
    }
  }
  return false;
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
    std::string accepted;
    for (const auto& k : spec->option_keys) accepted += (accepted.empty() ? "" : ", ") + k;
    if (error) *error = "planner '" + name + "' has no option '" + unknown.front() + "' (accepted: " + accepted + ")";
    return nullptr;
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
