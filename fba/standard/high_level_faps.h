// High-level FAPs: FAP 1 (viseme) and FAP 2 (expression) as tables of
// low-level FAP profiles, expanded into FapValues.
//
// The standard leaves the shape of each viseme and expression to the face; it
// fixes only the numbering (spec §1.4: 15 visemes, 0 = none; §1.5: 7
// expressions, 0 = neutral) and the blending:
//   viseme:     profile = (blend/63) * viseme[select1] + (1 - blend/63) * viseme[select2]
//               (blend 0 -> viseme_select2, 63 -> viseme_select1, 32 ~ equal mix)
//   expression: profile = (intensity1/63) * expr[select1] + (intensity2/63) * expr[select2]
// and the result is added to the low-level FAP values of the same instant.
//
// Based on: shared/spec/mpeg4-fba.md §1.4, §1.5 (visage FAP1.h / FAP2.h field
// semantics); the default expressions are derived from Crystal TTVS
// data/fap/crystal-ttvs/7_basic_emotion.fap (Apache-2.0, see high_level_faps.cpp)
// and the standard's textual descriptions; the default visemes are designed
// here from phonetics (jaw opening, lip spreading/rounding/protrusion, tongue).
//
// Units: profile values are FAPU counts of each FAP (like FapValues).
// Out-of-range inputs never fail: selects outside 0..14 / 0..6 act as 0 (none),
// blend and intensities are clamped to 0..63. viseme_def, init_face and
// expression_def have no influence on the shape (as in visage).
#pragma once

#include <array>
#include <string>

#include "fba/standard/fap_frame.h"
#include "fba/standard/fap_table.h"
#include "fba/standard/fap_values.h"

namespace fba {

constexpr int kNumVisemes = 15;      // 0 (none) .. 14
constexpr int kNumExpressions = 7;   // 0 (neutral) .. 6
constexpr int kMaxBlend = 63;        // viseme_blend and expression intensities: 0..63

struct FapProfile {
  std::string name;                          // e.g. "joy", "aa"
  std::array<double, kNumFaps> value{};      // value[n-1]: FAP n, FAPU counts; [0], [1] unused
};

struct HighLevelTable {
  std::array<FapProfile, kNumVisemes> visemes;          // index = viseme_select
  std::array<FapProfile, kNumExpressions> expressions;  // index = expression_select
};

// The shipped table: 14 visemes and 6 expressions (entry 0 of each is all zero).
const HighLevelTable& default_high_level_table();

// The standard's names: "none", "PP", "FF", ... "ou"; "neutral", "joy", ...
// "surprise". Out-of-range indices give "?".
const char* viseme_name(int select);
const char* expression_name(int select);

// Weight of each table entry for the given parameters (sums of the profiles
// below); used by add_high_level_faps and by tests.
std::array<double, kNumVisemes> viseme_weights(const Viseme& v);
std::array<double, kNumExpressions> expression_weights(const Expression& e);

// Adds the blended viseme profile of out->viseme and the expression profile of
// out->expression to out->value (FAPs 3..68). Allocation-free.
void add_high_level_faps(const HighLevelTable& table, FapValues* out);

}  // namespace fba
