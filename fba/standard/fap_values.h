// FapValues: the current value of every FAP, the input of the FAP -> rig mapping.
//
// Unlike a FapFrame (what one stream frame carries, with a mask), FapValues is the
// complete state of the face at one instant: every FAP has a value, 0 = neutral.
// fba/standard/fap_state.h fills it from decoded frames (held values, left/right
// interpolation); fba/standard/high_level_faps.h expands FAP 1 (viseme) and FAP 2
// (expression) into the low-level values 3..68 and adds them here, so the
// mapping (fba/mapping/fap_mapping.h) reads only value[2..67] (FAPs 3..68).
//
// Units: value[n-1] is a count of FAP n's FAPU (fap_info(n).unit: ES, IRISD, ENS,
// MNS, MW or AU = 1e-5 rad), as a double because interpolation and viseme/expression
// blending produce fractions. Any finite value is accepted; the mapping clamps
// nothing (callers that want the standard's ranges clamp themselves). Non-finite
// values are treated as 0 by the mapping.
#pragma once

#include <array>

#include "fba/standard/fap_frame.h"
#include "fba/standard/fap_table.h"

namespace fba {

struct FapValues {
  std::array<double, kNumFaps> value{};  // value[n-1]: FAP n in FAPU counts; [0], [1] unused
  // The high-level state that produced part of `value` (informational: already
  // expanded into value[] by fba/standard/high_level_faps.h; the mapping ignores it).
  Viseme viseme;
  Expression expression;

  double get(int n) const { return value[n - 1]; }
  void set(int n, double v) { value[n - 1] = v; }
  // All FAPs neutral (0).
  void clear() { *this = FapValues{}; }
};

}  // namespace fba
