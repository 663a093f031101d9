// Body: a skinned character for BAPs — meshes (as a fba::Face, so the renderer
// and the face tools take them), an H-Anim skeleton and linear-blend skin
// weights, all in the neutral posture.
//
// Frame and units: the H-Anim body frame of fba/body/hanim.h (metres, +X the
// body's left, +Y up, +Z front, feet on y = 0). The meshes' positions are the
// bind pose, which is the H-Anim neutral posture (arms down, palms facing the
// thighs): an all-zero BAP frame shows them unchanged. Every joint frame is
// aligned with the body frame in that pose (no bind rotations), so a joint is
// fully given by its neutral centre.
//
// A body may have fewer joints than H-Anim's 89 (its level of articulation):
// the BAPs of a joint it lacks act on the nearest ancestor it has
// (fba/body/body_rig.h).
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include "fba/face/face.h"
#include "fba/standard/status.h"

namespace fba {

struct BodyJoint {
  std::string name;     // H-Anim name ("HumanoidRoot", "l_shoulder", ...)
  int hanim = -1;       // H-Anim index (fba/body/hanim.h), from the name
  int parent = -1;      // index into Body::joints, -1 for the root; parents come first
  glm::vec3 centre{0.0f};  // neutral (bind) position, metres
};

constexpr int kMaxInfluences = 4;

// Per-vertex skin weights of one mesh: up to 4 (joint, weight) pairs.
struct SkinWeights {
  std::vector<std::array<std::uint16_t, kMaxInfluences>> joints;  // indices into Body::joints
  std::vector<glm::vec4> weights;                                 // >= 0, sum 1
};

// A meaning the body gives to an extension BAP (187-296, which have none in
// general: spec §1.1): BAP `bap` turns body joint `joint` about `axis` (unit,
// the joint's neutral frame = the body frame in the bind pose) by value *
// the stream's rotation unit, like a standard rotation BAP
// (fba/body/body_rig.h). Stored in a body .glb as
// scenes[0].extras.mpeg4.body.extension_baps (player/io/body_gltf.h).
struct BodyExtensionBap {
  int bap = 0;            // 187..296
  int joint = -1;         // index into Body::joints
  glm::vec3 axis{0.0f};  // unit
};

struct Body {
  std::string name;
  Face meshes;                      // meshes and roles; feature points optional
  std::vector<BodyJoint> joints;    // the skeleton
  std::vector<SkinWeights> skin;    // skin[m] for meshes.meshes[m] (one entry per vertex)
  // Where the skeleton came from, informational: source bone -> H-Anim joint.
  std::vector<std::pair<std::string, std::string>> bone_map;
  // Extension BAPs this body gives a meaning to (at most one entry per BAP).
  std::vector<BodyExtensionBap> extension_baps;

  int find_joint(const std::string& name) const;  // index into joints, or -1
};

// Checks a body's consistency: every joint name is an H-Anim joint (hanim
// filled in), at most once, parents before children and consistent with the
// H-Anim hierarchy (a joint's parent is an H-Anim ancestor of it), exactly one
// root; skin has one entry per mesh and per vertex, joint indices in range,
// weights finite, >= 0, summing to 1 within 1e-3; positions finite;
// extension BAPs numbered 187..296, each once, on a joint of the body, with a
// unit axis (within 1e-3).
// Fills the `hanim` fields. Errors: kInvalidMesh with what and where.
Status check_body(Body* body);

}  // namespace fba
