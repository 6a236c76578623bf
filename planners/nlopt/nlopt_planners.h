// NLopt trajectory optimisation behind the common interface (issue 4): nlopt_slsqp, nlopt_cobyla, ...
// NLopt headers stay inside planners/nlopt/*.cc.
#pragma once

#include "core/planner.h"

namespace vsplan {

void RegisterNlopt(Registry* registry);

}  // namespace vsplan
