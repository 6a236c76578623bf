// `vsplan bench`: runs a suite's cases on worker threads with durable rows (docs/bench.md), resumes an
// interrupted run, runs one shard of a suite, and merges shards.
#pragma once

#include <iosfwd>
#include <string>
#include <vector>

namespace vsplan {

struct BenchOptions {
  std::string suite_path;
  std::string out_dir;
  int jobs = 0;                 // worker threads; 0: std::thread::hardware_concurrency()
  int shard_index = 1;          // run the cases with index % shard_count == shard_index - 1
  int shard_count = 1;
  bool resume = false;          // complete DIR/runs.csv instead of refusing to touch it
  std::vector<std::string> plugins;  // the --plugin libraries loaded (recorded in manifest.json with their hash)
};

// "I/N" with 1 <= I <= N. False with *error otherwise.
bool ParseShard(const std::string& text, int* index, int* count, std::string* error);

// When `vsplan bench` fsyncs runs.csv (docs/bench.md, "Durable rows"). The workers append rows; one thread
// fsyncs, and an fsync covers every row written before it started. An fsync is due when a row is pending and
// none started in the last period_s: the first row after a quiet spell is synced at once, and otherwise at
// most one fsync starts per period. So a row written at time w (the syncing thread awake) is covered by an
// fsync that starts before w + period_s, and is on disk once it ends: after a SIGKILL every row older than
// period_s plus one fsync is in runs.csv (and no row is half-written: each is one write(2)).
class SyncSchedule {
 public:
  explicit SyncSchedule(double period_s) : period_s_(period_s) {}
  // An fsync should start at now_s (seconds on a monotonic clock) when `pending` (rows not yet covered).
  bool Due(bool pending, double now_s) const;
  // The earliest time the next fsync may start (0 before the first one).
  double NextStart() const;
  // An fsync started at now_s.
  void Started(double now_s);

 private:
  double period_s_;
  bool started_ = false;
  double last_start_s_ = 0.0;
};
constexpr double kSyncPeriodS = 0.1;  // the batch period of runs.csv's fsyncs

// Returns the exit status (bench/cli.h): 0 done, 2 bad input (one line on `err`), 3 an output failed.
int RunBench(const BenchOptions& options, std::ostream& out, std::ostream& err);

struct MergeOptions {
  std::string out_dir;                  // the merged folder (--out)
  std::vector<std::string> shard_dirs;  // folders written by `vsplan bench --shard`
  bool allow_partial = false;           // merge even when cases are missing (the tables then say so)
  bool force = false;                   // allow --out to replace an existing bench (shard or suite) folder
};

// Joins the runs.csv of shard folders written by `vsplan bench --shard` into OUT_DIR, with the files an
// unsharded run writes. Refused (exit 2, nothing written): a case id found twice, shards of different suites,
// a shard being written by a running process, a missing case (unless allow_partial), an --out that is one of
// the shards or (unless force) any folder but a previous merge output.
int MergeBench(const MergeOptions& options, std::ostream& out, std::ostream& err);

}  // namespace vsplan
