// runs.csv read back whole, compactly, for the derived files (bench/tables.cc, bench/ompl_log.cc): labels as
// indices into tables of distinct values, metrics as doubles (NaN: an empty cell).
#pragma once

#include <string>
#include <vector>

#include "core/status.h"

namespace vsplan {

struct Runs {
  std::vector<std::string> metric_names;  // the metric columns: MetricSpecs() minus the statuses
  // Distinct values in order of appearance. configs: "planner" or "planner[options]"; instances: a problem
  // (scenario, variant, repetition), the same across planner configurations.
  std::vector<std::string> groups, variants, configs, instances;
  std::vector<std::string> config_planner, config_options;
  struct Row {
    int group, variant, config, instance;
    long index, repetition;
    unsigned long long seed;  // the case seed
    Status status, plan_status;
    bool plan_ok;  // plan_check is ok or none (nothing to check)
    std::string scenario;
    std::vector<double> m;
  };
  std::vector<Row> rows;
};

// Reads PATH (a runs.csv of this version). False with *error naming the file and the row otherwise.
bool ReadRuns(const std::string& path, Runs* runs, std::string* error);

}  // namespace vsplan
