#include "fba/influence_zone.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>
#include <utility>
#include <cstdio>
#include <cstdlib>

#include <glm/geometric.hpp>

namespace fba {
namespace {

// A piecewise-linear curve y(x) through points sorted by x; flat beyond the ends.
double polyline_at(const std::vector<glm::dvec2>& pts, double x) {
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
struct Polyline {
  std::vector<glm::dvec2> pts;  // (x, y), ascending x
  double at(double x) const { return polyline_at(pts, x); }
};

Polyline make_polyline(std::vector<glm::dvec3> pts) {
  std::sort(pts.begin(), pts.end(), [](const glm::dvec3& a, const glm::dvec3& b) { return a.x < b.x; });
  Polyline l;
  for (const auto& p : pts) l.pts.push_back({p.x, p.y});
  return l;
}

// Half-width of the band about the lip line between the inner and outer lip
// corners that belongs to both lips (fraction of MW0).
constexpr double kCommissureBand = 0.01;

// The upper lid reaches at most this share of the way from the lid line to the
// brow's middle FP (4.3/4.4).
constexpr double kLidBrowShare = 0.7;

struct EyeFrame {
  bool valid = false;
  double x_min = 0, x_max = 0;  // band in x
  double z_min = 0;             // vertices behind this are not lids (socket, back of head)
  double up = 0, down = 0;      // band heights above / below the eye line
  Polyline line;
};

EyeFrame make_eye(const Face& face, FpId outer, FpId inner, FpId upper, FpId lower, FpId lower_outer,
                  FpId upper_fold, FpId brow_mid, const Fapu& fapu) {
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
  // The upper lid reaches at least to its fold FP (3.13/3.14, "center of upper
  // outer eyelid"), with a margin of a tenth of that height (the recognition
  // harness's lid polygon has that FP as its top vertex).
  // Placed FPs can put the fold on the brow: the lid stops at kLidBrowShare of
  // the way up to the brow's middle FP.
  if (face.has_fp(upper_fold)) {
    const glm::dvec3 f = face.fp_position(upper_fold);
    double h = f.y - e.line.at(f.x);
    if (face.has_fp(brow_mid)) h = std::min(h, kLidBrowShare * (face.fp_position(brow_mid).y - e.line.at(f.x)));
    e.up = std::max(e.up, 1.1 * h);
  }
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

double mouth_line_y(const FaceRegions& regions, double x) { return polyline_at(regions.mouth_line, x); }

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
    r.mouth_line = line.pts;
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
    // Between the inner and the outer lip corners (the commissure) the line runs
    // on to the outer corners 8.3/8.4; there a band of kCommissureBand·MW0 about
    // the line is left to both lips (where they join, both lips' muscles move it).
    Polyline outer_line = line;
    for (FpId c : {FpId{8, 3}, FpId{8, 4}})
      if (face.has_fp(c)) {
        const glm::dvec3 q = face.fp_position(c);
        if (q.x > outer_line.pts.back().x) outer_line.pts.push_back({q.x, q.y});
        if (q.x < outer_line.pts.front().x) outer_line.pts.insert(outer_line.pts.begin(), glm::dvec2(q.x, q.y));
      }
    const double band = kCommissureBand * fapu.mw0;
    for (size_t v = 0; v < mesh.positions.size(); ++v) {
      const glm::dvec3 p = mesh.positions[v];
      if (p.x <= x_min || p.x >= x_max || p.z < z_min || p.y > y_top || p.y < y_bottom) continue;
      if (p.x <= x_in_min || p.x >= x_in_max) {
        const double dy = p.y - outer_line.at(p.x);
        if (std::abs(dy) > band) r.label[v] = dy > 0 ? Region::kUpperLip : Region::kLowerLip;
        continue;
      }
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
    FpId outer, inner, upper, lower, lower_outer, upper_fold, brow;
    Region up_label, low_label;
    bool* has;
    int* loop;
  };
  const EyeSpec eyes[2] = {
      {{3, 7}, {3, 11}, {3, 1}, {3, 3}, {3, 9}, {3, 13}, {4, 3}, Region::kUpperLidL, Region::kLowerLidL, &r.has_eye_l,
       &r.eye_loop_l},
      {{3, 12}, {3, 8}, {3, 2}, {3, 4}, {3, 10}, {3, 14}, {4, 4}, Region::kUpperLidR, Region::kLowerLidR, &r.has_eye_r,
       &r.eye_loop_r},
  };
  for (const EyeSpec& s : eyes) {
    const EyeFrame e = make_eye(face, s.outer, s.inner, s.upper, s.lower, s.lower_outer, s.upper_fold, s.brow, fapu);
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
  // Only the orbicularis oculi moves an eyelid: every other muscle that reaches
  // one would open or close the eye.
  switch (cut) {
    case ZoneCut::kNone: return !is_lid(r);
    case ZoneCut::kAboveMouth: return r != Region::kLowerLip && !is_lid(r);
    case ZoneCut::kBelowMouth: return r != Region::kUpperLip && !is_lid(r);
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
    if (topo.component[v] < 0) continue;  // used by no triangle: not skin (a seed by distance alone)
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
    if (topo.component[v] < 0) continue;  // used by no triangle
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

namespace {
// The distinct canonical ids of `vertices`, in first-seen order, and per
// canonical id its index in that list (-1 when absent).
void canonical_slots(const MeshTopology& topo, const std::vector<std::uint32_t>& vertices, std::vector<int>* slot,
                     std::vector<std::uint32_t>* canon_ids) {
  slot->assign(topo.num_vertices, -1);
  canon_ids->clear();
  for (std::uint32_t v : vertices) {
    const std::uint32_t c = topo.canon(v);
    if ((*slot)[c] < 0) {
      (*slot)[c] = static_cast<int>(canon_ids->size());
      canon_ids->push_back(c);
    }
  }
}

// Multi-source Dijkstra over the canonical vertices (see geodesic_distances).
std::vector<double> geodesic_from(const std::vector<glm::vec3>& positions, const MeshTopology& topo,
                                  const std::vector<char>& allowed, const std::vector<std::uint32_t>& seeds,
                                  double max_distance) {
  std::vector<double> g(topo.num_vertices, std::numeric_limits<double>::infinity());
  using Item = std::pair<double, std::uint32_t>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> queue;
  for (std::uint32_t c : seeds) {
    if (g[c] == 0.0) continue;
    g[c] = 0.0;
    queue.push({0.0, c});
  }
  while (!queue.empty()) {
    const auto [d, c] = queue.top();
    queue.pop();
    if (d > g[c] || d >= max_distance) continue;
    for (const std::uint32_t* nb = topo.neighbours_begin(c); nb != topo.neighbours_end(c); ++nb) {
      if (!allowed[*nb]) continue;
      const double nd = d + glm::length(glm::dvec3(positions[*nb]) - glm::dvec3(positions[c]));
      if (nd < g[*nb]) {
        g[*nb] = nd;
        queue.push({nd, *nb});
      }
    }
  }
  return g;
}
}  // namespace

// Based on: Dijkstra's shortest paths over the mesh edges (multi-source).
std::vector<double> geodesic_distances(const Mesh& skin, const MeshTopology& topo, const std::vector<char>& allowed,
                                       const std::vector<std::uint32_t>& seeds, double max_distance) {
  return geodesic_from(skin.positions, topo, allowed, seeds, max_distance);
}

// Based on: geodesic_distances from the cut vertices and a raised-cosine ramp
// of the field over `width`.
void fade_field_at_cuts(const Mesh& skin, const MeshTopology& topo, const std::vector<std::uint32_t>& vertices,
                        const std::vector<std::uint32_t>& cut, double width, std::vector<glm::vec3>* deltas) {
  if (vertices.empty() || cut.empty() || !(width > 0.0)) return;
  std::vector<char> in_zone_c(topo.num_vertices, 0);
  for (std::uint32_t v : vertices) in_zone_c[topo.canon(v)] = 1;
  std::vector<std::uint32_t> seeds;
  for (std::uint32_t v : cut)
    if (!in_zone_c[topo.canon(v)]) seeds.push_back(topo.canon(v));
  const std::vector<double> g = geodesic_distances(skin, topo, in_zone_c, seeds, width);
  constexpr double kPi = 3.14159265358979323846;
  for (size_t i = 0; i < vertices.size(); ++i) {
    const double t = std::min(g[topo.canon(vertices[i])] / width, 1.0);
    (*deltas)[i] *= static_cast<float>(0.5 * (1.0 - std::cos(kPi * t)));
  }
}

namespace {
// Whether the triangle (neutral corners p0..p2, deltas d0..d2) folds at some
// weight in (0, k_max]: n(k) = (e1 + k·f1) × (e2 + k·f2), so
// n0 · n(k) = A + B·k + C·k² with A = |n0|² > 0; it folds where that turns negative.
bool folds_within(const glm::dvec3& p0, const glm::dvec3& p1, const glm::dvec3& p2, const glm::dvec3& d0,
                  const glm::dvec3& d1, const glm::dvec3& d2, double k_max) {
  const glm::dvec3 e1 = p1 - p0, e2 = p2 - p0, f1 = d1 - d0, f2 = d2 - d0;
  const glm::dvec3 n0 = glm::cross(e1, e2);
  const double A = glm::dot(n0, n0);
  if (!(A > 0.0)) return false;
  const double B = glm::dot(n0, glm::cross(e1, f2) + glm::cross(f1, e2));
  const double C = glm::dot(n0, glm::cross(f1, f2));
  auto f = [&](double k) { return A + k * (B + k * C); };
  if (f(k_max) < 0.0) return true;
  if (C > 0.0) {
    const double k_min = -B / (2.0 * C);
    if (k_min > 0.0 && k_min < k_max && f(k_min) < 0.0) return true;
  }
  return false;
}
}  // namespace

// Based on: the fold condition of a linearly moved triangle (its normal is
// quadratic in the weight, folds_within) and a smooth scalar mask. The field is
// scaled down around the folding triangles by a raised-cosine dip of depth
// kDip whose geodesic radius R is kDipWidth times what the dip's centre moves
// at k_max: the mask's slope is at most kDip·π/(2R), so the compression it adds
// (displacement times slope) stays under kDip·π/4 and the dip cannot fold a
// triangle itself (the fade_field_at_cuts argument). Directions are kept and
// nothing outside the dips changes. (A Laplacian smoothing of the deltas, the
// former method, is not geometry-aware: on irregular meshes, slivers and
// subdivided faces, it moves each delta towards its neighbours' centroid,
// which folds triangles the analytic field does not.) Folds left by a single
// moving vertex are then undone by turning that vertex's delta (below).
int relax_field_folds(const MeshTopology& topo, const std::vector<glm::uvec3>& triangles,
                      const std::vector<glm::vec3>& neutral, const std::vector<std::uint32_t>& vertices,
                      double full_displacement, double margin, int max_iterations,
                      std::vector<glm::vec3>* deltas) {
  if (vertices.empty() || !(full_displacement > 0.0)) return 0;
  constexpr double kDip = 0.2;
  constexpr double kDipWidth = 2.0;
  // The relaxation must not wipe out the muscle: it stops before the peak
  // falls below kMinPeak of its start.
  constexpr double kMinPeak = 0.3;
  constexpr double kPi = 3.14159265358979323846;
  std::vector<int> slot;  // canonical id -> index into canon_ids
  std::vector<std::uint32_t> canon_ids;
  canonical_slots(topo, vertices, &slot, &canon_ids);
  const size_t ns = canon_ids.size();
  std::vector<glm::dvec3> base(ns, glm::dvec3(0.0));
  for (size_t i = 0; i < vertices.size(); ++i) base[slot[topo.canon(vertices[i])]] = glm::dvec3((*deltas)[i]);
  std::vector<double> mask(ns, 1.0), saved;
  std::vector<char> in_zone_c(topo.num_vertices, 0);
  for (std::uint32_t c : canon_ids) in_zone_c[c] = 1;
  auto delta_of = [&](std::uint32_t v) {
    const int s = slot[topo.canon(v)];
    return s < 0 ? glm::dvec3(0.0) : mask[s] * base[s];
  };
  auto peak = [&] {
    double m = 0.0;
    for (size_t k = 0; k < ns; ++k) m = std::max(m, mask[k] * glm::length(base[k]));
    return m;
  };
  const double start_peak = peak();
  if (!(start_peak > 0.0)) return 0;
  double k_max = margin * full_displacement / start_peak;
  std::vector<char> tri_seen(triangles.size(), 0);
  std::vector<std::uint32_t> zone_tris;
  for (std::uint32_t c : canon_ids)
    for (std::uint32_t k = topo.vertex_face_offsets[c]; k < topo.vertex_face_offsets[c + 1]; ++k) {
      const std::uint32_t t = topo.vertex_faces[k];
      if (t < triangles.size() && !tri_seen[t]) {
        tri_seen[t] = 1;
        zone_tris.push_back(t);
      }
    }
  auto folds = [&](std::uint32_t t) {
    const glm::uvec3& tr = triangles[t];
    return folds_within(glm::dvec3(neutral[tr.x]), glm::dvec3(neutral[tr.y]), glm::dvec3(neutral[tr.z]),
                        delta_of(tr.x), delta_of(tr.y), delta_of(tr.z), k_max);
  };
  std::vector<std::uint32_t> bad, seeds;
  auto find_bad = [&] {
    bad.clear();
    for (std::uint32_t t : zone_tris)
      if (folds(t)) bad.push_back(t);
  };
  find_bad();
  for (int pass = 0; pass < max_iterations && !bad.empty(); ++pass) {
    seeds.clear();
    double moved = 0.0;  // the largest displacement of a dip centre at k_max
    for (std::uint32_t t : bad)
      for (std::uint32_t v : {triangles[t].x, triangles[t].y, triangles[t].z}) {
        const std::uint32_t c = topo.canon(v);
        if (slot[c] < 0) continue;
        seeds.push_back(c);
        moved = std::max(moved, k_max * glm::length(delta_of(v)));
      }
    const double radius = kDipWidth * moved;
    if (seeds.empty() || !(radius > 0.0)) break;
    const std::vector<double> g = geodesic_from(neutral, topo, in_zone_c, seeds, radius);
    saved = mask;
    for (size_t k = 0; k < ns; ++k) {
      const double d = g[canon_ids[k]];
      if (!(d < radius)) continue;
      mask[k] *= 1.0 - kDip * 0.5 * (1.0 + std::cos(kPi * d / radius));
    }
    const double p = peak();
    if (!(p > kMinPeak * start_peak)) {
      mask.swap(saved);
      k_max = margin * full_displacement / peak();
      find_bad();
      break;
    }
    k_max = margin * full_displacement / p;
    find_bad();
  }
  // What a dip cannot undo: a triangle folded by one moving vertex, typically
  // the peak of a zone of a few vertices on a coarse mesh (scaling it only
  // raises the weight of full contraction). Such a fold is linear in that
  // vertex's delta d: n0 · n(k) = A + k·(d · w), w = n0 × (b − a) for the
  // triangle (a, b, d's vertex), so it folds at k_max exactly when the unit
  // direction u = d/|d| has u · ŵ < t = −A/(k_max·|d|·|w|). The delta is turned
  // (its length kept, so k_max stays) in the plane of u and ŵ until u · ŵ = t
  // with a margin, by at most kMaxTilt; the pull stays within kMaxTilt of
  // Waters' direction towards AP.
  constexpr double kMaxTilt = 20.0 * kPi / 180.0;
  constexpr double kTiltMargin = 0.95;  // aim at 95% of the allowed crossing
  if (!bad.empty()) {
    const std::vector<glm::dvec3> untilted = base;
    const size_t folds_before = bad.size();
    for (std::uint32_t t : bad) {
      const glm::uvec3& tr = triangles[t];
      const std::uint32_t vs[3] = {tr.x, tr.y, tr.z};
      int mover = -1, moving = 0;
      for (int j = 0; j < 3; ++j)
        if (glm::length(delta_of(vs[j])) > 0.0) {
          ++moving;
          mover = j;
        }
      if (moving != 1) continue;
      const int s = slot[topo.canon(vs[mover])];
      const glm::dvec3 a(neutral[vs[(mover + 1) % 3]]), b(neutral[vs[(mover + 2) % 3]]), c(neutral[vs[mover]]);
      const glm::dvec3 n0 = glm::cross(b - a, c - a);
      const glm::dvec3 w = glm::cross(n0, b - a);
      const glm::dvec3 d = mask[s] * base[s];
      const double len = glm::length(d), wl = glm::length(w);
      if (!(len > 0.0) || !(wl > 0.0)) continue;
      const glm::dvec3 u = d / len, wh = w / wl;
      const double cu = glm::dot(u, wh);
      const double target = -kTiltMargin * glm::dot(n0, n0) / (k_max * len * wl);
      if (cu >= target || target <= -1.0) continue;
      const glm::dvec3 perp = u - cu * wh;
      const double pl = glm::length(perp);
      if (!(pl > 0.0)) continue;
      if (std::acos(std::clamp(cu, -1.0, 1.0)) - std::acos(std::clamp(target, -1.0, 1.0)) > kMaxTilt) continue;
      const glm::dvec3 u2 = target * wh + std::sqrt(1.0 - target * target) * (perp / pl);
      base[s] = (len / mask[s]) * u2;
    }
    find_bad();
    if (bad.size() >= folds_before) {  // the turn folded a neighbour instead: undone
      base = untilted;
      find_bad();
    }
  }
  for (size_t i = 0; i < vertices.size(); ++i) {
    const int s = slot[topo.canon(vertices[i])];
    (*deltas)[i] = glm::vec3(mask[s] * base[s]);
  }
  return static_cast<int>(bad.size());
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
