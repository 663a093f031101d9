// fbaplayer conform DIR: decode every stream of DIR and compare it with its
// reference decode; animate every stream on a face and check it stays sane.
#include <cstdio>

#include "fba/body/body_rig.h"
#include "fba/mapping/build_rig.h"
#include "fba/rig/rig.h"
#include "player/cli/cli.h"
#include "player/cli/cli_args.h"
#include "player/cli/cli_body_options.h"
#include "player/cli/cli_common.h"
#include "player/playback/conform.h"
#include "player/io/face_io.h"
#include "player/playback/body_check.h"

namespace fba::player {
namespace {

constexpr const char* kUsage =
    "usage: fbaplayer conform DIR [--face FACE] [--no-animate] [--junit OUT.xml]\n"
    "  For every stream in DIR or DIR/streams (.fba, .fap) with a reference decode\n"
    "  (NAME.fap / NAME.bap in expected/ beside the streams, or next to an .fba),\n"
    "  decodes it and compares frame by frame, value by value. Every stream is also\n"
    "  animated on FACE (default: the bundled Song face) and checked: no flipped\n"
    "  triangle, no exploded vertex. One line per stream, then 'N passed, M failed'.\n"
    "  Exit code 0 when all pass, 1 when any fails, 2 on bad arguments.\n"
    "  --junit OUT.xml   also write a JUnit report for CI systems\n"
    "  --no-animate      only compare decodes\n"
    "  --body BODY       body for the streams' BAPs (default: the bundled MakeHuman body): every\n"
    "                    frame skinned, no NaN, no vertex 0.5 m beyond the neutral body's box\n"
    "  --bap-convention C  BAP axes and order on the body: visage (default), greta or vreng\n"
    "                    (the streams are .fba: their BAPs are always in MPEG-4 units)\n";

}  // namespace

int cli_conform(const Args& args) {
  ParsedArgs a;
  const std::vector<OptionSpec> specs = {{"face", true}, {"fdp", true}, {"junit", true}, {"no-animate", false}};
  if (int code = 0; !parse_command(args, with_body_options(specs, kOptBody | kOptConvention), kUsage, 1, 1, {}, &a, &code))
    return code;
  BodyOptions body_options;
  if (Status s = parse_body_options(a, &body_options); !s.ok()) return report_usage_error(s);
  const std::string dir = a.positional[0];
  std::vector<ConformCase> cases;
  if (Status s = find_conform_cases(dir, &cases); !s.ok()) return report_error(Status::error(Errc::kInvalidArgument, s.message));
  if (cases.empty()) return report_error(Status::error(Errc::kInvalidArgument, dir + ": no .fba or .fap streams"));

  Face face;
  Rig rig;
  const bool animate = !a.has("no-animate");
  if (animate) {
    FaceLoadOptions options;
    options.fdp_path = a.get_or("fdp", "");
    const std::string face_path = a.get_or("face", default_face_path());
    if (Status s = load_face(face_path, options, &face); !s.ok()) return report_error(s);
    if (Status s = build_rig(face, RigOptions{}, &rig); !s.ok()) return report_error(s);
    std::printf("face: %s\n", face_path.c_str());
  }
  Body body;
  BodyRig body_rig;
  if (animate) {
    BapStreamUnits units;  // .fba streams: MPEG-4 units
    if (Status s = load_body_rig(body_options, nullptr, &body, &body_rig, &units); !s.ok()) return report_error(s);
    std::printf("body: %s (%s)\n", body_options.body.empty() ? default_body_path().c_str() : body_options.body.c_str(),
                to_string(body_options.convention));
  }

  std::vector<ConformResult> results;
  int passed = 0;
  for (const ConformCase& c : cases) {
    ConformResult r = run_conform_case(c, animate ? &face : nullptr, animate ? &rig : nullptr);
    std::string what;
    if (r.decode_checked) what = "decode";
    if (r.animate_checked) what += what.empty() ? "animation" : " + animation";
    if (animate) {
      const BodyCheck b = check_body_stream(c.stream, body_rig);
      if (b.checked) what += " + body";
      if (b.checked && !b.ok && r.message == "ok") r.message = b.message;
    }
    if (what.empty()) what = "nothing to check";
    if (r.passed()) {
      ++passed;
      std::printf("ok    %-45s %6lld frames  (%s)\n", c.name.c_str(), (long long)r.frames, what.c_str());
    } else {
      std::printf("FAIL  %-45s %s\n", c.name.c_str(), r.message.c_str());
    }
    std::fflush(stdout);
    results.push_back(std::move(r));
  }
  const int failed = static_cast<int>(results.size()) - passed;
  std::printf("%d passed, %d failed\n", passed, failed);
  if (auto junit = a.get("junit")) {
    if (Status s = write_junit(*junit, dir, results); !s.ok()) return report_error(s);
  }
  return failed ? 1 : 0;
}

}  // namespace fba::player
