// Planner plugins: a shared library built against the installed toolkit registers its planners through one
// C entry point (docs/writing_a_planner.md).
//
//   extern "C" int vsplan_register_planners(vsplan::Registry* registry, int abi_version);
//
// It returns 0 on success (non-zero: the plugin refused, e.g. an ABI it does not know). `abi_version` is
// kPluginAbiVersion of the host; a plugin built against another version should refuse.
#pragma once

#include <string>
#include <vector>

#include "core/log.h"
#include "core/planner.h"

namespace vsplan {

// 2: PlannerCapabilities gained unknown_target; RobotModel caches its DH trigonometry (another size).
// 3: PlanResult's image_px and depths are Rows (core/rows.h), flat rows instead of vectors of ImageVec/PointVec.
constexpr int kPluginAbiVersion = 3;
constexpr const char* kPluginEntryPoint = "vsplan_register_planners";

using PluginEntry = int (*)(Registry*, int);
// Optional second entry point of a plugin or module: it receives the host's log functions (core/log.h), so that
// what its own copy of core logs goes where the host's messages go. LoadPlugin and LoadModule call it if present.
constexpr const char* kLogEntryPoint = "vsplan_attach_log";
using LogEntry = void (*)(const LogHost*);

// dlopen()s `path` and calls its entry point on `registry`. `path` is a file: a name without a slash is the
// file in the current folder (`p.so` is `./p.so`), never a library found on the search path. False with
// *error naming the file and the problem (not found, no entry point, refused, a planner name already taken).
// The library stays loaded.
bool LoadPlugin(const std::string& path, Registry* registry, std::string* error);

// Built-in modules (issue 13). The heavy planner families (OMPL, NLopt) and the estimators (OpenCV, Ceres) are
// shared libraries of their own, libvsplan_<module>.so, dlopen()ed on first use: a process that does not use
// them does not pay for loading and relocating those libraries (docs/performance.md). The host's registry
// declares their planners statically (names, options, capabilities: planners/register_all.cc), so that
// `vsplan list planners` loads nothing. A module is searched, in order:
//   - in $VSPLAN_MODULE_DIR alone, if that variable is set and not empty;
//   - in <folder of the executable>/<VSPLAN_MODULE_RELDIR> (../lib/vsplan: an install, cmake --install);
//   - in the build tree's folder (VSPLAN_BUILD_MODULE_DIR, <build>/lib/vsplan, baked in at configure time).
std::string ModuleFileName(const std::string& module);  // "libvsplan_" + module + ".so"
std::vector<std::string> ModuleSearchPath();             // the folders above, in order
// dlopen()s the module once per process (thread-safe; the library stays loaded) and hands it the log functions.
// nullptr with *error naming the file (or every folder searched) and the loader's message; a failure is kept, so
// every later call reports the same error.
void* LoadModule(const std::string& module, std::string* error);
// The planners a planner module registers through its vsplan_register_planners, into a registry of its own,
// built on first use. nullptr with *error as LoadModule's.
const Registry* ModuleRegistry(const std::string& module, std::string* error);
// The address of `symbol` in the module, loading it first; nullptr with *error naming the file.
void* ModuleSymbol(const std::string& module, const char* symbol, std::string* error);
// A factory for the host's registry: on its first call it loads `module`, then forwards to the module's
// factory of planner `name`. A missing module, or one without `name`, is an error naming the file.
PlannerFactory ModuleFactory(const std::string& module, const std::string& name);

}  // namespace vsplan

#define VSPLAN_PLUGIN_EXPORT extern "C" __attribute__((visibility("default")))
