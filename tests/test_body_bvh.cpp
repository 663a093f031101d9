// BVH export: perfumist_basicMotion on the sample body written as BVH and read
// back gives the same joint rotations (within 1e-6 rad), offsets and root path.
#include <unistd.h>

#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "fba/body/body_rig.h"
#include "player/io/bvh.h"
#include "player/playback/playback.h"
#include "tests/support/sample_body.h"
#include "tests/support/shared_data.h"

namespace fba {
namespace {

TEST(BodyBvh, RoundTripKeepsJointRotations) {
  FBA_REQUIRE_SHARED();
  test::SampleBodyPlay<BodyRig> play;
  const Status ps = test::open_sample_body_play((test::shared_dir() / "conformance/fba/streams/perfumist_basicMotion.FBA").string(),
                                                BapConvention::kVisage, {}, &play);
  ASSERT_TRUE(ps.ok()) << ps.message;
  auto& [body, rig, pb] = play;
  player::BvhMotion motion = player::bvh_skeleton(body, pb.frame_rate());
  std::vector<std::vector<glm::quat>> truth;
  std::vector<glm::vec3> root;
  BodyPose pose;
  FapValues fv;
  std::int64_t n = 0;
  // Plus one frame with large rotations on every joint (near and at gimbal lock of the ZXY order).
  while (pb.next(&fv, &n)) {
    rig.pose(pb.bap_values(), &pose);
    truth.push_back(pose.local);
    root.emplace_back(pose.world[0][3]);
  }
  ASSERT_EQ(truth.size(), 321u);
  BapValues big{};
  for (int b = 1; b <= 186; ++b) big[static_cast<std::size_t>(b - 1)] = (b % 7 - 3) * 52360;  // -90..+90 degrees
  big[180] = 25;
  rig.pose(big, &pose);
  truth.push_back(pose.local);
  root.emplace_back(pose.world[0][3]);
  for (std::size_t f = 0; f < truth.size(); ++f) {
    std::vector<double> frame;
    player::bvh_frame(truth[f], root[f], &frame);
    motion.frames.push_back(frame);
  }
  const std::string path = (std::filesystem::temp_directory_path() / ("fba_test_body_" + std::to_string(::getpid()) + ".bvh")).string();
  ASSERT_TRUE(player::write_bvh(motion, path).ok());
  player::BvhMotion back;
  const Status rs = player::read_bvh(path, &back);
  ASSERT_TRUE(rs.ok()) << rs.message;
  std::filesystem::remove(path);
  ASSERT_EQ(back.joints.size(), body.joints.size());
  ASSERT_EQ(back.frames.size(), truth.size());
  EXPECT_NEAR(back.frame_time, 1.0 / 30.0, 1e-9);
  std::map<std::string, std::size_t> index;
  for (std::size_t j = 0; j < back.joints.size(); ++j) index[back.joints[j].name] = j;
  double worst = 0.0;
  for (std::size_t j = 0; j < body.joints.size(); ++j) {
    ASSERT_TRUE(index.count(body.joints[j].name)) << body.joints[j].name;
    const std::size_t k = index[body.joints[j].name];
    glm::dvec3 off(body.joints[j].centre);
    if (body.joints[j].parent >= 0) off -= glm::dvec3(body.joints[static_cast<std::size_t>(body.joints[j].parent)].centre);
    EXPECT_LT(glm::length(back.joints[k].offset - off * 100.0), 1e-5) << body.joints[j].name;
    for (std::size_t f = 0; f < truth.size(); ++f) {
      const glm::dquat a = player::bvh_rotation(back, f, k), b = glm::normalize(glm::dquat(truth[f][j]));
      const glm::dquat d = glm::inverse(a) * b;  // the rotation between them
      const double angle = 2.0 * std::atan2(glm::length(glm::dvec3(d.x, d.y, d.z)), std::abs(d.w));
      worst = std::max(worst, angle);
    }
  }
  EXPECT_LT(worst, 1e-6) << "largest rotation difference, rad";
  for (std::size_t f = 0; f < truth.size(); ++f)
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(back.frames[f][static_cast<std::size_t>(c)], root[f][c] * 100.0, 1e-5);
}

}  // namespace
}  // namespace fba
