// Output folders that vsplan may write, replace and lock (docs/cli.md, "Output folders").
//
// Every folder vsplan writes holds a marker file, `.vsplan-output`, naming its kind. An existing folder is
// replaced (`vsplan run`, `vsplan bench merge`) or written into (`vsplan bench`) only when it is absent, an
// empty folder, or a folder of the same kind that vsplan wrote and that holds nothing vsplan did not write.
// Everything else — a file, a symbolic link, `/`, $HOME, the current folder or one of its parents, a folder
// of another kind or with other files in it — is refused before anything is moved, with one line naming it.
#pragma once

#include <string>
#include <vector>

namespace vsplan {

constexpr const char* kOutputMarker = ".vsplan-output";
constexpr const char* kLockFile = ".vsplan-lock";

enum class OutputKind {
  kRun,    // vsplan run: plan.csv, trajectory.csv, summary.json
  kBench,  // vsplan bench (a suite or one shard of it): runs.csv and the derived files, written in place
  kMerge,  // vsplan bench merge: the same files, the folder replaced as a whole
  kSlurm,  // vsplan bench --slurm: DIR.slurm with the sbatch scripts, logs/ and shards/ (bench/slurm.h)
};

const char* ToString(OutputKind kind);

// The names a folder of `kind` may hold besides the marker and the lock (their temporary files
// `NAME.vsplan-tmp-PID`, bench/files.h, included by the check).
const std::vector<std::string>& OutputFileNames(OutputKind kind);

// The marker's text for `kind`: one line of JSON, {"vsplan_output": "run", ...}. `extra_json` (a JSON object's
// members without braces, may be empty) is appended.
std::string MarkerText(OutputKind kind, const std::string& extra_json = "");

// Reads DIR/.vsplan-output; false when absent or not a marker. *kind is set on success.
bool ReadMarker(const std::string& dir, OutputKind* kind, std::string* text);

// The folder an output path `dir` denotes, the one that is written: absolute, `.`, `..` and symbolic links
// resolved on the part that exists (fs::weakly_canonical), no trailing slash. `nothere/..` is the current
// folder. Empty when it cannot be resolved. Every check of an output folder and every writer of one use it.
std::string ResolveOutputPath(const std::string& dir);

// May `dir` be used as an output of `kind`? True when ResolveOutputPath(dir) does not exist, is an empty
// folder, or is a folder of that kind written by vsplan holding only its files; never a symbolic link given as
// `dir`, `/`, $HOME, the current folder or one of its parents. False with one line in *error otherwise
// (nothing touched). On success *resolved (if given) receives ResolveOutputPath(dir), the folder to write.
bool CheckOutputTarget(const std::string& dir, OutputKind kind, std::string* error, std::string* resolved = nullptr);

// True when `name` is a temporary file of one of `kind`'s files (`plan.csv.vsplan-tmp-PID`, bench/files.h).
bool IsOwnTemporary(const std::string& name, OutputKind kind);

// Removes the temporary files of `kind` (IsOwnTemporary) that DIR holds: those of a killed vsplan process.
// Called with DIR's exclusive lock held (FolderLock), so no live vsplan process is writing them. Returns the
// names removed; one that cannot be removed is reported in *error (false).
bool RemoveStaleTemporaries(const std::string& dir, OutputKind kind, std::vector<std::string>* removed,
                            std::string* error);

// An advisory lock (flock) on DIR/.vsplan-lock, held until the object dies. The holder writes its pid into the
// file so that a second process can name it.
class FolderLock {
 public:
  FolderLock() = default;
  ~FolderLock();
  FolderLock(const FolderLock&) = delete;
  FolderLock& operator=(const FolderLock&) = delete;
  FolderLock(FolderLock&& o) noexcept : fd_(o.fd_) { o.fd_ = -1; }

  // exclusive: a writer (bench run); shared: a reader (a shard being merged). Fails at once, without waiting,
  // with "DIR: in use by vsplan process PID (lock DIR/.vsplan-lock)" when another process holds it (*in_use
  // set, if given), or with the system's reason when the lock file cannot be opened or locked.
  bool Acquire(const std::string& dir, bool exclusive, std::string* error, bool* in_use = nullptr);
  bool held() const { return fd_ >= 0; }

 private:
  int fd_ = -1;
};

}  // namespace vsplan
