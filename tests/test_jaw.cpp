// Jaw: detection (paper §4.3.1 sector + inner lower-lip walk or mouth line),
// the closed-form opening angle (eq. 3), and what opening moves and leaves still.
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>
#include <glm/geometric.hpp>

#include "fba/mapping/build_rig.h"
#include "fba/mapping/animate.h"
#include "fba/rig/jaw.h"
#include "tests/support/rig_test_faces.h"

namespace fba {
namespace {

TEST(Jaw, OpenAngleDropsTheChinExactly) {
  for (glm::vec2 chin : {glm::vec2(-5.0f, 8.0f), glm::vec2(-1.0f, 10.0f), glm::vec2(-8.0f, 2.0f)}) {
    for (double drop : {0.1, 1.0, 3.0}) {
      const double phi = jaw_open_angle(chin, drop);
      EXPECT_GT(phi, 0.0);
      const double y = chin.x * std::cos(phi) - chin.y * std::sin(phi);  // eq. 3, row 2
      const double r = std::hypot(chin.x, chin.y);
      EXPECT_NEAR(y, std::max<double>(chin.x - drop, -r), 1e-4);  // beyond reach: the circle's lowest point
    }
  }
  EXPECT_EQ(jaw_open_angle({-5.0f, 8.0f}, 0.0), 0.0);
  EXPECT_EQ(jaw_open_angle({-5.0f, 8.0f}, -1.0), 0.0);
  EXPECT_TRUE(std::isfinite(jaw_open_angle({-5.0f, 8.0f}, 1e9)));  // clamps
}

void check_opening(const std::string& name, const Face& face, bool expect_walk) {
  Rig rig;
  ASSERT_TRUE(build_rig(face, RigOptions{}, &rig).ok()) << name;
  const JawDetection& j = rig.jaw;
  std::printf("%s: chin sector %zu vertices, lower lip %zu, inner contour %zu (%s)\n", name.c_str(), j.chin.size(),
              j.lower_lip.size(), j.inner_lower_lip.size(),
              j.contour_source == ContourSource::kBoundaryWalk ? "boundary walk" : "mouth line");
  EXPECT_EQ(j.contour_source == ContourSource::kBoundaryWalk, expect_walk) << name;
  if (expect_walk) {
    EXPECT_GT(j.inner_lower_lip.size(), 4u);
    // The walked contour is the lower lip's: none of it above the mouth line.
    for (std::uint32_t v : j.inner_lower_lip) EXPECT_NE(rig.regions.label[v], Region::kUpperLip) << v;
  }
  RigFrame frame = make_frame(rig);
  FapValues values;
  values.set(3, 400);  // open_jaw, MNS
  animate(rig, values, &frame);
  auto moved = [&](FpId id) {
    const int d = fp_dense_index(id);
    const int m = rig.fp_mesh[d], v = rig.fp_vertex[d];
    return glm::dvec3(frame.positions[m][v]) - glm::dvec3(rig.neutral[m][v]);
  };
  const double drop = 400 * rig.fapu.mns();
  EXPECT_NEAR(-moved({2, 1}).y, drop, 0.1 * drop) << name;
  for (FpId id : {FpId{2, 3}, FpId{2, 10}, FpId{8, 2}})
    if (face.has_fp(id)) {
      EXPECT_LT(moved(id).y, -0.5 * drop) << name << " " << to_string(id);
    }
  const bool lips_share_a_vertex = rig.fp_vertex[fp_dense_index({2, 2})] == rig.fp_vertex[fp_dense_index({2, 3})];
  if (lips_share_a_vertex) std::printf("%s: 2.2 and 2.3 are one vertex (closed mouth): 2.2 moves with the jaw\n", name.c_str());
  for (FpId id : {FpId{2, 2}, FpId{8, 1}, FpId{9, 3}, FpId{3, 1}, FpId{3, 2}, FpId{4, 1}})
    if (!(id == FpId{2, 2} && lips_share_a_vertex))
    if (face.has_fp(id)) {
      EXPECT_LT(glm::length(moved(id)), 1e-3 * drop) << name << " " << to_string(id);
    }
  // The lower teeth and the tongue follow the jaw.
  for (MeshRole role : {MeshRole::kTeethLower, MeshRole::kTongue}) {
    const int m = face.find_mesh(role);
    if (m < 0) continue;
    EXPECT_LT(frame.positions[m][0].y, rig.neutral[m][0].y) << name << " " << to_string(role);
  }
}

TEST(Jaw, OpeningMovesChinAndLowerLipOnly) {
  // Every sample face walks the paper's contour: cgal-head's closed mouth is
  // cut open when it is loaded (fba/face/mouth_cut.h).
  const auto faces = test::rig_test_faces();
  ASSERT_EQ(faces.size(), test::kNumSampleFaces);
  for (const auto& [name, face] : faces) check_opening(name, face, true);
}

TEST(Jaw, ClosedMouthUsesTheMouthLine) {
  FBA_REQUIRE_SHARED();
  Face face;
  ASSERT_TRUE(test::load_mediapipe(&face, /*open=*/false));
  check_opening("mediapipe-closed", face, false);
}

TEST(Jaw, MissingFeaturePointsAreReported) {
  FBA_REQUIRE_SHARED();
  Face face;
  ASSERT_TRUE(test::load_mediapipe(&face));
  face.fps[fp_dense_index({2, 13})].reset();
  face.fps[fp_dense_index({2, 14})].reset();
  Rig rig;
  ASSERT_TRUE(build_rig(face, RigOptions{}, &rig).ok());
  bool noted = false;
  for (const auto& n : rig.notes) noted = noted || n.find("2.14") != std::string::npos;
  EXPECT_TRUE(noted);
  EXPECT_EQ(rig.drives[2].action, FapAction::kNone);
}

}  // namespace
}  // namespace fba
