#include "player/cli/cli_common.h"

#include <charconv>
#include <cstdio>
#include <filesystem>
#include <limits>

#include "player/cli/cli.h"

namespace fba::player {

bool parse_command(const std::vector<std::string>& args, const std::vector<OptionSpec>& specs, const char* usage,
                   std::size_t min_positional, std::size_t max_positional, const std::vector<std::string>& required,
                   ParsedArgs* out, int* exit_code) {
  if (Status s = parse_args(args, specs, out); !s) {
    *exit_code = report_usage_error(s);
    std::fputs(usage, stderr);
    return false;
  }
  if (out->has("help")) {
    std::fputs(usage, stdout);
    *exit_code = 0;
    return false;
  }
  bool ok = out->positional.size() >= min_positional && out->positional.size() <= max_positional;
  for (const std::string& name : required) ok = ok && out->has(name);
  if (!ok) {
    std::fputs(usage, stderr);
    *exit_code = 2;
    return false;
  }
  return true;
}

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

std::string default_body_path() {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    for (fs::path dir = exe.parent_path(); !dir.empty(); dir = dir.parent_path()) {
      for (const fs::path& candidate : {dir / "share/fba/bodies/makehuman.glb", dir / "samples/bodies/makehuman.glb"})
        if (fs::is_regular_file(candidate, ec)) return candidate.string();
      if (dir == dir.root_path()) break;
    }
  }
  return "samples/bodies/makehuman.glb";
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

Status parse_size(const std::string& text, int* w, int* h) {
  const auto bad = [&] {
    return Status::error(Errc::kInvalidArgument,
                         "option --size needs WxH (16..8192 each), got '" + text + "'");
  };
  const auto x = text.find_first_of("xX");
  const std::string a = text.substr(0, x), b = x == std::string::npos ? a : text.substr(x + 1);
  auto num = [](const std::string& s, int* out) {
    if (s.empty() || s.size() > 5 || s.find_first_not_of("0123456789") != std::string::npos) return false;
    *out = std::stoi(s);
    return *out >= 16 && *out <= 8192;
  };
  if (!num(a, w) || !num(b, h)) return bad();
  return Status::success();
}

}  // namespace fba::player
