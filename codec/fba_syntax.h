// Plain structs mirroring the syntax elements of the binary FBA object stream
// (ISO/IEC 14496-2 fba_object(), predictive/arithmetic mode). Field names are
// the standard's syntax element names.
//
// Based on: shared/spec/mpeg4-fba.md §5.1 (start codes), §5.3
// (fba_object_plane_header), §5.4-5.6 (face part), Appendix A (body part).
//
// The decoder fills these for every plane it reads (FbaDecoder::plane()); the
// encoder writes exactly what they say, which is how `encode --like`
// reproduces another encoder's choices.
#pragma once

#include <array>
#include <cstdint>

#include "fba/standard/bap_table.h"
#include "fba/standard/fap_frame.h"
#include "fba/standard/fap_table.h"

namespace fba::codec {

constexpr std::uint32_t kFbaObjectStartCode = 0x000001BA;
constexpr std::uint32_t kFbaObjectStartCodeOld = 0x00000101;       // legacy, accepted
constexpr std::uint32_t kFbaObjectPlaneStartCode = 0x000001BB;
constexpr std::uint32_t kFbaObjectPlaneStartCodeOld = 0x00000103;  // legacy (headmotion_long.fba)
constexpr std::uint32_t kFbaObjectEndCode = 0x000001B1;            // visual_object_sequence_end_code

constexpr int kFapParamSetMask = 1;  // fba_object_mask bit: face part present
constexpr int kBapParamSetMask = 2;  // fba_object_mask bit: body part present
constexpr int kRangeDelta = 60;      // new min/max are sent in steps of 60 quantized units
constexpr double kDefaultFrameRate = 30.0;  // when no plane has signalled a rate (visage DEF_FRAME_RATE)

// fap_mask_type / bap_mask_type values.
enum MaskType : std::uint8_t {
  kMaskNone = 0,         // no parameter of the group
  kMaskExplicit = 1,     // group mask follows
  kMaskInterpolate = 2,  // group mask follows; unmasked FAPs may be interpolated (FAP only)
  kMaskAll = 3,          // every parameter of the group
};

// fba_object_plane_header().
struct FbaObjectPlaneHeader {
  std::uint32_t plane_start_code = 0;  // 0: none sent; else 0x1BB or the legacy 0x103
  bool is_intra = true;
  int fba_object_mask = 1;  // bit 0 face, bit 1 body
  // Intra planes only:
  bool is_frame_rate = false;
  int frame_rate = 25;           // 8 bits
  int seconds = 0;               // 4 bits: fractional part in 1/16 (spec §5.3)
  bool frequency_offset = false;  // rate * 1000/1001
  bool is_time_code = false;
  int time_code_hours = 0;    // 5 bits
  int time_code_minutes = 0;  // 6 bits
  int time_code_seconds = 0;  // 6 bits
  // Every plane:
  bool skip_frames = false;
  std::int64_t number_of_frames_to_skip = 0;  // coded as 4-bit pieces, 15 = "more follows"

  // Frames per second signalled by the frame-rate fields.
  double rate() const {
    double r = frame_rate + seconds / 16.0;
    return frequency_offset ? r * 1000.0 / 1001.0 : r;
  }
};

// The four new-min/max flags and the 5-bit codes (range = code * 60 / quant
// scale) for every parameter; codes are only meaningful for masked parameters
// of a plane whose flag is set.
template <int N>
struct NewMinMax {
  bool is_i_new_max = false;
  bool is_i_new_min = false;
  bool is_p_new_max = false;
  bool is_p_new_min = false;
  std::array<std::uint8_t, N> i_new_max{};  // index = parameter number - 1
  std::array<std::uint8_t, N> i_new_min{};
  std::array<std::uint8_t, N> p_new_max{};
  std::array<std::uint8_t, N> p_new_min{};
};

// Face part of an intra plane (fba_object_plane_data(), mask & 1).
struct FapIntraSyntax {
  int fap_quant = 1;  // 0..31; 0: no quantisation
  std::array<std::uint8_t, kNumFapGroups> fap_mask_type{};  // MaskType per group 1..10
  std::array<bool, kNumFaps> fap_mask{};                    // expanded: FAP n at n-1
  bool fba_suggested_gender = false;
  int coding_type = 0;  // 0 predictive; 1 DCT segments (unsupported)
  NewMinMax<kNumFaps> minmax;
};

// Body part of an intra plane (mask & 2).
struct BapIntraSyntax {
  int bap_quant = 1;  // 0..31, index into the prediction-scale table
  std::array<std::uint8_t, kNumBapGroups> bap_mask_type{};  // 0, 1 or 3 per group 1..24
  std::array<bool, kNumBaps> bap_mask{};
  bool fba_suggested_gender = false;
  int coding_type = 0;
  NewMinMax<kNumBaps> minmax;
};

// Everything a plane carries besides the parameter values.
struct FbaPlaneSyntax {
  FbaObjectPlaneHeader header;
  FapIntraSyntax fap;  // valid when header.is_intra and mask & 1
  BapIntraSyntax bap;  // valid when header.is_intra and mask & 2
};

// A decoded plane: the frame(s) and their time.
struct FbaFrame {
  std::int64_t frame_number = 0;  // counts skipped frames
  double time_ms = 0;             // presentation time
  bool is_intra = false;
  bool has_fap = false;
  bool has_bap = false;
  FapFrame fap;  // valid when has_fap (its frame_number = frame_number)
  BapFrame bap;  // valid when has_bap
};

// What every stream reader yields (codec/fap_source.h): the same record.
using StreamFrame = FbaFrame;

}  // namespace fba::codec
