// The `vsplan` command line (docs/cli.md). Exit status: 0 done (the run's own outcome is in summary.json),
// 2 bad input (one line on stderr naming the file and the key), 3 an output could not be written; `vsplan
// conformance`: 1 a check failed.
#pragma once

#include <ostream>
#include <streambuf>

namespace vsplan {

constexpr int kExitOk = 0;
constexpr int kExitBadInput = 2;
constexpr int kExitIoError = 3;
constexpr int kExitSubmitFailed = 4;  // vsplan bench --slurm: sbatch failed
constexpr int kExitCheckFailed = 1;   // vsplan conformance: a check failed

int RunCli(int argc, char** argv, std::ostream& out, std::ostream& err);

// Standard output for main (the `out` of RunCli): a buffer on file descriptor 1 that keeps the reason (errno)
// of the first failed write; output after a failure is dropped.
class StandardOutput : public std::streambuf {
 public:
  StandardOutput() { setp(buf_, buf_ + sizeof buf_); }
  bool Flush();                          // false when a write failed (now or before)
  int error() const { return error_; }  // errno of the first failed write, 0 if none

 protected:
  int_type overflow(int_type c) override;
  int sync() override { return Flush() ? 0 : -1; }

 private:
  char buf_[1 << 14];
  int error_ = 0;
};

// The end of main: flushes `out`. When a write to standard output failed (a full disk, `> /dev/full`) and
// `code` is 0 or 1, one line on `err` naming the reason, and kExitIoError; otherwise `code`.
int FinishStandardOutput(int code, StandardOutput& out, std::ostream& err);

}  // namespace vsplan
