// fbaplayer render IN [--face FACE] -o DIR ...: play a FAP stream on a face and
// write PNG frames, a contact sheet and/or an H.264 video.
//
// Pipeline: the main thread reads the stream (player/playback/playback.h) and hands the
// complete FAP (and BAP) values of each output frame to N worker threads; a worker
// poses the scene (player/playback/scene.h), renders (player/render/renderer.h) and writes the
// frame's PNG; finished frames pass, in frame order, through a small reorder
// buffer to the video pipe, the contact sheet and the progress bar. At most
// 2N + 2 frames are in flight, so memory does not grow with the stream. Every
// frame depends only on its own FAP values, so the output is byte-identical for
// any number of threads.
//
// The default face (--face omitted) is the bundled Song face found by
// default_face_path() (player/cli/cli_common.h): <prefix>/share/fba/faces/song.glb
// or samples/faces/song.glb in a directory above the executable.
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <deque>
#include <filesystem>
#include <limits>
#include <map>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "codec/fap_source.h"
#include "player/cli/cli.h"
#include "player/cli/cli_args.h"
#include "player/cli/cli_body_options.h"
#include "player/cli/cli_common.h"
#include "player/cli/cli_outputs.h"
#include "player/cli/cli_scene.h"
#include "player/render/contact_sheet.h"
#include "player/playback/playback.h"
#include "player/render/png.h"
#include "player/render/renderer.h"
#include "player/render/video.h"

namespace fba::player {
namespace {

namespace fs = std::filesystem;

constexpr const char* kUsage =
    "usage: fbaplayer render IN [--face FACE | --body BODY] -o DIR [options]\n"
    "  Plays the stream IN (.fap, .bap or .fba) on FACE or BODY and writes DIR/frame_00000.png ...,\n"
    "  one PNG per output frame at the stream's frame rate (frames the stream skips are held).\n"
    "  A stream with a body part (a .bap, an .fba with BAPs, IN.fap --bap X.bap) plays on the bundled\n"
    "  body unless --face is given: its FAPs move the body's face (muscle rig on the head's feature\n"
    "  points), its BAPs the skeleton; a face-only stream plays on the face unless --body is given.\n"
    "options:\n"
    "  --face FACE          face (.glb/.gltf/.obj/.off/.wrl); default: the bundled Song face\n"
    "  --body BODY          play the BAPs on a skinned body (.glb, or a MakeHuman folder);\n"
    "                       default for body-only streams: the bundled MakeHuman body\n"
    "  --bap X.bap          a .bap played together with a .fap IN\n"
    "  --view V             body camera: body (default), upper or face\n"
    "  --bap-convention C   BAP axes and order: visage (default), greta or vreng\n"
    "  --bap-dialect D      unit of the .bap values: mpeg4 (1e-5 rad, 1 mm) or vreng (VREng's own\n"
    "                       files); default: recognised from the file, else mpeg4\n"
    "  --fdp FILE           sidecar feature points for FACE (.json or Xface .fdp)\n"
    "  -o, --output DIR     frame folder; may be omitted with --sheet/--video. It appears complete or\n"
    "                       not at all (filled as DIR.tmp-PID, renamed at the end; an existing DIR is\n"
    "                       replaced, keeping its files that are not frames); outputs inside DIR\n"
    "                       appear with it\n"
    "  --size WxH           image size in pixels (default 512x512; one number = square)\n"
    "  --frames A:B         output frames A..B only (inclusive; either end may be omitted)\n"
    "  --threads N          worker threads (default: all cores)\n"
    "  --sheet SHEET.png    contact sheet of 16 evenly spaced frames with their numbers\n"
    "  --video OUT.mp4      H.264 MP4 at the stream's frame rate (needs ffmpeg)\n"
    "  --audio IN.wav       sound track muxed into --video\n"
    "  --yaw D, --pitch D   turn the camera (degrees; +yaw shows the face's left side, +pitch looks down)\n"
    "  --background RRGGBB  background colour (default 282c34)\n"
    "  --quiet              no progress bar or summary\n"
    "  --skip-existing      do nothing when DIR, SHEET and OUT.mp4 (those given) all exist\n";

constexpr std::int64_t kMaxFrames = 1000000;  // ~11 h at 25 fps: beyond, insist on --frames

Status parse_color(const std::string& text, std::uint8_t rgb[3]) {
  std::string t = text;
  if (!t.empty() && t[0] == '#') t = t.substr(1);
  if (t.size() != 6 || t.find_first_not_of("0123456789abcdefABCDEF") != std::string::npos)
    return Status::error(Errc::kInvalidArgument,
                         "option --background needs a hex colour RRGGBB, got '" + text + "'");
  for (int i = 0; i < 3; ++i) rgb[i] = static_cast<std::uint8_t>(std::stoi(t.substr(i * 2, 2), nullptr, 16));
  return Status::success();
}

std::string frame_file(const std::string& dir, std::int64_t index) {
  char name[32];
  std::snprintf(name, sizeof name, "frame_%05lld.png", static_cast<long long>(index));
  return (fs::path(dir) / name).string();
}

// Shared state of the worker pool (all fields under `mutex`).
struct Pipeline {
  struct Job {
    std::int64_t index = 0;
    FapValues values;
    BapValues bap{};
  };
  std::mutex mutex;
  std::condition_variable work_ready;   // workers wait for jobs
  std::condition_variable room;         // the producer waits for space
  std::deque<Job> jobs;
  bool no_more_jobs = false;
  bool stop = false;
  std::map<std::int64_t, Image> finished;  // reorder buffer
  std::vector<Image> spare;                // recycled frame buffers
  std::int64_t next_emit = 0;
  std::int64_t window = 4;
  Status error;
  std::int64_t error_index = -1;

  void fail(std::int64_t index, Status s) {  // call with mutex held
    if (error.ok() || index < error_index) {
      error = std::move(s);
      error_index = index;
    }
    stop = true;
    work_ready.notify_all();
    room.notify_all();
  }
};

class Progress {
 public:
  Progress(std::int64_t total, bool enabled) : total_(total), enabled_(enabled) {
    start_ = std::chrono::steady_clock::now();
  }
  void update(std::int64_t done) {
    if (!enabled_) return;
    const auto now = std::chrono::steady_clock::now();
    if (done < total_ && now - last_ < std::chrono::milliseconds(100)) return;
    last_ = now;
    const double secs = std::chrono::duration<double>(now - start_).count();
    const int width = 30;
    const int filled = total_ > 0 ? static_cast<int>(width * done / total_) : width;
    std::fprintf(stderr, "\r[%s%s] %lld/%lld frames  %.1f frames/s ", std::string(filled, '#').c_str(),
                 std::string(width - filled, '.').c_str(), static_cast<long long>(done),
                 static_cast<long long>(total_), secs > 0 ? done / secs : 0.0);
    std::fflush(stderr);
  }
  void finish() {
    if (enabled_) std::fprintf(stderr, "\n");
  }

 private:
  std::int64_t total_;
  bool enabled_;
  std::chrono::steady_clock::time_point start_, last_{};
};

}  // namespace

int cli_render(const Args& args) {
  ParsedArgs a;
  const std::vector<OptionSpec> specs = {
      {"face", true},   {"fdp", true},     {"output", true, "o"}, {"size", true},
      {"frames", true}, {"threads", true}, {"sheet", true},       {"video", true},
      {"audio", true},  {"yaw", true},     {"pitch", true},       {"background", true},
      {"quiet", false},  {"view", true},     skip_existing_option()};
  if (int code = 0; !parse_command(args, with_body_options(specs, kOptBody | kOptBap | kOptConvention | kOptDialect), kUsage, 1, 1,
                                   {}, &a, &code))
    return code;
  const std::string in = a.positional[0];
  const std::string out_dir = a.get_or("output", "");
  const std::string sheet_path = a.get_or("sheet", "");
  const std::string video_path = a.get_or("video", "");
  const std::string audio_path = a.get_or("audio", "");
  const bool quiet = a.has("quiet");
  if (out_dir.empty() && sheet_path.empty() && video_path.empty())
    return report_usage_error(Status::error(Errc::kInvalidArgument, "render needs -o DIR (or --sheet / --video)"));
  if (!audio_path.empty() && video_path.empty())
    return report_usage_error(Status::error(Errc::kInvalidArgument, "--audio needs --video"));
  if (skip_existing(a, in, {out_dir, sheet_path, video_path})) return 0;

  RenderOptions ro;
  if (auto v = a.get("size"))
    if (Status s = parse_size(*v, &ro.width, &ro.height); !s) return report_usage_error(s);
  if (Status s = parse_double_option(a, "yaw", &ro.camera.yaw_deg); !s) return report_usage_error(s);
  if (Status s = parse_double_option(a, "pitch", &ro.camera.pitch_deg); !s) return report_usage_error(s);
  if (auto v = a.get("background"))
    if (Status s = parse_color(*v, ro.background); !s) return report_usage_error(s);
  std::int64_t first = 0, last = -1;  // output frames [first, last); -1: to the end
  if (auto v = a.get("frames")) {
    std::int64_t lo = 0, hi = 0;
    if (Status s = parse_frame_range(*v, &lo, &hi); !s) return report_usage_error(s);
    first = lo;
    last = hi == std::numeric_limits<std::int64_t>::max() ? -1 : hi + 1;
  }
  long long threads = std::max(1u, std::thread::hardware_concurrency());
  if (Status s = parse_int_option(a, "threads", 1, 256, &threads); !s) return report_usage_error(s);

  // Pass 1: validate the whole stream and find its length before writing anything.
  BodyOptions body_options;
  if (Status s = parse_body_options(a, &body_options); !s) return report_usage_error(s);
  const std::string bap_path = body_options.bap;
  if (Status s = check_scene_options(a); !s) return report_usage_error(s);
  StreamProbe probe;
  if (Status s = probe_stream(in, bap_path, &probe); !s) return report_error(s);
  bool body_mode = false;
  if (Status s = plays_on_body(a, &probe, &body_mode); !s) return report_error(s);
  if (!quiet)
    for (const std::string& w : probe.source.warnings()) report_warning(w);
  if (probe.max_frame < 0) return report_error(Status::error(Errc::kInvalidArgument, in + ": the stream has no frames"));
  const std::int64_t total = probe.max_frame + 1;
  if (last < 0 || last > total) last = total;
  if (first >= last)
    return report_error(Status::error(Errc::kInvalidArgument,
                                      "--frames selects no frame: the stream has output frames 0.." +
                                          std::to_string(total - 1)));
  if (last - first > kMaxFrames)
    return report_error(Status::error(Errc::kInvalidArgument,
                                      in + ": " + std::to_string(last - first) +
                                          " output frames; render at most " + std::to_string(kMaxFrames) +
                                          " at once (use --frames A:B)"));
  double rate = probe.source.frame_rate();
  if (!(rate > 0.0) || rate > 1000.0) {
    if (!quiet) report_warning(in + ": frame rate " + std::to_string(rate) + " is not usable; using 25");
    rate = 25.0;
  }

  // The face and its rig, or the body and its rig (and the face on its head).
  Scene scene;
  SceneSetup setup;
  if (Status s = open_scene(a, body_options, &probe, body_mode, &scene, &ro.camera, &setup); !s)
    return report_error(s);
  if (!quiet)
    for (const std::string& w : setup.warnings) report_warning(w);
  const std::string& face_path = setup.shown;
  const Face& face = scene.meshes;
  Renderer probe_renderer;  // validates the options once, before any thread starts
  if (Status s = probe_renderer.init(face, ro); !s) return report_error(s);

  // Outputs (ffmpeg first: a missing ffmpeg must not leave an empty frame directory).
  // The frame folder is staged (cli_outputs.h); a sheet or video inside it is staged with it.
  StagedDir frames_dir;
  std::string frames_path, sheet_file = sheet_path, video_file = video_path;
  if (!out_dir.empty()) {
    if (Status s = frames_dir.open(out_dir); !s) return report_error(s);
    frames_path = frames_dir.path();
    if (Status s = frames_dir.stage(sheet_path, &sheet_file); !s) return report_error(s);
    if (Status s = frames_dir.stage(video_path, &video_file); !s) return report_error(s);
  }
  ContactSheet sheet;
  if (!sheet_path.empty())
    if (Status s = sheet.init(last - first, ro.width, ro.height); !s) return report_error(s);
  VideoWriter video;
  if (!video_path.empty()) {
    VideoOptions vo;
    vo.path = video_file;
    vo.width = ro.width;
    vo.height = ro.height;
    vo.frame_rate = rate;
    vo.audio_path = audio_path;
    if (Status s = video.open(vo); !s) return report_error(s);
  }

  Playback playback;
  if (Status s = playback.open(in, PlaybackOptions{}, bap_path); !s) return report_error(s);

  Pipeline pipe;
  pipe.window = 2 * threads + 2;
  pipe.next_emit = first;
  const bool keep_images = !sheet_path.empty() || !video_path.empty();
  Progress progress(last - first, !quiet && ::isatty(STDERR_FILENO));
  const auto t0 = std::chrono::steady_clock::now();

  // Emits finished frames in order (mutex held).
  auto drain = [&]() {
    for (auto it = pipe.finished.find(pipe.next_emit); it != pipe.finished.end();
         it = pipe.finished.find(pipe.next_emit)) {
      if (!video_path.empty() && !pipe.stop)
        if (Status s = video.write(it->second); !s) pipe.fail(it->first, s);
      if (sheet.wants(it->first - first))
        sheet.add(it->first - first, it->second, std::to_string(it->first));
      if (!it->second.rgba.empty()) pipe.spare.push_back(std::move(it->second));
      pipe.finished.erase(it);
      ++pipe.next_emit;
      progress.update(pipe.next_emit - first);
    }
    pipe.room.notify_all();
  };

  auto worker = [&]() {
    Renderer renderer;
    ScenePose poser(scene);
    Image own;  // this worker's frame buffer when nothing downstream keeps the pixels
    PngEncoder png;
    Status init = renderer.init(face, ro);
    for (;;) {
      Pipeline::Job job;
      Image image;
      {
        std::unique_lock<std::mutex> lock(pipe.mutex);
        pipe.work_ready.wait(lock, [&] { return pipe.stop || !pipe.jobs.empty() || pipe.no_more_jobs; });
        if (pipe.stop || pipe.jobs.empty()) return;
        job = std::move(pipe.jobs.front());
        pipe.jobs.pop_front();
        pipe.room.notify_all();
        if (keep_images && !pipe.spare.empty()) {
          image = std::move(pipe.spare.back());
          pipe.spare.pop_back();
        }
        if (!init) {
          pipe.fail(job.index, init);
          return;
        }
      }
      Image& target = keep_images ? image : own;
      Status s = renderer.render(poser.pose(job.values, job.bap), &target);
      if (s && !out_dir.empty()) s = png.write(frame_file(frames_path, job.index), target);
      std::lock_guard<std::mutex> lock(pipe.mutex);
      if (!s) {
        pipe.fail(job.index, s);
        return;
      }
      pipe.finished.emplace(job.index, std::move(image));  // empty unless keep_images
      drain();
    }
  };

  std::vector<std::thread> pool;
  for (long long i = 0; i < threads; ++i) pool.emplace_back(worker);

  // Producer: output frames in order; those before `first` only advance the state.
  FapValues values;
  std::int64_t number = 0;
  while (playback.next(&values, &number) && number < last) {
    if (number < first) continue;
    std::unique_lock<std::mutex> lock(pipe.mutex);
    pipe.room.wait(lock, [&] {
      return pipe.stop || (static_cast<long long>(pipe.jobs.size()) < threads &&
                           number < pipe.next_emit + pipe.window);
    });
    if (pipe.stop) break;
    pipe.jobs.push_back({number, values, playback.bap_values()});
    pipe.work_ready.notify_one();
    if (number + 1 >= last) break;
  }
  {
    std::lock_guard<std::mutex> lock(pipe.mutex);
    if (!playback.status().ok()) pipe.fail(number, playback.status());
    pipe.no_more_jobs = true;
    pipe.work_ready.notify_all();
  }
  for (auto& t : pool) t.join();
  progress.finish();

  if (!pipe.error.ok()) {
    video.abandon();
    return report_error(pipe.error);
  }
  if (pipe.next_emit != last) {
    video.abandon();
    return report_error(Status::error(Errc::kCorrupt, in + ": the stream ended before frame " +
                                                          std::to_string(last - 1) + " on the second read"));
  }
  if (!video_path.empty())
    if (Status s = video.close(); !s) return report_error(s);
  if (!sheet_path.empty())
    if (Status s = write_png(sheet_file, sheet.image()); !s) return report_error(s);
  if (!out_dir.empty())
    if (Status s = frames_dir.commit(); !s) return report_error(s);

  if (!quiet) {
    const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::printf("rendered %lld frames (%dx%d, %.6g frames/s stream) of %s on %s in %.2f s (%.1f frames/s, %lld threads)",
                static_cast<long long>(last - first), ro.width, ro.height, rate, in.c_str(),
                face_path.c_str(), secs, secs > 0 ? (last - first) / secs : 0.0, threads);
    if (!out_dir.empty()) std::printf("\n  frames: %s", frame_file(out_dir, first).c_str());
    if (!sheet_path.empty()) std::printf("\n  sheet:  %s", sheet_path.c_str());
    if (!video_path.empty()) std::printf("\n  video:  %s", video_path.c_str());
    std::printf("\n");
  }
  return 0;
}

}  // namespace fba::player
