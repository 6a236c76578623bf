// The files a benchmark derives from its runs.csv (docs/bench.md): summary.csv, table.md, table.tex,
// manifest.json and ompl.log, plus the CSV helpers the runner shares.
#pragma once

#include <cstdint>
#include <cstdio>
#include <ctime>
#include <string>
#include <vector>

namespace vsplan {

// A CSV cell, quoted (RFC 4180) when it holds a comma, a double quote, CR or LF.
std::string CsvCell(const std::string& s);
// Splits one CSV line (without its newline); false on an unterminated quote.
bool CsvSplit(const std::string& line, std::vector<std::string>* cells);

// runs.csv columns: case_id, suite, scenario, planner, options, variant, seed, every RunSummary::Columns()
// name in order, then message.
std::vector<std::string> RunsHeader();
constexpr int kRunsFixedColumns = 7;  // case_id .. seed
// The columns whose values depend on the machine and its load (plan_time_ms, sim_time_ms, anything *wall*):
// the only ones allowed to differ between two runs of the same cases.
bool IsTimingColumn(const std::string& name);

// What manifest.json says besides what it finds out itself (git revision, compiler, host).
struct ManifestInfo {
  std::string suite_name;
  std::string suite_file;       // absolute path of the suite file
  std::string suite_text;       // the suite file itself
  std::string seeds_json;       // one-line JSON object describing the seeds (built by the runner)
  long cases_total = 0;         // cases in the whole suite (every shard)
  std::string cases_hash;       // fingerprint of the expanded cases (bench/runner.cc CasesFingerprint)
  double plan_time_limit_s = 0; // max planner.max_time_s over the cases (ompl.log "seconds per run")
  std::uint64_t ompl_seed = 0;  // ompl.log "random seed"
  std::string shard = "1/1";    // "I/N", or "merged"
  std::vector<std::string> merged_from;  // shard folders (merge only)
  bool partial = false;         // merged with --allow-partial and fewer rows than cases_total
  int jobs = 0;                 // worker threads of this invocation (0: merge)
  std::time_t started = 0;      // this invocation
  double wall_time_s = 0.0;     // this invocation
};

// Reads DIR/runs.csv (already sorted by case id) back, one group at a time, and writes DIR/summary.csv,
// DIR/table.md, DIR/table.tex, DIR/ompl.log and DIR/manifest.json, each through a temporary file and a
// rename. Returns false with *error naming the file on a failure.
bool WriteDerivedFiles(const std::string& dir, const ManifestInfo& info, std::string* error);

// A file written under a temporary name (`path.tmp-PID`) and renamed onto `path` by Commit (after fflush and
// fsync, then an fsync of the folder), so that `path` holds the previous contents or the new ones, never a
// part. Without Commit the temporary file is removed.
class AtomicFile {
 public:
  explicit AtomicFile(const std::string& path);
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;
  bool is_open() const { return f_ != nullptr; }
  std::FILE* file() { return f_; }
  void Write(const std::string& s);
  bool Commit(std::string* error);

 private:
  std::string path_, tmp_;
  std::FILE* f_ = nullptr;
  bool failed_ = false;
};

// fsync of a folder (after a rename or a create in it); best effort.
void SyncFolder(const std::string& dir);

// Writes `text` to `path` through `path.tmp-PID`, fsync and rename.
bool WriteFileAtomically(const std::string& path, const std::string& text, std::string* error);

// The value of a top-level key of a manifest.json, as its JSON text (strings keep their quotes); false if
// absent or if the text is not a JSON object.
bool ManifestValue(const std::string& manifest_text, const std::string& key, std::string* json);
// The string a JSON string literal stands for ("\"a\\\"b\"" -> a"b); anything else is returned as it is.
std::string JsonUnquote(const std::string& json);

}  // namespace vsplan
