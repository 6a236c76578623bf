// runs.csv read back whole, compactly, for the derived files (bench/tables.cc, bench/ompl_log.cc): labels as
// indices into tables of distinct values, metrics as doubles (NaN: an empty cell) in one flat array.
#pragma once

#include <string>
#include <vector>

#include "core/status.h"

namespace vsplan {

struct Runs {
  Runs() = default;
  Runs(const Runs&) = delete;  // the rows point into `values`
  Runs& operator=(const Runs&) = delete;
  std::vector<std::string> metric_names;  // the metric columns: MetricSpecs() minus the statuses
  // Distinct values in order of appearance. configs: "planner" or "planner[options]".
  std::vector<std::string> groups, variants, configs;
  std::vector<std::string> config_planner, config_options;
  // Problem instances (scenario, variant, repetition: the same across planner configurations), numbered in
  // order of appearance; only their number is kept.
  long n_instances = 0;
  // One row is a few ints and a pointer (no string, no vector of its own), its metrics a row of `values`:
  // about 8 x (metrics + 6) bytes per run, so that the derived files of a large suite take little memory.
  struct Row {
    int group, variant, config, instance;
    long index, repetition;
    unsigned long long seed;  // the case seed
    Status status, plan_status;
    bool plan_ok;  // plan_check is ok or none (nothing to check)
    const double* m;  // metric_names.size() values (NaN: an empty cell), in `values`
  };
  std::vector<Row> rows;
  std::vector<double> values;  // rows.size() x metric_names.size(), row by row
};

// Reads PATH (a runs.csv of this version). False with *error naming the file and the row otherwise.
bool ReadRuns(const std::string& path, Runs* runs, std::string* error);

}  // namespace vsplan
