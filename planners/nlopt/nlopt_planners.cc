#include "planners/nlopt/nlopt_planners.h"

namespace vsplan {

void RegisterNlopt(Registry*) {}

}  // namespace vsplan
