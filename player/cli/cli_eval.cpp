// fbaplayer eval FACE [--json] [--variant corrected|paper] [--extremes]: the FAP
// fidelity table of issue 6 (fba/eval/fap_fidelity.h).
#include <cmath>
#include <cstdio>
#include <string>

#include "fba/eval/fap_fidelity.h"
#include "fba/mapping/build_rig.h"
#include "fba/rig/rig.h"
#include "player/cli/cli.h"
#include "player/cli/cli_args.h"
#include "player/cli/cli_common.h"
#include "player/io/face_io.h"

namespace fba::player {
namespace {

constexpr const char* kUsage =
    "usage: fbaplayer eval FACE [--json] [--variant corrected|paper] [--extremes]\n"
    "  Moves every FAP 3..68 alone to +v and -v (v = a quarter of its default I range,\n"
    "  I max x QP FAPU; + only for unidirectional FAPs) and measures its feature point:\n"
    "  target = v x FAPU along the FAP's axis, moved = the FP's displacement along it,\n"
    "  cosine = direction cosine with the axis (model units); rotations in radians.\n"
    "  ok: within 10% (rotations 5%) and cosine >= 0.95.\n"
    "  --json      one object per FAP and sign: {\"fap\":N,\"name\":..,\"fp\":\"x.y\",\"value\":v,\n"
    "              \"target\":t,\"moved\":m,\"cosine\":c,\"ok\":true,\"muscle_share\":s,\n"
    "              \"drive\":[{\"field\":..,\"muscle\":b,\"share\":s,\"off_axis\":o}],\"drive_note\":..},\n"
    "              as a JSON array; drive_note: the fields and, in brackets, why a muscle\n"
    "              was not used (\"deform_2.4_x_w2 [risorius_l folds a triangle ...]\");\n"
    "              rows the face cannot show: \"ok\":null and a \"reason\"; muscle_share null\n"
    "              when the FAP is not driven by fields (share: of the FP's on-axis target motion)\n"
    "  --variant   muscle key points: corrected (default) or paper (Tables 1-2 as printed)\n"
    "  --extremes  also check every FAP at its range extremes (flips, exploded vertices)\n";

}  // namespace

int cli_eval(const Args& args) {
  for (const std::string& s : args)  // eval --body BODY: the BAP table on a body (player/cli/cli_eval_body.cpp)
    if (s == "--body" || s.rfind("--body=", 0) == 0) return cli_eval_body(args);
  ParsedArgs a;
  if (int code = 0; !parse_command(args, {{"json", false}, {"variant", true}, {"extremes", false}}, kUsage, 1, 1, {}, &a, &code))
    return code;
  RigOptions options;
  const std::string variant = a.get_or("variant", "corrected");
  if (variant == "paper")
    options.variant = MuscleVariant::kPaper;
  else if (variant != "corrected")
    return report_usage_error(Status::error(Errc::kInvalidArgument, "--variant must be corrected or paper, not '" + variant + "'"));

  Face face;
  std::vector<std::string> warnings;
  if (Status s = load_face(a.positional[0], FaceLoadOptions{}, &face, &warnings); !s) return report_error(s);
  for (const std::string& w : warnings) report_warning(w);
  Rig rig;
  if (Status s = build_rig(face, options, &rig); !s) return report_error(s);
  std::vector<FapFidelityRow> rows;
  if (Status s = evaluate_fap_fidelity(face, rig, &rows); !s) return report_error(s);
  std::vector<ExtremeCheck> extremes;
  if (a.has("extremes"))
    if (Status s = check_fap_extremes(face, rig, &extremes); !s) return report_error(s);

  if (a.has("json")) {
    auto escaped = [](const std::string& in) {
      std::string o;
      for (char c : in) {
        if (c == '"' || c == '\\') o += '\\';
        if (static_cast<unsigned char>(c) >= 0x20) o += c;
      }
      return o;
    };
    auto number = [](double x) {
      if (!std::isfinite(x)) return std::string("null");
      char buf[32];
      std::snprintf(buf, sizeof buf, "%.6g", x);
      return std::string(buf);
    };
    std::printf("[\n");
    for (size_t i = 0; i < rows.size(); ++i) {
      const FapFidelityRow& r = rows[i];
      std::string drive;
      for (const DriveShare& d : r.drive)
        drive += std::string(drive.empty() ? "" : ",") + "{\"field\":\"" + escaped(d.field) + "\",\"muscle\":" +
                 (d.muscle ? "true" : "false") + ",\"share\":" + number(d.share) + ",\"off_axis\":" + number(d.off_axis) + "}";
      std::printf("{\"fap\":%d,\"name\":\"%s\",\"fp\":\"%s\",\"value\":%.6g,\"target\":%.6g,\"moved\":%.6g,"
                  "\"cosine\":%.6g,\"ok\":%s,\"muscle_share\":%s,\"drive\":[%s],\"drive_note\":\"%s\"%s}%s\n",
                  r.fap, fap_info(r.fap).name, to_string(r.fp).c_str(), r.value, r.target, r.moved, r.cosine,
                  !r.shown ? "null" : r.ok ? "true" : "false", number(r.muscle_share).c_str(), drive.c_str(),
                  escaped(r.drive_note).c_str(),
                  r.reason.empty() ? "" : (",\"reason\":\"" + escaped(r.reason) + "\"").c_str(),
                  i + 1 < rows.size() ? "," : "");
    }
    std::printf("]\n");
    return 0;
  }

  std::printf("FAP fidelity on %s (%s key points; model units, rotations in radians)\n", a.positional[0].c_str(),
              to_string(options.variant));
  std::printf("%3s %-22s %-5s %8s %10s %10s %7s %-3s %s\n", "fap", "name", "fp", "value", "target", "moved", "cosine",
              "ok", "note");
  int ok = 0, shown = 0;
  std::string cannot;
  for (const FapFidelityRow& r : rows) {
    if (!r.shown) {
      if (r.value >= 0) cannot += "  " + std::to_string(r.fap) + " " + fap_info(r.fap).name + ": " + r.reason + "\n";
      continue;
    }
    ++shown;
    ok += r.ok;
    // The note: why the row is off, else why its drive uses no muscle (the
    // bracketed parts of the drive note).
    std::string note = r.reason;
    if (note.empty())
      for (size_t at = r.drive_note.find('['); at != std::string::npos; at = r.drive_note.find('[', at + 1)) {
        const size_t end = r.drive_note.find(']', at);
        note += (note.empty() ? "" : " ") + r.drive_note.substr(at, end == std::string::npos ? end : end - at + 1);
      }
    std::printf("%3d %-22s %-5s %8.0f %10.4g %10.4g %7.3f %-3s %s\n", r.fap, fap_info(r.fap).name,
                to_string(r.fp).c_str(), r.value, r.target, r.moved, r.cosine, r.ok ? "yes" : "NO", note.c_str());
  }
  std::printf("%d of %d measured rows ok (%zu rows in all)\n", ok, shown, rows.size());
  if (!cannot.empty()) std::printf("FAPs this face cannot show:\n%s", cannot.c_str());
  if (a.has("extremes")) {
    int bad = 0;
    for (const ExtremeCheck& c : extremes)
      if (!c.ok()) {
        ++bad;
        std::printf("extreme: FAP %d %s at %.0f: %d flipped triangles, max move %.4g (bound %.4g)%s\n", c.fap,
                    fap_info(c.fap).name, c.value, c.flipped, c.max_move, c.bound, c.finite ? "" : ", non-finite");
      }
    std::printf("range extremes: %zu checked, %d bad\n", extremes.size(), bad);
  }
  return 0;
}

}  // namespace fba::player
