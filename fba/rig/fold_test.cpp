#include "fba/rig/fold_test.h"

#include <glm/geometric.hpp>

namespace fba {

bool closes_opening(const Rig& rig, const glm::uvec3& t) {
  const std::vector<Region>& label = rig.regions.label;
  if (t.x >= label.size() || t.y >= label.size() || t.z >= label.size()) return false;
  bool has[7] = {};
  for (int k = 0; k < 3; ++k) has[static_cast<int>(label[t[k]])] = true;
  auto both = [&](Region a, Region b) { return has[static_cast<int>(a)] && has[static_cast<int>(b)]; };
  return both(Region::kUpperLip, Region::kLowerLip) || both(Region::kUpperLidL, Region::kLowerLidL) ||
         both(Region::kUpperLidR, Region::kLowerLidR);
}

bool fold_tested(const Rig& rig, int mesh, const glm::uvec3& t, double min_edge) {
  return fold_checked(rig.neutral[mesh], t, min_edge) && !(mesh == rig.skin_mesh && closes_opening(rig, t));
}

std::array<glm::mat3, kNumJoints> joint_linear_parts(const std::array<glm::mat4, kNumJoints>& mats) {
  std::array<glm::mat3, kNumJoints> lin;
  for (int j = 0; j < kNumJoints; ++j) lin[j] = glm::mat3(mats[j]);
  return lin;
}

glm::mat3 skinned_linear(const MeshSkin& sk, const std::array<glm::mat3, kNumJoints>& lin, std::uint32_t v) {
  if (sk.single_joint >= 0) return lin[sk.single_joint];
  const SkinInfluence& in = sk.influences[v];
  if (in.weight[0] == 1.0f) return lin[in.joint[0]];
  glm::mat3 m(0.0f);
  for (int k = 0; k < 4; ++k)
    if (in.weight[k] != 0.0f) m += in.weight[k] * lin[in.joint[k]];
  return m;
}

glm::vec3 skinned_rest_normal(const Rig& rig, const std::array<glm::mat3, kNumJoints>& lin, int mesh,
                              const glm::uvec3& t) {
  const MeshSkin& sk = rig.skins[mesh];
  const glm::mat3 m = (skinned_linear(sk, lin, t.x) + skinned_linear(sk, lin, t.y) + skinned_linear(sk, lin, t.z)) *
                      (1.0f / 3.0f);
  const std::vector<glm::vec3>& p0 = rig.neutral[mesh];
  return glm::cross(m * (p0[t.y] - p0[t.x]), m * (p0[t.z] - p0[t.x]));
}

bool folds_skinned(const Rig& rig, const std::array<glm::mat3, kNumJoints>& lin, int mesh,
                   const std::vector<glm::vec3>& p, const glm::uvec3& t) {
  return triangle_folds(skinned_rest_normal(rig, lin, mesh, t), p[t.x], p[t.y], p[t.z]);
}

int count_flipped_skinned(const Rig& rig, const Pose& pose, int mesh, const std::vector<glm::vec3>& positions,
                          const std::vector<glm::uvec3>& triangles, double min_edge) {
  const std::array<glm::mat3, kNumJoints> lin = joint_linear_parts(joint_matrices(rig, pose));
  int flipped = 0;
  for (const glm::uvec3& t : triangles)
    if (fold_tested(rig, mesh, t, min_edge) && folds_skinned(rig, lin, mesh, positions, t)) ++flipped;
  return flipped;
}

int count_flipped_triangles(const std::vector<glm::vec3>& before, const std::vector<glm::vec3>& after,
                            const std::vector<glm::uvec3>& triangles) {
  int flipped = 0;
  for (const glm::uvec3& t : triangles) {
    if (!fold_checked(before, t, 0.0)) continue;
    const glm::vec3 n0 = glm::cross(before[t.y] - before[t.x], before[t.z] - before[t.x]);
    if (triangle_folds(n0, after[t.x], after[t.y], after[t.z])) ++flipped;
  }
  return flipped;
}

}  // namespace fba
