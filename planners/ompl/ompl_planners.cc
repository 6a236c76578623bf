#include "planners/ompl/ompl_planners.h"

namespace vsplan {

void RegisterOmpl(Registry*) {}

}  // namespace vsplan
