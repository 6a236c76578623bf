// Files written whole or not at all: a temporary name, fsync, rename, fsync of the folder.
#pragma once

#include <cstdio>
#include <string>

namespace vsplan {

// The temporary name of `path` while it is written: `path.vsplan-tmp-PID`, a name no user picks, so that an
// output folder's check (bench/output_dir.h) never takes a user's file for one of vsplan's temporaries.
std::string TemporaryPath(const std::string& path);

// True when `name` is `base.vsplan-tmp-PID` (PID: decimal digits), the temporary of file `base`.
bool IsTemporaryOf(const std::string& name, const std::string& base);

// The PID of a temporary name `X.vsplan-tmp-PID`, or -1 when `name` is not one.
long TemporaryOwner(const std::string& name);

// A file written under a temporary name (TemporaryPath) and renamed onto `path` by Commit (after fflush and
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
  int write_errno_ = 0;  // errno of the failed open or of the first failed write
};

// fsync of a folder (after a rename or a create in it); best effort.
void SyncFolder(const std::string& dir);

// Writes `text` to `path` through TemporaryPath(path), fsync and rename.
bool WriteFileAtomically(const std::string& path, const std::string& text, std::string* error);

}  // namespace vsplan
