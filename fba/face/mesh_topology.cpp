// Based on: sorted undirected edge list (3T (min,max) pairs), union-find
// components, boundary = edges with one face (paper §4.3.1). See the header.
#include "fba/face/mesh_topology.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <numeric>
#include <string>
#include <unordered_map>

#include <glm/geometric.hpp>

namespace fba {
namespace {

struct PosKey {
  std::uint32_t x, y, z;
  bool operator==(const PosKey& o) const { return x == o.x && y == o.y && z == o.z; }
};
struct PosKeyHash {
  size_t operator()(const PosKey& k) const {
    std::uint64_t h = k.x;
    h = h * 0x9E3779B97F4A7C15ull ^ k.y;
    h = h * 0x9E3779B97F4A7C15ull ^ k.z;
    return static_cast<size_t>(h ^ (h >> 29));
  }
};

std::uint32_t float_bits(float f) {
  if (f == 0.0f) f = 0.0f;  // +0 and -0 weld
  std::uint32_t u;
  std::memcpy(&u, &f, sizeof u);
  return u;
}

std::uint32_t find_root(std::vector<std::uint32_t>& parent, std::uint32_t x) {
  while (parent[x] != x) {
    parent[x] = parent[parent[x]];
    x = parent[x];
  }
  return x;
}

struct HalfKey {
  std::uint32_t a, b;  // a < b
  std::uint32_t tri;
  bool forward;  // triangle traverses a -> b
};

}  // namespace

std::int32_t MeshTopology::find_edge(std::uint32_t u, std::uint32_t v) const {
  std::uint32_t a = canonical[u], b = canonical[v];
  if (a > b) std::swap(a, b);
  auto it = std::lower_bound(edges.begin(), edges.end(), std::make_pair(a, b),
                             [](const TopoEdge& e, const std::pair<std::uint32_t, std::uint32_t>& k) {
                               return e.a < k.first || (e.a == k.first && e.b < k.second);
                             });
  if (it == edges.end() || it->a != a || it->b != b) return -1;
  return static_cast<std::int32_t>(it - edges.begin());
}

bool MeshTopology::is_boundary_vertex(std::uint32_t v) const { return boundary_degree[canonical[v]] > 0; }

std::int32_t MeshTopology::loop_of_vertex(std::uint32_t v) const {
  const std::uint32_t c = canonical[v];
  if (boundary_degree[c] == 0) return -1;
  for (size_t i = 0; i < boundary_loops.size(); ++i)
    for (std::uint32_t w : boundary_loops[i].vertices)
      if (w == c) return static_cast<std::int32_t>(i);
  return -1;
}

Status build_topology(const Mesh& mesh, const TopologyOptions& options, MeshTopology* out) {
  MeshTopology t;
  const size_t nv = mesh.positions.size();
  if (nv > std::numeric_limits<std::uint32_t>::max() / 2)
    return Status::error(Errc::kInvalidMesh, "mesh '" + mesh.name + "': too many vertices");
  t.num_vertices = static_cast<std::uint32_t>(nv);
  for (size_t i = 0; i < mesh.triangles.size(); ++i) {
    const glm::uvec3& tri = mesh.triangles[i];
    for (int k = 0; k < 3; ++k)
      if (tri[k] >= nv)
        return Status::error(Errc::kInvalidMesh, "mesh '" + mesh.name + "': triangle " + std::to_string(i) +
                                                     " uses vertex " + std::to_string(tri[k]) + " of " +
                                                     std::to_string(nv));
  }

  // Welding and non-finite vertices.
  t.canonical.resize(nv);
  std::iota(t.canonical.begin(), t.canonical.end(), 0u);
  for (size_t v = 0; v < nv; ++v) {
    const glm::vec3& p = mesh.positions[v];
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
      t.nonfinite_vertices.push_back(static_cast<std::uint32_t>(v));
  }
  if (options.weld_coincident) {
    std::unordered_map<PosKey, std::uint32_t, PosKeyHash> first;
    first.reserve(nv * 2);
    for (size_t v = 0; v < nv; ++v) {
      const glm::vec3& p = mesh.positions[v];
      if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) continue;  // never weld NaNs
      const PosKey key{float_bits(p.x), float_bits(p.y), float_bits(p.z)};
      auto [it, inserted] = first.emplace(key, static_cast<std::uint32_t>(v));
      t.canonical[v] = it->second;
    }
  }
  for (size_t v = 0; v < nv; ++v)
    if (t.canonical[v] == v) ++t.num_canonical;

  // Degenerate triangles; half-edge keys of the others.
  std::vector<HalfKey> keys;
  keys.reserve(mesh.triangles.size() * 3);
  std::vector<std::uint8_t> tri_ok(mesh.triangles.size(), 1);
  for (size_t i = 0; i < mesh.triangles.size(); ++i) {
    const glm::uvec3& tri = mesh.triangles[i];
    const std::uint32_t c[3] = {t.canonical[tri.x], t.canonical[tri.y], t.canonical[tri.z]};
    const bool repeated = c[0] == c[1] || c[1] == c[2] || c[0] == c[2];
    const glm::vec3 n = glm::cross(mesh.positions[tri.y] - mesh.positions[tri.x],
                                   mesh.positions[tri.z] - mesh.positions[tri.x]);
    const float area2 = glm::length(n);
    if (repeated || !(area2 > 0.0f)) t.degenerate_triangles.push_back(static_cast<std::uint32_t>(i));
    if (repeated) {
      tri_ok[i] = 0;  // a repeated vertex would create a self-edge: keep it out of the edge list
      continue;
    }
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t u = c[k], w = c[(k + 1) % 3];
      keys.push_back({std::min(u, w), std::max(u, w), static_cast<std::uint32_t>(i), u < w});
    }
  }
  std::sort(keys.begin(), keys.end(), [](const HalfKey& l, const HalfKey& r) {
    if (l.a != r.a) return l.a < r.a;
    if (l.b != r.b) return l.b < r.b;
    return l.tri < r.tri;
  });
  for (size_t i = 0; i < keys.size();) {
    size_t j = i;
    while (j < keys.size() && keys[j].a == keys[i].a && keys[j].b == keys[i].b) ++j;
    TopoEdge e;
    e.a = keys[i].a;
    e.b = keys[i].b;
    e.face_count = static_cast<std::uint32_t>(j - i);
    e.face0 = static_cast<std::int32_t>(keys[i].tri);
    if (j - i > 1) e.face1 = static_cast<std::int32_t>(keys[i + 1].tri);
    const std::uint32_t index = static_cast<std::uint32_t>(t.edges.size());
    if (e.face_count == 1) t.boundary_edges.push_back(index);
    if (e.face_count > 2) t.nonmanifold_edges.push_back(index);
    if (e.face_count == 2 && keys[i].forward == keys[i + 1].forward) t.inconsistent_edges.push_back(index);
    t.edges.push_back(e);
    i = j;
  }

  // Neighbour and incident-face CSR lists (indexed by canonical id).
  t.neighbour_offsets.assign(nv + 1, 0);
  for (const TopoEdge& e : t.edges) {
    ++t.neighbour_offsets[e.a + 1];
    ++t.neighbour_offsets[e.b + 1];
  }
  for (size_t v = 0; v < nv; ++v) t.neighbour_offsets[v + 1] += t.neighbour_offsets[v];
  t.neighbours.resize(t.neighbour_offsets[nv]);
  {
    std::vector<std::uint32_t> fill(t.neighbour_offsets.begin(), t.neighbour_offsets.end() - 1);
    for (const TopoEdge& e : t.edges) {
      t.neighbours[fill[e.a]++] = e.b;
      t.neighbours[fill[e.b]++] = e.a;
    }
    for (size_t v = 0; v < nv; ++v)
      std::sort(t.neighbours.begin() + t.neighbour_offsets[v], t.neighbours.begin() + t.neighbour_offsets[v + 1]);
  }
  t.vertex_face_offsets.assign(nv + 1, 0);
  for (size_t i = 0; i < mesh.triangles.size(); ++i) {
    if (!tri_ok[i]) continue;
    for (int k = 0; k < 3; ++k) ++t.vertex_face_offsets[t.canonical[mesh.triangles[i][k]] + 1];
  }
  for (size_t v = 0; v < nv; ++v) t.vertex_face_offsets[v + 1] += t.vertex_face_offsets[v];
  t.vertex_faces.resize(t.vertex_face_offsets[nv]);
  {
    std::vector<std::uint32_t> fill(t.vertex_face_offsets.begin(), t.vertex_face_offsets.end() - 1);
    for (size_t i = 0; i < mesh.triangles.size(); ++i) {
      if (!tri_ok[i]) continue;
      for (int k = 0; k < 3; ++k) t.vertex_faces[fill[t.canonical[mesh.triangles[i][k]]]++] = static_cast<std::uint32_t>(i);
    }
  }

  // Boundary degree and non-manifold (bow-tie) vertices.
  t.boundary_degree.assign(nv, 0);
  for (std::uint32_t ei : t.boundary_edges) {
    for (std::uint32_t v : {t.edges[ei].a, t.edges[ei].b})
      if (t.boundary_degree[v] < 255) ++t.boundary_degree[v];
  }
  for (size_t v = 0; v < nv; ++v)
    if (t.boundary_degree[v] > 2) t.nonmanifold_vertices.push_back(static_cast<std::uint32_t>(v));

  // Boundary loops: walk unused boundary edges vertex to vertex.
  {
    // Per-vertex list of incident boundary edges.
    std::vector<std::uint32_t> off(nv + 1, 0);
    for (std::uint32_t ei : t.boundary_edges) {
      ++off[t.edges[ei].a + 1];
      ++off[t.edges[ei].b + 1];
    }
    for (size_t v = 0; v < nv; ++v) off[v + 1] += off[v];
    std::vector<std::uint32_t> inc(off[nv]);
    std::vector<std::uint32_t> fill(off.begin(), off.end() - 1);
    for (std::uint32_t ei : t.boundary_edges) {
      inc[fill[t.edges[ei].a]++] = ei;
      inc[fill[t.edges[ei].b]++] = ei;
    }
    std::vector<std::uint8_t> used(t.edges.size(), 0);
    auto next_unused = [&](std::uint32_t v) -> std::int64_t {
      for (std::uint32_t k = off[v]; k < off[v + 1]; ++k)
        if (!used[inc[k]]) return inc[k];
      return -1;
    };
    for (std::uint32_t start_edge : t.boundary_edges) {
      if (used[start_edge]) continue;
      // Orient the first edge the way its triangle traverses it.
      const TopoEdge& e0 = t.edges[start_edge];
      const glm::uvec3& tri = mesh.triangles[static_cast<size_t>(e0.face0)];
      std::uint32_t from = e0.a, to = e0.b;
      for (int k = 0; k < 3; ++k) {
        if (t.canonical[tri[k]] == e0.b && t.canonical[tri[(k + 1) % 3]] == e0.a) std::swap(from, to);
      }
      BoundaryLoop loop;
      loop.vertices.push_back(from);
      loop.edges.push_back(start_edge);
      used[start_edge] = 1;
      std::uint32_t cur = to;
      loop.closed = false;
      while (true) {
        if (cur == from) {
          loop.closed = true;
          break;
        }
        loop.vertices.push_back(cur);
        const std::int64_t ne = next_unused(cur);
        if (ne < 0) break;  // open chain (non-manifold vertex consumed its partner)
        used[static_cast<size_t>(ne)] = 1;
        loop.edges.push_back(static_cast<std::uint32_t>(ne));
        const TopoEdge& e = t.edges[static_cast<size_t>(ne)];
        cur = e.a == cur ? e.b : e.a;
      }
      t.boundary_loops.push_back(std::move(loop));
    }
  }

  // Components: union-find over triangle vertices.
  {
    std::vector<std::uint32_t> parent(nv);
    std::iota(parent.begin(), parent.end(), 0u);
    std::vector<std::uint8_t> used_vertex(nv, 0);
    for (size_t i = 0; i < mesh.triangles.size(); ++i) {
      const std::uint32_t c0 = t.canonical[mesh.triangles[i].x];
      used_vertex[c0] = 1;
      for (int k = 1; k < 3; ++k) {
        const std::uint32_t ck = t.canonical[mesh.triangles[i][k]];
        used_vertex[ck] = 1;
        const std::uint32_t r0 = find_root(parent, c0), rk = find_root(parent, ck);
        if (r0 != rk) parent[std::max(r0, rk)] = std::min(r0, rk);
      }
    }
    std::vector<std::int32_t> label(nv, -1);
    t.component.assign(nv, -1);
    for (size_t v = 0; v < nv; ++v) {
      const std::uint32_t c = t.canonical[v];
      if (!used_vertex[c]) continue;
      const std::uint32_t r = find_root(parent, c);
      if (label[r] < 0) label[r] = t.num_components++;
      t.component[v] = label[r];
    }
  }

  *out = std::move(t);
  return Status::success();
}

std::int32_t nearest_boundary_loop(const Mesh& mesh, const MeshTopology& topo, const glm::vec3& point,
                                   std::uint32_t* vertex_out) {
  std::int32_t best_loop = -1;
  float best = std::numeric_limits<float>::infinity();
  for (size_t i = 0; i < topo.boundary_loops.size(); ++i) {
    for (std::uint32_t v : topo.boundary_loops[i].vertices) {
      const glm::vec3 d = mesh.positions[v] - point;
      const float d2 = glm::dot(d, d);
      if (d2 < best) {
        best = d2;
        best_loop = static_cast<std::int32_t>(i);
        if (vertex_out) *vertex_out = v;
      }
    }
  }
  return best_loop;
}

double loop_length(const Mesh& mesh, const BoundaryLoop& loop) {
  double sum = 0;
  const size_t n = loop.vertices.size();
  for (size_t i = 0; i + 1 < n; ++i)
    sum += glm::length(mesh.positions[loop.vertices[i + 1]] - mesh.positions[loop.vertices[i]]);
  if (loop.closed && n > 1) sum += glm::length(mesh.positions[loop.vertices[0]] - mesh.positions[loop.vertices[n - 1]]);
  return sum;
}

glm::vec3 loop_centroid(const Mesh& mesh, const BoundaryLoop& loop) {
  glm::dvec3 sum(0.0);
  for (std::uint32_t v : loop.vertices) sum += glm::dvec3(mesh.positions[v]);
  if (loop.vertices.empty()) return glm::vec3(0.0f);
  return glm::vec3(sum / static_cast<double>(loop.vertices.size()));
}

std::vector<std::uint32_t> loop_path(const BoundaryLoop& loop, std::uint32_t from, std::uint32_t to, int direction) {
  const auto n = static_cast<std::int64_t>(loop.vertices.size());
  std::int64_t i_from = -1, i_to = -1;
  for (std::int64_t i = 0; i < n; ++i) {
    if (loop.vertices[static_cast<size_t>(i)] == from && i_from < 0) i_from = i;
    if (loop.vertices[static_cast<size_t>(i)] == to && i_to < 0) i_to = i;
  }
  std::vector<std::uint32_t> path;
  if (i_from < 0 || i_to < 0) return path;
  const int step = direction >= 0 ? 1 : -1;
  std::int64_t i = i_from;
  for (std::int64_t count = 0; count <= n; ++count) {
    path.push_back(loop.vertices[static_cast<size_t>(i)]);
    if (i == i_to) return path;
    i += step;
    if (i < 0 || i >= n) {
      if (!loop.closed) return {};
      i = (i + n) % n;
    }
  }
  return {};
}

}  // namespace fba
