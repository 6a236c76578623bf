#include "bench/runner.h"

#include <fcntl.h>
#include <malloc.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <mutex>
#include <set>
#include <sstream>
#include <thread>

#include "bench/cli.h"
#include "bench/suite.h"
#include "bench/tables.h"
#include "bench/writers.h"
#include "bench/output_dir.h"
#include "core/log.h"
#include "core/text.h"
#include "pipeline/run.h"

#include <nlohmann/json.hpp>

namespace vsplan {

namespace fs = std::filesystem;

namespace {

using Clock = std::chrono::steady_clock;

std::string HeaderLine() {
  std::string s;
  for (const auto& h : RunsHeader()) s += (s.empty() ? "" : ",") + CsvCell(h);
  return s + "\n";
}

std::string OneLine(std::string s) {
  for (char& c : s) {
    if (c == '\n' || c == '\r') c = ' ';
  }
  return s;
}

std::string FormatRow(const std::string& id, const Suite& suite, const BenchCase& c, const CaseSeeds& seeds,
                      const Scenario& sc, const RunSummary& sum) {
  const SuitePlanner& p = suite.planners[static_cast<size_t>(c.planner)];
  const SuiteVariant& v = suite.variants[static_cast<size_t>(c.variant)];
  std::string line = CsvCell(id) + "," + CsvCell(suite.name) + "," +
                     CsvCell(suite.scenarios[static_cast<size_t>(c.item)].label) + "," + CsvCell(sc.name) + "," +
                     CsvCell(p.name) + "," + CsvCell(p.options.ToString()) + "," + CsvCell(v.name) + "," +
                     std::to_string(c.repetition) + "," + std::to_string(seeds.case_seed) + "," +
                     std::to_string(sc.noise.seed);
  for (const auto& kv : sum.Columns()) line += "," + CsvCell(kv.second);
  line += "," + CsvCell(OneLine(sum.message));
  return line + "\n";
}

// One write(2) of the whole line on the O_APPEND descriptor: a process killed at any moment leaves whole rows
// and at most one partial last line. The fsync that makes the row durable follows (SyncFile).
bool WriteLine(int fd, const std::string& line, std::string* error) {
  ssize_t n;
  do {
    n = ::write(fd, line.data(), line.size());
  } while (n < 0 && errno == EINTR);
  if (n != static_cast<ssize_t>(line.size())) {
    *error = std::string("write failed: ") + (n < 0 ? std::strerror(errno) : "short write");
    return false;
  }
  return true;
}

bool SyncFile(int fd, std::string* error) {
  if (::fsync(fd) != 0) {
    *error = std::string("fsync failed: ") + std::strerror(errno);
    return false;
  }
  return true;
}

// Cuts a partial last line (a run killed in the middle of a write) off the file. Returns false on an I/O error.
bool TruncatePartialLine(const std::string& path, bool* truncated, std::string* error) {
  *truncated = false;
  const int fd = ::open(path.c_str(), O_RDWR);
  if (fd < 0) {
    *error = path + ": cannot open: " + std::strerror(errno);
    return false;
  }
  struct stat st;
  if (::fstat(fd, &st) != 0) {
    *error = path + ": cannot stat: " + std::strerror(errno);
    ::close(fd);
    return false;
  }
  off_t end = st.st_size, keep = 0;
  char buf[4096];
  while (end > 0) {
    const off_t from = std::max<off_t>(0, end - static_cast<off_t>(sizeof buf));
    const ssize_t n = ::pread(fd, buf, static_cast<size_t>(end - from), from);
    if (n <= 0) break;
    bool found = false;
    for (ssize_t i = n; i-- > 0;) {
      if (buf[i] == '\n') {
        keep = from + i + 1;
        found = true;
        break;
      }
    }
    if (found) break;
    end = from;
  }
  bool ok = true;
  if (keep < st.st_size) {
    ok = ::ftruncate(fd, keep) == 0 && ::fsync(fd) == 0;
    *truncated = true;
    if (!ok) *error = path + ": cannot truncate the partial last line: " + std::strerror(errno);
  }
  ::close(fd);
  return ok;
}

// A row of a runs.csv: where it is, for the sorted rewrite.
struct RowRef {
  long index;
  int source;
  std::streamoff offset;
  size_t length;  // with the newline
};

// Scans the rows of a runs.csv (complete lines only; a partial last line is skipped). Checks the header.
// *ids (when given) receives the case ids.
bool ScanRows(const std::string& path, int source, std::vector<RowRef>* rows, std::vector<std::string>* ids,
              std::string* error) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    *error = path + ": cannot read";
    return false;
  }
  std::string line;
  if (!std::getline(in, line) || line + "\n" != HeaderLine()) {
    if (in.eof() && line.empty()) return true;  // empty file
    *error = path + ": the header is not this version's runs.csv header";
    return false;
  }
  std::vector<std::string> cells;
  const size_t width = RunsHeader().size();
  long row = 0;
  std::streamoff next = static_cast<std::streamoff>(line.size()) + 1;  // counted, not asked (tellg: an lseek)
  for (;;) {
    const std::streamoff at = next;
    if (!std::getline(in, line)) break;
    if (in.eof()) break;  // no newline: a partial last line
    next += static_cast<std::streamoff>(line.size()) + 1;
    ++row;
    if (!CsvSplit(line, &cells) || cells.size() != width) {
      *error = path + ": row " + std::to_string(row) + ": expected " + std::to_string(width) + " cells";
      return false;
    }
    const long index = CaseIndexFromId(cells[0]);
    if (index < 0) {
      *error = path + ": row " + std::to_string(row) + ": case_id '" + cells[0] + "' does not start with its index";
      return false;
    }
    rows->push_back({index, source, at, line.size() + 1});
    if (ids != nullptr) ids->push_back(cells[0]);
  }
  return true;
}

std::string ReadRow(std::ifstream& in, const RowRef& r) {
  std::string s(r.length, '\0');
  in.clear();
  in.seekg(r.offset);
  in.read(&s[0], static_cast<std::streamsize>(r.length));
  return s;
}

// The same, seeking only when the row is not the next one (*at: where the stream is, -1 unknown): a seekg
// drops the stream's buffer (one lseek and one read per row), and the rows of a run are mostly in order.
std::string ReadRowAt(std::ifstream& in, std::streamoff* at, const RowRef& r) {
  if (*at != r.offset) return *at = r.offset + static_cast<std::streamoff>(r.length), ReadRow(in, r);
  std::string s(r.length, '\0');
  in.read(&s[0], static_cast<std::streamsize>(r.length));
  *at = in ? r.offset + static_cast<std::streamoff>(r.length) : -1;
  return s;
}

// Writes the header and the rows sorted by case index to `out_path` (atomically).
bool WriteSorted(const std::vector<std::string>& sources, std::vector<RowRef> rows, const std::string& out_path,
                 std::string* error) {
  std::sort(rows.begin(), rows.end(), [](const RowRef& a, const RowRef& b) { return a.index < b.index; });
  std::vector<std::ifstream> in;
  for (const auto& s : sources) in.emplace_back(s, std::ios::binary);
  AtomicFile f(out_path);
  f.Write(HeaderLine());
  std::vector<std::streamoff> at(sources.size(), -1);
  for (const RowRef& r : rows) {
    const size_t k = static_cast<size_t>(r.source);
    f.Write(ReadRowAt(in[k], &at[k], r));
  }
  return f.Commit(error);
}

std::string SeedsJson(const Suite& s) {
  std::ostringstream os;
  os << "{\"noise_seed_base\": " << (s.has_seed ? std::to_string(s.seed) : std::string("\"the scenario's noise.seed\""))
     << ", \"repetitions\": " << s.repetitions << ", \"families\": [";
  bool first = true;
  for (size_t i = 0; i < s.scenarios.size(); ++i) {
    if (!s.scenarios[i].is_family) continue;
    const FamilyConfig& f = s.scenarios[i].family;
    os << (first ? "" : ", ") << "{\"item\": " << i + 1 << ", \"family\": \"" << f.family << "\", \"seed\": " << f.seed
       << ", \"count\": " << f.count << "}";
    first = false;
  }
  os << "]}";
  return os.str();
}

std::uint64_t OmplSeed(const Suite& s) {
  if (s.has_seed) return s.seed;
  for (const auto& sc : s.scenarios) {
    if (sc.is_family) return sc.family.seed;
  }
  return 0;
}

std::string AbsolutePath(const std::string& p) {
  std::error_code ec;
  const fs::path a = fs::absolute(p, ec);
  return ec ? p : a.lexically_normal().string();
}

class Progress {
 public:
  Progress(std::ostream& err, long already, long total)
      : err_(err), tty_(::isatty(2) != 0), already_(already), total_(total), start_(Clock::now()),
        last_(start_) {}

  void Update(long finished, bool final) {
    if (!LogEnabled(LogLevel::kInfo)) return;  // progress is info (-q, --log-level warn: none)
    const auto now = Clock::now();
    const double since = std::chrono::duration<double>(now - last_).count();
    if (!final && since < (tty_ ? 0.2 : 2.0)) return;
    if (!final && !tty_ && finished == 0) return;
    last_ = now;
    const double elapsed = std::chrono::duration<double>(now - start_).count();
    const double rate = elapsed > 0 ? finished / elapsed : 0.0;
    const long done = already_ + finished, left = total_ - done;
    char eta[32];
    if (left <= 0) {
      std::snprintf(eta, sizeof eta, "0 s");
    } else if (rate > 0) {
      std::snprintf(eta, sizeof eta, "%.0f s", left / rate);
    } else {
      std::snprintf(eta, sizeof eta, "?");
    }
    char line[200];
    if (tty_) {
      const int width = 30;
      const int filled = total_ > 0 ? static_cast<int>(width * done / total_) : width;
      std::string bar(static_cast<size_t>(filled), '#');
      bar += std::string(static_cast<size_t>(width - filled), '-');
      std::snprintf(line, sizeof line, "\rbench [%s] %ld/%ld, %.1f cases/s, ETA %s   ", bar.c_str(), done, total_,
                    rate, eta);
      err_ << line << (final ? "\n" : "") << std::flush;
    } else {
      std::snprintf(line, sizeof line, "bench: %ld/%ld done, %.1f cases/s, ETA %s", done, total_, rate, eta);
      err_ << line << '\n' << std::flush;
    }
  }

 private:
  std::ostream& err_;
  bool tty_;
  long already_, total_;
  Clock::time_point start_, last_;
};

// FNV-1a, 64 bits, as 16 hex digits: the fingerprints of the expanded cases (stable across builds and hosts).
std::string Fnv1a(const std::string& s) {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : s) {
    h ^= c;
    h *= 1099511628211ull;
  }
  char buf[20];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

// What determines the expanded cases of a suite, component by component (docs/bench.md, "Resume"): every
// scenario's text (files) or configuration (families), every planner configuration, every variant's overrides,
// the repetitions and the seed (not the shard: the shards of one suite share it). `--resume` compares it with the one the folder was started with and
// names what changed; manifest.json records its hash.
nlohmann::ordered_json CasesFingerprint(const Suite& suite) {
  using Json = nlohmann::ordered_json;
  Json j = Json::object();
  j["cases_total"] = CaseCount(suite);
  j["repetitions"] = suite.repetitions;
  j["seed"] = suite.has_seed ? Json(suite.seed) : Json("the scenario's noise.seed");
  Json scenarios = Json::array();
  for (const SuiteScenario& sc : suite.scenarios) {
    if (sc.is_family) {
      // Parameters as JSON numbers (shortest round-trip form): any change of a value changes the fingerprint.
      Json params = Json::object();
      for (const auto& kv : sc.family.values) params[kv.first] = kv.second;
      scenarios.push_back({{"family", sc.label}, {"seed", sc.family.seed}, {"count", sc.family.count}, {"params", params}});
    } else {
      scenarios.push_back({{"file", sc.label}, {"text_fnv1a", Fnv1a(sc.text)}});
    }
  }
  j["scenarios"] = scenarios;
  Json planners = Json::array();
  for (const SuitePlanner& p : suite.planners) planners.push_back({{"label", p.label}, {"name", p.name}, {"options", p.options.ToString()}});
  j["planners"] = planners;
  Json variants = Json::array();
  for (const SuiteVariant& v : suite.variants) variants.push_back({{"name", v.name}, {"overrides", v.overrides}});
  j["variants"] = variants;
  return j;
}

// The first difference between two fingerprints, in words ("variant err20: overrides [...] -> [...]").
std::string FingerprintChange(const nlohmann::ordered_json& was, const nlohmann::ordered_json& now) {
  auto text = [](const nlohmann::ordered_json& v) { return v.dump(-1, ' ', false, nlohmann::ordered_json::error_handler_t::replace); };
  for (const auto& item : now.items()) {
    const std::string& key = item.key();
    if (!was.contains(key)) return key + ": new";
    const auto &a = was[key], &b = item.value();
    if (a == b) continue;
    if (a.is_array() && b.is_array()) {
      if (a.size() != b.size()) return key + ": " + std::to_string(a.size()) + " -> " + std::to_string(b.size()) + " items";
      for (size_t i = 0; i < a.size(); ++i) {
        if (a[i] != b[i]) return key + " item " + std::to_string(i + 1) + ": " + text(a[i]) + " -> " + text(b[i]);
      }
    }
    return key + ": " + text(a) + " -> " + text(b);
  }
  return "the fingerprint's format";
}

// ---- RunBench, in stages. Each stage prints its own one-line message on `err` and returns an exit status
// (kExitOk: go on). ----

// What the stages of one `vsplan bench` share.
struct BenchRun {
  BenchRun(const BenchOptions& options, const Registry& reg) : o(options), registry(reg) {}
  const BenchOptions& o;
  const Registry& registry;
  Clock::time_point t0 = Clock::now();
  std::time_t started = std::time(nullptr);
  Suite suite;
  long total = 0;       // cases of the suite
  long first = 0;       // the shard's k-th case is first + k * shard_count (computed, never stored: up to 1e9)
  long shard_size = 0;  // cases of the shard
  std::string dir, runs;  // the folder (absolute) and its runs.csv
  nlohmann::ordered_json fingerprint;
  std::string shard_text, cases_hash;
  std::set<long> done;  // case indices already in runs.csv (--resume)
  bool exists = false;  // runs.csv was there
  int jobs = 1;
  int fd = -1;          // runs.csv, O_APPEND
  long finished = 0;    // rows run and fsync'd by this process
};

int Fail(std::ostream& err, int code, const std::string& message) {
  err << "vsplan: " << OneLineMessage(message) << '\n';
  return code;
}

// The suite, checked (every key; the first kEagerFamilyInstances instances of each family loaded, on `jobs`
// threads), and the shard's extent.
int LoadCheckedSuite(BenchRun* r, std::ostream& err) {
  const BenchOptions& o = r->o;
  std::string error;
  int jobs = o.jobs > 0 ? o.jobs : static_cast<int>(std::thread::hardware_concurrency());
  if (!LoadSuite(o.suite_path, r->registry, &r->suite, &error) ||
      !ValidateSuiteCases(&r->suite, r->registry, &error, std::max(1, jobs))) {
    return Fail(err, kExitBadInput, error);
  }
  r->total = CaseCount(r->suite);
  r->first = o.shard_index - 1;
  r->shard_size = r->first < r->total ? (r->total - r->first + o.shard_count - 1) / o.shard_count : 0;
  r->fingerprint = CasesFingerprint(r->suite);
  r->shard_text = std::to_string(o.shard_index) + "/" + std::to_string(o.shard_count);
  r->cases_hash = Fnv1a(r->fingerprint.dump());
  return kExitOk;
}

// The folder: absent, empty, or a `vsplan bench` folder (never a user's folder, never `.`; bench/output_dir.h),
// created, and locked for the whole run (a second process on it is refused and changes nothing).
int LockFolder(BenchRun* r, FolderLock* lock, std::ostream& err) {
  std::string error;
  // The folder written is the folder checked (ResolveOutputPath: `nothere/..` is the current folder, refused).
  if (!CheckOutputTarget(r->o.out_dir, OutputKind::kBench, &error, &r->dir)) return Fail(err, kExitBadInput, error);
  r->runs = r->dir + "/runs.csv";
  std::error_code ec;
  fs::create_directories(r->dir, ec);
  if (ec) return Fail(err, kExitIoError, r->dir + ": cannot create: " + ec.message());
  bool in_use = false;
  // Another vsplan on the folder: bad input (nothing changed); a lock that cannot be created: an I/O error.
  if (!lock->Acquire(r->dir, /*exclusive=*/true, &error, &in_use)) {
    return Fail(err, in_use ? kExitBadInput : kExitIoError, error);
  }
  // The temporaries of a killed run (runs.csv.vsplan-tmp-PID of a kill during the final sort): nobody else
  // writes here while the lock is held.
  std::vector<std::string> stale;
  if (!RemoveStaleTemporaries(r->dir, OutputKind::kBench, &stale, &error)) return Fail(err, kExitIoError, error);
  for (const auto& name : stale) LogInfo("bench: " + r->dir + ": removed " + name + " (a temporary of a killed run)");
  std::error_code ec2;
  r->exists = fs::exists(r->runs, ec2);
  if (r->exists && !r->o.resume) {
    return Fail(err, kExitBadInput, r->runs + ": exists (use --resume to complete it, or choose another folder)");
  }
  return kExitOk;
}

// --resume: the rows there must come from the same expanded cases (same scenarios, planners, variants,
// seeds, shard); a partial last line is cut off; r->done receives the cases already run.
int ReadDoneCases(BenchRun* r, std::ostream& err) {
  const BenchOptions& o = r->o;
  std::string error;
  OutputKind kind;
  std::string marker;
  if (!ReadMarker(r->dir, &kind, &marker)) {
    return Fail(err, kExitBadInput, r->dir + ": --resume: no " + kOutputMarker + " (not started by this version of vsplan)");
  }
  const auto m = nlohmann::ordered_json::parse(marker, nullptr, false);
  if (!m.is_object() || !m.contains("cases_hash") || !m.contains("cases")) {
    return Fail(err, kExitBadInput, r->dir + "/" + kOutputMarker + ": --resume: no record of the cases it was started with");
  }
  if (m["cases_hash"] != r->cases_hash) {
    return Fail(err, kExitBadInput, r->dir + ": --resume: the cases differ from those the folder was started with (" +
                                        OneLine(FingerprintChange(m["cases"], r->fingerprint)) + "); refused, nothing changed");
  }
  const std::string was_shard = m.value("shard", std::string("1/1"));
  if (was_shard != r->shard_text) {
    return Fail(err, kExitBadInput, r->dir + ": --resume: the folder holds shard " + was_shard + ", not shard " +
                                        r->shard_text + "; refused, nothing changed");
  }
  bool truncated = false;
  if (!TruncatePartialLine(r->runs, &truncated, &error)) return Fail(err, kExitIoError, error);
  std::vector<RowRef> rows;
  std::vector<std::string> ids;
  if (!ScanRows(r->runs, 0, &rows, &ids, &error)) return Fail(err, kExitBadInput, error);
  for (size_t k = 0; k < rows.size(); ++k) {
    const long idx = rows[k].index;
    const bool in_shard = idx < r->total && idx % o.shard_count == o.shard_index - 1;
    if (!in_shard || CaseId(r->suite, CaseAt(r->suite, idx)) != ids[k]) {
      return Fail(err, kExitBadInput, r->runs + ": row " + std::to_string(k + 1) + ": case id '" + ids[k] +
                                          "' is not a case of " + o.suite_path +
                                          (o.shard_count > 1 ? " (shard " + r->shard_text + ")" : std::string()));
    }
    if (!r->done.insert(idx).second) {
      return Fail(err, kExitBadInput, r->runs + ": case id '" + ids[k] + "' appears twice");
    }
  }
  return kExitOk;
}

// runs.csv opened for appending; a new folder gets its marker, the header (fsync'd, with the folder), and
// every run a copy of the suite file.
int OpenRuns(BenchRun* r, std::ostream& err) {
  std::string error;
  r->fd = ::open(r->runs.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  if (r->fd < 0) return Fail(err, kExitIoError, r->runs + ": cannot open: " + std::strerror(errno));
  if (!r->exists) {
    nlohmann::ordered_json marker = {{"vsplan_output", "bench"},
                                     {"shard", r->shard_text},
                                     {"cases_hash", r->cases_hash},
                                     {"cases", r->fingerprint}};
    if (!WriteFileAtomically(r->dir + "/" + kOutputMarker,
                             marker.dump(-1, ' ', false, nlohmann::ordered_json::error_handler_t::replace) + "\n",
                             &error)) {
      return Fail(err, kExitIoError, error);
    }
  }
  struct stat st;
  if (::fstat(r->fd, &st) == 0 && st.st_size == 0) {
    if (!WriteLine(r->fd, HeaderLine(), &error) || !SyncFile(r->fd, &error)) {
      return Fail(err, kExitIoError, r->runs + ": " + error);
    }
    SyncFolder(r->dir);
  }
  if (!WriteFileAtomically(r->dir + "/suite.yaml", r->suite.text, &error)) return Fail(err, kExitIoError, error);
  return kExitOk;
}

// One case, from its index to its runs.csv line: the worker builds (generates, parses) the scenario itself and
// runs it into its own RunOutput, whose buffers the next case reuses (pipeline/run.h).
int RunCase(const BenchRun& r, long index, RunOutput* result, std::string* line, std::string* error) {
  const BenchCase c = CaseAt(r.suite, index);
  const std::string id = CaseId(r.suite, c);
  Scenario sc;
  CaseSeeds seeds;
  if (!BuildCaseScenario(r.suite, c, r.registry, &sc, error, &seeds)) return kExitBadInput;
  {
    bool ok = false;
    std::string e;
    try {
      ok = RunScenario(sc, r.registry, "", result, &e);
    } catch (const std::exception& ex) {
      e = std::string("exception: ") + ex.what();
    }
    if (!ok) {
      *error = r.o.suite_path + ": case " + id + ": planner: " + e;
      return kExitBadInput;
    }
  }
  *line = FormatRow(id, r.suite, c, seeds, sc, result->summary);
  return kExitOk;
}

// The cases still to run, on r->jobs workers. Each worker takes the next case, runs it and appends its row
// with one write(2). The calling thread fsyncs runs.csv in batches (SyncSchedule: at most one fsync started
// per kSyncPeriodS, the first row after a quiet spell at once), so that the workers never wait for the disk
// and a row written at time w is covered by an fsync started before w + kSyncPeriodS. A row counts as done
// once an fsync has covered it.
class CaseWorkers {
 public:
  explicit CaseWorkers(BenchRun* r) : r_(*r), todo_(r->shard_size - static_cast<long>(r->done.size())) {}

  // Runs every case left; kExitOk, or the first failure's status with its message in *error.
  int Run(std::ostream& err, std::string* error) {
    Progress progress(err, r_.shard_size - todo_, r_.shard_size);
    std::vector<std::thread> threads;
    if (todo_ > 0) {
      for (int j = 0; j < r_.jobs; ++j) threads.emplace_back([this] { Work(); });
      SyncUntilDone(&progress);
    }
    for (auto& t : threads) t.join();
    if (code_ == kExitOk) Sync();
    if (code_ != kExitOk) {
      *error = first_error_;
      return code_;
    }
    progress.Update(synced_.load(), true);
    r_.finished = synced_.load();
    return kExitOk;
  }

 private:
  void Fail(int code, const std::string& e) {
    std::lock_guard<std::mutex> lock(mu_);
    if (first_error_.empty()) {
      first_error_ = e;
      code_ = code;
    }
    stop_ = true;
    cv_.notify_all();
  }

  void Work() {
    std::string line, e;
    RunOutput workspace;  // this worker's: only the summary of a case is kept, its buffers serve the next case
    while (!stop_) {
      const long k = static_cast<long>(next_.fetch_add(1));
      if (k >= r_.shard_size) break;
      // One shard runs its indices in order; the whole suite runs each instance's configurations in an order
      // shuffled per instance (ExecutionIndex), so that no configuration always runs after the same neighbour.
      const long index = r_.o.shard_count == 1 ? ExecutionIndex(r_.suite, k) : r_.first + k * r_.o.shard_count;
      if (r_.done.count(index) != 0) continue;  // in runs.csv already (--resume)
      const int code = RunCase(r_, index, &workspace, &line, &e);
      if (code != kExitOk) return Fail(code, e);
      if (!WriteLine(r_.fd, line, &e)) return Fail(kExitIoError, r_.runs + ": " + e);
      // Wake the syncing thread only when it may be waiting for a first pending row, or for the last one.
      const long now_written = written_.fetch_add(1) + 1;
      if (now_written == synced_.load() + 1 || now_written == todo_) {
        { std::lock_guard<std::mutex> lock(mu_); }
        cv_.notify_all();
      }
    }
  }

  double Now() const { return std::chrono::duration<double>(Clock::now() - r_.t0).count(); }

  void Sync() {
    const long target = written_.load();
    if (target == synced_.load()) return;
    schedule_.Started(Now());
    std::string e;
    if (!SyncFile(r_.fd, &e)) return Fail(kExitIoError, r_.runs + ": " + e);
    synced_ = target;
  }

  void SyncUntilDone(Progress* progress) {
    while (!stop_ && synced_.load() < todo_) {
      {
        std::unique_lock<std::mutex> lock(mu_);
        if (written_.load() == synced_.load()) {
          // Nothing to sync: sleep until a row comes (or the progress line is due).
          cv_.wait_for(lock, std::chrono::milliseconds(200),
                       [&] { return stop_.load() || written_.load() > synced_.load(); });
        } else {
          // Rows pending: sleep until the batch is due, or the last row is written.
          const auto due = r_.t0 + std::chrono::duration_cast<Clock::duration>(
                                       std::chrono::duration<double>(schedule_.NextStart()));
          cv_.wait_until(lock, due, [&] { return stop_.load() || written_.load() == todo_; });
        }
      }
      if (written_.load() == todo_ || schedule_.Due(written_.load() > synced_.load(), Now())) Sync();
      progress->Update(synced_.load(), false);
    }
  }

  BenchRun& r_;
  const long todo_;
  SyncSchedule schedule_{kSyncPeriodS};
  std::atomic<size_t> next_{0};
  std::atomic<long> written_{0}, synced_{0};
  std::atomic<bool> stop_{false};
  std::mutex mu_;
  std::condition_variable cv_;
  std::string first_error_;
  int code_ = kExitOk;
};

int RunCases(BenchRun* r, std::ostream& err) {
  std::string error;
  const int code = CaseWorkers(r).Run(err, &error);
  ::close(r->fd);
  r->fd = -1;
  return code == kExitOk ? kExitOk : Fail(err, code, error);
}

// The derived files, from runs.csv: first runs.csv itself, sorted by case id, then the tables, the manifest
// and the OMPL log (WriteDerivedFiles); the closing line on `out`.
int WriteResults(BenchRun* r, std::ostream& out, std::ostream& err) {
  const BenchOptions& o = r->o;
  std::vector<RowRef> rows;
  std::string error;
  if (!ScanRows(r->runs, 0, &rows, nullptr, &error) || !WriteSorted({r->runs}, rows, r->runs, &error)) {
    return Fail(err, kExitIoError, error);
  }
  const size_t n_rows = rows.size();
  std::vector<RowRef>().swap(rows);  // not kept while the derived files are made
  ManifestInfo info;
  info.suite_name = r->suite.name;
  info.suite_file = AbsolutePath(r->suite.path);
  info.suite_text = r->suite.text;
  info.seeds_json = SeedsJson(r->suite);
  info.cases_total = r->total;
  info.cases_hash = r->cases_hash;
  info.cases_json = r->fingerprint.dump(-1, ' ', false, nlohmann::ordered_json::error_handler_t::replace);
  for (const auto& p : o.plugins) {
    std::ifstream in(p, std::ios::binary);
    std::ostringstream ss;
    ss << in.rdbuf();
    info.plugins.emplace_back(AbsolutePath(p), in ? Fnv1a(ss.str()) : std::string("unreadable"));
  }
  info.plan_time_limit_s = r->suite.plan_time_limit_s;
  info.budget_time_s = r->suite.time_s;
  info.budget_iterations = r->suite.max_iterations;
  info.ompl_seed = OmplSeed(r->suite);
  info.shard = r->shard_text;
  info.jobs = r->jobs;
  info.started = r->started;
  info.wall_time_s = std::chrono::duration<double>(Clock::now() - r->t0).count();
  if (!WriteDerivedFiles(r->dir, info, &error)) return Fail(err, kExitIoError, error);
  const double wall = std::chrono::duration<double>(Clock::now() - r->t0).count();
  char rate[32];
  std::snprintf(rate, sizeof rate, "%.1f", wall > 0 ? r->finished / wall : 0.0);
  out << "bench " << r->suite.name << ": " << n_rows << "/" << r->shard_size << " cases in runs.csv ("
      << r->finished << " run now on " << r->jobs << " jobs in " << std::lround(wall * 10) / 10.0 << " s, " << rate
      << " cases/s" << (o.shard_count > 1 ? ", shard " + info.shard : std::string()) << "): " << r->dir << '\n';
  return kExitOk;
}

}  // namespace

bool ParseShard(const std::string& text, int* index, int* count, std::string* error) {
  // Decimal integers read by core/text.h (sscanf's %d overflow is undefined behaviour).
  const size_t slash = text.find('/');
  long long i = 0, n = 0;
  std::string problem;
  if (slash == std::string::npos || !ParseDecimalInteger(text.substr(0, slash), 1, 1000000, &i, &problem) ||
      !ParseDecimalInteger(text.substr(slash + 1), 1, 1000000, &n, &problem) || i > n) {
    *error = "--shard '" + OneLineMessage(text) + "': expected I/N with 1 <= I <= N <= 1000000";
    return false;
  }
  *index = static_cast<int>(i);
  *count = static_cast<int>(n);
  return true;
}

bool SyncSchedule::Due(bool pending, double now_s) const { return pending && now_s >= NextStart(); }

double SyncSchedule::NextStart() const { return started_ ? last_start_s_ + period_s_ : 0.0; }

void SyncSchedule::Started(double now_s) {
  started_ = true;
  last_start_s_ = now_s;
}

// glibc's heap as the workers use it: every case allocates and frees the same few megabytes (the plan's and the
// closed loop's records), and by default glibc gives the top of each thread's heap back to the kernel after
// every case (madvise) and serves large vectors with fresh mmaps, so that the next case page-faults the same
// memory in again (about a quarter of the CPU time of the random suite). The memory is kept for the run
// instead (the next case reuses it), and handed back once before the derived files are written, so that the
// peak stays what one case per worker plus the tables need, whatever the number of cases.
static void KeepHeapForCases() {
  mallopt(M_TRIM_THRESHOLD, 256 << 20);
  mallopt(M_MMAP_THRESHOLD, 32 << 20);  // glibc's maximum on 64 bits
}

static void ReturnHeap() {
  mallopt(M_TRIM_THRESHOLD, 128 << 10);  // glibc's defaults (the tables' large vectors mmap'd again)
  mallopt(M_MMAP_THRESHOLD, 128 << 10);
  malloc_trim(0);
}

int RunBench(const BenchOptions& o, const Registry& registry, std::ostream& out, std::ostream& err) {
  BenchRun r(o, registry);
  FolderLock lock;
  int code = LoadCheckedSuite(&r, err);
  if (code == kExitOk) code = LockFolder(&r, &lock, err);
  if (code == kExitOk && r.exists) code = ReadDoneCases(&r, err);
  if (code == kExitOk) code = OpenRuns(&r, err);
  if (code == kExitOk) {
    const long todo_count = r.shard_size - static_cast<long>(r.done.size());
    const int jobs = o.jobs > 0 ? o.jobs : static_cast<int>(std::thread::hardware_concurrency());
    r.jobs = static_cast<int>(std::max<long>(1, std::min<long>(jobs, std::max<long>(1, todo_count))));
    KeepHeapForCases();
    code = RunCases(&r, err);
    ReturnHeap();
  }
  if (r.fd >= 0) ::close(r.fd);
  if (code == kExitOk) code = WriteResults(&r, out, err);
  return code;
}

namespace {

// What the stages of one `vsplan bench merge` share.
struct MergeRun {
  explicit MergeRun(const MergeOptions& options) : mo(options) {}
  const MergeOptions& mo;
  Clock::time_point t0 = Clock::now();
  OutputKind replace_kind = OutputKind::kMerge;  // what --out may replace
  std::vector<FolderLock> shard_locks;           // a shared lock on every shard, held to the end
  std::string suite_text, first_manifest, ompl_seed = "0";  // the first shard's
  std::vector<std::string> sources;                         // every shard's runs.csv
  std::vector<RowRef> rows;
  std::vector<std::string> ids;
  ManifestInfo info;  // the merged folder's manifest
};

bool ReadWholeFile(const std::string& path, std::string* text) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return false;
  std::ostringstream ss;
  ss << in.rdbuf();
  *text = ss.str();
  return true;
}

// Shards and --out given; --out is never one of the shards, and replaces only a previous merge (or, with
// --force, a bench folder).
int CheckMergeTarget(MergeRun* r, std::ostream& err) {
  const std::string& out_dir = r->mo.out_dir;
  const std::vector<std::string>& shard_dirs = r->mo.shard_dirs;
  if (shard_dirs.empty()) {
    err << "vsplan: bench merge: no shard folders given\n";
    return kExitBadInput;
  }
  if (out_dir.empty()) {
    err << "vsplan: bench merge: --out DIR is required (vsplan bench merge --out DIR SHARD_DIR...)\n";
    return kExitBadInput;
  }
  {
    const std::string target = ResolveOutputPath(out_dir);
    for (const auto& d : shard_dirs) {
      if (ResolveOutputPath(d) == target) {
        err << "vsplan: bench merge: --out " << OneLineMessage(out_dir) << " is also a shard folder (refused, nothing changed)\n";
        return kExitBadInput;
      }
    }
  }
  OutputKind found;
  if (r->mo.force && ReadMarker(ResolveOutputPath(out_dir), &found, nullptr) && found == OutputKind::kBench) {
    r->replace_kind = OutputKind::kBench;
  }
  std::string why;
  if (!CheckOutputTarget(out_dir, r->replace_kind, &why)) {
    err << "vsplan: bench merge: " << OneLineMessage(why)
        << (r->replace_kind == OutputKind::kMerge && why.find("`vsplan bench`") != std::string::npos
                ? " (--force replaces it)"
                : "")
        << '\n';
    return kExitBadInput;
  }
  return kExitOk;
}

// Every shard is read under a shared lock: a shard that a `vsplan bench` is still writing is refused.
int LockShards(MergeRun* r, std::ostream& err) {
  const std::vector<std::string>& shard_dirs = r->mo.shard_dirs;
  r->shard_locks = std::vector<FolderLock>(shard_dirs.size());
  for (size_t s = 0; s < shard_dirs.size(); ++s) {
    std::string why;
    if (!r->shard_locks[s].Acquire(AbsolutePath(shard_dirs[s]), /*exclusive=*/false, &why)) {
      err << "vsplan: bench merge: " << OneLineMessage(why) << '\n';
      return kExitBadInput;
    }
  }
  return kExitOk;
}

// Shard s (s > 0) against the first: the same suite and the same manifest facts.
int CheckSameSuite(const MergeRun& r, size_t s, const std::string& text, const std::string& manifest,
                   std::ostream& err) {
  const char* const kSame[] = {"suite", "suite_file", "cases_total", "cases_hash", "plan_time_limit_s", "seeds"};
  const std::string dir = AbsolutePath(r.mo.shard_dirs[s]);
  if (text != r.suite_text) {
    err << "vsplan: " << dir << "/suite.yaml: differs from " << AbsolutePath(r.mo.shard_dirs[0])
        << "/suite.yaml (shards of different suites)\n";
    return kExitBadInput;
  }
  for (const char* key : kSame) {
    std::string a, b;
    ManifestValue(r.first_manifest, key, &a);
    ManifestValue(manifest, key, &b);
    if (a != b) {
      err << "vsplan: " << dir << "/manifest.json: " << key << ": " << b << " differs from " << a << " in "
          << AbsolutePath(r.mo.shard_dirs[0]) << "\n";
      return kExitBadInput;
    }
  }
  return kExitOk;
}

// Every shard's suite, manifest and rows (the suite and the manifest facts must agree between the shards).
int ReadShards(MergeRun* r, std::ostream& err) {
  for (size_t s = 0; s < r->mo.shard_dirs.size(); ++s) {
    const std::string dir = AbsolutePath(r->mo.shard_dirs[s]);
    std::string text, manifest;
    if (!ReadWholeFile(dir + "/suite.yaml", &text) || !ReadWholeFile(dir + "/manifest.json", &manifest)) {
      err << "vsplan: " << dir << ": not a bench folder (suite.yaml and manifest.json are needed)\n";
      return kExitBadInput;
    }
    if (s == 0) {
      r->suite_text = text;
      r->first_manifest = manifest;
      std::string v;
      if (ManifestValue(manifest, "ompl_seed", &v)) r->ompl_seed = v;
    } else if (CheckSameSuite(*r, s, text, manifest, err) != kExitOk) {
      return kExitBadInput;
    }
    std::string error;
    r->sources.push_back(dir + "/runs.csv");
    if (!ScanRows(r->sources.back(), static_cast<int>(s), &r->rows, &r->ids, &error)) {
      err << "vsplan: " << OneLineMessage(error) << '\n';
      return kExitBadInput;
    }
  }
  return kExitOk;
}

// A case id twice is an error (whether or not the rows agree).
int CheckNoCaseTwice(const MergeRun& r, std::ostream& err) {
  const std::vector<RowRef>& rows = r.rows;
  std::vector<size_t> order(rows.size());
  for (size_t k = 0; k < order.size(); ++k) order[k] = k;
  std::sort(order.begin(), order.end(), [&](size_t a, size_t b) { return rows[a].index < rows[b].index; });
  std::vector<std::ifstream> in;
  for (const auto& s : r.sources) in.emplace_back(s, std::ios::binary);
  for (size_t k = 1; k < order.size(); ++k) {
    const RowRef &a = rows[order[k - 1]], &b = rows[order[k]];
    if (a.index != b.index) continue;
    std::vector<std::string> ca, cb;
    CsvSplit(OneLine(ReadRow(in[static_cast<size_t>(a.source)], a)).substr(0, a.length - 1), &ca);
    CsvSplit(OneLine(ReadRow(in[static_cast<size_t>(b.source)], b)).substr(0, b.length - 1), &cb);
    const std::vector<std::string> header = RunsHeader();
    std::string differs;
    for (size_t c = 0; c < header.size() && c < ca.size() && c < cb.size(); ++c) {
      if (ca[c] != cb[c] && !IsTimingColumn(header[c])) {
        differs = header[c];
        break;
      }
    }
    err << "vsplan: bench merge: case id '" << r.ids[order[k]] << "' is in both "
        << r.sources[static_cast<size_t>(a.source)] << " and " << r.sources[static_cast<size_t>(b.source)]
        << (differs.empty() ? " (same content apart from timing)" : " (different content: column " + differs + ")")
        << '\n';
    return kExitBadInput;
  }
  return kExitOk;
}

// The merged manifest: the first shard's facts, the shards it came from.
void FillMergedManifest(MergeRun* r) {
  ManifestInfo& info = r->info;
  const std::string& first_manifest = r->first_manifest;
  std::string v;
  if (ManifestValue(first_manifest, "cases_hash", &v)) info.cases_hash = JsonUnquote(v);
  if (ManifestValue(first_manifest, "suite", &v)) info.suite_name = JsonUnquote(v);
  if (ManifestValue(first_manifest, "suite_file", &v)) info.suite_file = JsonUnquote(v);
  if (ManifestValue(first_manifest, "cases_total", &v)) info.cases_total = std::atol(v.c_str());
  if (ManifestValue(first_manifest, "plan_time_limit_s", &v)) info.plan_time_limit_s = std::atof(v.c_str());
  if (ManifestValue(first_manifest, "seeds", &v)) info.seeds_json = v;
  if (ManifestValue(first_manifest, "cases", &v)) info.cases_json = v;
  if (ManifestValue(first_manifest, "budget", &v)) {
    const auto b = nlohmann::json::parse(v, nullptr, false);
    if (b.is_object() && b["time_s"].is_number()) info.budget_time_s = b["time_s"].get<double>();
    if (b.is_object() && b["max_iterations"].is_number()) info.budget_iterations = b["max_iterations"].get<long>();
  }
  info.suite_text = r->suite_text;
  info.ompl_seed = std::strtoull(r->ompl_seed.c_str(), nullptr, 10);
  info.shard = "merged";
  for (const auto& d : r->mo.shard_dirs) info.merged_from.push_back(AbsolutePath(d));
  info.jobs = 0;
  info.started = std::time(nullptr);
}

// Every case of the suite must be there, unless --allow-partial (then the tables and the manifest say so).
int CheckComplete(MergeRun* r, std::ostream& err) {
  const long missing = r->info.cases_total - static_cast<long>(r->rows.size());
  if (missing > 0 && !r->mo.allow_partial) {
    err << "vsplan: bench merge: " << r->rows.size() << " of " << r->info.cases_total << " cases in the shards given ("
        << missing << " missing: a shard is missing or incomplete; complete it with --resume, or merge with "
        << "--allow-partial); nothing written\n";
    return kExitBadInput;
  }
  r->info.partial = missing > 0;
  return kExitOk;
}

// The merged folder, written as a whole (runs.csv sorted by case, the suite, the derived files) or not at all.
int WriteMerged(MergeRun* r, std::ostream& out, std::ostream& err) {
  std::string error;
  bool refused = false;
  const bool ok = WriteFolderAtomically(
      r->mo.out_dir, OutputKind::kMerge,
      [&](const std::string& dir, std::string* why) {
        r->info.wall_time_s = std::chrono::duration<double>(Clock::now() - r->t0).count();
        return WriteSorted(r->sources, r->rows, dir + "/runs.csv", why) &&
               WriteFileAtomically(dir + "/suite.yaml", r->suite_text, why) && WriteDerivedFiles(dir, r->info, why);
      },
      &error, &refused, r->replace_kind);
  if (!ok) {
    err << "vsplan: " << OneLineMessage(error) << '\n';
    return refused ? kExitBadInput : kExitIoError;
  }
  if (r->info.partial) {
    err << "vsplan: bench merge: warning: " << r->rows.size() << " of " << r->info.cases_total
        << " cases merged (--allow-partial)\n";
  }
  out << "bench merge: " << r->rows.size() << " cases from " << r->mo.shard_dirs.size()
      << " shards: " << ResolveOutputPath(r->mo.out_dir) << '\n';
  return kExitOk;
}

}  // namespace

int MergeBench(const MergeOptions& mo, std::ostream& out, std::ostream& err) {
  MergeRun r(mo);
  int code = CheckMergeTarget(&r, err);
  if (code == kExitOk) code = LockShards(&r, err);
  if (code == kExitOk) code = ReadShards(&r, err);
  if (code == kExitOk) code = CheckNoCaseTwice(r, err);
  if (code == kExitOk) {
    FillMergedManifest(&r);
    code = CheckComplete(&r, err);
  }
  if (code == kExitOk) code = WriteMerged(&r, out, err);
  return code;
}

}  // namespace vsplan
