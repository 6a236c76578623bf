// Output files of one run: trajectory.csv, plan.csv, summary.json (their columns: docs/outputs.md; the metrics:
// docs/metrics.md).
#pragma once

#include <functional>
#include <string>

#include "bench/output_dir.h"
#include "pipeline/run.h"

namespace vsplan {

bool WriteTrajectoryCsv(const RunOutput& run, const RobotModel* robot, const std::string& path, std::string* error);
bool WritePlanCsv(const RunOutput& run, const RobotModel* robot, const std::string& path, std::string* error);
bool WriteSummaryJson(const RunSummary& summary, const std::string& path, std::string* error);
// camera.csv: the true and the estimated camera (image size and intrinsics), for figures drawn from CSV only.
bool WriteCameraCsv(const Scenario& scenario, const std::string& path, std::string* error);

// Writes into a fresh sibling folder (with the marker of `kind`) and renames it onto `dir` only when everything
// was written, so that `dir` is never left half-written. `write` fills the folder it is given. An existing `dir`
// is replaced only when CheckOutputTarget allows it (bench/output_dir.h); otherwise nothing is written or moved,
// false is returned and *refused (when given) is set, so that the caller exits 2 rather than 3.
bool WriteFolderAtomically(const std::string& dir, OutputKind kind,
                           const std::function<bool(const std::string&, std::string*)>& write, std::string* error,
                           bool* refused = nullptr);
// The same, where the existing `dir` may be a folder of `replace_kind` (`bench merge --force` onto a bench
// folder); the new folder's marker is of `kind`.
bool WriteFolderAtomically(const std::string& dir, OutputKind kind,
                           const std::function<bool(const std::string&, std::string*)>& write, std::string* error,
                           bool* refused, OutputKind replace_kind);

}  // namespace vsplan
