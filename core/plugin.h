// Planner plugins: a shared library built against the installed toolkit registers its planners through one
// C entry point (docs/writing_a_planner.md).
//
//   extern "C" int vsplan_register_planners(vsplan::Registry* registry, int abi_version);
//
// It returns 0 on success (non-zero: the plugin refused, e.g. an ABI it does not know). `abi_version` is
// kPluginAbiVersion of the host; a plugin built against another version should refuse.
#pragma once

#include <string>

#include "core/planner.h"

namespace vsplan {

// 2: PlannerCapabilities gained unknown_target; RobotModel caches its DH trigonometry (another size).
constexpr int kPluginAbiVersion = 2;
constexpr const char* kPluginEntryPoint = "vsplan_register_planners";

using PluginEntry = int (*)(Registry*, int);

// dlopen()s `path` and calls its entry point on `registry`. False with *error naming the file and the problem
// (not found, no entry point, refused, a planner name already taken). The library stays loaded.
bool LoadPlugin(const std::string& path, Registry* registry, std::string* error);

}  // namespace vsplan

#define VSPLAN_PLUGIN_EXPORT extern "C" __attribute__((visibility("default")))
