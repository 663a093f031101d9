#include "fba/rig/skin_binding.h"

#include <algorithm>
#include <limits>

#include <glm/geometric.hpp>

namespace fba {

// Based on: a wrap deformer's binding (each driven vertex follows the weighted
// mean motion of the driver vertices around it) restricted to one lip, so the
// bag's rim cannot be stretched across the mouth opening.
namespace {
constexpr double kFull = 0.25, kReach = 0.5, kSpread = 0.7;  // MNS0
}  // namespace

std::vector<SkinBinding> bind_to_lips(const Face& face, int skin_mesh, const FaceRegions& regions, const Fapu& fapu) {
  std::vector<SkinBinding> out(face.meshes.size());
  if (skin_mesh < 0 || skin_mesh >= static_cast<int>(face.meshes.size()) || regions.mouth_line.empty() ||
      !(fapu.mns0 > 0.0))
    return out;
  const float full = static_cast<float>(kFull * fapu.mns0), reach = static_cast<float>(kReach * fapu.mns0);
  const float spread = static_cast<float>(kSpread * fapu.mns0);
  const Mesh& skin = face.meshes[skin_mesh];
  std::vector<std::uint32_t> lips[2];  // 0: upper, 1: lower
  for (size_t v = 0; v < skin.positions.size(); ++v) {
    if (regions.label[v] == Region::kUpperLip) lips[0].push_back(static_cast<std::uint32_t>(v));
    if (regions.label[v] == Region::kLowerLip) lips[1].push_back(static_cast<std::uint32_t>(v));
  }
  for (size_t m = 0; m < face.meshes.size(); ++m) {
    const Mesh& mesh = face.meshes[m];
    if (mesh.role != MeshRole::kOther || mesh.follows != Attachment::kHead) continue;
    SkinBinding b;
    b.start.push_back(0);
    for (size_t v = 0; v < mesh.positions.size(); ++v) {
      const glm::vec3 p = mesh.positions[v];
      const auto& cand = lips[p.y >= mouth_line_y(regions, p.x) ? 0 : 1];
      float nearest = std::numeric_limits<float>::infinity();
      for (std::uint32_t s : cand) nearest = std::min(nearest, glm::length(skin.positions[s] - p));
      if (nearest < reach) {
        const float t = std::clamp((reach - nearest) / (reach - full), 0.0f, 1.0f);
        const float follow = t * t * (3.0f - 2.0f * t);
        const size_t first = b.skin.size();
        double sum = 0.0;
        for (std::uint32_t s : cand) {
          const float u = 1.0f - (glm::length(skin.positions[s] - p) - nearest) / spread;
          if (u <= 0.0f) continue;
          b.skin.push_back(s);
          b.weight.push_back(u * u);
          sum += u * u;
        }
        for (size_t k = first; k < b.weight.size(); ++k) b.weight[k] = static_cast<float>(follow * b.weight[k] / sum);
      }
      b.start.push_back(static_cast<std::uint32_t>(b.skin.size()));
    }
    if (!b.skin.empty()) out[m] = std::move(b);
  }
  return out;
}

}  // namespace fba
