// The only place that knows every built-in planner family.
#include "core/planner.h"
#include "planners/classic/classic.h"
#include "planners/nlopt/nlopt_planners.h"
#include "planners/ompl/ompl_planners.h"
#include "planners/potential_field/potential_field.h"

namespace vsplan {

Registry* MutableBuiltinRegistry() {
  static Registry* registry = [] {
    auto* r = new Registry;
    RegisterPotentialField(r);
    RegisterClassic(r);
    RegisterOmpl(r);
    RegisterNlopt(r);
    // What each built-in planner promises (checked by tests/conformance_test.cc).
    PlannerCapabilities unconstrained;
    unconstrained.keeps_visibility = false;
    unconstrained.keeps_joint_limits = false;
    r->SetCapabilities("straight_line", unconstrained);
    r->SetCapabilities("image_line", unconstrained);
    PlannerCapabilities unplanned = unconstrained;
    unplanned.plans_path = false;
    r->SetCapabilities("ibvs_classic", unplanned);
    PlannerCapabilities needs_model = unplanned;
    needs_model.unknown_target = false;
    r->SetCapabilities("pbvs", needs_model);
    PlannerCapabilities anytime;
    anytime.deterministic = false;
    for (const char* n : {"ompl_rrtstar", "ompl_prmstar", "ompl_bitstar"}) r->SetCapabilities(n, anytime);
    return r;
  }();
  return registry;
}

const Registry& BuiltinRegistry() { return *MutableBuiltinRegistry(); }

}  // namespace vsplan
