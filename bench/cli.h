// The `vsplan` command line (docs/cli.md). Exit status: 0 done (the run's own outcome is in summary.json),
// 2 bad input (one line on stderr naming the file and the key), 3 an output could not be written; `vsplan
// conformance`: 1 a check failed.
#pragma once

#include <iosfwd>

namespace vsplan {

constexpr int kExitOk = 0;
constexpr int kExitBadInput = 2;
constexpr int kExitIoError = 3;
constexpr int kExitSubmitFailed = 4;  // vsplan bench --slurm: sbatch failed
constexpr int kExitCheckFailed = 1;   // vsplan conformance: a check failed

int RunCli(int argc, char** argv, std::ostream& out, std::ostream& err);

}  // namespace vsplan
