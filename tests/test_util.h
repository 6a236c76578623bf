// Shared helpers for the tests: load a shipped scenario and build its planning problem.
#pragma once

#include <string>

#include <gtest/gtest.h>

#include "pipeline/run.h"
#include "core/scenario.h"

namespace vsplan {
namespace testing_util {

inline std::string SourcePath(const std::string& rel) { return std::string(VSPLAN_SOURCE_DIR) + "/" + rel; }

inline Scenario LoadPaperScenario(const std::string& name, const std::vector<std::string>& sets = {}) {
  Scenario sc;
  std::string error;
  const bool ok = LoadScenario(SourcePath("bench/scenarios/paper/" + name + ".yaml"), sets, &sc, &error);
  EXPECT_TRUE(ok) << error;
  return sc;
}

}  // namespace testing_util
}  // namespace vsplan
