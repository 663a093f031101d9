// Renderer benchmarks at 512x512 on the bundled Song face (samples/faces/song.glb):
//   BM_Render          render only (normals, projection, rasterization, shading), jaw open
//   BM_AnimateRender   animate (rig) + render, a changing expression
//   BM_EncodePng       PNG encoding of a rendered frame: fast (Z_RLE) and zlib levels 1, 6
//   BM_EndToEnd        animate + render + PNG encode + write, per thread; run with
//                      1 and 2 threads (items_per_second = total frames/s)
// Run: build-X/tests/bench/bench_render [--benchmark_filter=...]
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <thread>

#include "tests/bench/bench_scene.h"
#include "fba/mapping/animate.h"
#include "fba/mapping/build_rig.h"
#include "fba/rig/rig.h"
#include "player/io/face_io.h"
#include "player/render/png.h"
#include "player/render/renderer.h"

namespace {

using namespace fba;

using bench::Scene;
using bench::scene;

// A frame of a smooth animation: jaw, smile, eyes, head turn.
void pose(int i, FapValues* v) {
  v->clear();
  const double t = i * 0.08;
  v->set(3, 300 + 300 * std::sin(t));        // open_jaw
  v->set(12, 150 * std::sin(t * 0.7));       // raise_l_cornerlip
  v->set(13, 150 * std::sin(t * 0.7));       // raise_r_cornerlip
  v->set(23, 20000 * std::sin(t * 0.5));     // yaw_l_eyeball
  v->set(24, 20000 * std::sin(t * 0.5));
  v->set(49, 15000 * std::sin(t * 0.3));     // head_yaw
}

bool setup(benchmark::State& state) {
  if (!scene().ok) {
    state.SkipWithError(("no Song face: " + scene().error).c_str());
    return false;
  }
  return true;
}

player::RenderOptions options_512() {
  player::RenderOptions o;
  o.width = o.height = 512;
  return o;
}

void BM_Render(benchmark::State& state) {
  if (!setup(state)) return;
  const Scene& sc = scene();
  player::RenderOptions o = options_512();
  o.supersample = static_cast<int>(state.range(0));
  player::Renderer r;
  if (!r.init(sc.face, o)) return state.SkipWithError("renderer init failed");
  RigFrame frame = make_frame(sc.rig);
  FapValues v;
  pose(10, &v);
  animate(sc.rig, v, &frame);
  Image im;
  for (auto _ : state) {
    if (!r.render(frame.positions, &im).ok()) state.SkipWithError("render failed");
    benchmark::DoNotOptimize(im.rgba.data());
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_Render)->Arg(2)->Arg(1)->Unit(benchmark::kMillisecond);

void BM_AnimateRender(benchmark::State& state) {
  if (!setup(state)) return;
  const Scene& sc = scene();
  player::Renderer r;
  if (!r.init(sc.face, options_512())) return state.SkipWithError("renderer init failed");
  RigFrame frame = make_frame(sc.rig);
  FapValues v;
  Image im;
  int i = 0;
  for (auto _ : state) {
    pose(i++, &v);
    animate(sc.rig, v, &frame);
    if (!r.render(frame.positions, &im).ok()) state.SkipWithError("render failed");
    benchmark::DoNotOptimize(im.rgba.data());
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_AnimateRender)->Unit(benchmark::kMillisecond);

void BM_Animate(benchmark::State& state) {
  if (!setup(state)) return;
  const Scene& sc = scene();
  RigFrame frame = make_frame(sc.rig);
  FapValues v;
  int i = 0;
  for (auto _ : state) {
    pose(i++, &v);
    animate(sc.rig, v, &frame);
    benchmark::DoNotOptimize(frame.positions.data());
  }
}
BENCHMARK(BM_Animate)->Unit(benchmark::kMicrosecond);

void BM_EncodePng(benchmark::State& state) {
  if (!setup(state)) return;
  const Scene& sc = scene();
  player::Renderer r;
  if (!r.init(sc.face, options_512())) return state.SkipWithError("renderer init failed");
  RigFrame frame = make_frame(sc.rig);
  FapValues v;
  pose(10, &v);
  animate(sc.rig, v, &frame);
  Image im;
  if (!r.render(frame.positions, &im).ok()) state.SkipWithError("render failed");
  player::PngOptions po;
  po.fast = state.range(0) < 0;
  po.compression_level = po.fast ? 6 : static_cast<int>(state.range(0));
  std::vector<std::uint8_t> png;
  player::PngEncoder encoder;
  for (auto _ : state) {
    if (!encoder.encode(im, po, &png).ok()) state.SkipWithError("encode failed");
    benchmark::DoNotOptimize(png.data());
  }
  state.counters["bytes"] = static_cast<double>(png.size());
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_EncodePng)->Arg(-1)->Arg(1)->Arg(6)->Unit(benchmark::kMillisecond);  // -1: fast (Z_RLE)

void BM_EndToEnd(benchmark::State& state) {
  if (!setup(state)) return;
  const Scene& sc = scene();
  player::Renderer r;
  if (!r.init(sc.face, options_512())) return state.SkipWithError("renderer init failed");
  RigFrame frame = make_frame(sc.rig);
  FapValues v;
  Image im;
  player::PngEncoder png;
  const std::string path = (std::filesystem::temp_directory_path() /
                            ("fba_bench_render_" + std::to_string(state.thread_index()) + ".png"))
                               .string();
  int i = 0;
  for (auto _ : state) {
    pose(i++, &v);
    animate(sc.rig, v, &frame);
    if (!r.render(frame.positions, &im).ok()) state.SkipWithError("render failed");
    if (!png.write(path, im).ok()) state.SkipWithError("write failed");
  }
  std::remove(path.c_str());
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_EndToEnd)->Threads(1)->Threads(2)->UseRealTime()->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
