// Whole-file reads for the text readers of player/io (VRML, FDP sidecars).
#include "player/io/text_file.h"

#include <fstream>
#include <sstream>

namespace fba::player {

Status read_text_file(const std::string& path, std::string* out) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return Status::error(Errc::kIoError, path + ": cannot open");
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) return Status::error(Errc::kIoError, path + ": read error");
  *out = ss.str();
  return Status::success();
}

}  // namespace fba::player
