// OMPL's console messages routed into vsplan's log (core/log.h) at a mapped level, instead of OMPL's own
// stderr output (docs/cli.md, "Logging").
#pragma once

namespace vsplan {

// Installs the handler (once per process) and sets OMPL's own threshold to the log's current level, so that
// OMPL formats no message that would be dropped. The planners call it at the start of every solve.
void RouteOmplMessages();

}  // namespace vsplan
