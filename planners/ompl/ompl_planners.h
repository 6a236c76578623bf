// OMPL sampling planners behind the common interface (issue 4): ompl_rrtconnect, ompl_rrtstar, ompl_prmstar,
// ompl_bitstar. OMPL headers stay inside planners/ompl/*.cc.
#pragma once

#include "core/planner.h"

namespace vsplan {

void RegisterOmpl(Registry* registry);

}  // namespace vsplan
