// Golden images and visual properties of the renderer on the sample faces, and
// `fbaplayer render` end to end (byte-identical frames for 1 and 2 threads).
//
// Goldens: tests/data/render/<face>_<pose>.png, 160x160, for the faces
// samples/faces/{song,mediapipe}.glb and the poses neutral, joy (FAP 2),
// jaw (FAP 3 open_jaw = 600), head (FAP 49 head_yaw = 35000 AU) and eyes
// (FAPs 23/24 = 25000 AU, 25/26 = 12000 AU). The renderer is deterministic
// (byte-identical across threads and runs), so a frame passes when at most
// kStrictPixels pixels differ from the golden at all and the mean absolute
// difference (per channel, over the image) is below 0.01: any change of the
// mesh, rig or shading fails. For other platforms (another compiler or CPU
// rounding differently along silhouettes) FBA_RENDER_TOLERANCE=loose accepts
// up to 0.5% of the pixels off by more than 16 (of 255) and a mean below 1.5.
// On failure the frame is written beside the test binary as
// render_actual_<face>_<pose>.png.
//
// Regenerate (after an intended change; look at the new images before committing):
//   FBA_UPDATE_GOLDENS=1 build-X/tests/test_render_golden --gtest_filter='Faces/RenderGolden.*'
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <string>
#include <thread>

#include <sys/wait.h>
#include <unistd.h>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include "fba/mapping/animate.h"
#include "fba/standard/high_level_faps.h"
#include "fba/mapping/build_rig.h"
#include "fba/rig/rig.h"
#include "player/io/face_io.h"
#include "player/io/image_file.h"
#include "player/render/png.h"
#include "player/render/renderer.h"
#include "tests/support/shared_data.h"
#include "tests/support/cli_run.h"
#include "tests/support/eval_faces.h"

namespace fba::player {
namespace {

namespace fs = std::filesystem;

constexpr int kSize = 160;
constexpr int kStrictPixels = 4;

bool loose_tolerance() {
  const char* t = std::getenv("FBA_RENDER_TOLERANCE");
  return t && std::string(t) == "loose";
}

struct Loaded {
  Face face;
  Rig rig;
  std::string error;
};

// Faces are loaded once per process (rig building is the slow part).
const Loaded* load(const std::string& name) {
  static std::map<std::string, std::unique_ptr<Loaded>> cache;
  auto& slot = cache[name];
  if (!slot) {
    slot = std::make_unique<Loaded>();
    Status s = eval::load_sample_face(fba::test::source_dir(), name, &slot->face);
    if (s) s = build_rig(slot->face, RigOptions{}, &slot->rig);
    if (!s) slot->error = s.message;
  }
  return slot->error.empty() ? slot.get() : nullptr;
}

// The sample faces are committed: one that does not load or build fails the test.
#define LOAD_OR_FAIL(var, name)                                                        \
  const Loaded* var = load(name);                                                      \
  ASSERT_NE(var, nullptr) << "sample face " << name << " does not load or build a rig"


FapValues pose_values(const std::string& pose) {
  FapValues v;
  if (pose == "joy") {
    v.expression = Expression{1, kMaxBlend, 0, 0, 0, 0};
    add_high_level_faps(default_high_level_table(), &v);
  } else if (pose == "jaw") {
    v.set(3, 600);
  } else if (pose == "head") {
    v.set(49, 35000);
  } else if (pose == "eyes") {
    v.set(23, 25000);
    v.set(24, 25000);
    v.set(25, 12000);
    v.set(26, 12000);
  }
  return v;
}

Image render_pose(const Loaded& l, const FapValues& v) {
  RenderOptions o;
  o.width = o.height = kSize;
  RigFrame frame = make_frame(l.rig);
  animate(l.rig, v, &frame);
  Image im;
  Renderer r;
  EXPECT_TRUE(r.init(l.face, o).ok());
  EXPECT_TRUE(r.render(frame.positions, &im).ok());
  return im;
}

const std::uint8_t* px(const Image& im, int x, int y) {
  return &im.rgba[(static_cast<std::size_t>(y) * im.width + x) * 4];
}

float luma(const std::uint8_t* p) { return 0.2126f * p[0] + 0.7152f * p[1] + 0.0722f * p[2]; }

// Projects a neutral FP to pixel coordinates.
glm::vec2 project(const Renderer& r, glm::vec3 p) {
  const glm::vec4 c = r.camera().view_projection * glm::vec4(p, 1.0f);
  return {(c.x / c.w * 0.5f + 0.5f) * r.options().width, (0.5f - c.y / c.w * 0.5f) * r.options().height};
}

class RenderGolden : public ::testing::TestWithParam<std::tuple<std::string, std::string>> {};

TEST_P(RenderGolden, MatchesGolden) {
  const auto [face_name, pose] = GetParam();
  LOAD_OR_FAIL(l, face_name);
  const Image im = render_pose(*l, pose_values(pose));
  const std::string file = face_name + "_" + pose + ".png";
  const fs::path golden = fba::test::source_dir() / "tests" / "data" / "render" / file;
  // Only FBA_UPDATE_GOLDENS=1 rewrites (=0 or empty used to rewrite too).
  const char* update = std::getenv("FBA_UPDATE_GOLDENS");
  if (update && std::string(update) == "1") {
    fs::create_directories(golden.parent_path());
    ASSERT_TRUE(write_png(golden.string(), im).ok());
    std::printf("updated %s\n", golden.string().c_str());
    return;
  }
  Image want;
  const Status s = read_image_file(golden.string(), &want);
  ASSERT_TRUE(s.ok()) << s.message << " (regenerate: FBA_UPDATE_GOLDENS=1 " << "test_render_golden)";
  ASSERT_EQ(want.width, im.width);
  ASSERT_EQ(want.height, im.height);
  int differ = 0, off = 0;
  double sum = 0;
  for (std::size_t i = 0; i < im.rgba.size(); i += 4) {
    int worst = 0;
    for (int c = 0; c < 3; ++c) {
      const int d = std::abs(int(im.rgba[i + c]) - int(want.rgba[i + c]));
      worst = std::max(worst, d);
      sum += d;
    }
    if (worst > 0) ++differ;
    if (worst > 16) ++off;
  }
  const double pixels = static_cast<double>(im.width) * im.height;
  const double mean = sum / (pixels * 3);
  const bool loose = loose_tolerance();
  const bool ok = loose ? off <= 0.005 * pixels && mean < 1.5 : differ <= kStrictPixels && mean < 0.01;
  if (!ok) (void)write_png((fs::path(FBA_BINARY_DIR) / ("render_actual_" + file)).string(), im);
  EXPECT_TRUE(ok) << file << ": " << differ << " pixels differ (" << off << " by > 16), mean abs difference " << mean
                  << (loose ? " [FBA_RENDER_TOLERANCE=loose]" : " [strict: at most 4 pixels, mean < 0.01]")
                  << " (actual written to " << FBA_BINARY_DIR << "/render_actual_" << file
                  << "; look at it, then FBA_UPDATE_GOLDENS=1 if the change is intended)";
}

INSTANTIATE_TEST_SUITE_P(Faces, RenderGolden,
                         ::testing::Combine(::testing::Values("song", "mediapipe"),
                                            ::testing::Values("neutral", "joy", "jaw", "head", "eyes")),
                         [](const auto& param_info) {
                           return std::get<0>(param_info.param) + "_" + std::get<1>(param_info.param);
                         });

TEST(Render, DeterministicAcrossRenderersAndThreads) {
  LOAD_OR_FAIL(l, "song");
  const FapValues v = pose_values("joy");
  const Image a = render_pose(*l, v);
  Image b, c;
  std::thread t1([&] { b = render_pose(*l, v); });
  std::thread t2([&] { c = render_pose(*l, v); });
  t1.join();
  t2.join();
  EXPECT_EQ(a.rgba, b.rgba);
  EXPECT_EQ(a.rgba, c.rgba);
  // A reused renderer gives the same frame again after other frames.
  RigFrame frame = make_frame(l->rig);
  RenderOptions o;
  o.width = o.height = kSize;
  Renderer r;
  ASSERT_TRUE(r.init(l->face, o).ok());
  Image d;
  animate(l->rig, pose_values("jaw"), &frame);
  ASSERT_TRUE(r.render(frame.positions, &d).ok());
  animate(l->rig, v, &frame);
  ASSERT_TRUE(r.render(frame.positions, &d).ok());
  EXPECT_EQ(a.rgba, d.rgba);
}

// FAP 3 open_jaw = 600 must open a dark mouth (both faces) and show teeth
// (faces with teeth meshes) inside the box between the lip corners, from the
// upper inner lip down to halfway to the chin.
TEST(Render, OpenJawShowsDarkMouthAndTeeth) {
  for (const char* name : {"song", "mediapipe"}) {
    SCOPED_TRACE(name);
    LOAD_OR_FAIL(l, name);
    const Face& f = l->face;
    ASSERT_TRUE(f.has_fp({8, 3}) && f.has_fp({8, 4}) && f.has_fp({2, 2}) && f.has_fp({2, 1}));
    RenderOptions o;
    o.width = o.height = 256;
    Renderer r;
    ASSERT_TRUE(r.init(f, o).ok());
    const glm::vec2 c3 = project(r, f.fp_position({8, 3})), c4 = project(r, f.fp_position({8, 4}));
    const glm::vec2 top = project(r, f.fp_position({2, 2})), chin = project(r, f.fp_position({2, 1}));
    const int x0 = static_cast<int>(std::min(c3.x, c4.x)), x1 = static_cast<int>(std::max(c3.x, c4.x));
    const int y0 = static_cast<int>(top.y), y1 = static_cast<int>(0.5f * (top.y + chin.y));
    ASSERT_LT(x0, x1);
    ASSERT_LT(y0, y1);
    auto stats = [&](const Image& im, int* dark, int* bright) {
      *dark = *bright = 0;
      for (int y = y0; y <= y1; ++y)
        for (int x = x0; x <= x1; ++x) {
          const std::uint8_t* p = px(im, x, y);
          const float lum = luma(p);
          if (lum < 45) ++*dark;
          // Teeth: light and nearly grey (skin is light but saturated red).
          if (lum > 120 && std::abs(int(p[0]) - int(p[2])) < 50) ++*bright;
        }
    };
    RigFrame frame = make_frame(l->rig);
    Image neutral, open;
    animate(l->rig, FapValues{}, &frame);
    ASSERT_TRUE(r.render(frame.positions, &neutral).ok());
    animate(l->rig, pose_values("jaw"), &frame);
    ASSERT_TRUE(r.render(frame.positions, &open).ok());
    int dark_n, bright_n, dark_o, bright_o;
    stats(neutral, &dark_n, &bright_n);
    stats(open, &dark_o, &bright_o);
    const int area = (x1 - x0 + 1) * (y1 - y0 + 1);
    std::printf("%s: mouth box %d px: dark %d -> %d, teeth-like %d -> %d\n", name, area, dark_n, dark_o,
                bright_n, bright_o);
    EXPECT_GT(dark_o, dark_n + area / 20) << "an open jaw must show a dark mouth";
    if (f.find_mesh(MeshRole::kTeethUpper) >= 0 || f.find_mesh(MeshRole::kTeethLower) >= 0) {
      EXPECT_GT(bright_o, bright_n + area / 100) << "an open jaw must show teeth";
    }
  }
}

// Centroid of the darkest pixels (the pupil) in a window around an eye.
glm::vec2 pupil_centroid(const Image& im, glm::vec2 centre, float radius) {
  float min_l = 1e9f;
  for (int y = int(centre.y - radius); y <= int(centre.y + radius); ++y)
    for (int x = int(centre.x - radius); x <= int(centre.x + radius); ++x)
      if (x >= 0 && y >= 0 && x < im.width && y < im.height) min_l = std::min(min_l, luma(px(im, x, y)));
  glm::vec2 sum(0.0f);
  float n = 0;
  for (int y = int(centre.y - radius); y <= int(centre.y + radius); ++y)
    for (int x = int(centre.x - radius); x <= int(centre.x + radius); ++x)
      if (x >= 0 && y >= 0 && x < im.width && y < im.height && luma(px(im, x, y)) < min_l + 25) {
        sum += glm::vec2(x, y);
        n += 1;
      }
  return n > 0 ? sum / n : centre;
}

TEST(Render, EyeballsTurnWithFaps23To26) {
  for (const char* name : {"song", "mediapipe"}) {
    SCOPED_TRACE(name);
    LOAD_OR_FAIL(l, name);
    const Face& f = l->face;
    // Song has eyeball meshes; MediaPipe's canonical face has none (nothing to
    // turn: its FAPs 23-26 are not driven, test_fap_fidelity says so).
    if (std::string(name) == "mediapipe") {
      EXPECT_LT(f.find_mesh(MeshRole::kEyeLeft), 0) << "mediapipe got eyeballs: test them here";
      continue;
    }
    ASSERT_GE(f.find_mesh(MeshRole::kEyeLeft), 0);
    ASSERT_GE(f.find_mesh(MeshRole::kEyeRight), 0);
    ASSERT_TRUE(f.has_fp({3, 5}) && f.has_fp({3, 6}));
    RenderOptions o;
    o.width = o.height = 384;
    Renderer r;
    ASSERT_TRUE(r.init(f, o).ok());
    const glm::vec2 eye_l = project(r, f.fp_position({3, 5}));
    const glm::vec2 eye_r = project(r, f.fp_position({3, 6}));
    const float radius = 0.22f * glm::length(eye_l - eye_r);
    RigFrame frame = make_frame(l->rig);
    auto centroid_for = [&](int fap, double value, glm::vec2 eye) {
      FapValues v;
      if (fap) v.set(fap, value);
      animate(l->rig, v, &frame);
      Image im;
      EXPECT_TRUE(r.render(frame.positions, &im).ok());
      return pupil_centroid(im, eye, radius);
    };
    const glm::vec2 l0 = centroid_for(0, 0, eye_l), r0 = centroid_for(0, 0, eye_r);
    // Yaw (23 left, 24 right) positive turns towards the face's left: +X, the image's right.
    EXPECT_GT(centroid_for(23, 30000, eye_l).x, l0.x + 1.0f);
    EXPECT_GT(centroid_for(24, 30000, eye_r).x, r0.x + 1.0f);
    // Pitch (25, 26) positive turns down: image y grows.
    EXPECT_GT(centroid_for(25, 30000, eye_l).y, l0.y + 1.0f);
    EXPECT_GT(centroid_for(26, 30000, eye_r).y, r0.y + 1.0f);
    // The other eye does not move.
    EXPECT_NEAR(centroid_for(23, 30000, eye_r).x, r0.x, 0.5f);
  }
}

std::string read_file(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), {});
}

TEST(RenderCli, SameBytesForOneAndTwoThreads) {
  LOAD_OR_FAIL(l, "song");
  (void)l;
  const fs::path dir = fs::temp_directory_path() / ("fba_test_render_cli_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  const std::string stream = (fba::test::source_dir() / "samples" / "streams" / "joy.fap").string();
  const std::string face = (fba::test::source_dir() / "samples" / "faces" / "song.glb").string();
  for (int threads : {1, 2}) {
    const fs::path out = dir / ("t" + std::to_string(threads));
    const std::string cmd = std::string(FBAPLAYER_PATH) + " render '" + stream + "' --face '" + face +
                            "' -o '" + out.string() + "' --frames 10:17 --size 96x80 --quiet --threads " +
                            std::to_string(threads) + " --sheet '" + (out / "sheet.png").string() + "'";
    const test::CliRun r = test::run_command(cmd);
    ASSERT_EQ(r.code, 0) << cmd << "\n" << r.out;
  }
  int frames = 0;
  for (int i = 10; i <= 17; ++i) {
    char name[32];
    std::snprintf(name, sizeof name, "frame_%05d.png", i);
    const std::string a = read_file(dir / "t1" / name), b = read_file(dir / "t2" / name);
    ASSERT_FALSE(a.empty()) << name;
    EXPECT_EQ(a, b) << name << " differs between 1 and 2 threads";
    ++frames;
  }
  EXPECT_FALSE(fs::exists(dir / "t1" / "frame_00009.png"));
  EXPECT_FALSE(fs::exists(dir / "t1" / "frame_00018.png"));
  EXPECT_EQ(frames, 8);
  EXPECT_EQ(read_file(dir / "t1" / "sheet.png"), read_file(dir / "t2" / "sheet.png"));
  FBA_REQUIRE_TOOL("pngcheck");
  const std::string cmd = "pngcheck -q '" + (dir / "t1" / "frame_00010.png").string() + "' '" +
                          (dir / "t1" / "sheet.png").string() + "'";
  const test::CliRun check = test::run_command(cmd);
  EXPECT_EQ(check.code, 0) << check.out;
  fs::remove_all(dir);
}

TEST(RenderCli, BadInputsFailCleanly) {
  const fs::path dir = fs::temp_directory_path() / ("fba_test_render_bad_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path bad = dir / "bad.fap";
  std::ofstream(bad) << "this is not a fap file\n";
  const std::string exe = FBAPLAYER_PATH;
  const auto run = [](const std::string& cmd) { return test::run_command(cmd).code; };
  EXPECT_EQ(run(exe + " render '" + bad.string() + "' -o '" + (dir / "out").string() + "'"), 1);
  EXPECT_FALSE(fs::exists(dir / "out")) << "no output for a bad stream";
  const std::string stream = (fba::test::source_dir() / "samples" / "streams" / "joy.fap").string();
  EXPECT_EQ(run(exe + " render '" + stream + "' -o '" + (dir / "o").string() + "' --size 0x5"), 2);
  EXPECT_EQ(run(exe + " render '" + stream + "' -o '" + (dir / "o").string() + "' --frames 9:3"), 2);
  EXPECT_EQ(run(exe + " render '" + stream + "' -o '" + (dir / "o").string() + "' --background red"), 2);
  EXPECT_EQ(run(exe + " render '" + stream + "' --audio x.wav -o '" + (dir / "o").string() + "'"), 2);
  EXPECT_EQ(run(exe + " render '" + stream + "'"), 2);  // no output at all
  EXPECT_EQ(run(exe + " render '" + stream + "' --face '" + (dir / "nope.glb").string() + "' -o '" +
                (dir / "o").string() + "'"),
            1);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace fba::player
