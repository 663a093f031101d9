// Every real stream with a body part in shared/conformance/fba plays on the
// sample body: every output frame's skinned vertices are finite and within a
// bound of the neutral body, and the skin weights sum to 1; perfumist's first
// frame is the neutral posture and its arm BAPs do move the hands.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "fba/body/body_rig.h"
#include "player/playback/playback.h"
#include "tests/support/sample_body.h"
#include "tests/support/shared_data.h"

namespace fba {
namespace {

namespace fs = std::filesystem;

TEST(BodyStreams, EveryBodyStreamPlaysOnTheSampleBody) {
  FBA_REQUIRE_SHARED();
  Body body;
  const Status ls = test::load_sample_body(&body);
  ASSERT_TRUE(ls.ok()) << ls.message;
  for (const auto& sw : body.skin)
    for (const auto& wt : sw.weights) ASSERT_NEAR(wt.x + wt.y + wt.z + wt.w, 1.0f, 1e-5f);
  // Bound: the neutral body's box grown by 0.5 m (an arm's reach beyond the
  // neutral pose; root translations of these streams are a few cm).
  glm::vec3 lo(1e9f), hi(-1e9f);
  for (const auto& m : body.meshes.meshes)
    for (const auto& p : m.positions) lo = glm::min(lo, p), hi = glm::max(hi, p);
  lo -= glm::vec3(0.5f);
  hi += glm::vec3(0.5f);

  std::vector<fs::path> streams;
  for (const auto& e : fs::directory_iterator(test::shared_dir() / "conformance/fba/streams")) streams.push_back(e.path());
  std::sort(streams.begin(), streams.end());
  int with_body = 0;
  for (const BapConvention c : {BapConvention::kVisage, BapConvention::kGreta, BapConvention::kVreng}) {
    BodyRig rig;
    ASSERT_TRUE(rig.init(body, c, bap_units(BapDialect::kMpeg4, "3.2")).ok());
    BodyPose pose;
    BodyPositions pos;
    for (const auto& path : streams) {
      player::Playback pb;
      ASSERT_TRUE(pb.open(path.string()).ok()) << path;
      FapValues fv;
      std::int64_t n = 0, frames = 0, body_frames = 0;
      double max_hand_move = 0.0;
      const int wrist = body.find_joint("l_wrist");
      const glm::vec3 wrist0 = body.joints[static_cast<std::size_t>(wrist)].centre;
      while (pb.next(&fv, &n)) {
        ++frames;
        if (!pb.has_bap()) continue;
        ++body_frames;
        rig.pose(pb.bap_values(), &pose);
        rig.skin(pose, &pos);
        for (std::size_t m = 0; m < pos.size(); ++m)
          for (const auto& p : pos[m]) {
            ASSERT_TRUE(std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z)) << path << " frame " << n;
            ASSERT_TRUE(p.x >= lo.x && p.y >= lo.y && p.z >= lo.z && p.x <= hi.x && p.y <= hi.y && p.z <= hi.z)
                << path << " frame " << n << " (" << to_string(c) << "): vertex at " << p.x << " " << p.y << " " << p.z;
          }
        max_hand_move = std::max(max_hand_move, static_cast<double>(glm::length(glm::vec3(pose.world[static_cast<std::size_t>(wrist)][3]) - wrist0)));
        if (n == 0 && path.stem() == "perfumist_basicMotion") {
          for (std::size_t m = 0; m < pos.size(); ++m)
            for (std::size_t v = 0; v < pos[m].size(); ++v) {
              ASSERT_LT(glm::length(pos[m][v] - body.meshes.meshes[m].positions[v]), 1e-6f) << "frame 0 is all zero";
            }
        }
      }
      ASSERT_TRUE(pb.status().ok()) << pb.status().message;
      if (body_frames == 0) continue;
      if (c == BapConvention::kVisage) ++with_body;
      EXPECT_EQ(body_frames, frames) << path;
      // perfumist's left arm BAPs (32, 34, 36, 38: at most 9 degrees) move the left wrist by over 1 cm (1.5 cm measured).
      if (path.stem() == "perfumist_basicMotion" && c != BapConvention::kVreng) {
        EXPECT_GT(max_hand_move, 0.01) << to_string(c);
      }
    }
  }
  EXPECT_EQ(with_body, 5);  // angry_0, partial_0, thinking_0, yes_0, perfumist_basicMotion
}

}  // namespace
}  // namespace fba
