// Compare a decoded stream with its reference decode, frame by frame and value by value.
//
// The reference is canonical text (spec §4.1; shared/conformance/fba/README.md):
// NAME.fap holds one frame per plane that carries FAPs, NAME.bap one per plane
// that carries BAPs, each with the plane's frame number. Values are compared
// exactly (the decoder output, no interpolation).
#pragma once

#include <cstdint>
#include <string>

#include "fba/standard/status.h"

namespace fba::codec {

struct StreamComparison {
  bool match = false;
  std::int64_t frames = 0;      // stream frames compared
  std::string first_difference;  // empty when match: "frame 12: FAP 48 head_pitch: expected 680, got 510"
  Status status;                 // decoding/reading errors (then match is false)
};

// Decodes `stream` (.fba, .fap or .bap, by content) and compares it with
// `expected_fap` and/or `expected_bap` (either may be empty: that part is not
// compared). Stops at the first difference.
StreamComparison compare_with_reference(const std::string& stream, const std::string& expected_fap,
                                        const std::string& expected_bap);

}  // namespace fba::codec
