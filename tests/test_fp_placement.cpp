// FP placement: the reusable pieces on synthetic meshes, and the whole
// placement on the MediaPipe face against its hand-made reference.
#include "fba/face/fp_placement.h"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <tuple>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include "fba/face/face_check.h"
#include "player/io/face_io.h"
#include "tests/support/shared_data.h"

namespace fba {
namespace {

// A ring of n vertices (an ellipse in the XY plane, radius a x b) around a
// hole, with an outer ring at twice the size, triangulated between them.
Mesh annulus(int n, float a, float b, glm::vec2 centre) {
  Mesh m;
  m.name = "annulus";
  for (int k = 0; k < 2; ++k)
    for (int i = 0; i < n; ++i) {
      const float t = 6.2831853f * i / n, s = k == 0 ? 1.0f : 2.0f;
      m.positions.emplace_back(centre.x + s * a * std::cos(t), centre.y + s * b * std::sin(t), k == 0 ? 0.0f : -0.5f);
    }
  for (int i = 0; i < n; ++i) {
    const unsigned i0 = i, i1 = (i + 1) % n, o0 = n + i, o1 = n + (i + 1) % n;
    m.triangles.emplace_back(i0, o0, o1);
    m.triangles.emplace_back(i0, o1, i1);
  }
  return m;
}

TEST(FpPlacement, SplitLoopFindsExtremesAndChains) {
  const Mesh m = annulus(16, 2.0f, 1.0f, {5.0f, 3.0f});
  MeshTopology t;
  ASSERT_TRUE(build_topology(m, &t).ok());
  ASSERT_EQ(t.boundary_loops.size(), 2u);
  const std::int32_t inner = nearest_boundary_loop(m, t, glm::vec3(5.0f, 3.0f, 0.0f));
  ASSERT_GE(inner, 0);
  const LoopChains ch = split_loop(m, t.boundary_loops[static_cast<size_t>(inner)]);
  EXPECT_EQ(ch.max_x, 0u);  // angle 0
  EXPECT_EQ(ch.min_x, 8u);  // angle pi
  ASSERT_EQ(ch.upper.size(), 9u);
  ASSERT_EQ(ch.lower.size(), 9u);
  EXPECT_EQ(nearest_in_x(m, ch.upper, 5.0), 4u);   // top, angle pi/2
  EXPECT_EQ(nearest_in_x(m, ch.lower, 5.0), 12u);  // bottom
  for (std::uint32_t v : ch.upper) EXPECT_GE(m.positions[v].y, 3.0f - 1e-5f);
}

TEST(FpPlacement, ProjectFrontTakesTheFrontSurface) {
  Mesh m;
  m.positions = {{0, 0, -5}, {0, 0, 5}, {0.1f, 0, 6}, {3, 3, 9}};
  EXPECT_EQ(project_front(m, {0, 0}, 0.05f), 1);  // 2 is outside r, 3 far away
  EXPECT_EQ(project_front(m, {0, 0}, 0.5f), 2);
  EXPECT_EQ(project_front(m, {10, 10}, 0.1f), 3);  // nothing within r (doubled 3x): nearest in XY
  EXPECT_EQ(project_front(Mesh{}, {0, 0}, 1.0f), -1);
}

// A thin slab seen from the front: a front quad at z = 5 with vertices only
// at its corners and a back quad at z = -5 with a vertex right behind the
// target. The back vertex is nearer in XY but must not win.
TEST(FpPlacement, ProjectFrontIgnoresTheBackOfASparseMesh) {
  Mesh m;
  m.positions = {{-1, -1, 5}, {1, -1, 5}, {1, 1, 5}, {-1, 1, 5}, {0.2f, 0.1f, -5}, {-1, -1, -5}, {1, -1, -5}};
  m.triangles = {{0, 1, 2}, {0, 2, 3}, {5, 4, 6}};
  const int v = project_front(m, {0.2f, 0.1f}, 0.05f);
  ASSERT_GE(v, 0);
  EXPECT_GT(m.positions[static_cast<size_t>(v)].z, 0.0f) << "bound to vertex " << v;
}

TEST(FpPlacement, CutOpeningsRemovesSpanningTriangles) {
  Mesh m = annulus(8, 1.0f, 1.0f, {0, 0});
  // Close the hole with a fan of triangles over the inner ring.
  for (unsigned i = 1; i + 1 < 8; ++i) m.triangles.emplace_back(0u, i + 1, i);
  MeshTopology closed;
  ASSERT_TRUE(build_topology(m, &closed).ok());
  EXPECT_EQ(closed.boundary_loops.size(), 1u);
  std::vector<std::uint32_t> ring = {0, 1, 2, 3, 4, 5, 6, 7};
  EXPECT_EQ(cut_openings(&m, {ring}), 6u);
  MeshTopology open;
  ASSERT_TRUE(build_topology(m, &open).ok());
  EXPECT_EQ(open.boundary_loops.size(), 2u);
  EXPECT_EQ(cut_openings(&m, {{100, 200, 300}}), 0u);  // out-of-range ids are ignored
}

TEST(FpPlacement, MidlineFromPairsOrBoundingBox) {
  Face f;
  Mesh m;
  m.role = MeshRole::kSkin;
  m.positions = {{-1, 0, 0}, {3, 0, 0}};
  f.meshes.push_back(m);
  EXPECT_DOUBLE_EQ(midline_x(f), 1.0);
  FeaturePoint l, r;
  l.position = {4, 0, 0};
  r.position = {-2, 0, 0};
  f.set_fp({3, 5}, l);
  f.set_fp({3, 6}, r);
  EXPECT_DOUBLE_EQ(midline_x(f), 1.0);
  r.position = {0, 0, 0};
  f.set_fp({3, 6}, r);
  EXPECT_DOUBLE_EQ(midline_x(f), 2.0);
}

TEST(FpPlacement, NoEyesIsAClearError) {
  Face f;
  Mesh m;
  m.role = MeshRole::kSkin;
  m.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  m.triangles = {{0, 1, 2}};
  f.meshes.push_back(m);
  PlacementReport rep;
  const Status st = place_missing_fps(&f, &rep);
  EXPECT_EQ(st.code, Errc::kMissingFeaturePoint);
  EXPECT_NE(st.message.find("3.7"), std::string::npos) << st.message;
  Face empty;
  EXPECT_EQ(place_missing_fps(&empty, &rep).code, Errc::kInvalidMesh);
}

// The reference: {"points": {"2.1": 152, ...}} (vertex ids of the skin).
std::vector<std::pair<FpId, int>> read_reference(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string text = ss.str();
  std::vector<std::pair<FpId, int>> out;
  const size_t open = text.find('{', text.find("\"points\"")), close = text.find('}', open);
  std::istringstream body(text.substr(open + 1, close - open - 1));
  std::string item;
  while (std::getline(body, item, ',')) {
    const size_t q1 = item.find('"'), q2 = item.find('"', q1 + 1), colon = item.find(':', q2);
    const auto id = parse_fp_id(item.substr(q1 + 1, q2 - q1 - 1));
    if (id) out.emplace_back(*id, std::stoi(item.substr(colon + 1)));
  }
  return out;
}

TEST(FpPlacement, MediaPipePlacementMatchesTheHandMadeReference) {
  FBA_REQUIRE_SHARED();
  const auto dir = test::shared_dir() / "data/faces/mediapipe-canonical";
  player::FaceLoadOptions o;
  o.fdp_path = (test::source_dir() / "scripts/faces/mediapipe.fdp.json").string();
  o.check = false;
  Face f;
  ASSERT_TRUE(player::load_face((dir / "canonical_face_model.obj").string(), o, &f).ok());
  PlacementReport rep;
  ASSERT_TRUE(place_missing_fps(&f, &rep).ok());
  for (FpId id : required_sample_fps()) EXPECT_TRUE(f.has_fp(id)) << to_string(id);
  FaceReport r;
  const Status st = check_face(f, {}, &r);
  ASSERT_TRUE(st.ok()) << st.message;
  const auto ref = read_reference((dir / "fp_reference.json").string());
  ASSERT_GE(ref.size(), 50u);
  const Mesh& skin = f.meshes[static_cast<size_t>(f.find_mesh(MeshRole::kSkin))];
  double sum = 0, worst = 0;
  int exact = 0;
  for (const auto& [id, v] : ref) {
    ASSERT_TRUE(f.has_fp(id)) << to_string(id);
    const double d = glm::length(f.fp_position(id) - skin.positions[static_cast<size_t>(v)]) / r.fapu.es0;
    std::printf("  %-5s %.3f ES0\n", to_string(id).c_str(), d);
    sum += d;
    worst = std::max(worst, d);
    exact += d == 0.0;
    EXPECT_LT(d, 0.6) << to_string(id);
  }
  const double mean = sum / static_cast<double>(ref.size());
  std::printf("MediaPipe placement vs fp_reference.json: %zu points, mean %.3f ES0, max %.3f ES0, %d exact\n", ref.size(), mean,
              worst, exact);
  EXPECT_LT(mean, 0.15);
  EXPECT_GE(exact, 25);
  // The corners, lids and inner lip come from the opened loops and must be exact.
  for (FpId id : {FpId{2, 2}, FpId{2, 3}, FpId{2, 4}, FpId{2, 5}, FpId{3, 1}, FpId{3, 3}, FpId{3, 7}, FpId{3, 12}, FpId{9, 3}})
    for (const auto& [rid, v] : ref) {
      if (rid == id) {
        EXPECT_EQ(f.fps[fp_dense_index(id)]->vertex, v) << to_string(id);
      }
    }
}

// The CGAL head is a whole low-poly head (back vertices behind every front
// one, few vertices between lid and brow): surface points of the face stay on
// its front, left/right twins mirror, and the upper outer lid lies between
// the lid and the brow.
TEST(FpPlacement, CgalHeadPointsStayOnTheFrontAndInOrder) {
  FBA_REQUIRE_SHARED();
  player::FaceLoadOptions o;
  o.fdp_path = (test::source_dir() / "scripts/faces/cgal-head.fdp.json").string();
  o.check = false;
  Face f;
  ASSERT_TRUE(player::load_face((test::shared_dir() / "data/faces/cgal-head/head.off").string(), o, &f).ok());
  PlacementReport rep;
  ASSERT_TRUE(place_missing_fps(&f, &rep).ok());
  const double x0 = midline_x(f);
  const float eye_z = 0.5f * (f.fp_position({3, 7}).z + f.fp_position({3, 12}).z);
  for (int g : {2, 3, 4, 5, 8, 9})
    for (int i = 1; i <= 15; ++i) {
      const FpId id{static_cast<std::uint8_t>(g), static_cast<std::uint8_t>(i)};
      if (fp_dense_index(id) < 0 || !f.has_fp(id) || id == FpId{2, 13} || id == FpId{2, 14}) continue;
      EXPECT_GT(f.fp_position(id).z, eye_z - 1.0f) << to_string(id) << " lies behind the face";
    }
  const FpId pairs[][2] = {{{9, 1}, {9, 2}}, {{3, 13}, {3, 14}}, {{4, 3}, {4, 4}}, {{5, 1}, {5, 2}}};
  const double es0 = std::fabs(f.fp_position({3, 5}).x - f.fp_position({3, 6}).x);
  for (const auto& pr : pairs) {
    const glm::vec3 l = f.fp_position(pr[0]), r = f.fp_position(pr[1]);
    EXPECT_NEAR(l.x - x0, -(r.x - x0), 0.1 * es0) << to_string(pr[0]);
    EXPECT_NEAR(l.y, r.y, 0.05 * es0) << to_string(pr[0]);
    EXPECT_NEAR(l.z, r.z, 0.1 * es0) << to_string(pr[0]);
  }
  for (const auto& [lid, outer, brow] : {std::tuple{FpId{3, 1}, FpId{3, 13}, FpId{4, 3}}, std::tuple{FpId{3, 2}, FpId{3, 14}, FpId{4, 4}}}) {
    EXPECT_NE(f.fps[fp_dense_index(outer)]->vertex, f.fps[fp_dense_index(brow)]->vertex) << to_string(outer);
    EXPECT_GT(f.fp_position(outer).y, f.fp_position(lid).y) << to_string(outer);
    EXPECT_LT(f.fp_position(outer).y, f.fp_position(brow).y) << to_string(outer);
  }
}

}  // namespace
}  // namespace fba
