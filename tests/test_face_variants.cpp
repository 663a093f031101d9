// Face variants: shape changes and remeshing keep the face usable (manifold,
// openings kept, FPs carried, no flipped triangle) and land in their class.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include <glm/geometric.hpp>

#include "tests/support/face_variants.h"
#include "fba/face/mesh_topology.h"

namespace fba {
namespace {

// A curved sheet (part of a sphere, facing +Z) of n x n quads with a
// rectangular "mouth" hole, a UV seam down the middle (duplicated vertices) and
// FPs on a few vertices; plus a rigid "eye" mesh.
Face make_sheet_face(int n) {
  Face f;
  f.name = "sheet";
  Mesh skin;
  skin.name = "skin";
  skin.role = MeshRole::kSkin;
  auto pos = [n](int i, int j) {
    const double x = (static_cast<double>(i) / n - 0.5) * 2.0, y = (static_cast<double>(j) / n - 0.5) * 2.0;
    return glm::vec3(static_cast<float>(x), static_cast<float>(y), static_cast<float>(std::sqrt(4.0 - x * x - y * y)));
  };
  // Columns 0..n/2 on the left half, n/2..n on the right half: the column n/2 is duplicated.
  std::vector<std::vector<int>> id(n + 1, std::vector<int>(n + 1, -1)), id2 = id;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) {
      id[i][j] = static_cast<int>(skin.positions.size());
      skin.positions.push_back(pos(i, j));
      skin.uvs.emplace_back(static_cast<float>(i) / n, static_cast<float>(j) / n);
      if (i == n / 2) {
        id2[i][j] = static_cast<int>(skin.positions.size());
        skin.positions.push_back(pos(i, j));
        skin.uvs.emplace_back(static_cast<float>(i) / n + 0.5f, static_cast<float>(j) / n);
      } else {
        id2[i][j] = id[i][j];
      }
    }
  const int h0 = n / 2 - n / 6, h1 = n / 2 + n / 6, v0 = n / 4, v1 = n / 4 + 2;  // hole
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      if (i >= h0 && i < h1 && j >= v0 && j < v1) continue;
      const auto& L = i < n / 2 ? id : id2;
      const glm::uvec3 a(L[i][j], L[i + 1][j], L[i + 1][j + 1]), b(L[i][j], L[i + 1][j + 1], L[i][j + 1]);
      skin.triangles.push_back(a);
      skin.triangles.push_back(b);
    }
  compute_normals(skin);
  f.meshes.push_back(skin);
  Mesh eye;
  eye.name = "eye";
  eye.role = MeshRole::kEyeLeft;
  eye.positions = {{0.5f, 0.5f, 1.9f}, {0.6f, 0.5f, 1.9f}, {0.55f, 0.6f, 1.9f}};
  eye.triangles = {{0, 1, 2}};
  f.meshes.push_back(eye);
  auto bind = [&](FpId fp, int v) { f.set_fp(fp, FeaturePoint{0, v, f.meshes[0].positions[v]}); };
  bind({2, 2}, id[n / 2 - 1][v1]);
  bind({2, 3}, id[n / 2 - 1][v0]);
  bind({9, 3}, id[n / 3][n / 2]);
  bind({3, 5}, id[n / 4][3 * n / 4]);
  f.set_fp({7, 1}, FeaturePoint{-1, -1, glm::vec3(0.0f, -0.5f, 0.5f)});
  return f;
}

struct Check {
  int loops = 0, nonmanifold = 0, degenerate = 0, inconsistent = 0, components = 0;
};
Check check_mesh(const Mesh& m) {
  MeshTopology t;
  EXPECT_TRUE(build_topology(m, &t));
  return Check{static_cast<int>(t.boundary_loops.size()), static_cast<int>(t.nonmanifold_edges.size() + t.nonmanifold_vertices.size()),
               static_cast<int>(t.degenerate_triangles.size()), static_cast<int>(t.inconsistent_edges.size()), t.num_components};
}

void expect_fps_carried(const Face& base, const Face& v) {
  for (int d = 0; d < kNumFeaturePoints; ++d) {
    ASSERT_EQ(base.fps[d].has_value(), v.fps[d].has_value()) << to_string(fp_from_dense_index(d));
    if (!v.fps[d]) continue;
    const FeaturePoint& fp = *v.fps[d];
    EXPECT_EQ(fp.mesh, base.fps[d]->mesh);
    if (fp.mesh >= 0) {
      ASSERT_LT(fp.vertex, static_cast<int>(v.meshes[fp.mesh].positions.size()));
      EXPECT_EQ(fp.position, v.meshes[fp.mesh].positions[fp.vertex]) << to_string(fp_from_dense_index(d));
    }
  }
}

TEST(FaceVariants, VertexClasses) {
  EXPECT_EQ(vertex_class_of(999), VertexClass::kUnder1000);
  EXPECT_EQ(vertex_class_of(1000), VertexClass::k1000To4000);
  EXPECT_EQ(vertex_class_of(4000), VertexClass::k1000To4000);
  EXPECT_EQ(vertex_class_of(4001), VertexClass::kOver4000);
}

TEST(FaceVariants, DeformIsSmoothSeededAndFlipFree) {
  const Face base = make_sheet_face(30);
  const Check c0 = check_mesh(base.meshes[0]);
  for (std::uint64_t seed : {1ull, 2ull, 99ull}) {
    Face a, b;
    ASSERT_TRUE(deform_face(base, seed, ShapeChangeOptions{}, &a));
    ASSERT_TRUE(deform_face(base, seed, ShapeChangeOptions{}, &b));
    EXPECT_EQ(a.meshes[0].positions, b.meshes[0].positions) << "seed " << seed << " not deterministic";
    EXPECT_EQ(count_flipped_triangles(base.meshes[0].positions, a.meshes[0].positions, a.meshes[0].triangles), 0);
    double moved = 0;
    for (size_t i = 0; i < a.meshes[0].positions.size(); ++i)
      moved = std::max(moved, static_cast<double>(glm::length(a.meshes[0].positions[i] - base.meshes[0].positions[i])));
    EXPECT_GT(moved, 0.01) << "seed " << seed;
    EXPECT_LT(moved, 0.5) << "seed " << seed;
    // Seams stay closed: the duplicated vertices still coincide.
    const Check c = check_mesh(a.meshes[0]);
    EXPECT_EQ(c.loops, c0.loops);
    // Rigid eye: side lengths kept up to the global scale (+-8%).
    const auto& e0 = base.meshes[1].positions;
    const auto& e1 = a.meshes[1].positions;
    const double r = glm::length(e1[1] - e1[0]) / glm::length(e0[1] - e0[0]);
    EXPECT_NEAR(r, 1.0, 0.09);
    expect_fps_carried(base, a);
    EXPECT_NE(a.fp_position({7, 1}), base.fp_position({7, 1}));
  }
  Face other;
  ASSERT_TRUE(deform_face(base, 3, ShapeChangeOptions{}, &other));
  Face one;
  ASSERT_TRUE(deform_face(base, 1, ShapeChangeOptions{}, &one));
  EXPECT_NE(other.meshes[0].positions, one.meshes[0].positions);
}

TEST(FaceVariants, DecimationKeepsTopologyAndFeaturePoints) {
  const Face base = make_sheet_face(40);  // ~1700 vertices
  const Check c0 = check_mesh(base.meshes[0]);
  ASSERT_EQ(c0.loops, 2);  // outer rim + the hole
  Face d;
  bool reached = false;
  ASSERT_TRUE(decimate_skin(base, 600, &d, &reached));
  EXPECT_TRUE(reached) << skin_vertex_count(d);
  EXPECT_LE(skin_vertex_count(d), 600);
  const Check c = check_mesh(d.meshes[0]);
  EXPECT_EQ(c.loops, c0.loops);
  EXPECT_EQ(c.nonmanifold, 0);
  EXPECT_EQ(c.degenerate, 0);
  EXPECT_EQ(c.inconsistent, 0);
  EXPECT_EQ(c.components, 1);
  expect_fps_carried(base, d);
  for (int dd = 0; dd < kNumFeaturePoints; ++dd)
    if (base.fps[dd]) {
      EXPECT_EQ(d.fps[dd]->position, base.fps[dd]->position);
    }
  // Orientation kept: every triangle still faces +Z like the sheet.
  for (const glm::uvec3& t : d.meshes[0].triangles) {
    const auto& p = d.meshes[0].positions;
    EXPECT_GT(glm::cross(p[t.y] - p[t.x], p[t.z] - p[t.x]).z, 0.0f);
  }
  EXPECT_EQ(d.meshes[1].positions, base.meshes[1].positions);  // non-skin untouched
}

TEST(FaceVariants, SubdivisionKeepsOldVerticesFirst) {
  const Face base = make_sheet_face(12);
  Face s;
  ASSERT_TRUE(subdivide_skin(base, &s));
  const auto& p0 = base.meshes[0].positions;
  const auto& p1 = s.meshes[0].positions;
  ASSERT_GT(p1.size(), 3 * p0.size());
  for (size_t i = 0; i < p0.size(); ++i) EXPECT_EQ(p0[i], p1[i]);
  EXPECT_EQ(s.meshes[0].triangles.size(), 4 * base.meshes[0].triangles.size());
  EXPECT_EQ(s.meshes[0].uvs.size(), p1.size());
  const Check c0 = check_mesh(base.meshes[0]), c = check_mesh(s.meshes[0]);
  EXPECT_EQ(c.loops, c0.loops);  // the seam stays closed, the hole stays one hole
  EXPECT_EQ(c.nonmanifold, 0);
  EXPECT_EQ(c.inconsistent, 0);
  expect_fps_carried(base, s);
}

TEST(FaceVariants, MakeVariantsCoversTheThreeClasses) {
  const Face base = make_sheet_face(40);
  std::vector<FaceVariant> vs;
  const std::uint64_t seed = 5;
  std::printf("MakeVariantsCoversTheThreeClasses seed %llu\n", static_cast<unsigned long long>(seed));
  ASSERT_TRUE(make_face_variants(base, 3, seed, ShapeChangeOptions{}, &vs));
  ASSERT_EQ(vs.size(), 9u);
  int per_class[3] = {};
  for (const FaceVariant& v : vs) {
    EXPECT_EQ(vertex_class_of(skin_vertex_count(v.face)), v.vertex_class) << v.name << " " << skin_vertex_count(v.face);
    ++per_class[static_cast<int>(v.vertex_class)];
    const Check c = check_mesh(v.face.meshes[0]);
    EXPECT_EQ(c.loops, 2) << v.name;
    EXPECT_EQ(c.nonmanifold, 0) << v.name;
    expect_fps_carried(base, v.face);
  }
  for (int k : per_class) EXPECT_EQ(k, 3);
}

}  // namespace
}  // namespace fba
