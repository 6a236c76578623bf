// The classical, unplanned controllers, registered like planners so that they are compared like planners:
// `ibvs_classic` (constant reference s*, Lhat at the current, desired or mean features) and `pbvs`.
#pragma once

#include "core/planner.h"

namespace vsplan {

void RegisterClassic(Registry* registry);

}  // namespace vsplan
