#include "bench/files.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>

namespace vsplan {

namespace fs = std::filesystem;

AtomicFile::AtomicFile(const std::string& path) : path_(path), tmp_(path + ".tmp-" + std::to_string(::getpid())) {
  f_ = std::fopen(tmp_.c_str(), "wb");
}

AtomicFile::~AtomicFile() {
  if (f_ != nullptr) {
    std::fclose(f_);
    std::remove(tmp_.c_str());
  }
}

void AtomicFile::Write(const std::string& s) {
  if (f_ != nullptr && !s.empty() && std::fwrite(s.data(), 1, s.size(), f_) != s.size()) failed_ = true;
}

void SyncFolder(const std::string& dir) {
  const int fd = ::open(dir.empty() ? "." : dir.c_str(), O_RDONLY | O_DIRECTORY);
  if (fd >= 0) {
    ::fsync(fd);
    ::close(fd);
  }
}

bool AtomicFile::Commit(std::string* error) {
  if (f_ == nullptr) {
    *error = path_ + ": cannot open '" + tmp_ + "' for writing: " + std::strerror(errno);
    return false;
  }
  bool ok = !failed_ && std::fflush(f_) == 0 && ::fsync(::fileno(f_)) == 0;
  ok = std::fclose(f_) == 0 && ok;
  f_ = nullptr;
  if (!ok || std::rename(tmp_.c_str(), path_.c_str()) != 0) {
    *error = path_ + ": write failed: " + std::strerror(errno);
    std::remove(tmp_.c_str());
    return false;
  }
  SyncFolder(fs::path(path_).parent_path().string());
  return true;
}

bool WriteFileAtomically(const std::string& path, const std::string& text, std::string* error) {
  AtomicFile f(path);
  f.Write(text);
  return f.Commit(error);
}

}  // namespace vsplan
