// FAP frame -> positions, end to end, on Song (issue 6 target: >= 10 000
// frames/s, single thread): FapState::apply (held FAPs, left/right
// interpolation) + fill + FAP 1/2 expansion + animate (fap_to_pose + evaluate).
// Frames come from the real Xface joy.fap (samples/streams) and the decoded
// angry_0 stream (all FAP groups incl. head and eyes), cycled.
#include <benchmark/benchmark.h>

#include <cstdio>

#include "codec/fap_text.h"
#include "fba/animate.h"
#include "fba/fap_state.h"
#include "fba/high_level_faps.h"
#include "tests/eval/eval_faces.h"

namespace {

std::vector<fba::FapFrame> load_frames(const std::string& path) {
  std::vector<fba::FapFrame> frames;
  fba::codec::FapTextReader r;
  if (!r.open(path)) return frames;
  fba::FapFrame f;
  while (r.next_frame(&f)) frames.push_back(f);
  return frames;
}

void run(benchmark::State& state, const std::string& stream, bool with_viseme) {
  fba::Face face;
  if (fba::Status s = fba::eval::load_sample_face(FBA_SOURCE_DIR, "song", &face); !s) {
    state.SkipWithError(s.message.c_str());
    return;
  }
  fba::Rig rig;
  if (fba::Status s = fba::build_rig(face, fba::RigOptions{}, &rig); !s) {
    state.SkipWithError(s.message.c_str());
    return;
  }
  std::vector<fba::FapFrame> frames = load_frames(stream);
  if (frames.empty()) {
    state.SkipWithError(("no frames in " + stream).c_str());
    return;
  }
  if (with_viseme)
    for (size_t i = 0; i < frames.size(); ++i) {
      frames[i].mask[0] = frames[i].mask[1] = true;
      frames[i].viseme = fba::Viseme{static_cast<int>(i % 15), static_cast<int>((i + 3) % 15), static_cast<int>(i % 64), 0};
      frames[i].expression = fba::Expression{static_cast<int>(i % 7), 40, 1, 20, 0, 0};
    }
  fba::FapState fap_state;
  fba::FapValues values;
  fba::RigFrame frame = fba::make_frame(rig);
  size_t k = 0;
  for (auto _ : state) {
    fap_state.apply(frames[k]);
    fap_state.fill(&values);
    fba::add_high_level_faps(fba::default_high_level_table(), &values);
    fba::animate(rig, values, &frame);
    benchmark::DoNotOptimize(frame.positions[rig.skin_mesh].data());
    if (++k == frames.size()) k = 0;
  }
  size_t vertices = 0;
  for (const auto& m : rig.neutral) vertices += m.size();
  state.counters["frames/s"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["vertices"] = static_cast<double>(vertices);
}

void BM_AnimateSong_XfaceJoy(benchmark::State& state) {
  run(state, std::string(FBA_SOURCE_DIR) + "/samples/streams/joy.fap", false);
}
void BM_AnimateSong_Angry0(benchmark::State& state) {
  run(state, std::string(FBA_SHARED_DIR) + "/conformance/fba/expected/angry_0.fap", false);
}
void BM_AnimateSong_Angry0_WithVisemeAndExpression(benchmark::State& state) {
  run(state, std::string(FBA_SHARED_DIR) + "/conformance/fba/expected/angry_0.fap", true);
}
// The FAP-state part alone (apply + fill + FAP 1/2 expansion): what this
// layer adds to the rig's evaluation.
void BM_FapStateAndHighLevel(benchmark::State& state) {
  std::vector<fba::FapFrame> frames = load_frames(std::string(FBA_SHARED_DIR) + "/conformance/fba/expected/angry_0.fap");
  if (frames.empty()) {
    state.SkipWithError("no frames");
    return;
  }
  for (size_t i = 0; i < frames.size(); ++i) {
    frames[i].mask[0] = frames[i].mask[1] = true;
    frames[i].viseme = fba::Viseme{static_cast<int>(i % 15), static_cast<int>((i + 3) % 15), static_cast<int>(i % 64), 0};
    frames[i].expression = fba::Expression{static_cast<int>(i % 7), 40, 1, 20, 0, 0};
  }
  fba::FapState fap_state;
  fba::FapValues values;
  size_t k = 0;
  for (auto _ : state) {
    fap_state.apply(frames[k]);
    fap_state.fill(&values);
    fba::add_high_level_faps(fba::default_high_level_table(), &values);
    benchmark::DoNotOptimize(values.value.data());
    if (++k == frames.size()) k = 0;
  }
  state.counters["frames/s"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_FapStateAndHighLevel);
BENCHMARK(BM_AnimateSong_XfaceJoy)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_AnimateSong_Angry0)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_AnimateSong_Angry0_WithVisemeAndExpression)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
