// FBA bitstream benchmarks: decode the real headmotion_long.fba (2253 frames,
// all 68 FAPs) and a generated 100 000-frame stream with all 68 FAPs; encode
// it. Counters: frames/s, FAP values/s, heap allocations per frame (counted by
// replacing operator new in this program).
#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <new>
#include <random>
#include <vector>

#include <benchmark/benchmark.h>

#include "codec/fba_decoder.h"
#include "codec/fba_encoder.h"

namespace {
std::atomic<long long> g_allocations{0};
}

// Our operator new uses malloc, so free() is the matching release.
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
void* operator new(std::size_t n) {
  ++g_allocations;
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

namespace {

using namespace fba;
using namespace fba::codec;

// All 68 FAPs (viseme, expression, 66 low-level as a smooth random walk).
const std::vector<std::uint8_t>& long_stream() {
  static const std::vector<std::uint8_t> bytes = [] {
    std::vector<std::uint8_t> out;
    std::mt19937 rng(12345);
    StreamFrame f;
    f.has_fap = true;
    for (int n = 1; n <= kNumFaps; ++n) f.fap.mask[n - 1] = true;
    FbaEncoderOptions o;
    o.intra_every = 250;  // an intra plane every 10 s at 25 fps
    Status s = encode_fba(
        [&](const FrameVisitor& visit) -> Status {
          rng.seed(12345);
          f.fap.value.fill(0);
          for (int k = 0; k < 100000; ++k) {
            f.frame_number = f.fap.frame_number = k;
            f.fap.viseme = Viseme{int(rng() % 15), int(rng() % 15), int(rng() % 64), 0};
            f.fap.expression = Expression{int(rng() % 7), int(rng() % 64), int(rng() % 7), int(rng() % 64), 0, 0};
            for (int n = 3; n <= kNumFaps; ++n) {
              const int qp = fap_info(n).qp;
              const int lim = 500 * qp;
              int x = f.fap.value[n - 1] + (int(rng() % 9) - 4) * qp;
              f.fap.value[n - 1] = std::max(-lim, std::min(lim, x));
            }
            if (Status e = visit(f); !e) return e;
          }
          return Status::success();
        },
        o, [&](const std::uint8_t* p, size_t n) { out.insert(out.end(), p, p + n); });
    if (!s) {
      std::fprintf(stderr, "encode failed: %s\n", s.message.c_str());
      std::exit(1);
    }
    return out;
  }();
  return bytes;
}

void run_decode(benchmark::State& state, const std::vector<std::uint8_t>& bytes) {
  long long frames = 0, values = 0, allocs = 0, steady_frames = 0;
  for (auto _ : state) {
    FbaDecoder d;
    if (!d.open_memory(bytes.data(), bytes.size(), "bench").ok()) {
      state.SkipWithError("open failed");
      return;
    }
    StreamFrame f;
    long long n = 0;
    long long before = 0;
    while (d.next_frame(&f)) {
      if (n == 300) before = g_allocations.load();  // after the first intra planes sized the models
      ++n;
      for (int i = 0; i < kNumFaps; ++i) values += f.fap.mask[i];
      benchmark::DoNotOptimize(f.fap.value[2]);
    }
    if (n > 300) {
      allocs += g_allocations.load() - before;
      steady_frames += n - 300;
    }
    if (!d.status().ok()) {
      state.SkipWithError(d.status().message.c_str());
      return;
    }
    frames += n;
  }
  state.counters["frames/s"] = benchmark::Counter(static_cast<double>(frames), benchmark::Counter::kIsRate);
  state.counters["FAP values/s"] = benchmark::Counter(static_cast<double>(values), benchmark::Counter::kIsRate);
  state.counters["allocs/frame"] = steady_frames ? static_cast<double>(allocs) / steady_frames : 0;
  state.counters["bytes"] = static_cast<double>(bytes.size());
}

void BM_DecodeHeadmotionLong(benchmark::State& state) {
  const auto path = std::filesystem::path(FBA_SHARED_DIR) / "conformance/fba/streams/headmotion_long.fba";
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    state.SkipWithError("../shared/conformance/fba/streams/headmotion_long.fba not found");
    return;
  }
  const std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(in)), {});
  run_decode(state, bytes);
}
BENCHMARK(BM_DecodeHeadmotionLong)->Unit(benchmark::kMillisecond);

void BM_Decode100kFrames68Faps(benchmark::State& state) { run_decode(state, long_stream()); }
BENCHMARK(BM_Decode100kFrames68Faps)->Unit(benchmark::kMillisecond);

void BM_Encode100kFrames68Faps(benchmark::State& state) {
  // Encode the decoded frames again (two passes over an in-memory list).
  std::vector<StreamFrame> frames;
  {
    FbaDecoder d;
    const auto& b = long_stream();
    if (!d.open_memory(b.data(), b.size(), "bench").ok()) state.SkipWithError("open_memory failed");
    StreamFrame f;
    while (d.next_frame(&f)) frames.push_back(f);
  }
  long long n = 0;
  for (auto _ : state) {
    size_t bytes = 0;
    FbaEncoderOptions o;
    o.intra_every = 250;
    Status s = encode_fba(
        [&](const FrameVisitor& visit) -> Status {
          for (const auto& f : frames)
            if (Status e = visit(f); !e) return e;
          return Status::success();
        },
        o, [&](const std::uint8_t*, size_t k) { bytes += k; });
    if (!s) {
      state.SkipWithError(s.message.c_str());
      return;
    }
    benchmark::DoNotOptimize(bytes);
    n += static_cast<long long>(frames.size());
  }
  state.counters["frames/s"] = benchmark::Counter(static_cast<double>(n), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_Encode100kFrames68Faps)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
