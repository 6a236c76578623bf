// The benchmark in OMPL's log format (ompl/tools/benchmark/Benchmark.cpp, saveResultsToStream), which
// ompl_benchmark_statistics loads into the SQLite database that Planner Arena reads (docs/bench.md, "ompl_*.log").
#pragma once

#include <string>
#include <vector>

#include "bench/provenance.h"
#include "bench/runs_table.h"

namespace vsplan {

// The file name of a scenario group's log: "ompl_GROUP.log" (GROUP with anything but [A-Za-z0-9_.-] as '_').
std::string OmplLogName(const std::string& group);

// One experiment per scenario group, DIR/ompl_GROUP.log: the suite, the group and the vsplan revision as
// experiment properties; one planner per planner configuration with its options as settings; per run the
// status, the variant and the repetition as properties, then every metric.
bool WriteOmplLogs(const std::string& dir, const ManifestInfo& info, const Runs& runs, std::string* error);

}  // namespace vsplan
