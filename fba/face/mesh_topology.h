// MeshTopology: the connectivity of one triangle mesh (edges, vertex
// neighbours, boundary edges and loops, connected components) plus the defects
// a face check reports (degenerate triangles, non-manifold edges/vertices,
// inconsistently wound edges).
//
// Welding: glTF/OBJ/VRML loaders split a vertex wherever its UV or normal
// changes (texture seams), which would make every seam look like a hole. By
// default the topology therefore works on *canonical* vertices: all vertices
// with bit-identical positions share the canonical id of the lowest such index
// (`canonical[v]`). Every vertex id stored in a MeshTopology (edges, loops,
// neighbour lists) is canonical; accessors taking a vertex accept any vertex id
// and map it through `canonical` first. With `weld_coincident = false` every
// vertex is its own canonical vertex.
//
// Contract
// - Input: Mesh::positions and Mesh::triangles; other fields are ignored.
// - build_topology() fails (kInvalidMesh, message names the mesh and the
//   triangle) only when a triangle index is >= positions.size(); everything
//   else (degenerate, non-manifold, NaN positions) is reported in the fields
//   below, never an error, so callers decide what is fatal.
// - Cost: O(T log T) time, O(V + T) memory. The result is immutable data; it
//   stays valid as long as the mesh's triangles and positions are unchanged
//   (moving vertices in animation does not change topology, but welding was
//   decided on the neutral positions).
//
// Based on: standard half-edge-free edge list construction (sort the 3T
// undirected (min,max) vertex pairs; runs = edges; count = faces per edge);
// boundary edges are edges with exactly one face (as in the paper §4.3.1,
// "edges of the mesh ... that belong only to one surface"); components by
// union-find over triangle vertices.
#pragma once

#include <cstdint>
#include <vector>

#include <glm/vec3.hpp>

#include "fba/face/face.h"
#include "fba/standard/status.h"

namespace fba {

struct TopologyOptions {
  bool weld_coincident = true;  // share ids of vertices with identical positions (seams)
};

struct TopoEdge {
  std::uint32_t a = 0, b = 0;  // canonical vertex ids, a < b
  std::int32_t face0 = -1;     // first triangle using the edge (index into Mesh::triangles)
  std::int32_t face1 = -1;     // second one, -1 if none
  std::uint32_t face_count = 0;  // number of (non-degenerate-index) triangles using it
};

// One boundary loop: canonical vertex ids in order, each consecutive pair (and
// last -> first when `closed`) joined by a boundary edge. Oriented so that the
// adjacent triangle lies on the left when walking with the triangle's own
// winding (i.e. the loop runs the same way as its triangles' edges).
struct BoundaryLoop {
  std::vector<std::uint32_t> vertices;
  std::vector<std::uint32_t> edges;  // index into MeshTopology::edges; edges[i] joins vertices[i], vertices[i+1]
  bool closed = true;  // false when the walk hit a non-manifold vertex and stopped (open chain)
};

struct MeshTopology {
  std::uint32_t num_vertices = 0;           // = Mesh::positions.size()
  std::vector<std::uint32_t> canonical;     // per vertex: its canonical id (== v when not welded)
  std::uint32_t num_canonical = 0;          // number of distinct canonical ids that exist

  std::vector<TopoEdge> edges;              // unique undirected edges, sorted by (a, b)

  // Per canonical vertex (CSR, indexed by canonical id, size num_vertices + 1
  // so any id can be used; non-canonical ids have empty ranges):
  std::vector<std::uint32_t> neighbour_offsets;  // neighbours of c: neighbours[offsets[c] .. offsets[c+1])
  std::vector<std::uint32_t> neighbours;         // canonical ids, ascending
  std::vector<std::uint32_t> vertex_face_offsets;
  std::vector<std::uint32_t> vertex_faces;       // triangles incident to the canonical vertex

  std::vector<std::uint32_t> boundary_edges;     // indices into edges with face_count == 1
  std::vector<BoundaryLoop> boundary_loops;      // all boundary edges, grouped in loops

  // Connected components (via shared triangle vertices), per vertex (any id):
  // 0..num_components-1, or -1 for vertices used by no triangle.
  std::vector<std::int32_t> component;
  std::int32_t num_components = 0;

  // Defects (for face_check):
  std::vector<std::uint32_t> degenerate_triangles;  // repeated canonical vertex or zero area
  std::vector<std::uint32_t> nonmanifold_edges;     // indices into edges with face_count > 2
  std::vector<std::uint32_t> nonmanifold_vertices;  // canonical ids with more than 2 boundary edges
  std::vector<std::uint32_t> inconsistent_edges;    // 2-face edges both faces traverse the same way
  std::vector<std::uint32_t> nonfinite_vertices;    // vertices with a NaN/Inf coordinate

  // Canonical id of any vertex id < num_vertices.
  std::uint32_t canon(std::uint32_t v) const { return canonical[v]; }
  // Neighbours of vertex v (any id), as canonical ids.
  const std::uint32_t* neighbours_begin(std::uint32_t v) const { return neighbours.data() + neighbour_offsets[canonical[v]]; }
  const std::uint32_t* neighbours_end(std::uint32_t v) const { return neighbours.data() + neighbour_offsets[canonical[v] + 1]; }
  std::uint32_t degree(std::uint32_t v) const { return neighbour_offsets[canonical[v] + 1] - neighbour_offsets[canonical[v]]; }
  // Index into `edges` of the edge joining u and v (any ids), or -1.
  std::int32_t find_edge(std::uint32_t u, std::uint32_t v) const;
  // True when v (any id) lies on a boundary edge.
  bool is_boundary_vertex(std::uint32_t v) const;
  // Index into boundary_loops of the loop through v (any id), or -1.
  std::int32_t loop_of_vertex(std::uint32_t v) const;

  // Per canonical vertex: number of boundary edges touching it (0 = interior).
  std::vector<std::uint8_t> boundary_degree;  // saturates at 255
};

// Builds the topology of `mesh`. Errors: kInvalidMesh when a triangle index is
// out of range ("mesh 'skin': triangle 12 uses vertex 4000 of 2916").
Status build_topology(const Mesh& mesh, const TopologyOptions& options, MeshTopology* out);
inline Status build_topology(const Mesh& mesh, MeshTopology* out) {
  return build_topology(mesh, TopologyOptions{}, out);
}

// The boundary loop (index into topo.boundary_loops) with the vertex nearest
// to `point` (model units), or -1 when the mesh has no boundary. `*vertex_out`
// (optional) receives that canonical vertex.
std::int32_t nearest_boundary_loop(const Mesh& mesh, const MeshTopology& topo, const glm::vec3& point,
                                   std::uint32_t* vertex_out = nullptr);

// Length of a loop (sum of its edge lengths, model units) and its centroid
// (mean of its vertices).
double loop_length(const Mesh& mesh, const BoundaryLoop& loop);
glm::vec3 loop_centroid(const Mesh& mesh, const BoundaryLoop& loop);

// Canonical vertices of the path along `loop` from vertex `from` to vertex `to`
// (both canonical ids on the loop), inclusive, walking forwards (direction +1)
// or backwards (-1). Empty when either vertex is not on the loop or the loop is
// open and the walk runs off its end.
std::vector<std::uint32_t> loop_path(const BoundaryLoop& loop, std::uint32_t from, std::uint32_t to,
                                     int direction);

}  // namespace fba
