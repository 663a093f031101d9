// fbaplayer export IN [--body BODY] [--bap X.bap] [--bap-convention C] [--bap-dialect D] -o X.bvh|X.glb:
// the body part of a stream as BVH motion (player/io/bvh.h) or as the skinned
// body with its skeleton animation (player/io/body_gltf.h), one frame/key per
// output frame, on BODY (default: the bundled MakeHuman body). A .glb also
// carries the face when the stream has FAPs and the body feature points: the
// head's morph targets, jaw and eyes (player/gltf/body_face_export.h).
#include <cstdio>

#include "fba/body/body_face_rig.h"
#include "fba/body/body_rig.h"
#include "player/cli/cli.h"
#include "player/cli/cli_args.h"
#include "player/cli/cli_body_options.h"
#include "player/cli/cli_common.h"
#include "player/gltf/body_face_export.h"
#include "player/io/body_gltf.h"
#include "player/io/bvh.h"
#include "player/playback/playback.h"

namespace fba::player {

int cli_export_body(const Args& args) {
  constexpr const char* kUsage =
      "usage: fbaplayer export IN [--body BODY] [--bap X.bap] [--bap-convention C] [--bap-dialect D] -o X.bvh|X.glb|X.gltf\n"
      "  Writes the body motion of IN (.bap, .fba with a body part, or .fap + --bap) on BODY\n"
      "  (default: the bundled body) as BVH (H-Anim joint names and offsets in cm, ZXY Euler\n"
      "  degrees per frame) or as glTF (the skinned body, one rotation key per joint and frame; with\n"
      "  the stream's FAPs, the face's morph targets, jaw and eyes too).\n"
      "  --bap-convention C  BAP axes and order: visage (default), greta or vreng\n"
      "  --bap-dialect D     unit of the .bap values: mpeg4 (1e-5 rad, 1 mm) or vreng (VREng's own\n"
      "                      files); default: recognised from the file (a 3.2 header over 186-flag\n"
      "                      mask lines is VREng's), else mpeg4\n";
  ParsedArgs a;
  if (int code = 0; !parse_command(args, with_body_options({{"output", true, "o"}}, kOptBody | kOptBap | kOptConvention | kOptDialect),
                                   kUsage, 1, 1, {"output"}, &a, &code))
    return code;
  BodyOptions opt;
  if (Status s = parse_body_options(a, &opt); !s.ok()) return report_usage_error(s);
  const BapConvention* convention = &opt.convention;
  Playback pb;
  const std::string in = a.positional[0];
  if (Status s = pb.open(in, PlaybackOptions{}, opt.bap); !s.ok()) return report_error(s);
  Body body;
  BodyRig rig;
  BapStreamUnits units;
  if (Status s = load_body_rig(opt, pb.bap_text_layout(), &body, &rig, &units); !s.ok()) return report_error(s);
  for (const std::string& w : units.warnings) report_warning(w);
  const std::string out = *a.get("output");
  const bool bvh = out.size() > 4 && out.compare(out.size() - 4, 4, ".bvh") == 0;
  if (!pb.has_bap() && (bvh || !pb.has_fap()))
    return report_error(Status::error(Errc::kInvalidArgument, in + ": the stream carries no BAPs"));
  // The face on the body (glTF only): the stream has FAPs and the body feature points.
  BodyFaceRig face_rig;
  bool with_face = false;
  if (!bvh && pb.has_fap()) {
    if (Status s = face_rig.init(body, *convention, units.units); s.ok())
      with_face = true;
    else if (s.code == Errc::kMissingFeaturePoint)
      report_warning(a.get_or("body", default_body_path()) + ": " + s.message + "; the face part (FAPs) is not exported");
    else
      return report_error(s);
  }
  BodyFaceFrame face_frame = with_face ? face_rig.make_frame() : BodyFaceFrame{};
  ExportAnimation face_keys;
  BvhMotion motion = bvh_skeleton(body, pb.frame_rate());
  BodyAnimation anim;
  anim.frame_rate = pb.frame_rate();
  BodyPose pose;
  FapValues fv;
  std::int64_t n = 0;
  ExtensionBapUse ext;
  while (pb.next(&fv, &n)) {
    note_extension_baps(pb.bap_values(), n, &ext);
    if (with_face) {
      face_rig.animate(fv, pb.bap_values(), &face_frame);
      pose = face_frame.body;  // skullbase carries the FAP head rotation when the BAPs leave the head alone
      face_keys.poses.push_back(face_frame.face.pose);
    } else {
      rig.pose(pb.bap_values(), &pose);
    }
    if (bvh) {
      std::vector<double> frame;
      bvh_frame(pose.local, glm::vec3(pose.world[0][3]), &frame);
      motion.frames.push_back(std::move(frame));
    } else {
      anim.local.push_back(pose.local);
      anim.root.emplace_back(pose.world[0][3]);
    }
  }
  if (!pb.status().ok()) return report_error(pb.status());
  if (const std::string w = unmapped_extension_warning(ext, rig, in); !w.empty()) report_warning(w);
  BodyFaceGltf face;
  if (with_face) {
    face_keys.frame_rate = pb.frame_rate();
    if (Status s = body_face_gltf(face_rig, face_keys, &face); !s.ok()) return report_error(s);
  }
  if (Status s = bvh ? write_bvh(motion, out) : write_gltf_body(body, out, &anim, with_face ? &face : nullptr); !s.ok())
    return report_error(s);
  std::size_t targets = 0;
  for (const auto& t : face.targets) targets += t.size();
  std::printf("wrote %s: %zu frames, %zu joints, %.6g frames/s (%s, %s)", out.c_str(),
              bvh ? motion.frames.size() : anim.local.size(), body.joints.size(),
              pb.frame_rate(), to_string(*convention), to_string(units.dialect));
  if (with_face) std::printf("; face: %zu morph targets, %zu face joints", targets, face.joints.size());
  std::printf("\n");
  return 0;
}

}  // namespace fba::player
