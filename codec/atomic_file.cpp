#include "codec/atomic_file.h"

#include <atomic>
#include <cerrno>
#include <cstring>
#include <unistd.h>

namespace fba::codec {

AtomicFile::~AtomicFile() { abandon(); }

Status AtomicFile::open(const std::string& path) {
  abandon();
  static std::atomic<unsigned> counter{0};  // unique temp names within the process
  path_ = path;
  temp_path_ = path + ".tmp-" + std::to_string(::getpid()) + "-" + std::to_string(counter++);
  file_ = std::fopen(temp_path_.c_str(), "wb");
  if (!file_)
    return Status::error(Errc::kIoError, path + ": cannot create: " + std::strerror(errno));
  failed_ = false;
  return Status::success();
}

void AtomicFile::write(const void* data, size_t size) {
  if (!file_ || failed_ || size == 0) return;
  if (std::fwrite(data, 1, size, file_) != size) failed_ = true;
}

Status AtomicFile::commit() {
  if (!file_) return Status::error(Errc::kIoError, path_ + ": not open");
  const bool flush_failed = std::fflush(file_) != 0 || std::ferror(file_);
  const bool close_failed = std::fclose(file_) != 0;
  file_ = nullptr;
  if (failed_ || flush_failed || close_failed) {
    const int err = errno;
    std::remove(temp_path_.c_str());
    return Status::error(Errc::kIoError, path_ + ": write failed: " + std::strerror(err));
  }
  if (std::rename(temp_path_.c_str(), path_.c_str()) != 0) {
    const int err = errno;
    std::remove(temp_path_.c_str());
    return Status::error(Errc::kIoError, path_ + ": cannot rename into place: " + std::strerror(err));
  }
  temp_path_.clear();
  return Status::success();
}

void AtomicFile::abandon() {
  if (file_) {
    std::fclose(file_);
    file_ = nullptr;
  }
  if (!temp_path_.empty()) {
    std::remove(temp_path_.c_str());
    temp_path_.clear();
  }
}

}  // namespace fba::codec
