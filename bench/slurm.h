// `vsplan bench SUITE --out DIR --slurm TASKS`: a suite as a Slurm job array of TASKS shards plus a merge job
// that depends on it (docs/bench.md, "On a Slurm cluster").
//
// Layout: DIR.slurm/ holds the two sbatch scripts (array.sbatch, merge.sbatch), logs/ (one log per array task
// and one for the merge) and shards/s1 .. sTASKS (the shard folders); DIR is the merged folder, written by the
// merge job. Submitting again resubmits only the shards that are incomplete (and the merge).
#pragma once

#include <iosfwd>
#include <string>
#include <vector>

namespace vsplan {

class Registry;

struct SlurmOptions {
  std::string suite_path;
  std::string out_dir;                // the merged folder
  int tasks = 0;                      // shards = array tasks
  int cpus_per_task = 2;              // --cpus-per-task, passed to `vsplan bench --jobs`
  std::string time = "01:00:00";      // --time of each array task (and of the merge)
  std::string mem = "2G";             // --mem of each array task
  std::string partition;              // --partition (empty: the cluster's default)
  std::vector<std::string> extra;     // --slurm-option K=V -> "#SBATCH --K=V" in both scripts
  bool dry_run = false;               // write the scripts, print the sbatch commands, submit nothing
  std::string sbatch = "sbatch";      // the sbatch program (VSPLAN_SBATCH in the environment overrides)
};

// Returns the exit status: 0 written (and submitted), 2 bad input (one line), 3 a file could not be written,
// 4 sbatch failed (its message in one line).
int RunSlurm(const SlurmOptions& options, const Registry& registry, std::ostream& out, std::ostream& err);

// The shards of a folder DIR.slurm/shards that are not complete: an index I (1..tasks) is complete when
// shards/sI/manifest.json exists and says that every case of the shard is in its runs.csv.
std::vector<int> IncompleteShards(const std::string& shards_dir, int tasks);

}  // namespace vsplan
