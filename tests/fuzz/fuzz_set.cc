// libFuzzer target: the `--set key.path=value` parser (core/scenario.cc, ApplyOverride through
// LoadScenarioFromString). Each line of the input is one override, applied to the shipped
// bench/scenarios/paper/known_planar.yaml. Properties as in fuzz_scenario.cc.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "core/scenario.h"
#include "fuzz_common.h"

namespace {

const std::string& BaseScenario() {
  static const std::string text = [] {
    const std::string path = std::string(VSPLAN_SOURCE_DIR) + "/bench/scenarios/paper/known_planar.yaml";
    std::ifstream in(path, std::ios::binary);
    std::ostringstream ss;
    ss << in.rdbuf();
    if (!in.good() || ss.str().empty()) {
      std::fprintf(stderr, "fuzz_set: cannot read %s\n", path.c_str());
      std::abort();
    }
    return ss.str();
  }();
  return text;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::vector<std::string> overrides;
  std::string line;
  std::istringstream in(std::string(reinterpret_cast<const char*>(data), size));
  while (std::getline(in, line) && overrides.size() < 64) overrides.push_back(line);
  vsplan::fuzz::LoadAndCheck(BaseScenario(), "known_planar.yaml", overrides, "--set");
  return 0;
}
