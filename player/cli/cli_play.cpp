// fbaplayer play IN [--face FACE | --body BODY] [--audio SOUND.wav] ...: watch a
// FAP/BAP stream in a window, in real time, in sync with its sound, also while
// it arrives. It plays on the scene `render` would use (player/cli/cli_scene.h).
//
// Threads: the main thread owns the window (SDL wants its events there), the
// clock and the decisions; a FrameFeed thread decodes the stream into the
// timeline of output frames as fast as the input comes (player/live/
// frame_feed.h; a LiveInput relay thread in front of it for stdin and TCP,
// player/live/live_input.h); RenderQueue workers render the frames about to be
// due (player/live/render_queue.h: the renderer of `render`, so the pixels are
// the same).
//
// Timing: the frame on screen is the newest rendered frame whose time has come
// on the clock (player/live/play_clock.h): the sound being heard with --audio
// (player/live/audio_clock.h), else a monotonic clock; both start when the
// first frame is there. A frame whose time passes before it is rendered is
// dropped, never waited for, so a slow machine shows fewer frames, not slower
// ones. A live input shows a frame as soon as it is complete when it is due
// within half a frame (a paced sender's frames, whose jitter would otherwise
// hold them back); frames sent ahead of time (`cat x.fap | fbaplayer play -`)
// wait for their time.
//
// Based on: the usual audio-master A/V sync of media players (display the
// frame whose presentation time the audio clock has reached; drop late frames).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "player/cli/cli.h"
#include "player/cli/cli_args.h"
#include "player/cli/cli_body_options.h"
#include "player/cli/cli_common.h"
#include "player/cli/cli_scene.h"
#include "player/live/audio_clock.h"
#include "player/live/frame_feed.h"
#include "player/live/live_input.h"
#include "player/live/play_clock.h"
#include "player/live/render_queue.h"
#include "player/live/window.h"
#include "player/render/png.h"
#include "player/render/renderer.h"
#include "player/render/text_overlay.h"

namespace fba::player {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

constexpr const char* kUsage =
    "usage: fbaplayer play IN [--face FACE | --body BODY] [--audio SOUND.wav] [options]\n"
    "       fbaplayer play --listen PORT [options]\n"
    "  Plays the stream IN in a window at its frame rate (the pixels of `render`). As in render, a\n"
    "  stream with a body part (a .bap, an .fba with BAPs, IN.fap --bap X.bap) plays on the bundled\n"
    "  body unless --face is given (its FAPs move the body's face, its BAPs the skeleton); a\n"
    "  face-only stream plays on the face unless --body is given (a live stream: only with --body).\n"
    "  IN: a .fap/.fba file, '-' (standard input) or tcp://HOST:PORT (connects to a sender);\n"
    "  --listen PORT accepts one sender. A live stream (raw .fba bytes or .fap text) is shown\n"
    "  frame by frame as it arrives; its end ends playback.\n"
    "keys: space pause/resume, left/right one frame back/forward when paused (1 s when playing),\n"
    "      Home restart, s save the frame shown as fbaplayer_frame_NNNNN.png, q/Esc quit\n"
    "options:\n"
    "  --face FACE          face (.glb/.gltf/.obj/.off/.wrl); default: the bundled Song face\n"
    "  --fdp FILE           sidecar feature points for FACE (.json or Xface .fdp)\n"
    "  --body BODY          play on a skinned body (.glb, or a MakeHuman folder); default for\n"
    "                       streams with BAPs: the bundled MakeHuman body\n"
    "  --bap X.bap          a .bap played together with a .fap IN\n"
    "  --view V             body camera: body (default), upper or face\n"
    "  --bap-convention C   BAP axes and order: visage (default), greta or vreng\n"
    "  --bap-dialect D      unit of the .bap values: mpeg4 or vreng; default: recognised\n"
    "  --audio SOUND.wav    sound to play; its clock drives the picture\n"
    "  --size WxH           window size in pixels (default 512x512; one number = square)\n"
    "  --loop               start again at the end\n"
    "  --stats              print frames shown and dropped, render rate, latency at the end\n"
    "  --hud                one line over the picture: time, frame, fps, dropped frames\n"
    "  --listen PORT        wait for one TCP sender on PORT (0: any free port, printed)\n"
    "  --threads N          render threads (default: all cores)\n"
    "  --yaw D, --pitch D   turn the camera (degrees), as in render\n"
    "  --frame-log FILE     one line per frame shown: frame, on-screen time and arrival time\n"
    "                       (steady clock, ns), for latency measurements\n"
    "  --quiet              no messages but errors\n";

std::int64_t ns(Clock::time_point t) {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(t.time_since_epoch()).count();
}

struct PlayStats {
  std::int64_t shown = 0;
  std::int64_t dropped = 0;
  std::vector<double> latency_ms;  // live input: arrival -> on screen
};

std::string hud_line(double t, std::int64_t frame, std::int64_t frames, bool final_count, double fps,
                     std::int64_t dropped, bool paused) {
  char buf[160];
  std::snprintf(buf, sizeof buf, "%s%.2f S  FRAME %lld/%lld%s  %.1f FPS  DROPPED %lld", paused ? "PAUSED  " : "",
                t, static_cast<long long>(frame), static_cast<long long>(frames), final_count ? "" : "+", fps,
                static_cast<long long>(dropped));
  return buf;
}

}  // namespace

int cli_play(const Args& args) {
  ParsedArgs a;
  const std::vector<OptionSpec> specs = {
      {"face", true},  {"fdp", true},     {"audio", true}, {"size", true},      {"loop", false},
      {"stats", false}, {"hud", false},   {"listen", true}, {"threads", true},  {"yaw", true},
      {"pitch", true}, {"frame-log", true}, {"quiet", false}, {"view", true}};
  if (int code = 0; !parse_command(args, with_body_options(specs, kOptBody | kOptBap | kOptConvention | kOptDialect),
                                   kUsage, 0, 1, {}, &a, &code))
    return code;
  const bool quiet = a.has("quiet");
  const bool want_stats = a.has("stats");
  const bool hud = a.has("hud");
  const bool loop = a.has("loop");
  const std::string audio_path = a.get_or("audio", "");

  LiveAddress address;
  bool live = false;
  std::string in;
  if (a.has("listen")) {
    if (!a.positional.empty())
      return report_usage_error(Status::error(Errc::kInvalidArgument, "give either IN or --listen PORT, not both"));
    long long port = 0;
    if (Status s = parse_int_option(a, "listen", 0, 65535, &port); !s) return report_usage_error(s);
    address.kind = LiveAddress::Kind::kListen;
    address.port = static_cast<int>(port);
    live = true;
  } else {
    if (a.positional.empty()) {
      std::fputs(kUsage, stderr);
      return 2;
    }
    in = a.positional[0];
    live = is_live_input(in);
    if (live)
      if (Status s = parse_live_address(in, &address); !s) return report_usage_error(s);
  }

  RenderOptions ro;
  if (auto v = a.get("size"))
    if (Status s = parse_size(*v, &ro.width, &ro.height); !s) return report_usage_error(s);
  if (Status s = parse_double_option(a, "yaw", &ro.camera.yaw_deg); !s) return report_usage_error(s);
  if (Status s = parse_double_option(a, "pitch", &ro.camera.pitch_deg); !s) return report_usage_error(s);
  long long threads = std::max(1u, std::thread::hardware_concurrency());
  if (Status s = parse_int_option(a, "threads", 1, 256, &threads); !s) return report_usage_error(s);

  BodyOptions body_options;
  if (Status s = parse_body_options(a, &body_options); !s) return report_usage_error(s);
  if (Status s = check_scene_options(a); !s) return report_usage_error(s);
  if (live && !body_options.bap.empty())
    return report_usage_error(Status::error(Errc::kInvalidArgument, "--bap goes with a .fap file, not a live stream"));
  // A file is checked to its end before anything opens; it decides face or body.
  std::unique_ptr<StreamProbe> probe;
  if (!live) {
    probe = std::make_unique<StreamProbe>();
    if (Status s = probe_stream(in, body_options.bap, probe.get()); !s) return report_error(s);
  }
  bool body_mode = false;
  if (Status s = plays_on_body(a, probe.get(), &body_mode); !s) return report_error(s);
  // No display: say so before the (slow) face and rig.
  {
    const char* x = std::getenv("DISPLAY");
    const char* w = std::getenv("WAYLAND_DISPLAY");
    if ((!x || !*x) && (!w || !*w)) {
      PlayWindow no_display;
      return report_error(no_display.open("", 16, 16));
    }
  }

  Scene scene;
  SceneSetup setup;
  if (Status s = open_scene(a, body_options, probe.get(), body_mode, &scene, &ro.camera, &setup); !s)
    return report_error(s);
  if (!quiet)
    for (const std::string& w : setup.warnings) report_warning(w);
  probe.reset();  // (the feed reads the file again)

  std::FILE* frame_log = nullptr;
  if (auto v = a.get("frame-log")) {
    frame_log = std::fopen(v->c_str(), "w");
    if (!frame_log) return report_error(Status::error(Errc::kIoError, *v + ": cannot write"));
  }
  const auto close_log = [&] {
    if (frame_log) std::fclose(frame_log);
    frame_log = nullptr;
  };

  std::unique_ptr<AudioClock> audio;
  if (!audio_path.empty()) {
    audio = std::make_unique<AudioClock>();
    if (Status s = audio->open(audio_path); !s) {
      close_log();
      return report_error(s);
    }
  }

  PlayWindow window;
  const std::string title = "fbaplayer - " + (live ? address.name : fs::path(in).filename().string());
  if (Status s = window.open(title, ro.width, ro.height); !s) {
    close_log();
    return report_error(s);
  }
  const auto wake = [&window] { window.wake(); };

  RenderQueue queue;
  if (Status s = queue.start(scene, ro, static_cast<int>(threads), wake); !s) {
    close_log();
    return report_error(s);
  }
  LiveInput input;  // before feed: the feed (destroyed first) stops it
  FrameFeed feed;
  // Waiting for the first frame: the background colour.
  Image current;
  current.width = ro.width;
  current.height = ro.height;
  current.rgba.assign(static_cast<size_t>(ro.width) * ro.height * 4, 255);
  for (size_t i = 0; i < current.rgba.size(); i += 4)
    for (int c = 0; c < 3; ++c) current.rgba[i + c] = ro.background[c];
  Image shown_image;  // current + HUD
  const auto show = [&](const Image& frame_image, const std::string& hud_text) -> Status {
    if (!hud) return window.present(frame_image);
    shown_image = frame_image;
    TextStyle style;
    style.scale = ro.width >= 400 ? 2 : 1;
    draw_text(&shown_image, 4, 4, hud_text, style);
    return window.present(shown_image);
  };
  if (Status s = show(current, live ? "WAITING FOR " + address.name : ""); !s) {
    close_log();
    return report_error(s);
  }

  // The input opens only now, with the window shown: frames that came during
  // the start-up would be shown late (a live stream plays at its rate from its
  // first frame), and a client should not connect to a player not yet there.
  if (live) {
    if (Status s = input.start(address); !s) {
      close_log();
      return report_error(s);  // (threads stop in the destructors)
    }
    // Told once the window is up: a sender that waits for this line loses no time to our start-up.
    if (address.kind == LiveAddress::Kind::kListen && !quiet)
      std::fprintf(stderr, "listening on tcp://*:%d\n", input.port());
    if (address.kind == LiveAddress::Kind::kStdin && !quiet) std::fprintf(stderr, "reading stdin\n");
    std::fflush(stderr);
    feed.start_live(&input, wake);
  } else if (Status s = feed.start_file(in, body_options.bap); !s) {  // (no wake-up per frame: the clock paces the loop)
    close_log();
    return report_error(s);  // (threads stop in the destructors)
  }

  Status failure;
  PlayClock clock(audio.get());
  PlayStats stats;
  std::int64_t shown = -1;  // frame on screen
  std::int64_t floor = 0;   // the next frame to show must be at least this one
  std::vector<Clock::time_point> recent;  // presents of the last second, for the HUD's fps
  const double lead = live ? 0.5 : 0.0;   // live: a frame due within half a frame shows now
  const int ahead = static_cast<int>(threads) + 1;
  double rate = 0.0;
  bool rate_warned = false;
  FapValues request_faps;
  BapValues request_baps{};
  const auto t_start = Clock::now();

  while (failure.ok()) {
    const std::int64_t n = feed.size();
    const bool done = feed.done();
    if (done && !feed.status().ok()) {
      failure = feed.status();
      break;
    }
    if (Status s = queue.error(); !s) {
      failure = s;
      break;
    }
    if (rate <= 0.0 && n > 0) {
      rate = feed.frame_rate();
      if (!(rate > 0.0) || rate > 1000.0) {
        if (!quiet && !rate_warned) report_warning(title + ": frame rate " + std::to_string(rate) + " is not usable; using 25");
        rate_warned = true;
        rate = 25.0;
      }
    }
    if (!clock.started()) {
      if (n > 0) {
        clock.start(0.0);
      } else if (done) {
        failure = Status::error(Errc::kInvalidArgument, (live ? address.name : in) + ": the stream has no frames");
        break;
      }
    }

    PlayKey key = PlayKey::kNone;
    int timeout_ms = 50;
    if (clock.started()) {
      const double t = clock.seconds();
      const auto target = static_cast<std::int64_t>(std::floor(t * rate + lead + 1e-9));
      // The end: the last frame has had its whole period.
      if (done && static_cast<std::int64_t>(std::floor(t * rate + 1e-9)) >= n && !clock.paused()) {
        if (floor < n) stats.dropped += n - floor;
        if (!loop) break;
        clock.start(0.0);
        queue.clear();
        floor = 0;
        continue;
      }
      const std::int64_t want = std::min(target, n - 1);
      const std::int64_t first = std::max(floor, want);
      for (std::int64_t k = first; k < n && k <= want + ahead; ++k) {
        if (queue.requested(k)) continue;
        feed.values(k, &request_faps, &request_baps);
        queue.request(k, request_faps, request_baps);
      }
      queue.cancel_before(first);
      std::int64_t k = -1;
      if (queue.take_newest(floor, want, &k, &current)) {
        stats.dropped += k - floor;
        ++stats.shown;
        shown = k;
        floor = k + 1;
        const auto now = Clock::now();
        recent.push_back(now);
        while (!recent.empty() && now - recent.front() > std::chrono::seconds(1)) recent.erase(recent.begin());
        const Status s = show(current, hud_line(clock.seconds(), k, n, done, static_cast<double>(recent.size()),
                                                stats.dropped, clock.paused()));
        if (!s) {
          failure = s;
          break;
        }
        const auto on_screen = Clock::now();
        const auto arrived = feed.arrival(k);
        if (live) stats.latency_ms.push_back(std::chrono::duration<double, std::milli>(on_screen - arrived).count());
        if (frame_log)
          std::fprintf(frame_log, "%lld %lld %lld\n", static_cast<long long>(k), static_cast<long long>(ns(on_screen)),
                       static_cast<long long>(ns(arrived)));
        if (frame_log) std::fflush(frame_log);  // readable while playing
      }
      if (clock.paused()) {
        timeout_ms = 100;
      } else {
        const double next_due = (static_cast<double>(target + 1) - lead) / rate;
        timeout_ms = static_cast<int>(std::ceil((next_due - clock.seconds()) * 1000.0));
        timeout_ms = std::clamp(timeout_ms, 1, 20);
      }
    }
    key = window.wait(timeout_ms);

    if (key == PlayKey::kQuit) break;
    if (!clock.started()) continue;
    const std::int64_t n_now = std::max<std::int64_t>(1, feed.size());
    const auto seek_to_frame = [&](std::int64_t f) {
      f = std::clamp<std::int64_t>(f, 0, n_now - 1);
      clock.seek((static_cast<double>(f) + 0.5 - lead) / rate);
      queue.clear();
      floor = f;
    };
    switch (key) {
      case PlayKey::kPause: clock.set_paused(!clock.paused()); break;
      case PlayKey::kLeft:
      case PlayKey::kRight: {
        const int dir = key == PlayKey::kLeft ? -1 : 1;
        if (clock.paused()) {
          seek_to_frame(std::max<std::int64_t>(shown, 0) + dir);
        } else {
          seek_to_frame(static_cast<std::int64_t>(std::floor((clock.seconds() + dir) * rate)));
        }
        break;
      }
      case PlayKey::kHome: seek_to_frame(0); break;
      case PlayKey::kSave: {
        if (shown < 0) break;
        char name[64];
        std::snprintf(name, sizeof name, "fbaplayer_frame_%05lld.png", static_cast<long long>(shown));
        if (Status s = write_png(name, current); !s) {
          report_warning(s.message);
        } else if (!quiet) {
          std::fprintf(stderr, "saved %s\n", name);
        }
        break;
      }
      case PlayKey::kRedraw:
        if (Status s = show(current, hud_line(clock.seconds(), std::max<std::int64_t>(shown, 0), feed.size(),
                                              feed.done(), static_cast<double>(recent.size()), stats.dropped,
                                              clock.paused()));
            !s)
          failure = s;
        break;
      default: break;
    }
    if (!failure.ok()) break;
  }
  const double wall = std::chrono::duration<double>(Clock::now() - t_start).count();

  if (live) input.stop();  // unblocks the decoder
  feed.stop();
  queue.stop();
  window.close();
  close_log();
  if (!quiet)
    for (const std::string& w : feed.warnings()) report_warning(w);
  if (!failure.ok()) return report_error(failure);

  if (want_stats) {
    const std::int64_t rendered = queue.frames_rendered();
    const double secs = queue.render_seconds();
    std::printf("played %lld frames (%dx%d, %.6g frames/s) of %s in %.2f s: shown %lld, dropped %lld\n",
                static_cast<long long>(feed.size()), ro.width, ro.height, rate,
                live ? address.name.c_str() : in.c_str(), wall, static_cast<long long>(stats.shown),
                static_cast<long long>(stats.dropped));
    std::printf("rendered %lld frames on %lld threads, %.2f ms each (%.1f frames/s per thread)\n",
                static_cast<long long>(rendered), threads, rendered > 0 ? secs * 1000.0 / rendered : 0.0,
                secs > 0 ? rendered / secs : 0.0);
    if (live && !stats.latency_ms.empty()) {
      std::vector<double> l = stats.latency_ms;
      std::sort(l.begin(), l.end());
      double sum = 0;
      for (double v : l) sum += v;
      std::printf("latency arrival -> on screen: mean %.1f ms, median %.1f ms, max %.1f ms over %zu frames "
                  "(frame period %.1f ms)\n",
                  sum / l.size(), l[l.size() / 2], l.back(), l.size(), 1000.0 / rate);
    }
  }
  return 0;
}

}  // namespace fba::player
