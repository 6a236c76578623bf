#include "bench/files.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>

namespace vsplan {

namespace fs = std::filesystem;

namespace {
constexpr const char* kTemporaryTag = ".vsplan-tmp-";
}  // namespace

std::string TemporaryPath(const std::string& path) { return path + kTemporaryTag + std::to_string(::getpid()); }

long TemporaryOwner(const std::string& name) {
  const size_t at = name.rfind(kTemporaryTag);
  if (at == std::string::npos || at == 0) return -1;
  const std::string pid = name.substr(at + std::strlen(kTemporaryTag));
  if (pid.empty() || pid.size() > 9 || pid.find_first_not_of("0123456789") != std::string::npos) return -1;
  return std::stol(pid);
}

bool IsTemporaryOf(const std::string& name, const std::string& base) {
  return name.size() > base.size() && name.compare(0, base.size(), base) == 0 &&
         name.compare(base.size(), std::strlen(kTemporaryTag), kTemporaryTag) == 0 && TemporaryOwner(name) >= 0 &&
         name.rfind(kTemporaryTag) == base.size();
}

AtomicFile::AtomicFile(const std::string& path) : path_(path), tmp_(TemporaryPath(path)) {
  f_ = std::fopen(tmp_.c_str(), "wb");
  if (f_ == nullptr) write_errno_ = errno;
}

AtomicFile::~AtomicFile() {
  if (f_ != nullptr) {
    std::fclose(f_);
    std::remove(tmp_.c_str());
  }
}

void AtomicFile::Write(const std::string& s) {
  if (f_ != nullptr && !s.empty() && std::fwrite(s.data(), 1, s.size(), f_) != s.size()) {
    if (!failed_) write_errno_ = errno;
    failed_ = true;
  }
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
    *error = path_ + ": cannot open '" + tmp_ + "' for writing: " + std::strerror(write_errno_);
    return false;
  }
  errno = write_errno_;
  bool ok = !failed_ && std::fflush(f_) == 0 && ::fsync(::fileno(f_)) == 0;
  int e = errno;
  const bool closed = std::fclose(f_) == 0;
  if (ok && !closed) e = errno;
  ok = closed && ok;
  f_ = nullptr;
  if (ok && std::rename(tmp_.c_str(), path_.c_str()) != 0) {
    ok = false;
    e = errno;
  }
  if (!ok) {
    *error = path_ + ": write failed" + (e != 0 ? std::string(": ") + std::strerror(e) : std::string());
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
