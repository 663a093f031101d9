#include "tests/support/interior_check.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <glm/geometric.hpp>
#include <glm/mat4x4.hpp>
#include <glm/matrix.hpp>

namespace fba {

InteriorChecker::InteriorChecker(const Face& face, const Rig& rig, double tolerance) : rig_(rig), tolerance_(tolerance) {
  report_.outside_per_mesh.assign(rig.neutral.size(), 0);
  checked_.resize(rig.neutral.size());
  if (rig.skin_mesh < 0) return;
  skin_ = rig.neutral[rig.skin_mesh];
  build_grid();
  cell_tris_.reserve(2 * cell_tris_.size());
  for (size_t m = 0; m < rig.neutral.size(); ++m) {
    // Meshes that follow the skin (lashes, brows) are shaped to lie on it.
    const bool follows_skin = m < face.meshes.size() && face.meshes[m].role == MeshRole::kOther &&
                              face.meshes[m].follows == Attachment::kSkin;
    if (static_cast<int>(m) == rig.skin_mesh || follows_skin) continue;
    // The tongue is thrust out of the mouth on purpose (FAPs 43-47, viseme TH).
    // An eyeball uncovered by a raised lid lies in front of the lid's inner
    // lining, which the posed eye loop (the lining's deep edge) lags behind:
    // seen along Z that looks like a poke, so eyeballs are not checked.
    const MeshRole role = m < face.meshes.size() ? face.meshes[m].role : MeshRole::kOther;
    if (role == MeshRole::kTongue || role == MeshRole::kEyeLeft || role == MeshRole::kEyeRight) continue;
    for (size_t v = 0; v < rig.neutral[m].size(); ++v) {
      const ZLine zl = z_line(rig.neutral[m][v]);
      if (zl.hit && zl.depth > tolerance_ && zl.front > tolerance_) checked_[m].push_back(static_cast<std::uint32_t>(v));
    }
  }
}

// Based on: a uniform grid over the XY bounding box, about 2 triangles per cell
// on average; each triangle is listed in every cell its XY box touches.
void InteriorChecker::build_grid() {
  const auto& tris = rig_.triangles[rig_.skin_mesh];
  auto finite = [](const glm::vec3& p) { return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z); };
  glm::vec3 lo(std::numeric_limits<float>::infinity()), hi(-std::numeric_limits<float>::infinity());
  for (const glm::vec3& p : skin_)
    if (finite(p)) {
      lo = glm::min(lo, p);
      hi = glm::max(hi, p);
    }
  if (grid_n_ == 0) grid_n_ = std::max(1, static_cast<int>(std::sqrt(static_cast<double>(tris.size()) / 2.0)));
  const float n = static_cast<float>(grid_n_);
  lo_ = finite(lo) ? lo : glm::vec3(0.0f);
  cell_ = finite(hi) ? glm::max((hi - lo_) / n, glm::vec3(1e-12f)) : glm::vec3(1.0f);
  // Cell of a coordinate, clamped in float before the cast (a far or
  // exploded vertex must not overflow the int).
  auto cell_of = [&](float q) { return q > 0.0f ? static_cast<int>(std::min(q, n - 1.0f)) : 0; };
  auto cell_range = [&](const glm::uvec3& t, int* x0, int* x1, int* y0, int* y1) {
    const glm::vec3 a = skin_[t.x], b = skin_[t.y], c = skin_[t.z];
    if (!finite(a) || !finite(b) || !finite(c)) return false;
    const glm::vec3 tl = glm::min(a, glm::min(b, c)), th = glm::max(a, glm::max(b, c));
    *x0 = cell_of((tl.x - lo_.x) / cell_.x);
    *x1 = cell_of((th.x - lo_.x) / cell_.x);
    *y0 = cell_of((tl.y - lo_.y) / cell_.y);
    *y1 = cell_of((th.y - lo_.y) / cell_.y);
    return true;
  };
  cell_start_.assign(static_cast<size_t>(grid_n_) * grid_n_ + 1, 0);
  for (const glm::uvec3& t : tris) {
    int x0, x1, y0, y1;
    if (!cell_range(t, &x0, &x1, &y0, &y1)) continue;
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x) ++cell_start_[static_cast<size_t>(y) * grid_n_ + x + 1];
  }
  for (size_t i = 1; i < cell_start_.size(); ++i) cell_start_[i] += cell_start_[i - 1];
  cell_tris_.resize(cell_start_.back());
  // Fill with a moving cursor per cell (cell_start_ shifted back afterwards).
  for (size_t ti = 0; ti < tris.size(); ++ti) {
    int x0, x1, y0, y1;
    if (!cell_range(tris[ti], &x0, &x1, &y0, &y1)) continue;
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x) cell_tris_[cell_start_[static_cast<size_t>(y) * grid_n_ + x]++] = static_cast<std::uint32_t>(ti);
  }
  for (size_t i = cell_start_.size() - 1; i > 0; --i) cell_start_[i] = cell_start_[i - 1];
  cell_start_[0] = 0;
}

InteriorChecker::ZLine InteriorChecker::z_line(const glm::vec3& p) const {
  ZLine zl;
  if (grid_n_ == 0 || !std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) return zl;
  const float qx = (p.x - lo_.x) / cell_.x, qy = (p.y - lo_.y) / cell_.y;
  if (!(qx >= 0.0f && qy >= 0.0f && qx < static_cast<float>(grid_n_) && qy < static_cast<float>(grid_n_))) return zl;
  const int x = static_cast<int>(qx), y = static_cast<int>(qy);
  const size_t c = static_cast<size_t>(y) * grid_n_ + x;
  const auto& tris = rig_.triangles[rig_.skin_mesh];
  double nearest = std::numeric_limits<double>::infinity();
  for (std::uint32_t k = cell_start_[c]; k < cell_start_[c + 1]; ++k) {
    const glm::uvec3 t = tris[cell_tris_[k]];
    const glm::dvec3 a(skin_[t.x]), b(skin_[t.y]), cc(skin_[t.z]);
    // Barycentrics of (p.x, p.y) in the triangle's XY projection.
    const double det = (b.x - a.x) * (cc.y - a.y) - (cc.x - a.x) * (b.y - a.y);
    if (det == 0.0) continue;  // seen edge-on along Z: the neighbours decide
    const double u = ((p.x - a.x) * (cc.y - a.y) - (cc.x - a.x) * (p.y - a.y)) / det;
    const double w = ((b.x - a.x) * (p.y - a.y) - (p.x - a.x) * (b.y - a.y)) / det;
    if (u < 0.0 || w < 0.0 || u + w > 1.0) continue;
    const double dz = a.z + u * (b.z - a.z) + w * (cc.z - a.z) - p.z;  // > 0: the triangle is in front of p
    zl.hit = true;
    zl.front = std::max(zl.front, dz);
    if (dz < 0.0) zl.behind = std::min(zl.behind, -dz);
    if (std::abs(dz) >= nearest) continue;
    nearest = std::abs(dz);
    // det > 0: counter-clockwise in XY, so the outward normal has +Z (front
    // facing); p is inside when it lies on the side the normal points away from.
    zl.depth = det > 0.0 ? dz : -dz;
  }
  return zl;
}

// Even-odd rule on the loop's XY projection (head frame).
bool InteriorChecker::in_opening(const glm::vec3& p) const {
  for (int loop : {rig_.regions.mouth_loop, rig_.regions.eye_loop_l, rig_.regions.eye_loop_r}) {
    if (loop < 0 || loop >= static_cast<int>(rig_.skin_topology.boundary_loops.size())) continue;
    const std::vector<std::uint32_t>& lv = rig_.skin_topology.boundary_loops[loop].vertices;
    bool in = false;
    for (size_t i = 0, j = lv.size() - 1; i < lv.size(); j = i++) {
      const glm::vec3 a = skin_[lv[i]], b = skin_[lv[j]];
      if ((a.y > p.y) != (b.y > p.y) && p.x < a.x + (p.y - a.y) * (b.x - a.x) / (b.y - a.y)) in = !in;
    }
    if (in) return true;
  }
  return false;
}

const InteriorReport& InteriorChecker::check(const Pose& pose, const MeshPositions& positions) {
  InteriorReport& r = report_;
  r.checked = r.outside = 0;
  r.max_depth = 0.0;
  r.worst_mesh = r.worst_vertex = -1;
  std::fill(r.outside_per_mesh.begin(), r.outside_per_mesh.end(), 0);
  if (rig_.skin_mesh < 0) return r;
  const glm::mat4 to_head = glm::inverse(joint_matrices(rig_, pose)[kJointHead]);
  auto head_frame = [&](const glm::vec3& p) { return glm::vec3(to_head * glm::vec4(p, 1.0f)); };
  const std::vector<glm::vec3>& skin = positions[rig_.skin_mesh];
  for (size_t v = 0; v < skin.size(); ++v) skin_[v] = head_frame(skin[v]);  // same size: no allocation
  build_grid();
  for (size_t m = 0; m < checked_.size(); ++m)
    for (std::uint32_t v : checked_[m]) {
      ++r.checked;
      const glm::vec3 p = head_frame(positions[m][v]);
      if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) continue;
      const ZLine zl = z_line(p);
      // Covered by skin in front (beyond the tolerance), or seen through the
      // mouth or an eye: fine.
      if (zl.front > tolerance_ || in_opening(p)) continue;
      const double out = zl.front <= 0.0 && std::isfinite(zl.behind) ? zl.behind : 0.0;
      ++r.outside;
      ++r.outside_per_mesh[m];
      if (r.worst_mesh < 0 || out > r.max_depth) {
        r.max_depth = out;
        r.worst_mesh = static_cast<int>(m);
        r.worst_vertex = static_cast<int>(v);
      }
    }
  return r;
}

}  // namespace fba
