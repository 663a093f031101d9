#include "fba/influence_zone.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <glm/geometric.hpp>

namespace fba {
namespace {

// A piecewise-linear curve y(x) through points sorted by x; flat beyond the ends.
struct Polyline {
  std::vector<glm::dvec2> pts;  // (x, y), ascending x
  double at(double x) const {
    if (pts.empty()) return 0.0;
    if (x <= pts.front().x) return pts.front().y;
    if (x >= pts.back().x) return pts.back().y;
    for (size_t i = 1; i < pts.size(); ++i)
      if (x <= pts[i].x) {
        const double t = (x - pts[i - 1].x) / std::max(pts[i].x - pts[i - 1].x, 1e-12);
        return pts[i - 1].y + t * (pts[i].y - pts[i - 1].y);
      }
    return pts.back().y;
  }
};

Polyline make_polyline(std::vector<glm::dvec3> pts) {
  std::sort(pts.begin(), pts.end(), [](const glm::dvec3& a, const glm::dvec3& b) { return a.x < b.x; });
  Polyline l;
  for (const auto& p : pts) l.pts.push_back({p.x, p.y});
  return l;
}

struct EyeFrame {
  bool valid = false;
  double x_min = 0, x_max = 0;  // band in x
  double z_min = 0;             // vertices behind this are not lids (socket, back of head)
  double up = 0, down = 0;      // band heights above / below the eye line
  Polyline line;
};

EyeFrame make_eye(const Face& face, FpId outer, FpId inner, FpId upper, FpId lower, FpId lower_outer,
                  FpId brow_mid, const Fapu& fapu) {
  EyeFrame e;
  if (!face.has_fp(outer) || !face.has_fp(inner)) return e;
  const glm::dvec3 po = face.fp_position(outer), pi = face.fp_position(inner);
  std::vector<glm::dvec3> pts = {po, pi};
  const bool have_lids = face.has_fp(upper) && face.has_fp(lower);
  glm::dvec3 pu(0.0), pl(0.0);
  if (have_lids) {
    pu = face.fp_position(upper);
    pl = face.fp_position(lower);
    pts.push_back(0.5 * (pu + pl));
  }
  e.line = make_polyline(pts);
  const double width = std::abs(po.x - pi.x);
  if (!(width > 0.0)) return e;
  e.x_min = std::min(po.x, pi.x) - 0.15 * width;
  e.x_max = std::max(po.x, pi.x) + 0.15 * width;
  e.z_min = std::min(po.z, pi.z) - 0.3 * fapu.es0;
  // Heights: the lid FP above/below the eye line, plus a share of the way to the
  // brow (upper) or of the lower eyelid fold (lower).
  const double mid_x = 0.5 * (po.x + pi.x);
  const double y_mid = e.line.at(mid_x);
  const double half_open = have_lids ? std::max(pu.y - y_mid, 1e-6) : 0.5 * fapu.irisd0;
  const double half_open_low = have_lids ? std::max(y_mid - pl.y, 1e-6) : 0.5 * fapu.irisd0;
  if (face.has_fp(brow_mid) && face.fp_position(brow_mid).y > y_mid + half_open)
    e.up = half_open + 0.4 * (face.fp_position(brow_mid).y - y_mid - half_open);
  else
    e.up = 2.0 * half_open;
  if (face.has_fp(lower_outer) && face.fp_position(lower_outer).y < y_mid - half_open_low)
    e.down = 1.1 * (y_mid - face.fp_position(lower_outer).y);
  else
    e.down = 2.0 * half_open_low;
  e.valid = true;
  return e;
}

// Seeded flood fill over canonical vertices: keeps the candidates connected to a seed.
std::vector<std::uint32_t> connected_zone(const MeshTopology& topo, const std::vector<char>& candidate,
                                          const std::vector<std::uint32_t>& seeds) {
  const std::uint32_t n = topo.num_vertices;
  std::vector<char> cand_c(n, 0), reached(n, 0);
  for (std::uint32_t v = 0; v < n; ++v)
    if (candidate[v]) cand_c[topo.canon(v)] = 1;
  std::vector<std::uint32_t> stack;
  for (std::uint32_t s : seeds) {
    const std::uint32_t c = topo.canon(s);
    if (cand_c[c] && !reached[c]) {
      reached[c] = 1;
      stack.push_back(c);
    }
  }
  while (!stack.empty()) {
    const std::uint32_t c = stack.back();
    stack.pop_back();
    for (const std::uint32_t* it = topo.neighbours_begin(c); it != topo.neighbours_end(c); ++it)
      if (cand_c[*it] && !reached[*it]) {
        reached[*it] = 1;
        stack.push_back(*it);
      }
  }
  std::vector<std::uint32_t> zone;
  for (std::uint32_t v = 0; v < n; ++v)
    if (candidate[v] && reached[topo.canon(v)]) zone.push_back(v);
  return zone;
}

bool is_lid(Region r) {
  return r == Region::kUpperLidL || r == Region::kLowerLidL || r == Region::kUpperLidR || r == Region::kLowerLidR;
}

int find_opening_loop(const Mesh& mesh, const MeshTopology& topo, const glm::vec3& centre, double radius) {
  std::uint32_t v = 0;
  const std::int32_t loop = nearest_boundary_loop(mesh, topo, centre, &v);
  if (loop < 0) return -1;
  if (glm::length(glm::dvec3(mesh.positions[v]) - glm::dvec3(centre)) > radius) return -1;
  // The face's outer border can pass near an opening only on tiny meshes; an
  // opening loop is short compared with the search radius.
  if (loop_length(mesh, topo.boundary_loops[loop]) > 12.0 * radius) return -1;
  return loop;
}

}  // namespace

const char* to_string(Region r) {
  switch (r) {
    case Region::kNone: return "none";
    case Region::kUpperLip: return "upper_lip";
    case Region::kLowerLip: return "lower_lip";
    case Region::kUpperLidL: return "upper_lid_l";
    case Region::kLowerLidL: return "lower_lid_l";
    case Region::kUpperLidR: return "upper_lid_r";
    case Region::kLowerLidR: return "lower_lid_r";
  }
  return "?";
}

// Based on: the mouth and eye lines described in influence_zone.h. Labels come
// from FP lines rather than from the opening loops alone because closed meshes
// (MediaPipe's triangulated mouth and eyes, cgal-head's closed mouth) have no
// loop; where a loop exists it is recorded for the jaw walk and the checks.
Status compute_face_regions(const Face& face, int skin, const MeshTopology& topo, const Fapu& fapu,
                            FaceRegions* out) {
  if (skin < 0 || skin >= static_cast<int>(face.meshes.size()))
    return Status::error(Errc::kInvalidArgument, "compute_face_regions: no skin mesh");
  const Mesh& mesh = face.meshes[skin];
  FaceRegions r;
  r.label.assign(mesh.positions.size(), Region::kNone);

  // Mouth.
  const FpId k24{2, 4}, k25{2, 5}, k22{2, 2}, k23{2, 3};
  if (face.has_fp(k24) && face.has_fp(k25) && face.has_fp(k22) && face.has_fp(k23)) {
    r.has_mouth = true;
    std::vector<glm::dvec3> pts = {face.fp_position(k24), face.fp_position(k25),
                                   0.5 * (glm::dvec3(face.fp_position(k22)) + glm::dvec3(face.fp_position(k23)))};
    const FpId up_l{2, 6}, lo_l{2, 8}, up_r{2, 7}, lo_r{2, 9};
    if (face.has_fp(up_l) && face.has_fp(lo_l))
      pts.push_back(0.5 * (glm::dvec3(face.fp_position(up_l)) + glm::dvec3(face.fp_position(lo_l))));
    if (face.has_fp(up_r) && face.has_fp(lo_r))
      pts.push_back(0.5 * (glm::dvec3(face.fp_position(up_r)) + glm::dvec3(face.fp_position(lo_r))));
    Polyline line = make_polyline(pts);
    // With a mouth opening in the mesh, the line runs midway between the loop's
    // two lips (split at the vertices nearest the inner corners; the lower lip is
    // the chain with the lower mean y): FP 2.3 may sit below the inner contour
    // (Song), which would put the whole lower contour above the FP line.
    const glm::vec3 mouth_centre = 0.5f * (face.fp_position(k22) + face.fp_position(k23));
    r.mouth_loop = find_opening_loop(mesh, topo, mouth_centre, 0.25 * fapu.mw0);
    std::vector<std::uint32_t> lower_chain, upper_chain;
    if (r.mouth_loop >= 0) {
      const BoundaryLoop& loop = topo.boundary_loops[r.mouth_loop];
      auto nearest = [&](const glm::vec3& q) {
        std::uint32_t best = loop.vertices[0];
        float bd = std::numeric_limits<float>::infinity();
        for (std::uint32_t v : loop.vertices) {
          const float d = glm::length(mesh.positions[v] - q);
          if (d < bd) {
            bd = d;
            best = v;
          }
        }
        return best;
      };
      const std::uint32_t cl = nearest(face.fp_position(k24)), cr = nearest(face.fp_position(k25));
      std::vector<std::uint32_t> a = loop_path(loop, cl, cr, +1), b = loop_path(loop, cl, cr, -1);
      auto mean_y = [&](const std::vector<std::uint32_t>& c) {
        double y = 0;
        for (std::uint32_t v : c) y += mesh.positions[v].y;
        return c.empty() ? 0.0 : y / static_cast<double>(c.size());
      };
      if (a.size() > 2 && b.size() > 2) {
        if (mean_y(a) > mean_y(b)) std::swap(a, b);
        lower_chain = a;
        upper_chain = b;
        std::vector<glm::dvec3> lo, up;
        for (std::uint32_t v : lower_chain) lo.push_back(mesh.positions[v]);
        for (std::uint32_t v : upper_chain) up.push_back(mesh.positions[v]);
        const Polyline pl = make_polyline(lo), pu = make_polyline(up);
        std::vector<glm::dvec3> mid;
        for (const auto& q : pl.pts) mid.push_back({q.x, 0.5 * (q.y + pu.at(q.x)), 0.0});
        for (const auto& q : pu.pts) mid.push_back({q.x, 0.5 * (q.y + pl.at(q.x)), 0.0});
        line = make_polyline(mid);
      }
    }
    double x_min = std::min(face.fp_position(k24).x, face.fp_position(k25).x);
    double x_max = std::max(face.fp_position(k24).x, face.fp_position(k25).x);
    for (FpId c : {FpId{8, 3}, FpId{8, 4}})
      if (face.has_fp(c)) {
        x_min = std::min<double>(x_min, face.fp_position(c).x);
        x_max = std::max<double>(x_max, face.fp_position(c).x);
      }
    // Lips are told apart only between the inner corners (less a margin): at and
    // beyond the corners the lips join (the commissure), which both lips' muscles move.
    const double x_in_min = std::min(face.fp_position(k24).x, face.fp_position(k25).x) + 0.03 * fapu.mw0;
    const double x_in_max = std::max(face.fp_position(k24).x, face.fp_position(k25).x) - 0.03 * fapu.mw0;
    const double z_corner = std::min(face.fp_position(k24).z, face.fp_position(k25).z);
    const double z_min = z_corner - 0.6 * fapu.mw0;
    const double y_top = face.has_fp({9, 15}) ? face.fp_position({9, 15}).y
                                                 : face.fp_position(k22).y + fapu.mns0;
    const double y_bottom = face.has_fp({2, 1}) ? face.fp_position({2, 1}).y
                                                   : face.fp_position(k23).y - 1.5 * fapu.mns0;
    for (size_t v = 0; v < mesh.positions.size(); ++v) {
      const glm::dvec3 p = mesh.positions[v];
      if (p.x <= x_min || p.x >= x_max || p.z < z_min || p.y > y_top || p.y < y_bottom) continue;
      if (p.x <= x_in_min || p.x >= x_in_max) continue;  // commissure: both lips
      r.label[v] = p.y >= line.at(p.x) ? Region::kUpperLip : Region::kLowerLip;
    }
    // The loop's own chains, and the lip FPs, are always on their own side.
    auto force = [&](std::uint32_t v, Region label) {
      const glm::dvec3 p = mesh.positions[v];
      if (p.x > x_in_min && p.x < x_in_max) r.label[v] = label;
    };
    for (std::uint32_t c : lower_chain)
      for (size_t v = 0; v < mesh.positions.size(); ++v)
        if (topo.canon(static_cast<std::uint32_t>(v)) == c) force(static_cast<std::uint32_t>(v), Region::kLowerLip);
    for (std::uint32_t c : upper_chain)
      for (size_t v = 0; v < mesh.positions.size(); ++v)
        if (topo.canon(static_cast<std::uint32_t>(v)) == c) force(static_cast<std::uint32_t>(v), Region::kUpperLip);
    for (FpId id : {FpId{2, 2}, FpId{2, 6}, FpId{2, 7}, FpId{8, 1}, FpId{8, 5}, FpId{8, 6}})
      if (face.has_fp(id) && face.fps[fp_dense_index(id)]->mesh == skin) force(face.fps[fp_dense_index(id)]->vertex, Region::kUpperLip);
    for (FpId id : {FpId{2, 3}, FpId{2, 8}, FpId{2, 9}, FpId{8, 2}, FpId{8, 7}, FpId{8, 8}})
      if (face.has_fp(id) && face.fps[fp_dense_index(id)]->mesh == skin) force(face.fps[fp_dense_index(id)]->vertex, Region::kLowerLip);
  }

  // Eyes (left = +X: outer 3.7, inner 3.11, lids 3.1/3.3, lower fold 3.9, brow 4.3).
  struct EyeSpec {
    FpId outer, inner, upper, lower, lower_outer, brow;
    Region up_label, low_label;
    bool* has;
    int* loop;
  };
  const EyeSpec eyes[2] = {
      {{3, 7}, {3, 11}, {3, 1}, {3, 3}, {3, 9}, {4, 3}, Region::kUpperLidL, Region::kLowerLidL, &r.has_eye_l,
       &r.eye_loop_l},
      {{3, 12}, {3, 8}, {3, 2}, {3, 4}, {3, 10}, {4, 4}, Region::kUpperLidR, Region::kLowerLidR, &r.has_eye_r,
       &r.eye_loop_r},
  };
  for (const EyeSpec& s : eyes) {
    const EyeFrame e = make_eye(face, s.outer, s.inner, s.upper, s.lower, s.lower_outer, s.brow, fapu);
    if (!e.valid) continue;
    *s.has = true;
    for (size_t v = 0; v < mesh.positions.size(); ++v) {
      const glm::dvec3 p = mesh.positions[v];
      if (p.x < e.x_min || p.x > e.x_max || p.z < e.z_min) continue;
      const double y0 = e.line.at(p.x);
      if (p.y >= y0 && p.y <= y0 + e.up)
        r.label[v] = s.up_label;
      else if (p.y < y0 && p.y >= y0 - e.down)
        r.label[v] = s.low_label;
    }
    const glm::vec3 centre = 0.5f * (face.fp_position(s.outer) + face.fp_position(s.inner));
    *s.loop = find_opening_loop(mesh, topo, centre, 0.5 * std::abs(face.fp_position(s.outer).x -
                                                                   face.fp_position(s.inner).x));
  }
  *out = std::move(r);
  return Status::success();
}

bool region_allowed(ZoneCut cut, Side side, Region r) {
  switch (cut) {
    case ZoneCut::kNone: return true;
    case ZoneCut::kAboveMouth: return r != Region::kLowerLip;
    case ZoneCut::kBelowMouth: return r != Region::kUpperLip;
    case ZoneCut::kAboveEyes: return !is_lid(r);
    case ZoneCut::kBelowEyes: return !is_lid(r) && r != Region::kUpperLip && r != Region::kLowerLip;
    case ZoneCut::kEyelids:
      if (side == Side::kLeft) return r == Region::kUpperLidL || r == Region::kLowerLidL;
      if (side == Side::kRight) return r == Region::kUpperLidR || r == Region::kLowerLidR;
      return is_lid(r);
  }
  return true;
}

std::vector<std::uint32_t> compute_zone(const Mesh& skin, const MeshTopology& topo, const FaceRegions& regions,
                                        const LinearMuscle& m, ZoneCut cut, Side side) {
  const size_t n = skin.positions.size();
  std::vector<char> cand(n, 0);
  double best = std::numeric_limits<double>::infinity();
  for (size_t v = 0; v < n; ++v) {
    const glm::dvec3 p = skin.positions[v];
    if (!in_zone(m, p) || !region_allowed(cut, side, regions.label[v])) continue;
    cand[v] = 1;
    best = std::min(best, glm::length(p - m.insertion));
  }
  // Seeds: the candidates near the insertion point (the skin the muscle pulls).
  std::vector<std::uint32_t> seeds;
  const double seed_radius = std::max(1.01 * best, 0.25 * m.rs);
  for (size_t v = 0; v < n; ++v)
    if (cand[v] && glm::length(glm::dvec3(skin.positions[v]) - m.insertion) <= seed_radius)
      seeds.push_back(static_cast<std::uint32_t>(v));
  return connected_zone(topo, cand, seeds);
}

std::vector<std::uint32_t> compute_zone(const Mesh& skin, const MeshTopology& topo, const FaceRegions& regions,
                                        const SphincterMuscle& m, SphincterHalf half, ZoneCut cut, Side side) {
  const size_t n = skin.positions.size();
  const bool eye_labels = side == Side::kLeft ? regions.has_eye_l : side == Side::kRight ? regions.has_eye_r : true;
  std::vector<char> cand(n, 0);
  for (size_t v = 0; v < n; ++v) {
    const glm::dvec3 p = skin.positions[v];
    if (!in_zone(m, p, half)) continue;
    const Region r = regions.label[v];
    if (cut == ZoneCut::kEyelids && eye_labels) {
      if (!region_allowed(cut, side, r)) continue;
      const bool upper = r == Region::kUpperLidL || r == Region::kUpperLidR;
      if (half == SphincterHalf::kUpper && !upper) continue;
      if (half == SphincterHalf::kLower && upper) continue;
    } else if (cut != ZoneCut::kEyelids && !region_allowed(cut, side, r)) {
      continue;
    }
    cand[v] = 1;
  }
  // Seeds: the candidates nearest to the ring points of the ellipse (EP ± a·u, EP ± b·v).
  std::vector<glm::dvec3> ring = {m.epicenter + m.a * m.u, m.epicenter - m.a * m.u};
  if (half != SphincterHalf::kUpper) ring.push_back(m.epicenter + m.b * m.v);
  if (half != SphincterHalf::kLower) ring.push_back(m.epicenter - m.b * m.v);
  std::vector<std::uint32_t> seeds;
  for (const glm::dvec3& q : ring) {
    double best = std::numeric_limits<double>::infinity();
    std::uint32_t arg = 0;
    bool found = false;
    for (size_t v = 0; v < n; ++v)
      if (cand[v]) {
        const double d = glm::length(glm::dvec3(skin.positions[v]) - q);
        if (d < best) {
          best = d;
          arg = static_cast<std::uint32_t>(v);
          found = true;
        }
      }
    if (found) seeds.push_back(arg);
  }
  return connected_zone(topo, cand, seeds);
}

void smooth_field_edges(const MeshTopology& topo, const std::vector<std::uint32_t>& vertices,
                        std::vector<glm::vec3>* deltas, int iterations) {
  const std::uint32_t n = topo.num_vertices;
  std::vector<int> slot(n, -1);  // canonical id -> index into the canonical list
  std::vector<std::uint32_t> canon_ids;
  for (std::uint32_t v : vertices) {
    const std::uint32_t c = topo.canon(v);
    if (slot[c] < 0) {
      slot[c] = static_cast<int>(canon_ids.size());
      canon_ids.push_back(c);
    }
  }
  std::vector<glm::vec3> cur(canon_ids.size(), glm::vec3(0.0f)), next;
  for (size_t i = 0; i < vertices.size(); ++i) cur[slot[topo.canon(vertices[i])]] = (*deltas)[i];
  for (int it = 0; it < iterations; ++it) {
    next = cur;
    for (size_t k = 0; k < canon_ids.size(); ++k) {
      const std::uint32_t c = canon_ids[k];
      const std::uint32_t deg = topo.degree(c);
      if (deg == 0) continue;
      glm::vec3 sum(0.0f);
      for (const std::uint32_t* nb = topo.neighbours_begin(c); nb != topo.neighbours_end(c); ++nb)
        if (slot[*nb] >= 0) sum += cur[slot[*nb]];
      next[k] = 0.5f * cur[k] + 0.5f * sum / static_cast<float>(deg);
    }
    cur.swap(next);
  }
  for (size_t i = 0; i < vertices.size(); ++i) (*deltas)[i] = cur[slot[topo.canon(vertices[i])]];
}

std::vector<std::uint32_t> paper_zone(const Mesh& skin, const LinearMuscle& m) {
  std::vector<std::uint32_t> z;
  for (size_t v = 0; v < skin.positions.size(); ++v)
    if (in_zone(m, glm::dvec3(skin.positions[v]))) z.push_back(static_cast<std::uint32_t>(v));
  return z;
}

std::vector<std::uint32_t> paper_zone(const Mesh& skin, const SphincterMuscle& m) {
  std::vector<std::uint32_t> z;
  for (size_t v = 0; v < skin.positions.size(); ++v)
    if (in_zone(m, glm::dvec3(skin.positions[v]))) z.push_back(static_cast<std::uint32_t>(v));
  return z;
}

}  // namespace fba
