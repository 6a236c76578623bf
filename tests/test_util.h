// Shared helpers for the tests: load a shipped scenario and build its planning problem.
#pragma once

#include <time.h>

#include <ostream>
#include <string>

#include <gtest/gtest.h>

#include "pipeline/run.h"
#include "core/scenario.h"
#include "core/status.h"

namespace vsplan {
namespace testing_util {

// CPU time of the calling thread (s): what a planner spends, whatever else the machine runs meanwhile. Tests
// bound this, never the wall clock (a loaded 2-core machine stretches wall time arbitrarily).
inline double ThreadCpuS() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

inline std::string SourcePath(const std::string& rel) { return std::string(VSPLAN_SOURCE_DIR) + "/" + rel; }

inline Scenario LoadPaperScenario(const std::string& name, const std::vector<std::string>& sets = {}) {
  Scenario sc;
  std::string error;
  const bool ok = LoadScenario(SourcePath("bench/scenarios/paper/" + name + ".yaml"), sets, &sc, &error);
  EXPECT_TRUE(ok) << error;
  return sc;
}

}  // namespace testing_util

// GoogleTest prints a Status by its name in a failure ("timeout"), not as "4-byte object <...>".
inline void PrintTo(Status s, std::ostream* os) { *os << ToString(s); }

}  // namespace vsplan
