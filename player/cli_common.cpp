#include "player/cli_common.h"

#include <charconv>
#include <filesystem>
#include <limits>

namespace fba::player {

std::string default_face_path() {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    for (fs::path dir = exe.parent_path(); !dir.empty(); dir = dir.parent_path()) {
      for (const fs::path& candidate : {dir / "share/fba/faces/song.glb", dir / "samples/faces/song.glb"})
        if (fs::is_regular_file(candidate, ec)) return candidate.string();
      if (dir == dir.root_path()) break;
    }
  }
  return "samples/faces/song.glb";
}

Status parse_frame_range(const std::string& text, std::int64_t* first, std::int64_t* last) {
  const Status bad = Status::error(Errc::kInvalidArgument,
                                   "--frames needs A:B (inclusive frame numbers, A <= B), got '" + text + "'");
  const size_t colon = text.find(':');
  if (colon == std::string::npos) return bad;
  auto number = [](const std::string& s, std::int64_t fallback, std::int64_t* out) {
    if (s.empty()) {
      *out = fallback;
      return true;
    }
    auto r = std::from_chars(s.data(), s.data() + s.size(), *out);
    return r.ec == std::errc() && r.ptr == s.data() + s.size() && *out >= 0;
  };
  std::int64_t a = 0, b = 0;
  if (!number(text.substr(0, colon), 0, &a) ||
      !number(text.substr(colon + 1), std::numeric_limits<std::int64_t>::max(), &b) || a > b)
    return bad;
  *first = a;
  *last = b;
  return Status::success();
}

}  // namespace fba::player
