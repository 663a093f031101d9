// `fbaplayer play` end to end, under a virtual X server (ctest runs this
// binary through xvfb-run, see tests/CMakeLists.txt) with SDL's disk or dummy
// audio driver.
//
// Independent checks: the window is captured by xwd (x11-apps, the X server's
// own copy of the window) and decoded here (XWD format, X11R6 XWDFile.h); the
// reference frames come from `fbaplayer render` read back with stb_image
// (player/image_file.h); the audio position is the size of the file SDL's disk
// driver writes; latency is measured from the moment this test wrote a frame
// to the player's on-screen time stamp (--frame-log, the same steady clock).
//
// Timed checks are the (a 4 s stream in 4 s ± 5 %, latency under 2
// frame periods, the frame at an audio position ± 1 frame) on 64x64 frames, so
// that rendering costs a few ms even on a loaded machine.
#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "codec/fba_decoder.h"
#include "player/io/image_file.h"
#include "tests/support/cli_run.h"
#include "tests/support/shared_data.h"

namespace {

namespace fs = std::filesystem;

std::int64_t now_ns() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);  // what std::chrono::steady_clock reads on Linux
  return static_cast<std::int64_t>(ts.tv_sec) * 1000000000 + ts.tv_nsec;
}

void sleep_until_ns(std::int64_t t) {
  const std::int64_t d = t - now_ns();
  if (d > 0) std::this_thread::sleep_for(std::chrono::nanoseconds(d));
}

fs::path temp_dir(const std::string& name) {
  const fs::path d = fs::path(FBA_BINARY_DIR) / "tests" / ("play_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

std::string read_file(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

// A child process: fbaplayer with arguments, optional stdin pipe, stdout and
// stderr into files, extra environment variables.
struct Child {
  pid_t pid = -1;
  int stdin_fd = -1;  // write end when piped
  fs::path out, err;
  int code = -100;  // exit code; -(signal) when killed by a signal

  bool start(const std::vector<std::string>& args, const fs::path& dir, bool pipe_stdin,
             const std::map<std::string, std::string>& env = {}, bool no_display = false) {
    out = dir / "stdout.txt";
    err = dir / "stderr.txt";
    int p[2] = {-1, -1};
    if (pipe_stdin && ::pipe(p) != 0) return false;
    pid = ::fork();
    if (pid < 0) return false;
    if (pid == 0) {
      if (pipe_stdin) {
        ::dup2(p[0], 0);
        ::close(p[0]);
        ::close(p[1]);
      } else {
        const int devnull = ::open("/dev/null", O_RDONLY);
        ::dup2(devnull, 0);
      }
      const int o = ::open(out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      const int e = ::open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      ::dup2(o, 1);
      ::dup2(e, 2);
      // Under ASan: SDL's X11 and D-Bus libraries (loaded by SDL, unloaded by
      // SDL_Quit) leave allocations LeakSanitizer reports at exit from modules it
      // can no longer name, so leak checking is off for the player; memory errors
      // are still reported.
      ::setenv("LSAN_OPTIONS", "detect_leaks=0", 1);
      for (const auto& [k, v] : env) ::setenv(k.c_str(), v.c_str(), 1);
      if (::chdir(dir.c_str()) != 0) ::_exit(126);  // `s` saves into the test's folder
      if (no_display) ::unsetenv("DISPLAY");
      ::unsetenv("WAYLAND_DISPLAY");
      fba::test::exec_fbaplayer(args);
    }
    if (pipe_stdin) {
      ::close(p[0]);
      stdin_fd = p[1];
    }
    return true;
  }
  void close_stdin() {
    if (stdin_fd >= 0) ::close(stdin_fd);
    stdin_fd = -1;
  }
  // Waits up to `seconds`; kills the child after that (code = -SIGKILL).
  int wait(double seconds) {
    const std::int64_t end = now_ns() + static_cast<std::int64_t>(seconds * 1e9);
    int st = 0;
    for (;;) {
      const pid_t r = ::waitpid(pid, &st, WNOHANG);
      if (r == pid) break;
      if (now_ns() > end) {
        ::kill(pid, SIGKILL);
        ::waitpid(pid, &st, 0);
        break;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    code = WIFEXITED(st) ? WEXITSTATUS(st) : -WTERMSIG(st);
    pid = -1;
    return code;
  }
  ~Child() {
    close_stdin();
    if (pid > 0) {
      ::kill(pid, SIGKILL);
      ::waitpid(pid, nullptr, 0);
    }
  }
  std::string stderr_text() const { return read_file(err); }
  std::string stdout_text() const { return read_file(out); }
};

// --frame-log lines: frame, on-screen ns, arrival ns.
struct Shown {
  std::int64_t frame, on_screen_ns, arrival_ns;
};
std::vector<Shown> read_frame_log(const fs::path& p) {
  std::vector<Shown> v;
  std::ifstream f(p);
  Shown s{};
  while (f >> s.frame >> s.on_screen_ns >> s.arrival_ns) v.push_back(s);
  return v;
}

// A .fap 2.1 text stream: frame k sets FAP 3 open_jaw = jaw(k) and FAP 49 head_yaw = yaw(k).
struct FapLines {
  std::string header;
  std::vector<std::string> frames;  // mask line + value line, each ending in '\n'
  std::string all() const {
    std::string s = header;
    for (const auto& f : frames) s += f;
    return s;
  }
};
FapLines make_fap(int frames, double rate, int jaw_step, int yaw_step, int jaw0 = 0) {
  FapLines f;
  char head[128];
  std::snprintf(head, sizeof head, "2.1 play_test %g %d\n", rate, frames);
  f.header = head;
  for (int k = 0; k < frames; ++k) {
    std::string mask;
    for (int n = 1; n <= 68; ++n) mask += (n == 3 || n == 49) ? "1 " : "0 ";
    mask.back() = '\n';
    f.frames.push_back(mask + std::to_string(k) + " " + std::to_string(jaw0 + jaw_step * k) + " " +
                       std::to_string(yaw_step * k) + "\n");
  }
  return f;
}

// A busier stream for the binary tests: FAPs 3..12 and 48..50 move every frame
// (pseudo-random steps), so each P plane takes several bytes as a live
// encoder's would, not the 2-3 bits of a constant step.
FapLines make_busy_fap(int frames, double rate, unsigned seed) {
  FapLines f;
  char head[128];
  std::snprintf(head, sizeof head, "2.1 play_busy %g %d\n", rate, frames);
  f.header = head;
  auto used = [](int n) { return (n >= 3 && n <= 12) || (n >= 48 && n <= 50); };
  std::string mask;
  for (int n = 1; n <= 68; ++n) mask += used(n) ? "1 " : "0 ";
  mask.back() = '\n';
  unsigned x = seed;
  for (int k = 0; k < frames; ++k) {
    std::string line = std::to_string(k);
    for (int n = 3; n <= 68; ++n)
      if (used(n)) {
        x = x * 1103515245u + 12345u;
        line += " " + std::to_string(static_cast<int>((x >> 16) % 201) - 100 + (n >= 48 ? 1500 * k : 0));
      }
    f.frames.push_back(mask + line + "\n");
  }
  return f;
}

void write_text(const fs::path& p, const std::string& s) {
  std::ofstream f(p, std::ios::binary);
  f << s;
}

// An XWD window dump (X11 XWDFile.h: 25 big-endian CARD32 header fields, the
// window name, ncolors 12-byte colour entries, then the pixels) as RGB.
struct Rgb {
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgb;
};
bool parse_xwd(const std::string& data, Rgb* out, std::string* why) {
  if (data.size() < 100) return *why = "xwd file too short", false;
  auto be32 = [&](size_t at) {
    const auto* b = reinterpret_cast<const unsigned char*>(data.data()) + at;
    return (std::uint32_t{b[0]} << 24) | (std::uint32_t{b[1]} << 16) | (std::uint32_t{b[2]} << 8) | b[3];
  };
  const std::uint32_t header_size = be32(0), version = be32(4), format = be32(8), width = be32(16),
                      height = be32(20), byte_order = be32(28), bpp = be32(44), bytes_per_line = be32(48),
                      red = be32(56), green = be32(60), blue = be32(64), ncolors = be32(76);
  if (version != 7 || format != 2 /* ZPixmap */ || bpp != 32)
    return *why = "unexpected xwd: version " + std::to_string(version) + " format " + std::to_string(format) +
                  " bpp " + std::to_string(bpp) + " (the X server must run at depth 24)",
           false;
  const size_t pixels = header_size + ncolors * 12;
  if (data.size() < pixels + static_cast<size_t>(bytes_per_line) * height) return *why = "xwd pixels cut", false;
  auto shift = [](std::uint32_t m) {
    int s = 0;
    while (m && !(m & 1)) m >>= 1, ++s;
    return s;
  };
  out->width = static_cast<int>(width);
  out->height = static_cast<int>(height);
  out->rgb.resize(static_cast<size_t>(width) * height * 3);
  for (std::uint32_t y = 0; y < height; ++y)
    for (std::uint32_t x = 0; x < width; ++x) {
      const auto* b = reinterpret_cast<const unsigned char*>(data.data()) + pixels + y * bytes_per_line + x * 4;
      const std::uint32_t v = byte_order == 0
                                  ? (std::uint32_t{b[3]} << 24) | (std::uint32_t{b[2]} << 16) | (b[1] << 8) | b[0]
                                  : (std::uint32_t{b[0]} << 24) | (std::uint32_t{b[1]} << 16) | (b[2] << 8) | b[3];
      std::uint8_t* o = &out->rgb[(static_cast<size_t>(y) * width + x) * 3];
      o[0] = static_cast<std::uint8_t>((v & red) >> shift(red));
      o[1] = static_cast<std::uint8_t>((v & green) >> shift(green));
      o[2] = static_cast<std::uint8_t>((v & blue) >> shift(blue));
    }
  return true;
}

// Captures the window titled `title` with xwd. Empty width on failure (*why says).
Rgb capture_window(const std::string& title, const fs::path& file, std::string* why) {
  Rgb r;
  const std::string cmd = "xwd -silent -name '" + title + "' -out '" + file.string() + "' 2>&1";
  if (std::system(cmd.c_str()) != 0) {
    *why = "xwd failed: " + cmd;
    std::system("xwininfo -root -tree >&2");
    return r;
  }
  if (!parse_xwd(read_file(file), &r, why)) r = Rgb{};
  return r;
}

// Number of channel values that differ, and the largest difference.
struct Diff {
  long count = 0;
  int max = 0;
};
Diff diff(const Rgb& a, const fba::Image& b) {
  Diff d;
  if (a.width != b.width || a.height != b.height) return {1 << 30, 255};
  for (size_t i = 0, n = static_cast<size_t>(a.width) * a.height; i < n; ++i)
    for (int c = 0; c < 3; ++c) {
      const int e = std::abs(int{a.rgb[i * 3 + c]} - int{b.rgba[i * 4 + c]});
      if (e) ++d.count;
      d.max = std::max(d.max, e);
    }
  return d;
}

// Renders frames with `fbaplayer render` and reads them back.
std::vector<fba::Image> render_reference(const fs::path& stream, const fs::path& dir, const std::string& size,
                                         const std::string& frames, const std::string& options = "") {
  const std::string cmd = std::string(FBAPLAYER_PATH) + " render '" + stream.string() + "' -o '" + dir.string() +
                          "' --size " + size + " --frames " + frames + " --quiet --threads 2 " + options + " 2>&1";
  EXPECT_EQ(std::system(cmd.c_str()), 0) << cmd;
  std::vector<fba::Image> v;
  for (int k = 0;; ++k) {
    char name[32];
    std::snprintf(name, sizeof name, "frame_%05d.png", k);
    if (!fs::exists(dir / name)) {
      if (v.empty() && k < 100000) continue;  // --frames A:B starts at A
      break;
    }
    fba::Image im;
    EXPECT_TRUE(fba::player::read_image_file((dir / name).string(), &im).ok()) << name;
    v.push_back(std::move(im));
  }
  return v;
}

// A mono 16-bit WAV whose sample i is i / 16 (a slow ramp): the last sample
// SDL's disk driver wrote tells how far into the sound the device got.
void write_wav(const fs::path& p, int rate, double seconds) {
  const std::uint32_t samples = static_cast<std::uint32_t>(rate * seconds);
  std::string s;
  auto u32 = [&](std::uint32_t v) {
    for (int i = 0; i < 4; ++i) s += static_cast<char>((v >> (8 * i)) & 0xff);
  };
  auto u16 = [&](std::uint16_t v) {
    s += static_cast<char>(v & 0xff);
    s += static_cast<char>(v >> 8);
  };
  s += "RIFF";
  u32(36 + samples * 2);
  s += "WAVEfmt ";
  u32(16);
  u16(1);
  u16(1);
  u32(static_cast<std::uint32_t>(rate));
  u32(static_cast<std::uint32_t>(rate) * 2);
  u16(2);
  u16(16);
  s += "data";
  u32(samples * 2);
  for (std::uint32_t i = 0; i < samples; ++i) u16(static_cast<std::uint16_t>(i / 16));
  write_text(p, s);
}

// Waits until the frame log has at least `n` lines (or `seconds` pass).
bool wait_for_frames(const fs::path& log, size_t n, double seconds) {
  const std::int64_t end = now_ns() + static_cast<std::int64_t>(seconds * 1e9);
  while (now_ns() < end) {
    if (read_frame_log(log).size() >= n) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return false;
}

// Waits until the child's stderr holds `text`.
bool wait_for_text(const Child& c, const std::string& text, double seconds) {
  const std::int64_t end = now_ns() + static_cast<std::int64_t>(seconds * 1e9);
  while (now_ns() < end) {
    if (c.stderr_text().find(text) != std::string::npos) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return false;
}

std::string fbaplayer_title(const std::string& name) { return "fbaplayer - " + name; }

const std::map<std::string, std::string> kDummyAudio = {{"SDL_AUDIODRIVER", "dummy"}};

TEST(Play, RunsUnderAnXServer) {
  // The test needs the X server ctest starts (xvfb-run): a missing one is a failure, not a skip.
  const char* d = std::getenv("DISPLAY");
  ASSERT_TRUE(d && *d) << "no $DISPLAY: run through ctest (xvfb-run)";
}

TEST(Play, NoDisplayIsAClearErrorSuggestingRender) {
  const fs::path dir = temp_dir("nodisplay");
  const FapLines f = make_fap(5, 25, 0, 0);
  write_text(dir / "s.fap", f.all());
  Child c;
  ASSERT_TRUE(c.start({"play", (dir / "s.fap").string()}, dir, false, kDummyAudio, true));
  EXPECT_EQ(c.wait(30), 1);  // not a usage error: the command cannot run here
  const std::string err = c.stderr_text();
  EXPECT_NE(err.find("error: no window available: $DISPLAY is not set"), std::string::npos) << err;
  EXPECT_NE(err.find("fbaplayer render"), std::string::npos) << err;
}

TEST(Play, WindowShowsTheSamePixelsAsRender) {
  // A still stream (every frame the same open jaw and turned head): whatever
  // moment the capture falls on, the window must hold render's frame exactly.
  const fs::path dir = temp_dir("pixels");
  const FapLines f = make_fap(200, 25, 0, 0, 500);
  std::string s = f.header;
  for (size_t k = 0; k < f.frames.size(); ++k) {
    std::string mask;
    for (int n = 1; n <= 68; ++n) mask += (n == 3 || n == 49) ? "1 " : "0 ";
    mask.back() = '\n';
    s += mask + std::to_string(k) + " 500 20000\n";
  }
  write_text(dir / "still.fap", s);
  const std::vector<fba::Image> ref = render_reference(dir / "still.fap", dir / "ref", "96x80", "10:10");
  ASSERT_EQ(ref.size(), 1u);
  Child c;
  ASSERT_TRUE(c.start({"play", (dir / "still.fap").string(), "--size", "96x80", "--frame-log",
                       (dir / "log.txt").string(), "--threads", "1"},
                      dir, false, kDummyAudio));
  ASSERT_TRUE(wait_for_frames(dir / "log.txt", 5, 30)) << c.stderr_text();
  std::string why;
  const Rgb shot = capture_window(fbaplayer_title("still.fap"), dir / "shot.xwd", &why);
  ASSERT_GT(shot.width, 0) << why;
  EXPECT_EQ(shot.width, 96);
  EXPECT_EQ(shot.height, 80);
  const Diff d = diff(shot, ref[0]);
  EXPECT_EQ(d.count, 0) << "window vs render: " << d.count << " channel values differ, max by " << d.max;
  // Not trivially equal: the frame is not just the background.
  long face = 0;
  for (size_t i = 0; i < ref[0].rgba.size(); i += 4)
    face += ref[0].rgba[i] != 40 || ref[0].rgba[i + 1] != 44 || ref[0].rgba[i + 2] != 52;
  EXPECT_GT(face, 96 * 80 / 5);
  EXPECT_EQ(c.wait(30), 0) << c.stderr_text();
}

// Keys through the X server (xdotool: XTEST key events to the focused window).
void press(const std::string& key) {
  const std::string cmd = "xdotool key " + key;
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  std::this_thread::sleep_for(std::chrono::milliseconds(400));
}

TEST(Play, KeysPauseStepSaveRestartQuit) {
  const fs::path dir = temp_dir("keys");
  const FapLines f = make_fap(250, 25, 4, 300);  // 10 s: the test quits long before the end
  write_text(dir / "s.fap", f.all());
  const fs::path log_path = dir / "log.txt";
  Child c;
  ASSERT_TRUE(c.start({"play", "s.fap", "--size", "64x64", "--frame-log", log_path.string()}, dir, false,
                      kDummyAudio));
  ASSERT_TRUE(wait_for_frames(log_path, 10, 30)) << c.stderr_text();
  press("space");  // pause
  const size_t paused_at = read_frame_log(log_path).size();
  std::this_thread::sleep_for(std::chrono::milliseconds(600));
  const std::vector<Shown> paused = read_frame_log(log_path);
  EXPECT_EQ(paused.size(), paused_at) << "frames went on while paused";
  const std::int64_t still = paused.back().frame;
  press("Right");
  press("Right");
  press("Left");
  std::vector<Shown> stepped = read_frame_log(log_path);
  ASSERT_EQ(stepped.size(), paused_at + 3);
  EXPECT_EQ(stepped[paused_at].frame, still + 1);
  EXPECT_EQ(stepped[paused_at + 1].frame, still + 2);
  EXPECT_EQ(stepped[paused_at + 2].frame, still + 1);
  press("s");  // saves the frame on screen: render's pixels
  char name[64];
  std::snprintf(name, sizeof name, "fbaplayer_frame_%05lld.png", static_cast<long long>(still + 1));
  fba::Image saved;
  ASSERT_TRUE(fba::player::read_image_file((dir / name).string(), &saved).ok()) << c.stderr_text();
  const std::string one = std::to_string(still + 1);
  const std::vector<fba::Image> ref = render_reference(dir / "s.fap", dir / "ref", "64x64", one + ":" + one);
  ASSERT_EQ(ref.size(), 1u);
  EXPECT_EQ(saved.rgba, ref[0].rgba) << "saved frame differs from render's";
  press("Home");
  stepped = read_frame_log(log_path);
  EXPECT_EQ(stepped.back().frame, 0) << "Home shows frame 0";
  press("space");  // resume: frames go on from 0
  std::this_thread::sleep_for(std::chrono::milliseconds(400));
  EXPECT_GT(read_frame_log(log_path).size(), stepped.size() + 3);
  const std::int64_t t_quit = now_ns();
  press("q");
  EXPECT_EQ(c.wait(30), 0) << c.stderr_text();
  EXPECT_LT((now_ns() - t_quit) * 1e-9, 8.0) << "q quits (the stream had seconds left)";
}

TEST(Play, FaceAndBodyStreamPlaysOnTheBodyAsRenderShowsIt) {
  // yes_0 (a nod: .fap face + .bap body) plays on the bundled body, looping: paused, the saved frame is
  // render's frame of the same stream, and it is not the neutral body (the BAPs and FAPs reached the window).
  FBA_REQUIRE_SHARED();
  const fs::path dir = temp_dir("body");
  const fs::path e = fba::test::shared_dir() / "conformance/fba/expected";
  const std::string fap = (e / "yes_0.fap").string(), bap = (e / "yes_0.bap").string();
  const fs::path log_path = dir / "log.txt";
  Child c;
  ASSERT_TRUE(c.start({"play", fap, "--bap", bap, "--view", "upper", "--size", "64x96", "--loop", "--frame-log",
                       log_path.string(), "--threads", "1"},
                      dir, false, kDummyAudio));
  ASSERT_TRUE(wait_for_frames(log_path, 12, 60)) << c.stderr_text();
  press("space");
  std::vector<Shown> shown = read_frame_log(log_path);
  ASSERT_FALSE(shown.empty());
  if (shown.back().frame == 0) {  // the neutral start of the loop: one frame on
    press("Right");
    shown = read_frame_log(log_path);
  }
  const std::int64_t k = shown.back().frame;
  press("s");
  char name[64];
  std::snprintf(name, sizeof name, "fbaplayer_frame_%05lld.png", static_cast<long long>(k));
  fba::Image saved;
  ASSERT_TRUE(fba::player::read_image_file((dir / name).string(), &saved).ok()) << c.stderr_text();
  press("q");
  EXPECT_EQ(c.wait(30), 0) << c.stderr_text();

  const std::vector<fba::Image> refs =
      render_reference(fap, dir / "ref", "64x96", "0:" + std::to_string(k), "--bap '" + bap + "' --view upper");
  ASSERT_EQ(refs.size(), static_cast<size_t>(k + 1));
  const fba::Image& ref = refs.back();
  const fba::Image& neutral = refs.front();
  EXPECT_EQ(saved.width, 64);
  EXPECT_EQ(saved.height, 96);
  EXPECT_TRUE(saved.rgba == ref.rgba) << "play's frame " << k << " differs from render's";
  // The body is drawn (not only the background) and it moved since frame 0.
  long body = 0, moved = 0;
  for (size_t i = 0; i < ref.rgba.size(); i += 4) {
    body += ref.rgba[i] != 40 || ref.rgba[i + 1] != 44 || ref.rgba[i + 2] != 52;
    moved += ref.rgba[i] != neutral.rgba[i] || ref.rgba[i + 1] != neutral.rgba[i + 1];
  }
  EXPECT_GT(body, 64 * 96 / 10) << "the body is not in the frame";
  EXPECT_GT(moved, 20) << "frame " << k << " looks like frame 0: the stream did not move the body";
}

TEST(Play, BodyOnlyStreamPlaysToItsEnd) {
  // A .bap without FAPs: play picks the body by itself (as render does) and ends with the stream.
  FBA_REQUIRE_SHARED();
  const fs::path dir = temp_dir("bodyonly");
  const fs::path bap = fba::test::shared_dir() / "conformance/fba/expected/yes_0.bap";
  Child c;
  ASSERT_TRUE(c.start({"play", bap.string(), "--size", "48x64", "--frame-log", (dir / "log.txt").string(),
                       "--stats"},
                      dir, false, kDummyAudio));
  EXPECT_EQ(c.wait(60), 0) << c.stderr_text();
  const std::vector<Shown> shown = read_frame_log(dir / "log.txt");
  EXPECT_GT(shown.size(), 10u) << c.stderr_text();
  // --face with a body-only stream is a clear error.
  Child f;
  ASSERT_TRUE(f.start({"play", bap.string(), "--face", "x.glb"}, dir, false, kDummyAudio));
  EXPECT_EQ(f.wait(30), 1);
  EXPECT_NE(f.stderr_text().find("the stream carries no FAPs"), std::string::npos) << f.stderr_text();
}

TEST(Play, FourSecondStreamPlaysInFourSeconds) {
  const fs::path dir = temp_dir("four_seconds");
  const FapLines f = make_fap(100, 25, 5, 300);  // 100 frames at 25 fps = 4.00 s
  write_text(dir / "s.fap", f.all());
  Child c;
  const std::int64_t t0 = now_ns();
  ASSERT_TRUE(c.start({"play", (dir / "s.fap").string(), "--size", "64x64", "--stats", "--frame-log",
                       (dir / "log.txt").string()},
                      dir, false, kDummyAudio));
  ASSERT_EQ(c.wait(60), 0) << c.stderr_text();
  const double wall = (now_ns() - t0) * 1e-9;
  const std::vector<Shown> log = read_frame_log(dir / "log.txt");
  ASSERT_GE(log.size(), 2u);
  // Frame 0 goes on screen at stream time 0, frame k at k/25 s; the last one
  // stays 1/25 s. From the first frame on screen to the exit's moment is
  // bounded by the process's wall time; the frames' own span must be the
  // stream's (4 s ± 5 %, extrapolated from the first and last frame shown).
  const Shown first = log.front(), last = log.back();
  ASSERT_EQ(first.frame, 0);
  ASSERT_GT(last.frame, 90);
  const double span = (last.on_screen_ns - first.on_screen_ns) * 1e-9;
  const double played = span * 100.0 / static_cast<double>(last.frame - first.frame);
  EXPECT_NEAR(played, 4.0, 0.2) << "frames 0.." << last.frame << " took " << span << " s";
  EXPECT_GE(wall, 3.9);
  // Every frame shown once, in order, or counted as dropped.
  for (size_t i = 1; i < log.size(); ++i) EXPECT_GT(log[i].frame, log[i - 1].frame);
  const std::string out = c.stdout_text();
  EXPECT_NE(out.find("played 100 frames (64x64, 25 frames/s)"), std::string::npos) << out;
  const std::string counts = "shown " + std::to_string(log.size()) + ", dropped " + std::to_string(100 - log.size());
  EXPECT_NE(out.find(counts), std::string::npos) << out << "expected: " << counts;
}

TEST(Play, AudioClockDrivesThePicture) {
  // SDL's disk audio driver writes what it plays to a file and, with
  // SDL_DISKAUDIODELAY = 2x the buffer time, plays at half speed: the picture
  // must follow the sound (half speed), not the wall clock. At each capture
  // the frame on screen is identified among render's frames (exact match) and
  // compared with the audio position read from the file's size around it.
  const fs::path dir = temp_dir("audio");
  const int frames = 40;
  const double rate = 10;  // 4 s of stream
  const FapLines f = make_fap(frames, rate, 20, 2500);
  write_text(dir / "s.fap", f.all());
  write_wav(dir / "s.wav", 44100, 4.0);
  const std::vector<fba::Image> ref = render_reference(dir / "s.fap", dir / "ref", "64x64", "0:39");
  ASSERT_EQ(ref.size(), 40u);
  // Consecutive reference frames differ, so a capture names one frame.
  for (int k = 1; k < frames; ++k) {
    long changed = 0;
    for (size_t i = 0; i < ref[k].rgba.size(); ++i) changed += ref[k].rgba[i] != ref[k - 1].rgba[i];
    ASSERT_GT(changed, 0) << "frames " << k - 1 << " and " << k << " look the same";
  }
  const fs::path raw = dir / "audio.raw";
  Child c;
  const std::int64_t t0 = now_ns();
  ASSERT_TRUE(c.start({"play", (dir / "s.fap").string(), "--audio", (dir / "s.wav").string(), "--size", "64x64",
                       "--frame-log", (dir / "log.txt").string()},
                      dir, false,
                      {{"SDL_AUDIODRIVER", "disk"}, {"SDL_DISKAUDIOFILE", raw.string()}, {"SDL_DISKAUDIODELAY", "46"}}));
  ASSERT_TRUE(wait_for_frames(dir / "log.txt", 1, 30)) << c.stderr_text();
  // The device also writes silence (0) while paused before playback starts:
  // the position is the ramp's last value, not the file's size.
  const auto audio_seconds = [&] {
    std::ifstream in(raw, std::ios::binary);
    in.seekg(0, std::ios::end);
    const std::streamoff size = in.tellg() / 2 * 2;
    if (size < 2) return 0.0;
    in.seekg(size - 2);
    unsigned char b[2] = {0, 0};
    in.read(reinterpret_cast<char*>(b), 2);
    return (b[0] | (b[1] << 8)) * 16.0 / 44100.0;
  };
  int checked = 0;
  double last_audio = 0, last_wall = 0;
  for (int i = 0; i < 6; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(900));
    const double before = audio_seconds();
    std::string why;
    const Rgb shot = capture_window(fbaplayer_title("s.fap"), dir / "shot.xwd", &why);
    const double after = audio_seconds();
    if (shot.width == 0) {
      std::printf("no capture %d at %.3f s: %s\n", i, (now_ns() - t0) * 1e-9, why.c_str());
      break;  // the stream ended (the window closed)
    }
    int best = -1;
    for (int k = 0; k < frames; ++k)
      if (diff(shot, ref[k]).count == 0) best = k;
    ASSERT_GE(best, 0) << "capture " << i << " matches none of render's frames";
    const int lo = static_cast<int>(std::floor(before * rate)) - 1;
    const int hi = static_cast<int>(std::floor(after * rate)) + 1;
    EXPECT_TRUE(best >= lo && best <= hi) << "capture " << i << ": frame " << best << " on screen, audio at "
                                          << before << ".." << after << " s (frames " << lo << ".." << hi << ")";
    std::printf("capture %d: frame %d on screen, audio at %.3f..%.3f s (frame %d..%d)\n", i, best, before, after,
                lo + 1, hi - 1);
    ++checked;
    last_audio = after;
    last_wall = (now_ns() - t0) * 1e-9;
  }
  EXPECT_GE(checked, 3);
  // The sound did run slower than the wall clock (else this test shows nothing).
  EXPECT_LT(last_audio, 0.8 * last_wall) << "audio " << last_audio << " s after " << last_wall << " s";
  EXPECT_EQ(c.wait(60), 0) << c.stderr_text();
}

// The live-input tests: play SOURCE at 64x64 with the dummy audio driver,
// every frame on screen logged to DIR/log.txt (stdin piped when pipe_stdin).
bool start_live(Child* c, const std::vector<std::string>& source, const fs::path& dir, bool pipe_stdin) {
  std::vector<std::string> args = {"play"};
  args.insert(args.end(), source.begin(), source.end());
  for (const char* a : {"--size", "64x64", "--frame-log"}) args.push_back(a);
  args.push_back((dir / "log.txt").string());
  return c->start(args, dir, pipe_stdin, kDummyAudio);
}

// The paced live streams: 30 frames at 10 frames/s.
constexpr int kLiveFrames = 30;
constexpr double kLiveRate = 10;

// The .fap of the paced text tests as a sender sends it: a frame per chunk,
// the header with the first.
std::vector<std::string> live_fap_chunks() {
  const FapLines f = make_fap(kLiveFrames, kLiveRate, 20, 2000);
  std::vector<std::string> chunks = f.frames;
  chunks[0] = f.header + chunks[0];
  return chunks;
}

// Sends `chunks` to `fd` one every `period_ns`, recording when each was written.
std::vector<std::int64_t> send_paced(int fd, const std::vector<std::string>& chunks, std::int64_t period_ns) {
  std::vector<std::int64_t> sent;
  const std::int64_t start = now_ns();
  for (size_t k = 0; k < chunks.size(); ++k) {
    sleep_until_ns(start + static_cast<std::int64_t>(k) * period_ns);
    size_t off = 0;
    while (off < chunks[k].size()) {
      const ssize_t w = ::send(fd, chunks[k].data() + off, chunks[k].size() - off, MSG_NOSIGNAL);
      if (w < 0 && errno == ENOTSOCK) {
        const ssize_t w2 = ::write(fd, chunks[k].data() + off, chunks[k].size() - off);
        if (w2 <= 0) return sent;
        off += static_cast<size_t>(w2);
        continue;
      }
      if (w <= 0) return sent;
      off += static_cast<size_t>(w);
    }
    sent.push_back(now_ns());
  }
  return sent;
}

// Checks the latency of live frames: frame k's on-screen time minus the time
// its last byte was written (chunk k + extra_chunk, see callers).
void check_latency(const std::vector<Shown>& log, const std::vector<std::int64_t>& sent, double period_s,
                   int frames) {
  ASSERT_FALSE(log.empty());
  std::vector<double> lat;
  int before_end = 0;
  for (const Shown& s : log) {
    ASSERT_LT(s.frame, static_cast<std::int64_t>(sent.size()));
    lat.push_back((s.on_screen_ns - sent[static_cast<size_t>(s.frame)]) * 1e-9);
    before_end += s.on_screen_ns < sent.back();
  }
  std::sort(lat.begin(), lat.end());
  const double median = lat[lat.size() / 2];
  const double p90 = lat[lat.size() * 9 / 10];
  // Frames appear while the sender is still sending.
  EXPECT_GE(before_end, frames / 2) << "frames on screen before the last one was sent";
  EXPECT_GE(static_cast<int>(log.size()), frames * 3 / 4) << "frames shown";
  EXPECT_LT(median, 2 * period_s) << "median latency " << median * 1000 << " ms";
  EXPECT_LT(p90, 2 * period_s) << "90th percentile latency " << p90 * 1000 << " ms";
  EXPECT_GT(lat.front(), -0.001) << "a frame on screen before it was sent";
  std::printf("latency: median %.1f ms, 90%% %.1f ms, max %.1f ms (frame period %.0f ms), %zu frames shown\n",
              median * 1000, p90 * 1000, lat.back() * 1000, period_s * 1000, log.size());
}

TEST(Play, StdinFramesAppearWhileTheSenderSends) {
  const fs::path dir = temp_dir("stdin");
  const std::vector<std::string> chunks = live_fap_chunks();
  Child c;
  ASSERT_TRUE(start_live(&c, {"-", "--stats"}, dir, true));
  ASSERT_TRUE(wait_for_text(c, "reading stdin\n", 60)) << c.stderr_text();  // the player is up
  const std::vector<std::int64_t> sent = send_paced(c.stdin_fd, chunks, static_cast<std::int64_t>(1e9 / kLiveRate));
  ASSERT_EQ(sent.size(), chunks.size());
  c.close_stdin();
  ASSERT_EQ(c.wait(60), 0) << c.stderr_text();
  check_latency(read_frame_log(dir / "log.txt"), sent, 1 / kLiveRate, kLiveFrames);
  const std::string out = c.stdout_text();
  EXPECT_NE(out.find("latency arrival -> on screen"), std::string::npos) << out;
}

// A TCP listener on 127.0.0.1 (a free port).
struct Listener {
  int fd = -1;
  int port = 0;
  Listener() {
    fd = ::socket(AF_INET, SOCK_STREAM, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    ::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a);
    ::listen(fd, 1);
    socklen_t len = sizeof a;
    ::getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len);
    port = ntohs(a.sin_port);
  }
  int accept_one(double seconds) {
    timeval tv{static_cast<time_t>(seconds), 0};
    ::setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
    return ::accept(fd, nullptr, nullptr);
  }
  ~Listener() { ::close(fd); }
};

int connect_to(int port, double seconds) {
  const std::int64_t end = now_ns() + static_cast<std::int64_t>(seconds * 1e9);
  while (now_ns() < end) {
    const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    a.sin_port = htons(static_cast<std::uint16_t>(port));
    if (::connect(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0) return fd;
    ::close(fd);
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return -1;
}

// The .fba encoding of a .fap and the byte offset where each plane ends (as
// far as the decoder reads to finish it).
struct FbaChunks {
  std::string bytes;
  std::vector<size_t> plane_end;
};
FbaChunks encode_fba(const fs::path& dir, const std::string& fap) {
  write_text(dir / "s.fap", fap);
  const std::string cmd = std::string(FBAPLAYER_PATH) + " encode '" + (dir / "s.fap").string() + "' -o '" +
                          (dir / "s.fba").string() + "' 2>&1";
  EXPECT_EQ(std::system(cmd.c_str()), 0) << cmd;
  FbaChunks c;
  c.bytes = read_file(dir / "s.fba");
  fba::codec::FbaDecoder d;
  EXPECT_TRUE(d.open_memory(reinterpret_cast<const std::uint8_t*>(c.bytes.data()), c.bytes.size(), "s.fba").ok());
  fba::codec::FbaFrame f;
  while (d.next_frame(&f)) c.plane_end.push_back(std::min(c.bytes.size(), (d.bit_position() + 7) / 8));
  EXPECT_TRUE(d.status().ok()) << d.status().message;
  return c;
}

TEST(Play, TcpConnectFbaFramesAppearWhileTheSenderSends) {
  const fs::path dir = temp_dir("tcp_fba");
  unsigned seed = 2026;
  if (const char* e = std::getenv("FBA_SEED")) seed = static_cast<unsigned>(std::strtoul(e, nullptr, 10));
  SCOPED_TRACE("rerun with FBA_SEED=" + std::to_string(seed));
  const FbaChunks fba = encode_fba(dir, make_busy_fap(kLiveFrames, kLiveRate, seed).all());
  ASSERT_EQ(fba.plane_end.size(), static_cast<size_t>(kLiveFrames));
  std::vector<std::string> chunks;
  size_t at = 0;
  for (size_t k = 0; k < fba.plane_end.size(); ++k) {
    const size_t end = k + 1 == fba.plane_end.size() ? fba.bytes.size() : fba.plane_end[k];
    chunks.push_back(fba.bytes.substr(at, end - at));
    at = end;
  }
  Listener l;
  Child c;
  ASSERT_TRUE(start_live(&c, {"tcp://127.0.0.1:" + std::to_string(l.port)}, dir, false));
  const int fd = l.accept_one(30);
  ASSERT_GE(fd, 0) << c.stderr_text();
  const std::vector<std::int64_t> sent = send_paced(fd, chunks, static_cast<std::int64_t>(1e9 / kLiveRate));
  ::close(fd);
  ASSERT_EQ(c.wait(60), 0) << c.stderr_text();
  // Chunk k ends where the decoder stood after plane k. The arithmetic decoder
  // reads up to 16 bits ahead, so plane k completes with the first bytes of
  // plane k + 1: about one frame period of latency, inherent to the syntax.
  check_latency(read_frame_log(dir / "log.txt"), sent, 1 / kLiveRate, kLiveFrames);
}

TEST(Play, ListenFapFramesAppearWhileTheSenderSends) {
  const fs::path dir = temp_dir("listen_fap");
  const std::vector<std::string> chunks = live_fap_chunks();
  Child c;
  ASSERT_TRUE(start_live(&c, {"--listen", "0"}, dir, false));
  int port = 0;
  for (int i = 0; i < 1500 && port == 0; ++i) {
    const std::string err = c.stderr_text();
    const auto p = err.find("listening on tcp://*:");
    if (p != std::string::npos && err.find('\n', p) != std::string::npos)
      port = std::atoi(err.c_str() + p + std::strlen("listening on tcp://*:"));
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  ASSERT_GT(port, 0) << c.stderr_text();
  const int fd = connect_to(port, 10);
  ASSERT_GE(fd, 0);
  const std::vector<std::int64_t> sent = send_paced(fd, chunks, static_cast<std::int64_t>(1e9 / kLiveRate));
  ::close(fd);
  ASSERT_EQ(c.wait(60), 0) << c.stderr_text();
  check_latency(read_frame_log(dir / "log.txt"), sent, 1 / kLiveRate, kLiveFrames);
}

// A sender that stops inside a frame, or sends garbage: the error, a non-zero
// exit, no crash, the frames before it shown.
struct Broken {
  std::string name, data, message;
};

TEST(Play, BrokenLiveInputIsACleanError) {
  const FapLines f = make_fap(10, 25, 20, 2000);
  std::string cut = f.header;
  for (int k = 0; k < 4; ++k) cut += f.frames[k];
  cut += f.frames[4].substr(0, f.frames[4].size() / 2);  // inside the mask line
  std::string bad_value = f.header + f.frames[0] + f.frames[1];
  bad_value += f.frames[2].substr(0, f.frames[2].find('\n') + 1) + "2 12 zz\n";
  std::string garbage(3000, '\0');
  unsigned x = 12345;
  if (const char* s = std::getenv("FBA_SEED")) x = static_cast<unsigned>(std::strtoul(s, nullptr, 10));
  for (char& ch : garbage) ch = static_cast<char>((x = x * 1103515245u + 12345u) >> 24);
  garbage[0] = 'G';  // not a start code, not a digit: not a stream
  const fs::path dir0 = temp_dir("broken_fba");
  const FbaChunks fba = encode_fba(dir0, f.all());
  const std::string fba_cut = fba.bytes.substr(0, fba.plane_end[5] - 1);  // inside plane 5
  const std::vector<Broken> cases = {
      {"cut_text", cut, "error: stdin:"},
      {"bad_value", bad_value, "is not a number"},
      {"garbage", garbage, "neither a .fap/.bap text file nor a binary .fba stream"},
      {"cut_fba", fba_cut, "error: stdin: bit"},
  };
  for (const Broken& b : cases) {
    SCOPED_TRACE(b.name + " (rerun with FBA_SEED=" + std::to_string(x) + ")");
    const fs::path dir = temp_dir("broken_" + b.name);
    Child c;
    ASSERT_TRUE(start_live(&c, {"-"}, dir, true));
    const std::vector<std::int64_t> sent = send_paced(c.stdin_fd, {b.data}, 0);
    std::this_thread::sleep_for(std::chrono::milliseconds(300));  // the sender stalls, then goes away
    c.close_stdin();
    const int code = c.wait(60);
    const std::string err = c.stderr_text();
    EXPECT_GT(code, 0) << err;  // an exit code, not a signal
    EXPECT_NE(err.find(b.message), std::string::npos) << err;
  }
}

TEST(Play, SenderThatStopsMidFrameOverTcpIsACleanError) {
  const fs::path dir = temp_dir("tcp_cut");
  const FapLines f = make_fap(10, 25, 20, 2000);
  std::string cut = f.header + f.frames[0] + f.frames[1] + f.frames[2].substr(0, 50);
  Listener l;
  Child c;
  ASSERT_TRUE(start_live(&c, {"tcp://127.0.0.1:" + std::to_string(l.port)}, dir, false));
  const int fd = l.accept_one(30);
  ASSERT_GE(fd, 0) << c.stderr_text();
  send_paced(fd, {cut}, 0);
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  ::close(fd);
  EXPECT_EQ(c.wait(60), 1);  // the input is rejected
  const std::string err = c.stderr_text();
  EXPECT_NE(err.find("error: tcp://127.0.0.1:" + std::to_string(l.port) + ":"), std::string::npos) << err;
  // The complete frames were on screen before the error.
  EXPECT_GE(read_frame_log(dir / "log.txt").size(), 1u);
}

TEST(Play, ConnectionRefusedIsACleanError) {
  const fs::path dir = temp_dir("refused");
  int port;
  {
    Listener l;  // a port that was free a moment ago
    port = l.port;
  }
  Child c;
  ASSERT_TRUE(c.start({"play", "tcp://127.0.0.1:" + std::to_string(port)}, dir, false, kDummyAudio));
  EXPECT_EQ(c.wait(60), 1);
  EXPECT_NE(c.stderr_text().find("cannot connect"), std::string::npos) << c.stderr_text();
}

}  // namespace
