// fbaplayer export IN --face FACE -o OUT.glb: a FAP stream as a glTF 2.0 animation.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <string>
#include <system_error>
#include <vector>

#include "fba/mapping/build_rig.h"
#include "fba/rig/rig.h"
#include "player/cli/cli.h"
#include "player/cli/cli_args.h"
#include "player/cli/cli_common.h"
#include "player/io/face_io.h"
#include "player/gltf/gltf_export.h"
#include "player/playback/playback.h"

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

}  // namespace

int cli_export(const Args& args) {
  ParsedArgs a;
  const std::vector<OptionSpec> specs = {
      {"face", true}, {"fdp", true}, {"output", true, "o"}, {"frames", true},
      {"fps", true},  {"baked", false}, {"no-animation", false},
  };
  if (int code = 0; !parse_command(args, specs, kUsage, 0, 1, {"output"}, &a, &code)) return code;
  const bool animate = !a.has("no-animation");
  const bool baked = a.has("baked");
  if (animate && a.positional.size() != 1) {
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
    if (Status s = parse_frame_range(*f, &first, &last); !s) return report_error(s);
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
  const std::string face_path = a.get_or("face", default_face_path());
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
