#include "player/stream_kind.h"

#include <cctype>
#include <cerrno>
#include <cstdio>
#include <cstring>

namespace fba::player {

Status detect_stream_kind(const std::string& path, StreamKind* kind) {
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) return Status::error(Errc::kIoError, path + ": cannot open: " + std::strerror(errno));
  unsigned char buf[4096];
  const size_t n = std::fread(buf, 1, sizeof buf, f);
  std::fclose(f);
  if (n == 0) return Status::error(Errc::kTruncated, path + ": empty file");
  if (n >= 3 && buf[0] == 0 && buf[1] == 0 && buf[2] == 1) {
    *kind = StreamKind::kFbaBinary;
    return Status::success();
  }
  // Skip blank and comment lines, then look at the first character of the version.
  size_t i = 0;
  while (i < n) {
    while (i < n && std::isspace(buf[i])) ++i;
    if (i < n && buf[i] == '#') {
      while (i < n && buf[i] != '\n') ++i;
      continue;
    }
    break;
  }
  if (i < n && buf[i] == '2') {
    *kind = StreamKind::kFapText;
    return Status::success();
  }
  if (i < n && buf[i] == '3') {
    *kind = StreamKind::kBapText;
    return Status::success();
  }
  return Status::error(Errc::kSyntax, path + ": not a FAP (2.x), BAP (3.x) or binary FBA stream");
}

}  // namespace fba::player
