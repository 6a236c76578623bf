// The files a benchmark derives from its runs.csv (docs/bench.md): summary.csv, table.md, table.tex,
// manifest.json and ompl.log, plus the CSV helpers the runner shares.
#pragma once

#include <string>

#include "bench/csv.h"
#include "bench/files.h"
#include "bench/provenance.h"

namespace vsplan {

// Reads DIR/runs.csv (already sorted by case id) back, one group at a time, and writes DIR/summary.csv,
// DIR/table.md, DIR/table.tex, DIR/ompl.log and DIR/manifest.json, each through a temporary file and a
// rename. Returns false with *error naming the file on a failure.
bool WriteDerivedFiles(const std::string& dir, const ManifestInfo& info, std::string* error);

}  // namespace vsplan
