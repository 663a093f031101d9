// Skinned bodies in glTF 2.0 (.glb / .gltf), read and written through tinygltf.
//
// Layout written (and expected by the reader):
//   - one node per body joint, named with its H-Anim name, translation =
//     centre - parent centre (no rotation or scale: the bind pose is the H-Anim
//     neutral posture), children as in the skeleton; HumanoidRoot (the root
//     joint) is a scene root;
//   - one skin: joints = those nodes in Body::joints order, inverseBindMatrices
//     = translate(-centre), skeleton = the root joint;
//   - one node + mesh + primitive per Body mesh, with the skin: POSITION,
//     NORMAL, JOINTS_0 (unsigned short), WEIGHTS_0 (float), uint32 indices,
//     meshes[m].extras.mpeg4.role and .feature_points (FP -> vertex) as in
//     player/io/gltf_face.h (the head's FPs, fba/body/body_head.h);
//   - scenes[0].extras.mpeg4 = {"version": 1, "body": {"bone_map": {bone: joint},
//     "extension_baps": [{"bap": 187..296, "joint": H-Anim name, "axis": [x, y, z]}]},
//     "feature_points": {"7.1": {"position": [x, y, z]}}} (FPs on no vertex);
//     extension_baps (optional) gives extension BAPs a meaning on this body
//     (Body::extension_baps): the joint must be one of the body's, the axis
//     (body frame, any length but 0) is normalised on reading.
// The reader takes the first skin: its joint nodes must carry H-Anim names
// (face joints, extras.mpeg4.face_joint, are skipped: their weights go to
// their parent joint) and no rotation/scale (else kUnsupported: bodies with
// bind rotations are not handled); every primitive of a node using that skin becomes a mesh; a missing
// role is "skin" for the first mesh and "other" after it.
//
// Based on: the glTF 2.0 specification §3.7.3 (skins, JOINTS_0/WEIGHTS_0,
// inverse bind matrices).
#pragma once

#include <string>
#include <vector>

#include <cstdint>

#include <glm/gtc/quaternion.hpp>

#include "fba/body/body.h"
#include "player/gltf/body_face_export.h"  // BodyFaceGltf
#include "fba/standard/status.h"

namespace fba::player {

// Errors: kIoError (missing), kSyntax (not glTF, bad accessors), kUnsupported
// (no skin, joints with rotations), those of check_body.
Status read_gltf_body(const std::string& path, Body* body, std::vector<std::string>* warnings);

// A skeleton animation: one key per frame at t = frame / frame_rate.
struct BodyAnimation {
  double frame_rate = 25.0;
  std::vector<std::vector<glm::quat>> local;  // [frame][joint]: joint local rotations
  std::vector<glm::vec3> root;                 // [frame]: the root joint's position (metres)
};

// Writes atomically (on the glTF writer core, player/gltf/gltf_writer.h),
// with `animation` (optional) as glTF animation 0 "bap": one LINEAR rotation
// channel per joint that ever turns and one translation channel for the root
// (key times in seconds, one per frame), so a glTF client shows the body as
// fbaplayer render does; with `face`, the face joints' rotation/translation
// channels (those that move) and each mesh's morph weights too (BodyFaceGltf,
// player/gltf/body_face_export.h).
// Errors: kInvalidArgument (body fails check_body, animation or face sizes), kIoError.
Status write_gltf_body(const Body& body, const std::string& path, const BodyAnimation* animation = nullptr,
                       const BodyFaceGltf* face = nullptr);

// Reads animation 0 of a body file written by write_gltf_body back, per body
// joint (joints without a channel keep the identity / their neutral centre;
// the face joints' channels and morph weights are not read here).
// Errors: as read_gltf_body; kUnsupported for channels other than LINEAR
// rotation/translation on joint nodes or key times off the frame grid.
Status read_gltf_body_animation(const std::string& path, const Body& body, BodyAnimation* animation);

}  // namespace fba::player
