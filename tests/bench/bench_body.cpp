// Body benchmarks: one BAP frame -> posed skeleton (69 joints) -> skinned
// positions of the sample body (13 380 skin vertices + eyes, teeth, tongue),
// and rendering the body at 512x512. Frames are the real perfumist_basicMotion
// stream's, cycled.
#include <string>
#include <vector>

#include <benchmark/benchmark.h>

#include "fba/body/body_rig.h"
#include "player/io/body_gltf.h"
#include "player/playback/playback.h"
#include "player/render/body_view.h"
#include "player/render/renderer.h"

namespace fba {
namespace {

struct Fixture {
  Body body;
  std::vector<BapValues> frames;
  Status loaded;
  Fixture() {
    std::vector<std::string> w;
    loaded = player::read_gltf_body(std::string(FBA_SOURCE_DIR) + "/samples/bodies/makehuman.glb", &body, &w);
    player::Playback pb;
    if (pb.open(std::string(FBA_SHARED_DIR) + "/conformance/fba/streams/perfumist_basicMotion.FBA").ok()) {
      FapValues fv;
      std::int64_t n = 0;
      while (pb.next(&fv, &n)) frames.push_back(pb.bap_values());
    }
    if (frames.empty()) frames.push_back(BapValues{});
  }
};

const Fixture& fixture() {
  static const Fixture f;
  return f;
}

void BM_BodyPoseAndSkin(benchmark::State& state) {
  const Fixture& f = fixture();
  BodyRig rig;
  if (!f.loaded.ok() || !rig.init(f.body, BapConvention::kVisage, {}).ok()) {
    state.SkipWithError("cannot load samples/bodies/makehuman.glb");
    return;
  }
  BodyPose pose;
  BodyPositions pos;
  std::size_t i = 0;
  for (auto _ : state) {
    rig.pose(f.frames[i++ % f.frames.size()], &pose);
    rig.skin(pose, &pos);
    benchmark::DoNotOptimize(pos[0].data());
  }
  state.counters["frames/s"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_BodyPoseAndSkin)->Unit(benchmark::kMicrosecond);

void BM_BodyPoseOnly(benchmark::State& state) {
  const Fixture& f = fixture();
  BodyRig rig;
  if (!f.loaded.ok() || !rig.init(f.body, BapConvention::kVisage, {}).ok()) {
    state.SkipWithError("cannot load samples/bodies/makehuman.glb");
    return;
  }
  BodyPose pose;
  std::size_t i = 0;
  for (auto _ : state) {
    rig.pose(f.frames[i++ % f.frames.size()], &pose);
    benchmark::DoNotOptimize(pose.world.data());
  }
  state.counters["frames/s"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_BodyPoseOnly)->Unit(benchmark::kMicrosecond);

void BM_BodyRender512(benchmark::State& state) {
  const Fixture& f = fixture();
  BodyRig rig;
  if (!f.loaded.ok() || !rig.init(f.body, BapConvention::kVisage, {}).ok()) {
    state.SkipWithError("cannot load samples/bodies/makehuman.glb");
    return;
  }
  player::RenderOptions ro;
  player::Renderer renderer;
  if (!player::frame_body_view(f.body, player::BodyView::kBody, &ro.camera).ok() || !renderer.init(f.body.meshes, ro).ok()) {
    state.SkipWithError("cannot set up the renderer");
    return;
  }
  BodyPose pose;
  BodyPositions pos;
  Image image;
  std::size_t i = 0;
  for (auto _ : state) {
    rig.pose(f.frames[i++ % f.frames.size()], &pose);
    rig.skin(pose, &pos);
    if (!renderer.render(pos, &image).ok()) {
      state.SkipWithError("render failed");
      return;
    }
    benchmark::DoNotOptimize(image.rgba.data());
  }
  state.counters["frames/s"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_BodyRender512)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace fba

BENCHMARK_MAIN();
