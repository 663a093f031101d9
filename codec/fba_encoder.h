// FBA encoder: FAP/BAP frames -> binary MPEG-4 FBA object stream (.fba),
// predictive (arithmetic-coded) mode.
//
// Based on: shared/spec/mpeg4-fba.md §5.3-5.7 and Appendix A (the syntax the
// decoder reads), §5.6 (the reference encoder's closed-loop quantiser
// quant(x, q) = sign(x) * (|x| <= q/2 ? 0 : (|x| + q/2) / q)).
//
// Two levels:
//  * FbaPlaneWriter writes planes whose syntax (header, quantisers, masks,
//    range codes, flags) is given; values are quantised closed-loop against
//    what a decoder reconstructs. `encode --like` uses it with the syntax read
//    from another stream.
//  * encode_fba() chooses the syntax itself in two passes over the frames:
//    pass 1 plans intra planes (the first, every `intra_every` planes, and
//    wherever the masks or the face/body layout change, or a difference does
//    not fit any P range) and the tightest I/P ranges per group of planes;
//    pass 2 writes. All four new-min/max flags are sent in every intra plane.
//
// Frame numbers that skip become skip_frames; the first frame's number is its
// skip count. Errors (Status, "frame N: ..."): kInvalidArgument (bad option,
// frame numbers that repeat or go back, a mask that disagrees with the plane
// syntax), kOutOfRange (a value no range of this quantiser can carry, e.g.
// |v| > 1860 at fap_quant 0 in an intra plane), and the frame source's errors.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "codec/arith_encoder.h"
#include "codec/arith_model.h"
#include "codec/bit_writer.h"
#include "codec/fba_ranges.h"
#include "codec/fba_syntax.h"
#include "fba/standard/status.h"

namespace fba::codec {

// quant(x, q) of the reference encoder; q == 0 means no quantisation.
std::int64_t fba_quantize(std::int64_t x, std::int64_t q);

// Frame-rate fields (frame_rate, seconds, frequency_offset) closest to `fps`.
// Errors: kOutOfRange outside (0, 255.94].
Status frame_rate_fields(double fps, FbaObjectPlaneHeader* header);

class FbaPlaneWriter {
 public:
  explicit FbaPlaneWriter(BitWriter* out) : out_(out) {}

  // fba_object_start_code (0x1BA, or the legacy 0x101).
  void begin(std::uint32_t object_start_code = kFbaObjectStartCode);
  // Writes one plane: `syntax` decides every field; `frame` gives the values
  // (frame.has_fap/has_bap must match the plane's fba_object_mask and the
  // masks the plane's intra syntax, or the last intra plane's, sets).
  Status write_plane(const FbaPlaneSyntax& syntax, const StreamFrame& frame);
  // next_start_code() stuffing and the end code 0x1B1.
  void end();

  // What a decoder reconstructs after the last plane.
  const FapFrame& reconstructed_fap() const { return fap_; }
  const BapFrame& reconstructed_bap() const { return bap_; }

 private:
  Status write_header(const FbaObjectPlaneHeader& h);
  void write_fap_intra(const FapIntraSyntax& f);
  void write_bap_intra(const BapIntraSyntax& b);
  Status write_fap_values(bool intra, const FapFrame& in, std::int64_t frame);
  Status write_bap_values(bool intra, const BapFrame& in, std::int64_t frame);
  Status code_value(bool intra, std::int64_t x, std::int64_t step, const ParamRange& r, ArithModel* p_model,
                    std::int32_t* rec, const char* what, int number, std::int64_t frame);

  BitWriter* out_;
  ArithEncoder ar_;
  FbaRangeState ranges_;
  FapIntraSyntax fap_intra_;
  BapIntraSyntax bap_intra_;
  bool have_fap_intra_ = false, have_bap_intra_ = false;
  std::array<ArithModel, kNumFaps> fap_p_model_;
  std::array<ArithModel, kNumVe> ve_p_model_;
  std::array<ArithModel, kNumBaps> bap_p_model_;
  FapFrame fap_;
  BapFrame bap_;
};

struct FbaEncoderOptions {
  int fap_quant = 1;             // 0..31 (0: lossless)
  int bap_quant = 1;             // 0..31 (index of the prediction scale; 0: lossless)
  std::int64_t intra_every = 0;  // an intra plane at least every N planes; 0: only when needed
  double frame_rate = 25.0;      // signalled in every intra plane
};

struct FbaEncodeStats {
  std::int64_t planes = 0;
  std::int64_t intra_planes = 0;
  std::int64_t bytes = 0;
};

// Calls `visit` on every frame in order, stops at the first error `visit`
// returns, and returns that error or the frame source's own status. It must
// produce the same frames each time it is called (the encoder calls it twice).
using FrameVisitor = std::function<Status(const StreamFrame&)>;
using FrameReplay = std::function<Status(const FrameVisitor&)>;
// Receives the stream's bytes in order.
using ByteSink = std::function<void(const std::uint8_t*, size_t)>;

Status encode_fba(const FrameReplay& frames, const FbaEncoderOptions& options, const ByteSink& sink,
                  FbaEncodeStats* stats = nullptr);

// Re-encodes `frames` with every plane's syntax taken from the stream at
// `like_path` (same planes in the same order): a stream from another encoder
// decoded and re-encoded this way comes back byte for byte when that encoder
// codes as the syntax prescribes. Errors: the original's decoding errors,
// kInvalidArgument when the frame counts or masks differ.
Status encode_fba_like(const FrameReplay& frames, const std::string& like_path, const ByteSink& sink,
                       FbaEncodeStats* stats = nullptr);

}  // namespace fba::codec
