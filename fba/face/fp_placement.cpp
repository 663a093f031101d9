// Geometry-based FP placement. Based on: see the header (FP definitions,
// boundary loops as openings per the paper §4.3.1, neoclassical facial canons).
#include "fba/face/fp_placement.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>

#include <glm/common.hpp>
#include <glm/geometric.hpp>

namespace fba {
namespace {

// Smallest and largest x of the mesh's vertices (+inf and -inf when it has none).
struct XRange {
  float lo, hi;
};
XRange x_range(const Mesh& mesh) {
  XRange r{std::numeric_limits<float>::infinity(), -std::numeric_limits<float>::infinity()};
  for (const glm::vec3& p : mesh.positions) {
    r.lo = std::min(r.lo, p.x);
    r.hi = std::max(r.hi, p.x);
  }
  return r;
}

// Lowest z a front-projection candidate at (x, y) may have: the front-most
// surface hit by the ray along -Z through (x, y) (largest z among the
// triangles covering it) less 20% of the mesh width; -inf when no triangle
// covers (x, y). Keeps a sparse mesh's back-of-head vertices, which can be
// nearer in XY than any front vertex, out of the projection.
float front_min_z(const Mesh& mesh, glm::vec2 xy) {
  float hit = -std::numeric_limits<float>::infinity();
  for (const glm::uvec3& t : mesh.triangles) {
    if (t.x >= mesh.positions.size() || t.y >= mesh.positions.size() || t.z >= mesh.positions.size()) continue;
    const glm::vec3 &a = mesh.positions[t.x], &b = mesh.positions[t.y], &c = mesh.positions[t.z];
    const float d = (b.x - a.x) * (c.y - a.y) - (c.x - a.x) * (b.y - a.y);
    if (std::fabs(d) < 1e-12f) continue;
    const float u = ((xy.x - a.x) * (c.y - a.y) - (c.x - a.x) * (xy.y - a.y)) / d;
    const float w = ((b.x - a.x) * (xy.y - a.y) - (xy.x - a.x) * (b.y - a.y)) / d;
    if (u < 0 || w < 0 || u + w > 1) continue;
    hit = std::max(hit, a.z + u * (b.z - a.z) + w * (c.z - a.z));
  }
  if (!std::isfinite(hit)) return hit;
  const XRange x = x_range(mesh);
  return hit - 0.2f * (x.hi - x.lo);
}

// The vertex of largest z among those `accept` admits, not behind `min_z`,
// within `radius` of xy in the XY plane, the radius doubled up to
// attempts - 1 times; -1 when none qualifies.
template <class Accept>
int largest_z_within(const Mesh& mesh, glm::vec2 xy, float radius, int attempts, float min_z, Accept accept) {
  for (int attempt = 0; attempt < attempts; ++attempt, radius *= 2) {
    int best = -1;
    float bz = -std::numeric_limits<float>::infinity();
    const float r2 = radius * radius;
    for (size_t v = 0; v < mesh.positions.size(); ++v) {
      const glm::vec3& p = mesh.positions[v];
      if (p.z < min_z || !accept(p)) continue;
      const float dx = p.x - xy.x, dy = p.y - xy.y;
      if (dx * dx + dy * dy <= r2 && p.z > bz) {
        bz = p.z;
        best = static_cast<int>(v);
      }
    }
    if (best >= 0) return best;
  }
  return -1;
}

struct Ctx {
  Face* face = nullptr;
  int skin = -1;
  const Mesh* mesh = nullptr;
  MeshTopology topo;
  double x0 = 0;
  glm::vec3 lo{0.0f}, hi{0.0f};
  float width = 1, height = 1;
  PlacementReport* report = nullptr;

  bool has(FpId id) const { return face->has_fp(id); }
  glm::vec3 pos(FpId id) const { return face->fp_position(id); }
  void put_vertex(FpId id, int v, const std::string& rule) {
    if (has(id) || v < 0) return;
    FeaturePoint fp;
    fp.mesh = skin;
    fp.vertex = v;
    fp.position = mesh->positions[static_cast<size_t>(v)];
    face->set_fp(id, fp);
    report->placed.push_back({id, rule});
  }
  void put_point(FpId id, glm::vec3 p, const std::string& rule) {
    if (has(id)) return;
    FeaturePoint fp;
    fp.position = p;
    face->set_fp(id, fp);
    report->placed.push_back({id, rule});
  }
  // Front projection; for off-midline targets only vertices on the target's
  // side (at least a quarter of its offset from x0) qualify, so left/right
  // twins never collapse onto one midline vertex of a sparse mesh.
  int front_vertex(double x, double y) const {
    const glm::vec2 xy{static_cast<float>(x), static_cast<float>(y)};
    const double off = x - x0;
    if (std::fabs(off) < 0.005 * width) return project_front(*mesh, xy, 0.015f * width);
    const int v = largest_z_within(*mesh, xy, 0.015f * width, 5, front_min_z(*mesh, xy), [&](const glm::vec3& p) {
      return !((p.x - x0) * (off > 0 ? 1 : -1) < 0.25 * std::fabs(off));
    });
    return v >= 0 ? v : project_front(*mesh, xy, 0.015f * width);
  }
  void put_front(FpId id, double x, double y, const std::string& rule) {
    if (!has(id)) put_vertex(id, front_vertex(x, y), rule);
  }
  // Midline vertices (|x - x0| small), used by profile searches.
  std::vector<std::uint32_t> midline;
};

std::vector<std::uint32_t> midline_vertices(const Mesh& m, double x0, float width) {
  std::vector<std::uint32_t> out;
  for (float tol : {0.01f, 0.02f, 0.04f}) {
    out.clear();
    for (size_t v = 0; v < m.positions.size(); ++v)
      if (std::fabs(m.positions[v].x - x0) <= tol * width) out.push_back(static_cast<std::uint32_t>(v));
    if (out.size() >= 20) break;
  }
  return out;
}

// Front-most midline vertex with y in (y_lo, y_hi) in the front half of the
// skin's depth (so a y band with no front vertex never yields the back of the
// head); -1 if none.
int front_most_midline(const Ctx& c, double y_lo, double y_hi) {
  int best = -1;
  float bz = 0.5f * (c.lo.z + c.hi.z);
  for (std::uint32_t v : c.midline) {
    const glm::vec3& p = c.mesh->positions[v];
    if (p.y > y_lo && p.y < y_hi && p.z > bz) {
      bz = p.z;
      best = static_cast<int>(v);
    }
  }
  return best;
}

// Midline front profile: per y bin (top to bottom), the front-most midline vertex.
struct ProfileSample {
  double y;
  double z;
  int vertex;
};
std::vector<ProfileSample> front_profile(const Ctx& c, double y_lo, double y_hi, int bins) {
  std::vector<ProfileSample> prof;
  const double step = (y_hi - y_lo) / bins;
  for (int b = 0; b < bins; ++b) {
    const double top = y_hi - b * step, bottom = top - step;
    const int v = front_most_midline(c, bottom, top);
    if (v >= 0) prof.push_back({c.mesh->positions[static_cast<size_t>(v)].y, c.mesh->positions[static_cast<size_t>(v)].z, v});
  }
  return prof;
}

// Deepest (min z) front-profile vertex with y in (y_lo, y_hi); -1 if none.
int deepest_profile(const Ctx& c, double y_lo, double y_hi) {
  const auto prof = front_profile(c, y_lo, y_hi, 24);
  int best = -1;
  double bz = std::numeric_limits<double>::infinity();
  for (const ProfileSample& s : prof)
    if (s.z < bz) {
      bz = s.z;
      best = s.vertex;
    }
  return best;
}

}  // namespace

double midline_x(const Face& face) {
  double sum = 0;
  int n = 0;
  for (const FpInfo& info : fp_table())
    if (info.side == Side::kLeft && face.has_fp(info.id) && face.has_fp(info.twin)) {
      sum += 0.5 * (face.fp_position(info.id).x + face.fp_position(info.twin).x);
      ++n;
    }
  if (n > 0) return sum / n;
  const int skin = face.find_mesh(MeshRole::kSkin);
  if (skin < 0 || face.meshes[static_cast<size_t>(skin)].positions.empty()) return 0.0;
  const XRange x = x_range(face.meshes[static_cast<size_t>(skin)]);
  return 0.5 * (double(x.lo) + x.hi);
}

FaceOpenings find_openings(const Mesh& skin, const MeshTopology& topo, double x0) {
  FaceOpenings o;
  if (topo.boundary_loops.empty()) return o;
  const XRange x = x_range(skin);
  const double width = std::max(1e-6, double(x.hi) - x.lo);
  size_t longest = 0;
  double longest_len = -1;
  for (size_t i = 0; i < topo.boundary_loops.size(); ++i) {
    const double len = loop_length(skin, topo.boundary_loops[i]);
    if (len > longest_len) {
      longest_len = len;
      longest = i;
    }
  }
  double best_z = -std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < topo.boundary_loops.size(); ++i) {
    if (i == longest || topo.boundary_loops[i].vertices.size() < 4) continue;
    const glm::vec3 c = loop_centroid(skin, topo.boundary_loops[i]);
    if (std::fabs(c.x - x0) < 0.1 * width && c.z > best_z) {
      best_z = c.z;
      o.mouth = static_cast<int>(i);
    }
  }
  const double mouth_y = o.mouth >= 0 ? loop_centroid(skin, topo.boundary_loops[static_cast<size_t>(o.mouth)]).y
                                      : -std::numeric_limits<double>::infinity();
  double best = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < topo.boundary_loops.size(); ++i) {
    if (i == longest || static_cast<int>(i) == o.mouth) continue;
    const glm::vec3 a = loop_centroid(skin, topo.boundary_loops[i]);
    if (a.x - x0 < 0.1 * width || a.y < mouth_y) continue;  // left candidates (+X), above the mouth
    const double la = loop_length(skin, topo.boundary_loops[i]);
    for (size_t j = 0; j < topo.boundary_loops.size(); ++j) {
      if (j == longest || static_cast<int>(j) == o.mouth || j == i) continue;
      const glm::vec3 b = loop_centroid(skin, topo.boundary_loops[j]);
      if (x0 - b.x < 0.1 * width || b.y < mouth_y) continue;
      const double lb = loop_length(skin, topo.boundary_loops[j]);
      // Mirror mismatch (position and size), minus a bonus for being in front.
      const glm::dvec3 mirror(2 * x0 - b.x, b.y, b.z);
      const double score = glm::length(glm::dvec3(a) - mirror) + std::fabs(la - lb) - 0.1 * (a.z + b.z);
      if (score < best) {
        best = score;
        o.eye_left = static_cast<int>(i);
        o.eye_right = static_cast<int>(j);
      }
    }
  }
  return o;
}

LoopChains split_loop(const Mesh& mesh, const BoundaryLoop& loop) {
  LoopChains ch;
  if (loop.vertices.empty()) return ch;
  ch.min_x = ch.max_x = loop.vertices[0];
  for (std::uint32_t v : loop.vertices) {
    if (mesh.positions[v].x < mesh.positions[ch.min_x].x) ch.min_x = v;
    if (mesh.positions[v].x > mesh.positions[ch.max_x].x) ch.max_x = v;
  }
  std::vector<std::uint32_t> a = loop_path(loop, ch.min_x, ch.max_x, +1);
  std::vector<std::uint32_t> b = loop_path(loop, ch.min_x, ch.max_x, -1);
  auto mean_y = [&](const std::vector<std::uint32_t>& c) {
    double s = 0;
    for (std::uint32_t v : c) s += mesh.positions[v].y;
    return c.empty() ? 0.0 : s / static_cast<double>(c.size());
  };
  if (mean_y(a) >= mean_y(b)) {
    ch.upper = std::move(a);
    ch.lower = std::move(b);
  } else {
    ch.upper = std::move(b);
    ch.lower = std::move(a);
  }
  return ch;
}

std::uint32_t nearest_in_x(const Mesh& mesh, const std::vector<std::uint32_t>& chain, double x) {
  std::uint32_t best = chain.empty() ? 0 : chain[0];
  double bd = std::numeric_limits<double>::infinity();
  for (std::uint32_t v : chain) {
    const double d = std::fabs(mesh.positions[v].x - x);
    if (d < bd) {
      bd = d;
      best = v;
    }
  }
  return best;
}

int project_front(const Mesh& mesh, glm::vec2 xy, float radius) {
  if (mesh.positions.empty()) return -1;
  const float min_z = front_min_z(mesh, xy);
  if (int v = largest_z_within(mesh, xy, radius, 4, min_z, [](const glm::vec3&) { return true; }); v >= 0) return v;
  int best = 0;
  float bd = std::numeric_limits<float>::infinity();
  for (size_t v = 0; v < mesh.positions.size(); ++v) {
    const float dx = mesh.positions[v].x - xy.x, dy = mesh.positions[v].y - xy.y;
    if (dx * dx + dy * dy < bd && mesh.positions[v].z >= min_z) {
      bd = dx * dx + dy * dy;
      best = static_cast<int>(v);
    }
  }
  return best;
}

size_t cut_openings(Mesh* mesh, const std::vector<std::vector<std::uint32_t>>& contours) {
  std::vector<int> label(mesh->positions.size(), -1);
  std::vector<std::vector<int>> labels(mesh->positions.size());
  for (size_t c = 0; c < contours.size(); ++c)
    for (std::uint32_t v : contours[c])
      if (v < mesh->positions.size()) labels[v].push_back(static_cast<int>(c));
  auto in = [&](std::uint32_t v, int c) {
    return std::find(labels[v].begin(), labels[v].end(), c) != labels[v].end();
  };
  const size_t before = mesh->triangles.size();
  mesh->triangles.erase(std::remove_if(mesh->triangles.begin(), mesh->triangles.end(),
                                       [&](const glm::uvec3& t) {
                                         if (t.x >= label.size() || t.y >= label.size() || t.z >= label.size()) return false;
                                         for (int c : labels[t.x])
                                           if (in(t.y, c) && in(t.z, c)) return true;
                                         return false;
                                       }),
                        mesh->triangles.end());
  return before - mesh->triangles.size();
}

const std::vector<FpId>& required_sample_fps() {
  static const std::vector<FpId> kIds = [] {
    std::vector<FpId> ids;
    for (int i = 1; i <= 14; ++i) ids.push_back({2, static_cast<std::uint8_t>(i)});
    for (int i = 1; i <= 12; ++i) ids.push_back({3, static_cast<std::uint8_t>(i)});
    for (int i = 1; i <= 6; ++i) ids.push_back({4, static_cast<std::uint8_t>(i)});
    for (int i = 1; i <= 4; ++i) ids.push_back({5, static_cast<std::uint8_t>(i)});
    ids.push_back({7, 1});
    for (int i = 1; i <= 10; ++i) ids.push_back({8, static_cast<std::uint8_t>(i)});
    for (int i : {1, 2, 3, 6, 7, 15}) ids.push_back({9, static_cast<std::uint8_t>(i)});
    ids.push_back({10, 7});
    ids.push_back({10, 8});
    for (int i = 1; i <= 3; ++i) ids.push_back({11, static_cast<std::uint8_t>(i)});
    return ids;
  }();
  return kIds;
}

namespace {

// The steps of place_missing_fps, in the order it runs them. Each places
// only FPs the face does not declare yet and reads only FPs the steps before
// it placed (or the face declared); the measures later steps build on are
// kept in Anchors as they become known.

// Measures of the face taken along the way (model units, MPEG-4 frame).
struct Anchors {
  double eye_w = 0;       // W: the mean eye width |3.7 - 3.11|, |3.12 - 3.8| (after measure_eyes)
  double eye_y = 0;       // mean y of the four eye corners (after place_lids_from_corners)
  double es0 = 0;         // pupil distance 3.5.x - 3.6.x, else 2 W (after place_lids_from_corners)
  glm::vec3 nose{0.0f};   // 9.3 (after place_nose_tip)
  glm::vec3 p22{0.0f}, p23{0.0f};  // inner lip middles 2.2, 2.3 (after place_inner_lip)
  double mw_in = 0;       // inner mouth width 2.4.x - 2.5.x (after place_inner_lip)
  glm::vec3 p81{0.0f};    // 8.1, else 2.2 (after place_upper_lip_and_subnasale)
  glm::vec3 p915{0.0f};   // 9.15, else 9.3 (after place_upper_lip_and_subnasale)
};

// One eye's FPs and where to look for them.
struct EyeSide {
  int loop;  // boundary loop of the eye opening, -1 if none
  FpId outer, inner, upper, lower, pupil, lower_outer, upper_outer;
  MeshRole eyeball;
  const char* name;
};
struct EyeSides {
  EyeSide side[2];
};
EyeSides eye_sides(const FaceOpenings& open) {
  return {{{open.eye_left, {3, 7}, {3, 11}, {3, 1}, {3, 3}, {3, 5}, {3, 9}, {3, 13}, MeshRole::kEyeLeft, "left"},
           {open.eye_right, {3, 12}, {3, 8}, {3, 2}, {3, 4}, {3, 6}, {3, 10}, {3, 14}, MeshRole::kEyeRight, "right"}}};
}

// Fills the context: the skin mesh, its topology, bounding box, midline x0
// and midline vertices. Errors: kInvalidMesh (no skin, no vertices), and
// build_topology's.
Status prepare(Face* face, PlacementReport* rep, Ctx* c) {
  c->face = face;
  c->report = rep;
  c->skin = face->find_mesh(MeshRole::kSkin);
  if (c->skin < 0) return Status::error(Errc::kInvalidMesh, "FP placement: the face has no skin mesh");
  c->mesh = &face->meshes[static_cast<size_t>(c->skin)];
  if (c->mesh->positions.empty()) return Status::error(Errc::kInvalidMesh, "FP placement: the skin mesh has no vertices");
  if (Status st = build_topology(*c->mesh, &c->topo); !st) return st;
  c->lo = c->hi = c->mesh->positions[0];
  for (const glm::vec3& p : c->mesh->positions) {
    c->lo = glm::min(c->lo, p);
    c->hi = glm::max(c->hi, p);
  }
  c->width = std::max(1e-6f, c->hi.x - c->lo.x);
  c->height = std::max(1e-6f, c->hi.y - c->lo.y);
  c->x0 = midline_x(*face);
  c->midline = midline_vertices(*c->mesh, c->x0, c->width);
  return Status::success();
}

// Eye corners and eyelid middles 3.1..3.4, 3.7, 3.8, 3.11, 3.12 from one
// eye's boundary loop (x extremes; chain vertices at the corners' mid x).
void place_eye_from_loop(Ctx& c, const EyeSide& e) {
  const Mesh& m = *c.mesh;
  const std::string side = e.name;
  const BoundaryLoop& loop = c.topo.boundary_loops[static_cast<size_t>(e.loop)];
  const LoopChains ch = split_loop(m, loop);
  const bool left = side == "left";
  // Left eye: outer corner = max x; right eye: outer corner = min x.
  c.put_vertex(e.outer, static_cast<int>(left ? ch.max_x : ch.min_x), "x extreme (outer) of the " + side + " eye loop");
  c.put_vertex(e.inner, static_cast<int>(left ? ch.min_x : ch.max_x), "x extreme (inner) of the " + side + " eye loop");
  const double mid = 0.5 * (m.positions[ch.min_x].x + m.positions[ch.max_x].x);
  c.put_vertex(e.upper, static_cast<int>(nearest_in_x(m, ch.upper, mid)), "upper chain of the " + side + " eye loop at mid x");
  c.put_vertex(e.lower, static_cast<int>(nearest_in_x(m, ch.lower, mid)), "lower chain of the " + side + " eye loop at mid x");
}

// Pupil 3.5/3.6: the eyeball mesh's front-most vertex, else the eye loop's
// centroid, else the corners' midpoint (explicit points); none without any.
void place_pupil(Ctx& c, const EyeSide& e) {
  if (c.has(e.pupil)) return;
  const std::string side = e.name;
  Face* face = c.face;
  const int eb = face->find_mesh(e.eyeball);
  if (eb >= 0 && !face->meshes[static_cast<size_t>(eb)].positions.empty()) {
    const Mesh& em = face->meshes[static_cast<size_t>(eb)];
    size_t best = 0;
    for (size_t v = 1; v < em.positions.size(); ++v)
      if (em.positions[v].z > em.positions[best].z) best = v;
    FeaturePoint fp;
    fp.mesh = eb;
    fp.vertex = static_cast<int>(best);
    fp.position = em.positions[best];
    face->set_fp(e.pupil, fp);
    c.report->placed.push_back({e.pupil, "front-most vertex of the " + side + " eyeball mesh"});
  } else if (e.loop >= 0) {
    c.put_point(e.pupil, loop_centroid(*c.mesh, c.topo.boundary_loops[static_cast<size_t>(e.loop)]),
                "centroid of the " + side + " eye loop (explicit point)");
  } else if (c.has(e.outer) && c.has(e.inner)) {
    c.put_point(e.pupil, 0.5f * (c.pos(e.outer) + c.pos(e.inner)), "midpoint of the " + side + " eye corners (explicit point)");
  }
}

// Sets W from the four eye corners. Error kMissingFeaturePoint when a corner
// is neither declared nor placed from an eye loop.
Status measure_eyes(const Ctx& c, Anchors* a) {
  if (!c.has({3, 7}) || !c.has({3, 11}) || !c.has({3, 8}) || !c.has({3, 12}))
    return Status::error(Errc::kMissingFeaturePoint,
                         "FP placement: no eye openings found and eye corners 3.7, 3.11, 3.8, 3.12 not declared");
  a->eye_w = 0.5 * (glm::length(c.pos({3, 7}) - c.pos({3, 11})) + glm::length(c.pos({3, 12}) - c.pos({3, 8})));
  return Status::success();
}

// Lower outer lids 3.9/3.10 (0.3 W below the lower lid) and, for an eye
// without a loop, lid middles 0.12 W above/below the corners' midpoint;
// then sets eye_y and es0.
void place_lids_from_corners(Ctx& c, const EyeSides& eyes, Anchors* a) {
  const double W = a->eye_w;
  for (const EyeSide& e : eyes.side) {
    if (c.has(e.lower)) c.put_front(e.lower_outer, c.pos(e.lower).x, c.pos(e.lower).y - 0.3 * W, "0.3 W below the lower eyelid");
    if (!c.has(e.upper)) {
      const glm::vec3 mid = 0.5f * (c.pos(e.outer) + c.pos(e.inner));
      c.put_front(e.upper, mid.x, mid.y + 0.12 * W, "0.12 W above the eye corners' midpoint");
    }
    if (!c.has(e.lower)) {
      const glm::vec3 mid = 0.5f * (c.pos(e.outer) + c.pos(e.inner));
      c.put_front(e.lower, mid.x, mid.y - 0.12 * W, "0.12 W below the eye corners' midpoint");
    }
  }
  a->eye_y = 0.25 * (c.pos({3, 7}).y + c.pos({3, 11}).y + c.pos({3, 8}).y + c.pos({3, 12}).y);
  a->es0 = c.has({3, 5}) && c.has({3, 6}) ? c.pos({3, 5}).x - c.pos({3, 6}).x : 2.0 * W;
}

// Nose tip 9.3: the front-most midline vertex between the eyes and the
// mouth; sets nose. Error kMissingFeaturePoint when there is none.
Status place_nose_tip(Ctx& c, Anchors* a) {
  if (!c.has({9, 3})) {
    const int v = front_most_midline(c, a->eye_y - 1.0 * a->es0, a->eye_y - 0.1 * a->es0);
    c.put_vertex({9, 3}, v, "front-most midline vertex between the eyes and the mouth");
  }
  if (!c.has({9, 3})) return Status::error(Errc::kMissingFeaturePoint, "FP placement: cannot find the nose tip 9.3");
  a->nose = c.pos({9, 3});
  return Status::success();
}

// Inner lip 2.2..2.9 from the mouth loop: corners at its x extremes, middles
// at the midline, 2.6..2.9 at the mid x of each half.
void place_inner_lip_from_loop(Ctx& c, const BoundaryLoop& mouth) {
  const Mesh& m = *c.mesh;
  const LoopChains ch = split_loop(m, mouth);
  c.put_vertex({2, 4}, static_cast<int>(ch.max_x), "max x of the mouth loop");
  c.put_vertex({2, 5}, static_cast<int>(ch.min_x), "min x of the mouth loop");
  c.put_vertex({2, 2}, static_cast<int>(nearest_in_x(m, ch.upper, c.x0)), "upper chain of the mouth loop at the midline");
  c.put_vertex({2, 3}, static_cast<int>(nearest_in_x(m, ch.lower, c.x0)), "lower chain of the mouth loop at the midline");
  const double xl = 0.5 * (c.pos({2, 2}).x + c.pos({2, 4}).x), xr = 0.5 * (c.pos({2, 2}).x + c.pos({2, 5}).x);
  c.put_vertex({2, 6}, static_cast<int>(nearest_in_x(m, ch.upper, xl)), "upper chain of the mouth loop, mid x of 2.2-2.4");
  c.put_vertex({2, 7}, static_cast<int>(nearest_in_x(m, ch.upper, xr)), "upper chain of the mouth loop, mid x of 2.2-2.5");
  c.put_vertex({2, 8}, static_cast<int>(nearest_in_x(m, ch.lower, xl)), "lower chain of the mouth loop, mid x of 2.3-2.4");
  c.put_vertex({2, 9}, static_cast<int>(nearest_in_x(m, ch.lower, xr)), "lower chain of the mouth loop, mid x of 2.3-2.5");
}

// The stomion on a front profile running top to bottom below the nose tip:
// the vertex of the 2nd valley (subnasale, upper-lip bulge, stomion), valleys
// found by hysteresis `eps` (a minimum counts once the profile has risen eps
// above it; a new descent starts once it has fallen eps below a peak).
// -1 when the profile has fewer than two valleys.
int find_stomion(const std::vector<ProfileSample>& prof, double eps) {
  int minima = 0;
  bool descending = true;
  double cur_min = std::numeric_limits<double>::infinity(), cur_max = -cur_min;
  int min_vertex = -1;
  for (const ProfileSample& ps : prof) {
    if (descending) {
      if (ps.z < cur_min) {
        cur_min = ps.z;
        min_vertex = ps.vertex;
      } else if (ps.z > cur_min + eps) {
        if (++minima == 2) return min_vertex;
        descending = false;
        cur_max = ps.z;
      }
    } else if (ps.z > cur_max) {
      cur_max = ps.z;
    } else if (ps.z < cur_max - eps) {
      descending = true;
      cur_min = ps.z;
      min_vertex = ps.vertex;
    }
  }
  return -1;
}

// Inner lip of a closed mouth: 2.2 = 2.3 = the stomion of the midline
// profile, corners at x0 +- 0.4 ES0, 2.6..2.9 at their mid x. Error
// kMissingFeaturePoint when the profile has no stomion.
Status place_inner_lip_from_profile(Ctx& c, const Anchors& a) {
  const double es0 = a.es0, W = a.eye_w;
  c.report->notes.push_back("no mouth opening: inner lip placed from the midline profile (stomion) and proportions");
  // Minima shallower than 2% of ES0 are noise.
  const int stomion = find_stomion(front_profile(c, a.nose.y - 0.8 * es0, a.nose.y - 0.05 * es0, 40), 0.02 * es0);
  if (stomion < 0) return Status::error(Errc::kMissingFeaturePoint, "FP placement: no mouth opening and no stomion in the midline profile");
  c.put_vertex({2, 2}, stomion, "stomion: 2nd local minimum of z on the midline profile below 9.3");
  c.put_vertex({2, 3}, stomion, "stomion (closed mouth: 2.3 = 2.2)");
  const double y = c.mesh->positions[static_cast<std::uint32_t>(stomion)].y;
  c.put_front({2, 4}, c.x0 + 0.4 * es0, y, "x0 + 0.4 ES0 at the stomion's height (mouth width ~0.8 ES0)");
  c.put_front({2, 5}, c.x0 - 0.4 * es0, y, "x0 - 0.4 ES0 at the stomion's height");
  c.put_front({2, 6}, c.x0 + 0.2 * es0, y + 0.02 * W, "mid x of 2.2-2.4");
  c.put_front({2, 7}, c.x0 - 0.2 * es0, y + 0.02 * W, "mid x of 2.2-2.5");
  c.put_front({2, 8}, c.x0 + 0.2 * es0, y - 0.02 * W, "mid x of 2.3-2.4");
  c.put_front({2, 9}, c.x0 - 0.2 * es0, y - 0.02 * W, "mid x of 2.3-2.5");
  return Status::success();
}

// Inner lip 2.2..2.9 from the mouth loop, else (2.2 or 2.3 missing) from the
// profile; sets p22, p23, mw_in. Errors: place_inner_lip_from_profile's.
Status place_inner_lip(Ctx& c, const FaceOpenings& open, Anchors* a) {
  if (open.mouth >= 0) {
    place_inner_lip_from_loop(c, c.topo.boundary_loops[static_cast<size_t>(open.mouth)]);
  } else if (!c.has({2, 2}) || !c.has({2, 3})) {
    if (Status st = place_inner_lip_from_profile(c, *a); !st) return st;
  }
  a->p22 = c.pos({2, 2});
  a->p23 = c.pos({2, 3});
  a->mw_in = c.pos({2, 4}).x - c.pos({2, 5}).x;
  return Status::success();
}

// The nose's lower edge on a front profile running top to bottom from the
// nose tip: along the columella z falls fast with y (|dz/dy| > 1); the vertex
// where the first steep stretch ends (the lip begins). -1 if none.
int find_columella_end(const std::vector<ProfileSample>& prof) {
  bool steep = false;
  for (size_t i = 1; i < prof.size(); ++i) {
    const double dy = prof[i - 1].y - prof[i].y, dz = prof[i - 1].z - prof[i].z;
    if (dy <= 0) continue;
    if (std::fabs(dz) > dy) {
      steep = true;
    } else if (steep) {
      return prof[i - 1].vertex;
    }
  }
  return -1;
}

// Outer upper-lip middle 8.1 (front-most midline vertex above 2.2) and
// subnasale 9.15 (end of the columella, else the deepest profile point);
// sets p81 and p915.
void place_upper_lip_and_subnasale(Ctx& c, Anchors* a) {
  const double W = a->eye_w;
  const glm::vec3 p22 = a->p22, nose = a->nose;
  if (!c.has({8, 1}))
    c.put_vertex({8, 1}, front_most_midline(c, p22.y + 0.02 * W, p22.y + 0.5 * (nose.y - p22.y)),
                 "front-most midline vertex in the lower half between 2.2 and 9.3");
  if (!c.has({9, 15})) {
    const double lip_y = c.has({8, 1}) ? c.pos({8, 1}).y : p22.y;
    const int v915 = find_columella_end(front_profile(c, lip_y, nose.y, 32));
    if (v915 >= 0) c.put_vertex({9, 15}, v915, "midline profile below 9.3: end of the first steep (|dz/dy| > 1) stretch (columella meets lip)");
    else c.put_vertex({9, 15}, deepest_profile(c, lip_y, nose.y - 0.05 * W), "deepest midline-profile vertex between 8.1 and 9.3");
  }
  a->p81 = c.has({8, 1}) ? c.pos({8, 1}) : p22;
  a->p915 = c.has({9, 15}) ? c.pos({9, 15}) : nose;
}

// Outer lip 8.2..8.10: 8.2 below 2.3, corners 8.3/8.4 just outside the inner
// corners, 8.5..8.8 on the outer chords bulged like the inner contour,
// Cupid's bow 8.9/8.10 beside 8.1.
void place_outer_lip(Ctx& c, const Anchors& a) {
  const glm::vec3 p22 = a.p22, p23 = a.p23, p81 = a.p81;
  const double mw_in = a.mw_in;
  c.put_front({8, 2}, c.x0, p23.y - 1.2 * (p81.y - p22.y), "midline, 1.2 x (8.1.y - 2.2.y) below 2.3");
  c.put_front({8, 3}, c.pos({2, 4}).x + 0.04 * mw_in, c.pos({2, 4}).y, "4% of the inner mouth width outside 2.4");
  c.put_front({8, 4}, c.pos({2, 5}).x - 0.04 * mw_in, c.pos({2, 5}).y, "4% of the inner mouth width outside 2.5");
  if (!(c.has({8, 2}) && c.has({8, 3}) && c.has({8, 4}))) return;
  const glm::vec3 p82 = c.pos({8, 2}), p83 = c.pos({8, 3}), p84 = c.pos({8, 4});
  auto bulge = [&](FpId mid, FpId from, FpId to) { return c.pos(mid) - 0.5f * (c.pos(from) + c.pos(to)); };
  const glm::vec3 b26 = bulge({2, 6}, {2, 2}, {2, 4}), b27 = bulge({2, 7}, {2, 2}, {2, 5});
  const glm::vec3 b28 = bulge({2, 8}, {2, 3}, {2, 4}), b29 = bulge({2, 9}, {2, 3}, {2, 5});
  const glm::vec3 q85 = 0.5f * (p81 + p83) + b26, q86 = 0.5f * (p81 + p84) + b27;
  const glm::vec3 q87 = 0.5f * (p82 + p83) + b28, q88 = 0.5f * (p82 + p84) + b29;
  c.put_front({8, 5}, q85.x, q85.y, "midpoint of 8.1-8.3 displaced like 2.6 from 2.2-2.4");
  c.put_front({8, 6}, q86.x, q86.y, "midpoint of 8.1-8.4 displaced like 2.7 from 2.2-2.5");
  c.put_front({8, 7}, q87.x, q87.y, "midpoint of 8.2-8.3 displaced like 2.8 from 2.3-2.4");
  c.put_front({8, 8}, q88.x, q88.y, "midpoint of 8.2-8.4 displaced like 2.9 from 2.3-2.5");
  const double half = 0.5 * (p83.x - p84.x);
  c.put_front({8, 9}, c.x0 - 0.2 * half, p81.y, "x0 - 20% of the half mouth width at 8.1's height");
  c.put_front({8, 10}, c.x0 + 0.2 * half, p81.y, "x0 + 20% of the half mouth width at 8.1's height");
}

// Nose 9.1, 9.2, 9.4..9.7 from the inner eye corners' x (nose width =
// intercanthal width) and the heights of 9.3 and 9.15.
void place_nose(Ctx& c, const Anchors& a) {
  const glm::vec3 nose = a.nose, p915 = a.p915;
  const double icx_l = c.pos({3, 11}).x, icx_r = c.pos({3, 8}).x;  // inner eye corners
  const double inner_y = 0.5 * (c.pos({3, 11}).y + c.pos({3, 8}).y);
  c.put_front({9, 1}, icx_l, 0.5 * (nose.y + p915.y), "inner left eye corner's x, halfway 9.3-9.15 (nose width = intercanthal width)");
  c.put_front({9, 2}, icx_r, 0.5 * (nose.y + p915.y), "inner right eye corner's x, halfway 9.3-9.15");
  c.put_front({9, 5}, c.x0 + 0.6 * (icx_l - c.x0), p915.y, "60% of the ala x at 9.15's height");
  c.put_front({9, 4}, c.x0 + 0.6 * (icx_r - c.x0), p915.y, "60% of the ala x at 9.15's height");
  c.put_front({9, 7}, c.x0 + 0.5 * (icx_l - c.x0), inner_y, "half the intercanthal x at the inner corners' height");
  c.put_front({9, 6}, c.x0 + 0.5 * (icx_r - c.x0), inner_y, "half the intercanthal x at the inner corners' height");
}

// Chin: 2.1 = support point in direction (0, -1, 1) of the midline below the
// mouth (above a floor 2.5 x the lip-to-subnasale height below 2.3), 2.10
// front-most midline vertex above it, 2.11/2.12 beside them.
void place_chin(Ctx& c, const Anchors& a) {
  const Mesh& m = *c.mesh;
  const double W = a.eye_w;
  const glm::vec3 p23 = a.p23;
  const double chin_floor = p23.y - 2.5 * std::max(0.0, double(a.p915.y) - p23.y);
  if (!c.has({2, 1})) {
    int best = -1;
    double bs = -std::numeric_limits<double>::infinity();
    for (std::uint32_t v : c.midline) {
      const glm::vec3& p = m.positions[v];
      if (p.y >= p23.y - 0.1 * W || p.y < chin_floor) continue;
      const double s = -p.y + p.z;
      if (s > bs) {
        bs = s;
        best = static_cast<int>(v);
      }
    }
    c.put_vertex({2, 1}, best, "support point in direction (0,-1,1) of the midline below the mouth");
  }
  if (!c.has({2, 1})) return;
  const glm::vec3 p21 = c.pos({2, 1});
  const double lower_lip_y = c.has({8, 2}) ? c.pos({8, 2}).y : p23.y;
  if (!c.has({2, 10}))
    c.put_vertex({2, 10}, front_most_midline(c, p21.y, 0.5 * (lower_lip_y + p21.y)), "front-most midline vertex between 2.1 and halfway to 8.2");
  const double yb = c.has({2, 10}) ? 0.5 * (c.pos({2, 10}).y + p21.y) : p21.y;
  const double half = c.has({8, 3}) && c.has({8, 4}) ? 0.5 * (c.pos({8, 3}).x - c.pos({8, 4}).x) : 0.4 * a.es0;
  c.put_front({2, 11}, c.x0 + 0.5 * half, yb, "half the mouth half-width, halfway 2.10-2.1");
  c.put_front({2, 12}, c.x0 - 0.5 * half, yb, "half the mouth half-width, halfway 2.10-2.1");
}

// The skin vertex farthest from x0 on side `sign` (+1: +X) within `tol` of
// height y and not in front of max_z; -1 if none.
int lateral_most(const Ctx& c, double y, double tol, int sign, float max_z) {
  const Mesh& m = *c.mesh;
  int best = -1;
  double bx = -std::numeric_limits<double>::infinity();
  for (size_t v = 0; v < m.positions.size(); ++v) {
    const glm::vec3& p = m.positions[v];
    if (std::fabs(p.y - y) > tol || p.z > max_z) continue;
    const double x = sign * (p.x - c.x0);
    if (x > bx) {
      bx = x;
      best = static_cast<int>(v);
    }
  }
  return best;
}

// Ears 10.7/10.8 and jaw corners 2.13/2.14: lateral-most vertices behind
// the outer eye corners, in height slices at the ear and the jaw angle.
void place_ears_and_jaw(Ctx& c, const Anchors& a) {
  const float back_z = 0.5f * (c.pos({3, 7}).z + c.pos({3, 12}).z) - 0.3f * float(a.es0);
  const double tol = 0.03 * c.height;
  // The lobe's lower attachment (otobasion inferius) lies a little above the
  // nose base: halfway between 9.15 and 9.3 in y (also nearer the jaw joint,
  // which the jaw pivot through 10.8 stands in for).
  const double ear_y = 0.5 * (double(a.p915.y) + a.nose.y);
  c.put_vertex({10, 7}, lateral_most(c, ear_y, tol, +1, back_z), "lateral-most (+X) vertex behind the eye corners, halfway 9.15-9.3 in y");
  c.put_vertex({10, 8}, lateral_most(c, ear_y, tol, -1, back_z), "lateral-most (-X) vertex behind the eye corners, halfway 9.15-9.3 in y");
  if (!c.has({2, 1})) return;
  const double yj = c.pos({2, 1}).y + 0.3 * (a.p915.y - c.pos({2, 1}).y);
  const float front_z = 0.5f * (c.pos({3, 7}).z + c.pos({3, 12}).z);
  c.put_vertex({2, 13}, lateral_most(c, yj, tol, +1, front_z), "lateral-most (+X) vertex behind the eye corners at 2.1 + 30% of 2.1-9.15");
  c.put_vertex({2, 14}, lateral_most(c, yj, tol, -1, front_z), "lateral-most (-X) vertex behind the eye corners at 2.1 + 30% of 2.1-9.15");
}

// One eyebrow FP: scanning front projections at x from 0.25 W to 1.2 W above
// base_y, the brow ridge's z maximum (4.1..4.4: the highest, 4.5/4.6: the
// first), else the front projection 0.55 W above the eye.
void place_brow(Ctx& c, FpId id, double x, double base_y, double W, const std::string& what) {
  if (c.has(id)) return;
  const Mesh& m = *c.mesh;
  // Inner end and top of the brow (4.1..4.4): the highest z maximum of the
  // scan, since a small bump of the lid fold just above the lid (MediaPipe)
  // is a first maximum too. Outer end (4.5, 4.6): the first maximum, as the
  // brow's tail lies low and the frontal eminence above it protrudes more.
  const bool highest = id.index <= 4;
  int prev = -1, chosen = -1;
  double prev_z = -std::numeric_limits<double>::infinity(), best_z = prev_z;
  bool rising = false;
  for (int k = 0; k <= 20; ++k) {
    const double y = base_y + (0.25 + 0.95 * k / 20.0) * W;
    const int v = project_front(m, glm::vec2(float(x), float(y)), 0.02f * c.width);
    const double z = m.positions[static_cast<size_t>(v)].z;
    if (prev >= 0 && z < prev_z - 1e-4 * W && rising && prev_z > best_z && (highest || chosen < 0)) {
      chosen = prev;
      best_z = prev_z;
    }
    if (z > prev_z + 1e-4 * W) rising = true;
    if (z < prev_z - 1e-4 * W) rising = false;
    prev = v;
    prev_z = z;
  }
  if (chosen >= 0) c.put_vertex(id, chosen, what + (highest ? ": highest" : ": first") + " z maximum (brow ridge) above the eye");
  else c.put_front(id, x, base_y + 0.55 * W, what + ": 0.55 W above the eye (no brow ridge found)");
}

// Eyebrows 4.1..4.6 above the inner corners, the eyes' mid x and just
// outside the outer corners, scanning up from the upper lids (else eye_y).
void place_brows(Ctx& c, const Anchors& a) {
  const double W = a.eye_w;
  const double up_l = c.has({3, 1}) ? c.pos({3, 1}).y : a.eye_y, up_r = c.has({3, 2}) ? c.pos({3, 2}).y : a.eye_y;
  place_brow(c, {4, 1}, c.pos({3, 11}).x, up_l, W, "left inner eye corner's x");
  place_brow(c, {4, 2}, c.pos({3, 8}).x, up_r, W, "right inner eye corner's x");
  place_brow(c, {4, 3}, 0.5 * (c.pos({3, 7}).x + c.pos({3, 11}).x), up_l, W, "left eye's mid x");
  place_brow(c, {4, 4}, 0.5 * (c.pos({3, 12}).x + c.pos({3, 8}).x), up_r, W, "right eye's mid x");
  place_brow(c, {4, 5}, c.pos({3, 7}).x + 0.15 * W, up_l, W, "left outer eye corner's x + 0.15 W");
  place_brow(c, {4, 6}, c.pos({3, 12}).x - 0.15 * W, up_r, W, "right outer eye corner's x - 0.15 W");
}

// Upper outer eyelids 3.13/3.14 (the lid fold): 0.3 W above the upper
// eyelid, but below the brow above it (on a low-poly head 0.3 W above the
// lid is already the brow ridge): at most 60% of the lid-to-brow height,
// and never the brow's own vertex.
void place_upper_outer_lids(Ctx& c, const EyeSides& eyes, const Anchors& a) {
  const Mesh& m = *c.mesh;
  const double W = a.eye_w;
  for (const EyeSide& e : eyes.side) {
    if (c.has(e.upper_outer) || !c.has(e.upper)) continue;
    const glm::vec3 lid = c.pos(e.upper);
    const FpId brow_mid = e.upper_outer.index == 13 ? FpId{4, 3} : FpId{4, 4};
    double dy = 0.3 * W;
    std::string rule = "0.3 W above the upper eyelid";
    int brow_vertex = -1;
    if (c.has(brow_mid)) {
      brow_vertex = c.face->fps[fp_dense_index(brow_mid)]->vertex;
      const double gap = c.pos(brow_mid).y - lid.y;
      if (gap > 0 && 0.6 * gap < dy) {
        dy = 0.6 * gap;
        rule = "60% of the way from the upper eyelid up to the brow (0.3 W above the lid is the brow)";
      }
    }
    int v = c.front_vertex(lid.x, lid.y + dy);
    if (brow_vertex >= 0 && v == brow_vertex) {
      // The projection snapped to the brow: take the nearest vertex of the
      // lid-to-brow gap instead (a sparse mesh has few vertices there).
      const double brow_y = c.pos(brow_mid).y;
      int best = -1;
      double bd = std::numeric_limits<double>::infinity();
      for (size_t u = 0; u < m.positions.size(); ++u) {
        const glm::vec3& p = m.positions[u];
        if (p.y <= lid.y || p.y >= brow_y || p.z < lid.z - 0.3 * W) continue;
        const double d = std::hypot(p.x - lid.x, p.y - (lid.y + dy));
        if (d < bd) bd = d, best = static_cast<int>(u);
      }
      if (best >= 0 && bd < 0.5 * W) {
        v = best;
        rule += "; nearest vertex between lid and brow";
      }
    }
    c.put_vertex(e.upper_outer, v, rule);
  }
}

// Cheeks 5.1/5.2 at the pupil x, 40% of the way from the lip corner's
// height to 9.15; cheekbones 5.3/5.4 at pupil x + 0.1 ES0, at 9.3's height.
void place_cheeks(Ctx& c, const Anchors& a) {
  if (!(c.has({3, 5}) && c.has({3, 6}) && c.has({8, 3}) && c.has({8, 4}))) return;
  const glm::vec3 p915 = a.p915;
  c.put_front({5, 1}, c.pos({3, 5}).x, c.pos({8, 3}).y + 0.4 * (p915.y - c.pos({8, 3}).y), "pupil x, 40% from 8.3's height to 9.15");
  c.put_front({5, 2}, c.pos({3, 6}).x, c.pos({8, 4}).y + 0.4 * (p915.y - c.pos({8, 4}).y), "pupil x, 40% from 8.4's height to 9.15");
  c.put_front({5, 3}, c.pos({3, 5}).x + 0.1 * a.es0, a.nose.y, "pupil x + 0.1 ES0 at 9.3's height");
  c.put_front({5, 4}, c.pos({3, 6}).x - 0.1 * a.es0, a.nose.y, "pupil x - 0.1 ES0 at 9.3's height");
}

// Hairline 11.1 by the rule of facial thirds, clamped to the top of the
// front surface; 11.2/11.3 at the outer brows' x, 15% of the forehead lower.
void place_hairline(Ctx& c, const Anchors& a) {
  if (!(c.has({4, 1}) && c.has({4, 2}))) return;
  const Mesh& m = *c.mesh;
  const double g = 0.5 * (c.pos({4, 1}).y + c.pos({4, 2}).y);
  double y111 = g + (g - a.p915.y);
  double top = -std::numeric_limits<double>::infinity();
  for (std::uint32_t v : c.midline) top = std::max(top, double(m.positions[v].z > a.nose.z - 3.0 * a.eye_w ? m.positions[v].y : -1e30));
  std::string rule = "rule of thirds: glabella + (glabella - 9.15) on the midline";
  if (y111 > top) {
    y111 = top;
    rule += ", clamped to the top of the front surface";
  }
  c.put_front({11, 1}, c.x0, y111, rule);
  const double y_side = y111 - 0.15 * (y111 - g);
  c.put_front({11, 3}, c.pos({4, 5}).x, y_side, "4.5's x, 15% of the forehead below 11.1");
  c.put_front({11, 2}, c.pos({4, 6}).x, y_side, "4.6's x, 15% of the forehead below 11.1");
}

// Top of the spine 7.1 (the head pivot): explicit point at x0, 0.3 ENS0
// below the ear lobes' midpoint.
void place_spine_top(Ctx& c, const Anchors& a) {
  if (c.has({7, 1}) || !c.has({10, 7}) || !c.has({10, 8})) return;
  const glm::vec3 e = 0.5f * (c.pos({10, 7}) + c.pos({10, 8}));
  const double ens0 = c.has({3, 5}) ? c.pos({3, 5}).y - a.p915.y : a.eye_w;
  c.put_point({7, 1}, glm::vec3(float(c.x0), float(e.y - 0.3 * ens0), e.z), "x0, below the ear-lobe midpoint by 0.3 ENS0 (explicit point)");
}

}  // namespace

Status place_missing_fps(Face* face, PlacementReport* report) {
  PlacementReport rep;
  Ctx c;
  if (Status st = prepare(face, &rep, &c); !st) return st;
  const FaceOpenings open = find_openings(*c.mesh, c.topo, c.x0);
  const EyeSides eyes = eye_sides(open);
  Anchors a;
  for (const EyeSide& e : eyes.side) {
    if (e.loop >= 0) place_eye_from_loop(c, e);
    place_pupil(c, e);
  }
  if (Status st = measure_eyes(c, &a); !st) return st;
  place_lids_from_corners(c, eyes, &a);
  if (Status st = place_nose_tip(c, &a); !st) return st;
  if (Status st = place_inner_lip(c, open, &a); !st) return st;
  place_upper_lip_and_subnasale(c, &a);
  place_outer_lip(c, a);
  place_nose(c, a);
  place_chin(c, a);
  place_ears_and_jaw(c, a);
  place_brows(c, a);
  place_upper_outer_lids(c, eyes, a);
  place_cheeks(c, a);
  place_hairline(c, a);
  place_spine_top(c, a);
  if (report) *report = std::move(rep);
  return Status::success();
}

}  // namespace fba
