// Writes a long synthetic .fap: every FAP (visemes and expressions included)
// moving smoothly, for memory and speed measurements of long streams
// (issue 9: one hour = 90 000 frames at 25 fps).
//
//   make_long_stream OUT.fap FRAMES [FPS]
//
// Low-level FAP n follows a sum of two sines with FAP-specific periods
// (2..11 s) at a quarter of its default I range (I max x QP), so every frame
// differs and the face stays plausible. Deterministic: no random numbers.
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "codec/fap_text.h"
#include "fba/standard/fap_table.h"

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: make_long_stream OUT.fap FRAMES [FPS]\n");
    return 2;
  }
  const long long frames = std::atoll(argv[2]);
  const double fps = argc > 3 ? std::atof(argv[3]) : 25.0;
  if (frames <= 0 || !(fps > 0)) {
    std::fprintf(stderr, "error: FRAMES and FPS must be positive\n");
    return 2;
  }
  fba::codec::FapTextWriter w;
  if (fba::Status s = w.open(argv[1], "long_stream", fps); !s.ok()) {
    std::fprintf(stderr, "error: %s\n", s.message.c_str());
    return 1;
  }
  constexpr double kPi = 3.14159265358979323846;
  fba::FapFrame f;
  f.mask.fill(true);
  for (long long i = 0; i < frames; ++i) {
    const double t = i / fps;
    f.frame_number = i;
    f.viseme = {static_cast<int>(i / 5 % 15), static_cast<int>((i / 5 + 1) % 15), static_cast<int>(i % 5 * 63 / 4), 1};
    f.expression = {static_cast<int>(i / 50 % 7), static_cast<int>(31.5 + 31.5 * std::sin(2 * kPi * t / 4)),
                    static_cast<int>((i / 50 + 3) % 7), static_cast<int>(31.5 + 31.5 * std::cos(2 * kPi * t / 6)), 0, 1};
    for (int n = 3; n <= fba::kNumFaps; ++n) {
      const fba::FapInfo& info = fba::fap_info(n);
      const double amp = 0.25 * info.i_max * info.qp;
      const double p1 = 2.0 + (n % 7), p2 = 3.0 + (n % 9);
      double v = amp * 0.5 * (std::sin(2 * kPi * t / p1) + std::sin(2 * kPi * t / p2 + n));
      if (info.unidirectional) v = std::fabs(v);
      // Quantise to the FAP's step so a fap_quant 1 encoding is lossless.
      f.value[n - 1] = static_cast<int>(std::lround(v / info.qp)) * info.qp;
    }
    if (fba::Status s = w.write(f); !s.ok()) {
      std::fprintf(stderr, "error: %s\n", s.message.c_str());
      return 1;
    }
  }
  if (fba::Status s = w.finish(); !s.ok()) {
    std::fprintf(stderr, "error: %s\n", s.message.c_str());
    return 1;
  }
  return 0;
}
