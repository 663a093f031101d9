#include "fba/eval/frame_check.h"

#include <cmath>

#include <glm/geometric.hpp>

#include "fba/eval/fap_fidelity.h"
#include "fba/rig/fold_limiter.h"

namespace fba {

FrameChecker::FrameChecker(const Face& face, const Rig& rig) : face_(face), rig_(rig), radius_(rig_radius(rig)) {
  if (rig.skin_mesh >= 0) min_edge_ = fold_min_edge(rig.neutral[rig.skin_mesh], face.meshes[rig.skin_mesh].triangles);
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
  if (skin >= 0)
    c.flipped = count_flipped_skinned(rig_, frame.pose, skin, frame.positions[skin], face_.meshes[skin].triangles, min_edge_);
  return c;
}

}  // namespace fba
