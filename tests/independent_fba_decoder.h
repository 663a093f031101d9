// A second, minimal decoder of binary MPEG-4 FBA streams (predictive,
// arithmetic-coded path, face and body parts), written for the tests only so
// that codec/FbaDecoder is checked against more than our own encoder.
//
// Independence: it shares no code, header or table with codec/ or fba/ (it
// includes only the standard library) and is built differently: the whole
// stream is expanded to one bit per byte up front, every syntax element is read
// by one cursor function, the arithmetic coder is two free functions over a
// plain state struct, and the FAP/BAP tables are retyped from the spec.
//
// Based on: shared/spec/mpeg4-fba.md §5.1-§5.7 (syntax, stuffing, min/max,
// decode_ifap/pfap, the adaptive arithmetic coder) and Appendix A (BAP groups,
// BQP, prediction scale), and §1.1 (QP and default I/P ranges per FAP).
//
// Output: one IndependentPlane per fba_object_plane, with the plane's own
// number_of_frames_to_skip (frame numbering is a convention of the caller), the
// masks and the reconstructed integer values (no left/right interpolation).
// Errors: `error` is non-empty ("bit N: what"), the planes decoded before it stay.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace fba::test::indep {

struct IndependentPlane {
  bool intra = false;
  int object_mask = 0;         // bit 0 FAPs, bit 1 BAPs
  std::int64_t skip = 0;       // number_of_frames_to_skip of this plane's header
  bool rate_signalled = false;  // is_frame_rate in this plane's header
  double frame_rate = 0;        // frame_rate + seconds/16 (x 1000/1001), when signalled
  bool time_code = false;
  // FAPs 1..68 at [0..67]: fap_mask[n-1], fap_value[n-1] (n >= 3).
  std::array<bool, 68> fap_mask{};
  std::array<std::int64_t, 68> fap_value{};
  // viseme_select1, viseme_select2, viseme_blend, viseme_def (valid when fap_mask[0])
  std::array<std::int64_t, 4> viseme{};
  // expression_select1, intensity1, select2, intensity2, init_face, expression_def (fap_mask[1])
  std::array<std::int64_t, 6> expression{};
  // BAPs 1..296 at [0..295]
  std::array<bool, 296> bap_mask{};
  std::array<std::int64_t, 296> bap_value{};
};

struct IndependentDecode {
  std::uint32_t start_code = 0;
  std::vector<IndependentPlane> planes;
  std::string error;  // empty: the stream decoded up to its end code
};

IndependentDecode decode_independently(const std::vector<std::uint8_t>& bytes);

}  // namespace fba::test::indep
