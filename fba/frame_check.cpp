#include "fba/frame_check.h"

#include <cmath>

#include <glm/geometric.hpp>
#include <glm/mat4x4.hpp>

#include "fba/face_variants.h"
#include "fba/fap_fidelity.h"

namespace fba {

FrameChecker::FrameChecker(const Face& face, const Rig& rig)
    : face_(face), rig_(rig), radius_(rig_radius(rig)) {
  if (rig.skin_mesh >= 0) local_.resize(rig.neutral[rig.skin_mesh].size());
}

FrameCheck FrameChecker::check(const FapValues& values, const RigFrame& frame) {
  FrameCheck c;
  c.bound = explosion_bound(rig_, values.value, radius_);
  for (size_t m = 0; m < rig_.neutral.size(); ++m) {
    const std::vector<glm::vec3>& p0 = rig_.neutral[m];
    const std::vector<glm::vec3>& p = frame.positions[m];
    for (size_t v = 0; v < p0.size(); ++v) {
      if (!std::isfinite(p[v].x) || !std::isfinite(p[v].y) || !std::isfinite(p[v].z)) {
        c.finite = false;
        continue;
      }
      c.max_move = std::max(c.max_move, static_cast<double>(glm::length(p[v] - p0[v])));
    }
  }
  const int skin = rig_.skin_mesh;
  if (skin >= 0) {
    // Undo the head's rigid motion so only the face's own deformation is judged.
    const glm::mat4 inv_head = glm::inverse(joint_matrices(rig_, frame.pose)[kJointHead]);
    const std::vector<glm::vec3>& p = frame.positions[skin];
    for (size_t v = 0; v < local_.size(); ++v) local_[v] = glm::vec3(inv_head * glm::vec4(p[v], 1.0f));
    c.flipped = count_flipped_triangles(rig_.neutral[skin], local_, face_.meshes[skin].triangles);
  }
  return c;
}

}  // namespace fba
