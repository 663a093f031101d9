// Body exports checked by a real client: Blender's BVH and glTF importers read
// the exported perfumist_basicMotion (.bvh, and .glb with --body) and the bone
// heads, at several frames, are where fba's posed skeleton puts the joints
// (within 0.1 mm).
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "fba/body/body_rig.h"
#include "player/io/body_gltf.h"
#include "player/playback/playback.h"
#include "tests/support/cli_run.h"
#include "tests/support/shared_data.h"

namespace fba {
namespace {

std::string run(const std::string& cmd, int* code) {
  std::string out;
  FILE* p = popen((cmd + " 2>&1").c_str(), "r");
  if (!p) return out;
  char buf[4096];
  size_t n;
  while ((n = fread(buf, 1, sizeof buf, p)) > 0) out.append(buf, n);
  const int st = pclose(p);
  *code = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  return out;
}

class BodyBlender : public ::testing::TestWithParam<const char*> {};

TEST_P(BodyBlender, BlenderReadsTheExportWithTheSameJointPositions) {
  FBA_REQUIRE_SHARED();
  const std::string stream = (test::shared_dir() / "conformance/fba/streams/perfumist_basicMotion.FBA").string();
  const std::string bvh = (std::filesystem::temp_directory_path() / ("fba_test_body_blender_" + std::to_string(::getpid()) + GetParam())).string();
  const auto ex = test::run_fbaplayer("export '" + stream + "' --body '" + (test::source_dir() / "samples/bodies/makehuman.glb").string() +
                                      "' -o '" + bvh + "'");
  ASSERT_EQ(ex.code, 0) << ex.out;
  const std::vector<int> frames = {0, 120, 195, 261};
  int code = -1;
  const std::string out = run("blender -b --factory-startup -noaudio --python '" +
                                  (test::source_dir() / "tests/blender/body_joint_positions.py").string() + "' -- '" + bvh +
                                  "' 0,120,195,261",
                              &code);
  std::filesystem::remove(bvh);
  ASSERT_EQ(code, 0) << out;
  const auto at = out.find("JSON");
  ASSERT_NE(at, std::string::npos) << out;
  const auto json = nlohmann::json::parse(out.substr(at + 4, out.find('\n', at) - at - 4));

  Body body;
  std::vector<std::string> w;
  ASSERT_TRUE(player::read_gltf_body((test::source_dir() / "samples/bodies/makehuman.glb").string(), &body, &w).ok());
  BodyRig rig;
  ASSERT_TRUE(rig.init(body, BapConvention::kVisage, {}).ok());
  player::Playback pb;
  ASSERT_TRUE(pb.open(stream).ok());
  BodyPose pose;
  FapValues fv;
  std::int64_t n = 0;
  double worst = 0.0, moved = 0.0;
  int compared = 0;
  while (pb.next(&fv, &n)) {
    if (std::find(frames.begin(), frames.end(), static_cast<int>(n)) == frames.end()) continue;
    rig.pose(pb.bap_values(), &pose);
    const auto& f = json.at(std::to_string(n));
    for (std::size_t j = 0; j < body.joints.size(); ++j) {
      const auto& p = f.at(body.joints[j].name);
      // Blender is Z-up: (x, y, z)_blender = (x, -z, y)_body.
      const glm::dvec3 theirs(p.at(0).get<double>(), p.at(2).get<double>(), -p.at(1).get<double>());
      const glm::dvec3 ours(pose.world[j][3]);
      worst = std::max(worst, glm::length(theirs - ours));
      moved = std::max(moved, glm::length(ours - glm::dvec3(body.joints[j].centre)));
      ++compared;
    }
  }
  EXPECT_EQ(compared, static_cast<int>(frames.size() * body.joints.size()));
  EXPECT_LT(worst, 1e-4) << "metres";
  EXPECT_GT(moved, 0.01) << "the compared frames must show motion";
}

INSTANTIATE_TEST_SUITE_P(Formats, BodyBlender, ::testing::Values(".bvh", ".glb"),
                         [](const auto& param_info) { return std::string(param_info.param + 1); });

}  // namespace
}  // namespace fba
