// Based on: the worker pool of player/cli/cli_render.cpp (one Renderer and
// ScenePose per thread, frames independent of each other), reduced to a
// request/collect queue for real-time display.
#include "player/live/render_queue.h"

#include <algorithm>


namespace fba::player {

RenderQueue::~RenderQueue() { stop(); }

Status RenderQueue::start(const Scene& scene, const RenderOptions& options, int threads,
                          std::function<void()> notify) {
  if (threads < 1 || threads > 256)
    return Status::error(Errc::kInvalidArgument, "render threads must be 1..256");
  Renderer probe;  // validates the options once, before any thread starts
  if (Status s = probe.init(scene.meshes, options); !s) return s;
  scene_ = &scene;
  options_ = options;
  notify_ = std::move(notify);
  for (int i = 0; i < threads; ++i) workers_.emplace_back([this] { work(); });
  return Status::success();
}

void RenderQueue::stop() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
    work_ready_.notify_all();
  }
  for (auto& t : workers_) t.join();
  workers_.clear();
}

void RenderQueue::request(std::int64_t index, const FapValues& faps, const BapValues& baps) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (stop_) return;
  for (const Job& j : jobs_)
    if (j.index == index) return;
  if (running_.count(index) || done_.count(index)) return;
  jobs_.push_back({index, faps, baps});
  work_ready_.notify_one();
}

bool RenderQueue::requested(std::int64_t index) const {
  std::lock_guard<std::mutex> lock(mutex_);
  if (running_.count(index) || done_.count(index)) return true;
  return std::any_of(jobs_.begin(), jobs_.end(), [&](const Job& j) { return j.index == index; });
}

void RenderQueue::cancel_before(std::int64_t index) {
  std::lock_guard<std::mutex> lock(mutex_);
  jobs_.erase(std::remove_if(jobs_.begin(), jobs_.end(), [&](const Job& j) { return j.index < index; }),
              jobs_.end());
}

void RenderQueue::clear() {
  std::lock_guard<std::mutex> lock(mutex_);
  jobs_.clear();
  for (auto& [i, image] : done_) spare_.push_back(std::move(image));
  done_.clear();
  running_.clear();  // their results belong to the old generation
  ++generation_;
}

bool RenderQueue::take_newest(std::int64_t lo, std::int64_t hi, std::int64_t* index, fba::Image* image) {
  std::lock_guard<std::mutex> lock(mutex_);
  auto it = done_.upper_bound(hi);
  if (it == done_.begin()) return false;
  --it;
  if (it->first < lo) return false;
  *index = it->first;
  if (!image->rgba.empty()) spare_.push_back(std::move(*image));
  *image = std::move(it->second);
  ++it;
  for (auto j = done_.begin(); j != it; j = done_.erase(j))
    if (!j->second.rgba.empty()) spare_.push_back(std::move(j->second));
  return true;
}

int RenderQueue::busy() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return static_cast<int>(jobs_.size() + running_.size());
}

Status RenderQueue::error() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return error_;
}

std::int64_t RenderQueue::frames_rendered() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return frames_rendered_;
}

double RenderQueue::render_seconds() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return render_seconds_;
}

void RenderQueue::work() {
  Renderer renderer;
  ScenePose poser(*scene_);
  const Status init = renderer.init(scene_->meshes, options_);
  for (;;) {
    Job job;
    fba::Image image;
    std::uint64_t generation;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      work_ready_.wait(lock, [&] { return stop_ || !jobs_.empty(); });
      if (stop_) return;
      if (!init) {
        error_ = init;
        stop_ = true;
        work_ready_.notify_all();
        return;
      }
      job = std::move(jobs_.front());
      jobs_.pop_front();
      running_.insert(job.index);
      generation = generation_;
      if (!spare_.empty()) {
        image = std::move(spare_.back());
        spare_.pop_back();
      }
    }
    const auto t0 = std::chrono::steady_clock::now();
    const Status s = renderer.render(poser.pose(job.faps, job.baps), &image);
    const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    {
      std::lock_guard<std::mutex> lock(mutex_);
      ++frames_rendered_;
      render_seconds_ += secs;
      if (!s) {
        error_ = s;
        stop_ = true;
        work_ready_.notify_all();
        return;
      }
      if (generation == generation_) {
        running_.erase(job.index);
        done_[job.index] = std::move(image);
      }
    }
    if (notify_) notify_();
  }
}

}  // namespace fba::player
