// Body benchmarks: one BAP frame -> posed skeleton (69 joints) -> skinned
// positions of the sample body (13 380 skin vertices + eyes, teeth, tongue),
// and rendering the body at 512x512. Frames are the real perfumist_basicMotion
// stream's, cycled. Face + body together: one FAP + BAP frame of angry_0 (both
// parts) -> the head's muscle rig, then the merged skin of the whole body
// (fba/body/body_face_rig.h), and the head's face rig alone for comparison.
#include <string>
#include <vector>

#include <benchmark/benchmark.h>

#include "fba/body/body_face_rig.h"
#include "fba/body/body_rig.h"
#include "fba/mapping/animate.h"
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

// angry_0's FAP + BAP frames.
struct FaceBodyFrames {
  std::vector<FapValues> faps;
  std::vector<BapValues> baps;
  FaceBodyFrames() {
    player::Playback pb;
    if (pb.open(std::string(FBA_SHARED_DIR) + "/conformance/fba/streams/angry_0.fba").ok()) {
      FapValues fv;
      std::int64_t n = 0;
      while (pb.next(&fv, &n)) faps.push_back(fv), baps.push_back(pb.bap_values());
    }
    if (faps.empty()) faps.emplace_back(), baps.push_back(BapValues{});
  }
};

const FaceBodyFrames& face_body_frames() {
  static const FaceBodyFrames f;
  return f;
}

// The face on the sample body, or null (the benchmark is marked skipped with an error).
const BodyFaceRig* face_rig(benchmark::State& state) {
  static BodyFaceRig rig;
  static const Status built = fixture().loaded.ok()
                                  ? rig.init(fixture().body, BapConvention::kVisage, bap_units(BapDialect::kMpeg4, "3.2"))
                                  : fixture().loaded;
  if (built.ok()) return &rig;
  state.SkipWithError("cannot build the face on samples/bodies/makehuman.glb");
  return nullptr;
}

void BM_BodyFaceFrame(benchmark::State& state) {
  const FaceBodyFrames& fb = face_body_frames();
  const BodyFaceRig* r = face_rig(state);
  if (!r) return;
  const BodyFaceRig& rig = *r;
  BodyFaceFrame frame = rig.make_frame();
  std::size_t i = 0;
  for (auto _ : state) {
    const std::size_t k = i++ % fb.faps.size();
    rig.animate(fb.faps[k], fb.baps[k], &frame);
    benchmark::DoNotOptimize(frame.positions[0].data());
  }
  state.counters["frames/s"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_BodyFaceFrame)->Unit(benchmark::kMicrosecond);

void BM_HeadFaceRigOnly(benchmark::State& state) {
  const FaceBodyFrames& fb = face_body_frames();
  const BodyFaceRig* r = face_rig(state);
  if (!r) return;
  const BodyFaceRig& rig = *r;
  RigFrame frame = make_frame(rig.face_rig());
  std::size_t i = 0;
  for (auto _ : state) {
    animate(rig.face_rig(), fb.faps[i++ % fb.faps.size()], &frame);
    benchmark::DoNotOptimize(frame.positions[0].data());
  }
  state.counters["frames/s"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_HeadFaceRigOnly)->Unit(benchmark::kMicrosecond);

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
