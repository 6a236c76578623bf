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
    return r;
  }();
  return registry;
}

const Registry& BuiltinRegistry() { return *MutableBuiltinRegistry(); }

}  // namespace vsplan
