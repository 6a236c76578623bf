// Where a result comes from (manifest.json, `vsplan --version`): the binary's revision and build, the libraries,
// the machine, the suite and its expanded cases.
#pragma once

#include <cstdint>
#include <ctime>
#include <string>
#include <vector>

namespace vsplan {

// What manifest.json says besides what it finds out itself (git revision, compiler, host).
struct ManifestInfo {
  std::string suite_name;
  std::string suite_file;       // absolute path of the suite file
  std::string suite_text;       // the suite file itself
  std::string seeds_json;       // one-line JSON object describing the seeds (built by the runner)
  long cases_total = 0;         // cases in the whole suite (every shard)
  std::string cases_hash;       // fingerprint of the expanded cases (bench/runner.cc CasesFingerprint)
  std::string cases_json;       // the fingerprint itself: every scenario file's hash, planner, variant, seed
  std::vector<std::pair<std::string, std::string>> plugins;  // (path, FNV-1a hash of the library file)
  double plan_time_limit_s = 0; // max planner.max_time_s over the cases (ompl.log "seconds per run")
  std::uint64_t ompl_seed = 0;  // ompl.log "random seed"
  std::string shard = "1/1";    // "I/N", or "merged"
  std::vector<std::string> merged_from;  // shard folders (merge only)
  bool partial = false;         // merged with --allow-partial and fewer rows than cases_total
  double budget_time_s = 0.0;   // the suite's `time_s` (0: none, each scenario's planner.max_time_s)
  long budget_iterations = 0;   // the suite's `max_iterations` (0: none)
  int jobs = 0;                 // worker threads of this invocation (0: merge)
  std::time_t started = 0;      // this invocation
  double wall_time_s = 0.0;     // this invocation
};

// `git describe --always --dirty` of the source tree at build time, compiled in ("unknown" outside git).
std::string GitDescribe();
// The project version (CMake's PROJECT_VERSION), e.g. "0.1.0".
const char* VersionNumber();
// The full commit hash at build time ("unknown" outside git).
std::string GitRevision();
// "vsplan 0.1.0 (DESCRIBE)" then one line per dependency and the compiler: `vsplan --version`.
std::string VersionText();
// The libraries' versions (Eigen, OMPL, NLopt, Ceres, OpenCV, yaml-cpp, CLI11, nlohmann-json) as a JSON object.
std::string LibrariesJson();
std::string Hostname();
std::string CpuModel();
// A time as text in UTC (strftime format).
std::string Utc(std::time_t t, const char* fmt);

// Writes DIR/manifest.json (`rows`: the rows of DIR/runs.csv) through a temporary file.
bool WriteManifest(const std::string& dir, const ManifestInfo& info, long rows, std::string* error);

// The value of a top-level key of a manifest.json, as its JSON text (strings keep their quotes); false if
// absent or if the text is not a JSON object.
bool ManifestValue(const std::string& manifest_text, const std::string& key, std::string* json);
// The string a JSON string literal stands for ("\"a\\\"b\"" -> a"b); anything else is returned as it is.
std::string JsonUnquote(const std::string& json);

}  // namespace vsplan
