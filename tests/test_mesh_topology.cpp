// Tests of fba/mesh_topology: edges, neighbours, boundary loops, components, defects.
#include "fba/face/mesh_topology.h"

#include <algorithm>
#include <set>

#include <gtest/gtest.h>

namespace fba {
namespace {

// An n x n grid of vertices in the XY plane (n-1)^2 quads split into triangles,
// counter-clockwise seen from +Z.
Mesh grid(int n) {
  Mesh m;
  m.name = "grid";
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x) m.positions.emplace_back(float(x), float(y), 0.0f);
  auto id = [n](int x, int y) { return unsigned(y * n + x); };
  for (int y = 0; y + 1 < n; ++y)
    for (int x = 0; x + 1 < n; ++x) {
      m.triangles.emplace_back(id(x, y), id(x + 1, y), id(x + 1, y + 1));
      m.triangles.emplace_back(id(x, y), id(x + 1, y + 1), id(x, y + 1));
    }
  return m;
}

// A closed octahedron.
Mesh octahedron() {
  Mesh m;
  m.name = "octa";
  m.positions = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  m.triangles = {{0, 2, 4}, {2, 1, 4}, {1, 3, 4}, {3, 0, 4}, {2, 0, 5}, {1, 2, 5}, {3, 1, 5}, {0, 3, 5}};
  return m;
}

TEST(MeshTopology, GridEdgesNeighboursAndOneBoundaryLoop) {
  const Mesh m = grid(4);  // 16 vertices, 18 triangles
  MeshTopology t;
  ASSERT_TRUE(build_topology(m, &t).ok());
  // Euler: V - E + F = 1 for a disc -> E = 16 + 18 - 1 = 33.
  EXPECT_EQ(t.edges.size(), 33u);
  EXPECT_EQ(t.boundary_edges.size(), 12u);
  ASSERT_EQ(t.boundary_loops.size(), 1u);
  const BoundaryLoop& loop = t.boundary_loops[0];
  EXPECT_TRUE(loop.closed);
  EXPECT_EQ(loop.vertices.size(), 12u);
  EXPECT_EQ(loop.edges.size(), 12u);
  EXPECT_DOUBLE_EQ(loop_length(m, loop), 12.0);
  // Loop runs with the triangles' winding (counter-clockwise seen from +Z):
  // signed area of the polygon is positive.
  double area = 0;
  for (size_t i = 0; i < loop.vertices.size(); ++i) {
    const glm::vec3 a = m.positions[loop.vertices[i]];
    const glm::vec3 b = m.positions[loop.vertices[(i + 1) % loop.vertices.size()]];
    area += 0.5 * (double(a.x) * b.y - double(b.x) * a.y);
  }
  EXPECT_DOUBLE_EQ(area, 9.0);
  // Interior vertex 5 = (1,1): 4-neighbours 1, 4, 6, 9 plus the diagonals 0 and 10.
  std::vector<std::uint32_t> nb(t.neighbours_begin(5), t.neighbours_end(5));
  EXPECT_EQ(nb, (std::vector<std::uint32_t>{0, 1, 4, 6, 9, 10}));
  EXPECT_FALSE(t.is_boundary_vertex(5));
  EXPECT_TRUE(t.is_boundary_vertex(0));
  EXPECT_EQ(t.loop_of_vertex(0), 0);
  EXPECT_EQ(t.loop_of_vertex(5), -1);
  EXPECT_EQ(t.num_components, 1);
  EXPECT_TRUE(t.degenerate_triangles.empty());
  EXPECT_TRUE(t.nonmanifold_edges.empty());
  EXPECT_TRUE(t.inconsistent_edges.empty());
  EXPECT_GE(t.find_edge(0, 5), 0);
  EXPECT_EQ(t.find_edge(0, 15), -1);
  const TopoEdge& e = t.edges[static_cast<size_t>(t.find_edge(5, 0))];
  EXPECT_EQ(e.face_count, 2u);
}

TEST(MeshTopology, ClosedMeshHasNoBoundary) {
  MeshTopology t;
  ASSERT_TRUE(build_topology(octahedron(), &t).ok());
  EXPECT_EQ(t.edges.size(), 12u);
  EXPECT_TRUE(t.boundary_edges.empty());
  EXPECT_TRUE(t.boundary_loops.empty());
  EXPECT_TRUE(t.inconsistent_edges.empty());
  EXPECT_EQ(t.degree(4), 4u);
}

TEST(MeshTopology, HoleGivesTwoLoopsAndPathsWalkBothWays) {
  // 5x5 grid with the 4 triangles of the centre... remove the two triangles of quad (1,1)-(2,2).
  Mesh m = grid(5);
  // Quad (x=1,y=1) is triangles 2*(1*4+1) and +1.
  m.triangles.erase(m.triangles.begin() + 10, m.triangles.begin() + 12);
  MeshTopology t;
  ASSERT_TRUE(build_topology(m, &t).ok());
  ASSERT_EQ(t.boundary_loops.size(), 2u);
  const std::int32_t hole = nearest_boundary_loop(m, t, glm::vec3(1.5f, 1.5f, 0.0f));
  ASSERT_GE(hole, 0);
  const BoundaryLoop& loop = t.boundary_loops[static_cast<size_t>(hole)];
  EXPECT_EQ(loop.vertices.size(), 4u);
  const glm::vec3 c = loop_centroid(m, loop);
  EXPECT_FLOAT_EQ(c.x, 1.5f);
  EXPECT_FLOAT_EQ(c.y, 1.5f);
  // The hole's loop runs opposite to the outer one (clockwise seen from +Z).
  double area = 0;
  for (size_t i = 0; i < loop.vertices.size(); ++i) {
    const glm::vec3 a = m.positions[loop.vertices[i]];
    const glm::vec3 b = m.positions[loop.vertices[(i + 1) % loop.vertices.size()]];
    area += 0.5 * (double(a.x) * b.y - double(b.x) * a.y);
  }
  EXPECT_DOUBLE_EQ(area, -1.0);
  // Paths from (1,1)=6 to (2,2)=12 both ways have 3 vertices each.
  const auto fwd = loop_path(loop, 6, 12, +1);
  const auto back = loop_path(loop, 6, 12, -1);
  ASSERT_EQ(fwd.size(), 3u);
  ASSERT_EQ(back.size(), 3u);
  EXPECT_NE(fwd[1], back[1]);
  EXPECT_TRUE(loop_path(loop, 6, 0, +1).empty());
}

TEST(MeshTopology, SeamVerticesAreWelded) {
  // Two triangles sharing an edge whose vertices are duplicated (a UV seam).
  Mesh m;
  m.name = "seam";
  m.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
  m.triangles = {{0, 1, 2}, {3, 4, 5}};
  MeshTopology welded, split;
  ASSERT_TRUE(build_topology(m, &welded).ok());
  ASSERT_TRUE(build_topology(m, TopologyOptions{false}, &split).ok());
  EXPECT_EQ(welded.edges.size(), 5u);
  EXPECT_EQ(welded.boundary_loops.size(), 1u);
  EXPECT_EQ(welded.num_components, 1);
  EXPECT_EQ(welded.canon(3), 1u);
  EXPECT_EQ(welded.canon(5), 2u);
  EXPECT_EQ(welded.num_canonical, 4u);
  EXPECT_EQ(welded.component[3], welded.component[0]);
  EXPECT_EQ(split.edges.size(), 6u);
  EXPECT_EQ(split.boundary_loops.size(), 2u);
  EXPECT_EQ(split.num_components, 2);
}

TEST(MeshTopology, ReportsDefects) {
  Mesh m = grid(3);
  m.triangles.push_back({0, 0, 1});                    // repeated vertex
  m.positions.push_back({5, 5, 0});
  m.positions.push_back({6, 6, 0});
  m.positions.push_back({7, 7, 0});
  m.triangles.push_back({9, 10, 11});                  // collinear: zero area
  m.triangles.push_back({0, 1, 4});                    // third face on edge 0-1... and 1-4
  m.positions.push_back({0.0f, std::numeric_limits<float>::quiet_NaN(), 0.0f});
  MeshTopology t;
  ASSERT_TRUE(build_topology(m, &t).ok());
  EXPECT_EQ(t.degenerate_triangles, (std::vector<std::uint32_t>{8, 9}));
  EXPECT_FALSE(t.nonmanifold_edges.empty());
  EXPECT_FALSE(t.inconsistent_edges.empty());
  EXPECT_EQ(t.nonfinite_vertices, (std::vector<std::uint32_t>{12}));
  EXPECT_EQ(t.component[12], -1);  // unused vertex
  EXPECT_EQ(t.num_components, 2);  // grid + the zero-area triangle
}

TEST(MeshTopology, OutOfRangeIndexIsAnError) {
  Mesh m = grid(2);
  m.triangles.push_back({0, 1, 7});
  MeshTopology t;
  const Status s = build_topology(m, &t);
  EXPECT_EQ(s.code, Errc::kInvalidMesh);
  EXPECT_NE(s.message.find("triangle 2 uses vertex 7 of 4"), std::string::npos) << s.message;
}

TEST(MeshTopology, BowTieVertexIsNonManifold) {
  // Two triangles touching at one vertex.
  Mesh m;
  m.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {-1, 0, 0}, {0, -1, 0}};
  m.triangles = {{0, 1, 2}, {0, 3, 4}};
  MeshTopology t;
  ASSERT_TRUE(build_topology(m, &t).ok());
  EXPECT_EQ(t.nonmanifold_vertices, (std::vector<std::uint32_t>{0}));
  EXPECT_EQ(t.num_components, 1);
  size_t covered = 0;
  for (const auto& l : t.boundary_loops) covered += l.edges.size();
  EXPECT_EQ(covered, 6u);  // every boundary edge in some loop
}

}  // namespace
}  // namespace fba
