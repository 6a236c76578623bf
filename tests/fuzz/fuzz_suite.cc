// libFuzzer target: the suite loader (bench/suite.cc, LoadSuiteFromString) on arbitrary YAML text, named as
// if it were in bench/suites/ so that relative `file:` entries reach the shipped scenarios. A suite that loads
// and has few cases also has every case expanded and validated (ValidateSuiteCases, CaseId).
// Properties: no crash, no sanitizer finding; a rejected input gets a one-line message.
#include <cstddef>
#include <cstdint>
#include <string>

#include "bench/suite.h"
#include "core/planner.h"
#include "fuzz_common.h"

namespace {
// Beyond this many cases a loaded suite is not validated: each case loads a scenario and builds a planner.
constexpr long kMaxValidatedCases = 16;
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  const std::string path = std::string(VSPLAN_SOURCE_DIR) + "/bench/suites/fuzz.yaml";
  const vsplan::Registry& registry = vsplan::BuiltinRegistry();
  vsplan::Suite suite;
  std::string error;
  if (!vsplan::LoadSuiteFromString(text, path, registry, &suite, &error)) {
    vsplan::fuzz::CheckOneLineMessage("LoadSuiteFromString", error);
    return 0;
  }
  const long n = vsplan::CaseCount(suite);
  if (n < 1 || n > kMaxValidatedCases) return 0;
  for (long i = 0; i < n; ++i) (void)vsplan::CaseId(suite, vsplan::CaseAt(suite, i));
  if (!vsplan::ValidateSuiteCases(&suite, registry, &error)) {
    vsplan::fuzz::CheckOneLineMessage("ValidateSuiteCases", error);
  }
  return 0;
}
