// The only place that knows every built-in planner family. What each planner promises is declared where its
// family registers it (the PlannerCapabilities of its PlannerSpec), not here.
//
// potential_field, straight_line and the classic controllers are code of this binary. The OMPL and NLopt
// families are modules (core/plugin.h, issue 13): their specs are declared here from their option tables
// (planners/ompl/ompl_options.h, planners/nlopt/nlopt_planners.h, which include neither library), and each
// factory loads the module, libvsplan_ompl.so or libvsplan_nlopt.so, on its first call.
#include "core/planner.h"
#include "core/plugin.h"
#include "planners/classic/classic.h"
#include "planners/nlopt/nlopt_planners.h"
#include "planners/ompl/ompl_options.h"
#include "planners/potential_field/potential_field.h"

namespace vsplan {

Registry MakeBuiltinRegistry() {
  Registry r;
  RegisterPotentialField(&r);
  RegisterClassic(&r);
  ompl_family::AddSpecs(&r, [](ompl_family::Algorithm a) { return ModuleFactory("ompl", ompl_family::AlgorithmName(a)); });
  AddNloptSpecs(&r, [](NloptAlgorithm a) { return ModuleFactory("nlopt", NloptAlgorithmName(a)); });
  return r;
}

const Registry& BuiltinRegistry() {
  static const Registry registry = MakeBuiltinRegistry();
  return registry;
}

}  // namespace vsplan
