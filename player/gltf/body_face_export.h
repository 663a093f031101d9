// The face on a body as glTF data for write_gltf_body (player/io/body_gltf.h,
// which includes this layer):
// the face rig's morph targets planned as the face exporter plans them
// (player/gltf/gltf_export.h plan_morph_targets: "<field>" / "<field>_neg",
// scaled so weights stay in [0, 1]), carried from the head's vertices to the
// body's (fba/body/body_head.h), the rig's jaw and eyes as extra skin joints
// with the merged weights (fba/body/body_face_rig.h), and per key the target
// weights and the face joints' local rotation and translation.
// A glTF client applying morph targets then the skin computes what
// BodyFaceRig::animate computes at every key.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <glm/gtc/quaternion.hpp>
#include <glm/vec3.hpp>

#include "fba/body/body_face_rig.h"
#include "player/gltf/gltf_export.h"

namespace fba::player {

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

// `keys`: the face rig's poses (BodyFaceFrame::face.pose after animate), one
// per body animation frame. Errors: kInvalidArgument (a pose of another rig).
Status body_face_gltf(const BodyFaceRig& rig, const ExportAnimation& keys, BodyFaceGltf* out);

}  // namespace fba::player
