// fbaplayer body IN [--write OUT.glb] [--bap-convention C]: describe a skinned
// body (a body .glb, or a MakeHuman folder with base.obj, default.mhskel and
// default_weights.mhw, imported in the H-Anim neutral posture) and optionally
// write it as a body .glb (player/io/body_gltf.h).
#include <cstdio>
#include <filesystem>

#include "fba/body/body_head.h"
#include "fba/body/body_rig.h"
#include "fba/body/hanim.h"
#include "player/cli/cli.h"
#include "player/cli/cli_args.h"
#include "player/cli/cli_body_options.h"
#include "player/cli/cli_common.h"
#include "player/io/body_gltf.h"
#include "player/io/body_makehuman.h"
#include "player/io/gltf_face.h"

namespace fba::player {

Status load_body(const std::string& path, Body* body, std::vector<std::string>* notes) {
  if (std::filesystem::is_directory(path)) return import_makehuman(path, body, notes);
  return read_gltf_body(path, body, notes);
}

int cli_body(const Args& args) {
  constexpr const char* kUsage =
      "usage: fbaplayer body IN [--place] [--write OUT.glb] [--head HEAD.glb] [--bap-convention visage|greta|vreng]\n"
      "  IN: a body .glb, or a MakeHuman folder (base.obj, default.mhskel, default_weights.mhw)\n"
      "  Lists the skeleton (H-Anim joints), meshes and the H-Anim joints the body lacks\n"
      "  (their BAPs act on the nearest ancestor it has).\n"
      "  --place: place the head's missing feature points by geometry (stored by --write);\n"
      "  --head HEAD.glb: write the head (skin part, eyes, teeth, tongue, FPs) as a face .glb.\n";
  ParsedArgs a;
  if (int code = 0; !parse_command(args, with_body_options({{"write", true}, {"place", false}, {"head", true}}, kOptConvention), kUsage, 1, 1, {}, &a, &code))
    return code;
  BodyOptions opt;
  if (Status s = parse_body_options(a, &opt); !s.ok()) return report_usage_error(s);
  Body body;
  std::vector<std::string> notes;
  if (Status s = load_body(a.positional[0], &body, &notes); !s.ok()) return report_error(s);
  for (const auto& n : notes) std::printf("note: %s\n", n.c_str());
  BodyRig rig;
  if (Status s = rig.init(body, opt.convention, BapUnits{}); !s.ok()) return report_error(s);
  std::printf("body %s: %zu joints, %zu meshes\n", body.name.c_str(), body.joints.size(), body.meshes.meshes.size());
  for (const auto& m : body.meshes.meshes)
    std::printf("  mesh %-12s %-12s %6zu vertices %6zu triangles\n", m.name.c_str(), to_string(m.role), m.positions.size(), m.triangles.size());
  std::printf("joints (name, parent, centre in m):\n");
  for (const auto& j : body.joints)
    std::printf("  %-22s %-22s %8.4f %8.4f %8.4f\n", j.name.c_str(),
                j.parent >= 0 ? body.joints[static_cast<std::size_t>(j.parent)].name.c_str() : "-", j.centre.x, j.centre.y, j.centre.z);
  std::printf("H-Anim joints with BAPs the body lacks (-> joint that takes their BAPs, %s):\n", to_string(opt.convention));
  for (int h : rig.missing_joints()) {
    const int t = rig.target_joint(h);
    std::printf("  %-22s -> %s\n", hanim_joint(h).name, t >= 0 ? body.joints[static_cast<std::size_t>(t)].name.c_str() : "(ignored)");
  }
  if (a.has("place")) {
    PlacementReport report;
    if (Status s = place_body_fps(&body, &report); !s.ok()) return report_error(s);
    for (const auto& n : report.notes) std::printf("note: head: %s\n", n.c_str());
    std::printf("head feature points placed by geometry: %zu\n", report.placed.size());
    for (const auto& p : report.placed) {
      const glm::vec3 q = body.meshes.fp_position(p.id);
      std::printf("  %-5s %8.4f %8.4f %8.4f  %s\n", to_string(p.id).c_str(), q.x, q.y, q.z, p.rule.c_str());
    }
  }
  if (a.has("head")) {
    BodyHead head;
    if (Status s = extract_body_head(body, &head); !s.ok()) return report_error(s);
    if (Status s = write_gltf_face(head.face, *a.get("head")); !s.ok()) return report_error(s);
    std::printf("wrote %s (head: %zu skin vertices)\n", a.get("head")->c_str(), head.face.meshes[0].positions.size());
  }
  std::printf("extension BAPs the body defines (%zu):", body.extension_baps.size());
  for (const auto& e : body.extension_baps)
    std::printf(" %d -> %s (%.3g %.3g %.3g)", e.bap, body.joints[static_cast<std::size_t>(e.joint)].name.c_str(), e.axis.x, e.axis.y, e.axis.z);
  std::printf("\n");
  if (a.has("write")) {
    if (Status s = write_gltf_body(body, *a.get("write")); !s.ok()) return report_error(s);
    std::printf("wrote %s\n", a.get("write")->c_str());
  }
  return 0;
}

}  // namespace fba::player
