// Rig benchmarks: build time on Song, evaluation per frame with every field and
// joint active, on Song, on a 50 000-vertex Song (subdivided, then decimated
// to 50 000 skin vertices) and on a 188k-vertex Song (3 subdivisions).
// Reports frames/s and ns per influenced vertex (field entries + skinned vertices).
// Run: build-rig/tests/bench/bench_rig   (Song from samples/faces/song.glb, else ../shared)
#include <cstdio>
#include <filesystem>

#include <benchmark/benchmark.h>

#include "fba/mapping/animate.h"
#include "tests/support/face_variants.h"
#include "fba/mapping/build_rig.h"
#include "fba/rig/rig.h"
#include "player/io/face_io.h"

namespace fba {
namespace {

bool load_song(Face* face) {
  const std::filesystem::path sample = std::filesystem::path(FBA_SOURCE_DIR) / "samples/faces/song.glb";
  if (std::filesystem::exists(sample)) return player::load_face(sample.string(), {}, face).ok();
  const std::filesystem::path dir = std::filesystem::path(FBA_SHARED_DIR) / "data/faces/song";
  player::FaceLoadOptions o;
  o.fdp_path = (dir / "song.fdp").string();
  return player::load_face((dir / "song.WRL").string(), o, face).ok();
}

const Face* song() {
  static Face face;
  static bool ok = load_song(&face);
  return ok ? &face : nullptr;
}

// Song subdivided (1-to-4) `levels` times: 2942 -> 11.7k -> 47k -> 188k skin vertices.
Face subdivided_song(int levels) {
  Face cur = *song();
  for (int i = 0; i < levels; ++i) {
    Face next;
    if (!subdivide_skin(cur, &next).ok()) break;
    cur = std::move(next);
  }
  return cur;
}

// The 50 000-vertex Song: subdivided past 50 000 (188k), then
// decimated back to 50 000 skin vertices (FPs carried by both).
const Face* song_50k() {
  static Face face;
  static bool done = false;
  if (!done) {
    done = true;
    if (!decimate_skin(subdivided_song(3), 50000, &face).ok()) face = subdivided_song(2);
  }
  return &face;
}
const Face* song_188k() {
  static Face face;
  static bool done = false;
  if (!done) {
    done = true;
    face = subdivided_song(3);
  }
  return &face;
}

// Every field at a moderate weight, every joint turned a little.
Pose busy_pose(const Rig& rig) {
  Pose pose = make_pose(rig);
  for (size_t i = 0; i < pose.weights.size(); ++i) pose.weights[i] = 0.01f;
  for (auto& j : pose.joints) {
    j.rotation = glm::angleAxis(0.05f, glm::normalize(glm::vec3(1, 1, 0)));
    j.translation = glm::vec3(0.01f);
  }
  return pose;
}

size_t influenced(const Rig& rig) {
  size_t n = 0;
  for (const auto& f : rig.fields)
    for (const auto& p : f.parts) n += p.vertices.size();
  for (const auto& m : rig.neutral) n += m.size();  // every vertex is skinned
  return n;
}

void run_evaluate(benchmark::State& state, const Face* face) {
  if (!face) {
    state.SkipWithError("Song face not found");
    return;
  }
  Rig rig;
  if (!build_rig(*face, RigOptions{}, &rig).ok()) {
    state.SkipWithError("build_rig failed");
    return;
  }
  const Pose pose = busy_pose(rig);
  MeshPositions out = make_positions(rig);
  for (auto _ : state) {
    evaluate(rig, pose, &out);
    benchmark::DoNotOptimize(out[rig.skin_mesh].data());
  }
  const double per_frame = static_cast<double>(influenced(rig));
  state.counters["frames/s"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["ns/influenced"] = benchmark::Counter(static_cast<double>(state.iterations()) * per_frame,
                                                       benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.counters["influenced"] = per_frame;
  state.counters["skin_vertices"] = static_cast<double>(rig.neutral[rig.skin_mesh].size());
  state.counters["fields"] = static_cast<double>(rig.fields.size());
}

void BM_EvaluateSong(benchmark::State& state) { run_evaluate(state, song()); }
void BM_EvaluateSong50k(benchmark::State& state) { run_evaluate(state, song() ? song_50k() : nullptr); }
void BM_EvaluateSong188k(benchmark::State& state) { run_evaluate(state, song() ? song_188k() : nullptr); }

void animate_song(benchmark::State& state, bool limit_folds) {
  const Face* face = song();
  if (!face) {
    state.SkipWithError("Song face not found");
    return;
  }
  Rig rig;
  if (!build_rig(*face, RigOptions{}, &rig).ok()) {
    state.SkipWithError("build_rig failed");
    return;
  }
  FapValues values;
  for (int n = 3; n <= kNumFaps; ++n) values.set(n, 0.1 * fap_info(n).i_max);
  RigFrame frame = make_frame(rig);
  frame.limit_folds = limit_folds;
  for (auto _ : state) {
    animate(rig, values, &frame);
    benchmark::DoNotOptimize(frame.positions[rig.skin_mesh].data());
  }
  state.counters["frames/s"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

// Every FAP 3..68 at a tenth of its default I range, with and without the fold limiter.
void BM_AnimateSong(benchmark::State& state) { animate_song(state, true); }
void BM_AnimateSong_NoFoldLimit(benchmark::State& state) { animate_song(state, false); }

void BM_BuildRigSong(benchmark::State& state) {
  const Face* face = song();
  if (!face) {
    state.SkipWithError("Song face not found");
    return;
  }
  for (auto _ : state) {
    Rig rig;
    benchmark::DoNotOptimize(build_rig(*face, RigOptions{}, &rig).ok());
  }
}

BENCHMARK(BM_EvaluateSong)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_EvaluateSong50k)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_EvaluateSong188k)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_AnimateSong)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_AnimateSong_NoFoldLimit)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_BuildRigSong)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace fba

BENCHMARK_MAIN();
