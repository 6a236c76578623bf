// Files written whole or not at all: a temporary name, fsync, rename, fsync of the folder.
#pragma once

#include <cstdio>
#include <string>

namespace vsplan {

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

}  // namespace vsplan
