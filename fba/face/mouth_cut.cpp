#include "fba/face/mouth_cut.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numeric>
#include <optional>
#include <queue>
#include <utility>

#include <glm/geometric.hpp>

#include "fba/standard/fapu.h"
#include "fba/face/face_regions.h"

namespace fba {
namespace {

constexpr FpId kCornerL{2, 4}, kCornerLOuter{8, 3}, kCornerR{2, 5}, kCornerROuter{8, 4};
constexpr FpId kUpperMid{2, 2}, kLowerMid{2, 3};
// Inner-lip FP pairs (upper, lower), from the left corner (+X) to the right one.
constexpr std::pair<FpId, FpId> kInnerPairs[] = {{{2, 6}, {2, 8}}, {{2, 2}, {2, 3}}, {{2, 7}, {2, 9}}};
constexpr double kDevScale = 0.02, kRiseWeight = 1.0;  // path cost terms (find_mouth_line)
constexpr FpId kLowerLipFps[] = {{2, 3}, {2, 8}, {2, 9}, {8, 2}, {8, 7}, {8, 8}};

// The canonical vertex of an FP on `mesh`: its own vertex, or the vertex nearest
// its position when it is bound elsewhere (an explicit point).
std::optional<std::uint32_t> fp_vertex(const Face& face, int mesh, const MeshTopology& topo, FpId id) {
  if (!face.has_fp(id)) return std::nullopt;
  const FeaturePoint& fp = *face.fps[fp_dense_index(id)];
  const Mesh& m = face.meshes[mesh];
  if (fp.mesh == mesh && fp.vertex >= 0 && fp.vertex < static_cast<int>(m.positions.size()))
    return topo.canon(static_cast<std::uint32_t>(fp.vertex));
  if (m.positions.empty()) return std::nullopt;
  std::uint32_t best = 0;
  float bd = std::numeric_limits<float>::infinity();
  for (std::uint32_t v = 0; v < m.positions.size(); ++v) {
    const float d = glm::length(m.positions[v] - fp.position);
    if (d < bd) {
      bd = d;
      best = v;
    }
  }
  return topo.canon(best);
}

std::optional<FpId> first_of(const Face& face, FpId a, FpId b) {
  if (face.has_fp(a)) return a;
  if (face.has_fp(b)) return b;
  return std::nullopt;
}

// y(x) through points sorted by x; flat beyond the ends.
double polyline_at(const std::vector<glm::dvec2>& pts, double x) {
  if (x <= pts.front().x) return pts.front().y;
  for (size_t i = 1; i < pts.size(); ++i)
    if (x <= pts[i].x) {
      const double t = (x - pts[i - 1].x) / std::max(pts[i].x - pts[i - 1].x, 1e-12);
      return pts[i - 1].y + t * (pts[i].y - pts[i - 1].y);
    }
  return pts.back().y;
}

// The FP mouth line y(x) in the front projection: the corners and the
// midpoints of the inner-lip FP pairs (or the one FP of a pair), sorted by x.
std::vector<glm::dvec2> fp_mouth_line(const Face& face, FpId cl, FpId cr) {
  const glm::dvec3 pl = face.fp_position(cl), pr = face.fp_position(cr);
  std::vector<glm::dvec2> line = {{pr.x, pr.y}, {pl.x, pl.y}};
  for (auto [up, low] : kInnerPairs) {
    if (face.has_fp(up) && face.has_fp(low)) {
      const glm::dvec3 mid = 0.5 * (glm::dvec3(face.fp_position(up)) + glm::dvec3(face.fp_position(low)));
      line.push_back({mid.x, mid.y});
    } else if (face.has_fp(up) || face.has_fp(low)) {
      const glm::dvec3 p = face.fp_position(face.has_fp(up) ? up : low);
      line.push_back({p.x, p.y});
    }
  }
  std::sort(line.begin(), line.end(), [](const glm::dvec2& a, const glm::dvec2& b) { return a.x < b.x; });
  return line;
}

std::uint32_t find_root(std::vector<std::uint32_t>& parent, std::uint32_t x) {
  while (parent[x] != x) x = parent[x] = parent[parent[x]];
  return x;
}

}  // namespace

bool mouth_closed_in_mesh(const Face& face, int mesh, const MeshTopology& topo) {
  if (mesh < 0 || mesh >= static_cast<int>(face.meshes.size())) return false;
  const auto cl = first_of(face, kCornerL, kCornerLOuter), cr = first_of(face, kCornerR, kCornerROuter);
  if (!cl || !cr || !face.has_fp(kUpperMid) || !face.has_fp(kLowerMid)) return false;
  // No opening near the mouth centre: the same test as the face regions' mouth
  // loop (nearest boundary vertex within a quarter mouth width, loop short).
  // Lip FPs sharing a vertex are then implied, but not a test of their own: a
  // face with an opening and two lip FPs on one vertex is open.
  const Mesh& m = face.meshes[mesh];
  const double width = glm::length(face.fp_position(*cl) - face.fp_position(*cr));
  const glm::vec3 centre = 0.5f * (face.fp_position(kUpperMid) + face.fp_position(kLowerMid));
  std::uint32_t v = 0;
  const std::int32_t loop = nearest_boundary_loop(m, topo, centre, &v);
  if (loop < 0) return true;
  if (glm::length(glm::dvec3(m.positions[v]) - glm::dvec3(centre)) > 0.25 * width) return true;
  return loop_length(m, topo.boundary_loops[loop]) > 3.0 * width;
}

// Based on: Dijkstra's algorithm over the mesh edges, stretch by stretch
// between the waypoints; edge cost = length · (1 + (d / (0.02 W))²) + |Δy|, d the
// vertical distance of the edge's far vertex from the FP mouth line, W the
// mouth width, Δy the edge's rise. The distance term keeps the path's vertices
// near the FP line (what the face regions and the evaluation take for the lip
// line); the rise term damps zig-zags between the rows of a structured mesh.
// (Tried on cgal-head: a rise weight of 4 with a looser distance term gave a
// straight row that dipped 0.1 MW0 below the FP line near the corners, so
// upper-lip muscles moved what the FPs call lower lip.)
Status find_mouth_line(const Face& face, int mesh, const MeshTopology& topo, std::vector<std::uint32_t>* path) {
  if (mesh < 0 || mesh >= static_cast<int>(face.meshes.size()))
    return Status::error(Errc::kInvalidArgument, "find_mouth_line: no such mesh");
  const Mesh& m = face.meshes[mesh];
  const auto cl = first_of(face, kCornerL, kCornerLOuter), cr = first_of(face, kCornerR, kCornerROuter);
  if (!cl || !cr || !(face.has_fp(kUpperMid) || face.has_fp(kLowerMid)))
    return Status::error(Errc::kMissingFeaturePoint, "mouth line needs feature points 2.4 (or 8.3), 2.5 (or 8.4), 2.2 or 2.3");
  const glm::dvec3 pl = face.fp_position(*cl), pr = face.fp_position(*cr);
  const double width = glm::length(pl - pr);
  if (!(width > 0.0) || !(pl.x > pr.x))
    return Status::error(Errc::kInvalidMesh, "mouth line: the lip corners " + to_string(*cl) + " and " + to_string(*cr) +
                                                 " are not left (+X) and right of each other");
  // The FP mouth line and the waypoints (inner-lip FPs both lips share).
  const std::vector<glm::dvec2> line = fp_mouth_line(face, *cl, *cr);
  std::vector<std::uint32_t> waypoints = {*fp_vertex(face, mesh, topo, *cl)};
  for (auto [up, low] : kInnerPairs) {
    const auto a = fp_vertex(face, mesh, topo, up), b = fp_vertex(face, mesh, topo, low);
    if (a && b && *a == *b) waypoints.push_back(*a);
  }
  waypoints.push_back(*fp_vertex(face, mesh, topo, *cr));
  waypoints.erase(std::unique(waypoints.begin(), waypoints.end()), waypoints.end());
  if (waypoints.size() < 2)
    return Status::error(Errc::kInvalidMesh, "mouth line: both lip corners are the same vertex");

  // Corridor: the front of the face around the mouth.
  const double z_min = std::min(pl.z, pr.z) - 0.25 * width;
  const double x_lo = pr.x - 0.05 * width, x_hi = pl.x + 0.05 * width;
  const double band = 0.35 * width, dev_scale = kDevScale * width;
  auto inside = [&](std::uint32_t c) {
    const glm::dvec3 p = m.positions[c];
    return p.z >= z_min && p.x >= x_lo && p.x <= x_hi && std::abs(p.y - polyline_at(line, p.x)) <= band;
  };

  const std::uint32_t n = topo.num_vertices;
  std::vector<char> used(n, 0);
  std::vector<double> dist(n);
  std::vector<std::uint32_t> prev(n);
  std::vector<std::uint32_t> result = {waypoints.front()};
  used[waypoints.front()] = 1;
  for (size_t s = 0; s + 1 < waypoints.size(); ++s) {
    const std::uint32_t from = waypoints[s], to = waypoints[s + 1];
    std::fill(dist.begin(), dist.end(), std::numeric_limits<double>::infinity());
    using Item = std::pair<double, std::uint32_t>;
    std::priority_queue<Item, std::vector<Item>, std::greater<Item>> heap;
    dist[from] = 0.0;
    heap.push({0.0, from});
    while (!heap.empty()) {
      const auto [d, u] = heap.top();
      heap.pop();
      if (d > dist[u]) continue;
      if (u == to) break;
      for (const std::uint32_t* it = topo.neighbours_begin(u); it != topo.neighbours_end(u); ++it) {
        const std::uint32_t w = *it;
        if (w != to && (used[w] || !inside(w))) continue;
        const glm::dvec3 a = m.positions[u], b = m.positions[w];
        const double dev = (b.y - polyline_at(line, b.x)) / dev_scale;
        const double nd = d + glm::length(b - a) * (1.0 + dev * dev) + kRiseWeight * std::abs(b.y - a.y);
        if (nd < dist[w]) {
          dist[w] = nd;
          prev[w] = u;
          heap.push({nd, w});
        }
      }
    }
    if (!std::isfinite(dist[to]))
      return Status::error(Errc::kInvalidMesh, "mouth line: no edge path near the FP mouth line joins vertex " +
                                                   std::to_string(from) + " to vertex " + std::to_string(to));
    std::vector<std::uint32_t> stretch;
    for (std::uint32_t v = to; v != from; v = prev[v]) stretch.push_back(v);
    for (auto it = stretch.rbegin(); it != stretch.rend(); ++it) {
      used[*it] = 1;
      result.push_back(*it);
    }
  }
  if (result.size() < 3)
    return Status::error(Errc::kInvalidMesh, "mouth line: the lip corners are joined by a single edge");
  *path = std::move(result);
  return Status::success();
}

// Based on: splitting a manifold mesh along an edge path: at each interior path
// vertex the incident triangles form one fan, which the two path edges cut in
// two (union-find over triangles sharing a non-path edge); the fan on the lower
// side (the side of the path edges' triangles that lie towards -Y, by a vote
// over all path edges) gets the new vertex.
Status cut_along_path(Mesh* mesh, const MeshTopology& topo, const std::vector<std::uint32_t>& path,
                      const glm::vec3& lower_offset, PathCut* out) {
  const Mesh& m = *mesh;
  if (path.size() < 3) return Status::error(Errc::kInvalidArgument, "cut_along_path: a path needs 3 vertices");
  // Side of each path edge's triangles: +1 when the triangle runs a -> b (path direction).
  auto winding = [&](std::int32_t t, std::uint32_t a, std::uint32_t b) {
    const glm::uvec3& tri = m.triangles[t];
    for (int k = 0; k < 3; ++k)
      if (topo.canon(tri[k]) == a) return topo.canon(tri[(k + 1) % 3]) == b ? 1 : -1;
    return 0;
  };
  auto third_y = [&](std::int32_t t, std::uint32_t a, std::uint32_t b) {
    const glm::uvec3& tri = m.triangles[t];
    for (int k = 0; k < 3; ++k)
      if (topo.canon(tri[k]) != a && topo.canon(tri[k]) != b) return static_cast<double>(m.positions[tri[k]].y);
    return 0.0;
  };
  std::vector<std::int32_t> lower_tri(path.size() - 1), upper_tri(path.size() - 1);
  double vote = 0.0;  // sum over edges of (third vertex y - edge y) of the forward triangle
  for (size_t i = 0; i + 1 < path.size(); ++i) {
    const std::int32_t e = topo.find_edge(path[i], path[i + 1]);
    if (e < 0) return Status::error(Errc::kInvalidArgument, "cut_along_path: vertices " + std::to_string(path[i]) +
                                                                " and " + std::to_string(path[i + 1]) + " share no edge");
    const TopoEdge& edge = topo.edges[e];
    if (edge.face_count != 2 || edge.face1 < 0)
      return Status::error(Errc::kInvalidMesh, "mesh '" + m.name + "': the cut runs along the mesh border or a non-manifold edge at vertex " +
                                                   std::to_string(path[i]));
    const int w0 = winding(edge.face0, path[i], path[i + 1]), w1 = winding(edge.face1, path[i], path[i + 1]);
    if (w0 == w1)
      return Status::error(Errc::kInvalidMesh, "mesh '" + m.name + "': inconsistent winding at the cut near vertex " +
                                                   std::to_string(path[i]));
    const std::int32_t fwd = w0 > 0 ? edge.face0 : edge.face1, bwd = w0 > 0 ? edge.face1 : edge.face0;
    const double ymid = 0.5 * (m.positions[path[i]].y + m.positions[path[i + 1]].y);
    vote += third_y(fwd, path[i], path[i + 1]) - ymid;
    vote -= third_y(bwd, path[i], path[i + 1]) - ymid;
    lower_tri[i] = fwd;
    upper_tri[i] = bwd;
  }
  if (vote > 0.0) std::swap(lower_tri, upper_tri);

  // The lower fan of each interior path vertex.
  struct Fan {
    std::uint32_t c;
    std::vector<std::uint32_t> lower, upper;  // triangle indices
  };
  std::vector<Fan> fans;
  for (size_t i = 1; i + 1 < path.size(); ++i) {
    const std::uint32_t c = path[i], before = path[i - 1], after = path[i + 1];
    if (topo.is_boundary_vertex(c))
      return Status::error(Errc::kInvalidMesh, "mesh '" + m.name + "': the cut reaches the mesh border at vertex " + std::to_string(c));
    const std::uint32_t* f0 = topo.vertex_faces.data() + topo.vertex_face_offsets[c];
    const std::uint32_t* f1 = topo.vertex_faces.data() + topo.vertex_face_offsets[c + 1];
    const std::vector<std::uint32_t> tris(f0, f1);
    std::vector<std::uint32_t> parent(tris.size());
    std::iota(parent.begin(), parent.end(), 0u);
    // Join triangles sharing an edge (c, w) with w not on the path here.
    std::vector<std::pair<std::uint32_t, std::uint32_t>> spokes;  // (w, local triangle)
    for (std::uint32_t k = 0; k < tris.size(); ++k) {
      const glm::uvec3& tri = m.triangles[tris[k]];
      for (int j = 0; j < 3; ++j) {
        const std::uint32_t w = topo.canon(tri[j]);
        if (w != c && w != before && w != after) spokes.push_back({w, k});
      }
    }
    std::sort(spokes.begin(), spokes.end());
    for (size_t s = 1; s < spokes.size(); ++s)
      if (spokes[s].first == spokes[s - 1].first)
        parent[find_root(parent, spokes[s].second)] = find_root(parent, spokes[s - 1].second);
    auto local = [&](std::int32_t t) {
      return static_cast<std::uint32_t>(std::find(tris.begin(), tris.end(), static_cast<std::uint32_t>(t)) - tris.begin());
    };
    const std::uint32_t lo_a = local(lower_tri[i - 1]), lo_b = local(lower_tri[i]);
    const std::uint32_t up_a = local(upper_tri[i - 1]), up_b = local(upper_tri[i]);
    if (lo_a >= tris.size() || lo_b >= tris.size() || up_a >= tris.size() || up_b >= tris.size())
      return Status::error(Errc::kInvalidMesh, "mesh '" + m.name + "': broken triangle fan at vertex " + std::to_string(c));
    const std::uint32_t lo = find_root(parent, lo_a), up = find_root(parent, up_a);
    if (lo == up || find_root(parent, lo_b) != lo || find_root(parent, up_b) != up)
      return Status::error(Errc::kInvalidMesh, "mesh '" + m.name + "': the mouth line does not split the triangle fan of vertex " +
                                                   std::to_string(c) + " in two");
    Fan fan{c, {}, {}};
    for (std::uint32_t k = 0; k < tris.size(); ++k) {
      const std::uint32_t r = find_root(parent, k);
      if (r == lo) fan.lower.push_back(tris[k]);
      else if (r == up) fan.upper.push_back(tris[k]);
      else
        return Status::error(Errc::kInvalidMesh, "mesh '" + m.name + "': the triangle fan of vertex " + std::to_string(c) +
                                                     " has more than two parts (non-manifold)");
    }
    fans.push_back(std::move(fan));
  }

  // Apply: copy the vertices both sides use; move those only the lower side uses.
  PathCut cut;
  cut.edges = static_cast<int>(path.size()) - 1;
  std::vector<std::uint32_t> group_lower, group_upper;
  // Copies made for earlier fans are past the topology's vertices and belong to
  // another path vertex (a triangle can be in the fans of two path vertices).
  const std::uint32_t kNone = std::numeric_limits<std::uint32_t>::max();
  auto canon_of = [&](std::uint32_t u) { return u < topo.num_vertices ? topo.canon(u) : kNone; };
  for (const Fan& fan : fans) {
    std::vector<std::uint32_t> upper_ids, lower_ids;
    for (std::uint32_t t : fan.upper)
      for (int k = 0; k < 3; ++k)
        if (canon_of(mesh->triangles[t][k]) == fan.c) upper_ids.push_back(mesh->triangles[t][k]);
    std::sort(upper_ids.begin(), upper_ids.end());
    upper_ids.erase(std::unique(upper_ids.begin(), upper_ids.end()), upper_ids.end());
    std::vector<std::pair<std::uint32_t, std::uint32_t>> copy_of;  // original -> lower id
    for (std::uint32_t t : fan.lower)
      for (int k = 0; k < 3; ++k) {
        const std::uint32_t u = mesh->triangles[t][k];
        if (canon_of(u) != fan.c) continue;
        auto it = std::find_if(copy_of.begin(), copy_of.end(), [&](const auto& p) { return p.first == u; });
        std::uint32_t id = u;
        if (it != copy_of.end()) {
          id = it->second;
        } else {
          if (std::binary_search(upper_ids.begin(), upper_ids.end(), u)) {
            id = static_cast<std::uint32_t>(mesh->positions.size());
            mesh->positions.push_back(mesh->positions[u]);
            if (mesh->normals.size() == id) mesh->normals.push_back(mesh->normals[u]);
            if (mesh->uvs.size() == id) mesh->uvs.push_back(mesh->uvs[u]);
          }
          copy_of.push_back({u, id});
          mesh->positions[id] += lower_offset;
          lower_ids.push_back(id);
        }
        mesh->triangles[t][k] = id;
      }
    for (std::uint32_t v : lower_ids) {
      cut.lower.push_back(v);
      group_lower.push_back(fan.c);
    }
    for (std::uint32_t v : upper_ids) {
      cut.upper.push_back(v);
      group_upper.push_back(fan.c);
    }
  }
  cut.group = group_lower;
  cut.group.insert(cut.group.end(), group_upper.begin(), group_upper.end());
  if (out) *out = std::move(cut);
  return Status::success();
}

namespace {

// A closed mouth whose lips have vertices of their own (2.2 and 2.3 apart),
// joined by triangles across the mouth (MediaPipe as shipped): those triangles,
// with a vertex on each lip by the face regions' mouth line, are removed.
// Based on: fba/muscles/influence_zone.h lip labels (the same rule as the sidecar's
// cut_openings and the rig tests' open_mouth_and_eyes).
Status remove_lip_bridges(Face* face, int mesh, const MeshTopology& topo, bool closed, std::string* note) {
  const char* what = closed ? "mouth closed in the mesh" : "lips bridged in front of the mouth opening";
  Fapu fapu;
  FaceRegions regions;
  if (Status s = compute_fapu(face->fp_lookup(), &fapu); !s) {
    if (note && closed) *note = std::string(what) + ", not opened: " + s.message;
    return Status::success();
  }
  if (Status s = compute_face_regions(*face, mesh, topo, fapu, &regions); !s) return s;
  Mesh& m = face->meshes[mesh];
  std::vector<glm::uvec3> kept;
  kept.reserve(m.triangles.size());
  for (const glm::uvec3& t : m.triangles) {
    bool up = false, low = false;
    for (int k = 0; k < 3; ++k) {
      up = up || regions.label[t[k]] == Region::kUpperLip;
      low = low || regions.label[t[k]] == Region::kLowerLip;
    }
    if (!(up && low)) kept.push_back(t);
  }
  const size_t removed = m.triangles.size() - kept.size();
  if (removed == 0) {
    if (note && closed) *note = "mouth closed in the mesh, not opened: no triangle joins the lips";
    return Status::success();
  }
  std::vector<glm::uvec3> original = std::move(m.triangles);
  m.triangles = std::move(kept);
  MeshTopology after;
  if (Status s = build_topology(m, &after); !s) return s;
  if (mouth_closed_in_mesh(*face, mesh, after)) {
    m.triangles = std::move(original);
    if (note && closed) *note = std::string(what) + ", not opened: removing the triangles between the lips leaves no mouth opening";
    return Status::success();
  }
  if (note)
    *note = std::string(what) + ": removed " + std::to_string(removed) + " triangles between the lips (2.2 and 2.3 on their own vertices)";
  return Status::success();
}

// Pulls the interior path vertices (and the vertices welded to them)
// vertically to within `tolerance` of the FP mouth line; see the header.
void pull_to_mouth_line(Mesh* mesh, const MeshTopology& topo, const std::vector<std::uint32_t>& path,
                        const std::vector<glm::dvec2>& line, double tolerance, int* moved_out, double* max_move_out) {
  int moved = 0;
  double max_move = 0.0;
  std::vector<std::int32_t> slot(topo.num_vertices, -1);  // canonical id -> index into path
  for (size_t i = 1; i + 1 < path.size(); ++i) slot[path[i]] = static_cast<std::int32_t>(i);
  std::vector<std::vector<std::uint32_t>> group(path.size());  // every vertex id of each path vertex
  for (std::uint32_t v = 0; v < topo.num_vertices; ++v)
    if (slot[topo.canon(v)] >= 0) group[static_cast<size_t>(slot[topo.canon(v)])].push_back(v);
  for (size_t i = 1; i + 1 < path.size(); ++i) {
    const std::uint32_t c = path[i];
    const glm::vec3 p = mesh->positions[c];
    const double at = polyline_at(line, p.x);
    const double target = at + std::clamp(static_cast<double>(p.y) - at, -tolerance, tolerance);
    if (target == static_cast<double>(p.y)) continue;
    const std::uint32_t* f0 = topo.vertex_faces.data() + topo.vertex_face_offsets[c];
    const std::uint32_t* f1 = topo.vertex_faces.data() + topo.vertex_face_offsets[c + 1];
    auto normal = [&](std::uint32_t t) {
      const glm::uvec3& tri = mesh->triangles[t];
      return glm::cross(mesh->positions[tri.y] - mesh->positions[tri.x], mesh->positions[tri.z] - mesh->positions[tri.x]);
    };
    std::vector<glm::vec3> before;
    for (const std::uint32_t* f = f0; f != f1; ++f) before.push_back(normal(*f));
    // Move the whole welded group; halve the move while a triangle around it
    // would turn by more than 45 degrees (never flip the neutral face).
    double step = target - p.y;
    for (int attempt = 0; attempt < 4 && step != 0.0; ++attempt, step *= 0.5) {
      for (std::uint32_t v : group[i]) mesh->positions[v].y = static_cast<float>(p.y + step);
      bool ok = true;
      for (size_t k = 0; k < before.size() && ok; ++k) {
        const glm::vec3 n = normal(f0[k]);
        const float l0 = glm::length(before[k]), l1 = glm::length(n);
        ok = l0 > 0.0f && l1 > 0.0f && glm::dot(before[k], n) >= 0.7071f * l0 * l1;
      }
      if (ok) {
        ++moved;
        max_move = std::max(max_move, std::abs(step));
        break;
      }
      for (std::uint32_t v : group[i]) mesh->positions[v].y = p.y;
    }
  }
  if (moved_out) *moved_out = moved;
  if (max_move_out) *max_move_out = max_move;
}

}  // namespace

Status open_closed_mouth(Face* face, std::string* note) {
  if (note) note->clear();
  int mesh = -1;
  if (face->has_fp(kUpperMid)) {
    const int m = face->fps[fp_dense_index(kUpperMid)]->mesh;
    if (m >= 0 && m < static_cast<int>(face->meshes.size()) && face->meshes[m].role == MeshRole::kSkin) mesh = m;
  }
  if (mesh < 0) mesh = face->find_mesh(MeshRole::kSkin);
  if (mesh < 0) return Status::success();
  MeshTopology topo;
  if (Status s = build_topology(face->meshes[mesh], &topo); !s) return s;
  const bool closed = mouth_closed_in_mesh(*face, mesh, topo);
  const auto v22 = fp_vertex(*face, mesh, topo, kUpperMid), v23 = fp_vertex(*face, mesh, topo, kLowerMid);
  // Lips on their own vertices but bridged by triangles: in front of an opening
  // deeper in the mouth (Song's lip strip) or closing the mouth (MediaPipe).
  // The bridge hangs like a curtain across the opened mouth: remove it.
  if (v22 && v23 && *v22 != *v23) return remove_lip_bridges(face, mesh, topo, closed, note);
  if (!closed) return Status::success();

  std::vector<std::uint32_t> path;
  Status s = find_mouth_line(*face, mesh, topo, &path);
  const auto cl = first_of(*face, kCornerL, kCornerLOuter), cr = first_of(*face, kCornerR, kCornerROuter);
  PathCut cut;
  int pulled = 0;
  double pull_max = 0.0;
  const double width = cl && cr ? glm::length(face->fp_position(*cl) - face->fp_position(*cr)) : 0.0;
  if (s) {
    Mesh trial = face->meshes[mesh];  // the face stays unchanged if the cut fails
    pull_to_mouth_line(&trial, topo, path, fp_mouth_line(*face, *cl, *cr), kMouthLineTolerance * width, &pulled, &pull_max);
    s = cut_along_path(&trial, topo, path, glm::vec3(0.0f, static_cast<float>(-kMouthCutGap * width), 0.0f), &cut);
    if (s) face->meshes[mesh] = std::move(trial);
  }
  if (!s) {
    if (note) *note = "mouth closed in the mesh, not cut: " + s.message;
    return Status::success();
  }

  // Feature points on the cut: lower-lip points to the lower side, the others
  // to the upper side.
  const size_t n_lower = cut.lower.size();
  auto on_side = [&](std::uint32_t c, bool lower) -> std::optional<std::uint32_t> {
    const size_t b = lower ? 0 : n_lower, e = lower ? n_lower : cut.group.size();
    for (size_t i = b; i < e; ++i)
      if (cut.group[i] == c) return lower ? cut.lower[i] : cut.upper[i - n_lower];
    return std::nullopt;
  };
  std::vector<std::string> moved;
  Mesh& m = face->meshes[mesh];
  for (int d = 0; d < kNumFeaturePoints; ++d) {
    auto& fp = face->fps[static_cast<size_t>(d)];
    if (!fp || fp->mesh != mesh || fp->vertex < 0 || static_cast<size_t>(fp->vertex) >= topo.num_vertices) continue;
    const std::uint32_t u = static_cast<std::uint32_t>(fp->vertex), c = topo.canon(u);
    if (std::find(path.begin() + 1, path.end() - 1, c) == path.end() - 1) continue;
    const FpId id = fp_from_dense_index(d);
    const bool lower = std::find(std::begin(kLowerLipFps), std::end(kLowerLipFps), id) != std::end(kLowerLipFps);
    const bool ok = std::find(lower ? cut.lower.begin() : cut.upper.begin(), lower ? cut.lower.end() : cut.upper.end(),
                              u) != (lower ? cut.lower.end() : cut.upper.end());
    if (!ok) {
      if (const auto v = on_side(c, lower)) {
        fp->vertex = static_cast<int>(*v);
        if (lower) moved.push_back(to_string(id));
      }
    }
    fp->position = m.positions[static_cast<size_t>(fp->vertex)];
  }
  if (note) {
    *note = "mouth closed in the mesh: cut along " + std::to_string(cut.edges) + " edges from " + to_string(*cl) +
            " to " + to_string(*cr) + " (" + std::to_string(n_lower) + " lower-lip vertices";
    if (!moved.empty()) {
      *note += "; lower-lip FPs moved to them:";
      for (const std::string& f : moved) *note += " " + f;
    }
    *note += ")";
    if (pulled > 0) {
      char buf[160];
      std::snprintf(buf, sizeof buf, "; %d mouth-line vertices pulled to within %.3g of the FP mouth line (at most %.3g model units)",
                    pulled, kMouthLineTolerance * width, pull_max);
      *note += buf;
    }
  }
  return Status::success();
}

}  // namespace fba
