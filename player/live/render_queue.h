// RenderQueue: worker threads that turn output frames (FAP and BAP values) into
// images ahead of the moment they are shown, for `fbaplayer play`.
//
// Each worker owns a Renderer and a ScenePose and does what `render` does per
// frame (pose the scene, player/playback/scene.h, then Renderer::render), so
// the pixels are those of `fbaplayer render` for the same frame, size and camera. Frames are rendered
// in request order; finished images wait until take_newest() collects them.
// A frame that is no longer wanted (late, or before a seek) is forgotten:
// queued work below a bound is cancelled (cancel_before), results of an older
// generation (before clear()) are thrown away when they finish. `notify`
// (optional) is called from a worker after each finished frame.
//
// Errors: init()'s (Renderer::init); a frame's render error is kept (error())
// and stops the queue.
#pragma once

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <functional>
#include <map>
#include <mutex>
#include <set>
#include <thread>
#include <vector>

#include "fba/body/bap_semantics.h"
#include "fba/standard/fap_values.h"
#include "fba/standard/status.h"
#include "player/playback/scene.h"
#include "player/render/renderer.h"

namespace fba::player {

class RenderQueue {
 public:
  RenderQueue() = default;
  ~RenderQueue();
  RenderQueue(const RenderQueue&) = delete;
  RenderQueue& operator=(const RenderQueue&) = delete;

  // Starts `threads` (1..256) workers. The scene must outlive the queue.
  Status start(const Scene& scene, const RenderOptions& options, int threads, std::function<void()> notify = {});
  void stop();

  // Asks for frame `index` unless it is already queued, rendering or finished.
  void request(std::int64_t index, const FapValues& faps, const BapValues& baps);
  bool requested(std::int64_t index) const;
  // Cancels queued (not started) frames below `index`.
  void cancel_before(std::int64_t index);
  // Forgets everything (queued, finished; running frames are discarded when done).
  void clear();
  // The newest finished frame in [lo, hi]: its image is moved into *image and
  // it and every older finished frame are forgotten. false: none there.
  bool take_newest(std::int64_t lo, std::int64_t hi, std::int64_t* index, fba::Image* image);
  // Frames in flight (queued or rendering).
  int busy() const;

  Status error() const;
  // Frames rendered and the seconds the workers spent on them (animate + render).
  std::int64_t frames_rendered() const;
  double render_seconds() const;

 private:
  struct Job {
    std::int64_t index;
    FapValues faps;
    BapValues baps;
  };
  void work();

  const Scene* scene_ = nullptr;
  RenderOptions options_;
  std::function<void()> notify_;
  std::vector<std::thread> workers_;

  mutable std::mutex mutex_;
  std::condition_variable work_ready_;
  std::deque<Job> jobs_;
  std::set<std::int64_t> running_;
  std::map<std::int64_t, fba::Image> done_;
  std::vector<fba::Image> spare_;
  std::uint64_t generation_ = 0;
  bool stop_ = false;
  Status error_;
  std::int64_t frames_rendered_ = 0;
  double render_seconds_ = 0.0;
};

}  // namespace fba::player
