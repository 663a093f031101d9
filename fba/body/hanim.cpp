// Based on: shared/spec/mpeg4-bap.md §2 Table 2 (joint, parent, centre x y z,
// LOA), the rows of the 89 H-Anim joints; the "example extra" face joints of the
// 19774 example file (eyelids, eyebrows, temporomandibular) are not H-Anim
// joints and are left out. Generated from the spec's table, parents as indices.
#include "fba/body/hanim.h"

#include <array>
#include <cstring>
#include <string>

namespace fba {
namespace {

const HanimJoint kJoints[kNumHanimJoints] = {
    {"HumanoidRoot", -1, glm::vec3(0.0f, 0.824f, 0.0277f), 1},  // parent -
    {"sacroiliac", 0, glm::vec3(0.0f, 0.9149f, 0.0016f), 1},  // parent HumanoidRoot
    {"l_hip", 1, glm::vec3(0.0961f, 0.9124f, -0.0001f), 1},  // parent sacroiliac
    {"l_knee", 2, glm::vec3(0.104f, 0.4867f, 0.0308f), 1},  // parent l_hip
    {"l_ankle", 3, glm::vec3(0.1101f, 0.0656f, -0.0736f), 1},  // parent l_knee
    {"l_subtalar", 4, glm::vec3(0.1086f, 0.0001f, -0.0368f), 2},  // parent l_ankle
    {"l_midtarsal", 5, glm::vec3(0.1086f, 0.0001f, 0.0368f), 1},  // parent l_subtalar
    {"l_metatarsal", 6, glm::vec3(0.1086f, 0.0f, 0.0762f), 2},  // parent l_midtarsal
    {"r_hip", 1, glm::vec3(-0.0961f, 0.9124f, -0.0001f), 1},  // parent sacroiliac
    {"r_knee", 8, glm::vec3(-0.104f, 0.4867f, 0.0308f), 1},  // parent r_hip
    {"r_ankle", 9, glm::vec3(-0.1101f, 0.0656f, -0.0736f), 1},  // parent r_knee
    {"r_subtalar", 10, glm::vec3(-0.1086f, 0.0001f, -0.0368f), 2},  // parent r_ankle
    {"r_midtarsal", 11, glm::vec3(-0.1086f, 0.0001f, 0.0368f), 1},  // parent r_subtalar
    {"r_metatarsal", 12, glm::vec3(-0.1086f, 0.0f, 0.0762f), 2},  // parent r_midtarsal
    {"vl5", 0, glm::vec3(0.0028f, 1.0568f, -0.0776f), 1},  // parent HumanoidRoot
    {"vl4", 14, glm::vec3(0.0035f, 1.0925f, -0.0787f), 3},  // parent vl5
    {"vl3", 15, glm::vec3(0.0041f, 1.1276f, -0.0796f), 2},  // parent vl4
    {"vl2", 16, glm::vec3(0.0045f, 1.1546f, -0.08f), 3},  // parent vl3
    {"vl1", 17, glm::vec3(0.0048f, 1.1912f, -0.0805f), 2},  // parent vl2
    {"vt12", 18, glm::vec3(0.0051f, 1.2278f, -0.0808f), 3},  // parent vl1
    {"vt11", 19, glm::vec3(0.0053f, 1.2679f, -0.081f), 3},  // parent vt12
    {"vt10", 20, glm::vec3(0.0056f, 1.2848f, -0.0822f), 2},  // parent vt11
    {"vt9", 21, glm::vec3(0.0057f, 1.3126f, -0.0838f), 3},  // parent vt10
    {"vt8", 22, glm::vec3(0.0057f, 1.3382f, -0.0845f), 3},  // parent vt9
    {"vt7", 23, glm::vec3(0.0058f, 1.3625f, -0.0833f), 3},  // parent vt8
    {"vt6", 24, glm::vec3(0.0059f, 1.3866f, -0.08f), 2},  // parent vt7
    {"vt5", 25, glm::vec3(0.006f, 1.4102f, -0.0745f), 3},  // parent vt6
    {"vt4", 26, glm::vec3(0.0061f, 1.432f, -0.0675f), 3},  // parent vt5
    {"vt3", 27, glm::vec3(0.0062f, 1.4583f, -0.057f), 3},  // parent vt4
    {"vt2", 28, glm::vec3(0.0063f, 1.4761f, -0.0484f), 3},  // parent vt3
    {"vt1", 29, glm::vec3(0.0065f, 1.4951f, -0.0387f), 2},  // parent vt2
    {"vc7", 30, glm::vec3(0.0066f, 1.5132f, -0.0301f), 3},  // parent vt1
    {"vc6", 31, glm::vec3(0.0066f, 1.5357f, -0.0143f), 3},  // parent vc7
    {"vc5", 32, glm::vec3(0.0066f, 1.552f, -0.0082f), 3},  // parent vc6
    {"vc4", 33, glm::vec3(0.0066f, 1.5662f, -0.0084f), 2},  // parent vc5
    {"vc3", 34, glm::vec3(0.0066f, 1.58f, -0.0103f), 3},  // parent vc4
    {"vc2", 35, glm::vec3(0.0066f, 1.5928f, -0.0103f), 2},  // parent vc3
    {"vc1", 36, glm::vec3(0.0066f, 1.6144f, -0.0034f), 3},  // parent vc2
    {"skullbase", 37, glm::vec3(0.0044f, 1.6209f, 0.0236f), 1},  // parent vc1
    {"l_eyeball_joint", 38, glm::vec3(0.0336f, 1.6332f, 0.0502f), 3},  // parent skullbase
    {"r_eyeball_joint", 38, glm::vec3(-0.0336f, 1.6332f, 0.0502f), 3},  // parent skullbase
    {"l_sternoclavicular", 30, glm::vec3(0.082f, 1.4488f, -0.0353f), 2},  // parent vt1
    {"l_acromioclavicular", 41, glm::vec3(0.0962f, 1.4269f, -0.0424f), 2},  // parent l_sternoclavicular
    {"l_shoulder", 42, glm::vec3(0.2029f, 1.4376f, -0.0387f), 1},  // parent l_acromioclavicular
    {"l_elbow", 43, glm::vec3(0.2014f, 1.1357f, -0.0682f), 1},  // parent l_shoulder
    {"l_wrist", 44, glm::vec3(0.1984f, 0.8663f, -0.0583f), 1},  // parent l_elbow
    {"l_thumb1", 45, glm::vec3(0.1924f, 0.8472f, -0.0534f), 2},  // parent l_wrist
    {"l_thumb2", 46, glm::vec3(0.1951f, 0.8226f, 0.0246f), 2},  // parent l_thumb1
    {"l_thumb3", 47, glm::vec3(0.1955f, 0.8159f, 0.0464f), 2},  // parent l_thumb2
    {"l_index0", 45, glm::vec3(0.1983f, 0.8024f, -0.028f), 2},  // parent l_wrist
    {"l_index1", 49, glm::vec3(0.1983f, 0.7815f, -0.028f), 2},  // parent l_index0
    {"l_index2", 50, glm::vec3(0.2017f, 0.7363f, -0.0248f), 2},  // parent l_index1
    {"l_index3", 51, glm::vec3(0.2028f, 0.7139f, -0.0236f), 2},  // parent l_index2
    {"l_middle0", 45, glm::vec3(0.1987f, 0.8029f, -0.053f), 2},  // parent l_wrist
    {"l_middle1", 53, glm::vec3(0.1987f, 0.7818f, -0.053f), 2},  // parent l_middle0
    {"l_middle2", 54, glm::vec3(0.2013f, 0.7273f, -0.0503f), 2},  // parent l_middle1
    {"l_middle3", 55, glm::vec3(0.2026f, 0.7011f, -0.0494f), 2},  // parent l_middle2
    {"l_ring0", 45, glm::vec3(0.1956f, 0.8019f, -0.0794f), 2},  // parent l_wrist
    {"l_ring1", 57, glm::vec3(0.1956f, 0.7815f, -0.0794f), 2},  // parent l_ring0
    {"l_ring2", 58, glm::vec3(0.1973f, 0.7287f, -0.0777f), 2},  // parent l_ring1
    {"l_ring3", 59, glm::vec3(0.1983f, 0.7045f, -0.0767f), 2},  // parent l_ring2
    {"l_pinky0", 45, glm::vec3(0.1925f, 0.8066f, -0.1036f), 2},  // parent l_wrist
    {"l_pinky1", 61, glm::vec3(0.1925f, 0.7866f, -0.1036f), 2},  // parent l_pinky0
    {"l_pinky2", 62, glm::vec3(0.1938f, 0.7452f, -0.1024f), 2},  // parent l_pinky1
    {"l_pinky3", 63, glm::vec3(0.1948f, 0.7277f, -0.1017f), 2},  // parent l_pinky2
    {"r_sternoclavicular", 30, glm::vec3(-0.082f, 1.4488f, -0.0353f), 2},  // parent vt1
    {"r_acromioclavicular", 65, glm::vec3(-0.0962f, 1.4269f, -0.0424f), 2},  // parent r_sternoclavicular
    {"r_shoulder", 66, glm::vec3(-0.2029f, 1.4376f, -0.0387f), 1},  // parent r_acromioclavicular
    {"r_elbow", 67, glm::vec3(-0.2014f, 1.1357f, -0.0682f), 1},  // parent r_shoulder
    {"r_wrist", 68, glm::vec3(-0.1984f, 0.8663f, -0.0583f), 1},  // parent r_elbow
    {"r_thumb1", 69, glm::vec3(-0.1924f, 0.8472f, -0.0534f), 2},  // parent r_wrist
    {"r_thumb2", 70, glm::vec3(-0.1951f, 0.8226f, 0.0246f), 2},  // parent r_thumb1
    {"r_thumb3", 71, glm::vec3(-0.1955f, 0.8159f, 0.0464f), 2},  // parent r_thumb2
    {"r_index0", 69, glm::vec3(-0.1983f, 0.8024f, -0.028f), 2},  // parent r_wrist
    {"r_index1", 73, glm::vec3(-0.1983f, 0.7815f, -0.028f), 2},  // parent r_index0
    {"r_index2", 74, glm::vec3(-0.2017f, 0.7363f, -0.0248f), 2},  // parent r_index1
    {"r_index3", 75, glm::vec3(-0.2028f, 0.7139f, -0.0236f), 2},  // parent r_index2
    {"r_middle0", 69, glm::vec3(-0.1987f, 0.8029f, -0.053f), 2},  // parent r_wrist
    {"r_middle1", 77, glm::vec3(-0.1987f, 0.7818f, -0.053f), 2},  // parent r_middle0
    {"r_middle2", 78, glm::vec3(-0.2013f, 0.7273f, -0.0503f), 2},  // parent r_middle1
    {"r_middle3", 79, glm::vec3(-0.2026f, 0.7011f, -0.0494f), 2},  // parent r_middle2
    {"r_ring0", 69, glm::vec3(-0.1956f, 0.8019f, -0.0794f), 2},  // parent r_wrist
    {"r_ring1", 81, glm::vec3(-0.1956f, 0.7815f, -0.0794f), 2},  // parent r_ring0
    {"r_ring2", 82, glm::vec3(-0.1973f, 0.7287f, -0.0777f), 2},  // parent r_ring1
    {"r_ring3", 83, glm::vec3(-0.1983f, 0.7045f, -0.0767f), 2},  // parent r_ring2
    {"r_pinky0", 69, glm::vec3(-0.1925f, 0.8066f, -0.1036f), 2},  // parent r_wrist
    {"r_pinky1", 85, glm::vec3(-0.1925f, 0.7866f, -0.1036f), 2},  // parent r_pinky0
    {"r_pinky2", 86, glm::vec3(-0.1938f, 0.7452f, -0.1024f), 2},  // parent r_pinky1
    {"r_pinky3", 87, glm::vec3(-0.1948f, 0.7277f, -0.1017f), 2},  // parent r_pinky2
};

}  // namespace

const HanimJoint& hanim_joint(int index) { return kJoints[index]; }

int find_hanim_joint(std::string_view name) {
  for (int i = 0; i < kNumHanimJoints; ++i)
    if (name == kJoints[i].name) return i;
  return -1;
}

bool hanim_is_ancestor(int ancestor, int joint) {
  for (int j = joint; j >= 0; j = kJoints[j].parent)
    if (j == ancestor) return true;
  return false;
}

int hanim_mirror(int index) {
  const char* n = kJoints[index].name;
  if ((n[0] != 'l' && n[0] != 'r') || n[1] != '_') return index;
  std::string other(n);
  other[0] = n[0] == 'l' ? 'r' : 'l';
  const int m = find_hanim_joint(other);
  return m >= 0 ? m : index;
}

}  // namespace fba
