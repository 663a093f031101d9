// glTF export: size report and timings on the bundled Song face.
//
// Size report (printed first): a 250-frame stream exported skinned (rig fields
// as morph targets + skin + animation) against the baked alternative (one
// morph target of every frame's positions, no skin); the skinned file should
// be at least 10x smaller. The stream: frames 0..249 of
// ../shared/conformance/fba/expected/headmotion_long.fap (a real decode, 2253
// frames; head motion plus face), else the bundled samples/streams/*.fap
// played one after the other until 250 frames.
//   BM_SampleKeys     250 frames -> poses (fap_to_pose), per frame
//   BM_ExportSkinned  export_gltf in memory, 250 keys
//   BM_ExportBaked    export_gltf --baked in memory, 250 keys
// Run: build-X/tests/bench/bench_gltf_export [--benchmark_filter=...]
// (FBA_BENCH_FACE=face.glb uses another face.)
#include <benchmark/benchmark.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "fba/mapping/fap_mapping.h"
#include "fba/mapping/build_rig.h"
#include "fba/rig/rig.h"
#include "player/io/face_io.h"
#include "player/gltf/gltf_export.h"
#include "player/playback/playback.h"

namespace {

using namespace fba;
namespace fs = std::filesystem;

constexpr int kFrames = 250;

struct Setup {
  Face face;
  Rig rig;
  std::vector<FapValues> values;  // kFrames
  double rate = 25.0;
  std::string stream;
  std::string error;
};

bool read_frames(const std::string& path, std::vector<FapValues>* out, double* rate) {
  player::Playback p;
  if (!p.open(path).ok()) return false;
  *rate = p.frame_rate();
  FapValues v;
  std::int64_t frame = 0;
  while (out->size() < static_cast<size_t>(kFrames) && p.next(&v, &frame)) out->push_back(v);
  return p.status().ok();
}

const Setup& setup() {
  static const std::unique_ptr<Setup> s = [] {
    auto su = std::make_unique<Setup>();
    const char* env = std::getenv("FBA_BENCH_FACE");  // another face file, e.g. one being developed
    const std::string face = env ? env : std::string(FBA_SOURCE_DIR) + "/samples/faces/song.glb";
    Status st = player::load_face(face, player::FaceLoadOptions{}, &su->face);
    if (st) st = build_rig(su->face, RigOptions{}, &su->rig);
    if (!st) {
      su->error = face + ": " + st.message;
      return su;
    }
    const fs::path real = fs::path(FBA_SHARED_DIR) / "conformance/fba/expected/headmotion_long.fap";
    if (fs::exists(real) && read_frames(real.string(), &su->values, &su->rate)) {
      su->stream = real.string() + " frames 0..249";
    } else {
      su->values.clear();
      su->stream = "samples/streams/*.fap concatenated";
      while (su->values.size() < static_cast<size_t>(kFrames)) {
        const size_t before = su->values.size();
        for (const auto& e : fs::directory_iterator(fs::path(FBA_SOURCE_DIR) / "samples/streams"))
          if (e.path().extension() == ".fap" && su->values.size() < static_cast<size_t>(kFrames))
            read_frames(e.path().string(), &su->values, &su->rate);
        if (su->values.size() == before) break;
      }
    }
    if (su->values.size() < static_cast<size_t>(kFrames)) su->error = "no 250-frame stream found";
    return su;
  }();
  return *s;
}

player::ExportAnimation animation() {
  const Setup& s = setup();
  player::ExportAnimation a;
  a.name = "bench";
  player::KeySampler sampler(s.rig, s.rate, s.rate, &a);
  for (const FapValues& v : s.values) sampler.push(v);
  return a;
}

void size_report() {
  const Setup& s = setup();
  if (!s.error.empty()) {
    std::printf("size report skipped: %s\n", s.error.c_str());
    return;
  }
  const player::ExportAnimation a = animation();
  std::vector<std::uint8_t> skinned, baked, rig_only;
  player::ExportOptions baked_opt;
  baked_opt.baked = true;
  if (!player::export_gltf(s.face, s.rig, &a, player::ExportOptions{}, &skinned).ok() ||
      !player::export_gltf(s.face, s.rig, &a, baked_opt, &baked).ok() ||
      !player::export_gltf(s.face, s.rig, nullptr, player::ExportOptions{}, &rig_only).ok()) {
    std::printf("size report: export failed\n");
    return;
  }
  size_t vertices = 0, texels = 0;
  for (const Mesh& m : s.face.meshes) vertices += m.positions.size();
  for (const Image& t : s.face.textures) texels += static_cast<size_t>(t.width) * static_cast<size_t>(t.height);
  std::printf("glTF size report: Song (%zu meshes, %zu vertices, %zu textures / %zu texels, %zu rig fields), %zu keys "
              "at %g fps\n  stream: %s\n",
              s.face.meshes.size(), vertices, s.face.textures.size(), texels, s.rig.fields.size(), a.poses.size(),
              a.frame_rate, s.stream.c_str());
  std::printf("  rig only (no animation): %10zu bytes\n", rig_only.size());
  std::printf("  skinned + animation:     %10zu bytes (animation %zu bytes)\n", skinned.size(),
              skinned.size() - rig_only.size());
  std::printf("  baked:                   %10zu bytes\n", baked.size());
  std::printf("  baked / skinned = %.1fx (target >= 10x)\n", double(baked.size()) / double(skinned.size()));
}

void BM_SampleKeys(benchmark::State& state) {
  if (!setup().error.empty()) return state.SkipWithError(setup().error.c_str());
  for (auto _ : state) {
    player::ExportAnimation a = animation();
    benchmark::DoNotOptimize(a.poses.data());
  }
  state.SetItemsProcessed(state.iterations() * kFrames);
}
BENCHMARK(BM_SampleKeys)->Unit(benchmark::kMillisecond);

void export_bench(benchmark::State& state, bool baked) {
  if (!setup().error.empty()) return state.SkipWithError(setup().error.c_str());
  const player::ExportAnimation a = animation();
  player::ExportOptions opt;
  opt.baked = baked;
  std::vector<std::uint8_t> bytes;
  for (auto _ : state) {
    if (!player::export_gltf(setup().face, setup().rig, &a, opt, &bytes).ok()) return state.SkipWithError("export failed");
    benchmark::DoNotOptimize(bytes.data());
  }
  state.counters["bytes"] = static_cast<double>(bytes.size());
  state.SetBytesProcessed(state.iterations() * static_cast<int64_t>(bytes.size()));
}
void BM_ExportSkinned(benchmark::State& state) { export_bench(state, false); }
void BM_ExportBaked(benchmark::State& state) { export_bench(state, true); }
BENCHMARK(BM_ExportSkinned)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ExportBaked)->Unit(benchmark::kMillisecond);

}  // namespace

int main(int argc, char** argv) {
  size_report();
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
