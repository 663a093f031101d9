// FapState: the current value of every FAP, accumulated from decoded frames.
//
// A stream frame carries only the FAPs its mask selects; the face needs all 68 at
// every instant. FapState holds them: a FAP absent from a frame keeps its last
// value (0 = neutral until first received), FAP 1 (viseme) and FAP 2
// (expression) likewise keep their last parameters. Two player options fill a
// FAP that a frame does not carry from one that it does:
//   - left/right interpolation (on by default): when exactly one FAP of a
//     left/right pair (fap_info(n).twin) is in the frame, its value is copied to
//     the other, as the visage decoder's interpolateLR() does for the pairs of
//     spec §1.2 (the standard's "interpolation" of fap_mask_type 2);
//   - inner<->outer lip copying (off by default, Xface's FAPFile::adjustFAPs()):
//     4<->51, 5<->52, 6<->53, 7<->54, 8<->55, 9<->56, 10<->57, 11<->58 both
//     ways and 12->59, 13->60 one way (inner to outer corner raise only).
// Copies are made only from FAPs present in the current frame, so a held value
// never overwrites a freshly received one. Order: left/right, then lips, then
// left/right again (so a lone inner-left lip FAP also reaches the outer right).
//
// Based on: shared/spec/mpeg4-fba.md §1.2 (interpolateLR pairs, Xface lip pairs);
// shared/DESIGN.md "Missing FAPs".
//
// Units: values are FAPU counts exactly as decoded (fba/standard/fap_values.h). No
// allocation; apply() is O(68).
#pragma once

#include <array>
#include <cstdint>

#include "fba/standard/fap_frame.h"
#include "fba/standard/fap_table.h"
#include "fba/standard/fap_values.h"

namespace fba {

struct FapStateOptions {
  bool interpolate_left_right = true;  // spec §1.2 twins
  bool copy_inner_outer_lips = false;  // Xface's inner<->outer lip copying
};

class FapState {
 public:
  FapState() = default;
  explicit FapState(FapStateOptions options) : options_(options) {}

  const FapStateOptions& options() const { return options_; }

  // Back to the neutral face: every FAP 0, no viseme, no expression.
  void reset();

  // Takes one decoded frame: masked FAPs replace their held value, then the
  // copying options fill their partners (see above). Unmasked FAPs keep theirs.
  void apply(const FapFrame& frame);

  // Held value of low-level FAP n (3..68), FAPU counts.
  std::int32_t value(int n) const { return value_[n - 1]; }
  // True once FAP n has been received (directly or by a copy option).
  bool known(int n) const { return known_[n - 1]; }

  // Last FAP 1 / FAP 2 parameters (all 0 = no viseme / neutral until received).
  const Viseme& viseme() const { return viseme_; }
  const Expression& expression() const { return expression_; }

  // Writes the held low-level values into out->value (FAPs 3..68) and the
  // viseme/expression parameters into out->viseme / out->expression. FAP 1/2 are
  // not expanded here: fba/standard/high_level_faps.h adds them on top.
  void fill(FapValues* out) const;

 private:
  FapStateOptions options_;
  std::array<std::int32_t, kNumFaps> value_{};
  std::array<bool, kNumFaps> known_{};
  Viseme viseme_;
  Expression expression_;
};

// The Xface inner<->outer lip pairs: {from, to}; both directions are listed
// where Xface copies both ways. Exposed for tests and documentation.
struct FapCopyPair {
  int from;
  int to;
};
const std::array<FapCopyPair, 18>& inner_outer_lip_pairs();

}  // namespace fba
