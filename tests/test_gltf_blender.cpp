// The exported glTF plays right in Blender: Debian's blender (3.4, installed by
// scripts/setup.sh) imports `fbaplayer export`'s .glb headless
// (tests/blender/evaluate.py), evaluates every mesh through its depsgraph
// (shape keys + armature) at several key frames, and each vertex must be
// where the player puts it (animate(), fold limiter on) within 1e-4 of the
// head's size (the skin mesh's largest bounding-box extent), on the Song and
// MediaPipe sample faces, for a stream that moves the lips, lids, brows, jaw,
// eyeballs and head. Blender keeps only vertices that triangles use, in
// index order (its importer's np.unique); the rest mesh is compared first, so
// a wrong vertex mapping fails as such. Comparison in glTF's Y-up frame (the
// script undoes the importer's Y-up -> Z-up turn).
//
// FBA_KEEP_BLENDER=1 keeps the files in the temp folder.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include <sys/wait.h>
#include <unistd.h>

#include "fba/mapping/animate.h"
#include "fba/mapping/build_rig.h"
#include "fba/mapping/fap_mapping.h"
#include "fba/rig/rig.h"
#include "player/io/face_io.h"
#include "player/playback/playback.h"
#include "tests/support/cli_run.h"
#include "tests/support/shared_data.h"

namespace fba {
namespace {

namespace fs = std::filesystem;

using test::quote;

// The tests' one command runner (tests/support/cli_run.h); only the exit code is
// used here, the commands write their logs to files.
int run(const std::string& cmd) { return test::run_command(cmd).code; }

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

constexpr int kFrames = 50;
constexpr double kRate = 25.0;

// FAP value of the test motion at a frame (FAPU counts; AU for angles).
int motion_value(int fap, int frame) {
  const double t = frame / kRate;
  auto wave = [&](double amplitude, double speed, double phase = 0.0) {
    return static_cast<int>(std::lround(amplitude * std::sin(speed * t + phase)));
  };
  switch (fap) {
    case 3: return static_cast<int>(std::lround(400.0 * (0.5 - 0.5 * std::cos(t * 3.0))));  // open_jaw
    case 4: return wave(120.0, 2.2);             // lower_t_midlip (signed)
    case 5: return wave(120.0, 1.9, 1.0);        // raise_b_midlip (signed)
    case 6: case 7: return wave(100.0, 1.6);     // stretch corner lips
    case 12: case 13: return wave(150.0, 2.0);   // raise corner lips
    case 19: case 20: return static_cast<int>(std::lround(300.0 * (0.5 - 0.5 * std::cos(t * 4.0))));  // close upper lids
    case 23: case 24: return wave(20000.0, 2.5); // eyeball yaw
    case 25: case 26: return wave(12000.0, 1.8); // eyeball pitch
    case 31: case 32: return wave(120.0, 1.5);   // raise inner brows
    case 33: case 34: return wave(100.0, 1.2, 0.5);
    case 48: return wave(12000.0, 1.7);          // head pitch
    case 49: return wave(30000.0, 1.3);          // head yaw
    case 50: return wave(8000.0, 0.9);           // head roll
    default: return 0;
  }
}

// The motion as a .fap text file (version 2.1: header, then a mask line and a
// value line per frame).
void write_motion(const fs::path& path) {
  const std::vector<int> faps = {3, 4, 5, 6, 7, 12, 13, 19, 20, 23, 24, 25, 26, 31, 32, 33, 34, 48, 49, 50};
  std::ofstream out(path);
  out << "2.1 motion " << kRate << " " << kFrames << "\n";
  for (int f = 0; f < kFrames; ++f) {
    for (int n = 1; n <= 68; ++n)
      out << (std::find(faps.begin(), faps.end(), n) != faps.end() ? 1 : 0) << (n < 68 ? " " : "\n");
    out << f;
    for (int n : faps) out << " " << motion_value(n, f);
    out << "\n";
  }
}

struct BlenderMesh {
  std::string name;
  std::map<int, std::vector<glm::dvec3>> frames;  // -1: rest
};

struct BlenderResult {
  std::vector<BlenderMesh> meshes;
  int shape_keys = 0;
  double slider_min = 0, slider_max = 0;
  int actions = 0;
};

bool parse_result(const fs::path& path, BlenderResult* r, std::string* why) {
  std::ifstream in(path);
  if (!in) return *why = "no output " + path.string(), false;
  std::string line;
  BlenderMesh* mesh = nullptr;
  std::vector<glm::dvec3>* frame = nullptr;
  std::size_t count = 0;
  while (std::getline(in, line)) {
    std::istringstream s(line);
    std::string word;
    s >> word;
    if (word == "mesh") {
      const std::size_t last = line.rfind(' ');
      r->meshes.push_back({line.substr(5, last - 5), {}});
      mesh = &r->meshes.back();
      count = std::stoul(line.substr(last + 1));
    } else if (word == "frame" && mesh) {
      int k;
      s >> k;
      frame = &mesh->frames[k];
      frame->reserve(count);
    } else if (word == "shape_keys") {
      s >> r->shape_keys >> r->slider_min >> r->slider_max;
    } else if (word == "actions") {
      s >> r->actions;
    } else if (frame) {
      glm::dvec3 p;
      std::istringstream v(line);
      if (!(v >> p.x >> p.y >> p.z)) return *why = "bad line: " + line, false;
      frame->push_back(p);
    }
  }
  for (const BlenderMesh& m : r->meshes)
    for (const auto& [k, f] : m.frames)
      if (f.size() != count && !m.frames.empty() && f.size() != m.frames.begin()->second.size())
        return *why = "mesh " + m.name + " frame " + std::to_string(k) + ": vertex count", false;
  return true;
}

void check_face(const std::string& name) {
  const fs::path face_path = test::source_dir() / "samples/faces" / (name + ".glb");
  const fs::path dir = fs::temp_directory_path() / ("fba_blender_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path stream = dir / "motion.fap", glb = dir / "motion.glb", out = dir / "blender.txt";
  write_motion(stream);
  ASSERT_EQ(run(std::string(FBAPLAYER_PATH) + " export " + quote(stream) + " --face " + quote(face_path) + " -o " +
                quote(glb) + " > " + quote(dir / "export.log") + " 2>&1"),
            0)
      << slurp(dir / "export.log");

  const std::vector<int> keys = {0, 7, 15, 24, 33, 41, 49};
  std::string list;
  for (int k : keys) list += (list.empty() ? "" : ",") + std::to_string(k);
  const std::string cmd = "timeout 300 blender -b --factory-startup --python " +
                          quote(test::source_dir() / "tests/blender/evaluate.py") + " -- " + quote(glb) + " " +
                          quote(out) + " " + std::to_string(kRate) + " " + list + " > " + quote(dir / "blender.log") +
                          " 2>&1";
  ASSERT_EQ(run(cmd), 0) << "blender failed:\n" << slurp(dir / "blender.log");
  BlenderResult result;
  std::string why;
  ASSERT_TRUE(parse_result(out, &result, &why)) << why << "\n" << slurp(dir / "blender.log");

  // The player's side: the same face file, rig and stream as the CLI.
  Face face;
  ASSERT_TRUE(player::load_face(face_path.string(), player::FaceLoadOptions{}, &face).ok());
  Rig rig;
  ASSERT_TRUE(build_rig(face, RigOptions{}, &rig).ok());
  player::Playback playback;
  ASSERT_TRUE(playback.open(stream.string()).ok());
  std::vector<FapValues> values;
  FapValues v;
  std::int64_t frame = 0;
  while (playback.next(&v, &frame)) values.push_back(v);
  ASSERT_EQ(values.size(), static_cast<size_t>(kFrames));

  const std::vector<glm::vec3>& skin = rig.neutral[static_cast<size_t>(rig.skin_mesh)];
  glm::dvec3 lo(1e30), hi(-1e30);
  for (const glm::vec3& p : skin) lo = glm::min(lo, glm::dvec3(p)), hi = glm::max(hi, glm::dvec3(p));
  const double size = std::max({hi.x - lo.x, hi.y - lo.y, hi.z - lo.z});
  const double tol = 1e-4 * size;

  // Blender mesh -> face mesh by name (the importer may add ".001").
  EXPECT_EQ(result.meshes.size(), face.meshes.size());
  std::vector<int> face_mesh(result.meshes.size(), -1);
  std::vector<std::vector<std::uint32_t>> used(result.meshes.size());
  for (size_t b = 0; b < result.meshes.size(); ++b) {
    const std::string base = std::regex_replace(result.meshes[b].name, std::regex("\\.[0-9]{3}$"), "");
    int found = -1, matches = 0;
    for (size_t m = 0; m < face.meshes.size(); ++m)
      if (face.meshes[m].name == base) found = static_cast<int>(m), ++matches;
    ASSERT_EQ(matches, 1) << "Blender mesh " << result.meshes[b].name;
    face_mesh[b] = found;
    for (const glm::uvec3& t : face.meshes[static_cast<size_t>(found)].triangles)
      for (int c = 0; c < 3; ++c) used[b].push_back(t[c]);
    std::sort(used[b].begin(), used[b].end());
    used[b].erase(std::unique(used[b].begin(), used[b].end()), used[b].end());
  }
  double rest_error = 0.0;
  for (size_t b = 0; b < result.meshes.size(); ++b) {
    const auto& rest = result.meshes[b].frames.at(-1);
    ASSERT_EQ(rest.size(), used[b].size()) << result.meshes[b].name << ": vertices Blender kept";
    for (size_t i = 0; i < rest.size(); ++i)
      rest_error = std::max(rest_error, glm::length(rest[i] - glm::dvec3(rig.neutral[static_cast<size_t>(face_mesh[b])][used[b][i]])));
  }
  std::printf("%s: Blender rest mesh vs neutral: %.3g model units (head size %.4g)\n", name.c_str(), rest_error, size);
  EXPECT_LT(rest_error, 1e-6 * size) << "vertex mapping or axis conversion is wrong";

  RigFrame rf = make_frame(rig);
  double worst = 0.0;
  for (int k : keys) {
    animate(rig, values[static_cast<size_t>(k)], &rf);
    double e = 0.0;
    std::string where;
    for (size_t b = 0; b < result.meshes.size(); ++b) {
      const auto it = result.meshes[b].frames.find(k);
      ASSERT_NE(it, result.meshes[b].frames.end()) << "frame " << k;
      ASSERT_EQ(it->second.size(), used[b].size());
      const std::vector<glm::vec3>& player = rf.positions[static_cast<size_t>(face_mesh[b])];
      for (size_t i = 0; i < used[b].size(); ++i) {
        const double d = glm::length(it->second[i] - glm::dvec3(player[used[b][i]]));
        if (d > e) e = d, where = result.meshes[b].name + " vertex " + std::to_string(used[b][i]);
      }
    }
    std::printf("%s frame %d: max |Blender - player| = %.3g model units = %.3g of the head (at %s)\n", name.c_str(), k,
                e, e / size, where.c_str());
    EXPECT_LT(e, tol) << name << " frame " << k << " at " << where;
    worst = std::max(worst, e);
  }
  // Movement is real: the head turns by a visible amount at some key.
  double moved = 0.0;
  for (int k : keys) {
    animate(rig, values[static_cast<size_t>(k)], &rf);
    for (size_t i = 0; i < skin.size(); ++i)
      moved = std::max(moved, double(glm::length(rf.positions[static_cast<size_t>(rig.skin_mesh)][i] - skin[i])));
  }
  EXPECT_GT(moved, 0.02 * size) << "the test motion hardly moves the face";
  std::printf("%s: worst %.3g of the head over %zu keys (limit 1e-4); largest motion %.3g of the head; "
              "%d shape keys, sliders [%g, %g], %d actions\n",
              name.c_str(), worst / size, keys.size(), moved / size, result.shape_keys, result.slider_min,
              result.slider_max, result.actions);
  EXPECT_GT(result.shape_keys, 0);
  EXPECT_GE(result.slider_min, 0.0) << "Blender widened a shape key's range: a weight below 0";
  EXPECT_LE(result.slider_max, 1.0) << "Blender widened a shape key's range: a weight above 1";
  EXPECT_GE(result.actions, 2) << "no animation playing (armature and shape keys)";
  if (std::getenv("FBA_KEEP_BLENDER"))
    std::printf("files kept in %s\n", dir.c_str());
  else
    fs::remove_all(dir);
}

TEST(GltfBlender, SongPlaysAsInThePlayer) { check_face("song"); }
TEST(GltfBlender, MediapipePlaysAsInThePlayer) { check_face("mediapipe"); }

}  // namespace
}  // namespace fba
