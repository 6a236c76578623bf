#include "core/plugin.h"

#include <dlfcn.h>
#include <unistd.h>

#include <climits>
#include <cstdlib>
#include <map>
#include <memory>
#include <mutex>

// Set by CMakeLists.txt for this file only; the defaults keep the file compilable on its own.
#ifndef VSPLAN_MODULE_RELDIR
#define VSPLAN_MODULE_RELDIR "../lib/vsplan"
#endif
#ifndef VSPLAN_BUILD_MODULE_DIR
#define VSPLAN_BUILD_MODULE_DIR ""
#endif

namespace vsplan {

namespace {

void AttachLog(void* handle) {
  if (void* sym = ::dlsym(handle, kLogEntryPoint)) {
    const LogHost host = ThisLogHost();
    reinterpret_cast<LogEntry>(sym)(&host);
  }
}

bool FileExists(const std::string& path) { return ::access(path.c_str(), F_OK) == 0; }

// One entry per module name, for the life of the process (never freed: the module's code stays mapped and the
// planners it made may still be alive while static objects are destroyed at exit).
struct LoadedModule {
  void* handle = nullptr;
  std::string error;                   // why it could not be loaded (handle null)
  std::unique_ptr<Registry> registry;  // its planners (planner modules), built on first ModuleRegistry()
  std::string registry_error;
};

std::mutex& ModuleMutex() {
  static std::mutex* m = new std::mutex;
  return *m;
}

std::map<std::string, LoadedModule>& Modules() {
  static auto* modules = new std::map<std::string, LoadedModule>;
  return *modules;
}

LoadedModule& LoadLocked(const std::string& module) {
  auto it = Modules().find(module);
  if (it != Modules().end()) return it->second;
  LoadedModule& m = Modules()[module];
  const std::string file = ModuleFileName(module);
  std::string path, searched;
  for (const std::string& dir : ModuleSearchPath()) {
    if (FileExists(dir + "/" + file)) {
      path = dir + "/" + file;
      break;
    }
    searched += (searched.empty() ? "" : ", ") + dir;
  }
  if (path.empty()) {
    m.error = "module " + file + " not found (searched " + searched +
              "; build vsplan with its modules, install it, or set VSPLAN_MODULE_DIR)";
    return m;
  }
  m.handle = ::dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (m.handle == nullptr) {
    const char* why = ::dlerror();
    m.error = path + ": cannot load module: " + (why ? why : "unknown error");
    return m;
  }
  AttachLog(m.handle);
  return m;
}

}  // namespace

bool LoadPlugin(const std::string& given, Registry* registry, std::string* error) {
  if (given.empty()) {
    if (error) *error = "--plugin: an empty path";
    return false;
  }
  // A name without a slash is the file in the current folder, as a user expects: dlopen would search the
  // library path for it (`--plugin libm.so.6` loading the system's libm).
  const std::string path = given.find('/') == std::string::npos ? "./" + given : given;
  void* handle = ::dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (handle == nullptr) {
    const char* why = ::dlerror();
    if (error) *error = path + ": cannot load plugin: " + (why ? why : "unknown error");
    return false;
  }
  ::dlerror();
  void* sym = ::dlsym(handle, kPluginEntryPoint);
  if (sym == nullptr) {
    if (error) *error = path + ": not a vsplan plugin (no " + kPluginEntryPoint + " entry point)";
    ::dlclose(handle);
    return false;
  }
  AttachLog(handle);
  const size_t before = registry->Names().size();
  PluginEntry entry = reinterpret_cast<PluginEntry>(sym);
  const int rc = entry(registry, kPluginAbiVersion);
  if (rc != 0) {
    if (error) *error = path + ": the plugin refused to register (code " + std::to_string(rc) + ")";
    return false;
  }
  if (registry->Names().size() == before) {
    if (error) *error = path + ": the plugin registered no planner (a name already taken?)";
    return false;
  }
  return true;
}

std::string ModuleFileName(const std::string& module) { return "libvsplan_" + module + ".so"; }

std::vector<std::string> ModuleSearchPath() {
  const char* env = std::getenv("VSPLAN_MODULE_DIR");
  if (env != nullptr && *env != '\0') return {env};
  std::vector<std::string> dirs;
  char exe[PATH_MAX];
  const ssize_t n = ::readlink("/proc/self/exe", exe, sizeof(exe) - 1);
  if (n > 0) {
    const std::string path(exe, static_cast<size_t>(n));
    const size_t slash = path.rfind('/');
    if (slash != std::string::npos) dirs.push_back(path.substr(0, slash) + "/" + VSPLAN_MODULE_RELDIR);
  }
  if (*VSPLAN_BUILD_MODULE_DIR != '\0') dirs.push_back(VSPLAN_BUILD_MODULE_DIR);
  return dirs;
}

void* LoadModule(const std::string& module, std::string* error) {
  std::lock_guard<std::mutex> lock(ModuleMutex());
  LoadedModule& m = LoadLocked(module);
  if (m.handle == nullptr && error) *error = m.error;
  return m.handle;
}

const Registry* ModuleRegistry(const std::string& module, std::string* error) {
  std::lock_guard<std::mutex> lock(ModuleMutex());
  LoadedModule& m = LoadLocked(module);
  if (m.handle == nullptr) {
    if (error) *error = m.error;
    return nullptr;
  }
  if (!m.registry && m.registry_error.empty()) {
    const std::string file = ModuleFileName(module);
    void* sym = ::dlsym(m.handle, kPluginEntryPoint);
    auto registry = std::make_unique<Registry>();
    if (sym == nullptr) {
      m.registry_error = file + ": not a planner module (no " + kPluginEntryPoint + " entry point)";
    } else if (const int rc = reinterpret_cast<PluginEntry>(sym)(registry.get(), kPluginAbiVersion); rc != 0) {
      m.registry_error = file + ": the module refused to register (code " + std::to_string(rc) +
                         "; built from another version of vsplan?)";
    } else {
      m.registry = std::move(registry);
    }
  }
  if (!m.registry && error) *error = m.registry_error;
  return m.registry.get();
}

void* ModuleSymbol(const std::string& module, const char* symbol, std::string* error) {
  void* handle = LoadModule(module, error);
  if (handle == nullptr) return nullptr;
  void* sym = ::dlsym(handle, symbol);
  if (sym == nullptr && error) *error = ModuleFileName(module) + ": no entry point " + symbol;
  return sym;
}

PlannerFactory ModuleFactory(const std::string& module, const std::string& name) {
  return [module, name](const Options& options, std::string* error) -> std::unique_ptr<Planner> {
    std::string why;
    const Registry* registry = ModuleRegistry(module, &why);
    const PlannerSpec* spec = registry ? registry->Find(name) : nullptr;
    if (spec == nullptr) {
      if (error) *error = registry ? ModuleFileName(module) + " has no planner '" + name + "'" : why;
      return nullptr;
    }
    return spec->factory(options, error);
  };
}

}  // namespace vsplan
