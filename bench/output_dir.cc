#include "bench/output_dir.h"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "bench/files.h"

namespace vsplan {

namespace fs = std::filesystem;

const char* ToString(OutputKind kind) {
  switch (kind) {
    case OutputKind::kRun: return "run";
    case OutputKind::kBench: return "bench";
    case OutputKind::kMerge: return "merge";
    case OutputKind::kSlurm: return "slurm";
  }
  return "?";
}

const std::vector<std::string>& OutputFileNames(OutputKind kind) {
  static const std::vector<std::string> run = {"plan.csv", "trajectory.csv", "summary.json", "camera.csv"};
  static const std::vector<std::string> bench = {"runs.csv",     "summary.csv",  "table.md",    "table.tex",
                                                 "paired.csv",   "profiles.csv", "anytime.csv", "manifest.json",
                                                 "suite.yaml"};
  static const std::vector<std::string> slurm = {"array.sbatch", "merge.sbatch", "logs", "shards"};
  switch (kind) {
    case OutputKind::kRun: return run;
    case OutputKind::kSlurm: return slurm;
    default: return bench;
  }
}

std::string MarkerText(OutputKind kind, const std::string& extra_json) {
  std::string s = std::string("{\"vsplan_output\": \"") + ToString(kind) + "\"";
  if (!extra_json.empty()) s += ", " + extra_json;
  return s + "}\n";
}

bool ReadMarker(const std::string& dir, OutputKind* kind, std::string* text) {
  std::ifstream in(dir + "/" + kOutputMarker, std::ios::binary);
  if (!in) return false;
  std::ostringstream ss;
  ss << in.rdbuf();
  const nlohmann::json j = nlohmann::json::parse(ss.str(), nullptr, /*allow_exceptions=*/false);
  if (!j.is_object() || !j.contains("vsplan_output") || !j["vsplan_output"].is_string()) return false;
  const std::string k = j["vsplan_output"].get<std::string>();
  for (OutputKind c : {OutputKind::kRun, OutputKind::kBench, OutputKind::kMerge, OutputKind::kSlurm}) {
    if (k == ToString(c)) {
      *kind = c;
      if (text != nullptr) *text = ss.str();
      return true;
    }
  }
  return false;
}

namespace {

// An OMPL log of a bench folder: ompl_GROUP.log (bench/ompl_log.h).
bool IsOmplLog(const std::string& name) {
  return name.size() > 9 && name.rfind("ompl_", 0) == 0 && name.compare(name.size() - 4, 4, ".log") == 0;
}

bool HasOmplLogs(OutputKind kind) { return kind != OutputKind::kRun && kind != OutputKind::kSlurm; }

}  // namespace

bool IsOwnTemporary(const std::string& name, OutputKind kind) {
  const long pid = TemporaryOwner(name);
  if (pid < 0) return false;
  const std::string base = name.substr(0, name.rfind(".vsplan-tmp-"));
  if (!IsTemporaryOf(name, base)) return false;
  if (base == kOutputMarker || (HasOmplLogs(kind) && IsOmplLog(base))) return true;
  const auto& names = OutputFileNames(kind);
  return std::find(names.begin(), names.end(), base) != names.end();
}

namespace {

// True when `name` is one of `kind`'s files, the marker, the lock, or a temporary file of one of them
// (`NAME.vsplan-tmp-PID` only: `plan.csv.tmp-mine` is a user's file).
bool IsOwnFile(const std::string& name, OutputKind kind) {
  if (name == kOutputMarker || name == kLockFile) return true;
  if (HasOmplLogs(kind) && IsOmplLog(name)) return true;
  const auto& names = OutputFileNames(kind);
  return std::find(names.begin(), names.end(), name) != names.end() || IsOwnTemporary(name, kind);
}

const char* CommandName(OutputKind kind) {
  switch (kind) {
    case OutputKind::kRun: return "vsplan run";
    case OutputKind::kBench: return "vsplan bench";
    case OutputKind::kMerge: return "vsplan bench merge";
    case OutputKind::kSlurm: return "vsplan bench --slurm";
  }
  return "vsplan";
}

// `a` equals `b` or is one of its parents (both canonical).
bool IsSelfOrParent(const fs::path& a, const fs::path& b) {
  auto ai = a.begin(), bi = b.begin();
  for (; ai != a.end(); ++ai, ++bi) {
    if (bi == b.end() || *ai != *bi) return false;
  }
  return true;
}

// `/`, $HOME, the current folder or one of its parents: never an output, whatever is in it. One line in *why.
bool IsForbiddenFolder(const fs::path& target, std::string* why) {
  std::error_code ec;
  const fs::path cwd = fs::canonical(fs::current_path(ec), ec);
  if (!ec && IsSelfOrParent(target, cwd)) {
    *why = "is the current folder or one of its parents";
    return true;
  }
  if (target == target.root_path()) {
    *why = "is the root folder";
    return true;
  }
  if (const char* home = std::getenv("HOME")) {
    std::error_code hec;
    const fs::path h = fs::canonical(home, hec);
    if (!hec && target == h) {
      *why = "is the home folder";
      return true;
    }
  }
  return false;
}

// An existing folder `target` (named `name` in messages): empty, or vsplan's, of `kind`, with only its files.
bool CheckFolderContents(const fs::path& target, const std::string& name, OutputKind kind, std::string* error) {
  std::error_code ec;
  std::vector<std::string> names;
  for (fs::directory_iterator it(target, ec), end; !ec && it != end; it.increment(ec)) {
    names.push_back(it->path().filename().string());
  }
  if (ec) {
    *error = name + ": cannot list: " + ec.message();
    return false;
  }
  // Empty; or, for a bench, holding only the lock of a vsplan bench that is creating it (the lock then refuses
  // this process naming the other, instead of "not written by vsplan").
  if (names.empty() || (kind == OutputKind::kBench && names.size() == 1 && names[0] == kLockFile)) return true;
  OutputKind found;
  if (!ReadMarker(target.string(), &found, nullptr)) {
    *error = name + ": exists and was not written by vsplan (no " + kOutputMarker +
             "); refused, nothing changed: choose a new folder or remove it yourself";
    return false;
  }
  if (found != kind) {
    *error = name + ": is the output of `" + CommandName(found) + "`, not of `" + CommandName(kind) +
             "` (refused, nothing changed)";
    return false;
  }
  std::sort(names.begin(), names.end());
  std::string foreign;
  int n_foreign = 0;
  for (const auto& n : names) {
    if (IsOwnFile(n, kind)) continue;
    if (n_foreign++ < 3) foreign += (foreign.empty() ? "" : ", ") + n;
  }
  if (n_foreign > 0) {
    *error = name + ": holds " + foreign + (n_foreign > 3 ? " and " + std::to_string(n_foreign - 3) + " more" : "") +
             ", which vsplan did not write (refused, nothing changed)";
    return false;
  }
  return true;
}

}  // namespace

std::string ResolveOutputPath(const std::string& dir) {
  if (dir.empty()) return "";
  std::error_code ec;
  const fs::path absolute = fs::absolute(dir, ec);
  if (ec) return "";
  fs::path p = fs::weakly_canonical(absolute, ec);
  if (ec) return "";
  p = p.lexically_normal();
  while (p.has_relative_path() && p.filename().empty()) p = p.parent_path();  // "new/" -> "new"
  return p.string();
}

bool CheckOutputTarget(const std::string& dir, OutputKind kind, std::string* error, std::string* resolved) {
  if (dir.empty()) {
    *error = "--out: an empty folder name";
    return false;
  }
  std::error_code ec;
  // A symbolic link given as --out is refused as such (the link, not its target, would be replaced).
  const fs::file_status given = fs::symlink_status(dir, ec);
  if (ec && ec != std::errc::no_such_file_or_directory && ec != std::errc::not_a_directory) {
    *error = dir + ": cannot inspect: " + ec.message();
    return false;
  }
  if (!ec && fs::is_symlink(given)) {
    *error = dir + ": is a symbolic link; give the folder itself as --out (refused, nothing changed)";
    return false;
  }
  // Every other check is on the folder that would be written: `nothere/..` is the current folder.
  const std::string path = ResolveOutputPath(dir);
  if (path.empty()) {
    *error = dir + ": cannot resolve the path (refused, nothing changed)";
    return false;
  }
  // Messages name `dir`, and the folder it resolves to when that is not plain from `dir`.
  std::string plain = fs::absolute(dir, ec).lexically_normal().string();
  while (plain.size() > 1 && plain.back() == '/') plain.pop_back();
  const std::string name = path == plain ? dir : dir + " (" + path + ")";
  const fs::path target(path);
  std::string why;
  if (IsForbiddenFolder(target, &why)) {
    *error = name + ": " + why + " (refused, nothing changed)";
    return false;
  }
  const fs::file_status st = fs::symlink_status(target, ec);
  if (ec && ec != std::errc::no_such_file_or_directory && ec != std::errc::not_a_directory) {
    *error = name + ": cannot inspect: " + ec.message();
    return false;
  }
  if (!ec && fs::exists(st)) {
    if (fs::is_symlink(st)) {
      *error = name + ": is a symbolic link; give the folder itself as --out (refused, nothing changed)";
      return false;
    }
    if (!fs::is_directory(st)) {
      *error = name + ": exists and is not a folder (refused, nothing changed)";
      return false;
    }
    if (!CheckFolderContents(target, name, kind, error)) return false;
  }
  // Absent: fine, unless a parent on the way is a file (create_directories reports that later).
  if (resolved != nullptr) *resolved = path;
  return true;
}

bool RemoveStaleTemporaries(const std::string& dir, OutputKind kind, std::vector<std::string>* removed,
                            std::string* error) {
  std::error_code ec;
  std::vector<fs::path> stale;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    std::error_code sec;
    const bool file = fs::is_regular_file(fs::symlink_status(it->path(), sec));
    if (file && IsOwnTemporary(it->path().filename().string(), kind)) stale.push_back(it->path());
  }
  if (ec) {
    *error = dir + ": cannot list: " + ec.message();
    return false;
  }
  std::sort(stale.begin(), stale.end());
  for (const fs::path& p : stale) {
    if (!fs::remove(p, ec) && ec) {
      *error = p.string() + ": cannot remove a stale temporary file: " + ec.message();
      return false;
    }
    removed->push_back(p.filename().string());
  }
  return true;
}

FolderLock::~FolderLock() {
  if (fd_ >= 0) ::close(fd_);  // closing the descriptor releases the flock
}

bool FolderLock::Acquire(const std::string& dir, bool exclusive, std::string* error, bool* in_use) {
  if (in_use != nullptr) *in_use = false;
  const std::string path = dir + "/" + kLockFile;
  // A reader opens an existing lock file only: it never creates files in a folder it reads.
  const int fd = exclusive ? ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644)
                           : ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) {
    if (!exclusive && errno == ENOENT) return true;  // no writer ever locked it: nobody is writing
    *error = path + ": cannot open: " + std::strerror(errno);
    return false;
  }
  if (::flock(fd, (exclusive ? LOCK_EX : LOCK_SH) | LOCK_NB) != 0) {
    const int e = errno;
    char buf[32] = {0};
    const ssize_t n = ::pread(fd, buf, sizeof buf - 1, 0);
    ::close(fd);
    if (e == EWOULDBLOCK) {
      if (in_use != nullptr) *in_use = true;
      std::string pid = n > 0 ? std::string(buf, static_cast<size_t>(n)) : std::string("?");
      while (!pid.empty() && (pid.back() == '\n' || pid.back() == ' ')) pid.pop_back();
      *error = dir + ": in use by vsplan process " + (pid.empty() ? "?" : pid) + " (lock " + path +
               "); nothing changed";
    } else {
      *error = path + ": cannot lock: " + std::strerror(e);
    }
    return false;
  }
  if (exclusive) {
    const std::string pid = std::to_string(::getpid()) + "\n";
    if (::ftruncate(fd, 0) != 0 || ::pwrite(fd, pid.data(), pid.size(), 0) != static_cast<ssize_t>(pid.size())) {
      // The lock holds regardless; only the name in a second process's message would be missing.
    }
  }
  if (fd_ >= 0) ::close(fd_);
  fd_ = fd;
  return true;
}

}  // namespace vsplan
