// AtomicFile: write an output file so that a failed run leaves nothing behind.
//
// Data goes to "<path>.tmp-<pid>-<n>" beside the target; commit() flushes,
// closes and renames it over the target; destruction without commit() removes
// the temporary. Readers therefore see either the old file or the complete new one.
#pragma once

#include <cstdio>
#include <string>
#include <string_view>

#include "fba/standard/status.h"

namespace fba::codec {

class AtomicFile {
 public:
  AtomicFile() = default;
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  // Creates the temporary file. Errors: kIoError naming the path.
  Status open(const std::string& path);
  // Appends bytes; errors are sticky and reported by commit().
  void write(const void* data, size_t size);
  void write(std::string_view s) { write(s.data(), s.size()); }
  // The underlying stream, for fprintf-style writers (nullptr before open()).
  std::FILE* file() { return file_; }
  // Flushes, closes and renames into place. Errors: kIoError.
  Status commit();
  // Removes the temporary (also done by the destructor).
  void abandon();

  const std::string& path() const { return path_; }

 private:
  std::FILE* file_ = nullptr;
  std::string path_;
  std::string temp_path_;
  bool failed_ = false;
};

}  // namespace fba::codec
