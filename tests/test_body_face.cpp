// The face on the body: feature points on the sample body's head (geometric
// invariants, hand-checked positions, the stored points equal a fresh
// placement from the shared MakeHuman files), FAPs moving the lips of a posed
// body by what the face rig alone does, and FAPs 48-50 vs the skullbase BAPs
// (no double head rotation). Angles and displacements are measured on the
// skinned vertices, not read back from the rig.
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <glm/gtc/matrix_inverse.hpp>
#include <gtest/gtest.h>

#include "fba/body/body_face_rig.h"
#include "fba/body/body_head.h"
#include "fba/body/hanim.h"
#include "fba/mapping/animate.h"
#include "player/io/body_makehuman.h"
#include "player/playback/playback.h"
#include "tests/support/sample_body.h"
#include "tests/support/shared_data.h"

namespace fba {
namespace {

glm::vec3 fp(const Body& b, int g, int i) {
  const FpId id{static_cast<std::uint8_t>(g), static_cast<std::uint8_t>(i)};
  EXPECT_TRUE(b.meshes.has_fp(id)) << g << "." << i;
  return b.meshes.has_fp(id) ? b.meshes.fp_position(id) : glm::vec3(0.0f);
}

TEST(BodyFace, FeaturePointsOnTheHead) {
  Body body;
  const Status ls = test::load_sample_body(&body);
  ASSERT_TRUE(ls.ok()) << ls.message;
  // Every FP the muscle rig needs is on the body.
  for (const FpId id : required_sample_fps()) EXPECT_TRUE(body.meshes.has_fp(id)) << to_string(id);
  // Mirror pairs: symmetric about x = 0 (the body's midline) within 1 mm, same height within 1 mm.
  const int pairs[][4] = {{3, 5, 3, 6}, {3, 7, 3, 12}, {3, 11, 3, 8}, {3, 1, 3, 2}, {3, 3, 3, 4}, {2, 4, 2, 5},
                          {8, 3, 8, 4}, {4, 1, 4, 2}, {4, 3, 4, 4}, {4, 5, 4, 6}, {9, 1, 9, 2}, {10, 7, 10, 8},
                          {2, 13, 2, 14}, {5, 1, 5, 2}};
  for (const auto& p : pairs) {
    const glm::vec3 l = fp(body, p[0], p[1]), r = fp(body, p[2], p[3]);
    EXPECT_GT(l.x, 0.0f) << p[0] << "." << p[1] << " is on the body's left (+X)";
    EXPECT_NEAR(l.x, -r.x, 1e-3) << p[0] << "." << p[1];
    EXPECT_NEAR(l.y, r.y, 1e-3) << p[0] << "." << p[1];
  }
  // Ordering, top to bottom: hairline, brows, eyes, nose tip, subnasale, upper lip, stomion, lower lip, chin.
  EXPECT_GT(fp(body, 11, 1).y, fp(body, 4, 3).y);
  EXPECT_GT(fp(body, 4, 3).y, fp(body, 3, 1).y);
  EXPECT_GT(fp(body, 3, 1).y, fp(body, 3, 3).y);  // upper lid above the lower
  EXPECT_GT(fp(body, 3, 5).y, fp(body, 9, 3).y);
  EXPECT_GT(fp(body, 9, 3).y, fp(body, 9, 15).y);
  EXPECT_GT(fp(body, 9, 15).y, fp(body, 8, 1).y);
  EXPECT_GT(fp(body, 8, 1).y, fp(body, 2, 2).y);
  EXPECT_GE(fp(body, 2, 2).y, fp(body, 2, 3).y);
  EXPECT_GT(fp(body, 2, 3).y, fp(body, 8, 2).y);
  EXPECT_GT(fp(body, 8, 2).y, fp(body, 2, 1).y);
  EXPECT_GT(fp(body, 3, 7).x, fp(body, 3, 11).x);  // outer corner outside the inner one
  // Hand-checked on the head (fbaplayer body --head, the midline profile and
  // samples/bodies/makehuman-fp.png): the lip seam at y = 1.4845 m (the outer
  // profile's dip between the lip bulges at 1.4926 and 1.480), the pupils on the
  // eyeballs' front (centres y 1.5528, z 0.1245, radius 1.5 cm), the nose tip
  // the front-most point at 1.515.
  EXPECT_NEAR(fp(body, 2, 2).y, 1.4845, 0.002);
  EXPECT_NEAR(fp(body, 3, 5).y, 1.5528, 0.004);
  EXPECT_NEAR(fp(body, 3, 5).z, 0.1245 + 0.015, 0.002);
  EXPECT_NEAR(fp(body, 9, 3).y, 1.515, 0.003);
  // Mouth wider than the nose, narrower than the eyes' outer corners.
  const float mouth = fp(body, 2, 4).x - fp(body, 2, 5).x;
  EXPECT_GT(mouth, fp(body, 9, 1).x - fp(body, 9, 2).x);
  EXPECT_LT(mouth, fp(body, 3, 7).x - fp(body, 3, 12).x);
  // The lips are cut apart: 2.2 and 2.3 on different vertices.
  ASSERT_TRUE(body.meshes.fps[static_cast<std::size_t>(fp_dense_index({2, 2}))]);
  EXPECT_NE(body.meshes.fps[static_cast<std::size_t>(fp_dense_index({2, 2}))]->vertex,
            body.meshes.fps[static_cast<std::size_t>(fp_dense_index({2, 3}))]->vertex);
}

TEST(BodyFace, SampleEqualsAFreshPlacement) {
  FBA_REQUIRE_SHARED();
  Body fresh;
  std::vector<std::string> notes;
  ASSERT_TRUE(player::import_makehuman((test::shared_dir() / "data/bodies/makehuman").string(), &fresh, &notes).ok());
  PlacementReport report;
  ASSERT_TRUE(place_body_fps(&fresh, &report).ok());
  Body sample;
  const Status ls = test::load_sample_body(&sample);
  ASSERT_TRUE(ls.ok()) << ls.message;
  ASSERT_EQ(fresh.meshes.meshes[0].positions.size(), sample.meshes.meshes[0].positions.size());
  ASSERT_EQ(fresh.meshes.meshes[0].triangles.size(), sample.meshes.meshes[0].triangles.size());
  int n = 0;
  for (int d = 0; d < kNumFeaturePoints; ++d) {
    const auto& a = fresh.meshes.fps[static_cast<std::size_t>(d)];
    const auto& b = sample.meshes.fps[static_cast<std::size_t>(d)];
    ASSERT_EQ(a.has_value(), b.has_value()) << to_string(fp_from_dense_index(d));
    if (!a) continue;
    ++n;
    EXPECT_EQ(a->mesh, b->mesh) << to_string(fp_from_dense_index(d));
    EXPECT_EQ(a->vertex, b->vertex) << to_string(fp_from_dense_index(d));
    EXPECT_LT(glm::length(a->position - b->position), 1e-6f) << to_string(fp_from_dense_index(d));
  }
  EXPECT_GE(n, 60);
}

// The skinned position of FP `id`'s body vertex.
glm::vec3 skinned_fp(const BodyFaceRig& rig, const BodyFaceFrame& f, FpId id) {
  const auto& p = rig.body().meshes.fps[static_cast<std::size_t>(fp_dense_index(id))];
  return f.positions[static_cast<std::size_t>(p->mesh)][static_cast<std::size_t>(p->vertex)];
}

TEST(BodyFace, FapsMoveTheLipsOfAPosedBody) {
  Body body;
  const Status ls = test::load_sample_body(&body);
  ASSERT_TRUE(ls.ok()) << ls.message;
  BodyFaceRig rig;
  const Status s = rig.init(body, BapConvention::kVisage, bap_units(BapDialect::kMpeg4, "3.2"));
  ASSERT_TRUE(s.ok()) << s.message;
  BapValues baps{};
  baps[180] = 30, baps[182] = -20;  // root moved 3 cm left, 2 cm back
  const auto bend = [&](const char* joint, int k, std::int32_t v) {
    const JointBaps jb = joint_rotation_baps(find_hanim_joint(joint), BapConvention::kVisage);
    ASSERT_GT(jb.count, k) << joint;
    baps[static_cast<std::size_t>(jb.baps[static_cast<std::size_t>(k)] - 1)] = v;
  };
  bend("vt6", 0, 15000);
  bend("l_shoulder", 0, 40000);
  bend("skullbase", 0, 20000);  // the BAPs turn the head too
  FapValues neutral, talk;
  talk.set(3, 400);   // open_jaw (MNS counts)
  talk.set(6, 300);   // stretch_l_cornerlip (MW counts)
  talk.set(12, 200);  // raise_l_cornerlip
  BodyFaceFrame a = rig.make_frame(), b = rig.make_frame();
  rig.animate(neutral, baps, &a);
  rig.animate(talk, baps, &b);
  // In the skullbase's frame, each lip point moves as the face rig alone moves it.
  const glm::mat4 to_head = glm::inverse(a.skinning[static_cast<std::size_t>(rig.skullbase())]);
  const glm::mat4 to_head_b = glm::inverse(b.skinning[static_cast<std::size_t>(rig.skullbase())]);
  for (int c = 0; c < 4; ++c) ASSERT_LT(glm::length(to_head[c] - to_head_b[c]), 1e-6f) << "the FAPs change no skullbase pose here";
  RigFrame face = make_frame(rig.face_rig());
  animate(rig.face_rig(), talk, &face);
  for (const FpId id : {FpId{2, 3}, FpId{2, 4}, FpId{8, 2}, FpId{8, 3}, FpId{2, 1}}) {
    const glm::vec3 pa = glm::vec3(to_head * glm::vec4(skinned_fp(rig, a, id), 1.0f));
    const glm::vec3 pb = glm::vec3(to_head * glm::vec4(skinned_fp(rig, b, id), 1.0f));
    const auto& hf = rig.head().face.fps[static_cast<std::size_t>(fp_dense_index(id))];
    ASSERT_TRUE(hf && hf->mesh >= 0) << to_string(id);
    const glm::vec3 want = face.positions[static_cast<std::size_t>(hf->mesh)][static_cast<std::size_t>(hf->vertex)] -
                           rig.face_rig().neutral[static_cast<std::size_t>(hf->mesh)][static_cast<std::size_t>(hf->vertex)];
    EXPECT_GT(glm::length(pb - pa), 2e-3f) << to_string(id) << " moves by a few mm";
    EXPECT_LT(glm::length((pb - pa) - want), 2e-4f) << to_string(id) << ": body " << (pb - pa).x << " " << (pb - pa).y << " "
                                                   << (pb - pa).z << " vs face " << want.x << " " << want.y << " " << want.z;
  }
  // The body is posed: the nose tip left its neutral place by more than the root translation alone.
  EXPECT_GT(glm::length(skinned_fp(rig, a, {9, 3}) - body.meshes.fp_position({9, 3})), 0.03f);
  // Neck vertices under both the body's neck joints and the face's jaw can have
  // 5 influences; the smallest is dropped (ratchet: today's figures).
  EXPECT_LE(rig.truncated_vertices(), 84u);
  EXPECT_LE(rig.max_dropped_weight(), 0.06f) << rig.max_dropped_weight();
}

// Yaw of the nose tip about skullbase's vertical axis (radians), from the skinned vertex.
double nose_yaw(const BodyFaceRig& rig, const BodyFaceFrame& f) {
  const glm::vec3 c = rig.body().joints[static_cast<std::size_t>(rig.skullbase())].centre;
  const glm::vec3 n0 = rig.body().meshes.fp_position({9, 3}) - c, n1 = skinned_fp(rig, f, {9, 3}) - c;
  return std::atan2(n1.x, n1.z) - std::atan2(n0.x, n0.z);
}

TEST(BodyFace, HeadRotationDoesNotDoubleUp) {
  Body body;
  const Status ls = test::load_sample_body(&body);
  ASSERT_TRUE(ls.ok()) << ls.message;
  BodyFaceRig rig;
  ASSERT_TRUE(rig.init(body, BapConvention::kVisage, bap_units(BapDialect::kMpeg4, "3.2")).ok());
  constexpr std::int32_t kAngle = 20000;  // 0.2 rad in both FAP (AU = 1e-5 rad) and BAP units
  FapValues yaw;
  yaw.set(49, kAngle);  // head_yaw
  const JointBaps jb = joint_rotation_baps(find_hanim_joint("skullbase"), BapConvention::kVisage);
  int torsion = -1;  // the skullbase BAP about +-Y
  for (int i = 0; i < jb.count; ++i)
    if (std::abs(bap_dof(jb.baps[static_cast<std::size_t>(i)], BapConvention::kVisage).axis.y) > 0.9f) torsion = jb.baps[static_cast<std::size_t>(i)];
  ASSERT_GT(torsion, 0);
  BapValues none{}, turned{};
  turned[static_cast<std::size_t>(torsion - 1)] = kAngle;
  BodyFaceFrame f = rig.make_frame();
  // FAPs alone turn the head on the body (about skullbase) by the FAP's angle.
  rig.animate(yaw, none, &f);
  EXPECT_TRUE(f.head_from_faps);
  EXPECT_NEAR(std::abs(nose_yaw(rig, f)), 0.2, 0.01);
  // BAPs alone: the same.
  rig.animate(FapValues{}, turned, &f);
  EXPECT_NEAR(std::abs(nose_yaw(rig, f)), 0.2, 0.01);
  // Both: the BAPs win, the head turns once (0.2 rad, not 0.4).
  rig.animate(yaw, turned, &f);
  EXPECT_FALSE(f.head_from_faps);
  EXPECT_NEAR(std::abs(nose_yaw(rig, f)), 0.2, 0.01);
  // A neck BAP also hands the head to the BAPs.
  BapValues neck{};
  neck[static_cast<std::size_t>(joint_rotation_baps(find_hanim_joint("vc4"), BapConvention::kVisage).baps[0] - 1)] = 100;
  EXPECT_TRUE(baps_turn_head(neck, BapConvention::kVisage));
  EXPECT_FALSE(baps_turn_head(none, BapConvention::kVisage));
  // The face rig's own head joint never moves the head vertices on a body:
  // with FAP yaw and no BAPs the lips stay where the skull carries them.
  rig.animate(yaw, none, &f);
  const glm::mat4 to_head = glm::inverse(f.skinning[static_cast<std::size_t>(rig.skullbase())]);
  const glm::vec3 tip = glm::vec3(to_head * glm::vec4(skinned_fp(rig, f, {9, 3}), 1.0f));
  EXPECT_LT(glm::length(tip - body.meshes.fp_position({9, 3})), 1e-4f);
}

// The face rig is evaluated once per frame on the body (morph, then the face
// rig's own skin of it for the fold limiter): it gives bit for bit what the
// reference way gives, fba::animate (evaluate with the joints, fold limiting)
// and then a second evaluate of the limited weights with every joint at rest.
// Frames the limiter scales back take the second-morph branch: some must.
TEST(BodyFace, OneEvaluationPerFrameEqualsTheTwoEvaluationReference) {
  FBA_REQUIRE_SHARED();
  Body body;
  const Status ls = test::load_sample_body(&body);
  ASSERT_TRUE(ls.ok()) << ls.message;
  BodyFaceRig rig;
  ASSERT_TRUE(rig.init(body, BapConvention::kVisage, bap_units(BapDialect::kMpeg4, "3.2")).ok());
  const Rig& face = rig.face_rig();
  BodyFaceFrame f = rig.make_frame();
  RigFrame ref = make_frame(face);
  Pose at_rest = make_pose(face);
  MeshPositions ref_morph = make_positions(face);
  int frames = 0, limited = 0;
  const std::string streams = (test::shared_dir() / "conformance/fba/streams").string();
  for (const std::string& stream : {streams + "/angry_0.fba", streams + "/thinking_0.fba", streams + "/yes_0.fba",
                                    streams + "/partial_0.fba", test::source_dir().string() + "/samples/streams/joy.fap",
                                    test::source_dir().string() + "/samples/streams/7_basic_emotion.fap"}) {
    player::Playback pb;
    const Status os = pb.open(stream);
    ASSERT_TRUE(os.ok()) << os.message;
    FapValues fv;
    std::int64_t n = 0;
    while (pb.next(&fv, &n)) {
      rig.animate(fv, pb.bap_values(), &f);
      animate(face, fv, &ref);
      at_rest.weights = ref.pose.weights;
      evaluate(face, at_rest, &ref_morph);
      ASSERT_EQ(f.face.pose.weights, ref.pose.weights) << stream << " frame " << n;
      ASSERT_EQ(f.face.positions, ref.positions) << stream << " frame " << n;
      ASSERT_EQ(f.head_morphed, ref_morph) << stream << " frame " << n;
      ++frames;
      limited += ref.fold.fields_limited > 0;
    }
  }
  std::printf("%d frames, %d with fold-limited weights\n", frames, limited);
  EXPECT_GT(frames, 500);
  EXPECT_GT(limited, 0) << "no frame exercised the second morph";
}

}  // namespace
}  // namespace fba
