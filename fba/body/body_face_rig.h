// BodyFaceRig: the face on the body. FAPs drive the muscle rig of the body's
// head (fba/mapping/build_rig.h on the head of fba/body/body_head.h), BAPs the
// skeleton (fba/body/body_rig.h), and one linear-blend skin carries both.
//
// Per frame (animate):
//  1. The face rig is posed from the FAPs (fba/mapping/animate.h: drives,
//     joint solve, fold limiting) in the head's neutral frame.
//  2. Its morph (p0 + sum k_i D_i: muscles, deformers, the mouth bag; every
//     face joint at rest) is written onto the body's head vertices; the rest
//     of the body keeps its neutral positions. The morph is computed once
//     (fba/mapping/animate.h, animate with a morph output: the fold limiter
//     judges the face rig's own skin of it; only a frame whose weights the
//     limiter scaled back is morphed again), so the face rig is evaluated once
//     per frame.
//  3. The skeleton is posed from the BAPs. The face's jaw and eye joints
//     become three more joints of the skin: `jaw` a child of skullbase,
//     `eye_l` / `eye_r` children of l_/r_eyeball_joint (skullbase when the
//     body lacks them), at the face rig's pivots, with the face pose's local
//     rotation and translation: S(jaw) = S(skullbase) * M_face(jaw), where
//     M_face = T(pivot + t) R(q) T(-pivot) (fba/rig/rig.h).
//  4. Every vertex is skinned, p = sum_j w_j S_j (morphed p): the merged
//     weights split a head vertex's body weight on skullbase (or an eyeball
//     joint) by its face rig influences (face head -> that body joint, jaw ->
//     `jaw`, eyes -> `eye_l`/`eye_r`); kept to the 4 largest, renormalised.
//     This is exactly glTF's morph targets + skin, so an export
//     (player/gltf) plays as the player shows it.
//
// Head rotation (FAPs 48-50 head pitch/yaw/roll vs the neck and skullbase
// BAPs): they must not double up, and the EMMA streams carry the head's motion
// in FAPs 48-50 while their body part only moves HumanoidRoot. Decision: the
// face rig's own head joint is never used on a body; the FAP head rotation
// (the face rig's q_y q_x q_z) turns skullbase about its joint centre,
// post-multiplied onto the skullbase BAP rotation, but only while the BAPs
// leave the head alone: when any BAP of skullbase or of the neck (vc1..vc7)
// is non-zero in the frame's values, the BAPs win and FAPs 48-50 are
// ignored. Why: a producer that animates the neck or skull with BAPs has
// given the head's motion relative to the body explicitly; FAPs 48-50 are the
// face-only way to say the same thing, and composing both would turn the head
// twice when a producer writes the motion into both parts. Eye FAPs (23-26)
// and eyeball BAPs act on different joints (eye_l under l_eyeball_joint) and
// compose.
//
// Units and frame: the body's (metres, +X left, +Y up, +Z front). animate()
// does not allocate once the frame came from make_frame().
//
// Based on: fba/rig/rig.h (morph-then-skin, joint matrices), the glTF 2.0
// skinning equation, shared/spec/mpeg4-bap.md §0 (skullbase frame), the FAP
// definitions of FAPs 48-50 (head rotation relative to the body).
#pragma once

#include <array>
#include <string>
#include <vector>

#include "fba/body/body_head.h"
#include "fba/body/body_rig.h"
#include "fba/mapping/animate.h"
#include "fba/rig/rig.h"
#include "fba/standard/fap_values.h"
#include "fba/standard/status.h"

namespace fba {

// The rotation BAPs (numbers 1..186) of skullbase and vc1..vc7 under a convention.
std::vector<int> head_baps(BapConvention convention);
// True when a BAP of skullbase or vc1..vc7 is non-zero (the BAPs own the head).
bool baps_turn_head(const BapValues& values, BapConvention convention);

// One of the face's joints as a joint of the merged skin.
struct BodyFaceJoint {
  std::string name;      // "jaw", "eye_l", "eye_r"
  int rig_joint = -1;    // JointIndex in the face rig
  int parent = -1;       // body joint index
  glm::vec3 pivot{0.0f}; // the face rig's pivot (bind position), metres
};

struct BodyFaceFrame {
  RigFrame face;                 // the face rig's pose (after fold limiting) and its own skinned positions
  MeshPositions head_morphed;    // per head mesh: the morph of those weights, face joints at rest
  BodyPositions morphed;         // per body mesh: head vertices morphed, the rest neutral
  BodyPose body;                 // the skeleton's pose (skullbase with the FAP head rotation when used)
  std::vector<glm::mat4> skinning;  // body joints, then the face joints
  BodyPositions positions;       // the output: skinned, per body mesh
  bool head_from_faps = false;   // FAPs 48-50 turned skullbase this frame
  glm::quat fap_head{1.0f, 0.0f, 0.0f, 0.0f};  // the FAP head rotation (identity when unused)
};

class BodyFaceRig {
 public:
  // Builds the head's face rig from the body's feature points. The body must
  // outlive the rig and pass check_body. Errors: those of extract_body_head
  // and build_rig (kMissingFeaturePoint when the body carries no FPs: place
  // them with place_body_fps), BodyRig::init.
  Status init(const Body& body, BapConvention convention, const BapUnits& units, const RigOptions& options = {});

  BodyFaceFrame make_frame() const;
  // FAPs + BAPs -> frame->positions (and the intermediate state).
  void animate(const FapValues& faps, const BapValues& baps, BodyFaceFrame* frame) const;

  const Body& body() const { return *body_; }
  const BodyHead& head() const { return head_; }
  const Rig& face_rig() const { return rig_; }
  const BodyRig& body_rig() const { return body_rig_; }
  // Joint j of the merged skin: body joint j (< body().joints.size()), else face joint j - that.
  const std::vector<BodyFaceJoint>& face_joints() const { return face_joints_; }
  std::size_t num_joints() const { return body_->joints.size() + face_joints_.size(); }
  // The merged skin weights, per body mesh (joint indices into the merged joints).
  const std::vector<SkinWeights>& skin() const { return skin_; }
  // Vertices whose merged influences were more than 4 (the smallest dropped).
  std::size_t truncated_vertices() const { return truncated_; }
  float max_dropped_weight() const { return max_dropped_; }  // the largest weight share dropped so
  int skullbase() const { return skullbase_; }

 private:
  const Body* body_ = nullptr;
  BodyHead head_;
  Rig rig_;
  BodyRig body_rig_;
  std::vector<BodyFaceJoint> face_joints_;
  std::array<int, kNumJoints> merged_of_rig_joint_{};  // face rig joint -> merged joint (-1: head)
  std::vector<SkinWeights> skin_;
  std::size_t truncated_ = 0;
  float max_dropped_ = 0.0f;
  int skullbase_ = -1;
  std::vector<int> head_baps_;  // head_baps(convention), looked up once
};

}  // namespace fba
