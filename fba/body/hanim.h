// The H-Anim 1.1 joint hierarchy that MPEG-4 BAPs address: the 89 joints (87
// body joints + the two eyeball joints), their parents, default centres and
// level of articulation (LOA).
//
// Frame: metres, +X the humanoid's left, +Y up, +Z its front, the feet on y = 0
// (the face frame of fba/face.h and glTF's). In the neutral posture (standing,
// arms straight down, palms facing the thighs) every joint rotation is zero and
// every joint frame is aligned with the body frame.
//
// Based on: shared/spec/mpeg4-bap.md §0 (frame, neutral posture) and §2 Table 2
// ("HANIM 200x Default Joint Centers, LOA3", left/right symmetric variant).
#pragma once

#include <string_view>

#include <glm/vec3.hpp>

namespace fba {

constexpr int kNumHanimJoints = 89;
constexpr int kHanimRoot = 0;  // HumanoidRoot

struct HanimJoint {
  const char* name;  // H-Anim 1.1 name, e.g. "l_shoulder"
  int parent;        // index of the parent joint, -1 for HumanoidRoot
  glm::vec3 centre;  // default centre, metres (Table 2)
  int loa;           // lowest level of articulation that has the joint (1..3)
};

// Joint i (0..88); parents always have a smaller index than their children.
const HanimJoint& hanim_joint(int index);
// Index of the joint called `name`, or -1.
int find_hanim_joint(std::string_view name);
// True when `ancestor` is `joint` or lies on its path to the root.
bool hanim_is_ancestor(int ancestor, int joint);
// The joint of the other side ("l_knee" <-> "r_knee"); the joint itself for
// the spine, the head and HumanoidRoot.
int hanim_mirror(int index);

}  // namespace fba
