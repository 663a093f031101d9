// The brow zone's field shaping (fba/muscles/brow_zone.h) on small synthetic
// meshes, where the expected weights and directions are known in closed form:
// the frontalis sections form a partition of unity along the brow and across
// the glabella, and the slide on the skin turns neighbouring deltas alike on a
// faceted surface when the normal is taken over a ball.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include <glm/geometric.hpp>

#include "fba/face/face.h"
#include "fba/face/mesh_topology.h"
#include "fba/muscles/brow_zone.h"

namespace fba {
namespace {

// A face with the six brow FPs at the given x (y = 0), positions only.
Face brow_face(double inner, double middle, double outer) {
  Face face;
  const struct {
    FpId id;
    double x;
  } fps[6] = {{{4, 1}, inner}, {{4, 2}, -inner}, {{4, 3}, middle}, {{4, 4}, -middle}, {{4, 5}, outer}, {{4, 6}, -outer}};
  for (const auto& f : fps) {
    FeaturePoint p;
    p.position = glm::vec3(static_cast<float>(f.x), 0.0f, 0.0f);
    face.set_fp(f.id, p);
  }
  return face;
}

// A row of vertices along x from -30 to 30, one per unit.
Mesh brow_row() {
  Mesh m;
  for (int x = -30; x <= 30; ++x) m.positions.push_back(glm::vec3(static_cast<float>(x), 0.0f, 0.0f));
  return m;
}

TEST(BrowZone, InnerSectionsShareTheGlabella) {
  const Face face = brow_face(8.0, 17.0, 26.0);
  const Mesh row = brow_row();
  const std::vector<double> inner_l = brow_section_weights(face, row, glm::dvec3(8.0, 0.0, 0.0));
  const std::vector<double> inner_r = brow_section_weights(face, row, glm::dvec3(-8.0, 0.0, 0.0));
  const std::vector<double> major_l = brow_section_weights(face, row, glm::dvec3(17.0, 0.0, 0.0));
  const std::vector<double> outer_l = brow_section_weights(face, row, glm::dvec3(26.0, 0.0, 0.0));
  ASSERT_EQ(inner_l.size(), row.positions.size());
  ASSERT_EQ(inner_r.size(), row.positions.size());
  for (size_t v = 0; v < row.positions.size(); ++v) {
    const double x = row.positions[v].x;
    // Between the inner brow FPs the two inner parts share the glabella: they
    // sum to 1 (with weight 1 medial of each inner FP they summed to 2 there,
    // and the glabella rose twice as far as the brows with 31 and 32 together).
    if (x >= -8.0 && x <= 8.0) {
      EXPECT_NEAR(inner_l[v] + inner_r[v], 1.0, 1e-9) << "x " << x;
      EXPECT_NEAR(inner_l[v], (x + 8.0) / 16.0, 1e-9) << "x " << x;
    }
    // Along the left brow, inner + major + outer = 1; lateral of 4.5 the outer part stays 1.
    if (x >= 8.0) {
      EXPECT_NEAR(inner_l[v] + major_l[v] + outer_l[v], 1.0, 1e-9) << "x " << x;
    }
    // No part of one side reaches past the other side's inner FP.
    if (x <= -8.0) {
      EXPECT_EQ(inner_l[v], 0.0) << "x " << x;
    }
  }
  // Each part is 1 at its own FP.
  EXPECT_DOUBLE_EQ(inner_l[38], 1.0);  // x = 8
  EXPECT_DOUBLE_EQ(major_l[47], 1.0);  // x = 17
  EXPECT_DOUBLE_EQ(outer_l[56], 1.0);  // x = 26
  EXPECT_DOUBLE_EQ(inner_l[30], 0.5);  // the midline
}

// A grid in the x-y plane facing +z, its rows raised as a sawtooth across the
// pull (z = a, 2a, 0, ... by row): a faceted surface on a flat sheet.
Mesh zigzag_sheet(int n, float a) {
  Mesh m;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i)
      m.positions.push_back(glm::vec3(static_cast<float>(i), static_cast<float>(j), a * static_cast<float>(j % 3)));
  auto id = [n](int i, int j) { return static_cast<std::uint32_t>(j * (n + 1) + i); };
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      m.triangles.push_back(glm::uvec3(id(i, j), id(i + 1, j), id(i + 1, j + 1)));
      m.triangles.push_back(glm::uvec3(id(i, j), id(i + 1, j + 1), id(i, j + 1)));
    }
  return m;
}

// Largest angle (degrees) between the deltas of neighbouring interior vertices
// along the pull (j, j + 1).
double neighbour_spread(int n, const std::vector<std::uint32_t>& verts, const std::vector<glm::vec3>& deltas) {
  double worst = 0.0;
  std::vector<int> index(static_cast<size_t>((n + 1) * (n + 1)), -1);
  for (size_t k = 0; k < verts.size(); ++k) index[verts[k]] = static_cast<int>(k);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const int a = index[static_cast<size_t>(j * (n + 1) + i)], b = index[static_cast<size_t>((j + 1) * (n + 1) + i)];
      if (a < 0 || b < 0) continue;
      const double c = glm::dot(glm::normalize(glm::dvec3(deltas[a])), glm::normalize(glm::dvec3(deltas[b])));
      worst = std::max(worst, std::acos(std::clamp(c, -1.0, 1.0)) * 180.0 / 3.14159265358979323846);
    }
  return worst;
}

TEST(BrowZone, SlideOverABallTurnsNeighboursAlike) {
  const int n = 20;
  const Mesh sheet = zigzag_sheet(n, 0.15f);
  MeshTopology topo;
  ASSERT_TRUE(build_topology(sheet, &topo));
  // The interior vertices, each pulled up the sheet and 15 degrees out of it
  // (less than the 20 degree turn: each ends in its own tangent plane).
  std::vector<std::uint32_t> verts;
  for (int j = 4; j <= n - 4; ++j)
    for (int i = 4; i <= n - 4; ++i) verts.push_back(static_cast<std::uint32_t>(j * (n + 1) + i));
  const glm::vec3 pull = glm::normalize(glm::vec3(0.0f, 1.0f, std::tan(15.0f * 3.14159265f / 180.0f)));
  std::vector<glm::vec3> facet(verts.size(), pull), ball(verts.size(), pull);
  slide_field_on_skin(sheet, topo, verts, 0.0, &facet);
  slide_field_on_skin(sheet, topo, verts, 6.0, &ball);
  const double spread_facet = neighbour_spread(n, verts, facet), spread_ball = neighbour_spread(n, verts, ball);
  std::printf("neighbour spread: incident triangles %.2f deg, ball of 6 units %.2f deg\n", spread_facet, spread_ball);
  // Over the ball the sawtooth averages out: every delta is turned into the
  // sheet's plane, alike.
  EXPECT_LT(spread_ball, 1.0);
  for (const glm::vec3& d : ball) {
    EXPECT_NEAR(glm::length(d), 1.0f, 1e-5f);
    EXPECT_NEAR(std::asin(d.z) * 180.0 / 3.14159265358979323846, 0.0, 1.5);
  }
  // The facets alone turn neighbours apart (what stretched the subdivided brow).
  EXPECT_GT(spread_facet, 3.0 * spread_ball + 2.0);
}

}  // namespace
}  // namespace fba
