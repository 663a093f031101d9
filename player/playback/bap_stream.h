// How the player reads a stream's BAP values: the dialect (asked for with
// --bap-dialect, else recognised from the .bap file's own layout) and so the
// units; and which extension BAPs a stream sets that the body leaves without
// a meaning (said, never ignored silently).
//
// Recognition (fba/body/bap_semantics.h bap_dialect_of_layout): a "3.2" .bap
// over 186-flag mask lines is VREng's, read in its units, with a warning that
// says so; everything else (296-flag 3.2, 3.1, every .fba) is mpeg4. A forced
// dialect is used as given, silently, except vreng on what VREng never writes
// (a 296-flag 3.2 file, an .fba stream): then with a warning.
//
// Based on: shared/spec/mpeg4-bap.md §1.1, §3.3, §3.4, §4.1.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "codec/bap_text.h"
#include "fba/body/bap_semantics.h"
#include "fba/body/body_rig.h"

namespace fba::player {

struct BapStreamUnits {
  BapDialect dialect = BapDialect::kMpeg4;
  std::string version = "3.2";  // the .bap header's version; "3.2" for .fba streams
  BapUnits units;               // what one value unit is, from dialect and version
  bool recognised = false;      // the dialect came from the file (not --bap-dialect)
  std::vector<std::string> warnings;  // "FILE:LINE: ..." for the warning stream
};

// layout: codec::FapSource::bap_text_layout() (nullptr for an .fba stream);
// forced: --bap-dialect, if given.
BapStreamUnits bap_stream_units(const codec::BapTextLayout* layout, std::optional<BapDialect> forced);

// Extension BAPs (187-296) seen with a value other than 0, and the first
// output or stream frame where each was.
struct ExtensionBapUse {
  std::array<std::int64_t, kNumBaps - kNumBapsV31> first_frame;  // -1: never set
  ExtensionBapUse() { first_frame.fill(-1); }
};
// Notes the extension BAPs that `values` (a BapFrame's value or complete
// BapValues) sets in frame `frame`.
void note_extension_baps(const BapValues& values, std::int64_t frame, ExtensionBapUse* use);
// The warning for extension BAPs the stream sets and rig's body gives no
// meaning to ("STREAM: extension BAPs 187 (frame 3), ... are set but body B
// defines no meaning for them (...); they are ignored"), or "" when none.
std::string unmapped_extension_warning(const ExtensionBapUse& use, const BodyRig& rig, const std::string& stream);

}  // namespace fba::player
