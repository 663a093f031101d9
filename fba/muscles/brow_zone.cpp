#include "fba/muscles/brow_zone.h"

#include <algorithm>
#include <cmath>

namespace fba {
namespace {

constexpr double kLidBrowShare = 0.7;  // as the lid band and the recognition harness cap the fold

// y of the front-view polyline a -> b -> c (x ascending or not) at x, between its ends.
double fold_line_at(glm::dvec2 a, glm::dvec2 b, glm::dvec2 c, double x) {
  glm::dvec2 pts[3] = {a, b, c};
  std::sort(pts, pts + 3, [](const glm::dvec2& p, const glm::dvec2& q) { return p.x < q.x; });
  for (int i = 0; i < 2; ++i)
    if (x <= pts[i + 1].x) {
      const double w = pts[i + 1].x - pts[i].x;
      const double t = w > 0.0 ? (x - pts[i].x) / w : 0.0;
      return pts[i].y + std::clamp(t, 0.0, 1.0) * (pts[i + 1].y - pts[i].y);
    }
  return pts[2].y;
}

}  // namespace

// Based on: the upper lid as the skin between the lid margin and the fold line
// (corner - fold FP - corner), the polygon the recognition harness uses.
std::vector<char> brow_skin_in_lid_band(const Face& face, const Mesh& skin, const FaceRegions& regions) {
  std::vector<char> out(skin.positions.size(), 0);
  struct Eye {
    FpId outer, fold, inner, upper, lower, brow;
    Region label;
  };
  const Eye eyes[2] = {{{3, 7}, {3, 13}, {3, 11}, {3, 1}, {3, 3}, {4, 3}, Region::kUpperLidL},
                       {{3, 12}, {3, 14}, {3, 8}, {3, 2}, {3, 4}, {4, 4}, Region::kUpperLidR}};
  for (const Eye& e : eyes) {
    if (!face.has_fp(e.outer) || !face.has_fp(e.fold) || !face.has_fp(e.inner) || !face.has_fp(e.upper) ||
        !face.has_fp(e.lower))
      continue;
    const glm::dvec3 po = face.fp_position(e.outer), pi = face.fp_position(e.inner);
    glm::dvec3 pf = face.fp_position(e.fold);
    if (face.has_fp(e.brow)) {
      const double y_line = 0.5 * (face.fp_position(e.upper).y + face.fp_position(e.lower).y);
      pf.y = std::min(pf.y, y_line + kLidBrowShare * (face.fp_position(e.brow).y - y_line));
    }
    const double x_lo = std::min(po.x, pi.x), x_hi = std::max(po.x, pi.x);
    for (size_t v = 0; v < skin.positions.size(); ++v) {
      if (regions.label[v] != e.label) continue;
      const glm::dvec3 p(skin.positions[v]);
      if (p.x < x_lo || p.x > x_hi ||
          p.y > fold_line_at({po.x, po.y}, {pf.x, pf.y}, {pi.x, pi.y}, p.x))
        out[v] = 1;
    }
  }
  return out;
}

}  // namespace fba
