// The exported glTF plays elsewhere: three.js (npm `three`, tests/threejs/) in
// headless Chromium (Debian's chromium, software WebGL) loads the .glb from a
// localhost server and renders the animation at a few times through
// fbaplayer's own camera matrices, in two passes:
//   - silhouettes: each must overlap our renderer's silhouette of animate() at
//     that time by more than 95% (intersection over union);
//   - normals inside the face: three.js draws the view-space normal of the
//     triangle under each pixel (flat shading from the deformed, skinned
//     positions); we rasterize animate()'s positions with the same matrices
//     (player/render/rasterizer.h) and compute the same normal per pixel. Around the
//     lips, the eyes and the brows (boxes around their feature points, where
//     both drew) the mean angle between the two must stay under
//     kMaxMeanAngleDeg. A wrong morph target inside the silhouette moves these
//     normals: the test exports a second file with the target that moves the
//     left lip corner most turned around (the negative control) and requires
//     its lips to fail the same bound, every run.
//
// FBA_KEEP_THREEJS=1 keeps the frames (ours, three.js, diff) in the temp folder.
// Chromium, node and three.js are part of the set-up (scripts/setup.sh,
// scripts/test.sh): missing, the test fails.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <nlohmann/json.hpp>

#include "fba/mapping/animate.h"
#include "fba/mapping/build_rig.h"
#include "fba/mapping/fap_mapping.h"
#include "fba/rig/rig.h"
#include "player/render/camera.h"
#include "player/gltf/gltf_export.h"
#include "player/io/image_file.h"
#include "player/render/png.h"
#include "player/render/rasterizer.h"
#include "player/render/renderer.h"
#include "tests/support/rig_test_faces.h"
#include "tests/support/shared_data.h"

namespace fba {
namespace {

namespace fs = std::filesystem;

std::string quote(const fs::path& p) { return "'" + p.string() + "'"; }

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::vector<std::uint8_t> base64_decode(const std::string& s) {
  auto value = [](char c) -> int {
    if (c >= 'A' && c <= 'Z') return c - 'A';
    if (c >= 'a' && c <= 'z') return c - 'a' + 26;
    if (c >= '0' && c <= '9') return c - '0' + 52;
    if (c == '+') return 62;
    if (c == '/') return 63;
    return -1;
  };
  std::vector<std::uint8_t> out;
  unsigned acc = 0;
  int bits = 0;
  for (char c : s) {
    const int v = value(c);
    if (v < 0) continue;  // '=' padding, whitespace
    acc = (acc << 6) | static_cast<unsigned>(v);
    bits += 6;
    if (bits >= 8) {
      bits -= 8;
      out.push_back(static_cast<std::uint8_t>((acc >> bits) & 0xFF));
    }
  }
  return out;
}

// A server process we started; killed (by its pid) on scope exit.
struct Server {
  pid_t pid = -1;
  ~Server() {
    if (pid > 0) {
      kill(pid, SIGTERM);
      waitpid(pid, nullptr, 0);
    }
  }
};

std::string matrix_param(const glm::mat4& m) {
  std::string s;
  const float* f = &m[0][0];
  for (int i = 0; i < 16; ++i) {
    char b[32];
    std::snprintf(b, sizeof(b), "%s%.9g", i ? "," : "", double(f[i]));
    s += b;
  }
  return s;
}

// A smooth test motion: jaw, smile, brows, eyes, head turn and nod.
FapValues motion(int frame) {
  FapValues v;
  const double t = frame / 25.0;
  v.set(3, 400.0 * (0.5 - 0.5 * std::cos(t * 3.0)));  // open_jaw
  v.set(12, 150.0 * std::sin(t * 2.0));              // raise_l_cornerlip
  v.set(13, 150.0 * std::sin(t * 2.0));
  v.set(31, 120.0 * std::sin(t * 1.5));              // raise_l_i_eyebrow
  v.set(32, 120.0 * std::sin(t * 1.5));
  v.set(23, 20000.0 * std::sin(t * 2.5));            // yaw_l_eyeball
  v.set(24, 20000.0 * std::sin(t * 2.5));
  v.set(48, 12000.0 * std::sin(t * 1.7));            // head_pitch
  v.set(49, 30000.0 * std::sin(t * 1.3));            // head_yaw
  v.set(50, 8000.0 * std::sin(t * 0.9));             // head_roll
  return v;
}

// Inside a face region: the mean angle between three.js's normals and ours, and
// the share of pixels more than 10 degrees apart (today's figures on Song:
// at most 0.43 deg and 0.7%; the broken lip target: 2.04 deg and 4.9%).
constexpr double kMaxMeanAngleDeg = 1.0;
constexpr double kMaxShareOver10 = 0.02;

// Our reference normal pass: animate()'s positions rasterized with the camera;
// per pixel the view-space unit normal of the nearest triangle, turned to face
// the viewer (as three.js's flat shading does), or 0 where nothing is drawn.
std::vector<glm::vec3> normal_pass(const MeshPositions& positions, const Face& face, const player::Camera& cam,
                                   int size) {
  player::Rasterizer raster;
  raster.resize(size, size);
  raster.clear();
  std::vector<std::pair<int, int>> tri;  // id -> (mesh, triangle)
  for (size_t m = 0; m < face.meshes.size(); ++m)
    for (size_t t = 0; t < face.meshes[m].triangles.size(); ++t) {
      const glm::uvec3& tr = face.meshes[m].triangles[t];
      player::ScreenVertex v[3];
      for (int c = 0; c < 3; ++c)
        v[c] = player::to_screen(cam.view_projection * glm::vec4(positions[m][tr[c]], 1.0f), size, size);
      if (!v[0].valid || !v[1].valid || !v[2].valid) continue;
      raster.draw(v[0], v[1], v[2], static_cast<std::uint32_t>(tri.size()));
      tri.emplace_back(static_cast<int>(m), static_cast<int>(t));
    }
  std::vector<glm::vec3> out(static_cast<size_t>(size) * static_cast<size_t>(size), glm::vec3(0.0f));
  for (size_t p = 0; p < out.size(); ++p) {
    const std::uint32_t id = raster.ids()[p];
    if (id == player::kNoTriangle) continue;
    const auto [m, t] = tri[id];
    const glm::uvec3& tr = face.meshes[static_cast<size_t>(m)].triangles[static_cast<size_t>(t)];
    glm::dvec3 q[3];
    for (int c = 0; c < 3; ++c)
      q[c] = glm::dvec3(cam.view * glm::vec4(positions[static_cast<size_t>(m)][tr[c]], 1.0f));
    glm::dvec3 n = glm::cross(q[1] - q[0], q[2] - q[0]);
    const double len = glm::length(n);
    if (!(len > 0.0)) continue;
    n /= len;
    if (glm::dot(n, -q[0]) < 0.0) n = -n;
    out[p] = glm::vec3(n);
  }
  return out;
}

// A pixel box around some feature points (where they are at this frame),
// padded by `pad` pixels; empty when the face has none of them on a vertex.
struct Box {
  std::string name;
  int x0 = 0, y0 = 0, x1 = -1, y1 = -1;
};

Box fp_box(const std::string& name, const std::vector<FpId>& fps, const Face& face, const MeshPositions& positions,
           const player::Camera& cam, int size, int pad) {
  Box b{name, size, size, -1, -1};
  for (FpId id : fps) {
    if (!face.has_fp(id)) continue;
    const FeaturePoint& fp = *face.fps[static_cast<size_t>(fp_dense_index(id))];
    if (fp.mesh < 0) continue;
    const player::ScreenVertex v = player::to_screen(
        cam.view_projection * glm::vec4(positions[static_cast<size_t>(fp.mesh)][static_cast<size_t>(fp.vertex)], 1.0f),
        size, size);
    b.x0 = std::min(b.x0, static_cast<int>(v.x) - pad);
    b.y0 = std::min(b.y0, static_cast<int>(v.y) - pad);
    b.x1 = std::max(b.x1, static_cast<int>(v.x) + pad);
    b.y1 = std::max(b.y1, static_cast<int>(v.y) + pad);
  }
  b.x0 = std::max(b.x0, 0), b.y0 = std::max(b.y0, 0);
  b.x1 = std::min(b.x1, size - 1), b.y1 = std::min(b.y1, size - 1);
  return b;
}

std::vector<FpId> fp_range(int group, int first, int last) {
  std::vector<FpId> out;
  for (int i = first; i <= last; ++i) out.push_back(FpId{static_cast<std::uint8_t>(group), static_cast<std::uint8_t>(i)});
  return out;
}

// Mean angle (degrees) between three.js's normals and ours inside the box,
// over the pixels both drew; `pixels` gets their count.
double mean_angle(const Image& theirs, const std::vector<glm::vec3>& ours, const Box& b, int size, long* pixels,
                  double* share_over_10) {
  double sum = 0.0;
  long n = 0, over = 0;
  for (int y = b.y0; y <= b.y1; ++y)
    for (int x = b.x0; x <= b.x1; ++x) {
      const size_t p = static_cast<size_t>(y) * static_cast<size_t>(size) + static_cast<size_t>(x);
      const std::uint8_t* c = &theirs.rgba[p * 4];
      if (c[0] == 0 && c[1] == 0 && c[2] == 0) continue;  // background
      if (ours[p] == glm::vec3(0.0f)) continue;
      glm::dvec3 t(c[0] / 127.5 - 1.0, c[1] / 127.5 - 1.0, c[2] / 127.5 - 1.0);
      const double len = glm::length(t);
      if (!(len > 0.0)) continue;
      const double d = std::clamp(glm::dot(t / len, glm::dvec3(ours[p])), -1.0, 1.0);
      const double deg = std::acos(d) * 180.0 / M_PI;
      sum += deg;
      over += deg > 10.0;
      ++n;
    }
  *pixels = n;
  *share_over_10 = n ? double(over) / double(n) : 1.0;
  return n ? sum / double(n) : 180.0;
}

// The field that moves FP 8.3 (left lip corner) most at this pose, or -1.
int lip_corner_field(const Face& face, const Rig& rig, const Pose& pose) {
  const FpId corner{8, 3};
  if (!face.has_fp(corner)) return -1;
  const FeaturePoint& fp = *face.fps[static_cast<size_t>(fp_dense_index(corner))];
  int best = -1;
  double most = 0.0;
  for (size_t f = 0; f < rig.fields.size(); ++f)
    for (const FieldPart& part : rig.fields[f].parts) {
      if (part.mesh != fp.mesh) continue;
      const auto it = std::lower_bound(part.vertices.begin(), part.vertices.end(), static_cast<std::uint32_t>(fp.vertex));
      if (it == part.vertices.end() || *it != static_cast<std::uint32_t>(fp.vertex)) continue;
      const double moved = std::abs(pose.weights[f]) * glm::length(part.deltas[static_cast<size_t>(it - part.vertices.begin())]);
      if (moved > most) most = moved, best = static_cast<int>(f);
    }
  return best;
}

TEST(GltfThreejs, RendersTheFaceAsOurRenderer) {
  const fs::path threejs = test::source_dir() / "tests/threejs";
  // scripts/setup.sh installs chromium and node, scripts/test.sh three.js: missing is a failure.
  FBA_REQUIRE_TOOL("chromium");
  FBA_REQUIRE_TOOL("node");
  FBA_REQUIRE_NPM("tests/threejs", "three");

  // FBA_THREEJS_FACE=path picks another face (e.g. a face being developed).
  std::vector<std::pair<std::string, Face>> faces;
  if (const char* path = std::getenv("FBA_THREEJS_FACE")) {
    Face f;
    ASSERT_TRUE(player::load_face(path, player::FaceLoadOptions{}, &f).ok()) << path;
    faces.emplace_back(fs::path(path).stem().string(), std::move(f));
  } else {
    faces = test::rig_test_faces();
  }
  ASSERT_FALSE(faces.empty()) << "no test face (samples/faces/*.glb are committed)";
  const std::string face_name = faces[0].first;
  const Face& face = faces[0].second;
  Rig rig;
  ASSERT_TRUE(build_rig(face, RigOptions{}, &rig).ok());

  constexpr int kFrames = 50;
  player::ExportAnimation anim;
  anim.name = "motion";
  anim.frame_rate = 25.0;
  std::vector<FapValues> values;
  RigFrame rig_frame = make_frame(rig);
  for (int f = 0; f < kFrames; ++f) {
    values.push_back(motion(f));
    animate(rig, values.back(), &rig_frame);  // the pose as the player shows it (folds limited)
    anim.poses.push_back(rig_frame.pose);
  }
  const fs::path dir = fs::temp_directory_path() / ("fba_threejs_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  ASSERT_TRUE(player::write_gltf_export(face, rig, &anim, player::ExportOptions{}, (dir / "anim.glb").string()).ok());
  // The negative control: the same export with the target that moves the left
  // lip corner most (at frame 12, mid-smile) turned around.
  const int broken_field = lip_corner_field(face, rig, anim.poses[12]);
  ASSERT_GE(broken_field, 0) << "no field moves FP 8.3";
  Rig broken = rig;
  for (FieldPart& part : broken.fields[static_cast<size_t>(broken_field)].parts)
    for (glm::vec3& d : part.deltas) d = -d;
  ASSERT_TRUE(
      player::write_gltf_export(face, broken, &anim, player::ExportOptions{}, (dir / "broken.glb").string()).ok());
  std::printf("negative control: field '%s' turned around\n", rig.fields[static_cast<size_t>(broken_field)].name.c_str());

  constexpr int kSize = 320;
  player::RenderOptions ro;
  ro.width = ro.height = kSize;
  ro.supersample = 1;
  player::Renderer renderer;
  ASSERT_TRUE(renderer.init(face, ro).ok());
  const player::Camera& cam = renderer.camera();

  const std::vector<int> frames = {0, 12, 25, 37, 49};
  std::string times;
  for (int f : frames) times += (times.empty() ? "" : ",") + std::to_string(f / 25.0);

  // Serve the page and the files on localhost, on a port the system picks (a
  // fixed or pid-derived one can be taken by another test's connection).
  Server server;
  std::fflush(stdout);  // the child must not print our buffered lines again
  server.pid = fork();
  ASSERT_GE(server.pid, 0);
  if (server.pid == 0) {
    const std::string log = (dir / "server.log").string();
    if (!std::freopen(log.c_str(), "w", stdout) || !std::freopen(log.c_str(), "a", stderr)) _exit(127);
    execlp("node", "node", (threejs / "serve.js").c_str(), "0", dir.c_str(),
           static_cast<char*>(nullptr));
    _exit(127);
  }
  auto ready = [&] {  // the whole "listening PORT" line is written
    const std::string log = slurp(dir / "server.log");
    const size_t at = log.find("listening ");
    return at != std::string::npos && log.find('\n', at) != std::string::npos;
  };
  for (int i = 0; i < 100 && !ready(); ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  const std::string server_log = slurp(dir / "server.log");
  const size_t listening = server_log.find("listening ");
  ASSERT_NE(listening, std::string::npos) << server_log;
  const int port = std::atoi(server_log.c_str() + listening + 10);
  ASSERT_GT(port, 0) << server_log;

  const std::string url = "http://127.0.0.1:" + std::to_string(port) +
                          "/silhouette.html?files=/data/anim.glb,/data/broken.glb&w=" + std::to_string(kSize) +
                          "&h=" + std::to_string(kSize) + "&times=" + times + "&view=" + matrix_param(cam.view) +
                          "&proj=" + matrix_param(cam.projection);
  // The page POSTs its result (serve.js writes result.json); chromium runs until then, in real time: a
  // virtual-time budget (--dump-dom) ran out before the page finished on a loaded machine.
  const std::string cmd =
      "exec timeout 300 chromium --headless --no-sandbox --disable-gpu --disable-quic --no-first-run "
      "--disable-background-networking --disable-component-update --disable-sync --enable-unsafe-swiftshader "
      "--use-angle=swiftshader --user-data-dir=" +
      quote(dir / "profile") + " '" + url + "' > /dev/null 2> " + quote(dir / "chromium.log");
  std::fflush(stdout);
  const pid_t browser = fork();
  ASSERT_GE(browser, 0);
  if (browser == 0) {
    setpgid(0, 0);  // chromium and its children in one group, ended together below
    execl("/bin/sh", "sh", "-c", cmd.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  setpgid(browser, browser);
  const fs::path result_file = dir / "result.json";
  int browser_status = 0;
  bool browser_ended = false;
  const auto t0 = std::chrono::steady_clock::now();
  while (!fs::exists(result_file) && std::chrono::steady_clock::now() - t0 < std::chrono::seconds(290)) {
    if (waitpid(browser, &browser_status, WNOHANG) == browser) {
      browser_ended = true;
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  const double waited = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  kill(-browser, SIGTERM);
  if (!browser_ended) waitpid(browser, &browser_status, 0);
  ASSERT_TRUE(fs::exists(result_file)) << "the page posted no result in " << waited << " s (chromium "
                                       << (browser_ended ? "ended" : "still running") << "):\n"
                                       << slurp(dir / "chromium.log");
  std::printf("the page finished in %.1f s\n", waited);
  const std::string text = slurp(result_file);
  ASSERT_FALSE(text.empty());
  const nlohmann::json result = nlohmann::json::parse(text);
  ASSERT_TRUE(result.at("ok").get<bool>()) << result.dump();
  ASSERT_EQ(result.at("files").size(), 2u);
  for (const nlohmann::json& file : result.at("files")) {
    EXPECT_EQ(file.at("animation").get<std::string>(), "motion");
    EXPECT_EQ(file.at("meshes").get<int>(), static_cast<int>(face.meshes.size()));
    EXPECT_EQ(file.at("skinned").get<int>(), static_cast<int>(face.meshes.size()));
    ASSERT_EQ(file.at("frames").at("silhouette").size(), frames.size());
    ASSERT_EQ(file.at("frames").at("normal").size(), frames.size());
  }
  auto frame_image = [&](int file, const char* pass, size_t i) {
    const std::string data_url = result.at("files")[static_cast<size_t>(file)].at("frames").at(pass)[i].get<std::string>();
    const std::vector<std::uint8_t> png = base64_decode(data_url.substr(data_url.find(',') + 1));
    Image img;
    EXPECT_TRUE(player::decode_image(png.data(), png.size(), "three.js frame", &img).ok());
    EXPECT_EQ(img.width, kSize);
    EXPECT_EQ(img.height, kSize);
    return img;
  };

  const bool keep = std::getenv("FBA_KEEP_THREEJS") != nullptr;
  const int pad = kSize / 40;
  RigFrame rf = make_frame(rig);
  Image ours;
  double worst_good = 0.0, broken_lips = 0.0, worst_share = 0.0, broken_share = 0.0;
  for (size_t i = 0; i < frames.size(); ++i) {
    const int frame = frames[i];
    animate(rig, values[static_cast<size_t>(frame)], &rf);
    ASSERT_TRUE(renderer.render(rf.positions, &ours).ok());
    // Silhouettes: ours = not the background colour; three.js = white on black.
    const Image theirs = frame_image(0, "silhouette", i);
    ASSERT_EQ(theirs.rgba.size(), ours.rgba.size());
    long both = 0, either = 0;
    Image diff = ours;
    for (int p = 0; p < kSize * kSize; ++p) {
      const std::uint8_t* o = &ours.rgba[static_cast<size_t>(p) * 4];
      const bool in_ours = o[0] != ro.background[0] || o[1] != ro.background[1] || o[2] != ro.background[2];
      const bool in_theirs = theirs.rgba[static_cast<size_t>(p) * 4] > 127;
      both += in_ours && in_theirs;
      either += in_ours || in_theirs;
      std::uint8_t* d = &diff.rgba[static_cast<size_t>(p) * 4];
      d[0] = in_ours && !in_theirs ? 255 : 0;  // red: only ours
      d[1] = in_ours && in_theirs ? 160 : 0;   // green: both
      d[2] = in_theirs && !in_ours ? 255 : 0;  // blue: only three.js
      d[3] = 255;
    }
    const double iou = either ? double(both) / double(either) : 0.0;
    EXPECT_GT(iou, 0.95) << "frame " << frame;

    // Normals inside the face.
    const std::vector<glm::vec3> reference = normal_pass(rf.positions, face, cam, kSize);
    const std::vector<Box> boxes = {
        fp_box("lips", [] { auto v = fp_range(8, 1, 10); auto w = fp_range(2, 2, 9); v.insert(v.end(), w.begin(), w.end()); return v; }(),
               face, rf.positions, cam, kSize, pad),
        fp_box("left eye", fp_range(3, 1, 14), face, rf.positions, cam, kSize, pad),
        fp_box("brows", fp_range(4, 1, 6), face, rf.positions, cam, kSize, pad)};
    std::printf("%s frame %d (t = %.2f s): silhouette overlap %.4f; mean normal angle", face_name.c_str(), frame,
                frame / 25.0, iou);
    for (int file = 0; file < 2; ++file) {
      const Image normals = frame_image(file, "normal", i);
      std::printf(file == 0 ? "" : "; broken file");
      for (const Box& box : boxes) {
        if (box.x1 < box.x0) continue;
        long pixels = 0;
        double share = 0.0;
        const double angle = mean_angle(normals, reference, box, kSize, &pixels, &share);
        std::printf(" %s %.2f deg (%ld px, %.1f%% over 10 deg)", box.name.c_str(), angle, pixels, 100.0 * share);
        if (file == 0) {
          EXPECT_GT(pixels, 50) << box.name << " frame " << frame;
          EXPECT_LT(angle, kMaxMeanAngleDeg) << box.name << " frame " << frame;
          EXPECT_LT(share, kMaxShareOver10) << box.name << " frame " << frame;
          worst_good = std::max(worst_good, angle);
          worst_share = std::max(worst_share, share);
        } else if (box.name == "lips" && frame == 12) {
          broken_lips = angle;
          broken_share = share;
        }
      }
      if (keep) (void)player::write_png((dir / ("threejs_normal_" + std::to_string(file) + "_" + std::to_string(frame) + ".png")).string(), normals);
    }
    std::printf("\n");
    if (keep) {
      Image ref = ours;
      for (size_t p = 0; p < reference.size(); ++p)
        for (int c = 0; c < 3; ++c)
          ref.rgba[p * 4 + static_cast<size_t>(c)] =
              reference[p] == glm::vec3(0.0f) ? 0 : static_cast<std::uint8_t>(std::lround(127.5 * (reference[p][c] + 1.0)));
      (void)player::write_png((dir / ("ours_normal_" + std::to_string(frame) + ".png")).string(), ref);
      (void)player::write_png((dir / ("ours_" + std::to_string(frame) + ".png")).string(), ours);
      (void)player::write_png((dir / ("threejs_" + std::to_string(frame) + ".png")).string(), theirs);
      (void)player::write_png((dir / ("diff_" + std::to_string(frame) + ".png")).string(), diff);
    }
  }
  std::printf("worst mean normal angle %.2f deg (limit %.1f), %.1f%% over 10 deg (limit %.0f%%); broken lip target at "
              "frame 12: %.2f deg, %.1f%%\n",
              worst_good, kMaxMeanAngleDeg, 100.0 * worst_share, 100.0 * kMaxShareOver10, broken_lips,
              100.0 * broken_share);
  EXPECT_GT(broken_lips, kMaxMeanAngleDeg) << "a wrong lip target does not fail the normal check";
  EXPECT_GT(broken_share, kMaxShareOver10) << "a wrong lip target does not fail the normal check";
  if (keep)
    std::printf("images kept in %s\n", dir.c_str());
  else
    fs::remove_all(dir);
}

}  // namespace
}  // namespace fba
