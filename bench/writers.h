// Output files of one run: trajectory.csv, plan.csv, summary.json (docs/outputs.md).
#pragma once

#include <functional>
#include <string>

#include "pipeline/run.h"

namespace vsplan {

bool WriteTrajectoryCsv(const RunOutput& run, const RobotModel* robot, const std::string& path, std::string* error);
bool WritePlanCsv(const RunOutput& run, const RobotModel* robot, const std::string& path, std::string* error);
bool WriteSummaryJson(const RunSummary& summary, const std::string& path, std::string* error);
std::string JsonEscape(const std::string& s);

// Writes into a fresh sibling folder and renames it onto `dir` only when everything was written, so that
// `dir` is never left half-written. `write` fills the folder it is given.
bool WriteFolderAtomically(const std::string& dir, const std::function<bool(const std::string&, std::string*)>& write,
                           std::string* error);

}  // namespace vsplan
