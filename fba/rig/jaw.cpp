#include "fba/rig/jaw.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <glm/geometric.hpp>

#include "fba/face/raised_cosine.h"

namespace fba {
namespace {

constexpr double kPi = 3.14159265358979323846;
// Width (σ, in MW0) the jaw/head transition spans at least, whatever the mesh's
// resolution: 0.2 MW0 is what 8 Jacobi steps gave Song (the finest sample
// face), so the sample faces keep their weights and finer meshes get more steps.
constexpr double kJawBlendWidth = 0.2;


std::uint32_t nearest_on_loop(const Mesh& mesh, const BoundaryLoop& loop, const glm::dvec3& p) {
  double best = std::numeric_limits<double>::infinity();
  std::uint32_t arg = loop.vertices.empty() ? 0 : loop.vertices[0];
  for (std::uint32_t v : loop.vertices) {
    const double d = glm::length(glm::dvec3(mesh.positions[v]) - p);
    if (d < best) {
      best = d;
      arg = v;
    }
  }
  return arg;
}

// The loop path from `from` (near 2.3) to `to` (a corner): the shorter of the two
// directions (the other runs round the far corner and the upper lip); on a tie
// the one whose vertices lie lower.
std::vector<std::uint32_t> lower_path(const Mesh& mesh, const BoundaryLoop& loop, std::uint32_t from,
                                      std::uint32_t to) {
  std::vector<std::uint32_t> best;
  double best_y = std::numeric_limits<double>::infinity();
  for (int dir : {+1, -1}) {
    std::vector<std::uint32_t> path = loop_path(loop, from, to, dir);
    if (path.empty()) continue;
    double y = 0.0;
    for (std::uint32_t v : path) y += mesh.positions[v].y;
    y /= static_cast<double>(path.size());
    const bool shorter = best.empty() || path.size() < best.size();
    if (shorter || (path.size() == best.size() && y < best_y)) {
      best_y = y;
      best = std::move(path);
    }
  }
  return best;
}

// Mean squared length of the skin edges with an end of non-zero weight (model
// units²): the mesh's resolution where the jaw's weights change.
double mean_squared_edge(const Mesh& mesh, const MeshTopology& topo, const std::vector<float>& wc) {
  double sum = 0.0;
  int count = 0;
  for (const TopoEdge& e : topo.edges) {
    if (!(wc[e.a] > 0.0f || wc[e.b] > 0.0f)) continue;
    const glm::dvec3 d = glm::dvec3(mesh.positions[e.a]) - glm::dvec3(mesh.positions[e.b]);
    sum += glm::dot(d, d);
    ++count;
  }
  return count > 0 ? sum / count : 0.0;
}

// Jacobi steps w <- (w + mean of the neighbours' w) / 2 on the canonical
// vertices that are not held. Each step spreads a step of w over a further
// σ² ≈ ⟨e²⟩/4 (⟨e²⟩: mean squared edge length), so a transition of width σ
// (model units) takes 4σ²/⟨e²⟩ steps: the count comes from the geometry, not
// the mesh's resolution (a subdivided face gets the same weights, not a
// sharper transition).
int jacobi_steps_for(double sigma, double mean_edge2, int at_least) {
  if (!(mean_edge2 > 0.0) || !(sigma > 0.0)) return at_least;
  const double steps = std::ceil(4.0 * sigma * sigma / mean_edge2);
  return static_cast<int>(std::clamp(steps, static_cast<double>(at_least), 400.0));
}

void smooth_weights(const MeshTopology& topo, const std::vector<char>& held, int steps, std::vector<float>* wc) {
  std::vector<float> next(wc->size(), 0.0f);
  for (int iter = 0; iter < steps; ++iter) {
    for (std::uint32_t c = 0; c < topo.num_vertices; ++c) {
      next[c] = (*wc)[c];
      if (held[c] || topo.canon(c) != c) continue;
      const std::uint32_t deg = topo.degree(c);
      if (deg == 0) continue;
      float sum = 0.0f;
      for (const std::uint32_t* it = topo.neighbours_begin(c); it != topo.neighbours_end(c); ++it) sum += (*wc)[*it];
      next[c] = 0.5f * (*wc)[c] + 0.5f * sum / static_cast<float>(deg);
    }
    wc->swap(next);
  }
}

}  // namespace

// Based on: Bouzid et al. §4.3.1 (profile-plane projection, angular sector
// (2.14, 10.8, 8.3) with apex 10.8, the inner lower-lip contour walked along the
// boundary edges from the edge nearest 2.3 to the lip corners), with the
// additions stated in jaw.h (mouth-line lower lip, smooth sector edges, corner
// fade). The sector alone misses the inner lower lip (it lies above the
// 10.8 -> 8.3 ray) and takes nothing of the upper lip; the mouth line supplies
// the lower lip on open and closed mouths alike.
Status detect_jaw(const Face& face, int skin, const MeshTopology& topo, const FaceRegions& regions,
                  const Fapu& fapu, JawDetection* out, std::string* note) {
  if (skin < 0 || skin >= static_cast<int>(face.meshes.size()))
    return Status::error(Errc::kInvalidArgument, "detect_jaw: no skin mesh");
  const Mesh& mesh = face.meshes[skin];
  std::string missing;
  auto need = [&](FpId a, FpId b) -> std::optional<glm::dvec3> {
    if (face.has_fp(a)) return glm::dvec3(face.fp_position(a));
    if (face.has_fp(b)) {
      glm::dvec3 p = face.fp_position(b);
      p.x = -p.x;  // the mirror point (the face is symmetric about x = 0)
      return p;
    }
    missing += (missing.empty() ? "" : ", ") + to_string(a);
    return std::nullopt;
  };
  const auto chin = need({2, 1}, {2, 1});
  const auto jaw_corner = need({2, 14}, {2, 13});
  const auto lip_corner = need({8, 3}, {8, 4});
  if (!missing.empty())
    return Status::error(Errc::kMissingFeaturePoint, "jaw detection needs feature points " + missing);
  JawDetection j;
  std::string notes;
  glm::dvec3 pivot;
  glm::dvec3 normal(-1.0, 0.0, 0.0);
  glm::dvec3 plane_point(0.0);
  if (face.has_fp({10, 8}) || face.has_fp({10, 7})) {
    const glm::dvec3 lobe_r = face.has_fp({10, 8}) ? glm::dvec3(face.fp_position({10, 8}))
                                                   : glm::dvec3(-face.fp_position({10, 7}).x,
                                                                face.fp_position({10, 7}).y,
                                                                face.fp_position({10, 7}).z);
    const glm::dvec3 lobe_l = face.has_fp({10, 7}) ? glm::dvec3(face.fp_position({10, 7}))
                                                   : glm::dvec3(-lobe_r.x, lobe_r.y, lobe_r.z);
    pivot = lobe_r;
    plane_point = 0.5 * (lobe_r + lobe_l);
    const glm::dvec3 n = lobe_r - plane_point;
    if (glm::length(n) > 0.0) normal = glm::normalize(n);
    if (!face.has_fp({10, 8})) notes += "jaw pivot: 10.8 mirrored from 10.7; ";
  } else {
    // No ear lobes: put the axis above the jaw corner, halfway up to the nose
    // base, a quarter mouth width behind it (roughly the temporomandibular joint).
    const double y_top = face.has_fp({9, 15}) ? face.fp_position({9, 15}).y : chin->y + 3.0 * fapu.mns0;
    pivot = glm::dvec3(jaw_corner->x, jaw_corner->y + 0.5 * (y_top - jaw_corner->y),
                       jaw_corner->z - 0.25 * fapu.mw0);
    plane_point = glm::dvec3(0.0, pivot.y, pivot.z);
    notes += "jaw pivot estimated from 2.14 and 9.15 (no 10.7/10.8); ";
  }
  j.pivot = glm::vec3(pivot);

  // Profile-plane coordinates: e1 = Y made orthogonal to the normal, e2 = normal × e1.
  glm::dvec3 e1 = glm::dvec3(0, 1, 0) - normal.y * normal;
  e1 = glm::length(e1) > 0 ? glm::normalize(e1) : glm::dvec3(0, 1, 0);
  const glm::dvec3 e2 = glm::cross(normal, e1);
  auto project = [&](const glm::dvec3& p) { return glm::dvec2(glm::dot(p - plane_point, e1), glm::dot(p - plane_point, e2)); };
  const glm::dvec2 p1 = project(*jaw_corner), p2 = project(pivot), p3 = project(*lip_corner);
  const glm::dvec2 a = p1 - p2, b = p3 - p2;
  auto cross2 = [](glm::dvec2 u, glm::dvec2 v) { return u.x * v.y - u.y * v.x; };
  const double sector = std::atan2(std::abs(cross2(a, b)), glm::dot(a, b));  // in (0, π)
  const double orient = cross2(a, b) >= 0 ? 1.0 : -1.0;

  const size_t n = mesh.positions.size();
  j.weight.assign(n, 0.0f);
  for (size_t v = 0; v < n; ++v) {
    const glm::dvec3 p = mesh.positions[v];
    const glm::dvec2 q = project(p) - p2;
    if (glm::length(q) <= 0.0) continue;
    const double from_a = std::atan2(orient * cross2(a, q), glm::dot(a, q));  // signed angle a -> q
    if (from_a < 0.0 || from_a > sector) continue;
    if (regions.label[v] == Region::kUpperLip) continue;
    j.chin.push_back(static_cast<std::uint32_t>(v));
    const double t = from_a / sector;  // 0 at the jaw-corner ray, 1 at the lip-corner ray
    const double edge = 0.15;
    j.weight[v] = static_cast<float>(raised_cosine_ramp(t / edge) * raised_cosine_ramp((1.0 - t) / edge));
  }
  for (size_t v = 0; v < n; ++v)
    if (regions.label[v] == Region::kLowerLip) {
      j.lower_lip.push_back(static_cast<std::uint32_t>(v));
      j.weight[v] = 1.0f;
    }

  // The paper's inner lower-lip contour walk, when the mouth is open in the mesh.
  if (regions.mouth_loop >= 0 && face.has_fp({2, 3})) {
    const BoundaryLoop& loop = topo.boundary_loops[regions.mouth_loop];
    // Start on the lower lip's side of the loop (2.3 may lie nearer an upper-lip
    // vertex when the lips almost touch).
    BoundaryLoop lower_side;
    for (std::uint32_t v : loop.vertices)
      if (regions.label[v] == Region::kLowerLip) lower_side.vertices.push_back(v);
    const std::uint32_t from =
        nearest_on_loop(mesh, lower_side.vertices.empty() ? loop : lower_side, face.fp_position({2, 3}));
    // Walk to the inner lip corners (2.4/2.5), which lie on the loop; the
    // paper's 8.3/8.4 (outer corners) when the inner ones are missing.
    for (auto [inner, outer] : {std::pair<FpId, FpId>{{2, 4}, {8, 3}}, std::pair<FpId, FpId>{{2, 5}, {8, 4}}}) {
      const FpId c = face.has_fp(inner) ? inner : outer;
      if (!face.has_fp(c)) continue;
      const std::uint32_t to = nearest_on_loop(mesh, loop, face.fp_position(c));
      for (std::uint32_t v : lower_path(mesh, loop, from, to)) j.inner_lower_lip.push_back(v);
    }
    std::sort(j.inner_lower_lip.begin(), j.inner_lower_lip.end());
    j.inner_lower_lip.erase(std::unique(j.inner_lower_lip.begin(), j.inner_lower_lip.end()), j.inner_lower_lip.end());
    j.contour_source = ContourSource::kBoundaryWalk;
    // Contour vertices and every vertex welded to them move fully with the jaw.
    std::vector<char> on_contour(n, 0);
    for (std::uint32_t c : j.inner_lower_lip) on_contour[c] = 1;
    for (size_t v = 0; v < n; ++v)
      if (on_contour[topo.canon(static_cast<std::uint32_t>(v))] && regions.label[v] != Region::kUpperLip)
        j.weight[v] = 1.0f;
  } else {
    j.contour_source = ContourSource::kMouthLine;
    notes += "mouth closed in the mesh: inner lower lip from the FP mouth line; ";
  }

  // Smooth the sector's edges over the mesh, with the lips held (upper 0,
  // lower 1), so the jaw/head transition spans several rings of vertices
  // instead of one: at least 8 Jacobi steps, more on a fine mesh, so it spans
  // at least kJawBlendWidth · MW0.
  const std::uint32_t nc = topo.num_vertices;
  std::vector<float> wc(nc, 0.0f);
  std::vector<char> held(nc, 0);
  for (size_t v = 0; v < n; ++v) {
    const std::uint32_t c = topo.canon(static_cast<std::uint32_t>(v));
    wc[c] = std::max(wc[c], j.weight[v]);
    if (regions.label[v] == Region::kUpperLip) {
      held[c] = 1;
      wc[c] = 0.0f;
    } else if (regions.label[v] == Region::kLowerLip) {
      held[c] = 1;
    }
  }
  const double edge2 = mean_squared_edge(mesh, topo, wc);
  smooth_weights(topo, held, jacobi_steps_for(kJawBlendWidth * fapu.mw0, edge2, 8), &wc);
  for (size_t v = 0; v < n; ++v) j.weight[v] = wc[topo.canon(static_cast<std::uint32_t>(v))];

  // Corner fade: every vertex near a lip corner moves halfway, so the corners
  // stretch instead of tearing.
  const double radius = 0.3 * fapu.mw0;
  for (FpId c : {FpId{8, 3}, FpId{8, 4}}) {
    if (!face.has_fp(c) || !(radius > 0.0)) continue;
    const glm::dvec3 pc = face.fp_position(c);
    for (size_t v = 0; v < n; ++v) {
      const double d = glm::length(glm::dvec3(mesh.positions[v]) - pc);
      if (d >= radius) continue;
      const double s = raised_cosine_ramp(d / radius);
      j.weight[v] = static_cast<float>(0.5 * (1.0 - s) + s * j.weight[v]);
    }
  }
  if (note) *note = notes;
  *out = std::move(j);
  return Status::success();
}

// Based on: eq. 3 (rotation about the X-parallel axis through the pivot): with
// the chin at (y, z) = R·(cos θ, sin θ) relative to the pivot, rotating by φ
// gives y' = R·cos(θ + φ); y' = y − drop gives φ = acos((y − drop)/R) − θ.
double jaw_open_angle(glm::vec2 chin_yz, double drop) {
  const double y = chin_yz.x, z = chin_yz.y;
  const double r = std::sqrt(y * y + z * z);
  if (!(r > 0.0) || !(drop > 0.0)) return 0.0;
  const double theta = std::atan2(z, y);
  const double target = std::max(y - drop, -r);
  double phi = std::acos(std::clamp(target / r, -1.0, 1.0)) - theta;
  // Our rotation is about +X: (y, z) -> (y cos φ − z sin φ, y sin φ + z cos φ), i.e.
  // the angle θ' = θ + φ measured from +Y towards +Z... with the chin in front
  // (z > 0) θ ∈ (0, π) and opening decreases y, so φ > 0 moves θ towards π.
  if (phi < 0.0) phi += 2.0 * kPi;
  return phi;
}

}  // namespace fba
