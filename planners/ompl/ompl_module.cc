// The entry points of the module libvsplan_ompl.so (core/plugin.h, issue 13): the host's registry declares
// the family's planners and loads this module on the first Create() of one of them.
#include "core/log.h"
#include "core/plugin.h"
#include "planners/ompl/ompl_planners.h"

VSPLAN_PLUGIN_EXPORT int vsplan_register_planners(vsplan::Registry* registry, int abi_version) {
  if (abi_version != vsplan::kPluginAbiVersion) return 1;
  vsplan::RegisterOmpl(registry);
  return 0;
}

VSPLAN_PLUGIN_EXPORT void vsplan_attach_log(const vsplan::LogHost* host) { vsplan::ForwardLogTo(*host); }
