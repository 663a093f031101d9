// fbaplayer export --html: the page plays the exported file in a browser,
// offline. Headless Chromium (Debian's, software WebGL, every host name
// unresolvable so nothing can come from the network) opens the page from disk
// (file://, as a user double-clicking it) twice:
//   - as it opens: the page gets ready (three.js and the model load from inside
//     it), has the play/pause button, the time slider and the audio element,
//     the animation's duration is the stream's, and it plays (time advances);
//   - at #t=0.48 with the player's camera and the controls hidden: the
//     screenshot shows the face where our renderer draws it (silhouette
//     overlap > 95%) in colours close to ours (mean difference inside the face
//     under kMaxColourDiff of 255).
// FBA_KEEP_HTML=1 keeps the files in the temp folder.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <sys/wait.h>
#include <unistd.h>

#include <nlohmann/json.hpp>

#include "fba/mapping/animate.h"
#include "fba/mapping/fap_mapping.h"
#include "fba/mapping/build_rig.h"
#include "fba/rig/rig.h"
#include "player/io/face_io.h"
#include "player/io/image_file.h"
#include "player/playback/playback.h"
#include "player/render/png.h"
#include "player/render/renderer.h"
#include "tests/support/cli_run.h"
#include "tests/support/shared_data.h"

namespace fba {
namespace {

namespace fs = std::filesystem;

constexpr double kMaxColourDiff = 40.0;  // mean |RGB difference| inside the face, of 255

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

// One second of a 440 Hz tone, 8 kHz mono 16-bit PCM WAV.
void write_wav(const fs::path& path) {
  const std::uint32_t rate = 8000, n = rate;
  std::ofstream out(path, std::ios::binary);
  auto u32 = [&](std::uint32_t v) { out.write(reinterpret_cast<const char*>(&v), 4); };
  auto u16 = [&](std::uint16_t v) { out.write(reinterpret_cast<const char*>(&v), 2); };
  out.write("RIFF", 4), u32(36 + n * 2), out.write("WAVEfmt ", 8), u32(16), u16(1), u16(1), u32(rate), u32(rate * 2),
      u16(2), u16(16), out.write("data", 4), u32(n * 2);
  for (std::uint32_t i = 0; i < n; ++i) u16(static_cast<std::uint16_t>(static_cast<std::int16_t>(8000 * std::sin(2 * M_PI * 440 * i / rate))));
}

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

std::string chromium(const fs::path& profile) {
  return "timeout 180 chromium --headless --no-sandbox --disable-gpu --disable-quic --no-first-run "
         "--disable-background-networking --disable-component-update --disable-sync --enable-unsafe-swiftshader "
         "--use-angle=swiftshader --host-resolver-rules='MAP * ~NOTFOUND' --user-data-dir=" +
         quote(profile) + " ";
}

TEST(GltfHtml, PagePlaysOfflineAndShowsTheFace) {
  ASSERT_EQ(run("chromium --version > /dev/null 2>&1"), 0) << "chromium missing: bash scripts/setup.sh";
  const fs::path dir = fs::temp_directory_path() / ("fba_html_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path face_path = test::source_dir() / "samples/faces/song.glb";
  const fs::path stream = test::source_dir() / "samples/streams/joy.fap";
  write_wav(dir / "voice.wav");
  ASSERT_EQ(run(std::string(FBAPLAYER_PATH) + " export " + quote(stream) + " --face " + quote(face_path) + " -o " +
                quote(dir / "joy.glb") + " --html --audio " + quote(dir / "voice.wav") + " > " +
                quote(dir / "export.log") + " 2>&1"),
            0)
      << slurp(dir / "export.log");
  const fs::path page = dir / "joy.html";
  ASSERT_TRUE(fs::exists(page)) << slurp(dir / "export.log");
  const std::string html = slurp(page);
  EXPECT_NE(html.find("<audio id=\"audio\" preload=\"auto\" src=\"voice.wav\">"), std::string::npos);
  EXPECT_NE(html.find("MIT"), std::string::npos) << "three.js licence notice";

  // 1. It opens, has its controls, and plays.
  std::string dom;
  for (int attempt = 0; attempt < 3 && dom.find("\"ready\":true") == std::string::npos; ++attempt) {
    fs::remove_all(dir / "profile");
    ASSERT_EQ(run(chromium(dir / "profile") + "--window-size=240,180 --virtual-time-budget=2000 --dump-dom " +
                  quote("file://" + page.string()) +
                  " > " + quote(dir / "dom.html") + " 2> " + quote(dir / "chromium.log")),
              0)
        << slurp(dir / "chromium.log");
    dom = slurp(dir / "dom.html");
  }
  const size_t a = dom.find("<pre id=\"state\">");
  const size_t b = dom.find("</pre>", a);
  ASSERT_TRUE(a != std::string::npos && b != std::string::npos) << dom.substr(0, 1000);
  const nlohmann::json state = nlohmann::json::parse(dom.substr(a + 16, b - a - 16));
  std::printf("page state after 2 s (virtual): %s\n", state.dump().c_str());
  ASSERT_TRUE(state.at("ready").get<bool>()) << state.dump();
  EXPECT_EQ(state.at("error").get<std::string>(), "");
  EXPECT_NEAR(state.at("duration").get<double>(), 107.0 / 25.0, 1e-3);  // joy.fap: 108 frames at 25 fps
  EXPECT_GT(state.at("time").get<double>(), 0.5) << "the animation did not play";
  EXPECT_TRUE(state.at("audio").get<bool>());
  EXPECT_NE(dom.find("<button id=\"play\""), std::string::npos);
  EXPECT_NE(dom.find("<input id=\"time\" type=\"range\""), std::string::npos);

  // 2. At t = 0.48 s (frame 12) with our camera: the face where we draw it.
  constexpr int kSize = 320;
  Face face;
  ASSERT_TRUE(player::load_face(face_path.string(), player::FaceLoadOptions{}, &face).ok());
  Rig rig;
  ASSERT_TRUE(build_rig(face, RigOptions{}, &rig).ok());
  player::Playback playback;
  ASSERT_TRUE(playback.open(stream.string()).ok());
  FapValues v, at12;
  std::int64_t frame = 0;
  while (playback.next(&v, &frame))
    if (frame == 12) at12 = v;
  RigFrame rf = make_frame(rig);
  animate(rig, at12, &rf);
  player::RenderOptions ro;
  ro.width = ro.height = kSize;
  player::Renderer renderer;
  ASSERT_TRUE(renderer.init(face, ro).ok());
  Image ours;
  ASSERT_TRUE(renderer.render(rf.positions, &ours).ok());
  const std::string url = "file://" + page.string() + "#t=0.48&ui=0&view=" + matrix_param(renderer.camera().view) +
                          "&proj=" + matrix_param(renderer.camera().projection);
  double iou = 0.0, colour = 255.0;
  for (int attempt = 0; attempt < 3 && iou < 0.5; ++attempt) {  // a loaded machine can miss the budget
    fs::remove_all(dir / "profile");
    fs::remove(dir / "shot.png");
    ASSERT_EQ(run(chromium(dir / "profile") + "--window-size=" + std::to_string(kSize) + "," + std::to_string(kSize) +
                  " --virtual-time-budget=8000 --screenshot=" + quote(dir / "shot.png") + " " + quote(url) + " > " +
                  quote(dir / "chromium.log") + " 2>&1"),
              0)
        << slurp(dir / "chromium.log");
    Image shot;
    ASSERT_TRUE(player::read_image_file((dir / "shot.png").string(), &shot).ok());
    ASSERT_EQ(shot.width, kSize);
    ASSERT_EQ(shot.height, kSize);
    long both = 0, either = 0;
    double diff = 0.0;
    for (size_t p = 0; p < static_cast<size_t>(kSize * kSize); ++p) {
      const std::uint8_t* o = &ours.rgba[p * 4];
      const std::uint8_t* t = &shot.rgba[p * 4];
      auto off_background = [&](const std::uint8_t* c, int tol) {
        return std::abs(c[0] - ro.background[0]) > tol || std::abs(c[1] - ro.background[1]) > tol ||
               std::abs(c[2] - ro.background[2]) > tol;
      };
      const bool in_ours = off_background(o, 0), in_theirs = off_background(t, 2);
      both += in_ours && in_theirs;
      either += in_ours || in_theirs;
      if (in_ours && in_theirs)
        diff += (std::abs(o[0] - t[0]) + std::abs(o[1] - t[1]) + std::abs(o[2] - t[2])) / 3.0;
    }
    iou = either ? double(both) / double(either) : 0.0;
    colour = both ? diff / double(both) : 255.0;
    std::printf("screenshot at t = 0.48 s: silhouette overlap with our frame %.4f, mean colour difference %.1f / 255\n",
                iou, colour);
  }
  EXPECT_GT(iou, 0.95);
  EXPECT_LT(colour, kMaxColourDiff);
  if (std::getenv("FBA_KEEP_HTML")) {
    (void)player::write_png((dir / "ours.png").string(), ours);
    std::printf("files kept in %s\n", dir.c_str());
  } else {
    fs::remove_all(dir);
  }
}

}  // namespace
}  // namespace fba
