// Viseme / expression profile tables (FAP 1 / FAP 2) stored as .fap files.
//
// Format: an ordinary .fap text file (codec/fap_text.h) whose frame number k
// holds the low-level FAPs (3..68, FAPU counts) of profile k: viseme_select k
// (0..14) or expression_select k (0..6). FAPs a frame does not mask are 0 in
// that profile. Profiles the file does not define keep the table's current
// entry, so a face can override only some of the defaults. The frame rate and
// name in the header are ignored. Example: frame 1 of an expression file is
// "joy", frame 6 "surprise" (spec §1.5 numbering).
//
// Errors: whatever the .fap reader reports ("file:line: ..."), plus
// kOutOfRange "file: frame N: ..." for a frame number outside the profile range
// and kSyntax for a frame that carries FAP 1 or FAP 2 (a profile is low-level
// FAPs only). On error the table is left unchanged.
#pragma once

#include <string>
#include <vector>

#include "fba/standard/high_level_faps.h"
#include "fba/standard/status.h"

namespace fba::codec {

enum class ProfileKind { kViseme, kExpression };

// Reads `path` into the viseme or expression half of `table`. `warnings`
// (optional) receives the reader's warnings (e.g. floats rounded).
Status load_fap_profiles(const std::string& path, ProfileKind kind, HighLevelTable* table,
                         std::vector<std::string>* warnings = nullptr);

// Writes the viseme or expression half of `table` as such a file (frames
// 1..14 or 1..6; values rounded to integers), atomically.
Status save_fap_profiles(const std::string& path, ProfileKind kind, const HighLevelTable& table);

}  // namespace fba::codec
