// The exported glTF plays elsewhere: three.js (npm `three`, tests/threejs/) in
// headless Chromium loads the .glb from a localhost server, renders the
// animation's silhouettes at a few times through fbaplayer's own camera
// matrices, and each must overlap our renderer's silhouette of animate() at
// that time by more than 95% (intersection over union).
//
// FBA_KEEP_THREEJS=1 keeps the frames (ours, three.js, diff) in the temp folder.
// Skips cleanly when chromium, node or the three package is missing:
//   apt-get install -y chromium && npm ci --prefix tests/threejs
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
#include "fba/mapping/fap_mapping.h"
#include "fba/mapping/build_rig.h"
#include "fba/rig/rig.h"
#include "player/render/camera.h"
#include "player/gltf/gltf_export.h"
#include "player/io/image_file.h"
#include "player/render/png.h"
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

std::string html_unescape(std::string s) {
  for (auto [from, to] : {std::pair<const char*, const char*>{"&quot;", "\""}, {"&lt;", "<"}, {"&gt;", ">"},
                          {"&#39;", "'"}, {"&amp;", "&"}}) {
    for (size_t p = 0; (p = s.find(from, p)) != std::string::npos; p += std::strlen(to))
      s.replace(p, std::strlen(from), to);
  }
  return s;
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

TEST(GltfThreejs, SilhouettesMatchOurRenderer) {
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

  constexpr int kSize = 256;
  player::RenderOptions ro;
  ro.width = ro.height = kSize;
  ro.supersample = 1;
  player::Renderer renderer;
  ASSERT_TRUE(renderer.init(face, ro).ok());
  const player::Camera& cam = renderer.camera();

  const std::vector<int> frames = {0, 12, 25, 37, 49};
  std::string times;
  for (int f : frames) times += (times.empty() ? "" : ",") + std::to_string(f / 25.0);

  // Serve the page and the file on localhost.
  const int port = 20000 + static_cast<int>(::getpid() % 20000);
  Server server;
  server.pid = fork();
  ASSERT_GE(server.pid, 0);
  if (server.pid == 0) {
    const std::string log = (dir / "server.log").string();
    if (!std::freopen(log.c_str(), "w", stdout) || !std::freopen(log.c_str(), "a", stderr)) _exit(127);
    execlp("node", "node", (threejs / "serve.js").c_str(), std::to_string(port).c_str(), dir.c_str(),
           static_cast<char*>(nullptr));
    _exit(127);
  }
  for (int i = 0; i < 100 && slurp(dir / "server.log").find("listening") == std::string::npos; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  ASSERT_NE(slurp(dir / "server.log").find("listening"), std::string::npos) << slurp(dir / "server.log");

  const std::string url = "http://127.0.0.1:" + std::to_string(port) + "/silhouette.html?file=/data/anim.glb&w=" +
                          std::to_string(kSize) + "&h=" + std::to_string(kSize) + "&times=" + times +
                          "&view=" + matrix_param(cam.view) + "&proj=" + matrix_param(cam.projection);
  const std::string cmd =
      "timeout 180 chromium --headless --no-sandbox --disable-gpu --disable-background-networking "
      "--disable-component-update --disable-sync --no-first-run --enable-unsafe-swiftshader "
      "--use-angle=swiftshader --user-data-dir=" +
      quote(dir / "profile") + " --virtual-time-budget=60000 --dump-dom '" + url + "' > " + quote(dir / "dom.html") +
      " 2> " + quote(dir / "chromium.log");
  // One retry: on a loaded machine the page can miss chromium's virtual-time budget.
  std::string dom;
  for (int attempt = 0; attempt < 2; ++attempt) {
    fs::remove_all(dir / "profile");
    const int rc = std::system(cmd.c_str());
    ASSERT_TRUE(WIFEXITED(rc) && WEXITSTATUS(rc) == 0) << "chromium failed:\n" << slurp(dir / "chromium.log");
    dom = slurp(dir / "dom.html");
    if (dom.find("<pre id=\"result\"></pre>") == std::string::npos) break;
    std::printf("the page did not finish (attempt %d)\n", attempt + 1);
  }
  const size_t a = dom.find("<pre id=\"result\">");
  const size_t b = dom.find("</pre>", a);
  ASSERT_TRUE(a != std::string::npos && b != std::string::npos) << dom.substr(0, 2000);
  const std::string text = html_unescape(dom.substr(a + 17, b - a - 17));
  ASSERT_FALSE(text.empty()) << "the page did not finish:\n" << slurp(dir / "chromium.log");
  const nlohmann::json result = nlohmann::json::parse(text);
  ASSERT_TRUE(result.at("ok").get<bool>()) << result.dump();
  EXPECT_EQ(result.at("animation").get<std::string>(), "motion");
  EXPECT_EQ(result.at("meshes").get<int>(), static_cast<int>(face.meshes.size()));
  EXPECT_EQ(result.at("skinned").get<int>(), static_cast<int>(face.meshes.size()));
  ASSERT_EQ(result.at("frames").size(), frames.size());

  RigFrame rf = make_frame(rig);
  Image ours;
  for (size_t i = 0; i < frames.size(); ++i) {
    const std::string data_url = result.at("frames")[i].get<std::string>();
    const std::vector<std::uint8_t> png = base64_decode(data_url.substr(data_url.find(',') + 1));
    Image theirs;
    ASSERT_TRUE(player::decode_image(png.data(), png.size(), "three.js frame", &theirs).ok());
    ASSERT_EQ(theirs.width, kSize);
    ASSERT_EQ(theirs.height, kSize);
    animate(rig, values[static_cast<size_t>(frames[i])], &rf);
    ASSERT_TRUE(renderer.render(rf.positions, &ours).ok());
    // Silhouettes: ours = not the background colour; three.js = white on black.
    long both = 0, either = 0;
    Image diff = ours;
    for (int p = 0; p < kSize * kSize; ++p) {
      const std::uint8_t* o = &ours.rgba[static_cast<size_t>(p) * 4];
      const bool in_ours = o[0] != ro.background[0] || o[1] != ro.background[1] || o[2] != ro.background[2];
      const bool in_theirs = theirs.rgba[static_cast<size_t>(p) * 4] > 127;
      both += in_ours && in_theirs;
      either += in_ours || in_theirs;
      std::uint8_t* d = &diff.rgba[static_cast<size_t>(p) * 4];
      d[0] = in_ours && !in_theirs ? 255 : 0;        // red: only ours
      d[1] = in_ours && in_theirs ? 160 : 0;         // green: both
      d[2] = in_theirs && !in_ours ? 255 : 0;        // blue: only three.js
      d[3] = 255;
    }
    const double iou = either ? double(both) / double(either) : 0.0;
    std::printf("%s frame %d (t = %.2f s): silhouette overlap %.4f\n", face_name.c_str(), frames[i],
                frames[i] / 25.0, iou);
    EXPECT_GT(iou, 0.95) << "frame " << frames[i];
    if (std::getenv("FBA_KEEP_THREEJS")) {
      (void)player::write_png((dir / ("ours_" + std::to_string(frames[i]) + ".png")).string(), ours);
      (void)player::write_png((dir / ("threejs_" + std::to_string(frames[i]) + ".png")).string(), theirs);
      (void)player::write_png((dir / ("diff_" + std::to_string(frames[i]) + ".png")).string(), diff);
    }
  }
  if (std::getenv("FBA_KEEP_THREEJS"))
    std::printf("images kept in %s\n", dir.c_str());
  else
    fs::remove_all(dir);
}

}  // namespace
}  // namespace fba
