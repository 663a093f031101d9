// Body benchmarks: one BAP frame -> posed skeleton (69 joints) -> skinned
// positions of the sample body (13 380 skin vertices + eyes, teeth, tongue),
// and rendering the body at 512x512. Frames are the real perfumist_basicMotion
// stream's, cycled. Face + body together: one FAP + BAP frame of angry_0 (both
// parts) -> the head's muscle rig, then the merged skin of the whole body
// (fba/body/body_face_rig.h), and the head's face rig alone for comparison.
#include <cstdlib>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>

#include "fba/body/body_face_rig.h"
#include "fba/body/body_rig.h"
#include "fba/mapping/animate.h"
#include "player/playback/playback.h"
#include "player/render/body_view.h"
#include "player/render/renderer.h"
#include "tests/bench/bench_scene.h"
#include "tests/support/sample_body.h"

namespace fba {
namespace {

// Every output frame of a conformance stream (FBA_SHARED, else the configured
// ../shared), FAPs and BAPs; `read` is the open's error, or kIoError for a
// stream without frames (the benchmarks then fail instead of timing nothing).
struct StreamFrames {
  std::vector<FapValues> faps;
  std::vector<BapValues> baps;
  Status read;
};

StreamFrames read_stream(const std::string& name) {
  StreamFrames out;
  const std::string path = bench::shared_dir() + "/conformance/fba/streams/" + name;
  player::Playback pb;
  out.read = pb.open(path);
  FapValues fv;
  std::int64_t n = 0;
  while (out.read.ok() && pb.next(&fv, &n)) out.faps.push_back(fv), out.baps.push_back(pb.bap_values());
  if (out.read.ok() && out.faps.empty()) out.read = Status::error(Errc::kIoError, path + ": no frames");
  return out;
}

// The sample body, perfumist_basicMotion (body only) and angry_0 (face + body).
struct Fixture {
  Body body;
  StreamFrames body_frames = read_stream("perfumist_basicMotion.FBA");
  StreamFrames face_body_frames = read_stream("angry_0.fba");
  Status loaded;
  Fixture() {
    loaded = test::load_sample_body(&body);
    for (const Status* s : {&body_frames.read, &face_body_frames.read})
      if (loaded.ok() && !s->ok()) loaded = *s;
  }
};

const Fixture& fixture() {
  static const Fixture f;
  return f;
}

// A rig on the sample body, built once, or null with the benchmark marked as
// failed (SkipWithError, naming what failed).
template <typename RigT>
const RigT* sample_rig(benchmark::State& state, const BapUnits& units) {
  static RigT rig;
  static const Status built = fixture().loaded.ok() ? rig.init(fixture().body, BapConvention::kVisage, units) : fixture().loaded;
  if (built.ok()) return &rig;
  state.SkipWithError(("cannot set up the sample body: " + built.message).c_str());
  return nullptr;
}
const BodyFaceRig* face_rig(benchmark::State& state) {
  return sample_rig<BodyFaceRig>(state, bap_units(BapDialect::kMpeg4, "3.2"));
}
const BodyRig* body_rig(benchmark::State& state) { return sample_rig<BodyRig>(state, {}); }

// The frames/s counter every benchmark here reports (one iteration = one frame).
void count_frames(benchmark::State& state) {
  state.counters["frames/s"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

void BM_BodyFaceFrame(benchmark::State& state) {
  const StreamFrames& fb = fixture().face_body_frames;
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
  count_frames(state);
}
BENCHMARK(BM_BodyFaceFrame)->Unit(benchmark::kMicrosecond);

void BM_HeadFaceRigOnly(benchmark::State& state) {
  const StreamFrames& fb = fixture().face_body_frames;
  const BodyFaceRig* r = face_rig(state);
  if (!r) return;
  const BodyFaceRig& rig = *r;
  RigFrame frame = make_frame(rig.face_rig());
  std::size_t i = 0;
  for (auto _ : state) {
    animate(rig.face_rig(), fb.faps[i++ % fb.faps.size()], &frame);
    benchmark::DoNotOptimize(frame.positions[0].data());
  }
  count_frames(state);
}
BENCHMARK(BM_HeadFaceRigOnly)->Unit(benchmark::kMicrosecond);

void BM_BodyPoseAndSkin(benchmark::State& state) {
  const Fixture& f = fixture();
  const BodyRig* r = body_rig(state);
  if (!r) return;
  const BodyRig& rig = *r;
  BodyPose pose;
  BodyPositions pos;
  std::size_t i = 0;
  for (auto _ : state) {
    rig.pose(f.body_frames.baps[i++ % f.body_frames.baps.size()], &pose);
    rig.skin(pose, &pos);
    benchmark::DoNotOptimize(pos[0].data());
  }
  count_frames(state);
}
BENCHMARK(BM_BodyPoseAndSkin)->Unit(benchmark::kMicrosecond);

void BM_BodyPoseOnly(benchmark::State& state) {
  const Fixture& f = fixture();
  const BodyRig* r = body_rig(state);
  if (!r) return;
  const BodyRig& rig = *r;
  BodyPose pose;
  std::size_t i = 0;
  for (auto _ : state) {
    rig.pose(f.body_frames.baps[i++ % f.body_frames.baps.size()], &pose);
    benchmark::DoNotOptimize(pose.world.data());
  }
  count_frames(state);
}
BENCHMARK(BM_BodyPoseOnly)->Unit(benchmark::kMicrosecond);

void BM_BodyRender512(benchmark::State& state) {
  const Fixture& f = fixture();
  const BodyRig* r = body_rig(state);
  if (!r) return;
  const BodyRig& rig = *r;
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
    rig.pose(f.body_frames.baps[i++ % f.body_frames.baps.size()], &pose);
    rig.skin(pose, &pos);
    if (!renderer.render(pos, &image).ok()) {
      state.SkipWithError("render failed");
      return;
    }
    benchmark::DoNotOptimize(image.rgba.data());
  }
  count_frames(state);
}
BENCHMARK(BM_BodyRender512)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace fba

BENCHMARK_MAIN();
