// fbaplayer eval --body BODY [--bap-convention C] [--json]: each BAP alone at
// +-a quarter turn measured on the posed body (fba/body/body_eval.h), mirror
// twins, and the H-Anim joints the body lacks.
#include <cmath>
#include <cstdio>

#include <glm/geometric.hpp>

#include "fba/body/body_eval.h"
#include "fba/body/hanim.h"
#include "player/cli/cli.h"
#include "player/cli/cli_args.h"
#include "player/cli/cli_body_options.h"
#include "player/cli/cli_common.h"

namespace fba::player {

int cli_eval_body(const Args& args) {
  constexpr const char* kUsage =
      "usage: fbaplayer eval --body BODY [--bap-convention visage|greta|vreng] [--json]\n"
      "  For every rotation BAP: alone at +-a quarter turn, the rotation of its joint measured on the\n"
      "  posed body (axis * angle) against the convention's axis * value; mirror twins on the skeleton;\n"
      "  the H-Anim joints the body lacks (their BAPs act on the nearest present ancestor).\n"
      "  Exit code 0 when every row is ok, 1 otherwise.\n";
  ParsedArgs a;
  if (int code = 0; !parse_command(args, with_body_options({{"json", false}}, kOptBody | kOptConvention), kUsage, 0, 0, {"body"}, &a, &code))
    return code;
  BodyOptions opt;
  if (Status s = parse_body_options(a, &opt); !s.ok()) return report_usage_error(s);
  Body body;
  std::vector<std::string> notes;
  if (Status s = load_body(opt.body, &body, &notes); !s.ok()) return report_error(s);
  BodyEval ev;
  if (Status s = evaluate_body(body, opt.convention, &ev); !s.ok()) return report_error(s);
  int failed = 0;
  for (const auto& r : ev.rows) failed += !r.ok;
  for (const auto& m : ev.mirror) failed += !m.ok;
  const double deg = 180.0 / 3.14159265358979323846;
  if (a.has("json")) {
    std::printf("{\"convention\":\"%s\",\"rows\":[\n", to_string(opt.convention));
    for (std::size_t i = 0; i < ev.rows.size(); ++i) {
      const auto& r = ev.rows[i];
      std::printf("{\"bap\":%d,\"name\":\"%s\",\"joint\":\"%s\",\"value\":%d,\"expected\":[%.6g,%.6g,%.6g],\"measured\":[%.6g,%.6g,%.6g],\"ok\":%s}%s\n",
                  r.bap, bap_name(r.bap).c_str(), body.joints[static_cast<std::size_t>(r.joint)].name.c_str(), r.value, r.expected.x,
                  r.expected.y, r.expected.z, r.measured.x, r.measured.y, r.measured.z, r.ok ? "true" : "false",
                  i + 1 < ev.rows.size() ? "," : "");
    }
    std::printf("],\"mirror\":[\n");
    for (std::size_t i = 0; i < ev.mirror.size(); ++i)
      std::printf("{\"left\":%d,\"right\":%d,\"error_m\":%.6g,\"ok\":%s}%s\n", ev.mirror[i].left, ev.mirror[i].right, ev.mirror[i].error,
                  ev.mirror[i].ok ? "true" : "false", i + 1 < ev.mirror.size() ? "," : "");
    std::printf("],\"missing\":[");
    for (std::size_t i = 0; i < ev.missing.size(); ++i) std::printf("%s\"%s\"", i ? "," : "", hanim_joint(ev.missing[i]).name);
    std::printf("]}\n");
    return failed ? 1 : 0;
  }
  std::printf("body %s, convention %s: %zu BAP rows, %zu mirror pairs\n", body.name.c_str(), to_string(opt.convention), ev.rows.size(), ev.mirror.size());
  std::printf("%4s  %-28s %-20s %8s  %-24s %-24s %s\n", "BAP", "name", "acts on", "deg", "expected axis*deg", "measured axis*deg", "ok");
  for (const auto& r : ev.rows) {
    char e[64], m[64];
    std::snprintf(e, sizeof e, "%6.1f %6.1f %6.1f", r.expected.x * deg, r.expected.y * deg, r.expected.z * deg);
    std::snprintf(m, sizeof m, "%6.1f %6.1f %6.1f", r.measured.x * deg, r.measured.y * deg, r.measured.z * deg);
    std::printf("%4d  %-28s %-20s %8.1f  %-24s %-24s %s\n", r.bap, bap_name(r.bap).c_str(), body.joints[static_cast<std::size_t>(r.joint)].name.c_str(),
                r.value * 1e-5 * deg, e, m, r.ok ? "ok" : "WRONG");
  }
  std::printf("mirror twins (left at +0.6 rad, right mirrored): ");
  double worst = 0.0;
  for (const auto& mr : ev.mirror) worst = std::max(worst, mr.error);
  int mirror_bad = 0;
  for (const auto& mr : ev.mirror) mirror_bad += !mr.ok;
  std::printf("%zu pairs, largest joint mismatch %.3g mm, %d over 1 mm\n", ev.mirror.size(), worst * 1000.0, mirror_bad);
  for (const auto& mr : ev.mirror)
    if (!mr.ok) std::printf("  %d/%d: %.3g mm\n", mr.left, mr.right, mr.error * 1000.0);
  std::printf("joints the body lacks (%zu):", ev.missing.size());
  for (int h : ev.missing) std::printf(" %s", hanim_joint(h).name);
  std::printf("\n%d failed\n", failed);
  return failed ? 1 : 0;
}

}  // namespace fba::player
