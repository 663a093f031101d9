// FbaDecoder: streaming decoder of binary MPEG-4 FBA object streams (.fba),
// predictive (arithmetic-coded) mode, face (FAP) and body (BAP) parts.
//
// Based on: shared/spec/mpeg4-fba.md §5 and Appendix A (the visage|SDK
// decoder's syntax, checked on real streams).
//
// Use:
//   FbaDecoder d;  Status s = d.open_file("x.fba");
//   FbaFrame f;    while (d.next_frame(&f)) { ... }   if (!d.status()) -> error
// One plane per call; memory does not depend on the stream's length and no
// allocation happens per frame once the models have reached their size.
// Values are exactly what the bitstream reconstructs (no left/right
// interpolation). frame_rate() is the last signalled rate (30 before any).
//
// Errors (status(), message "NAME: bit N: what"): kIoError (cannot read),
// kSyntax (not an FBA stream, bad start code, bad mask type, trailing data
// after the end code), kCorrupt (marker bit 0, stuffing error, P plane before
// an intra plane, a value that runs away), kTruncated (the stream ends inside
// a plane, or without the end code 0x000001B1), kUnsupported (coding_type 1,
// DCT segment coding), kOutOfRange (a BAP without any range). Frames decoded
// before an error stay valid; after an error next_frame() returns false.
#pragma once

#include <array>
#include <cstdint>
#include <string>

#include "codec/arith_decoder.h"
#include "codec/arith_model.h"
#include "codec/bit_reader.h"
#include "codec/fba_ranges.h"
#include "codec/fba_syntax.h"
#include "fba/standard/status.h"

namespace fba::codec {

class FbaDecoder {
 public:
  FbaDecoder();

  // Opens a file and reads the fba_object start code.
  Status open_file(const std::string& path);
  // Reads from memory that outlives the decoder; `name` appears in messages.
  Status open_memory(const std::uint8_t* data, size_t size, const std::string& name);

  // Decodes the next plane. false at the end code (status() ok) or on error.
  bool next_frame(FbaFrame* out);

  const Status& status() const { return status_; }
  // Syntax of the last plane decoded (header, intra parameters).
  const FbaPlaneSyntax& plane() const { return plane_; }
  std::uint32_t object_start_code() const { return object_start_code_; }
  double frame_rate() const { return frame_rate_; }
  bool rate_signalled() const { return rate_signalled_; }
  std::int64_t frames_decoded() const { return frames_; }
  // Bit offset of the reader (for tools and tests).
  std::uint64_t bit_position() const { return in_.position(); }

 private:
  Status start(const std::string& name);
  bool fail(Errc code, std::uint64_t bit, const std::string& what);
  bool check_read(const char* element, std::uint64_t start_bit);
  bool marker_bit(const char* where);
  std::uint32_t nextbits_bytealigned();
  void next_start_code();

  bool fba_object_plane(FbaFrame* out);
  bool fba_object_plane_header();
  bool decode_frame_rate_and_time();
  bool decode_skip_frames();
  bool fap_intra_params();
  bool fap_new_minmax();
  bool decode_viseme(bool intra);
  bool decode_expression(bool intra);
  bool decode_fap_values(bool intra);
  bool bap_intra_params();
  bool bap_new_minmax();
  bool decode_bap_values(bool intra);
  bool end_segment(const char* what);
  int decode_symbol(ArithModel* model, bool adapt);

  std::string name_;
  BitReader in_;
  ArithDecoder ar_;
  Status status_;
  bool done_ = false;
  std::uint32_t object_start_code_ = 0;

  FbaPlaneSyntax plane_;
  FapIntraSyntax fap_intra_;  // from the last intra face part
  BapIntraSyntax bap_intra_;  // from the last intra body part
  bool have_fap_intra_ = false;
  bool have_bap_intra_ = false;

  FbaRangeState ranges_;
  std::array<ArithModel, kNumFaps> fap_p_model_;
  std::array<ArithModel, 7> ve_p_model_;
  std::array<ArithModel, kNumBaps> bap_p_model_;

  FapFrame fap_;  // current reconstructed values (predictor)
  BapFrame bap_;
  std::int64_t frame_number_ = -1;
  std::int64_t frames_ = 0;
  double frame_rate_ = kDefaultFrameRate;
  bool rate_signalled_ = false;
  double time_base_ms_ = 0;  // time of the previous plane
};

}  // namespace fba::codec
