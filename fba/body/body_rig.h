// BodyRig: BAP values -> joint local rotations -> joint world matrices ->
// linear-blend skinned vertex positions of a Body.
//
// Per body joint J, the local rotation is the product of the rotations of
// every H-Anim joint that J stands for, ancestors first, each composed in the
// convention's order (fba/body/bap_semantics.h). J stands for its own H-Anim
// joint and for every H-Anim joint the body lacks whose nearest present
// ancestor is J (levels of articulation: e.g. a body with 5 spine joints gets
// the BAPs of the 24 vertebrae, each missing vertebra's rotation applied at
// the present joint below it, as if the missing joints' centres coincided with
// it). BAPs of joints above the body's root (none for a body that has
// HumanoidRoot) are ignored.
// Extension BAPs (187-296) act only where the body gives them a meaning
// (Body::extension_baps): about their axis at their joint, composed after the
// joint's standard BAPs in increasing number (local R = R(standard ...) *
// R(ext low) * ... * R(ext high)), in the stream's rotation unit. The others
// are ignored; unmapped_extension_baps() tells which, so the caller can say so.
// World matrices: W(root) = T(centre + t) * R(root), t = the HumanoidRoot
// translation (BAPs 181-183, body axes); W(J) = W(parent) * T(centre(J) -
// centre(parent)) * R(J). Skinning matrix S(J) = W(J) * T(-centre(J)) (the bind
// pose has no rotation); a vertex moves to sum_k w_k S(j_k) v.
//
// pose() and skin() do not allocate once the output has been sized by a first
// call (BodyPose and the positions are reused).
//
// Based on: shared/spec/mpeg4-bap.md §0 (joint frames), §2 (LOA: nearest
// present ancestor), §3.1 (rotations about the joint's own local axes,
// post-multiplied); linear blend skinning (Magnenat-Thalmann et al., "Joint-
// dependent local deformations", 1988; the glTF 2.0 skinning equation).
#pragma once

#include <array>
#include <vector>

#include <glm/gtc/quaternion.hpp>
#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>

#include "fba/body/bap_semantics.h"
#include "fba/body/body.h"
#include "fba/standard/status.h"

namespace fba {

struct BodyPose {
  std::vector<glm::quat> local;     // per body joint
  std::vector<glm::mat4> world;     // joint frame -> body frame
  std::vector<glm::mat4> skinning;  // world * inverse bind
};

// Per-mesh positions, the shape of fba::MeshPositions / player PositionsPerMesh.
using BodyPositions = std::vector<std::vector<glm::vec3>>;

// Linear blend skinning of one mesh: dst[v] = sum_k w_k skinning[j_k] src[v]
// (dst resized to src; weights 0 skipped). No allocation once dst is sized.
void linear_blend_skin(const std::vector<glm::vec3>& src, const SkinWeights& weights,
                       const std::vector<glm::mat4>& skinning, std::vector<glm::vec3>* dst);

class BodyRig {
 public:
  // The body must outlive the rig and pass check_body. Errors: kInvalidArgument
  // for a body whose hanim fields are not filled (check_body not run).
  Status init(const Body& body, BapConvention convention, const BapUnits& units);

  // Poses the skeleton for one frame of complete BAP values.
  void pose(const BapValues& values, BodyPose* pose) const;
  // The same, with `extra` post-multiplied onto body joint `joint`'s local
  // rotation (R(J) = R(BAPs) * extra; -1: none), e.g. the face's head rotation
  // on skullbase (fba/body/body_face_rig.h).
  void pose(const BapValues& values, BodyPose* pose, int joint, const glm::quat& extra) const;
  // Skins every mesh with a pose; out is resized to the body's meshes.
  void skin(const BodyPose& pose, BodyPositions* out) const;

  // The body joint that receives the BAPs of H-Anim joint h (itself or its
  // nearest present ancestor), -1 when none (above the body's root).
  int target_joint(int hanim) const { return target_[static_cast<std::size_t>(hanim)]; }
  // H-Anim joints that have BAPs but are not in the body (their BAPs act on target_joint).
  std::vector<int> missing_joints() const;
  // Extension BAPs with a value other than 0 in `values` that the body gives
  // no meaning to (pose() ignores them), in increasing number.
  std::vector<int> unmapped_extension_baps(const BapValues& values) const;

  const Body& body() const { return *body_; }
  BapConvention convention() const { return convention_; }

 private:
  struct Term {
    glm::vec3 axis;
    int bap;        // 1-based
    float radians;  // per BAP unit
  };
  const Body* body_ = nullptr;
  BapConvention convention_ = BapConvention::kVisage;
  std::vector<int> target_;                 // per H-Anim joint
  std::vector<std::vector<Term>> terms_;    // per body joint, composition order
  std::array<int, 3> translation_baps_{};  // 181..183 in the order x, y, z of their axis
  std::array<glm::vec3, 3> translation_axes_{};
  float metres_per_unit_ = 1e-3f;
  std::array<bool, kNumBaps> mapped_{};  // mapped_[n-1]: a body-defined extension BAP
};

}  // namespace fba
