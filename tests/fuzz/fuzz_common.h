// Shared by the libFuzzer targets of tests/fuzz/ (docs/testing.md, "Fuzzing"): the properties every loader
// keeps on any input, checked after the sanitizers (ASan, UBSan) have had their say.
#pragma once

#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "core/scenario.h"

namespace vsplan {
namespace fuzz {

// A failed load says why, and in one line (docs/cli.md): an empty message is a finding, and so is a message
// holding a newline, a carriage return or another control character (issue 10, "One line always"; the
// loaders escape what they quote through OneLineMessage). VSPLAN_FUZZ_ONE_LINE=0 turns the second check off.
inline void CheckOneLineMessage(const std::string& what, const std::string& message) {
  static const bool one_line = [] {
    const char* v = std::getenv("VSPLAN_FUZZ_ONE_LINE");
    return v == nullptr || std::string(v) != "0";
  }();
  if (message.empty()) {
    std::fprintf(stderr, "fuzz: %s failed without a message\n", what.c_str());
    std::abort();
  }
  if (!one_line) return;
  for (const char c : message) {
    const unsigned char u = static_cast<unsigned char>(c);
    if (u < 0x20 || u == 0x7f) {
      std::fprintf(stderr, "fuzz: %s: the message is not one line (control character 0x%02x): %s\n",
                   what.c_str(), u, message.c_str());
      std::abort();
    }
  }
}

// Loads a scenario text with overrides: a rejection must come with a one-line message; an accepted scenario
// must be valid (Scenario::IsValid). Aborts (a finding) otherwise.
inline void LoadAndCheck(const std::string& text, const std::string& source, const std::vector<std::string>& overrides,
                         const std::string& what) {
  Scenario sc;
  std::string error;
  if (!LoadScenarioFromString(text, source, overrides, &sc, &error)) {
    CheckOneLineMessage(what, error);
    return;
  }
  std::string why;
  if (!sc.IsValid(&why)) {
    std::fprintf(stderr, "fuzz: an accepted scenario is not valid: %s\n", why.c_str());
    std::abort();
  }
}

}  // namespace fuzz
}  // namespace vsplan
