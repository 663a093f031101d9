// Inner meshes stay inside the skin (tests/support/interior_check.h): the checker itself
// on a synthetic head, then every default expression and viseme on every
// sample face (found by looking at Song's visemes oh and ou, where the mouth bag
// and the upper teeth showed through the cheeks; the real streams are checked
// in test_real_streams.cpp).
#include "tests/support/interior_check.h"

#include <cstdio>

#include <gtest/gtest.h>

#include "fba/mapping/build_rig.h"
#include "fba/mapping/animate.h"
#include "fba/eval/fap_fidelity.h"
#include "fba/rig/fold_limiter.h"
#include "fba/standard/high_level_faps.h"
#include "tests/support/eval_faces.h"

namespace fba {
namespace {

// A rig with a skin box [-1,1]^3 (outward, counter-clockwise) and a small
// inner box of `inner` half-size at `centre`; fields and joints at rest.
Rig box_rig(float inner, glm::vec3 centre) {
  auto box = [](float h, glm::vec3 c, std::vector<glm::vec3>* p, std::vector<glm::uvec3>* t) {
    for (int i = 0; i < 8; ++i) p->push_back(c + h * glm::vec3(i & 1 ? 1 : -1, i & 2 ? 1 : -1, i & 4 ? 1 : -1));
    // Faces as quads (outward order), split in two triangles.
    const int q[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
    for (const auto& f : q) {
      t->push_back(glm::uvec3(f[0], f[1], f[2]));
      t->push_back(glm::uvec3(f[0], f[2], f[3]));
    }
  };
  Rig rig;
  rig.skin_mesh = 0;
  rig.neutral.resize(2);
  rig.triangles.resize(2);
  box(1.0f, glm::vec3(0.0f), &rig.neutral[0], &rig.triangles[0]);
  box(inner, centre, &rig.neutral[1], &rig.triangles[1]);
  rig.joints[kJointHead] = Joint{"head", -1, glm::vec3(0.0f)};
  rig.joints[kJointJaw] = Joint{"jaw", kJointHead, glm::vec3(0.0f)};
  return rig;
}

TEST(InteriorCheck, InnerBoxIsInsideAndAPokeIsFound) {
  const Rig rig = box_rig(0.5f, glm::vec3(0.0f));
  InteriorChecker checker(Face{}, rig, 1e-3);
  Pose pose = make_pose(rig);
  MeshPositions pos = rig.neutral;
  InteriorReport r = checker.check(pose, pos);
  EXPECT_EQ(r.checked, 8);
  EXPECT_EQ(r.outside, 0);
  // Push one inner vertex through the front (+Z): seen over the skin. One
  // pushed out through the back is still behind the front skin: not seen.
  pos[1][7].z = 1.25f;  // (+0.5, +0.5, +0.5) -> z 1.25: 0.25 in front of the skin
  pos[1][0].z = -1.5f;
  r = checker.check(pose, pos);
  EXPECT_EQ(r.outside, 1);
  EXPECT_EQ(r.outside_per_mesh[1], 1);
  EXPECT_NEAR(r.max_depth, 0.25, 1e-6);
  EXPECT_EQ(r.worst_vertex, 7);
  // Moving the skin instead: its front face pushed behind the inner box.
  pos = rig.neutral;
  for (glm::vec3& p : pos[0])
    if (p.z > 0.0f) p.z = 0.25f;
  r = checker.check(pose, pos);
  EXPECT_EQ(r.outside, 4);  // the inner box's front corners (z 0.5)
  EXPECT_NEAR(r.max_depth, 0.25, 1e-6);
}

TEST(InteriorCheck, HeadRotationIsNotAPoke) {
  const Rig rig = box_rig(0.9f, glm::vec3(0.0f));
  InteriorChecker checker(Face{}, rig, 1e-3);
  Pose pose = make_pose(rig);
  // The whole head turned by 40 degrees about Y: the skin's Z line in the world
  // would cross the corners differently, the head frame does not.
  pose.joints[kJointHead].rotation = glm::angleAxis(0.7f, glm::vec3(0, 1, 0));
  MeshPositions pos = rig.neutral;
  const glm::mat4 m = joint_matrices(rig, pose)[kJointHead];
  for (auto& mesh : pos)
    for (glm::vec3& p : mesh) p = glm::vec3(m * glm::vec4(p, 1.0f));
  const InteriorReport& r = checker.check(pose, pos);
  EXPECT_EQ(r.checked, 8);
  EXPECT_EQ(r.outside, 0);
}

TEST(InteriorCheck, SeenThroughTheMouthIsNotAPoke) {
  // A skin box whose front face (z = 1) is a ring around a square mouth opening
  // |x|, |y| < 0.5, and a small inner box behind the ring's lower band.
  Rig rig = box_rig(0.1f, glm::vec3(0.0f, -0.75f, 0.0f));
  std::vector<glm::vec3>& skin = rig.neutral[0];
  std::vector<glm::uvec3>& tris = rig.triangles[0];
  tris.erase(tris.begin() + 2, tris.begin() + 4);  // the front quad {4, 5, 7, 6}
  for (glm::vec2 q : {glm::vec2(-0.5f, -0.5f), glm::vec2(0.5f, -0.5f), glm::vec2(0.5f, 0.5f), glm::vec2(-0.5f, 0.5f)})
    skin.push_back(glm::vec3(q, 1.0f));  // 8..11, counter-clockwise seen from +Z
  const std::uint32_t outer[4] = {4, 5, 7, 6}, inner[4] = {8, 9, 10, 11};
  for (int k = 0; k < 4; ++k) {
    const int k1 = (k + 1) % 4;
    tris.push_back(glm::uvec3(outer[k], outer[k1], inner[k1]));
    tris.push_back(glm::uvec3(outer[k], inner[k1], inner[k]));
  }
  Mesh mesh;
  mesh.positions = skin;
  mesh.triangles = tris;
  ASSERT_TRUE(build_topology(mesh, &rig.skin_topology));
  for (size_t l = 0; l < rig.skin_topology.boundary_loops.size(); ++l)
    if (rig.skin_topology.boundary_loops[l].vertices.size() == 4) rig.regions.mouth_loop = static_cast<int>(l);
  ASSERT_GE(rig.regions.mouth_loop, 0);
  InteriorChecker checker(Face{}, rig, 1e-3);
  const Pose pose = make_pose(rig);
  MeshPositions pos = rig.neutral;
  EXPECT_EQ(checker.check(pose, pos).checked, 8);
  // Moved up behind the opening: seen through the mouth, as meant.
  for (glm::vec3& p : pos[1]) p.y += 0.75f;
  EXPECT_EQ(checker.check(pose, pos).outside, 0);
  // Moved out in front of the ring (z 1.1..1.3): every vertex shows over the skin.
  pos = rig.neutral;
  for (glm::vec3& p : pos[1]) p.z += 1.2f;
  const InteriorReport& r = checker.check(pose, pos);
  EXPECT_EQ(r.outside, 8);
  EXPECT_NEAR(r.max_depth, 0.3, 1e-6);
}

TEST(InteriorCheck, OnOrOutsideTheSkinIsNotChecked) {
  // An inner box wider than the skin in X: its corners' Z lines meet no skin.
  const Rig rig = box_rig(1.5f, glm::vec3(0.0f));
  InteriorChecker checker(Face{}, rig, 1e-3);
  EXPECT_EQ(checker.check(make_pose(rig), rig.neutral).checked, 0);
}

class InteriorFaces : public ::testing::TestWithParam<std::string> {};

// Every default expression (intensity 63) and viseme (blend 63), as the player
// shows them (animate() with the fold limiter): no vertex of the meshes inside
// the mouth (Song: the mouth bag and the teeth) shows through the skin, with a
// tolerance of 1% of MNS0 (MediaPipe and cgal-head have no inner meshes), and
// the lip-bound mouth bag folds no triangle even with the fold limiter off.
TEST_P(InteriorFaces, ExpressionsAndVisemesKeepInnerMeshesInside) {
  FBA_REQUIRE_SAMPLE_FACES();
  Face face;
  ASSERT_TRUE(eval::load_sample_face(FBA_SOURCE_DIR, GetParam(), &face));
  Rig rig;
  ASSERT_TRUE(build_rig(face, RigOptions{}, &rig));
  InteriorChecker checker(face, rig, 0.01 * rig.fapu.mns0);
  RigFrame frame = make_frame(rig), raw = make_frame(rig);
  raw.limit_folds = false;
  bool teeth = false;
  for (const Mesh& m : face.meshes) teeth = teeth || m.role == MeshRole::kTeethUpper || m.role == MeshRole::kTeethLower;
  auto run = [&](const char* label, const FapValues& values) {
    animate(rig, values, &frame);
    const InteriorReport& r = checker.check(frame.pose, frame.positions);
    if (teeth) {
      EXPECT_GT(r.checked, 0) << GetParam() << " " << label;
    }
    // A mouth bag bound to the lips (fba/rig/skin_binding.h) folds nowhere, even
    // without the fold limiter.
    animate(rig, values, &raw);
    for (size_t m = 0; m < rig.skin_bindings.size(); ++m) {
      if (rig.skin_bindings[m].empty() || face.meshes[m].follows != Attachment::kHead) continue;
      EXPECT_EQ(count_flipped_skinned(rig, raw.pose, static_cast<int>(m), raw.positions[m], rig.triangles[m],
                                      fold_min_edge(rig.neutral[m], rig.triangles[m])),
                0)
          << GetParam() << " " << label << ": " << face.meshes[m].name << " folds";
    }
    std::string per_mesh;
    for (size_t m = 0; m < r.outside_per_mesh.size(); ++m)
      if (r.outside_per_mesh[m]) per_mesh += " " + face.meshes[m].name + ":" + std::to_string(r.outside_per_mesh[m]);
    std::printf("%s %-18s %5d checked, %3d outside (worst %.3f MNS0)%s\n", GetParam().c_str(), label, r.checked, r.outside,
                r.max_depth / rig.fapu.mns0, per_mesh.c_str());
    EXPECT_EQ(r.outside, 0) << GetParam() << " " << label << ":" << per_mesh << ", worst "
                            << (r.worst_mesh >= 0 ? face.meshes[r.worst_mesh].name : "") << " vertex " << r.worst_vertex
                            << " " << r.max_depth / rig.fapu.mns0 << " MNS0 out";
  };
  run("neutral", FapValues{});
  for (int e = 1; e < kNumExpressions; ++e) {
    FapValues v;
    v.expression = Expression{e, kMaxBlend, 0, 0, 0, 0};
    add_high_level_faps(default_high_level_table(), &v);
    run(expression_name(e), v);
  }
  for (int s = 1; s < kNumVisemes; ++s) {
    FapValues v;
    v.viseme = Viseme{s, 0, kMaxBlend, 0};
    add_high_level_faps(default_high_level_table(), &v);
    run((std::string("viseme ") + viseme_name(s)).c_str(), v);
  }
}

INSTANTIATE_TEST_SUITE_P(SampleFaces, InteriorFaces, ::testing::ValuesIn(eval::sample_face_names()),
                         eval::face_param_name<::testing::TestParamInfo<std::string>>);

}  // namespace
}  // namespace fba
