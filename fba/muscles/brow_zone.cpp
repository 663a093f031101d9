#include "fba/muscles/brow_zone.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <array>

#include <glm/geometric.hpp>

#include "fba/muscles/eyelid_closure.h"
#include "fba/muscles/influence_zone.h"
#include "fba/muscles/skin_plane.h"

namespace fba {
namespace {

constexpr double kLidBrowShare = 0.7;  // as the lid band and the recognition harness cap the fold
// The largest turn of a brow delta towards the skin's tangent plane (cos 0.94;
// the recognition harness asks >= 0.9 towards AP at the insertion).
constexpr double kMaxSlide = 20.0 * 3.14159265358979323846 / 180.0;

}  // namespace

// Based on: the upper lid as the skin between the lid margin and the fold
// line, modelled like the margin (fba/muscles/eyelid_closure.h) as the
// front-view parabola through the eye corners and the fold FP.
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
    const EyelidMargin fold = make_eyelid_margin(po, pi, pf);
    if (!(fold.half_width > 0.0) || !(fold.height > 0.0)) continue;
    for (size_t v = 0; v < skin.positions.size(); ++v) {
      if (regions.label[v] != e.label) continue;
      glm::dvec3 q = glm::dvec3(skin.positions[v]) - fold.centre;
      q.z = 0.0;
      const double s_along = glm::dot(q, fold.along) / fold.half_width, y = glm::dot(q, fold.across);
      if (std::abs(s_along) >= 1.0 || y > fold.height * (1.0 - s_along * s_along)) out[v] = 1;
    }
  }
  return out;
}


std::vector<char> above_brow_line(const Face& face, const Mesh& skin) {
  const FpId brow[6] = {{4, 6}, {4, 4}, {4, 2}, {4, 1}, {4, 3}, {4, 5}};
  std::vector<glm::dvec2> line;
  for (FpId id : brow) {
    if (!face.has_fp(id)) return {};
    const glm::dvec3 p = face.fp_position(id);
    line.push_back({p.x, p.y});
  }
  std::sort(line.begin(), line.end(), [](const glm::dvec2& a, const glm::dvec2& b) { return a.x < b.x; });
  auto at = [&](double x) {
    if (x <= line.front().x) return line.front().y;
    for (size_t i = 0; i + 1 < line.size(); ++i)
      if (x <= line[i + 1].x) {
        const double w = line[i + 1].x - line[i].x;
        return w > 0.0 ? line[i].y + (x - line[i].x) / w * (line[i + 1].y - line[i].y) : line[i + 1].y;
      }
    return line.back().y;
  };
  std::vector<char> out(skin.positions.size(), 0);
  for (size_t v = 0; v < skin.positions.size(); ++v) out[v] = skin.positions[v].y >= at(skin.positions[v].x) ? 1 : 0;
  return out;
}

// Based on: Dijkstra's shortest paths over the mesh edges (geodesic_distances)
// from both ends of the gap, and the linear interpolation between them.
void ramp_field_to_brow(const Mesh& skin, const MeshTopology& topo, const std::vector<std::uint32_t>& vertices,
                        const std::vector<std::uint32_t>& cut, const std::vector<char>& above_brow,
                        std::vector<glm::vec3>* deltas) {
  if (vertices.empty() || cut.empty() || above_brow.size() != skin.positions.size()) return;
  const double kInf = std::numeric_limits<double>::infinity();
  std::vector<char> in_zone_c(topo.num_vertices, 0);
  for (std::uint32_t v : vertices) in_zone_c[topo.canon(v)] = 1;
  std::vector<std::uint32_t> from_cut, from_brow;
  for (std::uint32_t v : cut)
    if (!in_zone_c[topo.canon(v)]) from_cut.push_back(topo.canon(v));
  for (std::uint32_t v : vertices)
    if (above_brow[v]) from_brow.push_back(topo.canon(v));
  if (from_cut.empty() || from_brow.empty()) return;
  const std::vector<double> g_cut = geodesic_distances(skin, topo, in_zone_c, from_cut, kInf);
  const std::vector<double> g_brow = geodesic_distances(skin, topo, in_zone_c, from_brow, kInf);
  for (size_t i = 0; i < vertices.size(); ++i) {
    const std::uint32_t c = topo.canon(vertices[i]);
    const double a = g_cut[c], b = g_brow[c];
    if (!std::isfinite(a) || b <= 0.0) continue;
    const double s = std::isfinite(b) ? a / (a + b) : 1.0;
    (*deltas)[i] *= static_cast<float>(s);
  }
}


// Based on: a partition of unity along the brow by linear hat
// functions centred on the brow FPs.
std::vector<double> brow_section_weights(const Face& face, const Mesh& skin, const glm::dvec3& insertion) {
  const bool left = insertion.x >= 0.0;  // the face's left is +X
  // The other side's inner brow FP first: the inner sections of the two sides
  // meet across the glabella as the others meet along the brow.
  const FpId ids[4] = {left ? FpId{4, 2} : FpId{4, 1}, left ? FpId{4, 1} : FpId{4, 2}, left ? FpId{4, 3} : FpId{4, 4},
                       left ? FpId{4, 5} : FpId{4, 6}};
  double xs[4];
  for (int i = 0; i < 4; ++i) {
    if (!face.has_fp(ids[i])) return {};
    xs[i] = face.fp_position(ids[i]).x;
  }
  int c = 1;
  for (int i = 2; i < 4; ++i)
    if (std::abs(xs[i] - insertion.x) < std::abs(xs[c] - insertion.x)) c = i;
  std::vector<double> w(skin.positions.size(), 1.0);
  for (size_t v = 0; v < skin.positions.size(); ++v) {
    const double x = skin.positions[v].x;
    // Towards the medial neighbour (index c - 1) and the lateral one (c + 1).
    for (int n : {c - 1, c + 1}) {
      if (n < 0 || n > 3) continue;
      const double span = xs[n] - xs[c];
      if (!(std::abs(span) > 0.0)) continue;
      const double t = (x - xs[c]) / span;  // 0 at the centre, 1 at the neighbour
      if (t > 0.0) w[v] = std::min(w[v], 1.0 - std::min(t, 1.0));
    }
  }
  return w;
}


// Based on: area-weighted normals (the sum of the triangles' cross products)
// over a ball around each vertex, found through a uniform grid of triangle
// centroids, and the projection onto the tangent plane.
void slide_field_on_skin(const Mesh& skin, const MeshTopology& topo, const std::vector<std::uint32_t>& vertices,
                         double radius, std::vector<glm::vec3>* deltas) {
  std::vector<glm::dvec3> normal = welded_area_normals(skin, topo);
  if (radius > 0.0) {
    // The skin's normal over a ball of `radius`: one vertex's normal turns
    // with the mesh's facets (a subdivided brow ridge turned neighbouring
    // deltas apart and stretched the skin 0.9 at a tenth of the range).
    std::vector<glm::dvec3> centroid(skin.triangles.size()), area(skin.triangles.size());
    for (size_t ti = 0; ti < skin.triangles.size(); ++ti) {
      const glm::uvec3& t = skin.triangles[ti];
      const glm::dvec3 a(skin.positions[t.x]), b(skin.positions[t.y]), c(skin.positions[t.z]);
      area[ti] = glm::cross(b - a, c - a);
      centroid[ti] = (a + b + c) / 3.0;
    }
    auto cell = [radius](const glm::dvec3& p) {
      return std::array<long long, 3>{static_cast<long long>(std::floor(p.x / radius)),
                                      static_cast<long long>(std::floor(p.y / radius)),
                                      static_cast<long long>(std::floor(p.z / radius))};
    };
    std::map<std::array<long long, 3>, std::vector<std::uint32_t>> grid;
    for (size_t ti = 0; ti < centroid.size(); ++ti) grid[cell(centroid[ti])].push_back(static_cast<std::uint32_t>(ti));
    for (std::uint32_t v : vertices) {
      const glm::dvec3 p(skin.positions[v]);
      const std::array<long long, 3> c = cell(p);
      glm::dvec3 n(0.0);
      for (long long dx = -1; dx <= 1; ++dx)
        for (long long dy = -1; dy <= 1; ++dy)
          for (long long dz = -1; dz <= 1; ++dz) {
            const auto it = grid.find({c[0] + dx, c[1] + dy, c[2] + dz});
            if (it == grid.end()) continue;
            for (std::uint32_t ti : it->second)
              if (glm::length(centroid[ti] - p) <= radius) n += area[ti];
          }
      if (glm::length(n) > 0.0) normal[topo.canon(v)] = n;
    }
  }
  for (size_t i = 0; i < vertices.size(); ++i) {
    const glm::dvec3 n = normal[topo.canon(vertices[i])];
    const glm::dvec3 d((*deltas)[i]);
    const double nl = glm::length(n), dl = glm::length(d);
    if (!(nl > 0.0) || !(dl > 0.0)) continue;
    const glm::dvec3 u = n / nl;
    const glm::dvec3 t = d - glm::dot(d, u) * u;
    const double tl = glm::length(t);
    if (!(tl > 1e-6 * dl)) continue;
    // Turned towards the tangent plane by at most kMaxSlide (the pull stays
    // within that angle of Waters' direction towards AP).
    const glm::dvec3 a = d / dl, b = t / tl;
    const double angle = std::acos(std::clamp(glm::dot(a, b), -1.0, 1.0));
    if (!(angle > 0.0)) continue;
    const double turn = std::min(angle, kMaxSlide);
    const glm::dvec3 dir = (std::sin(angle - turn) * a + std::sin(turn) * b) / std::sin(angle);
    (*deltas)[i] = glm::vec3(dl * glm::normalize(dir));
  }
}

}  // namespace fba
