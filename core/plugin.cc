#include "core/plugin.h"

#include <dlfcn.h>

namespace vsplan {

bool LoadPlugin(const std::string& path, Registry* registry, std::string* error) {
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

}  // namespace vsplan
