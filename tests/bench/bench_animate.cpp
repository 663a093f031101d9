// FAP frame -> positions, end to end, on Song (issue 6 target: >= 10 000
// frames/s, single thread): FapState::apply (held FAPs, left/right
// interpolation) + fill + FAP 1/2 expansion + animate (fap_to_pose, evaluate,
// fold limiter). Frames come from the real Xface joy.fap (samples/streams),
// the decoded angry_0 stream (all FAP groups incl. head and eyes) and the
// decoded 4500-frame headmotion_long stream, cycled; *_NoFoldLimit: the same
// with RigFrame::limit_folds off. The BM_Stage_* cases
// time the stages of animate() alone on the angry_0 frames with viseme and
// expression (values, poses and positions precomputed per frame).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdio>

#include "codec/fap_text.h"
#include "fba/mapping/build_rig.h"
#include "fba/mapping/animate.h"
#include "fba/standard/fap_state.h"
#include "fba/standard/high_level_faps.h"
#include "tests/bench/bench_scene.h"
#include "tests/support/eval_faces.h"

namespace {

std::vector<fba::FapFrame> load_frames(const std::string& path) {
  std::vector<fba::FapFrame> frames;
  fba::codec::FapTextReader r;
  if (!r.open(path)) return frames;
  fba::FapFrame f;
  while (r.next_frame(&f)) frames.push_back(f);
  return frames;
}

void run(benchmark::State& state, const std::string& stream, bool with_viseme, bool limit_folds = true) {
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
  frame.limit_folds = limit_folds;
  size_t k = 0, folding = 0, jaw_limited = 0;
  for (auto _ : state) {
    fap_state.apply(frames[k]);
    fap_state.fill(&values);
    fba::add_high_level_faps(fba::default_high_level_table(), &values);
    fba::animate(rig, values, &frame);
    benchmark::DoNotOptimize(frame.positions[rig.skin_mesh].data());
    folding += frame.fold.folded > 0;
    jaw_limited += frame.fold.jaw_scale < 1.0f;
    if (++k == frames.size()) k = 0;
  }
  size_t vertices = 0;
  for (const auto& m : rig.neutral) vertices += m.size();
  state.counters["frames/s"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["vertices"] = static_cast<double>(vertices);
  if (limit_folds) {
    // Share of the frames in which the limiter found folds / scaled the jaw back.
    const double n = static_cast<double>(std::max<benchmark::IterationCount>(state.iterations(), 1));
    state.counters["folding"] = static_cast<double>(folding) / n;
    state.counters["jaw_limited"] = static_cast<double>(jaw_limited) / n;
  }
}

void BM_AnimateSong_XfaceJoy(benchmark::State& state) {
  run(state, std::string(FBA_SOURCE_DIR) + "/samples/streams/joy.fap", false);
}
void BM_AnimateSong_Angry0(benchmark::State& state) {
  run(state, fba::bench::shared_dir() + "/conformance/fba/expected/angry_0.fap", false);
}
void BM_AnimateSong_Angry0_WithVisemeAndExpression(benchmark::State& state) {
  run(state, fba::bench::shared_dir() + "/conformance/fba/expected/angry_0.fap", true);
}
// The same without the fold limiter (RigFrame::limit_folds = false): fap_to_pose + evaluate.
void BM_AnimateSong_XfaceJoy_NoFoldLimit(benchmark::State& state) {
  run(state, std::string(FBA_SOURCE_DIR) + "/samples/streams/joy.fap", false, false);
}
void BM_AnimateSong_Angry0_NoFoldLimit(benchmark::State& state) {
  run(state, fba::bench::shared_dir() + "/conformance/fba/expected/angry_0.fap", false, false);
}
void BM_AnimateSong_Angry0_WithVisemeAndExpression_NoFoldLimit(benchmark::State& state) {
  run(state, fba::bench::shared_dir() + "/conformance/fba/expected/angry_0.fap", true, false);
}
void BM_AnimateSong_HeadmotionLong(benchmark::State& state) {
  run(state, fba::bench::shared_dir() + "/conformance/fba/expected/headmotion_long.fap", false);
}

// Stages of animate() on the angry_0 frames with viseme and expression.
struct Stages {
  fba::Rig rig;
  std::vector<fba::FapValues> values;  // per frame, after FapState and FAP 1/2 expansion
  std::vector<fba::Pose> poses;        // fap_to_pose of each (before the fold limiter)
  std::string error;
};

const Stages& stages() {
  static Stages st;
  static bool done = false;
  if (done) return st;
  done = true;
  fba::Face face;
  if (fba::Status s = fba::eval::load_sample_face(FBA_SOURCE_DIR, "song", &face); !s) {
    st.error = s.message;
    return st;
  }
  if (fba::Status s = fba::build_rig(face, fba::RigOptions{}, &st.rig); !s) {
    st.error = s.message;
    return st;
  }
  std::vector<fba::FapFrame> frames = load_frames(fba::bench::shared_dir() + "/conformance/fba/expected/angry_0.fap");
  if (frames.empty()) st.error = "no frames in angry_0.fap";
  fba::FapState fap_state;
  for (size_t i = 0; i < frames.size(); ++i) {
    frames[i].mask[0] = frames[i].mask[1] = true;
    frames[i].viseme = fba::Viseme{static_cast<int>(i % 15), static_cast<int>((i + 3) % 15), static_cast<int>(i % 64), 0};
    frames[i].expression = fba::Expression{static_cast<int>(i % 7), 40, 1, 20, 0, 0};
    fba::FapValues v;
    fap_state.apply(frames[i]);
    fap_state.fill(&v);
    fba::add_high_level_faps(fba::default_high_level_table(), &v);
    st.values.push_back(v);
    st.poses.push_back(fba::make_pose(st.rig));
    fba::fap_to_pose(st.rig, v, &st.poses.back());
  }
  return st;
}

void BM_Stage_FapToPose(benchmark::State& state) {
  const Stages& st = stages();
  if (!st.error.empty()) {
    state.SkipWithError(st.error.c_str());
    return;
  }
  fba::Pose pose = fba::make_pose(st.rig);
  size_t k = 0;
  for (auto _ : state) {
    fba::fap_to_pose(st.rig, st.values[k], &pose);
    benchmark::DoNotOptimize(pose.weights.data());
    if (++k == st.values.size()) k = 0;
  }
  state.counters["frames/s"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
void BM_Stage_Evaluate(benchmark::State& state) {
  const Stages& st = stages();
  if (!st.error.empty()) {
    state.SkipWithError(st.error.c_str());
    return;
  }
  fba::MeshPositions positions = fba::make_positions(st.rig);
  size_t k = 0;
  for (auto _ : state) {
    fba::evaluate(st.rig, st.poses[k], &positions);
    benchmark::DoNotOptimize(positions[st.rig.skin_mesh].data());
    if (++k == st.poses.size()) k = 0;
  }
  state.counters["frames/s"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
// The fold limiter after evaluate (the copy of pose and positions it starts
// from is timed too; BM_Stage_Copy gives that copy alone).
void stage_fold(benchmark::State& state, bool limit) {
  const Stages& st = stages();
  if (!st.error.empty()) {
    state.SkipWithError(st.error.c_str());
    return;
  }
  std::vector<fba::MeshPositions> evaluated;
  for (const fba::Pose& p : st.poses) {
    evaluated.push_back(fba::make_positions(st.rig));
    fba::evaluate(st.rig, p, &evaluated.back());
  }
  fba::RigFrame frame = fba::make_frame(st.rig);
  size_t k = 0, folded = 0;
  for (auto _ : state) {
    frame.pose.weights = st.poses[k].weights;  // same size: no allocation
    frame.pose.joints = st.poses[k].joints;
    for (size_t m = 0; m < frame.positions.size(); ++m)
      std::copy(evaluated[k][m].begin(), evaluated[k][m].end(), frame.positions[m].begin());
    if (limit) folded += static_cast<size_t>(fba::limit_folds(st.rig, &frame.limiter, &frame.pose, &frame.positions).folded);
    benchmark::DoNotOptimize(frame.positions[st.rig.skin_mesh].data());
    if (++k == st.poses.size()) k = 0;
  }
  state.counters["frames/s"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  if (limit) state.counters["folded/frame"] = static_cast<double>(folded) / static_cast<double>(state.iterations());
}
void BM_Stage_FoldLimit(benchmark::State& state) { stage_fold(state, true); }
void BM_Stage_Copy(benchmark::State& state) { stage_fold(state, false); }

// The FAP-state part alone (apply + fill + FAP 1/2 expansion): what this
// layer adds to the rig's evaluation.
void BM_FapStateAndHighLevel(benchmark::State& state) {
  std::vector<fba::FapFrame> frames = load_frames(fba::bench::shared_dir() + "/conformance/fba/expected/angry_0.fap");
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
BENCHMARK(BM_AnimateSong_HeadmotionLong)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_AnimateSong_XfaceJoy_NoFoldLimit)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_AnimateSong_Angry0_NoFoldLimit)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_AnimateSong_Angry0_WithVisemeAndExpression_NoFoldLimit)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Stage_FapToPose)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Stage_Evaluate)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Stage_FoldLimit)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Stage_Copy)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
