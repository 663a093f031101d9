// One frame of facial (FAP) or body (BAP) animation parameters, as streams carry it.
//
// Values are integer counts of their FAPU (FAPs 3..68) or BAP units, exactly as
// decoded; no interpolation of missing parameters happens here (the player does
// that, see fba/standard/fap_state.h).
#pragma once

#include <array>
#include <cstdint>

#include "fba/standard/fap_table.h"

namespace fba {

// FAP 1 fields, in coding order (spec §1.4). select 0..14, blend 0..63.
struct Viseme {
  int viseme_select1 = 0;
  int viseme_select2 = 0;
  int viseme_blend = 0;
  int viseme_def = 0;
  bool operator==(const Viseme& o) const {
    return viseme_select1 == o.viseme_select1 && viseme_select2 == o.viseme_select2 &&
           viseme_blend == o.viseme_blend && viseme_def == o.viseme_def;
  }
};

// FAP 2 fields, in coding order (spec §1.5). select 0..6, intensity 0..63.
struct Expression {
  int expression_select1 = 0;
  int expression_intensity1 = 0;
  int expression_select2 = 0;
  int expression_intensity2 = 0;
  int init_face = 0;
  int expression_def = 0;
  bool operator==(const Expression& o) const {
    return expression_select1 == o.expression_select1 &&
           expression_intensity1 == o.expression_intensity1 &&
           expression_select2 == o.expression_select2 &&
           expression_intensity2 == o.expression_intensity2 && init_face == o.init_face &&
           expression_def == o.expression_def;
  }
};

struct FapFrame {
  std::int64_t frame_number = 0;     // in stream frames (skipped frames count)
  std::array<bool, kNumFaps> mask{};  // mask[n-1]: FAP n present in this frame
  std::array<std::int32_t, kNumFaps> value{};  // value[n-1], FAPU counts (n >= 3); unused for 1, 2
  Viseme viseme;                      // valid when mask[0]
  Expression expression;              // valid when mask[1]

  bool has(int n) const { return mask[n - 1]; }
  std::int32_t get(int n) const { return value[n - 1]; }
  void set(int n, std::int32_t v) {
    mask[n - 1] = true;
    value[n - 1] = v;
  }
  bool operator==(const FapFrame& o) const;
  bool operator!=(const FapFrame& o) const { return !(*this == o); }
};

// Masked-value equality: frame numbers, masks, and the values of masked FAPs.
inline bool FapFrame::operator==(const FapFrame& o) const {
  if (frame_number != o.frame_number || mask != o.mask) return false;
  if (mask[0] && !(viseme == o.viseme)) return false;
  if (mask[1] && !(expression == o.expression)) return false;
  for (int i = 2; i < kNumFaps; ++i)
    if (mask[i] && value[i] != o.value[i]) return false;
  return true;
}

constexpr int kNumBaps = 296;        // BAP file 3.2 (3.1 has the first 186)
constexpr int kNumBapsV31 = 186;

struct BapFrame {
  std::int64_t frame_number = 0;
  std::array<bool, kNumBaps> mask{};           // mask[n-1]: BAP n present
  std::array<std::int32_t, kNumBaps> value{};  // BAP units

  bool has(int n) const { return mask[n - 1]; }
  std::int32_t get(int n) const { return value[n - 1]; }
  void set(int n, std::int32_t v) {
    mask[n - 1] = true;
    value[n - 1] = v;
  }
  bool operator==(const BapFrame& o) const {
    if (frame_number != o.frame_number || mask != o.mask) return false;
    for (int i = 0; i < kNumBaps; ++i)
      if (mask[i] && value[i] != o.value[i]) return false;
    return true;
  }
  bool operator!=(const BapFrame& o) const { return !(*this == o); }
};

}  // namespace fba
