// libFuzzer target: the scenario loader (core/scenario.cc, LoadScenarioFromString) on arbitrary YAML text.
// Properties: no crash, no sanitizer finding; a rejected input gets a one-line message; an accepted one is
// valid (Scenario::IsValid).
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "core/scenario.h"
#include "fuzz_common.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  vsplan::Scenario sc;
  std::string error;
  if (!vsplan::LoadScenarioFromString(text, "fuzz.yaml", {}, &sc, &error)) {
    vsplan::fuzz::CheckOneLineMessage("LoadScenarioFromString", error);
    return 0;
  }
  std::string why;
  if (!sc.IsValid(&why)) {
    std::fprintf(stderr, "fuzz: an accepted scenario is not valid: %s\n", why.c_str());
    std::abort();
  }
  return 0;
}
