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
  vsplan::fuzz::LoadAndCheck(text, "fuzz.yaml", {}, "LoadScenarioFromString");
  return 0;
}
