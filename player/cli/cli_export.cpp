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
#include "player/cli/cli_outputs.h"
#include "player/io/face_io.h"
#include "player/gltf/html_viewer.h"
#include "player/gltf/gltf_export.h"
#include "player/playback/playback.h"

namespace fba::player {
namespace {

constexpr const char* kUsage =
    "usage: fbaplayer export IN --face FACE -o OUT.glb|OUT.gltf [options]\n"
    "  Writes the face, its rig and the stream's animation as a glTF 2.0 file: the\n"
    "  rig's displacement fields as named morph targets (weights within [0, 1]: a\n"
    "  signed field is a '<name>' and a '<name>_neg' target), the head, jaw and\n"
    "  eyeball joints as a skin, and an animation (named after IN) at the stream's\n"
    "  frame rate. IN: .fap or .fba. OUT appears only when everything succeeded.\n"
    "options:\n"
    "  --face FACE      face .glb/.gltf/.obj/.off/.wrl (default: the bundled Song face)\n"
    "  --fdp FILE       sidecar feature points for the face (.json or Xface .fdp)\n"
    "  -o, --output OUT output file; .glb (binary) or .gltf (JSON, embedded buffer)\n"
    "  --frames A:B     only output frames A..B (inclusive; A: or :B open-ended)\n"
    "  --fps F          resample to F keys per second (FAP values interpolated linearly)\n"
    "  --baked          one morph target per frame (evaluated positions), no skin:\n"
    "                   for tools without skinning; much larger\n"
    "  --no-animation   just the rigged face (named morph targets and joints); IN may be omitted\n"
    "  --html           also write OUT's name with .html: a page that plays the file in a\n"
    "                   browser, offline (three.js and the model inside; play/pause, time slider)\n"
    "  --audio FILE     with --html: the sound track the page plays in sync (linked, not copied)\n"
    "  --threejs DIR    with --html: the npm package three to embed (default: $FBA_THREEJS_DIR,\n"
    "                   else the source tree's tests/threejs/node_modules/three)\n"
    "  --skip-existing  do nothing when OUT (and with --html its page) exists (each appears only complete)\n"
    "checked viewers (tests/test_gltf_*.cpp, every CI run): Blender 3.4 (Debian 12; import,\n"
    "  shape keys + armature evaluated: every vertex within 1e-4 of the head's size of the\n"
    "  player), three.js r170 in headless Chromium (silhouettes and normals inside the face\n"
    "  against our renderer; the --html page loads, plays and shows the face), the Khronos\n"
    "  glTF validator (no errors or warnings).\n";

}  // namespace

int cli_export(const Args& args) {
  // -o X.bvh, --body or a BAP option (--bap, --bap-convention, --bap-dialect): the body
  // motion as BVH or a skinned glTF (player/cli_export_body.cpp).
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& s = args[i];
    const std::string v = (s == "-o" || s == "--output") && i + 1 < args.size() ? args[i + 1]
                          : s.rfind("--output=", 0) == 0                         ? s.substr(9)
                                                                                  : "";
    if (s == "--body" || s.rfind("--body=", 0) == 0 || s.rfind("--bap", 0) == 0 || (v.size() > 4 && v.compare(v.size() - 4, 4, ".bvh") == 0))
      return cli_export_body(args);
  }
  ParsedArgs a;
  const std::vector<OptionSpec> specs = {
      {"face", true}, {"fdp", true}, {"output", true, "o"}, {"frames", true},
      {"fps", true},  {"baked", false}, {"no-animation", false}, {"html", false}, {"audio", true},
      {"threejs", true}, skip_existing_option(),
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
    return report_usage_error(Status::error(Errc::kInvalidArgument, "--baked needs the animation (drop --no-animation)"));
  const bool html = a.has("html");
  if (!html && (a.has("audio") || a.has("threejs")))
    return report_usage_error(Status::error(Errc::kInvalidArgument, "--audio and --threejs go with --html"));
  if (auto audio = a.get("audio"); audio && !std::filesystem::is_regular_file(*audio))
    return report_error(Status::error(Errc::kIoError, *audio + ": cannot open (no such file)"));
  HtmlViewerOptions viewer;
  if (html) {
    viewer.three_dir = a.get_or("threejs", find_threejs());
    if (viewer.three_dir.empty() || !std::filesystem::is_regular_file(viewer.three_dir + "/build/three.module.min.js"))
      return report_error(Status::error(
          Errc::kIoError, (viewer.three_dir.empty() ? std::string("--html") : viewer.three_dir) +
                              ": three.js not found (npm ci --prefix tests/threejs, or --threejs DIR of the npm package three)"));
  }
  {
    const std::string ext = std::filesystem::path(out_path).extension().string();
    if (ext != ".glb" && ext != ".gltf" && ext != ".GLB" && ext != ".GLTF")
      return report_usage_error(Status::error(Errc::kInvalidArgument, out_path + ": the output must end in .glb or .gltf"));
  }
  if (skip_existing(a, animate ? a.positional[0] : a.get_or("face", "the bundled face"),
                    {out_path, html ? std::filesystem::path(out_path).replace_extension(".html").string() : ""}))
    return 0;
  std::int64_t first = 0, last = std::numeric_limits<std::int64_t>::max();
  if (auto f = a.get("frames")) {
    if (Status s = parse_frame_range(*f, &first, &last); !s) return report_usage_error(s);
  }
  double fps = 0.0;
  if (Status s = parse_double_option(a, "fps", &fps); !s) return report_usage_error(s);
  if (a.has("fps") && !(fps > 0.0 && fps <= 1000.0))
    return report_usage_error(Status::error(Errc::kInvalidArgument, "option --fps must be in (0, 1000], got '" + *a.get("fps") + "'"));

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
  std::size_t targets = 0;
  if (Status s = write_gltf_export(face, rig, animate ? &animation : nullptr, options, out_path, &targets); !s)
    return report_error(s);
  std::error_code ec;
  const auto size = std::filesystem::file_size(out_path, ec);
  if (animate)
    std::printf("%s: %zu keys at %g fps, %zu morph targets%s, %.1f KiB\n", out_path.c_str(), animation.poses.size(),
                animation.frame_rate, targets, baked ? " (baked)" : "", ec ? 0.0 : double(size) / 1024.0);
  else
    std::printf("%s: rigged face, %zu morph targets, %.1f KiB\n", out_path.c_str(), targets,
                ec ? 0.0 : double(size) / 1024.0);
  if (html) {
    const std::filesystem::path html_path = std::filesystem::path(out_path).replace_extension(".html");
    viewer.model_path = out_path;
    viewer.title = animate ? animation.name : std::filesystem::path(out_path).stem().string();
    if (auto audio = a.get("audio")) {
      const std::filesystem::path base = std::filesystem::absolute(html_path).parent_path();
      viewer.audio_url = std::filesystem::absolute(*audio).lexically_relative(base).generic_string();
      if (viewer.audio_url.empty()) viewer.audio_url = std::filesystem::absolute(*audio).generic_string();
    }
    if (Status s = write_html_viewer(viewer, html_path.string()); !s) return report_error(s);
    std::printf("%s: viewer page (open it in a browser)\n", html_path.c_str());
  }
  return 0;
}

}  // namespace fba::player
