// Body exports checked by a real client: Blender's BVH and glTF importers read
// the exported perfumist_basicMotion (.bvh, and .glb with --body) and the bone
// heads, at several frames, are where fba's posed skeleton puts the joints
// (within 0.1 mm). The face on the body: Blender plays the exported angry_0
// (FAPs + BAPs) through its shape keys and armature (tests/blender/evaluate.py)
// and every skin, eye, teeth and tongue vertex is where BodyFaceRig puts it.
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "fba/body/body_face_rig.h"
#include "fba/body/body_rig.h"
#include "tests/support/cli_run.h"
#include "tests/support/sample_body.h"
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
  const auto ex = test::run_fbaplayer("export '" + stream + "' --body '" + test::sample_body_path().string() +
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

  test::SampleBodyPlay<BodyRig> play;
  const Status ps = test::open_sample_body_play(stream, BapConvention::kVisage, {}, &play);
  ASSERT_TRUE(ps.ok()) << ps.message;
  auto& [body, rig, pb] = play;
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

// evaluate.py's output: per mesh, per frame (-1: rest), the vertices.
std::map<std::string, std::map<int, std::vector<glm::dvec3>>> read_evaluated(const std::string& path) {
  std::map<std::string, std::map<int, std::vector<glm::dvec3>>> out;
  std::ifstream in(path);
  std::string line;
  std::vector<glm::dvec3>* frame = nullptr;
  std::string mesh;
  while (std::getline(in, line)) {
    std::istringstream ss(line);
    std::string word;
    ss >> word;
    if (word == "mesh") {
      ss >> mesh;
      // Blender renames an object whose name is taken ("skin.001"): strip the suffix.
      if (const auto dot = mesh.rfind('.'); dot != std::string::npos && mesh.size() - dot == 4) mesh = mesh.substr(0, dot);
      frame = nullptr;
    } else if (word == "frame") {
      int k = 0;
      ss >> k;
      frame = &out[mesh][k];
    } else if (word == "shape_keys" || word == "actions") {
      frame = nullptr;
    } else if (frame) {
      glm::dvec3 p;
      std::istringstream v(line);
      if (v >> p.x >> p.y >> p.z) frame->push_back(p);
    }
  }
  return out;
}

TEST(BodyFaceBlender, FaceMorphsAndBonesPlayTogether) {
  FBA_REQUIRE_SHARED();
  const std::string stream = (test::shared_dir() / "conformance/fba/streams/angry_0.fba").string();
  const std::string base = (std::filesystem::temp_directory_path() / ("fba_test_body_face_blender_" + std::to_string(::getpid()))).string();
  const std::string glb = base + ".glb", txt = base + ".txt";
  const auto ex = test::run_fbaplayer("export '" + stream + "' --body '" + test::sample_body_path().string() +
                                      "' -o '" + glb + "'");
  ASSERT_EQ(ex.code, 0) << ex.out;
  ASSERT_NE(ex.out.find("morph targets"), std::string::npos) << ex.out;
  const std::vector<int> frames = {27, 30, 61};
  int code = -1;
  const std::string log = run("blender -b --factory-startup -noaudio --python '" + (test::source_dir() / "tests/blender/evaluate.py").string() +
                                  "' -- '" + glb + "' '" + txt + "' 25 27,30,61",
                              &code);
  ASSERT_EQ(code, 0) << log;
  const auto blender = read_evaluated(txt);
  std::filesystem::remove(glb);
  std::filesystem::remove(txt);

  test::SampleBodyPlay<BodyFaceRig> play;
  const Status ps = test::open_sample_body_play(stream, BapConvention::kVisage, bap_units(BapDialect::kMpeg4, "3.2"), &play);
  ASSERT_TRUE(ps.ok()) << ps.message;
  auto& [body, rig, pb] = play;
  BodyFaceFrame f = rig.make_frame();
  FapValues fv;
  std::int64_t n = 0;
  double worst = 0.0, lips = 0.0;
  int compared = 0;
  while (pb.next(&fv, &n)) {
    if (std::find(frames.begin(), frames.end(), static_cast<int>(n)) == frames.end()) continue;
    rig.animate(fv, pb.bap_values(), &f);
    for (std::size_t m = 0; m < body.meshes.meshes.size(); ++m) {
      const Mesh& mesh = body.meshes.meshes[m];
      ASSERT_TRUE(blender.count(mesh.name)) << mesh.name;
      // Blender keeps the vertices triangles use, in index order.
      std::set<std::uint32_t> used;
      for (const auto& t : mesh.triangles) used.insert({t.x, t.y, t.z});
      const auto& theirs = blender.at(mesh.name).at(static_cast<int>(n));
      ASSERT_EQ(theirs.size(), used.size()) << mesh.name;
      std::size_t i = 0;
      for (std::uint32_t v : used) {
        worst = std::max(worst, glm::length(theirs[i++] - glm::dvec3(f.positions[m][v])));
        ++compared;
      }
    }
    // The face moves relative to the skull (the lower lip, 2.3, with the jaw and muscles).
    const auto& p23 = body.meshes.fps[static_cast<std::size_t>(fp_dense_index({2, 3}))];
    const glm::dmat4 to_head = glm::inverse(glm::dmat4(f.skinning[static_cast<std::size_t>(rig.skullbase())]));
    const glm::dvec3 local = glm::dvec3(to_head * glm::dvec4(glm::dvec3(f.positions[static_cast<std::size_t>(p23->mesh)][static_cast<std::size_t>(p23->vertex)]), 1.0));
    lips = std::max(lips, glm::length(local - glm::dvec3(p23->position)));
  }
  std::printf("Blender vs BodyFaceRig: %d vertices, worst %.3g m; lower lip on the head moves up to %.3g m\n", compared, worst, lips);
  EXPECT_GT(compared, 3 * 13000);
  EXPECT_LT(worst, 1e-4) << "metres";
  EXPECT_GT(lips, 2e-3) << "the lower lip moves on the head at the compared frames";
}

INSTANTIATE_TEST_SUITE_P(Formats, BodyBlender, ::testing::Values(".bvh", ".glb"),
                         [](const auto& param_info) { return std::string(param_info.param + 1); });

}  // namespace
}  // namespace fba
