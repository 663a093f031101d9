// Benchmark: parse a large generated .fap (100 000 frames, all 68 FAPs) with
// FapTextReader, and time `wc -w` on the same file in the same run.
// Target (issue 2): the reader reaches at least a third of wc -w's speed.
//
//   build/tests/bench/bench_fap_text [--benchmark_min_time=2]
#include <benchmark/benchmark.h>

#include <sys/stat.h>

#include <cstdio>
#include <random>
#include <string>

#include "codec/fap_text.h"

namespace {

constexpr int kFrames = 100000;

const std::string& big_file() {
  static const std::string path = [] {
    const std::string p = "/tmp/fba_bench_100k.fap";
    struct stat st;
    if (stat(p.c_str(), &st) == 0 && st.st_size > 1000000) return p;
    std::mt19937 rng(20261213);  // fixed seed: the same file every run
    fba::codec::FapTextWriter w;
    if (!w.open(p, "bench", 25).ok()) std::abort();
    fba::FapFrame f;
    for (int i = 0; i < kFrames; ++i) {
      f.frame_number = i;
      f.mask.fill(true);
      f.viseme = {int(rng() % 15), int(rng() % 15), int(rng() % 64), 1};
      f.expression = {int(rng() % 7), int(rng() % 64), int(rng() % 7), int(rng() % 64), 0, 1};
      for (int n = 3; n <= fba::kNumFaps; ++n)
        f.value[n - 1] = static_cast<int>(rng() % 1201) - 600;
      if (!w.write(f).ok()) std::abort();
    }
    if (!w.finish().ok()) std::abort();
    return p;
  }();
  return path;
}

double file_mb() {
  struct stat st;
  stat(big_file().c_str(), &st);
  return st.st_size / 1e6;
}

void BM_FapTextReader(benchmark::State& state) {
  const std::string& p = big_file();
  long long values = 0;
  for (auto _ : state) {
    fba::codec::FapTextReader r;
    if (!r.open(p).ok()) state.SkipWithError("open failed");
    fba::FapFrame f;
    long long n = 0;
    while (r.next_frame(&f)) n += f.value[2];
    if (!r.status().ok()) state.SkipWithError(r.status().message.c_str());
    benchmark::DoNotOptimize(n);
    values += static_cast<long long>(kFrames) * (66 + 10);
  }
  state.counters["MB/s"] = benchmark::Counter(file_mb() * state.iterations(), benchmark::Counter::kIsRate);
  state.counters["frames/s"] =
      benchmark::Counter(double(kFrames) * state.iterations(), benchmark::Counter::kIsRate);
  state.counters["values/s"] = benchmark::Counter(double(values), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_FapTextReader)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_WcW(benchmark::State& state) {
  const std::string cmd = "wc -w < " + big_file();
  for (auto _ : state) {
    FILE* p = popen(cmd.c_str(), "r");
    char buf[64];
    while (fgets(buf, sizeof buf, p)) {
    }
    pclose(p);
  }
  state.counters["MB/s"] = benchmark::Counter(file_mb() * state.iterations(), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_WcW)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
