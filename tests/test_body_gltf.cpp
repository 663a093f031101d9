// Body glTF: the sample body round-trips through write/read; perfumist's
// skeleton animation exported and read back gives the posed joint rotations
// within 1e-6 rad; the face on the body (angry_0: FAPs and BAPs) exported with
// its morph targets and face joints reads back as the same body and joint
// rotations; the Khronos validator finds no issue in any of the files.
#include <unistd.h>

#include <sys/wait.h>

#include <cstdlib>
#include <fstream>
#include <iterator>
#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "fba/body/body_face_rig.h"
#include "fba/body/body_rig.h"
#include "player/gltf/body_face_export.h"
#include "player/io/body_gltf.h"
#include "player/playback/playback.h"
#include "tests/support/sample_body.h"
#include "tests/support/shared_data.h"

namespace fba {
namespace {

namespace fs = std::filesystem;

double angle_between(const glm::quat& x, const glm::quat& y) {
  const glm::dquat d = glm::inverse(glm::normalize(glm::dquat(x))) * glm::normalize(glm::dquat(y));
  return 2.0 * std::atan2(glm::length(glm::dvec3(d.x, d.y, d.z)), std::abs(d.w));
}

TEST(BodyGltf, RoundTripAndAnimation) {
  FBA_REQUIRE_SHARED();
  const fs::path dir = fs::temp_directory_path() / ("fba_test_body_gltf_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  test::SampleBodyPlay<BodyRig> play;
  const Status ps = test::open_sample_body_play((test::shared_dir() / "conformance/fba/streams/perfumist_basicMotion.FBA").string(),
                                                BapConvention::kVisage, {}, &play);
  ASSERT_TRUE(ps.ok()) << ps.message;
  auto& [body, rig, pb] = play;
  std::vector<std::string> w;
  // Static round trip.
  const std::string still = (dir / "still.glb").string();
  ASSERT_TRUE(player::write_gltf_body(body, still).ok());
  Body back;
  ASSERT_TRUE(player::read_gltf_body(still, &back, &w).ok());
  ASSERT_EQ(back.joints.size(), body.joints.size());
  for (std::size_t j = 0; j < body.joints.size(); ++j) {
    EXPECT_EQ(back.joints[j].name, body.joints[j].name);
    EXPECT_EQ(back.joints[j].parent, body.joints[j].parent);
    EXPECT_LT(glm::length(back.joints[j].centre - body.joints[j].centre), 1e-6f);
  }
  ASSERT_EQ(back.meshes.meshes.size(), body.meshes.meshes.size());
  for (std::size_t m = 0; m < body.meshes.meshes.size(); ++m) {
    EXPECT_EQ(back.meshes.meshes[m].role, body.meshes.meshes[m].role);
    EXPECT_EQ(back.meshes.meshes[m].positions, body.meshes.meshes[m].positions);
    EXPECT_EQ(back.skin[m].joints, body.skin[m].joints);
  }
  EXPECT_EQ(back.bone_map.size(), body.bone_map.size());

  // Animation round trip.
  player::BodyAnimation anim;
  anim.frame_rate = pb.frame_rate();
  BodyPose pose;
  FapValues fv;
  std::int64_t n = 0;
  while (pb.next(&fv, &n)) {
    rig.pose(pb.bap_values(), &pose);
    anim.local.push_back(pose.local);
    anim.root.emplace_back(pose.world[0][3]);
  }
  const std::string moving = (dir / "moving.glb").string();
  ASSERT_TRUE(player::write_gltf_body(body, moving, &anim).ok());
  player::BodyAnimation read;
  const Status rs = player::read_gltf_body_animation(moving, body, &read);
  ASSERT_TRUE(rs.ok()) << rs.message;
  ASSERT_EQ(read.local.size(), anim.local.size());
  EXPECT_NEAR(read.frame_rate, 30.0, 1e-3);
  double worst = 0.0, largest = 0.0;
  for (std::size_t f = 0; f < anim.local.size(); ++f) {
    for (std::size_t j = 0; j < body.joints.size(); ++j) {
      worst = std::max(worst, angle_between(anim.local[f][j], read.local[f][j]));
      largest = std::max(largest, angle_between(anim.local[f][j], glm::quat(1, 0, 0, 0)));
    }
    EXPECT_LT(glm::length(read.root[f] - anim.root[f]), 1e-6f);
  }
  EXPECT_LT(worst, 1e-6) << "rad";
  EXPECT_GT(largest, 0.4) << "perfumist turns some joint by more than 0.4 rad";

  // The Khronos validator (installed by scripts/test.sh: npm ci --prefix tests/gltf_validator).
  const fs::path script = test::source_dir() / "tests/gltf_validator/validate.js";
  const std::string log = (dir / "validator.log").string();
  const int rc = std::system(("node '" + script.string() + "' '" + still + "' '" + moving + "' > '" + log + "' 2>&1").c_str());
  std::ifstream in(log);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(WIFEXITED(rc) ? WEXITSTATUS(rc) : -1, 0) << text;
  EXPECT_NE(text.find("moving.glb: 0 errors, 0 warnings"), std::string::npos) << text;
  fs::remove_all(dir);
}

TEST(BodyGltf, FaceOnTheBodyRoundTrip) {
  FBA_REQUIRE_SHARED();
  const fs::path dir = fs::temp_directory_path() / ("fba_test_body_gltf_face_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  test::SampleBodyPlay<BodyFaceRig> play;
  const Status ps = test::open_sample_body_play((test::shared_dir() / "conformance/fba/streams/angry_0.fba").string(),
                                                BapConvention::kVisage, bap_units(BapDialect::kMpeg4, "3.2"), &play);
  ASSERT_TRUE(ps.ok()) << ps.message;
  auto& [body, rig, pb] = play;
  std::vector<std::string> w;
  player::BodyAnimation anim;
  anim.frame_rate = pb.frame_rate();
  player::ExportAnimation keys;
  BodyFaceFrame frame = rig.make_frame();
  FapValues fv;
  std::int64_t n = 0;
  while (pb.next(&fv, &n)) {
    rig.animate(fv, pb.bap_values(), &frame);
    anim.local.push_back(frame.body.local);
    anim.root.emplace_back(frame.body.world[0][3]);
    keys.poses.push_back(frame.face.pose);
  }
  player::BodyFaceGltf face;
  ASSERT_TRUE(player::body_face_gltf(rig, keys, &face).ok());
  std::size_t targets = 0;
  for (const auto& t : face.targets) targets += t.size();
  EXPECT_GT(targets, 50u) << "the face rig's fields as morph targets";
  ASSERT_EQ(face.joints.size(), 3u);
  const std::string path = (dir / "face.glb").string();
  ASSERT_TRUE(player::write_gltf_body(body, path, &anim, &face).ok());
  // The body reads back (face joints skipped, their weights folded into skullbase / the eyeballs).
  Body back;
  const Status s = player::read_gltf_body(path, &back, &w);
  ASSERT_TRUE(s.ok()) << s.message;
  ASSERT_EQ(back.joints.size(), body.joints.size());
  for (std::size_t m = 0; m < body.meshes.meshes.size(); ++m) EXPECT_EQ(back.meshes.meshes[m].positions, body.meshes.meshes[m].positions);
  for (int d = 0; d < kNumFeaturePoints; ++d) EXPECT_EQ(back.meshes.fps[static_cast<std::size_t>(d)].has_value(), body.meshes.fps[static_cast<std::size_t>(d)].has_value());
  // Joint rotations (skullbase with the FAP head rotation) read back within 1e-6 rad.
  player::BodyAnimation read;
  const Status rs = player::read_gltf_body_animation(path, body, &read);
  ASSERT_TRUE(rs.ok()) << rs.message;
  ASSERT_EQ(read.local.size(), anim.local.size());
  double worst = 0.0, head = 0.0;
  const std::size_t skull = static_cast<std::size_t>(body.find_joint("skullbase"));
  for (std::size_t f = 0; f < anim.local.size(); ++f) {
    for (std::size_t j = 0; j < body.joints.size(); ++j) worst = std::max(worst, angle_between(anim.local[f][j], read.local[f][j]));
    head = std::max(head, angle_between(read.local[f][skull], glm::quat(1, 0, 0, 0)));
  }
  EXPECT_LT(worst, 1e-6) << "rad";
  EXPECT_GT(head, 0.3) << "angry_0 turns the head (FAPs 48-50) by more than 0.3 rad on skullbase";
  const fs::path script = test::source_dir() / "tests/gltf_validator/validate.js";
  const std::string log = (dir / "validator.log").string();
  const int rc = std::system(("node '" + script.string() + "' '" + path + "' > '" + log + "' 2>&1").c_str());
  std::ifstream in(log);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(WIFEXITED(rc) ? WEXITSTATUS(rc) : -1, 0) << text;
  EXPECT_NE(text.find("face.glb: 0 errors, 0 warnings"), std::string::npos) << text;
  fs::remove_all(dir);
}

}  // namespace
}  // namespace fba
