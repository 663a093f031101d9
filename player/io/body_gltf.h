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
//   - scenes[0].extras.mpeg4 = {"version": 1, "body": {"bone_map": {bone: joint}},
//     "feature_points": {"7.1": {"position": [x, y, z]}}} (FPs on no vertex).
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

// The face on the body (fba/body/body_face_rig.h) as written with it:
// three more skin joints (the face rig's jaw and eyes: nodes named "jaw",
// "eye_l", "eye_r", children of their body joint, translation = pivot - parent
// centre, inverse bind T(-pivot), extras.mpeg4 = {"face_joint": true, "pivot"}),
// the merged skin weights, morph targets per mesh (POSITION deltas at listed
// vertices, sparse; names in extras.targetNames, field and scale in
// extras.mpeg4.targets as player/gltf/gltf_export.h writes them) and their keys.
struct BodyFaceGltf {
  struct Joint {
    std::string name;
    int parent = -1;        // body joint
    glm::vec3 pivot{0.0f};  // metres
  };
  struct Target {
    std::string name, field;
    double scale = 1.0;                  // field weight = scale x target weight
    std::vector<std::uint32_t> vertices;  // ascending, unique
    std::vector<glm::vec3> deltas;        // metres per unit target weight
  };
  std::vector<Joint> joints;                           // skin joints after the body's
  std::vector<SkinWeights> skin;                       // per body mesh, indices into body joints then `joints`
  std::vector<std::vector<Target>> targets;            // per body mesh
  std::vector<std::vector<std::vector<float>>> weights;  // [frame][mesh][target], in [0, 1]
  std::vector<std::vector<glm::quat>> rotation;        // [frame][face joint]: local rotation
  std::vector<std::vector<glm::vec3>> translation;     // [frame][face joint]: added to the rest translation
};

// Writes atomically (on the glTF writer core, player/gltf/gltf_writer.h),
// with `animation` (optional) as glTF animation 0 "bap": one LINEAR rotation
// channel per joint that ever turns and one translation channel for the root
// (key times in seconds, one per frame), so a glTF client shows the body as
// fbaplayer render does; with `face`, the face joints' rotation/translation
// channels (those that move) and each mesh's morph weights too.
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
