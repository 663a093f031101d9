// fbaplayer export IN --face FACE -o OUT.glb: a FAP stream as a glTF 2.0 animation.
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <string>
#include <system_error>

#include "fba/rig.h"
#include "player/cli.h"
#include "player/cli_args.h"
#include "player/face_io.h"
#include "player/gltf_export.h"
#include "player/playback.h"

namespace fba::player {
namespace {

constexpr const char* kUsage =
    "usage: fbaplayer export IN --face FACE -o OUT.glb|OUT.gltf [options]\n"
    "  Writes the face, its rig and the stream's animation as a glTF 2.0 file: the\n"
    "  rig's displacement fields as named morph targets, the head, jaw and eyeball\n"
    "  joints as a skin, and an animation (named after IN) at the stream's frame\n"
    "  rate. IN: .fap or .fba. OUT appears only when everything succeeded.\n"
    "options:\n"
    "  --face FACE      face .glb/.gltf/.obj/.off/.wrl (default: the bundled Song face)\n"
    "  --fdp FILE       sidecar feature points for the face (.json or Xface .fdp)\n"
    "  -o, --output OUT output file; .glb (binary) or .gltf (JSON, embedded buffer)\n"
    "  --frames A:B     only output frames A..B (inclusive; A: or :B open-ended)\n"
    "  --fps F          resample to F keys per second (FAP values interpolated linearly)\n"
    "  --baked          one morph target per frame (evaluated positions), no skin:\n"
    "                   for tools without skinning; much larger\n"
    "  --no-animation   just the rigged face (named morph targets and joints); IN may be omitted\n";

// Output frame range A:B, inclusive; open ends as "A:" / ":B".
Status parse_frames(const std::string& text, std::int64_t* first, std::int64_t* last) {
  const std::size_t colon = text.find(':');
  const Status bad = Status::error(Errc::kInvalidArgument, "option --frames needs A:B (frame numbers, A <= B), got '" + text + "'");
  if (colon == std::string::npos) return bad;
  auto number = [](const std::string& s, std::int64_t fallback, std::int64_t* out) {
    if (s.empty()) {
      *out = fallback;
      return true;
    }
    char* end = nullptr;
    errno = 0;
    const long long v = std::strtoll(s.c_str(), &end, 10);
    if (*end != '\0' || errno != 0 || v < 0) return false;
    *out = v;
    return true;
  };
  if (!number(text.substr(0, colon), 0, first) ||
      !number(text.substr(colon + 1), std::numeric_limits<std::int64_t>::max(), last) || *first > *last)
    return bad;
  return Status::success();
}

// The bundled Song face: beside an installed binary (../share/fba/faces), else
// in the samples/ of the checkout the binary was built in.
std::string default_face() {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (ec) return "samples/faces/song.glb";
  for (fs::path dir = exe.parent_path(); !dir.empty(); dir = dir.parent_path()) {
    for (const fs::path& candidate : {dir / "share/fba/faces/song.glb", dir / "samples/faces/song.glb"})
      if (fs::is_regular_file(candidate, ec)) return candidate.string();
    if (dir == dir.root_path()) break;
  }
  return "samples/faces/song.glb";
}

}  // namespace

int cli_export(const Args& args) {
  ParsedArgs a;
  const std::vector<OptionSpec> specs = {
      {"face", true}, {"fdp", true}, {"output", true, "o"}, {"frames", true},
      {"fps", true},  {"baked", false}, {"no-animation", false},
  };
  if (Status s = parse_args(args, specs, &a); !s.ok()) {
    std::fputs(kUsage, stderr);
    return report_error(s);
  }
  if (a.has("help")) {
    std::fputs(kUsage, stdout);
    return 0;
  }
  const bool animate = !a.has("no-animation");
  const bool baked = a.has("baked");
  if (a.positional.size() > 1 || (animate && a.positional.size() != 1) || !a.get("output")) {
    std::fputs(kUsage, stderr);
    return 2;
  }
  const std::string out_path = *a.get("output");
  if (baked && !animate)
    return report_error(Status::error(Errc::kInvalidArgument, "--baked needs the animation (drop --no-animation)"));
  {
    const std::string ext = std::filesystem::path(out_path).extension().string();
    if (ext != ".glb" && ext != ".gltf" && ext != ".GLB" && ext != ".GLTF")
      return report_error(Status::error(Errc::kInvalidArgument, out_path + ": the output must end in .glb or .gltf"));
  }
  std::int64_t first = 0, last = std::numeric_limits<std::int64_t>::max();
  if (auto f = a.get("frames")) {
    if (Status s = parse_frames(*f, &first, &last); !s) return report_error(s);
  }
  double fps = 0.0;
  if (Status s = parse_double_option(a, "fps", &fps); !s) return report_error(s);
  if (a.has("fps") && !(fps > 0.0 && fps <= 1000.0))
    return report_error(Status::error(Errc::kInvalidArgument, "option --fps must be in (0, 1000], got '" + *a.get("fps") + "'"));

  // The stream first: a bad stream fails before the (slower) rig build.
  Playback playback;
  if (animate) {
    if (Status s = playback.open(a.positional[0]); !s) return report_error(s);
    if (!(playback.frame_rate() > 0.0 && std::isfinite(playback.frame_rate())))
      return report_error(Status::error(Errc::kInvalidArgument, a.positional[0] + ": frame rate is not positive"));
  }

  FaceLoadOptions face_options;
  face_options.fdp_path = a.get_or("fdp", "");
  const std::string face_path = a.get_or("face", default_face());
  Face face;
  std::vector<std::string> warnings;
  if (Status s = load_face(face_path, face_options, &face, &warnings); !s) return report_error(s);
  for (const std::string& w : warnings) report_warning(w);
  Rig rig;
  if (Status s = build_rig(face, RigOptions{}, &rig); !s) {
    s.message = face_path + ": " + s.message;
    return report_error(s);
  }

  ExportAnimation animation;
  if (animate) {
    animation.name = std::filesystem::path(a.positional[0]).stem().string();
    const double rate = playback.frame_rate();
    KeySampler sampler(rig, rate, a.has("fps") ? fps : rate, &animation);
    FapValues values;
    std::int64_t frame = 0, frames = 0;
    while (playback.next(&values, &frame)) {
      frames = frame + 1;
      if (frame >= first) sampler.push(values);
      if (frame >= last) break;
    }
    for (const std::string& w : playback.warnings()) report_warning(w);
    if (!playback.status().ok()) return report_error(playback.status());
    if (sampler.frames_pushed() == 0) {
      const std::string why = a.has("frames") ? ": --frames " + *a.get("frames") + " selects no frame (the stream has " +
                                                    std::to_string(frames) + ")"
                                              : ": the stream has no frames";
      return report_error(Status::error(Errc::kInvalidArgument, a.positional[0] + why));
    }
  }

  ExportOptions options;
  options.baked = baked;
  if (Status s = write_gltf_export(face, rig, animate ? &animation : nullptr, options, out_path); !s)
    return report_error(s);
  std::error_code ec;
  const auto size = std::filesystem::file_size(out_path, ec);
  if (animate)
    std::printf("%s: %zu keys at %g fps, %zu morph targets%s, %.1f KiB\n", out_path.c_str(), animation.poses.size(),
                animation.frame_rate, baked ? animation.poses.size() : rig.fields.size(), baked ? " (baked)" : "",
                ec ? 0.0 : double(size) / 1024.0);
  else
    std::printf("%s: rigged face, %zu morph targets, %.1f KiB\n", out_path.c_str(), rig.fields.size(),
                ec ? 0.0 : double(size) / 1024.0);
  return 0;
}

}  // namespace fba::player
