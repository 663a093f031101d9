// `fbaplayer play` benchmarks, without a window (the parts that take time):
//   BM_PlayRender/SIZE/THREADS  frames rendered per second by play's RenderQueue
//                               (animate + render on THREADS workers, the frames
//                               a changing animation) at SIZE x SIZE
//   BM_LiveLatency/SIZE         a .fap frame written to a TCP connection ->
//                               decoded by LiveInput + FrameFeed -> rendered by
//                               the RenderQueue (manual time: the latency per
//                               frame; the window's present adds ~1 ms, see
//                               `fbaplayer play --stats`)
// Run: build-X/tests/bench/bench_play [--benchmark_filter=...]
#include <benchmark/benchmark.h>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <condition_variable>
#include <memory>
#include <mutex>
#include <string>

#include "tests/bench/bench_scene.h"
#include "fba/mapping/build_rig.h"
#include "fba/rig/rig.h"
#include "player/io/face_io.h"
#include "player/live/frame_feed.h"
#include "player/live/live_input.h"
#include "player/live/render_queue.h"

namespace {

using namespace fba;
using namespace fba::player;

using bench::scene;

// The bench face as the scene play draws (player/playback/scene.h).
const fba::player::Scene& play_scene() {
  static const std::unique_ptr<fba::player::Scene> s = [] {
    auto p = std::make_unique<fba::player::Scene>();
    p->meshes = scene().face;
    p->rig = scene().rig;
    return p;
  }();
  return *s;
}
const BapValues kNoBaps{};

void pose(int i, FapValues* v) {
  v->clear();
  const double t = i * 0.08;
  v->set(3, 300 + 300 * std::sin(t));
  v->set(12, 150 * std::sin(t * 0.7));
  v->set(13, 150 * std::sin(t * 0.7));
  v->set(49, 15000 * std::sin(t * 0.3));
}

// Wakes the benchmark thread when a worker finishes a frame.
struct Signal {
  std::mutex m;
  std::condition_variable cv;
  int count = 0;
  void notify() {
    std::lock_guard<std::mutex> l(m);
    ++count;
    cv.notify_all();
  }
};

// Waits until the queue has frame k finished and takes it.
void take(RenderQueue& q, Signal& done, std::int64_t k, Image* image) {
  for (;;) {
    int seen;
    {
      std::lock_guard<std::mutex> l(done.m);
      seen = done.count;
    }
    std::int64_t got = -1;
    if (q.take_newest(k, k, &got, image)) return;
    std::unique_lock<std::mutex> l(done.m);
    done.cv.wait(l, [&] { return done.count != seen; });
  }
}

void BM_PlayRender(benchmark::State& state) {
  if (!scene().ok) {
    state.SkipWithError(scene().error.c_str());
    return;
  }
  RenderOptions ro;
  ro.width = ro.height = static_cast<int>(state.range(0));
  const int threads = static_cast<int>(state.range(1));
  Signal done;
  RenderQueue q;
  if (Status s = q.start(play_scene(), ro, threads, [&] { done.notify(); }); !s) {
    state.SkipWithError(s.message.c_str());
    return;
  }
  // The queue kept full as play keeps it (threads + 1 frames ahead), frames taken in order.
  std::int64_t next_request = 0, next_take = 0;
  FapValues v;
  Image image;
  for (auto _ : state) {
    while (next_request < next_take + threads + 1) {
      pose(static_cast<int>(next_request), &v);
      q.request(next_request++, v, kNoBaps);
    }
    take(q, done, next_take++, &image);
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["threads"] = threads;
}
BENCHMARK(BM_PlayRender)->Args({512, 1})->Args({512, 2})->Args({1024, 1})->Args({1024, 2})->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_LiveLatency(benchmark::State& state) {
  if (!scene().ok) {
    state.SkipWithError(scene().error.c_str());
    return;
  }
  RenderOptions ro;
  ro.width = ro.height = static_cast<int>(state.range(0));
  // A sender: the benchmark, on a loopback socket the LiveInput connects to.
  const int listener = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  ::bind(listener, reinterpret_cast<sockaddr*>(&a), sizeof a);
  ::listen(listener, 1);
  socklen_t len = sizeof a;
  ::getsockname(listener, reinterpret_cast<sockaddr*>(&a), &len);
  LiveAddress address;
  if (Status s = parse_live_address("tcp://127.0.0.1:" + std::to_string(ntohs(a.sin_port)), &address); !s) {
    state.SkipWithError(s.message.c_str());
    return;
  }
  LiveInput input;
  if (Status s = input.start(address); !s) {
    state.SkipWithError(s.message.c_str());
    return;
  }
  const int sender = ::accept(listener, nullptr, nullptr);
  Signal arrived, rendered;
  FrameFeed feed;
  feed.start_live(&input, [&] { arrived.notify(); });
  RenderQueue q;
  if (Status s = q.start(play_scene(), ro, 1, [&] { rendered.notify(); }); !s) {
    state.SkipWithError(s.message.c_str());
    return;
  }
  const std::int64_t frames = 1000000;
  std::string text = "2.1 bench 25 " + std::to_string(frames) + "\n";
  std::string mask;
  for (int n = 1; n <= 68; ++n) mask += (n == 3 || n == 49) ? "1 " : "0 ";
  mask.back() = '\n';
  std::int64_t k = 0;
  FapValues v;
  Image image;
  for (auto _ : state) {
    text += mask + std::to_string(k) + " " + std::to_string(300 + (k % 50) * 8) + " " +
            std::to_string((k % 100) * 300) + "\n";
    const auto t0 = std::chrono::steady_clock::now();
    if (::send(sender, text.data(), text.size(), MSG_NOSIGNAL) != static_cast<ssize_t>(text.size())) {
      state.SkipWithError("send failed");
      break;
    }
    text.clear();
    {
      std::unique_lock<std::mutex> l(arrived.m);
      arrived.cv.wait(l, [&] { return feed.size() > k || feed.done(); });
    }
    if (feed.done()) {
      state.SkipWithError(feed.status().message.c_str());
      break;
    }
    BapValues baps{};
    feed.values(k, &v, &baps);
    q.request(k, v, kNoBaps);
    take(q, rendered, k, &image);
    state.SetIterationTime(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    ++k;
  }
  ::close(sender);
  ::close(listener);
  input.stop();
  feed.stop();
  q.stop();
}
BENCHMARK(BM_LiveLatency)->Arg(64)->Arg(512)->Arg(1024)->UseManualTime()->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
