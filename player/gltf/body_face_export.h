// The face on a body as glTF data for write_gltf_body (player/io/body_gltf.h):
// the face rig's morph targets planned as the face exporter plans them
// (player/gltf/gltf_export.h plan_morph_targets: "<field>" / "<field>_neg",
// scaled so weights stay in [0, 1]), carried from the head's vertices to the
// body's (fba/body/body_head.h), the rig's jaw and eyes as extra skin joints
// with the merged weights (fba/body/body_face_rig.h), and per key the target
// weights and the face joints' local rotation and translation.
// A glTF client applying morph targets then the skin computes what
// BodyFaceRig::animate computes at every key.
#pragma once

#include "fba/body/body_face_rig.h"
#include "player/gltf/gltf_export.h"
#include "player/io/body_gltf.h"

namespace fba::player {

// `keys`: the face rig's poses (BodyFaceFrame::face.pose after animate), one
// per body animation frame. Errors: kInvalidArgument (a pose of another rig).
Status body_face_gltf(const BodyFaceRig& rig, const ExportAnimation& keys, BodyFaceGltf* out);

}  // namespace fba::player
