// The only place that knows every built-in planner family. What each planner promises is declared where its
// family registers it (the PlannerCapabilities of its PlannerSpec), not here.
#include "core/planner.h"
#include "planners/classic/classic.h"
#include "planners/nlopt/nlopt_planners.h"
#include "planners/ompl/ompl_planners.h"
#include "planners/potential_field/potential_field.h"

namespace vsplan {

Registry MakeBuiltinRegistry() {
  Registry r;
  RegisterPotentialField(&r);
  RegisterClassic(&r);
  RegisterOmpl(&r);
  RegisterNlopt(&r);
  return r;
}

const Registry& BuiltinRegistry() {
  static const Registry registry = MakeBuiltinRegistry();
  return registry;
}

}  // namespace vsplan
