#include "fba/muscles/influence_zone.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>
#include <utility>
#include <cstdio>
#include <cstdlib>

#include <glm/geometric.hpp>

#include "fba/face/raised_cosine.h"
#include "fba/face/triangle_fold.h"

namespace fba {
namespace {

// Seeded flood fill over canonical vertices: keeps the candidates connected to a seed.
std::vector<std::uint32_t> connected_zone(const MeshTopology& topo, const std::vector<char>& candidate,
                                          const std::vector<std::uint32_t>& seeds) {
  const std::vector<char> reached = connected_canonical(topo, candidate, seeds);
  std::vector<std::uint32_t> zone;
  for (std::uint32_t v = 0; v < topo.num_vertices; ++v)
    if (candidate[v] && reached[topo.canon(v)]) zone.push_back(v);
  return zone;
}

}  // namespace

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

// Based on: depth-first flood fill over the canonical vertices' edges.
std::vector<char> connected_canonical(const MeshTopology& topo, const std::vector<char>& candidate,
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
  return reached;
}

std::vector<std::uint32_t> compute_zone(const Mesh& skin, const MeshTopology& topo, const FaceRegions& regions,
                                        const LinearMuscle& m, ZoneCut cut, Side side,
                                        const std::vector<char>* also_allowed) {
  const size_t n = skin.positions.size();
  std::vector<char> cand(n, 0);
  double best = std::numeric_limits<double>::infinity();
  for (size_t v = 0; v < n; ++v) {
    const glm::dvec3 p = skin.positions[v];
    if (topo.component[v] < 0) continue;  // used by no triangle: not skin (a seed by distance alone)
    if (!in_zone(m, p)) continue;
    if (!region_allowed(cut, side, regions.label[v]) && !(also_allowed && (*also_allowed)[v])) continue;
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
    // With lid labels the halves are told apart by them (the plane through
    // EP across v tilts with the lower lid's fold 3.9, and puts a protruding
    // upper lid margin on the lower side): the whole ellipsoid, then the labels.
    const bool by_label = cut == ZoneCut::kEyelids && eye_labels;
    if (!in_zone(m, p, by_label ? SphincterHalf::kWhole : half)) continue;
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

// Multi-source Dijkstra over the canonical vertices (see geodesic_distances),
// walking only the edges (c, nb) with allowed[nb] and edge_ok(c, nb).
template <class EdgeOk>
std::vector<double> geodesic_from(const std::vector<glm::vec3>& positions, const MeshTopology& topo,
                                  const std::vector<char>& allowed, const std::vector<std::uint32_t>& seeds,
                                  double max_distance, EdgeOk edge_ok) {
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
      if (!allowed[*nb] || !edge_ok(c, *nb)) continue;
      const double nd = d + glm::length(glm::dvec3(positions[*nb]) - glm::dvec3(positions[c]));
      if (nd < g[*nb]) {
        g[*nb] = nd;
        queue.push({nd, *nb});
      }
    }
  }
  return g;
}

bool any_edge(std::uint32_t, std::uint32_t) { return true; }
}  // namespace

// Based on: Dijkstra's shortest paths over the mesh edges (multi-source).
std::vector<double> geodesic_distances(const Mesh& skin, const MeshTopology& topo, const std::vector<char>& allowed,
                                       const std::vector<std::uint32_t>& seeds, double max_distance) {
  return geodesic_from(skin.positions, topo, allowed, seeds, max_distance, any_edge);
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
  for (size_t i = 0; i < vertices.size(); ++i) {
    const double t = std::min(g[topo.canon(vertices[i])] / width, 1.0);
    (*deltas)[i] *= static_cast<float>(raised_cosine_ramp(t));
  }
}

// Based on: Dijkstra's shortest paths over the mesh edges (geodesic_from,
// with the lip seam's edges left out) and the raised-cosine ramp bound of
// fade_field_at_cuts.
void carry_field_across_commissure(const Mesh& skin, const MeshTopology& topo, const FaceRegions& regions,
                                   Region other, const std::vector<std::uint32_t>& other_vertices,
                                   const std::vector<glm::vec3>& other_deltas, double width,
                                   std::vector<std::uint32_t>* vertices, std::vector<glm::vec3>* deltas) {
  if (vertices->empty() || other_vertices.empty() || !(width > 0.0)) return;
  const std::uint32_t n = topo.num_vertices;
  std::vector<char> in_field(n, 0), allowed(n, 0);
  for (std::uint32_t v : *vertices) in_field[topo.canon(v)] = 1;
  for (std::uint32_t v : other_vertices)
    if (!in_field[topo.canon(v)] && regions.label[v] == other) allowed[topo.canon(v)] = 1;
  auto seam = [&](std::uint32_t a, std::uint32_t b) {
    const Region ra = regions.label[a], rb = regions.label[b];
    return (ra == Region::kUpperLip && rb == Region::kLowerLip) || (ra == Region::kLowerLip && rb == Region::kUpperLip);
  };
  // Seeds: the field's vertices next to an allowed vertex of the other lip by a non-seam edge.
  std::vector<std::uint32_t> seeds;
  for (std::uint32_t c = 0; c < n; ++c)
    if (in_field[c] && topo.canon(c) == c)
      for (const std::uint32_t* nb = topo.neighbours_begin(c); nb != topo.neighbours_end(c); ++nb)
        if (allowed[*nb] && !seam(c, *nb)) {
          seeds.push_back(c);
          break;
        }
  const std::vector<double> g =
      geodesic_from(skin.positions, topo, allowed, seeds, width, [&](std::uint32_t a, std::uint32_t b) { return !seam(a, b); });
  constexpr double kPi = 3.14159265358979323846;
  std::vector<std::pair<std::uint32_t, glm::vec3>> merged;
  merged.reserve(vertices->size() + other_vertices.size());
  for (size_t i = 0; i < vertices->size(); ++i) merged.push_back({(*vertices)[i], (*deltas)[i]});
  for (size_t i = 0; i < other_vertices.size(); ++i) {
    const std::uint32_t c = topo.canon(other_vertices[i]);
    if (!allowed[c] || !(g[c] < width)) continue;
    const double w = 0.5 * (1.0 + std::cos(kPi * g[c] / width));
    if (w <= 0.0) continue;
    merged.push_back({other_vertices[i], static_cast<float>(w) * other_deltas[i]});
  }
  std::sort(merged.begin(), merged.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  vertices->clear();
  deltas->clear();
  for (const auto& [v, d] : merged) {
    vertices->push_back(v);
    deltas->push_back(d);
  }
}


// Based on: the fold condition of a linearly moved triangle (its normal is
// quadratic in the weight: first_fold_weight, fba/face/triangle_fold.h) and a smooth scalar mask. The field is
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
    const glm::dvec3 p0(neutral[tr.x]), d0 = delta_of(tr.x);
    return first_fold_weight(glm::dvec3(neutral[tr.y]) - p0, glm::dvec3(neutral[tr.z]) - p0, delta_of(tr.y) - d0,
                             delta_of(tr.z) - d0) <= k_max;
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
    const std::vector<double> g = geodesic_from(neutral, topo, in_zone_c, seeds, radius, any_edge);
    saved = mask;
    for (size_t k = 0; k < ns; ++k) {
      const double d = g[canon_ids[k]];
      if (!(d < radius)) continue;
      mask[k] *= 1.0 - kDip * raised_cosine_falloff(d, radius);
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
