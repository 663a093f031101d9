// libFuzzer harness: the binary FBA decoder on arbitrary bytes. It must never
// crash, hang or read out of bounds; errors are fine. When a stream decodes,
// its frames are re-encoded losslessly and must decode to the same frames.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <vector>

#include "codec/fba_decoder.h"
#include "codec/fba_encoder.h"

// Round trips are cut at this many frames: inputs are short (-max_len in
// tests/fuzz/fuzz_fba_decoder.max_len) and speed matters more than length.
constexpr std::size_t kMaxFrames = 200;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace fba::codec;
  std::vector<StreamFrame> frames;
  {
    FbaDecoder d;
    if (!d.open_memory(data, size, "fuzz.fba").ok()) return 0;
    StreamFrame f;
    while (d.next_frame(&f) && frames.size() < kMaxFrames) frames.push_back(f);
    if (!d.status().ok() || frames.empty() || frames.size() >= kMaxFrames) return 0;
  }
  std::vector<std::uint8_t> bytes;
  FbaEncoderOptions o;
  o.fap_quant = 0;
  o.bap_quant = 0;
  const fba::Status s = encode_fba(
      [&](const FrameVisitor& visit) -> fba::Status {
        for (const auto& f : frames)
          if (fba::Status e = visit(f); !e) return e;
        return fba::Status::success();
      },
      o, [&](const std::uint8_t* p, size_t n) { bytes.insert(bytes.end(), p, p + n); });
  if (!s.ok()) return 0;  // e.g. a value beyond what fap_quant 0 can carry
  FbaDecoder d;
  if (!d.open_memory(bytes.data(), bytes.size(), "re.fba").ok()) std::abort();
  StreamFrame g;
  size_t k = 0;
  while (d.next_frame(&g)) {
    if (k >= frames.size() || g.has_fap != frames[k].has_fap || g.has_bap != frames[k].has_bap) std::abort();
    if (g.has_fap && g.fap != frames[k].fap) std::abort();
    if (g.has_bap && g.bap != frames[k].bap) std::abort();
    ++k;
  }
  if (!d.status().ok() || k != frames.size()) std::abort();
  return 0;
}
