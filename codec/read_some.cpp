#include "codec/read_some.h"

#include <unistd.h>

#include <cerrno>

namespace fba::codec {

std::size_t read_some(std::FILE* file, void* buffer, std::size_t size, bool* failed) {
  *failed = false;
  if (size == 0) return 0;
  const int fd = fileno(file);
  if (fd < 0) {  // not backed by a descriptor (fmemopen ...): stdio it is
    const std::size_t got = std::fread(buffer, 1, size, file);
    *failed = got == 0 && std::ferror(file);
    return got;
  }
  for (;;) {
    const ssize_t got = ::read(fd, buffer, size);
    if (got >= 0) return static_cast<std::size_t>(got);
    if (errno == EINTR) continue;
    *failed = true;
    return 0;
  }
}

}  // namespace fba::codec
